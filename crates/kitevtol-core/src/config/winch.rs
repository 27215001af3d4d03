//! The ground-station winch, motor side as published.

use crate::error::{Result, check_positive, check_range};
use serde::{Deserialize, Serialize};

/// The TU Delft ground-station winch, motor side as published (eq. 22-23 at the drum,
/// docs/model.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WinchConfig {
    /// Drum radius r_w [m].
    pub drum_radius: f64,
    /// Gear ratio n (motor turns per drum turn) [-].
    pub gear_ratio: f64,
    /// Motor-side inertia I [kg m²].
    pub motor_inertia: f64,
    /// Viscous friction coefficient c_vf [N s/m].
    pub viscous_friction: f64,
    /// Largest tether force the winch may hold [N].
    pub max_force: f64,
    /// Largest reel speed magnitude [m/s].
    pub max_speed: f64,
    /// Largest reel acceleration magnitude [m/s²].
    pub max_acceleration: f64,
    /// Tether length the drum holds [m] (choice: 1000 m, the order of the TU Delft ground
    /// station's drum); reeling out to it ends a run.
    pub drum_capacity: f64,
}

impl Default for WinchConfig {
    fn default() -> Self {
        Self {
            drum_radius: 0.1615,
            gear_ratio: 6.2,
            motor_inertia: 0.204,
            viscous_friction: 30.6,
            max_force: 4000.0,
            max_speed: 8.0,
            max_acceleration: 4.0,
            drum_capacity: 1000.0,
        }
    }
}

impl WinchConfig {
    pub(super) fn validate(&self) -> Result<()> {
        check_positive("winch.drum_radius", self.drum_radius, 10.0)?;
        check_positive("winch.gear_ratio", self.gear_ratio, 1000.0)?;
        check_positive("winch.motor_inertia", self.motor_inertia, 1e4)?;
        check_range("winch.viscous_friction", self.viscous_friction, 0.0, 1e6)?;
        check_positive("winch.max_force", self.max_force, 1e7)?;
        check_positive("winch.max_speed", self.max_speed, 100.0)?;
        check_positive("winch.max_acceleration", self.max_acceleration, 1000.0)?;
        check_positive("winch.drum_capacity", self.drum_capacity, 1e5)
    }
}
