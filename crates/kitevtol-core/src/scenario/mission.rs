//! What a scenario is to the runner: the [`Mission`] a scenario's phase machine implements
//! and the [`Start`] it begins from (the missions and the runner both use these; the runner
//! dispatches to the missions).

use super::phase::Phase;
use super::series::Commands;
use crate::control::LaunchPath;
use crate::model::{Mast, PlantInputs, PlantOutputs};
use nalgebra::Vector3;

/// Height of the drone [m] below which it is on the ground (its ground contact sinks it by
/// about g/k = 1 cm at rest).
pub(super) const DRONE_ON_GROUND: f64 = 0.05;

/// What a scenario does at each control sample (its phase machine and controllers).
pub(super) trait Mission {
    /// The current phase.
    fn phase(&self) -> Phase;
    /// Sets the plant's inputs for the sample [t, t + dt) from the outputs `y` at t and
    /// returns what was commanded.
    fn control(&mut self, t: f64, dt: f64, y: &PlantOutputs, inputs: &mut PlantInputs) -> Commands;
    /// Called with the outputs at the end of each sample: the goal's message once reached.
    fn goal(&mut self, t: f64, y: &PlantOutputs) -> Option<String>;
    /// Whether an elevation past 90° fails the run now (not while the drone tows the kite
    /// up from above the winch); always, unless the mission says otherwise.
    fn overshoot_counts(&self) -> bool {
        true
    }
    /// Whether the drone may be on the ground now (before lift-off and after landing);
    /// always for a mission that does not fly it.
    fn drone_may_touch_ground(&self) -> bool {
        true
    }
    /// Time [s] and kite altitude [m] of the release, once it happened (none without a
    /// drone).
    fn release(&self) -> Option<(f64, f64)> {
        None
    }
    /// Whether reaching the minimal tether length is the goal (the landing).
    fn ends_at_min_length(&self) -> bool {
        false
    }
}

/// The start of a scenario: the state, the mast if the kite starts on one, and the mission.
pub(super) struct Start {
    /// Initial state.
    pub x0: Vec<f64>,
    /// The mast holding the kite, if it starts on one.
    pub mast: Option<Mast>,
    /// The phase machine and its controllers.
    pub mission: Box<dyn Mission>,
    /// Tether length of the minimal-length event [m].
    pub min_tether_length: f64,
    /// The planned path, relative to `path_origin`.
    pub path: Option<LaunchPath>,
    /// Where the path's w1 lies in W [m].
    pub path_origin: Vector3<f64>,
    /// The mast holds the kite at the start.
    pub mast_attached: bool,
    /// The link joins kite and drone at the start.
    pub link_attached: bool,
}
