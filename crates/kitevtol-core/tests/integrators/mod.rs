//! Integrators against problems with known answers: convergence order, tolerance
//! proportionality, stiffness, events, the control-loop driver and error reporting.

mod accuracy;
mod driver;
mod stiff;

use kitevtol_core::integrate::{Events, Integrator, IntegratorOptions, Method, OdeSystem};

/// Integrates `sys` from (0, x0) to t_end and returns the final state.
pub fn run<S: OdeSystem>(
    sys: &S,
    x0: &[f64],
    t_end: f64,
    o: &IntegratorOptions,
) -> (Vec<f64>, Integrator) {
    let mut it = Integrator::new(o, sys.dim()).unwrap();
    let mut ev = Events::none();
    it.reset(0.0, x0, &mut ev).unwrap();
    it.advance_to(sys, t_end, &mut ev).unwrap();
    (it.x().to_vec(), it)
}

/// Fixed-step options.
pub fn fixed(method: Method, h: f64) -> IntegratorOptions {
    IntegratorOptions {
        fixed_step: h,
        ..IntegratorOptions::with_method(method)
    }
}

/// Least-squares slope of log(err) against log(h).
pub fn slope(h: &[f64], err: &[f64]) -> f64 {
    let lx: Vec<f64> = h.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = err.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = lx.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}
