//! Aerodynamic coefficients of the kite: the polar tables and their interpolation.

mod polar;
pub(crate) mod spline;

pub use polar::Polar;
pub use spline::CubicSpline;
