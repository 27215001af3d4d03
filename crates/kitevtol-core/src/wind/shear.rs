//! The mean wind: MIL-F-8785C logarithmic shear (paper eq. 24, docs/wind.md)
//! and the release altitude derived from it (paper IV.A.1, Fig. 9).
//!
//! Eq. 24 is u(h) = W20 · ln(h/z0) / ln(20 ft/z0). Only the ratios h/z0 and 20 ft/z0 enter,
//! so heights and z0 are used in metres (z0 = 0.15 ft = 0.04572 m for category C).
//!
//! Outside the stated validity 3 ft < h < 1000 ft our **(choice)** is:
//! - above 1000 ft: hold the 1000 ft value (1.800 W20 for category C);
//! - below 3 ft, [`NearGround::Hold`]: hold the 3 ft value (0.612 W20) down to the ground and
//!   below it; [`NearGround::Taper`]: taper linearly from the 3 ft value to 0 at h = 0 (and 0
//!   below the ground). The log law itself is 0 at h = z0 (4.6 cm), negative below and
//!   undefined at 0, so it is never evaluated there.

use crate::config::{FOOT, NearGround, WindConfig, WindProfile};
use crate::error::{Error, Result, check_positive};

/// Lower validity limit of eq. 24, 3 ft [m].
pub const SHEAR_MIN_HEIGHT: f64 = 3.0 * FOOT;
/// Upper validity limit of eq. 24, 1000 ft [m].
pub const SHEAR_MAX_HEIGHT: f64 = 1000.0 * FOOT;
/// Reference height of W20, 20 ft [m].
pub const REFERENCE_HEIGHT: f64 = 20.0 * FOOT;

/// ln h for h > 0, −∞ for h ≤ 0 (so that clamping it from below works on the ground and
/// under it), NaN for NaN: clamping ln h is clamping h, as ln is monotone.
#[inline]
pub fn ln_height(h: f64) -> f64 {
    if h <= 0.0 { f64::NEG_INFINITY } else { h.ln() }
}

/// The mean-wind profile U(h) of a [`WindConfig`], ready for fast evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shear {
    w20: f64,
    ln_z0: f64,
    ln_min: f64,
    ln_max: f64,
    inv_ln_ref: f64,
    taper: bool,
    uniform: bool,
}

impl Shear {
    /// The profile of `config` (validate the configuration first).
    pub fn new(config: &WindConfig) -> Self {
        let z0 = config.roughness_length;
        Self {
            w20: config.w20,
            ln_z0: z0.ln(),
            ln_min: SHEAR_MIN_HEIGHT.ln(),
            ln_max: SHEAR_MAX_HEIGHT.ln(),
            inv_ln_ref: 1.0 / (REFERENCE_HEIGHT / z0).ln(),
            taper: config.near_ground == NearGround::Taper,
            uniform: config.profile == WindProfile::Uniform,
        }
    }

    /// Mean wind speed U(h) [m/s] at height `h` [m] above ground (eq. 24 with the
    /// continuation documented in the module). Finite for every finite `h`.
    #[inline]
    pub fn speed(&self, h: f64) -> f64 {
        self.w20 * self.factor(h)
    }

    /// Profile factor U(h)/W20 [-] (1 for the uniform profile).
    #[inline]
    pub fn factor(&self, h: f64) -> f64 {
        self.factor_ln(h, ln_height(h))
    }

    /// [`Self::factor`] given `ln_h` = [`ln_height`]`(h)`, for callers that need ln h anyway.
    #[inline]
    pub fn factor_ln(&self, h: f64, ln_h: f64) -> f64 {
        if self.uniform {
            return 1.0;
        }
        let clamped = super::clamp_ordered(ln_h, self.ln_min, self.ln_max);
        let f = (clamped - self.ln_z0) * self.inv_ln_ref;
        if self.taper && h < SHEAR_MIN_HEIGHT {
            f * h.max(0.0) / SHEAR_MIN_HEIGHT
        } else {
            f
        }
    }

    /// Factor by which the near-ground treatment scales the wind below 3 ft [-]: h/3 ft for
    /// [`NearGround::Taper`] (0 at and below the ground), else 1. The turbulence is scaled by
    /// it too, so a tapered wind is exactly zero at the ground.
    #[inline]
    pub fn ground_factor(&self, h: f64) -> f64 {
        if self.taper && !self.uniform && h < SHEAR_MIN_HEIGHT {
            h.max(0.0) / SHEAR_MIN_HEIGHT
        } else {
            1.0
        }
    }
}

/// Release altitude h_r [m] at which eq. 24 (the log law, without the 1000 ft hold) predicts
/// the wind `v_required` [m/s] for a reference wind `w20` [m/s] and roughness `z0` [m]:
/// h_r = z0 · exp(ln(20 ft/z0) · v_required/W20) (docs/wind.md). Above 1000 ft (304.8 m) the
/// result is an extrapolation of the log law, as in the paper's Fig. 9.
pub fn release_altitude(w20: f64, v_required: f64, z0: f64) -> Result<f64> {
    check_positive("w20", w20, 60.0)?;
    check_positive("v_required", v_required, 60.0)?;
    check_positive("roughness_length", z0, 0.9)?;
    let h = z0 * ((REFERENCE_HEIGHT / z0).ln() * v_required / w20).exp();
    if h.is_finite() {
        Ok(h)
    } else {
        Err(Error::NoSolution(format!(
            "release altitude for W20 = {w20} m/s and v_required = {v_required} m/s overflows"
        )))
    }
}

/// Smallest reference wind W20 [m/s] whose release altitude (see [`release_altitude`]) does
/// not exceed `h_max` [m]: W20,min = v_required · ln(20 ft/z0)/ln(h_max/z0). The paper finds
/// 4.76 m/s for h_max = 170 m and v_required = 8 m/s.
pub fn min_w20(h_max: f64, v_required: f64, z0: f64) -> Result<f64> {
    check_positive("roughness_length", z0, 0.9)?;
    check_positive("v_required", v_required, 60.0)?;
    if !(h_max.is_finite() && h_max > z0 && h_max <= 1e5) {
        return Err(Error::config(
            "h_max",
            h_max,
            format!("in ({z0}, 100000] (above the roughness length)"),
        ));
    }
    Ok(v_required * (REFERENCE_HEIGHT / z0).ln() / (h_max / z0).ln())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shear(near_ground: NearGround) -> Shear {
        Shear::new(&WindConfig {
            w20: 1.0,
            near_ground,
            ..WindConfig::default()
        })
    }

    #[test]
    fn profile_matches_the_reference_table() {
        // docs/wind.md table, given to 3 decimals: tolerance 1e-3 (half an ulp of
        // the table is 5e-4, plus rounding of the printed heights).
        let s = shear(NearGround::Hold);
        let table = [
            (3.0 * FOOT, 0.612),
            (10.0 * FOOT, 0.858),
            (20.0 * FOOT, 1.000),
            (10.0, 1.101),
            (50.0 * FOOT, 1.187),
            (100.0 * FOOT, 1.329),
            (200.0 * FOOT, 1.471),
            (100.0, 1.572),
            (500.0 * FOOT, 1.658),
            (1000.0 * FOOT, 1.800),
        ];
        for (h, f) in table {
            assert!((s.factor(h) - f).abs() < 1e-3, "h = {h}: {}", s.factor(h));
        }
    }

    #[test]
    fn ln_height_is_clampable_on_and_below_the_ground() {
        assert!(ln_height(f64::NAN).is_nan());
        assert_eq!(ln_height(-1.0), f64::NEG_INFINITY);
        assert_eq!(ln_height(0.0), f64::NEG_INFINITY);
        assert_eq!(ln_height(2.5), 2.5f64.ln());
    }

    #[test]
    fn continuation_outside_3_to_1000_ft() {
        let hold = shear(NearGround::Hold);
        let taper = shear(NearGround::Taper);
        let f3 = hold.factor(SHEAR_MIN_HEIGHT);
        // Hold: constant below 3 ft, including the ground and below it; finite everywhere.
        for h in [0.5 * SHEAR_MIN_HEIGHT, 1e-9, 0.0, -1.0] {
            assert_eq!(hold.factor(h), f3);
        }
        // Taper: linear to exactly zero at the ground, zero below, continuous at 3 ft.
        assert_eq!(taper.factor(0.0), 0.0);
        assert_eq!(taper.factor(-2.0), 0.0);
        assert!((taper.factor(0.5 * SHEAR_MIN_HEIGHT) - 0.5 * f3).abs() < 1e-15);
        assert!((taper.factor(SHEAR_MIN_HEIGHT * (1.0 - 1e-12)) - f3).abs() < 1e-10);
        // Above 1000 ft the 1000 ft value is held.
        assert_eq!(hold.factor(2000.0), hold.factor(SHEAR_MAX_HEIGHT));
    }

    #[test]
    fn release_altitude_reproduces_the_paper() {
        let z0 = 0.15 * FOOT;
        // docs/wind.md: W20 = 5 m/s gives ≈ 115 m with 8.0 m/s and ≈ 126 m (the paper's value)
        // with 8.1 m/s; checked to ±1 m (the paper rounds to metres).
        assert!((release_altitude(5.0, 8.0, z0).unwrap() - 114.8).abs() < 1.0);
        assert!((release_altitude(5.0, 8.1, z0).unwrap() - 126.0).abs() < 1.0);
        // W20,min = 4.76 m/s for h_r,max = 170 m (paper, two decimals: ±0.005).
        assert!((min_w20(170.0, 8.0, z0).unwrap() - 4.76).abs() < 0.005);
        // The two are inverses, and h_r = 20 ft when W20 = v_required.
        let w = min_w20(150.0, 8.0, z0).unwrap();
        assert!((release_altitude(w, 8.0, z0).unwrap() - 150.0).abs() < 1e-9);
        assert!((release_altitude(8.0, 8.0, z0).unwrap() - REFERENCE_HEIGHT).abs() < 1e-12);
        assert!(matches!(
            release_altitude(0.0, 8.0, z0),
            Err(Error::Config { .. })
        ));
        assert!(matches!(min_w20(0.01, 8.0, z0), Err(Error::Config { .. })));
    }
}
