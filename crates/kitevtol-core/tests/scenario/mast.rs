//! The mast launch (paper Fig. 15-17).

use super::run;
use kitevtol_core::scenario::{Scenario, ScenarioOptions};

#[test]
fn default_mast_launch_succeeds() {
    let r = run(Scenario::MastLaunch, &ScenarioOptions::default(), 50);
    assert!(r.verdict.success(), "{:?}", r.verdict);
}
