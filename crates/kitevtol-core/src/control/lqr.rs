//! Linear-quadratic regulator for small dense systems (the winch servo of eq. 61-62, and any
//! stabilisable system from Python): the gain K = R⁻¹ Bᵀ X of u = −K x minimising
//! ∫ (xᵀ Q x + uᵀ R u) dt for ẋ = A x + B u, with X the stabilising solution of the
//! continuous-time algebraic Riccati equation
//!
//! ```text
//! Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q = 0.
//! ```
//!
//! Method: the stable invariant subspace of the Hamiltonian H = [[A, −G], [−Q, −Aᵀ]],
//! G = B R⁻¹ Bᵀ, from its matrix sign function (Newton's iteration Z ← (cZ + (cZ)⁻¹)/2 with
//! determinant scaling c = |det Z|^(−1/2n); Roberts 1971, Byers 1987): with W = sign(H) the
//! subspace is the kernel of W + I, so X solves [W12; W22 + I] X = −[W11 + I; W21]
//! (least squares). Newton–Kleinman steps (Kleinman 1968), each a Lyapunov equation
//! (A − BK)ᵀ X + X (A − BK) = −(Q + Kᵀ R K) solved through its Kronecker form, then refine X
//! to rounding level. The result is accepted only if A − BK is stable (every eigenvalue in the
//! open left half-plane) and X is symmetric positive semi-definite; otherwise (A, B) is not
//! stabilisable or (Q, A) has an undetectable mode on the imaginary axis, a `NoSolution`.
//!
//! The Kronecker Lyapunov solve costs O(n⁶): this is meant for n ≤ [`MAX_STATES`].

use nalgebra::DMatrix;

use crate::error::{Error, Result};

/// Largest number of states accepted.
pub const MAX_STATES: usize = 20;

/// The LQR gain K (m × n) for u = −K x (module doc); A n × n, B n × m, Q n × n symmetric
/// positive semi-definite, R m × m symmetric positive definite.
pub fn lqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<DMatrix<f64>> {
    let (x, rinv_bt) = solve(a, b, q, r)?;
    Ok(rinv_bt * x)
}

/// The stabilising solution X of the Riccati equation (module doc), same inputs as [`lqr`].
pub fn solve_care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<DMatrix<f64>> {
    solve(a, b, q, r).map(|(x, _)| x)
}

/// X and R⁻¹Bᵀ (so K = R⁻¹Bᵀ X).
fn solve(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    let rinv_bt = validate(a, b, q, r)?;
    let n = a.nrows();
    let g = b * &rinv_bt;
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-&g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let w = sign(h).ok_or_else(no_solution)?;
    let eye = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&w.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n))
        .copy_from(&(w.view((n, n), (n, n)) + &eye));
    let mut rhs = DMatrix::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n))
        .copy_from(&(-(w.view((0, 0), (n, n)) + &eye)));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&(-w.view((n, 0), (n, n))));
    let x0 = lhs
        .svd(true, true)
        .solve(&rhs, 1e-14)
        .map_err(|_| no_solution())?;
    let mut x = symmetric(&x0);
    let mut best = residual(a, &g, q, &x);
    for _ in 0..10 {
        if best < 1e-15 {
            break;
        }
        let Some(next) = kleinman_step(a, b, q, r, &(&rinv_bt * &x)) else {
            break;
        };
        let res = residual(a, &g, q, &next);
        if res.is_nan() || res >= best {
            break;
        }
        (x, best) = (next, res);
    }
    let k = &rinv_bt * &x;
    let scale = 1.0 + a.norm();
    let stable = (a - b * &k)
        .complex_eigenvalues()
        .iter()
        .all(|l| l.re < -1e-10 * scale);
    let psd = x.clone().symmetric_eigenvalues().min() >= -1e-9 * (1.0 + x.norm());
    if stable && psd && x.iter().all(|v| v.is_finite()) {
        Ok((x, rinv_bt))
    } else {
        Err(no_solution())
    }
}

/// Relative Riccati residual ‖Aᵀ X + X A − X G X + Q‖_F over the sum of the terms' norms,
/// G = B R⁻¹ Bᵀ.
pub fn riccati_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> Result<f64> {
    let g = b * validate(a, b, q, r)?;
    Ok(residual(a, &g, q, x))
}

fn residual(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>) -> f64 {
    let (ax, xa, xgx) = (a.transpose() * x, x * a, x * g * x);
    let res = &ax + &xa - &xgx + q;
    res.norm() / (ax.norm() + xa.norm() + xgx.norm() + q.norm()).max(f64::MIN_POSITIVE)
}

fn symmetric(x: &DMatrix<f64>) -> DMatrix<f64> {
    (x + x.transpose()) * 0.5
}

/// One Newton–Kleinman step from the gain K = R⁻¹BᵀX: the Lyapunov equation of A − BK by its
/// Kronecker form (I ⊗ A_kᵀ + A_kᵀ ⊗ I) vec X' = −vec(Q + KᵀRK). `None` if it is singular.
fn kleinman_step(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    k: &DMatrix<f64>,
) -> Option<DMatrix<f64>> {
    let n = a.nrows();
    let akt = (a - b * k).transpose();
    let eye = DMatrix::<f64>::identity(n, n);
    let op = eye.kronecker(&akt) + akt.kronecker(&eye);
    let c = -(q + k.transpose() * r * k);
    let rhs = DMatrix::from_column_slice(n * n, 1, c.as_slice());
    let v = op.lu().solve(&rhs)?;
    let next = DMatrix::from_column_slice(n, n, v.as_slice());
    next.iter().all(|e| e.is_finite()).then(|| symmetric(&next))
}

/// The matrix sign function by the scaled Newton iteration; `None` if an iterate is singular
/// (an eigenvalue on the imaginary axis) or it does not converge in 100 steps.
fn sign(mut z: DMatrix<f64>) -> Option<DMatrix<f64>> {
    let dim = z.nrows() as f64;
    let mut scaling = true;
    for _ in 0..100 {
        let lu = z.clone().lu();
        let c = if scaling {
            let log_det: f64 = lu.u().diagonal().iter().map(|d| d.abs().ln()).sum();
            (-log_det / dim).exp()
        } else {
            1.0
        };
        let inv = lu.try_inverse()?;
        if !c.is_finite() || c == 0.0 {
            return None;
        }
        let next = (&z * c + inv / c) * 0.5;
        let change = (&next - &z).norm() / next.norm();
        z = next;
        if !change.is_finite() {
            return None;
        }
        if change < 1e-2 {
            scaling = false;
        }
        if change < 1e-13 {
            return Some(z);
        }
    }
    None
}

fn no_solution() -> Error {
    Error::NoSolution(
        "no stabilising Riccati solution: (A, B) is not stabilisable or (Q, A) has an undetectable mode on the imaginary axis"
            .into(),
    )
}

fn shape(m: &DMatrix<f64>) -> String {
    format!("a {}x{} matrix", m.nrows(), m.ncols())
}

/// Checks shapes, finiteness, symmetry, Q ⪰ 0 and R ≻ 0 (errors name `lqr.a` … `lqr.r`) and
/// returns R⁻¹Bᵀ.
fn validate(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    if n == 0 || n > MAX_STATES || a.ncols() != n {
        return Err(Error::config(
            "lqr.a",
            shape(a),
            format!("square with 1 to {MAX_STATES} rows"),
        ));
    }
    if b.nrows() != n || b.ncols() == 0 {
        return Err(Error::config(
            "lqr.b",
            shape(b),
            format!("{n} rows (as A) and at least one column"),
        ));
    }
    let m = b.ncols();
    if q.shape() != (n, n) {
        return Err(Error::config("lqr.q", shape(q), format!("{n}x{n} (as A)")));
    }
    if r.shape() != (m, m) {
        return Err(Error::config(
            "lqr.r",
            shape(r),
            format!("{m}x{m} (B has {m} columns)"),
        ));
    }
    for (name, mat) in [("lqr.a", a), ("lqr.b", b), ("lqr.q", q), ("lqr.r", r)] {
        if let Some(bad) = mat.iter().find(|v| !v.is_finite()) {
            return Err(Error::config(
                name,
                format!("a matrix holding {bad}"),
                "finite entries",
            ));
        }
    }
    for (name, mat) in [("lqr.q", q), ("lqr.r", r)] {
        let asym = (mat - mat.transpose()).amax();
        if asym > 1e-10 * mat.amax() {
            return Err(Error::config(
                name,
                format!("a matrix with |M - M^T| = {asym:e}"),
                "symmetric",
            ));
        }
    }
    let q_min = q.clone().symmetric_eigenvalues().min();
    if q_min < -1e-12 * q.amax() {
        return Err(Error::config(
            "lqr.q",
            format!("a matrix with eigenvalue {q_min:e}"),
            "symmetric positive semi-definite",
        ));
    }
    let r_min = r.clone().symmetric_eigenvalues().min();
    let not_pd = || {
        Error::config(
            "lqr.r",
            format!("a matrix with eigenvalue {r_min:e}"),
            "symmetric positive definite",
        )
    };
    if r_min.is_nan() || r_min <= 1e-14 * r.amax() {
        return Err(not_pd());
    }
    r.clone()
        .cholesky()
        .map(|c| c.solve(&b.transpose()))
        .ok_or_else(not_pd)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn m(rows: usize, cols: usize, v: &[f64]) -> DMatrix<f64> {
        DMatrix::from_row_slice(rows, cols, v)
    }

    /// Scalar: 2 a x − b² x²/r + q = 0 has the stabilising root x = r (a + √(a² + b² q/r))/b²,
    /// K = b x/r, closed loop a − b K = −√(a² + b² q/r); an unstable a = 1 here.
    #[test]
    fn scalar_case_matches_the_closed_form() {
        let (a, b, q, r): (f64, f64, f64, f64) = (1.0, 2.0, 3.0, 0.5);
        let root = (a * a + b * b * q / r).sqrt();
        let x_want = r * (a + root) / (b * b);
        let k = lqr(
            &m(1, 1, &[a]),
            &m(1, 1, &[b]),
            &m(1, 1, &[q]),
            &m(1, 1, &[r]),
        )
        .unwrap();
        assert!((k[0] - b * x_want / r).abs() < 1e-13 * k[0], "{k}");
        assert!((a - b * k[0] + root).abs() < 1e-12);
    }

    /// Double integrator, Q = I, R = 1: X = [[√3, 1], [1, √3]], K = [1, √3] (the textbook
    /// result: closed-loop poles of s² + √3 s + 1, ζ = √3/2).
    #[test]
    fn double_integrator_has_its_known_gain() {
        let a = m(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = m(2, 1, &[0.0, 1.0]);
        let (q, r) = (DMatrix::identity(2, 2), DMatrix::identity(1, 1));
        let x = solve_care(&a, &b, &q, &r).unwrap();
        let s3 = 3f64.sqrt();
        assert!((x - m(2, 2, &[s3, 1.0, 1.0, s3])).amax() < 1e-13);
        let k = lqr(&a, &b, &q, &r).unwrap();
        assert!((k - m(1, 2, &[1.0, s3])).amax() < 1e-13);
    }

    /// Seeded random systems, n = 1 … 6 states and m = 1 … 3 inputs, entries N(0, 1)-ish with
    /// Q = CᵀC + εI and R = DᵀD + I: relative Riccati residual below 1e-12 (rounding level
    /// for these norms; the tolerance asked of the solver is 1e-10) and a stable closed loop.
    #[test]
    fn random_systems_solve_to_rounding_with_a_stable_loop() {
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        let mut worst: f64 = 0.0;
        for trial in 0..60 {
            let n = 1 + trial % 6;
            let nu = 1 + trial % 3;
            let mut rand = |r, c| DMatrix::from_fn(r, c, |_, _| rng.random_range(-2.0..2.0));
            let (a, b, c, d) = (rand(n, n), rand(n, nu), rand(n, n), rand(nu, nu));
            let q = c.transpose() * &c + DMatrix::identity(n, n) * 1e-3;
            let r = d.transpose() * &d + DMatrix::identity(nu, nu);
            let x = solve_care(&a, &b, &q, &r).unwrap();
            let res = riccati_residual(&a, &b, &q, &r, &x).unwrap();
            worst = worst.max(res);
            let k = lqr(&a, &b, &q, &r).unwrap();
            let eig = (&a - &b * k).complex_eigenvalues();
            assert!(eig.iter().all(|l| l.re < 0.0), "trial {trial}: {eig}");
        }
        assert!(worst < 1e-12, "{worst}");
    }

    /// What cannot be solved is a `NoSolution`: an unstable mode that B does not reach, and
    /// an integrator that Q does not see (H then has an eigenvalue at 0).
    #[test]
    fn unstabilisable_and_undetectable_systems_have_no_solution() {
        let a = m(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let b = m(2, 1, &[0.0, 1.0]);
        let e = lqr(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)).unwrap_err();
        assert!(matches!(e, Error::NoSolution(_)), "{e:?}");
        let z = m(1, 1, &[0.0]);
        let e = lqr(&z, &m(1, 1, &[1.0]), &z, &m(1, 1, &[1.0])).unwrap_err();
        assert!(matches!(e, Error::NoSolution(_)), "{e:?}");
    }

    #[test]
    fn bad_shapes_and_matrices_name_their_argument() {
        let field = |r: Result<DMatrix<f64>>| match r {
            Err(Error::Config { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        let a = m(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = m(2, 1, &[0.0, 1.0]);
        let q = DMatrix::identity(2, 2);
        let r = DMatrix::identity(1, 1);
        assert_eq!(field(lqr(&m(2, 1, &[0.0, 1.0]), &b, &q, &r)), "lqr.a");
        assert_eq!(field(lqr(&a, &m(3, 1, &[0.0; 3]), &q, &r)), "lqr.b");
        assert_eq!(field(lqr(&a, &b, &DMatrix::identity(3, 3), &r)), "lqr.q");
        assert_eq!(field(lqr(&a, &b, &q, &DMatrix::identity(2, 2))), "lqr.r");
        assert_eq!(
            field(lqr(&a, &b, &m(2, 2, &[1.0, 0.0, 0.0, -1.0]), &r)),
            "lqr.q"
        );
        assert_eq!(
            field(lqr(&a, &b, &m(2, 2, &[1.0, 0.5, 0.0, 1.0]), &r)),
            "lqr.q"
        );
        assert_eq!(field(lqr(&a, &b, &q, &m(1, 1, &[0.0]))), "lqr.r");
        assert_eq!(field(lqr(&a, &b, &q, &m(1, 1, &[f64::NAN]))), "lqr.r");
        assert_eq!(field(lqr(&DMatrix::zeros(0, 0), &b, &q, &r)), "lqr.a");
    }
}
