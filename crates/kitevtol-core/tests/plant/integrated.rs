//! The real plant through the shipped stiff integrator: the second-order reduction
//! (`Plant::second_order_dim`) is consistent with the state layout and changes nothing but
//! rounding, and the default tolerance tracks a tight DOPRI5 reference.

use super::support::plant;
use kitevtol_core::SystemConfig;
use kitevtol_core::integrate::{Events, Integrator, IntegratorOptions, Method, OdeSystem};
use kitevtol_core::model::{Plant, PlantOptions, WinchInput, parked_state};
use kitevtol_core::wind::UniformWind;

/// The plant with its second-order structure hidden (the integrator's full-size solve).
struct Full<'a>(&'a Plant<UniformWind>);

impl OdeSystem for Full<'_> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.0.rhs(t, x, dx)
    }
}

/// Reels out at 1 m/s from the parked state (100 m, 10 m/s uniform wind) for `seconds`
/// in a 20 Hz zero-order-hold loop; returns the final state.
fn reel_out(sys: &dyn OdeSystem, x0: &[f64], o: &IntegratorOptions, seconds: f64) -> Vec<f64> {
    let mut it = Integrator::new(o, sys.dim()).unwrap();
    let mut ev = Events::none();
    it.reset(0.0, x0, &mut ev).unwrap();
    for k in 0..(seconds * 20.0).round() as usize {
        it.inputs_changed();
        it.advance_to(sys, (k + 1) as f64 * 0.05, &mut ev).unwrap();
    }
    it.x().to_vec()
}

fn setup() -> (Plant<UniformWind>, Vec<f64>) {
    let mut p = plant(&SystemConfig::default(), 6, PlantOptions::default(), 10.0);
    let x0 = parked_state(&p, 100.0).unwrap().state;
    p.inputs.winch = WinchInput::DriveSpeed(1.0);
    (p, x0)
}

#[test]
fn second_order_dim_matches_the_layout() {
    let (p, x0) = setup();
    let lay = p.layout();
    let nq = p.second_order_dim();
    assert_eq!(nq, 3 * lay.points());
    assert_eq!(nq, lay.vel(0));
    assert!(2 * nq <= p.dim());
    // dx[i] = x[n_q + i] exactly (bitwise), also away from equilibrium.
    let mut x = x0.clone();
    for (i, v) in x.iter_mut().enumerate() {
        *v += 0.01 * ((i * 7 % 13) as f64 - 6.0);
    }
    let mut dx = vec![0.0; p.dim()];
    p.rhs(0.3, &x, &mut dx);
    for i in 0..nq {
        assert_eq!(dx[i].to_bits(), x[nq + i].to_bits(), "component {i}");
    }
}

#[test]
fn reduced_solve_follows_the_full_solve_and_the_reference() {
    let (p, x0) = setup();
    let lay = p.layout();
    let top = |x: &[f64]| lay.position(x, lay.top());
    let o = IntegratorOptions::default();
    let reduced = reel_out(&p, &x0, &o, 3.0);
    let full = reel_out(&Full(&p), &x0, &o, 3.0);
    let tight = IntegratorOptions {
        rtol: 1e-10,
        atol: 1e-10,
        ..IntegratorOptions::with_method(Method::Dopri5)
    };
    let reference = reel_out(&p, &x0, &tight, 3.0);
    let d_red = (top(&reduced) - top(&full)).norm();
    let e_def = (top(&reduced) - top(&reference)).norm();
    eprintln!(
        "kite after 3 s reel-out: reduced vs full {d_red:.2e} m, default vs DOPRI5 1e-10 {e_def:.2e} m"
    );
    // The reduction is the same linear algebra reordered, so only rounding differs; with
    // adaptive steps a rounding difference can flip a step-size decision (keep h or not),
    // which moves the result by a fraction of the local error. Measured 4.9e-6 m, 100× below
    // the run's own error against the reference: bound it by 2e-5 m and 10 % of that error.
    assert!(d_red < 2e-5 && d_red < 0.1 * e_def, "{d_red} vs {e_def}");
    // At rtol = atol = 1e-3 the kite position stays within 1 cm of the reference over 3 s of
    // reel-out (the integrator's own plant-like tests: ~2e-4 m per simulated second).
    assert!(e_def < 1e-2, "{e_def}");
    assert!((p.tether_length(&reduced) - p.tether_length(&reference)).abs() < 1e-3);
}
