//! The kite with its KCU: geometry, mass distribution, plate angles and polars.

use super::PolarConfig;
use crate::error::{Result, check_positive, check_range};
use serde::{Deserialize, Serialize};

/// The HYDRA leading-edge-inflatable kite with its KCU (four-point model, docs/model.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KiteConfig {
    /// Projected reference area S_k [m²].
    pub area: f64,
    /// Kite mass without the KCU [kg].
    pub mass: f64,
    /// Mass of the kite control unit (KCU) [kg].
    pub kcu_mass: f64,
    /// Kite height h_k, KCU-plane to top particle minus bridle [m].
    pub height: f64,
    /// Bridle height h_b, KCU to the kite's side plane [m].
    pub bridle_height: f64,
    /// Span w between the tip particles [m].
    pub width: f64,
    /// Offset of the nose particle, as a fraction of the width [-].
    pub nose_offset: f64,
    /// Fraction of the kite mass in the nose particle [-].
    pub rel_nose_mass: f64,
    /// Fraction of the remaining mass in the top particle [-].
    pub rel_top_mass: f64,
    /// Area fraction of each side plate [-].
    pub side_fraction: f64,
    /// Angle-of-attack offset of the top plate [deg].
    pub alpha_zero_deg: f64,
    /// Angle-of-attack offset of the side plates [deg].
    pub alpha_zero_tip_deg: f64,
    /// Side-plate angle-of-attack change at full steering u_s = 1 [deg].
    pub max_steering_deg: f64,
    /// Lift and drag polars.
    pub polar: PolarConfig,
}

impl Default for KiteConfig {
    fn default() -> Self {
        Self {
            area: 10.18,
            mass: 6.21,
            kcu_mass: 8.4,
            height: 2.23,
            bridle_height: 4.9,
            width: 5.77,
            nose_offset: 0.2,
            rel_nose_mass: 0.47,
            rel_top_mass: 0.4,
            side_fraction: 0.306,
            alpha_zero_deg: 4.0,
            alpha_zero_tip_deg: 10.0,
            max_steering_deg: 16.834,
            polar: PolarConfig::default(),
        }
    }
}

impl KiteConfig {
    /// Mass of kite and KCU together, m = m_kite + m_KCU [kg] (the paper's m_k = 14.61 kg).
    pub fn total_mass(&self) -> f64 {
        self.mass + self.kcu_mass
    }

    pub(super) fn validate(&self) -> Result<()> {
        check_positive("kite.area", self.area, 1000.0)?;
        check_positive("kite.mass", self.mass, 1000.0)?;
        check_range("kite.kcu_mass", self.kcu_mass, 0.0, 1000.0)?;
        check_positive("kite.height", self.height, 100.0)?;
        check_positive("kite.bridle_height", self.bridle_height, 100.0)?;
        check_positive("kite.width", self.width, 100.0)?;
        check_range("kite.nose_offset", self.nose_offset, 0.0, 1.0)?;
        check_range("kite.rel_nose_mass", self.rel_nose_mass, 0.0, 1.0)?;
        check_range("kite.rel_top_mass", self.rel_top_mass, 0.0, 1.0)?;
        check_range("kite.side_fraction", self.side_fraction, 0.0, 0.5)?;
        check_range("kite.alpha_zero_deg", self.alpha_zero_deg, -45.0, 45.0)?;
        check_range(
            "kite.alpha_zero_tip_deg",
            self.alpha_zero_tip_deg,
            -45.0,
            45.0,
        )?;
        check_range("kite.max_steering_deg", self.max_steering_deg, 0.0, 45.0)?;
        self.polar.validate("kite.polar")
    }
}
