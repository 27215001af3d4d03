//! The wind: mean-wind profile, Dryden turbulence, and the sampling of the turbulence field.

use super::FOOT;
use crate::error::{Error, Result, check_positive, check_range};
use serde::{Deserialize, Serialize};

/// How the shear profile is continued below its validity limit of 3 ft.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NearGround {
    /// Hold the 3 ft value down to the ground.
    Hold,
    /// Taper linearly from the 3 ft value to zero at the ground.
    Taper,
}

/// The mean-wind profile over height.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WindProfile {
    /// The MIL-F-8785C logarithmic shear of eq. 24 (with `near_ground` below 3 ft).
    Shear,
    /// W20 at every height, down to the ground (analytic checks and tests).
    Uniform,
}

/// The wind (docs/wind.md): mean profile, Dryden turbulence, and how the turbulence field is
/// sampled (`crate::wind::WindField` documents the design).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WindConfig {
    /// Mean wind speed W20 at 20 ft (6.096 m) [m/s].
    pub w20: f64,
    /// Wind direction ξ, from north [deg] (the paper uses 0).
    pub direction_deg: f64,
    /// Roughness length z0 [m] (0.15 ft for MIL-F-8785C category C).
    pub roughness_length: f64,
    /// Treatment of the shear below 3 ft.
    pub near_ground: NearGround,
    /// Mean-wind profile: the shear of eq. 24, or uniform W20 (constant-wind mode).
    pub profile: WindProfile,
    /// Superimpose Dryden turbulence (MIL-F-8785C low altitude) on the mean wind.
    pub turbulence: bool,
    /// Factor on all three turbulence intensities σ_u, σ_v, σ_w [-] (1 = MIL-F-8785C).
    pub intensity_scale: f64,
    /// Seed of the turbulence (ChaCha12); the same seed gives the same bits on every run.
    pub seed: u64,
    /// Number of height levels carrying independent turbulence processes [-].
    pub levels: usize,
    /// Height of the lowest level [m]; below it the lowest level's gusts are held.
    pub level_min: f64,
    /// Height of the highest level [m]; above it the highest level's gusts are held.
    pub level_max: f64,
    /// Sampling of each level: scale lengths L_w flown per stored sample, V·Δt/L_w [-].
    pub resolution: f64,
    /// Floor of the speed V through the frozen field (the Dryden "airspeed") [m/s].
    pub speed_floor: f64,
    /// Upwind extent of the frozen field, x_W ≥ -upwind_extent [m].
    pub upwind_extent: f64,
    /// Downwind extent of the frozen field, x_W ≤ downwind_extent [m].
    pub downwind_extent: f64,
}

impl Default for WindConfig {
    fn default() -> Self {
        Self {
            w20: 8.0,
            direction_deg: 0.0,
            roughness_length: 0.04572,
            near_ground: NearGround::Hold,
            profile: WindProfile::Shear,
            turbulence: true,
            intensity_scale: 1.0,
            seed: 0,
            levels: 12,
            level_min: 10.0 * FOOT,
            level_max: 1000.0 * FOOT,
            resolution: 0.02,
            speed_floor: 0.5,
            upwind_extent: 100.0,
            downwind_extent: 500.0,
        }
    }
}

impl WindConfig {
    /// Checks every wind field (the names in errors are `wind.<field>`).
    pub fn validate(&self) -> Result<()> {
        check_range("wind.w20", self.w20, 0.0, 60.0)?;
        check_range("wind.direction_deg", self.direction_deg, -360.0, 360.0)?;
        check_positive("wind.roughness_length", self.roughness_length, 0.9)?;
        check_range("wind.intensity_scale", self.intensity_scale, 0.0, 10.0)?;
        if self.seed > i64::MAX as u64 {
            return Err(Error::config(
                "wind.seed",
                self.seed,
                format!("an integer in [0, {}]", i64::MAX),
            ));
        }
        if !(2..=64).contains(&self.levels) {
            return Err(Error::config(
                "wind.levels",
                self.levels,
                "an integer in [2, 64]",
            ));
        }
        check_positive("wind.level_min", self.level_min, 1000.0)?;
        check_range(
            "wind.level_max",
            self.level_max,
            1.01 * self.level_min,
            3000.0,
        )?;
        check_positive("wind.resolution", self.resolution, 0.5)?;
        check_positive("wind.speed_floor", self.speed_floor, 10.0)?;
        check_range("wind.upwind_extent", self.upwind_extent, 0.0, 1e5)?;
        check_range("wind.downwind_extent", self.downwind_extent, 0.0, 1e5)
    }
}
