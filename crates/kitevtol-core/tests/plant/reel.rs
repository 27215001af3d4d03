//! Reel-out at an imposed speed (winch speed loop, eq. 22-23): the tether length follows
//! l_t = r_w θ_w, the rest lengths grow with it, and the parked kite stays aloft.

use super::support::{plant, rk4};
use kitevtol_core::SystemConfig;
use kitevtol_core::model::{PlantOptions, WinchInput, parked_state};

#[test]
fn reel_out_at_one_metre_per_second() {
    let cfg = SystemConfig::default();
    let mut p = plant(&cfg, 6, PlantOptions::default(), 10.0);
    let mut x = parked_state(&p, 100.0).unwrap().state;
    p.inputs.winch = WinchInput::DriveSpeed(1.0);
    let mut speeds = Vec::new();
    rk4(&p, 0.0, &mut x, 2e-4, 25_000, |t, x| {
        if (t * 1e4).round() as i64 % 5000 == 0 {
            speeds.push(p.outputs(t, x).reel_speed);
        }
    });
    let o = p.outputs(5.0, &x);
    eprintln!(
        "reel speeds every 0.5 s: {speeds:?}; l = {} m, T = {} N, beta = {} deg",
        o.tether_length,
        o.tether_force,
        o.elevation.to_degrees()
    );
    // The speed loop: acceleration limited to 4 m/s² up to 0.8 m/s (where k_ω · 0.2 m/s =
    // 4 m/s²: 0.2 s, 0.08 m), then a first-order lag of 1/k_ω = 0.05 s (0.01 m behind): the
    // speed is 1 m/s to 1e-9 from 1.5 s on (the loop cancels the tether torque exactly) and
    // the length grew by 5 − 0.12 − 0.01 = 4.87 m.
    for v in &speeds[2..] {
        assert!((v - 1.0).abs() < 1e-9, "{speeds:?}");
    }
    assert!(
        (o.tether_length - 104.87).abs() < 1e-3,
        "{}",
        o.tether_length
    );
    // Reeling out lowers the apparent wind: the tether force drops (336 N parked, 40 N
    // measured after 5 s while the kite still adjusts) but stays positive and the kite stays
    // aloft (64° measured; docs/analysis.md equilibria exist for v_ro = 1 m/s at 10 m/s).
    assert!(o.tether_force > 10.0 && o.elevation > 50f64.to_radians());
}
