//! Steady-state equilibria of the point kite (paper section II.A, eq. 1-8), the public entry
//! points with their input checks: all equilibria at one wind, reel speed and pitch, sorted by
//! elevation. The solver is [`crate::model::point_kite_equilibria`] (its method is documented
//! there and in docs/analysis.md), shared with the plant's initial state.

use crate::error::{Result, check_positive, check_range};
use crate::model::point_kite::PointKite;
use crate::model::point_kite_equilibria::Scan;
pub use crate::model::point_kite_equilibria::{
    DOUBLE_ROOT_TOL, Equilibrium, SCAN_STEP_DEG, Stability,
};
use std::f64::consts::FRAC_PI_2;

/// Largest accepted wind speed v_w [m/s].
pub const MAX_WIND: f64 = 60.0;
/// Largest accepted reel speed magnitude |v_ro| [m/s].
pub const MAX_REEL_SPEED: f64 = 30.0;

/// Checks a wind speed: finite, in (0, [`MAX_WIND`]] m/s.
pub fn check_wind(field: &str, v_w: f64) -> Result<()> {
    check_positive(field, v_w, MAX_WIND)
}

/// Checks a reel speed: finite, in [−[`MAX_REEL_SPEED`], [`MAX_REEL_SPEED`]] m/s.
pub fn check_reel_speed(field: &str, v_ro: f64) -> Result<()> {
    check_range(field, v_ro, -MAX_REEL_SPEED, MAX_REEL_SPEED)
}

/// Checks a pitch angle Θ_t: finite, in [−π/2, π/2] rad.
pub fn check_pitch(field: &str, pitch: f64) -> Result<()> {
    check_range(field, pitch, -FRAC_PI_2, FRAC_PI_2)
}

/// All equilibria at wind `v_w` [m/s], reel-out speed `v_ro` [m/s] (negative: reel-in) and
/// pitch Θ_t = `pitch` [rad], sorted by elevation (eq. 5-8; eq. 1-4 when `v_ro = 0`).
pub fn equilibria(kite: &PointKite, v_w: f64, v_ro: f64, pitch: f64) -> Result<Vec<Equilibrium>> {
    check_wind("v_w", v_w)?;
    check_reel_speed("v_ro", v_ro)?;
    check_pitch("pitch", pitch)?;
    let mut out = Vec::with_capacity(2);
    Scan::new(kite, pitch).solve(&kite.flow(v_w, v_ro), &mut out);
    Ok(out)
}

/// Parking equilibria (eq. 1-4): [`equilibria`] with v_ro = 0.
pub fn parking_equilibria(kite: &PointKite, v_w: f64, pitch: f64) -> Result<Vec<Equilibrium>> {
    equilibria(kite, v_w, 0.0, pitch)
}
