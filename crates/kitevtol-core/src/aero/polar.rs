//! The kite's lift and drag polars C_L(α), C_D(α) (docs/model.md).

use crate::config::PolarConfig;
use crate::error::Result;
use crate::numerics::CubicSpline;

/// Lift and drag coefficients as functions of the angle of attack α [rad], interpolated by
/// not-a-knot cubic splines through the configured tables; C_D is multiplied by the drag factor.
#[derive(Debug, Clone, PartialEq)]
pub struct Polar {
    cl: CubicSpline,
    cd: CubicSpline,
    drag_factor: f64,
}

impl Polar {
    /// Builds the splines from a polar configuration (tables in degrees).
    pub fn new(config: &PolarConfig) -> Result<Self> {
        config.validate("kite.polar")?;
        let rad = |v: &[f64]| v.iter().map(|a| a.to_radians()).collect::<Vec<_>>();
        Ok(Self {
            cl: CubicSpline::not_a_knot(
                "kite.polar.cl_values",
                &rad(&config.alpha_cl_deg),
                &config.cl_values,
            )?,
            cd: CubicSpline::not_a_knot(
                "kite.polar.cd_values",
                &rad(&config.alpha_cd_deg),
                &config.cd_values,
            )?,
            drag_factor: config.drag_factor,
        })
    }

    /// Lift coefficient C_L at angle of attack `alpha` [rad].
    #[inline]
    pub fn cl(&self, alpha: f64) -> f64 {
        self.cl.eval(alpha)
    }

    /// Drag coefficient C_D (drag factor applied) at angle of attack `alpha` [rad].
    #[inline]
    pub fn cd(&self, alpha: f64) -> f64 {
        self.drag_factor * self.cd.eval(alpha)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::SystemConfig;

    /// Check values of the spline through the public HYDRA tables (docs/model.md).
    #[test]
    fn hydra_spline_check_values() {
        let mut cfg = SystemConfig::default().kite.polar;
        cfg.drag_factor = 1.0;
        let p = Polar::new(&cfg).unwrap();
        let d = f64::to_radians;
        for (a, cl) in [
            (0.0, 0.2),
            (4.0, 0.31292),
            (10.0, 0.5741),
            (20.0, 1.0),
            (30.0, 1.11352),
        ] {
            assert!((p.cl(d(a)) - cl).abs() < 5e-5, "C_L({a}) = {}", p.cl(d(a)));
        }
        for (a, cd) in [(0.0, 0.1), (4.0, 0.10409), (10.0, 0.12534)] {
            assert!((p.cd(d(a)) - cd).abs() < 5e-5, "C_D({a}) = {}", p.cd(d(a)));
        }
    }
}
