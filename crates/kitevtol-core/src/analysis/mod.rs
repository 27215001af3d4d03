//! The paper's steady-state analysis (section II): equilibria, drone sizing, the launch decision.

pub mod equilibrium;
pub mod maps;
pub mod point_kite;
mod roots;
pub mod sizing;

pub use equilibrium::{Equilibrium, Stability, equilibria, min_wind_speed, parking_equilibria};
pub use maps::{EquilibriumMap, parking_map, reel_map};
pub use point_kite::PointKite;
