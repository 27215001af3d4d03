//! The paper's steady-state analysis (section II): equilibria, drone sizing, the launch decision.

pub mod decision;
pub mod equilibrium;
pub mod maps;
pub mod min_wind;

/// Drone sizing (eq. 9-10), owned by the drone model that uses it.
pub use crate::model::drone_sizing::{DroneSizing, size_drone};
pub use crate::model::point_kite::PointKite;
pub use decision::{LaunchDecision, LaunchMode, landing_reel_speed, launch_decision};
pub use equilibrium::{Equilibrium, Stability, equilibria, parking_equilibria};
pub use maps::{EquilibriumMap, parking_map, reel_map};
pub use min_wind::min_wind_speed;
