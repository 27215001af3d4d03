//! Steering and heading: positive u_s turns the kite to positive tangential heading Ψ_t
//! (docs/model.md); the parked kite is unstable in heading without control (gravity
//! turns it towards the ground, the c2 term of the turn-rate law, §5) and a simple heading
//! feedback on u_s holds it — the reason the paper parks under heading control.

use super::support::{plant, rk4};
use kitevtol_core::SystemConfig;
use kitevtol_core::model::{Plant, PlantOptions, parked_state};
use kitevtol_core::wind::UniformWind;

/// Integrates `seconds` at 50 Hz control samples, steering with `law(outputs heading, rate)`;
/// returns the headings at every sample.
fn fly(
    p: &mut Plant<UniformWind>,
    x: &mut [f64],
    seconds: f64,
    law: impl Fn(f64, f64) -> f64,
) -> Vec<f64> {
    let (dt, h) = (0.02, 2e-4);
    let mut headings = Vec::new();
    let mut last = p.outputs(0.0, x).heading;
    for k in 0..(seconds / dt) as usize {
        let t = k as f64 * dt;
        let psi = p.outputs(t, x).heading;
        p.inputs.kite.steering = law(psi, (psi - last) / dt);
        last = psi;
        headings.push(psi);
        rk4(&*p, t, x, h, (dt / h).round() as usize, |_, _| {});
    }
    headings
}

#[test]
fn steering_sign_heading_instability_and_feedback() {
    let cfg = SystemConfig::default();
    let mut p = plant(&cfg, 6, PlantOptions::default(), 10.0);
    let eq = parked_state(&p, 100.0).unwrap().state;
    // Positive steering: positive turn rate.
    let mut x = eq.clone();
    let psi = fly(&mut p, &mut x, 1.0, |_, _| 0.2);
    eprintln!(
        "u_s = 0.2 for 1 s: heading {:.2} deg",
        psi.last().unwrap().to_degrees()
    );
    assert!(*psi.last().unwrap() > 5f64.to_radians());
    // Open loop, a small lateral kick grows.
    let lay = p.layout();
    let mut kicked = eq.clone();
    for i in lay.kcu()..lay.drone() {
        kicked[lay.vel(i) + 1] += 0.2;
    }
    let mut x = kicked.clone();
    let open = fly(&mut p, &mut x, 30.0, |_, _| 0.0);
    let windows: Vec<f64> = open
        .chunks(100)
        .map(|c| c.iter().fold(0.0f64, |m, a| m.max(a.abs())).to_degrees())
        .collect();
    eprintln!("open-loop |heading| max per 2 s: {windows:?}");
    let mut x = kicked.clone();
    let closed = fly(&mut p, &mut x, 10.0, |psi, rate| {
        (-2.0 * psi - 0.5 * rate).clamp(-1.0, 1.0)
    });
    let worst = |v: &[f64]| v[v.len() - 50..].iter().fold(0.0f64, |m, a| m.max(a.abs()));
    eprintln!(
        "heading after a 0.2 m/s lateral kick, last second: open loop {:.2} deg, P-D feedback {:.3} deg",
        worst(&open).to_degrees(),
        worst(&closed).to_degrees()
    );
    // Measured: the open-loop heading grows by ≈ 1.56× every 2 s (0.7° → 147° in 30 s; an
    // e-folding time of ≈ 4.5 s), while Ψ_t-feedback u_s = −2 Ψ_t − 0.5 Ψ̇_t keeps it at 0.003°.
    assert!(
        windows.windows(2).take(10).all(|w| w[1] > 1.3 * w[0]),
        "{windows:?}"
    );
    assert!(worst(&open) > 90f64.to_radians());
    assert!(worst(&closed) < 0.1f64.to_radians());
}
