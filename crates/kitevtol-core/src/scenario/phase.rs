//! The phases of the scenarios, in the order they can occur.

use serde::{Deserialize, Serialize};

/// A phase of a launch or landing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// Assisted launch: the drone climbs until the link is taut (the kite on its mast).
    LiftOff,
    /// Assisted launch: the drone tows the kite along the path to w5.
    Tow,
    /// Assisted launch: the kite is released and parks; the drone flies back.
    Released,
    /// Assisted launch: the drone has landed; the kite parks.
    DroneLanded,
    /// Mast launch: the kite on its mast until its lift carries its weight.
    OnMast,
    /// Mast launch: the force-controlled reel-out to the target altitude.
    ReelOut,
    /// Mast launch: the reel-out has stopped and the kite parks.
    Parking,
    /// Landing: the parked kite before the reel-in.
    Parked,
    /// Landing: the force-controlled reel-in to the minimal tether length.
    ReelIn,
}

impl Phase {
    /// The name the Python layer prints.
    pub fn name(&self) -> &'static str {
        match self {
            Phase::LiftOff => "lift_off",
            Phase::Tow => "tow",
            Phase::Released => "released",
            Phase::DroneLanded => "drone_landed",
            Phase::OnMast => "on_mast",
            Phase::ReelOut => "reel_out",
            Phase::Parking => "parking",
            Phase::Parked => "parked",
            Phase::ReelIn => "reel_in",
        }
    }
}
