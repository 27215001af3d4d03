//! The landing (paper Fig. 18-21).

use super::run;
use kitevtol_core::scenario::{Failure, Phase, Scenario, ScenarioOptions};

#[test]
fn default_landing_reaches_the_minimal_tether_length() {
    let r = run(Scenario::Landing, &ScenarioOptions::default(), 50);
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
    // From the parked length (97.4 m for h_p = 100 m) to 10 m, at the nominal 1 m/s or
    // faster when the force controller reels in harder (tension low, eq. 64): between
    // 87.4/2 and 87.4/1 s (+ the 5 s hold and the winch's ramp). Measured 74.3 s.
    let reel = r.verdict.t - 5.0;
    assert!(reel > 87.4 / 2.0 && reel < 87.4 + 2.0, "{reel}");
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
