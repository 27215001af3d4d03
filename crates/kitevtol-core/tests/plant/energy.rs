//! With damping and aerodynamics off, the mechanical energy is conserved, to an error that
//! falls with the integrator's step (RK4: like h⁴).

use super::support::{plant, rk4};
use kitevtol_core::SystemConfig;
use kitevtol_core::model::{PlantOptions, parked_state};

/// Largest |E(t) − E(0)| over 1.5 s of swinging (later, slack tether particles near the
/// winch fall onto the dissipative ground) from the parked pose with random velocities.
fn energy_drift(h: f64) -> (f64, f64) {
    let mut cfg = SystemConfig::default();
    let p0 = plant(&cfg, 6, PlantOptions::default(), 10.0);
    let mut x = parked_state(&p0, 100.0).unwrap().state;
    cfg.tether.damping = 0.0;
    let options = PlantOptions {
        aerodynamics: false,
        ..PlantOptions::default()
    };
    let p = plant(&cfg, 6, options, 10.0);
    let lay = p.layout();
    // Deterministic pseudo-random velocities in [−1, 1] m/s on the tether and kite points
    // (the drone rests on the ground, where nothing moves it: no work done there).
    let mut seed = 12345u64;
    for i in 0..lay.drone() {
        for c in 0..3 {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            x[lay.vel(i) + c] = ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0;
        }
    }
    let e0 = p.mechanical_energy(&x);
    let mut worst = 0.0f64;
    rk4(&p, 0.0, &mut x, h, (1.5 / h).round() as usize, |_, x| {
        worst = worst.max((p.mechanical_energy(x) - e0).abs());
        // Nothing but the resting drone may touch the (dissipative) ground.
        assert!((0..lay.drone()).all(|i| x[lay.pos(i) + 2] > 0.0));
    });
    (worst, e0)
}

#[test]
fn energy_is_conserved_without_damping_and_air() {
    let (coarse, e0) = energy_drift(2e-4);
    let (fine, _) = energy_drift(1e-4);
    eprintln!("energy: E0 = {e0:.3} J, drift {coarse:.3e} J (h = 2e-4), {fine:.3e} J (h = 1e-4)");
    // The kite falls from 72° elevation without air, a tether-and-spring pendulum holding
    // 14 kJ. We measure 2.3e-5 J and 2.9e-6 J: a ratio of 7.9 for half the step, order ≈ 3
    // rather than RK4's 4 because segments slacken and tighten (a kink in the force). We
    // accept < 1e-3 J and a ratio > 6: the error is the integrator's and vanishes with it.
    assert!(coarse < 1e-3, "{coarse}");
    assert!(coarse / fine > 6.0, "{coarse} / {fine}");
}
