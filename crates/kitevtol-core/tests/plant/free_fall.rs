//! Free fall: with a slack tether, the drone detached and no air, the tether particles, the
//! drone and the centre of mass of kite + KCU fall with g.

use super::support::{plant, rk4};
use kitevtol_core::SystemConfig;
use kitevtol_core::model::{PlantOptions, parked_state};

#[test]
fn slack_system_falls_with_g() {
    let cfg = SystemConfig::default();
    let mut p = plant(&cfg, 6, PlantOptions::default(), 10.0);
    // A parked pose lifted by 200 m with the tether made 15 times longer (every segment's rest
    // length, 250 m, exceeds its span, so the tether is slack), and no air.
    let mut x = parked_state(&p, 100.0).unwrap().state;
    let lay = p.layout();
    x[lay.theta()] *= 15.0;
    for i in 0..lay.points() {
        x[lay.pos(i) + 2] += 200.0;
    }
    p.params.options.aerodynamics = false;
    let mut mass = vec![0.0; lay.points()];
    p.params.masses(p.tether_length(&x), &mut mass);
    let kite = lay.kcu()..lay.drone();
    let com_z = |x: &[f64]| {
        kite.clone()
            .map(|i| mass[i] * x[lay.pos(i) + 2])
            .sum::<f64>()
            / kite.clone().map(|i| mass[i]).sum::<f64>()
    };
    let (x0, z0) = (x.clone(), com_z(&x));
    let (h, steps) = (1e-4, 10_000);
    rk4(&p, 0.0, &mut x, h, steps, |_, _| {});
    let t = h * steps as f64;
    let g = cfg.environment.gravity;
    let drop = -0.5 * g * t * t;
    // RK4 integrates the quadratic z0 − ½ g t² exactly: only rounding remains (1e-9 m).
    for i in (0..lay.kcu()).chain([lay.drone()]) {
        for c in 0..3 {
            let want = x0[lay.pos(i) + c] + if c == 2 { drop } else { 0.0 };
            let err = x[lay.pos(i) + c] - want;
            assert!(err.abs() < 1e-9, "{} comp {c}: {err}", lay.point_name(i));
        }
        assert!((x[lay.vel(i) + 2] + g * t).abs() < 1e-9);
    }
    // The kite's springs, relieved of their parked load, vibrate; internal forces cancel in
    // the centre of mass (1e-9 m: rounding of the sum of large spring forces).
    assert!(
        (com_z(&x) - (z0 + drop)).abs() < 1e-9,
        "{}",
        com_z(&x) - (z0 + drop)
    );
}
