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

/// ⌊r⌋ as an index for a table coordinate r ≥ 0 below 2⁶³ (clamped by the caller; NaN gives
/// 0). Through i64, for which x86-64 has a conversion instruction (Rust's saturation adds a
/// few compares around it): the f64 → usize cast made the gust-record look-up line the
/// largest of the wind query (15 instructions per look-up by callgrind; 8 through i64).
#[inline]
fn index_below(r: f64) -> usize {
    r as i64 as usize
}
