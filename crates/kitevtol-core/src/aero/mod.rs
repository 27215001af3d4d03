//! Aerodynamic coefficients of the kite: the polar tables and their interpolation.

mod polar;

pub use polar::Polar;
