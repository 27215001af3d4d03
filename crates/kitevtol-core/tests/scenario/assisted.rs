//! The drone-assisted launch (paper Fig. 10-14).

use super::run;
use kitevtol_core::scenario::{Scenario, ScenarioOptions};

#[test]
fn default_assisted_launch_succeeds() {
    let r = run(Scenario::AssistedLaunch, &ScenarioOptions::default(), 50);
    assert!(r.verdict.success(), "{:?}", r.verdict);
}
