//! A tether hanging without wind between the winch and a kite held by the mast matches the
//! catenary (the particles in static equilibrium, found by the plant's solver).

use super::support::plant;
use kitevtol_core::SystemConfig;
use kitevtol_core::model::PlantOptions;
use kitevtol_core::model::equilibrium::mast_state;
use nalgebra::Vector3;

/// Catenary through (0, 0) and (d, h) with length `len`: (a, x_v) of z = a cosh((x − x_v)/a) + c.
fn catenary(d: f64, h: f64, len: f64) -> (f64, f64) {
    let target = (len * len - h * h).sqrt();
    let (mut lo, mut hi) = (1e-3f64, 1e6f64); // 2a sinh(d/2a) falls from ∞ to d as a grows
    for _ in 0..200 {
        let a = (lo * hi).sqrt();
        if 2.0 * a * (d / (2.0 * a)).sinh() > target {
            lo = a
        } else {
            hi = a
        }
    }
    let a = (lo * hi).sqrt();
    (a, 0.5 * d - a * (h / len).atanh())
}

/// Largest distance [m] between the particles and the catenary points at the same
/// unstretched arc length, for `segments` segments.
fn max_error(segments: usize) -> f64 {
    let cfg = SystemConfig::default();
    let p = plant(&cfg, segments, PlantOptions::default(), 0.0);
    let (len, d, h) = (102.0, 60.0, 80.0);
    let (s, _) = mast_state(&p, len, &Vector3::new(d, 0.0, h)).unwrap();
    assert!(s.residual <= 1e-6);
    let (a, xv) = catenary(d, h, len);
    let lay = p.layout();
    (0..lay.kcu())
        .map(|k| {
            let arc = (k + 1) as f64 * len / segments as f64;
            let x = xv + a * (arc / a + (-xv / a).sinh()).asinh();
            let z = a * (((x - xv) / a).cosh() - (xv / a).cosh());
            (lay.position(&s.state, k) - Vector3::new(x, 0.0, z)).norm()
        })
        .fold(0.0, f64::max)
}

#[test]
fn hanging_tether_is_a_catenary() {
    let (e10, e30) = (max_error(10), max_error(30));
    eprintln!("catenary: max error {e10:.4e} m (10 segments), {e30:.4e} m (30 segments)");
    // Lumping the mass into particles is second-order accurate: the error falls like 1/n²
    // (ratio 9 from 10 to 30 segments), plus the elastic stretch (T/EA ≈ 1e-5, about 1 mm)
    // that the inextensible catenary lacks. We measure 6.0 cm and 0.93 cm (ratio 6.4) on a
    // span that sags by metres; we accept < 2 cm and a ratio > 5.
    assert!(e30 < 0.02, "{e30}");
    assert!(e10 / e30 > 5.0, "{e10} {e30}");
}
