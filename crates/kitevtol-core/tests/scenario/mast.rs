//! The mast launch (paper Fig. 15-17).

use super::run;
use kitevtol_core::Error;
use kitevtol_core::scenario::{Failure, Phase, Scenario, ScenarioOptions};

#[test]
fn default_mast_launch_climbs_and_parks() {
    let r = run(Scenario::MastLaunch, &ScenarioOptions::default(), 50);
    assert!(r.verdict.success(), "{:?}", r.verdict);
    let phases: Vec<Phase> = r.phases.iter().map(|p| p.0).collect();
    assert_eq!(phases, [Phase::OnMast, Phase::ReelOut, Phase::Parking]);
    // Let go after the 1 s settling: at W20 = 8 m/s the lift carries the weight at once.
    assert_eq!(r.phases[1].1, 1.0);
    // The reel-out stops when the kite top reaches 100 m; it parks within a few metres of it
    // (the tether is held, the kite finds its elevation: measured 101.4 m).
    let z = r.metrics.final_altitude;
    assert!((z - 100.0).abs() < 10.0, "{z}");
    assert!(r.metrics.max_elevation < std::f64::consts::FRAC_PI_2);
    // 90 m of climb at v̄_ro = 1 m/s or a bit less (the force controller slows down when the
    // tension is low): the reel-out takes 90-150 s (measured 105 s).
    let reel_out = r.phases[2].1 - r.phases[1].1;
    assert!(reel_out > 85.0 && reel_out < 150.0, "{reel_out}");
}

#[test]
fn hopeless_mast_launch_is_a_failure_verdict() {
    let options = ScenarioOptions {
        w20: Some(4.0),
        ..ScenarioOptions::default()
    };
    let r = run(Scenario::MastLaunch, &options, 50);
    assert!(!r.verdict.success());
    assert_eq!(
        r.verdict.failure,
        Some(Failure::KiteHitGround),
        "{:?}",
        r.verdict
    );
    assert!(r.verdict.t > 1.0 && r.verdict.t < 60.0, "{}", r.verdict.t);
}

#[test]
fn options_name_the_field_they_get_wrong() {
    let field =
        |scenario: Scenario, json: &str| match ScenarioOptions::from_json_str(scenario, json) {
            Err(Error::Config { field, .. }) => field,
            other => panic!("{json}: expected a config error, got {other:?}"),
        };
    assert_eq!(
        field(Scenario::Landing, r#"{"path_angle": 1.0}"#),
        "path_angle"
    );
    assert_eq!(
        field(Scenario::Landing, r#"{"reel_speed": 1.0}"#),
        "reel_speed"
    );
    assert_eq!(field(Scenario::MastLaunch, r#"{"w20": -1}"#), "w20");
    assert_eq!(
        field(Scenario::AssistedLaunch, r#"{"path_angle": 1.6}"#),
        "path_angle"
    );
    assert_eq!(
        field(Scenario::AssistedLaunch, r#"{"output_rate": 7}"#),
        "output_rate"
    );
    // An unknown field at the top level: serde names it in the message.
    match ScenarioOptions::from_json_str(Scenario::MastLaunch, r#"{"nonsense": 1}"#) {
        Err(Error::Config { value, .. }) => assert!(value.contains("nonsense"), "{value}"),
        other => panic!("expected a config error, got {other:?}"),
    }
    assert_eq!(
        Scenario::from_name("mast_launch").unwrap(),
        Scenario::MastLaunch
    );
    assert!(Scenario::from_name("loop").is_err());
}
