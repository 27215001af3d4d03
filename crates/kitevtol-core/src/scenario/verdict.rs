//! How a launch or landing ended (docs/scenarios.md): success, or failure with the reason and
//! the time. A physically hopeless case is a completed run with a failure verdict; only bad
//! input is an error.

use serde::{Deserialize, Serialize};

/// Why a run failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Failure {
    /// A kite point or the KCU reached the ground.
    KiteHitGround,
    /// The drone reached the ground before its landing phase.
    DroneHitGround,
    /// The kite's elevation passed 90°: it overshot the ground station.
    Overshoot,
    /// The tether force passed its limit.
    TetherForceLimit,
    /// The kite-drone link force passed its limit.
    LinkForceLimit,
    /// The drone's battery is empty.
    BatteryEmpty,
    /// The tether was reeled out to the drum's capacity.
    DrumFull,
    /// The scenario's start needs a parked kite and the wind has no parking equilibrium
    /// there (eq. 1-4 for the four-point kite): a hopeless case, ended at t = 0.
    NoParkingEquilibrium,
    /// The time limit passed before the scenario's goal (parked, landed) was reached.
    TimeLimit,
    /// The integrator failed (step size underflow, a non-finite state).
    IntegratorFailed,
}

impl Failure {
    /// The name the Python layer and the command line print.
    pub fn name(&self) -> &'static str {
        match self {
            Failure::KiteHitGround => "kite_hit_ground",
            Failure::DroneHitGround => "drone_hit_ground",
            Failure::Overshoot => "overshoot",
            Failure::TetherForceLimit => "tether_force_limit",
            Failure::LinkForceLimit => "link_force_limit",
            Failure::BatteryEmpty => "battery_empty",
            Failure::DrumFull => "drum_full",
            Failure::NoParkingEquilibrium => "no_parking_equilibrium",
            Failure::TimeLimit => "time_limit",
            Failure::IntegratorFailed => "integrator_failed",
        }
    }
}

/// The verdict of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// `None` for success, else why it failed.
    pub failure: Option<Failure>,
    /// When the run ended [s].
    pub t: f64,
    /// What happened, in words, with the numbers that matter.
    pub message: String,
}

impl Verdict {
    /// Whether the scenario reached its goal.
    pub fn success(&self) -> bool {
        self.failure.is_none()
    }

    /// `"success"` or the failure's name.
    pub fn reason(&self) -> &'static str {
        self.failure.map_or("success", |f| f.name())
    }
}
