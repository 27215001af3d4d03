//! The simulator across the boundary: JSON in (configuration and `SimOptions`), a dict of
//! numpy arrays and metadata out.
//!
//! The run holds no GIL (`detached`). It cannot poll Ctrl-C without the GIL, so runs are
//! bounded instead: `SimOptions.duration` ≤ 3600 s simulated (seconds of wall time at the
//! measured real-time factors); a Ctrl-C is raised when the run returns.

use crate::config::parse;
use crate::errors::{detached, to_py};
use kitevtol_core::Error;
use kitevtol_core::sim::{SimOptions, simulate as run};
use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Runs one case: `config_json` (a `SystemConfig` as JSON) and `options_json` (the fields of
/// `SimOptions`, unknown fields are errors). Returns a dict with one 1-D array per recorded
/// signal, `positions` (n_t × n_points × 3), `point_names` and `metadata`.
#[pyfunction]
pub fn simulate<'py>(
    py: Python<'py>,
    config_json: &str,
    options_json: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let config = parse(config_json)?;
    let options = SimOptions::from_json_str(options_json).map_err(to_py)?;
    let result = detached(py, move || run(&config, &options))?;
    let rec = &result.record;
    let out = PyDict::new(py);
    for (name, column) in rec.columns() {
        out.set_item(name, PyArray1::from_slice(py, column))?;
    }
    let points = result.point_names.len();
    let positions =
        Array3::from_shape_vec((rec.len(), points, 3), rec.positions.clone()).map_err(|e| {
            to_py(Error::Simulation {
                t: rec.t.last().copied().unwrap_or(0.0),
                reason: format!("recorded positions have the wrong shape: {e}"),
            })
        })?;
    out.set_item("positions", positions.into_pyarray(py))?;
    out.set_item("point_names", result.point_names.clone())?;
    let meta = PyDict::new(py);
    meta.set_item("wall_time", result.wall_time)?;
    meta.set_item("setup_time", result.setup_time)?;
    meta.set_item("real_time_factor", result.real_time_factor)?;
    meta.set_item("segments", result.segments)?;
    let s = result.stats;
    meta.set_item("rhs_calls", s.rhs_calls)?;
    meta.set_item("jacobians", s.jacobians)?;
    meta.set_item("factorizations", s.factorizations)?;
    meta.set_item("dense_factorizations", s.dense_factorizations)?;
    meta.set_item("accepted_steps", s.accepted)?;
    meta.set_item("rejected_steps", s.rejected)?;
    meta.set_item("events", result.events.clone())?;
    meta.set_item("tether_length", result.tether_length)?;
    meta.set_item("warmup", result.warmup)?;
    out.set_item("metadata", meta)?;
    Ok(out)
}
