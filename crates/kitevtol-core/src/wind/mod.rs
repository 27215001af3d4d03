//! The wind that every body (kite particles, tether, KCU, drone) flies in: the MIL-F-8785C
//! shear (eq. 24), Dryden turbulence, and the [`WindField`] that combines them (docs/wind.md).

pub mod dryden;
pub mod field;
#[cfg(test)]
mod field_tests;
pub mod ratio_table;
pub mod series;
pub mod shear;

pub use field::WindField;
pub use series::{DrydenTurbulence, TurbulenceSeries, turbulence_series};
pub use shear::{Shear, min_w20, release_altitude};

use nalgebra::Vector3;

/// Wind velocity in the W frame (x_W downwind, z_W up) [m/s] at a position [m] and time [s].
///
/// Implementations are pure: the same position and time always give the same velocity, so
/// a right-hand side that queries the wind stays a pure function of its arguments.
pub trait Wind: Send + Sync {
    /// Wind velocity at `position` (W frame) and time `t`.
    fn velocity(&self, position: &Vector3<f64>, t: f64) -> Vector3<f64>;
}

/// The same wind everywhere and always (tests, analytic checks).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformWind(pub Vector3<f64>);

impl Wind for UniformWind {
    #[inline]
    fn velocity(&self, _position: &Vector3<f64>, _t: f64) -> Vector3<f64> {
        self.0
    }
}

/// The cell of a table coordinate r ≥ 0 below 2⁶³ (clamped by the caller) among the cells
/// 0..=`last`: k = min(⌊r⌋, last) and the fraction r − k (NaN gives cell 0). Through i64
/// both ways, for which x86-64 has conversion instructions: f64 → usize and usize → f64
/// take a few compares and a two-lane subtraction more (by callgrind, the f64 → usize cast
/// made the gust-record look-up line the largest of the wind query).
#[inline]
fn cell(r: f64, last: usize) -> (usize, f64) {
    let k = (r as i64 as usize).min(last);
    (k, r - k as i64 as f64)
}

/// `x.clamp(lo, hi)` for bounds the caller built in order (lo ≤ hi): the same value for
/// every `x`, NaN included, without `f64::clamp`'s assertion of lo ≤ hi, which the wind
/// query would otherwise check five times.
#[inline]
fn clamp_ordered(x: f64, lo: f64, hi: f64) -> f64 {
    if x < lo {
        lo
    } else if x > hi {
        hi
    } else {
        x
    }
}
