//! The landing (paper Fig. 18-21).

use super::run;
use kitevtol_core::scenario::{Failure, Phase, Scenario, ScenarioOptions};

/// At W20 = 7 m/s the parked kite reeled in at the default 1 m/s climbs to the zenith
/// (largest elevation in the x_W z_W plane 90.1° at seed 0, 90.0-90.2° over seeds 0-2 and at
/// W20 = 10 m/s, docs/scenarios.md), so the runs end either way at the 90° edge; at 0.5 m/s
/// it stays 1.4° below it and lands.
fn slow_landing() -> ScenarioOptions {
    ScenarioOptions {
        reel_speed: Some(-0.5),
        ..ScenarioOptions::default()
    }
}

#[test]
fn slow_landing_reaches_the_minimal_tether_length() {
    let r = run(Scenario::Landing, &slow_landing(), 50);
    assert!(r.verdict.success(), "{:?}", r.verdict);
    let s = &r.series;
    // The minimal-length event is located on the dense output: the last sample holds 10 m to
    // the integrator's accuracy.
    let l_end = *s.tether_length.last().unwrap();
    assert!((l_end - 10.0).abs() < 1e-6, "{l_end}");
    assert_eq!(
        r.phases.iter().map(|p| p.0).collect::<Vec<_>>(),
        [Phase::Parked, Phase::ReelIn]
    );
    assert_eq!(r.phases[1].1, 5.0);
    // From the parked length (97.4 m for h_p = 100 m) to 10 m, at the nominal 0.5 m/s or
    // faster when the force controller reels in harder (tension low, eq. 64): between
    // 87.4/1 and 87.4/0.5 s (+ the 5 s hold and the winch's ramp). Measured 105.5 s.
    let reel = r.verdict.t - 5.0;
    assert!(reel > 87.4 && reel < 2.0 * 87.4 + 2.0, "{reel}");
    // No overshoot past the zenith, and the heading held near 0 where it is defined (below
    // 80° elevation; at the zenith the tangential heading is singular) while the tether is
    // longer than 20 m (on the last metres the kite swings in the gusts near the ground).
    assert!(r.metrics.max_elevation < std::f64::consts::FRAC_PI_2);
    let worst = (0..s.len())
        .filter(|&i| s.elevation[i] < 80f64.to_radians() && s.tether_length[i] > 20.0)
        .fold(0.0f64, |m, i| m.max(s.heading[i].abs()));
    eprintln!("worst heading {:.1}°", worst.to_degrees());
    assert!(worst < 15f64.to_radians(), "{}", worst.to_degrees());
    for (name, column) in s.scalars() {
        assert!(column.iter().all(|v| v.is_finite()), "{name}");
    }
}

#[test]
fn fast_reel_in_overshoots_the_ground_station() {
    // Paper Fig. 21: at W20 = 8 m/s, v̄_ro = −3 m/s takes the kite past 90°.
    let options = ScenarioOptions {
        w20: Some(8.0),
        reel_speed: Some(-3.0),
        ..ScenarioOptions::default()
    };
    let r = run(Scenario::Landing, &options, 50);
    assert_eq!(
        r.verdict.failure,
        Some(Failure::Overshoot),
        "{:?}",
        r.verdict
    );
    assert!(r.metrics.max_elevation > std::f64::consts::FRAC_PI_2);
    // Within the reel-in's first 20 m (measured at 12.1 s, 7.1 s into it).
    assert!(
        r.verdict.t > 5.0 && r.verdict.t < 5.0 + 20.0 / 3.0 + 2.0,
        "{}",
        r.verdict.t
    );
}

#[test]
fn landing_without_a_parking_equilibrium_is_a_failure_verdict() {
    // W20 = 4 m/s: 6.3 m/s at 100 m, below what our kite needs to park there (docs/analysis.md).
    let options = ScenarioOptions {
        w20: Some(4.0),
        ..ScenarioOptions::default()
    };
    let r = run(Scenario::Landing, &options, 50);
    assert_eq!(r.verdict.failure, Some(Failure::NoParkingEquilibrium));
    assert_eq!(r.verdict.t, 0.0);
    assert!(r.series.is_empty());
}

#[test]
fn same_seed_same_bits_other_seed_other_run() {
    let options = ScenarioOptions {
        seed: Some(7),
        time_limit: Some(20.0),
        ..ScenarioOptions::default()
    };
    let a = run(Scenario::Landing, &options, 1000);
    let b = run(Scenario::Landing, &options, 1000);
    assert_eq!(a.series, b.series);
    let other = ScenarioOptions {
        seed: Some(8),
        ..options
    };
    let c = run(Scenario::Landing, &other, 1000);
    assert_ne!(a.series.tether_force, c.series.tether_force);
}
