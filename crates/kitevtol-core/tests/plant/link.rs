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

/// A hovering drone pulling on the parked kite through the link: the system settles and the
/// link carries exactly what the drone's thrust leaves after its weight (momentum balance of
/// the drone at rest), and the kite's tether force rises by the pull.
#[test]
fn drone_pulls_the_parked_kite_through_the_link() {
    let cfg = SystemConfig::default();
    let mut p = plant(&cfg, 6, PlantOptions::default(), 10.0);
    let mut x = parked_state(&p, 100.0).unwrap().state;
    let lay = p.layout();
    let (b, d) = (lay.top(), lay.drone());
    let parked_force = p.outputs(0.0, &x).tether_force;
    let pb = lay.position(&x, b);
    let dir = pb.normalize();
    for c in 0..3 {
        x[lay.pos(d) + c] = pb[c] + 5.0 * dir[c];
    }
    let weight = Vector3::new(0.0, 0.0, p.params.drone_mass * 9.81);
    let pull = 60.0;
    p.inputs.link_attached = true;
    p.inputs.thrust = weight + dir * pull;
    super::support::rk4(&p, 0.0, &mut x, 2e-4, 150_000, |_, _| {});
    let o = p.outputs(30.0, &x);
    let v = lay.velocity(&x, d).norm();
    let drag = 0.5
        * 1.225
        * p.params.options.drone_drag_area
        * (Vector3::new(10.0, 0.0, 0.0) - lay.velocity(&x, d)).norm();
    eprintln!(
        "tow: drone speed {v:.2e} m/s, link {:.2} N, tether {:.1} N (parked {parked_force:.1} N)",
        o.link_tension, o.tether_force
    );
    // Settled (measured 3.4 mm/s after 30 s, decaying with a ≈ 9 s time constant, so the
    // drone's m a is ≈ 2e-3 N): its forces balance, thrust − weight + drag = link force (the
    // drag of 0.1 m² in 10 m/s, 6 N, adds to the 60 N pull: 62.2 N measured), to 1 %.
    let d_force =
        p.inputs.thrust - weight + (Vector3::new(10.0, 0.0, 0.0) - lay.velocity(&x, d)) * drag;
    assert!(v < 1e-2, "{v}");
    assert!(
        (o.link_force - d_force).norm() < 1e-2 * d_force.norm(),
        "{} vs {}",
        o.link_force,
        d_force
    );
    // The kite passes the pull on to the tether.
    assert!(
        o.tether_force > parked_force + 0.5 * pull,
        "{} {parked_force}",
        o.tether_force
    );
}
