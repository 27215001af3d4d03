//! The paper's launch and landing scenarios (section V, docs/scenarios.md), each a phase
//! machine over the plant and the controllers of [`crate::control`], run to a [`Verdict`]:
//!
//! * [`Scenario::AssistedLaunch`]: the drone lifts off with the kite on its link, tows it
//!   along the planned path (eq. 25-38) while the winch pays out the tether under length
//!   control (eq. 61-63), releases it at w5; the kite parks under heading control (eq. 45-60)
//!   and the drone flies back and lands.
//! * [`Scenario::MastLaunch`]: the kite on its mast at β_0 is let go when its lift carries its
//!   weight and climbs on a force-controlled reel-out (eq. 64) to the target altitude, then
//!   parks.
//! * [`Scenario::Landing`]: the parked kite is reeled in under force control (eq. 64) to the
//!   minimal tether length.

mod assisted_launch;
mod kite_control;
mod landing;
mod mast_launch;
pub mod metrics;
mod mission;
pub mod options;
mod parking;
pub mod phase;
mod runner;
pub mod series;
pub mod verdict;

use serde::{Deserialize, Serialize};

pub use metrics::Metrics;
pub use options::{Resolved, ScenarioOptions};
pub use phase::Phase;
pub use runner::{ScenarioResult, run_scenario, run_scenario_observed};
pub use series::Series;
pub use verdict::{Failure, Verdict};

/// The scenarios.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scenario {
    /// Drone-assisted launch (paper Fig. 10-14).
    AssistedLaunch,
    /// Launch from a mast by a force-controlled reel-out (paper Fig. 15-17).
    MastLaunch,
    /// Landing by a force-controlled reel-in (paper Fig. 18-21).
    Landing,
}

impl Scenario {
    /// Every scenario.
    pub const ALL: [Scenario; 3] = [
        Scenario::AssistedLaunch,
        Scenario::MastLaunch,
        Scenario::Landing,
    ];

    /// The name as the command line spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Scenario::AssistedLaunch => "assisted-launch",
            Scenario::MastLaunch => "mast-launch",
            Scenario::Landing => "landing",
        }
    }

    /// The scenario of a name; `-` and `_` are the same.
    pub fn from_name(name: &str) -> crate::Result<Self> {
        let key = name.replace('_', "-");
        Scenario::ALL
            .into_iter()
            .find(|s| s.name() == key)
            .ok_or_else(|| {
                crate::Error::config(
                    "scenario",
                    name,
                    "one of assisted-launch, mast-launch, landing",
                )
            })
    }

    /// The paper's W20 for it [m/s].
    pub fn default_w20(&self) -> f64 {
        match self {
            Scenario::AssistedLaunch => 5.0,
            Scenario::MastLaunch => 8.0,
            Scenario::Landing => 7.0,
        }
    }
}
