//! Air and gravity.

use crate::error::{Result, check_positive};
use serde::{Deserialize, Serialize};

/// Air and gravity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EnvironmentConfig {
    /// Air density ρ [kg/m³].
    pub air_density: f64,
    /// Gravitational acceleration g [m/s²].
    pub gravity: f64,
}

impl Default for EnvironmentConfig {
    fn default() -> Self {
        Self {
            air_density: 1.225,
            gravity: 9.81,
        }
    }
}

impl EnvironmentConfig {
    pub(super) fn validate(&self) -> Result<()> {
        check_positive("environment.air_density", self.air_density, 10.0)?;
        check_positive("environment.gravity", self.gravity, 100.0)
    }
}
