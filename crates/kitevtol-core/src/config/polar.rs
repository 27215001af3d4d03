//! The kite's lift and drag polar tables (angles in degrees) and the drag factor.

use crate::error::{Error, Result, check_positive, check_range};
use serde::{Deserialize, Serialize};

/// Polar tables (angles in degrees) and the drag factor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PolarConfig {
    /// Angles of attack of the lift table [deg], strictly increasing.
    pub alpha_cl_deg: Vec<f64>,
    /// Lift coefficients C_L at `alpha_cl_deg` [-].
    pub cl_values: Vec<f64>,
    /// Angles of attack of the drag table [deg], strictly increasing.
    pub alpha_cd_deg: Vec<f64>,
    /// Drag coefficients C_D at `alpha_cd_deg` [-].
    pub cd_values: Vec<f64>,
    /// Factor applied to every C_D [-]. 1.0 uses the tables as published; KiteModels.jl's
    /// default model version multiplies them by 0.93 (docs/model.md).
    pub drag_factor: f64,
}

impl Default for PolarConfig {
    fn default() -> Self {
        Self {
            alpha_cl_deg: vec![
                -180., -160., -90., -20., -10., -5., 0., 20., 40., 90., 160., 180.,
            ],
            cl_values: vec![
                0.0, 0.5, 0.0, 0.08, 0.125, 0.15, 0.2, 1.0, 1.0, 0.0, -0.5, 0.0,
            ],
            alpha_cd_deg: vec![
                -180., -170., -140., -90., -20., 0., 20., 90., 140., 170., 180.,
            ],
            cd_values: vec![0.5, 0.5, 0.5, 1.0, 0.2, 0.1, 0.2, 1.0, 0.5, 0.5, 0.5],
            drag_factor: 1.0,
        }
    }
}

impl PolarConfig {
    /// Checks the tables (finite, ≥ 4 points, increasing, matching lengths) and the drag factor.
    pub fn validate(&self, path: &str) -> Result<()> {
        for (name, x, y) in [
            ("cl", &self.alpha_cl_deg, &self.cl_values),
            ("cd", &self.alpha_cd_deg, &self.cd_values),
        ] {
            let field = format!("{path}.{name}_values");
            crate::numerics::spline::check_table_shape(&field, x, y)?;
            for (i, &a) in x.iter().enumerate() {
                check_range(&format!("{path}.alpha_{name}_deg[{i}]"), a, -360.0, 360.0)?;
            }
            for (i, &c) in y.iter().enumerate() {
                check_range(&format!("{field}[{i}]"), c, -10.0, 10.0)?;
            }
            if let Some(i) = x.windows(2).position(|w| w[1] <= w[0]) {
                return Err(Error::config(
                    format!("{path}.alpha_{name}_deg[{}]", i + 1),
                    x[i + 1],
                    format!("> {} (angles strictly increasing)", x[i]),
                ));
            }
        }
        check_positive(&format!("{path}.drag_factor"), self.drag_factor, 10.0)
    }
}
