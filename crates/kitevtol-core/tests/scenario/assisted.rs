//! The drone-assisted launch (paper Fig. 10-14).

use super::run;
use kitevtol_core::control::LaunchPath;
use kitevtol_core::scenario::{Phase, Scenario, ScenarioOptions};

#[test]
fn default_assisted_launch_releases_the_kite_and_lands_the_drone() {
    let r = run(Scenario::AssistedLaunch, &ScenarioOptions::default(), 100);
    assert!(r.verdict.success(), "{:?}", r.verdict);
    let phases: Vec<Phase> = r.phases.iter().map(|p| p.0).collect();
    assert_eq!(
        phases,
        [
            Phase::LiftOff,
            Phase::Tow,
            Phase::Released,
            Phase::DroneLanded
        ]
    );
    // The release comes when the follower passes w5 (its target runs the 3 m look-ahead
    // ahead): not before the drone could fly the path to w5 at v_d = 1 m/s, and later by the
    // time the thrust was saturated (hedging slows the reference) and the lift-off
    // (measured 143 s with 0.1 s of saturation).
    let path = LaunchPath::new(10.0, 72f64.to_radians(), 130.0).unwrap();
    let to_w5: f64 = path.segments()[..=LaunchPath::RELEASE_SEGMENT]
        .iter()
        .map(|s| s.length())
        .sum();
    let t_r = r.metrics.release_time.unwrap();
    let sat = r.metrics.saturation_time;
    assert!(
        sat > 0.0,
        "the thrust saturates at altitude (paper Fig. 13)"
    );
    assert!(
        t_r > to_w5 - 3.0 && t_r < to_w5 + 2.0 * sat + 30.0,
        "{t_r} vs {to_w5} + {sat}"
    );
    // The kite hangs a link length and its own height below the drone, which is released
    // h_r = 130 m above its start at 13.6 m: the kite top is near 130 m then (measured 137.5).
    let z_r = r.metrics.release_altitude.unwrap();
    assert!((z_r - 130.0).abs() < 15.0, "{z_r}");
    // The drone's battery lasts the flight, and nothing hits the ground.
    assert!(r.metrics.drone_energy < r.metrics.battery_energy);
    assert!(r.metrics.min_clearance > 1.0);
}
