//! The landing (paper Fig. 18-21).

use super::run;
use kitevtol_core::scenario::{Scenario, ScenarioOptions};

#[test]
fn default_landing_succeeds() {
    let r = run(Scenario::Landing, &ScenarioOptions::default(), 50);
    assert!(r.verdict.success(), "{:?}", r.verdict);
}
