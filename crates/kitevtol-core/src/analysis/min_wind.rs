//! The lowest wind speed with a feasible equilibrium (the crosses of the paper's figures 4-6
//! and its "minimum wind speed" numbers, section II.A; docs/analysis.md).

use super::equilibrium::{MAX_WIND, check_pitch, check_reel_speed};
use crate::error::{Error, Result};
use crate::model::point_kite::PointKite;
use crate::model::point_kite_equilibria::Scan;

/// Wind-speed step of the search for the first feasible wind [m/s].
const MIN_WIND_SCAN_STEP: f64 = 0.25;
/// Width of the final bisection bracket [m/s].
const MIN_WIND_TOL: f64 = 1e-6;

/// The lowest wind speed with a feasible equilibrium at `pitch` [rad] and `v_ro` [m/s], and
/// the elevation of its (highest, at the limit double) root: `(v_w [m/s], β [rad])`.
///
/// Scans v_w upwards in steps of 0.25 m/s from 0.25 m/s to [`MAX_WIND`] for the first
/// feasible speed, then bisects on feasibility to 1e-6 m/s; β is taken at the feasible end.
/// A feasible window narrower than the scan step below the first one found would be missed.
/// [`Error::NoSolution`] when nothing up to [`MAX_WIND`] is feasible.
pub fn min_wind_speed(kite: &PointKite, pitch: f64, v_ro: f64) -> Result<(f64, f64)> {
    check_reel_speed("v_ro", v_ro)?;
    check_pitch("pitch", pitch)?;
    let scan = Scan::new(kite, pitch);
    let mut out = Vec::new();
    let mut highest = |v: f64| {
        scan.solve(&kite.flow(v, v_ro), &mut out);
        out.last().map(|e| e.elevation)
    };
    let steps = (MAX_WIND / MIN_WIND_SCAN_STEP).round() as usize;
    let first = (1..=steps)
        .map(|i| i as f64 * MIN_WIND_SCAN_STEP)
        .find(|&v| highest(v).is_some())
        .ok_or_else(|| {
            Error::NoSolution(format!(
                "no feasible equilibrium for v_w up to {MAX_WIND} m/s at pitch {pitch} rad, v_ro {v_ro} m/s"
            ))
        })?;
    let (mut lo, mut hi) = (first - MIN_WIND_SCAN_STEP, first);
    while hi - lo > MIN_WIND_TOL {
        let mid = 0.5 * (lo + hi);
        if mid > 0.0 && highest(mid).is_some() {
            hi = mid
        } else {
            lo = mid
        }
    }
    let beta = highest(hi).ok_or_else(|| Error::NoSolution("lost the feasible bracket".into()))?;
    Ok((hi, beta))
}
