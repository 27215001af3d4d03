//! Configuration across the boundary: JSON text in and out, validated by the engine.

use crate::errors::{detached, to_py};
use kitevtol_core::SystemConfig;
use kitevtol_core::aero::Polar;
use kitevtol_core::config::PolarConfig;
use numpy::{IntoPyArray, PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::prelude::*;

/// Parses and validates a configuration given as JSON text (as `kitevtol.SystemConfig` sends it).
pub fn parse(config_json: &str) -> PyResult<SystemConfig> {
    SystemConfig::from_json_str(config_json).map_err(to_py)
}

/// The default system of the paper, as JSON text.
#[pyfunction]
pub fn default_config_json() -> String {
    SystemConfig::default().to_json_string()
}

/// Validates a configuration (JSON text); returns it completed with defaults, as JSON text.
#[pyfunction]
pub fn validate_config_json(config_json: &str) -> PyResult<String> {
    Ok(parse(config_json)?.to_json_string())
}

/// Parses and validates TOML text; returns the complete configuration as JSON text.
#[pyfunction]
pub fn config_from_toml(text: &str) -> PyResult<String> {
    Ok(SystemConfig::from_toml_str(text)
        .map_err(to_py)?
        .to_json_string())
}

/// Validates a configuration (JSON text) and writes it as TOML text.
#[pyfunction]
pub fn config_to_toml(config_json: &str) -> PyResult<String> {
    parse(config_json)?.to_toml_string().map_err(to_py)
}

/// Evaluates C_L (`kind = "cl"`) or C_D (`kind = "cd"`, drag factor applied) of a polar
/// (JSON text of `kite.polar`) at the angles of attack `alpha` [rad], element-wise.
#[pyfunction]
pub fn polar_eval<'py>(
    py: Python<'py>,
    polar_json: &str,
    kind: &str,
    alpha: PyReadonlyArrayDyn<'py, f64>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let config: PolarConfig = serde_json::from_str(polar_json).map_err(|e| {
        to_py(kitevtol_core::Error::config(
            "kite.polar",
            e,
            "a polar table",
        ))
    })?;
    let use_lift = match kind {
        "cl" => true,
        "cd" => false,
        other => {
            return Err(to_py(kitevtol_core::Error::config(
                "kind",
                other,
                "\"cl\" or \"cd\"",
            )));
        }
    };
    let alpha = alpha.as_array().to_owned();
    let values = detached(py, move || {
        let polar = Polar::new(&config)?;
        Ok(alpha.mapv(|a| if use_lift { polar.cl(a) } else { polar.cd(a) }))
    })?;
    Ok(values.into_pyarray(py))
}
