//! Why a run ended: a physical outcome with its time, not an error. A run that reaches its
//! duration is `Completed`; the kite touching the ground, the minimal tether length, a full
//! drum or an empty drone battery end it earlier, and the result says which and when.
//! Numerical failure (a non-finite state, a step size underflow) stays an
//! [`crate::Error::Simulation`].

use serde::{Deserialize, Serialize};

/// The reasons a run stops.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The run reached its duration.
    Completed,
    /// The kite (a kite point or the KCU) reached the ground z_W = 0.
    KiteTouchdown,
    /// The tether was reeled in to the minimal tether length.
    MinTetherLength,
    /// The tether was reeled out to the drum's capacity.
    DrumFull,
    /// The drone used up its battery energy.
    BatteryEmpty,
}

impl StopReason {
    /// The name the Python layer and the command line print.
    pub fn name(&self) -> &'static str {
        match self {
            StopReason::Completed => "completed",
            StopReason::KiteTouchdown => "kite_touchdown",
            StopReason::MinTetherLength => "min_tether_length",
            StopReason::DrumFull => "drum_full",
            StopReason::BatteryEmpty => "battery_empty",
        }
    }
}

/// How and when a run ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Why it stopped.
    pub reason: StopReason,
    /// When [s] (record time: the warm-up excluded).
    pub t: f64,
    /// What happened, in words, with the numbers that matter.
    pub message: String,
}
