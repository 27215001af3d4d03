//! Convergence order with fixed steps, and global error against the tolerance.

use super::{fixed, run, slope};
use kitevtol_core::integrate::test_problems::{ForcedDecay, Oscillator};
use kitevtol_core::integrate::{IntegratorOptions, Method, OdeSystem};

/// Slope of the global error against h on the forced decay, with the options `options(h)`.
fn order_on_forced_decay(options: impl Fn(f64) -> IntegratorOptions, hs: &[f64]) -> f64 {
    let errs: Vec<f64> = hs
        .iter()
        .map(|&h| {
            let (x, _) = run(&ForcedDecay, &[1.0], 4.0, &options(h));
            (x[0] - ForcedDecay::exact(1.0, 4.0)).abs()
        })
        .collect();
    let p = slope(hs, &errs);
    eprintln!(
        "{:?} forced decay: errors {errs:?} slope {p:.3}",
        options(hs[0]).method
    );
    p
}

/// Slope of the global error against h on the oscillator, with the options `options(h)`.
fn order_on_oscillator(options: impl Fn(f64) -> IntegratorOptions, hs: &[f64]) -> f64 {
    let osc = Oscillator { omega: 2.0 };
    let errs: Vec<f64> = hs
        .iter()
        .map(|&h| {
            let (x, _) = run(&osc, &[1.0, 0.0], 5.0, &options(h));
            let e = osc.exact([1.0, 0.0], 5.0);
            (x[0] - e[0]).abs().max((x[1] - e[1]).abs())
        })
        .collect();
    let p = slope(hs, &errs);
    eprintln!(
        "{:?} oscillator: errors {errs:?} slope {p:.3}",
        options(hs[0]).method
    );
    p
}

/// Slopes of the global error against h (four halvings): within ±0.3 of the classical order.
/// The step ranges keep the errors between ~1e-3 and ~1e-12, above rounding and below the
/// pre-asymptotic regime.
#[test]
fn fixed_step_errors_converge_at_the_method_order() {
    let p = order_on_forced_decay(|h| fixed(Method::Dopri5, h), &[0.4, 0.2, 0.1, 0.05]);
    assert!((p - 5.0).abs() < 0.3, "dopri5 slope {p}");
    let p = order_on_oscillator(|h| fixed(Method::Dopri5, h), &[0.1, 0.05, 0.025, 0.0125]);
    assert!((p - 5.0).abs() < 0.3, "dopri5 slope {p}");
    let p = order_on_forced_decay(
        |h| fixed(Method::BogackiShampine3, h),
        &[0.2, 0.1, 0.05, 0.025],
    );
    assert!((p - 3.0).abs() < 0.3, "bs3 slope {p}");
    let p = order_on_forced_decay(|h| fixed(Method::Ros34pw2, h), &[0.2, 0.1, 0.05, 0.025]);
    assert!((p - 3.0).abs() < 0.3, "ros34pw2 slope {p}");
    let p = order_on_oscillator(
        |h| fixed(Method::Ros34pw2, h),
        &[0.05, 0.025, 0.0125, 0.00625],
    );
    assert!((p - 3.0).abs() < 0.3, "ros34pw2 slope {p}");
}

/// The new Rosenbrock methods at their classical orders (±0.3 as above on the forced decay,
/// at least the order on the oscillator) with a fresh Jacobian
/// every step (`jacobian_max_age` = 1: Rodas4P and Rodas5P are not W-methods). The forced
/// decay is non-autonomous, so it also checks their ∂f/∂t terms (γ_i h f_t).
#[test]
fn new_rosenbrock_methods_converge_at_their_order() {
    let fresh = |m: Method, h: f64| IntegratorOptions {
        jacobian_max_age: 1,
        ..fixed(m, h)
    };
    for (method, p_expected, hs_decay, hs_osc) in [
        (
            Method::Ros34prw,
            3.0,
            [0.2, 0.1, 0.05, 0.025],
            [0.05, 0.025, 0.0125, 0.00625],
        ),
        (
            Method::Rodas4p,
            4.0,
            [0.4, 0.2, 0.1, 0.05],
            [0.1, 0.05, 0.025, 0.0125],
        ),
        (
            Method::Rodas5p,
            5.0,
            [0.8, 0.4, 0.2, 0.1],
            [0.2, 0.1, 0.05, 0.025],
        ),
    ] {
        let p = order_on_forced_decay(|h| fresh(method, h), &hs_decay);
        assert!((p - p_expected).abs() < 0.3, "{method:?} slope {p}");
        let p = order_on_oscillator(|h| fresh(method, h), &hs_osc);
        // On a linear constant-coefficient problem only R(z) ≈ e^z matters, which may be
        // accurate beyond the method's order (Rodas5P: slope 5.7 here): at least the order.
        assert!(p > p_expected - 0.3, "{method:?} oscillator slope {p}");
    }
}

/// The oscillator with a deliberately wrong Jacobian (half the true one): a W-method keeps
/// its order for any W, which is what lets ROS34PW2 reuse stale Jacobians.
struct WrongJacobian(Oscillator);

impl OdeSystem for WrongJacobian {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.0.rhs(t, x, dx)
    }
    fn jacobian(&self, _t: f64, _x: &[f64], _fx: &[f64], jac: &mut [f64], _s: &mut [f64]) -> u64 {
        let w2 = self.0.omega * self.0.omega;
        jac.copy_from_slice(&[0.0, 0.5, -0.5 * w2, 0.0]);
        0
    }
}

/// Both W-methods keep order 3 with it; Rodas4P, not a W-method, drops to order 1 with the
/// same W (slope 0.91).
#[test]
fn rosenbrock_w_keeps_order_three_with_a_wrong_jacobian() {
    let sys = WrongJacobian(Oscillator { omega: 2.0 });
    let hs = [0.05, 0.025, 0.0125, 0.00625];
    let order = |method: Method| {
        let errs: Vec<f64> = hs
            .iter()
            .map(|&h| {
                let (x, _) = run(&sys, &[1.0, 0.0], 5.0, &fixed(method, h));
                (x[0] - sys.0.exact([1.0, 0.0], 5.0)[0]).abs()
            })
            .collect();
        let p = slope(&hs, &errs);
        eprintln!("{method:?} with W = J/2: errors {errs:?} slope {p:.3}");
        p
    };
    for method in [Method::Ros34pw2, Method::Ros34prw] {
        let p = order(method);
        assert!((p - 3.0).abs() < 0.3, "{method:?} slope {p}");
    }
    let p = order(Method::Rodas4p);
    assert!((p - 1.0).abs() < 0.3, "rodas4p with a wrong W: slope {p}");
}

/// Global error after 8 periods of the oscillator for rtol = atol = 1e-4 … 1e-10: it must fall
/// with the tolerance (each factor 100 in tolerance: at least a factor 10 in error) and stay
/// within 1000·tol (a global error accumulates local errors over ~8 periods; DOPRI5's is
/// typically 10-100·tol here).
#[test]
fn global_error_shrinks_with_the_tolerance() {
    let osc = Oscillator { omega: 2.0 };
    let t_end = 8.0 * std::f64::consts::PI;
    for method in Method::ALL {
        let tols: &[f64] = if method == Method::Dopri5 {
            &[1e-4, 1e-6, 1e-8, 1e-10]
        } else {
            &[1e-4, 1e-6, 1e-8]
        };
        let mut prev = f64::INFINITY;
        for &tol in tols {
            let o = IntegratorOptions {
                rtol: tol,
                atol: tol,
                ..IntegratorOptions::with_method(method)
            };
            let (x, it) = run(&osc, &[1.0, 0.0], t_end, &o);
            let e = osc.exact([1.0, 0.0], t_end);
            let err = (x[0] - e[0]).abs().max((x[1] - e[1]).abs() / osc.omega);
            eprintln!("{method:?} tol {tol:e}: error {err:.3e}, {:?}", it.stats());
            assert!(err < 1000.0 * tol, "{method:?} tol {tol}: error {err}");
            assert!(
                err < prev / 10.0,
                "{method:?} tol {tol}: error {err} vs {prev}"
            );
            prev = err;
        }
    }
}
