//! Hand-written scalar solvers: Brent's root finder (bracketing, inverse quadratic
//! interpolation, bisection safeguard) and Brent's minimiser (golden section with parabolic
//! steps). Both follow R. P. Brent, "Algorithms for Minimization without Derivatives" (1973),
//! ch. 4 and 5.

/// Golden-section ratio (3 − √5)/2.
const GOLDEN: f64 = 0.381_966_011_250_105_1;

/// A root of `f` in `[a, b]`, given `f(a) = fa` and `f(b) = fb` of opposite signs (or one of
/// them zero). Stops when the bracket is narrower than `4 ε |x| + xtol` or `f(x) = 0`; at most
/// 200 iterations (Brent's method needs far fewer: it is never slower than bisection).
pub fn brent_root(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    xtol: f64,
) -> f64 {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return b;
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            // Secant (two points) or inverse quadratic interpolation (three points).
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * m * s, 1.0 - s)
            } else {
                let q = fa / fc;
                let r = fb / fc;
                (
                    s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0)),
                    (q - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
    }
    b
}

/// The minimum of `f` on `[a, b]`: `(x, f(x))`. Returns early, with the first point found,
/// as soon as `f(x) <= stop_below` (the caller only needs to know that `f` dips that low).
/// Stops when the bracket is narrower than `2 (√ε |x| + xtol)`.
pub fn brent_min(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    xtol: f64,
    stop_below: f64,
) -> (f64, f64) {
    let (mut a, mut b) = (a.min(b), a.max(b));
    let mut x = a + GOLDEN * (b - a);
    let (mut w, mut v) = (x, x);
    let mut fx = f(x);
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    for _ in 0..200 {
        if fx <= stop_below {
            break;
        }
        let xm = 0.5 * (a + b);
        let tol1 = f64::EPSILON.sqrt() * x.abs() + xtol;
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            // Parabola through x, w, v.
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            if p.abs() < (0.5 * q * e).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = GOLDEN * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = f(u);
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, fx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn root_of_a_cubic_to_machine_precision() {
        // x³ − 2x − 5 = 0 (Wallis' equation), root 2.0945514815423265...
        let f = |x: f64| x * x * x - 2.0 * x - 5.0;
        let mut calls = 0;
        let x = brent_root(
            |x| {
                calls += 1;
                f(x)
            },
            2.0,
            3.0,
            f(2.0),
            f(3.0),
            1e-15,
        );
        assert!((x - 2.094_551_481_542_326_5).abs() < 1e-14, "{x}");
        // Superlinear convergence: far fewer calls than the ~50 of bisection.
        assert!(calls < 15, "{calls} calls");
    }

    #[test]
    fn minimum_of_a_parabola_and_early_stop() {
        let (x, fx) = brent_min(
            |x| (x - 0.3).powi(2) + 1.0,
            0.0,
            1.0,
            1e-12,
            f64::NEG_INFINITY,
        );
        // f is flat to O(δ²) near the minimum: the location is good to about √ε.
        assert!((x - 0.3).abs() < 1e-7, "{x}");
        assert!((fx - 1.0).abs() < 1e-14);
        let (_, fx) = brent_min(|x| (x - 0.3).powi(2) - 1e-3, 0.0, 1.0, 1e-12, 0.0);
        assert!(fx <= 0.0);
    }
}
