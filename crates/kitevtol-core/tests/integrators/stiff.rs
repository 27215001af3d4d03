//! The stiff spring chain (fast modes ≈ 2e4 rad/s, slow mode ≈ 1 rad/s) against its modal
//! solution, step counts of the explicit and the stiff method, and energy conservation.

use super::run;
use kitevtol_core::integrate::test_problems::{SpringChain, Tether3d};
use kitevtol_core::integrate::{IntegratorOptions, Method};
use nalgebra::{DMatrix, DVector, SymmetricEigen};

/// Exact state of the undamped chain at t from x0, by modal decomposition of
/// M^{-1/2} K M^{-1/2} (independent of the integrators).
fn modal_solution(c: &SpringChain, x0: &[f64], t: f64) -> Vec<f64> {
    let d = c.n + 1;
    let m = c.masses();
    let k = c.stiffness();
    let a = DMatrix::from_fn(d, d, |i, j| k[i * d + j] / (m[i] * m[j]).sqrt());
    let eig = SymmetricEigen::new(a);
    let y0 = DVector::from_fn(d, |i, _| m[i].sqrt() * x0[i]);
    let w0 = DVector::from_fn(d, |i, _| m[i].sqrt() * x0[d + i]);
    let (a0, b0) = (
        eig.eigenvectors.transpose() * y0,
        eig.eigenvectors.transpose() * w0,
    );
    let mut modes_q = DVector::zeros(d);
    let mut modes_v = DVector::zeros(d);
    for i in 0..d {
        let w = eig.eigenvalues[i].max(0.0).sqrt();
        let (s, co) = (w * t).sin_cos();
        modes_q[i] = a0[i] * co + b0[i] / w * s;
        modes_v[i] = -a0[i] * w * s + b0[i] * co;
    }
    let (q, v) = (&eig.eigenvectors * modes_q, &eig.eigenvectors * modes_v);
    (0..d)
        .map(|i| q[i] / m[i].sqrt())
        .chain((0..d).map(|i| v[i] / m[i].sqrt()))
        .collect()
}

/// From the slow-mode start (0.1 m, chain unstretched) over 10 s: ROS34PW2 at rtol = atol =
/// 1e-6 matches the modal solution of the body to 1e-5 m (1e-4 of the amplitude over 1.6
/// periods) in far fewer steps than DOPRI5, whose step is bounded by stability (h·ω_max ≲ 3.3),
/// not accuracy. atol matters: the start excites fast modes with velocity amplitudes ~1e-5 m/s;
/// with atol below that (1e-8) the stiff method resolves them and needs ~25× more steps.
#[test]
fn stiff_method_matches_modal_solution_in_far_fewer_steps() {
    let c = SpringChain::stiff();
    let x0 = c.slow_start(0.1);
    let t_end = 10.0;
    let exact = modal_solution(&c, &x0, t_end);
    let o = IntegratorOptions {
        rtol: 1e-6,
        atol: 1e-6,
        ..IntegratorOptions::with_method(Method::Ros34pw2)
    };
    let (x, ros) = run(&c, &x0, t_end, &o);
    let o = IntegratorOptions {
        rtol: 1e-6,
        atol: 1e-6,
        ..IntegratorOptions::with_method(Method::Dopri5)
    };
    let (xd, dp) = run(&c, &x0, t_end, &o);
    let (sr, sd) = (ros.stats(), dp.stats());
    eprintln!("ros34pw2 {sr:?} body err {:.2e}", (x[0] - exact[0]).abs());
    eprintln!("dopri5 {sd:?} body err {:.2e}", (xd[0] - exact[0]).abs());
    assert!((x[0] - exact[0]).abs() < 1e-5);
    assert!((xd[0] - exact[0]).abs() < 1e-5);
    assert!(
        sr.accepted * 50 < sd.accepted,
        "{} vs {}",
        sr.accepted,
        sd.accepted
    );
    assert!(
        sr.rhs_calls * 50 < sd.rhs_calls,
        "{} vs {}",
        sr.rhs_calls,
        sd.rhs_calls
    );
}

/// Energy of the undamped chain after 10 s (slow start, E₀ = ½·10·0.1² ≈ 0.05 J): the relative
/// drift falls with rtol = atol (a factor ≥ 10 per factor 100) and stays below 100·rtol.
#[test]
fn stiff_chain_energy_is_conserved_within_a_tolerance_that_shrinks_with_rtol() {
    let c = SpringChain::stiff();
    let x0 = c.slow_start(0.1);
    let e0 = c.energy(&x0);
    let mut prev = f64::INFINITY;
    for rtol in [1e-3, 1e-5, 1e-7] {
        let o = IntegratorOptions {
            rtol,
            atol: rtol,
            ..IntegratorOptions::with_method(Method::Ros34pw2)
        };
        let (x, it) = run(&c, &x0, 10.0, &o);
        let drift = ((c.energy(&x) - e0) / e0).abs();
        eprintln!("rtol {rtol:e}: energy drift {drift:.3e} {:?}", it.stats());
        assert!(drift < 100.0 * rtol, "rtol {rtol}: drift {drift}");
        assert!(drift < prev / 10.0, "rtol {rtol}: drift {drift} vs {prev}");
        prev = drift;
    }
}

/// The nonlinear, damped, tension-only 3-D tether: ROS34PW2 at rtol 1e-4 agrees with a tight
/// DOPRI5 reference (rtol 1e-10) on the kite position after 5 s to 1e-3 m (kite moves ~10 m).
#[test]
fn stiff_method_matches_tight_explicit_reference_on_nonlinear_tether() {
    let sys = Tether3d::plant_like();
    let x0 = sys.start();
    let t_end = 5.0;
    let o = IntegratorOptions {
        rtol: 1e-10,
        atol: 1e-10,
        ..IntegratorOptions::with_method(Method::Dopri5)
    };
    let (xr, dp) = run(&sys, &x0, t_end, &o);
    let o = IntegratorOptions {
        rtol: 1e-4,
        atol: 1e-6,
        ..IntegratorOptions::with_method(Method::Ros34pw2)
    };
    let (x, ros) = run(&sys, &x0, t_end, &o);
    let j = 3 * (sys.n - 1);
    let err = (0..3)
        .map(|i| (x[j + i] - xr[j + i]).abs())
        .fold(0.0, f64::max);
    let moved = (0..3)
        .map(|i| (xr[j + i] - x0[j + i]).powi(2))
        .sum::<f64>()
        .sqrt();
    eprintln!(
        "tether: kite moved {moved:.2} m, err {err:.2e}; ros {:?}; dopri5 {:?}",
        ros.stats(),
        dp.stats()
    );
    assert!(err < 1e-3, "kite position error {err}");
}

/// The tether without its declared (q, v) structure: the stiff method's full-size solves.
struct Unstructured(Tether3d);

impl kitevtol_core::integrate::OdeSystem for Unstructured {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.0.rhs(t, x, dx)
    }
}

/// The reduced (second-order) solve by 3×3 blocks changes only rounding. Against the full
/// dense LU of the unstructured system (which never uses the block LU), with fixed steps
/// (1 ms, 1 s, the Jacobian refreshed every 50 steps) the states agree to 1e-7 (states up to ~35 m: a relative
/// 3e-9: rounding amplified by the stiff stage matrices); adaptively, a rounding
/// difference may flip a borderline step decision, so there the runs agree to the tolerance
/// (1e-3 m at rtol = atol = 1e-4) with step counts within 2 %.
#[test]
fn second_order_reduction_gives_the_same_trajectory() {
    use kitevtol_core::integrate::OdeSystem;
    let sys = Tether3d::plant_like();
    assert_eq!(sys.second_order_dim(), 3 * sys.n);
    let x0 = sys.start();
    let max_diff = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    let o = IntegratorOptions {
        fixed_step: 1e-3,
        ..IntegratorOptions::with_method(Method::Ros34pw2)
    };
    let (a, ia) = run(&sys, &x0, 1.0, &o);
    let (b, ib) = run(&Unstructured(sys), &x0, 1.0, &o);
    let (sa, sb) = (ia.stats(), ib.stats());
    assert!(
        sa.factorizations > 0 && sa.dense_factorizations == 0,
        "{sa:?}"
    );
    assert_eq!(sb.dense_factorizations, sb.factorizations);
    let diff = max_diff(&a, &b);
    eprintln!("fixed steps, reduced vs full: max state difference {diff:.2e}");
    assert!(diff < 1e-7, "{diff}");
    let o = IntegratorOptions {
        rtol: 1e-4,
        atol: 1e-4,
        ..IntegratorOptions::with_method(Method::Ros34pw2)
    };
    let (a, ia) = run(&sys, &x0, 2.0, &o);
    let (b, ib) = run(&Unstructured(sys), &x0, 2.0, &o);
    let (na, nb) = (ia.stats().accepted as f64, ib.stats().accepted as f64);
    let diff = max_diff(&a[..3 * sys.n], &b[..3 * sys.n]);
    eprintln!("adaptive: position difference {diff:.2e}, steps {na} vs {nb}");
    assert!(
        diff < 1e-3 && (na - nb).abs() <= 0.02 * nb,
        "{diff}, {na} vs {nb}"
    );
}

/// Prothero-Robinson problem y' = λ (y − sin t) + cos t, λ = −1e6, y(0) = 1:
/// y(t) = e^{λt} + sin t (a transient of a microsecond, then the slow solution).
struct ProtheroRobinson;

impl kitevtol_core::integrate::OdeSystem for ProtheroRobinson {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = -1e6 * (x[0] - t.sin()) + t.cos();
    }
}

/// `filter_error` measures (I − γhW)⁻¹·err: on a stiff component, whose raw estimate from
/// ROS34PW2's embedded method (R̂(−∞) = −0.478) does not vanish where the method itself has
/// damped it, the filter divides it by 1 + γh·10⁶. Over 10 s at rtol = atol = 1e-6 the
/// filtered run must take fewer steps (measured: 188 against 331) and both stay within the
/// tolerance of the exact solution (a damped problem does not accumulate its local errors;
/// measured 2.2e-7 and 2.5e-10).
#[test]
fn filtered_error_estimate_does_not_resolve_the_damped_stiff_mode() {
    let (t_end, tol): (f64, f64) = (10.0, 1e-6);
    let exact = t_end.sin() + (-1e6 * t_end).exp();
    let mut steps = Vec::new();
    for filter_error in [false, true] {
        let o = IntegratorOptions {
            rtol: tol,
            atol: tol,
            filter_error,
            ..IntegratorOptions::with_method(Method::Ros34pw2)
        };
        let (x, it) = run(&ProtheroRobinson, &[1.0], t_end, &o);
        eprintln!(
            "filter {filter_error}: {:?}, error {:.2e}",
            it.stats(),
            (x[0] - exact).abs()
        );
        assert!(
            (x[0] - exact).abs() < tol,
            "filter {filter_error}: {}",
            x[0] - exact
        );
        steps.push(it.stats().accepted);
    }
    assert!(steps[1] < steps[0], "{steps:?}");
}
