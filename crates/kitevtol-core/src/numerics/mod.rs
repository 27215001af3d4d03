//! Small generic numerics below every layer that uses them: scalar root finding and
//! minimisation, and the cubic spline of tabulated data. Nothing here knows a kite.

pub mod roots;
pub mod spline;

pub use roots::{brent_min, brent_root};
pub use spline::CubicSpline;
