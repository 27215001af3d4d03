//! The multicopter and the inputs of its sizing (paper section II.B).

use crate::error::{Result, check_positive, check_range};
use serde::{Deserialize, Serialize};

/// The multicopter and the inputs of its sizing (eq. 9-10; defaults from the paper's Tables
/// 1-2, docs/analysis.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DroneConfig {
    /// Battery specific energy γ_E [Wh/kg].
    pub energy_density_wh_per_kg: f64,
    /// Tether mass carried m_t [kg].
    pub tether_mass: f64,
    /// Total rotor disc area A_p [m²].
    pub rotor_area: f64,
    /// Motor specific mass λ_M [kg/kW].
    pub motor_mass_per_kw: f64,
    /// Frame (empty) mass m_0 [kg].
    pub frame_mass: f64,
    /// Thrust-to-weight ratio λ [-].
    pub thrust_to_weight: f64,
    /// Electrical efficiency η_e [-].
    pub efficiency: f64,
    /// Launch (flight) time t_L [s].
    pub flight_time: f64,
}

impl Default for DroneConfig {
    fn default() -> Self {
        Self {
            energy_density_wh_per_kg: 130.0,
            tether_mass: 1.3,
            rotor_area: 0.28,
            motor_mass_per_kw: 0.2,
            frame_mass: 0.5,
            thrust_to_weight: 1.2,
            efficiency: 0.8,
            flight_time: 180.0,
        }
    }
}

impl DroneConfig {
    pub(super) fn validate(&self) -> Result<()> {
        check_positive(
            "drone.energy_density_wh_per_kg",
            self.energy_density_wh_per_kg,
            10_000.0,
        )?;
        check_range("drone.tether_mass", self.tether_mass, 0.0, 1000.0)?;
        check_positive("drone.rotor_area", self.rotor_area, 1000.0)?;
        check_range(
            "drone.motor_mass_per_kw",
            self.motor_mass_per_kw,
            0.0,
            100.0,
        )?;
        check_range("drone.frame_mass", self.frame_mass, 0.0, 1000.0)?;
        check_range("drone.thrust_to_weight", self.thrust_to_weight, 1.0, 10.0)?;
        check_positive("drone.efficiency", self.efficiency, 1.0)?;
        check_positive("drone.flight_time", self.flight_time, 1e5)
    }
}
