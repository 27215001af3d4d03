//! Momentum balance of the kite-drone link: it adds equal and opposite forces along the line
//! (no net force, no net moment), it never pushes, and detached it does nothing.

use super::support::plant;
use kitevtol_core::SystemConfig;
use kitevtol_core::integrate::OdeSystem;
use kitevtol_core::model::{PlantOptions, parked_state};
use nalgebra::Vector3;

#[test]
fn link_forces_balance() {
    let cfg = SystemConfig::default();
    let mut p = plant(&cfg, 6, PlantOptions::default(), 10.0);
    let mut x = parked_state(&p, 100.0).unwrap().state;
    let lay = p.layout();
    let (b, d) = (lay.top(), lay.drone());
    // Drone 5.3 m beyond the top particle along the tether direction, moving away at 0.5 m/s.
    let pb = lay.position(&x, b);
    let dir = pb.normalize();
    for c in 0..3 {
        x[lay.pos(d) + c] = pb[c] + 5.3 * dir[c];
        x[lay.vel(d) + c] = 0.5 * dir[c];
    }
    let mut mass = vec![0.0; lay.points()];
    p.params.masses(p.tether_length(&x), &mut mass);
    let momentum_rate = |p: &kitevtol_core::model::Plant<_>, x: &[f64]| {
        let mut dx = vec![0.0; lay.dim()];
        p.rhs(0.0, x, &mut dx);
        let mut f = vec![Vector3::zeros(); lay.points()];
        for (i, fi) in f.iter_mut().enumerate() {
            *fi = lay.velocity(&dx, i) * mass[i];
        }
        f
    };
    let detached = momentum_rate(&p, &x);
    p.inputs.link_attached = true;
    let attached = momentum_rate(&p, &x);
    let out = p.outputs(0.0, &x);
    // Link force: k (e − l_s) + d ė with e = 5.3 m, l_s = 5 m, ė = 0.5 m/s (μ = 1).
    let link = p.params.options.link;
    let want = link.stiffness * 0.3 + link.damping * 0.5;
    assert!(
        (out.link_tension - want).abs() < 1e-9 * want,
        "{}",
        out.link_tension
    );
    let (mut net, mut moment) = (Vector3::zeros(), Vector3::zeros());
    for i in 0..lay.points() {
        let df = attached[i] - detached[i];
        net += df;
        moment += lay.position(&x, i).cross(&df);
        if i != b && i != d {
            assert!(df.norm() < 1e-9, "link touched point {i}");
        }
    }
    // Equal and opposite along the line: no net force and no net moment (relative to the
    // 2000 N link force, up to rounding of m·(F/m)).
    assert!(net.norm() < 1e-9 * want, "{net}");
    assert!(moment.norm() < 1e-9 * want * 100.0, "{moment}");
    // The force on the kite points towards the drone.
    assert!((out.link_force.normalize() - dir).norm() < 1e-12);
    // Slack line: no force even when the drone closes fast.
    for c in 0..3 {
        x[lay.pos(d) + c] = pb[c] + 4.0 * dir[c];
        x[lay.vel(d) + c] = -5.0 * dir[c];
    }
    assert_eq!(p.outputs(0.0, &x).link_tension, 0.0);
}
