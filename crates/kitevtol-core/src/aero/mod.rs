//! Aerodynamic coefficients of the kite: the polar tables and their interpolation.

mod polar;
mod spline;

pub use polar::Polar;
pub use spline::CubicSpline;
