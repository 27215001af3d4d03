//! The launch/landing decision and the release altitude.

use crate::error::{Result, check_positive, check_range};
use serde::{Deserialize, Serialize};

/// Parameters of the launch/landing decision (paper section VI) and the release altitude
/// (paper section IV.A.1, Fig. 9; docs/analysis.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LaunchConfig {
    /// Lowest W20 for a launch from the mast without the drone [m/s].
    pub w20_mast_min: f64,
    /// Wind speed v_w,req needed for a parking equilibrium at the release altitude [m/s].
    pub v_required: f64,
    /// Lowest release altitude h_r,min [m].
    pub release_altitude_min: f64,
    /// Longest launch time [s] (bounds the path length, hence h_r,max).
    pub max_launch_time: f64,
    /// Nominal launch speed along the path v_d [m/s].
    pub launch_speed: f64,
    /// Launch path angle γ_l [deg].
    pub path_angle_deg: f64,
    /// Smallest and largest angle of attack of a feasible equilibrium [deg].
    pub alpha_min_deg: f64,
    /// See `alpha_min_deg` [deg].
    pub alpha_max_deg: f64,
}

impl Default for LaunchConfig {
    fn default() -> Self {
        Self {
            w20_mast_min: 8.0,
            v_required: 8.0,
            release_altitude_min: 100.0,
            max_launch_time: 180.0,
            launch_speed: 1.0,
            path_angle_deg: 72.0,
            alpha_min_deg: 0.0,
            alpha_max_deg: 30.0,
        }
    }
}

impl LaunchConfig {
    pub(super) fn validate(&self) -> Result<()> {
        check_range("launch.w20_mast_min", self.w20_mast_min, 0.0, 60.0)?;
        check_positive("launch.v_required", self.v_required, 60.0)?;
        check_positive(
            "launch.release_altitude_min",
            self.release_altitude_min,
            300.0,
        )?;
        check_positive("launch.max_launch_time", self.max_launch_time, 1e5)?;
        check_positive("launch.launch_speed", self.launch_speed, 20.0)?;
        check_positive("launch.path_angle_deg", self.path_angle_deg, 89.0)?;
        check_range("launch.alpha_min_deg", self.alpha_min_deg, -30.0, 60.0)?;
        check_range(
            "launch.alpha_max_deg",
            self.alpha_max_deg,
            self.alpha_min_deg,
            60.0,
        )
    }
}
