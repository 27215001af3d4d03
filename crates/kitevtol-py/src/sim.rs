//! The simulator across the boundary: JSON in (configuration and `SimOptions`), a dict of
//! numpy arrays and metadata (with the run's outcome: why and when it ended) out.
//!
//! The run holds no GIL. Between control samples it re-attaches at most every
//! `SIGNAL_CHECK_INTERVAL` of wall time to let Python run its signal handlers
//! (`Python::check_signals`): Ctrl-C stops the run within that interval plus one control
//! sample and raises `KeyboardInterrupt` (or whatever the SIGINT handler raised). The
//! recorded columns move into numpy arrays without copies (`IntoPyArray` on the owned vectors).

use crate::config::parse;
use crate::errors::{detached_observed, to_py};
use kitevtol_core::sim::{Record, SimOptions, simulate_observed};
use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The default options (`SimOptions::default()`) as JSON text: the defaults of
/// `kitevtol.SimOptions`.
#[pyfunction]
pub fn default_sim_options_json() -> String {
    serde_json::to_string(&SimOptions::default()).unwrap_or_default()
}

/// Validates options (JSON text, unknown fields are errors); returns them completed with
/// the defaults, as JSON text.
#[pyfunction]
pub fn validate_sim_options_json(options_json: &str) -> PyResult<String> {
    let options = SimOptions::from_json_str(options_json).map_err(to_py)?;
    Ok(serde_json::to_string(&options).unwrap_or_default())
}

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
    let result = detached_observed(py, None, |observer| {
        simulate_observed(&config, &options, observer)
    })?;
    let out = PyDict::new(py);
    let n_t = result.record.len();
    let points = result.point_names.len();
    // Every field is named, so a column added to `Record` fails to compile here until it
    // is passed on.
    let Record {
        t,
        positions,
        winch_force,
        link_force,
        elevation,
        azimuth,
        pitch,
        roll,
        heading,
        heading_reference,
        wind_speed_at_kite,
        apparent_wind_speed,
        alpha,
        tether_length,
        reel_speed,
        winch_torque,
        thrust,
        steering,
    } = result.record;
    for (name, column) in [
        ("t", t),
        ("winch_force", winch_force),
        ("link_force", link_force),
        ("elevation", elevation),
        ("azimuth", azimuth),
        ("pitch", pitch),
        ("roll", roll),
        ("heading", heading),
        ("heading_reference", heading_reference),
        ("wind_speed_at_kite", wind_speed_at_kite),
        ("apparent_wind_speed", apparent_wind_speed),
        ("alpha", alpha),
        ("tether_length", tether_length),
        ("reel_speed", reel_speed),
        ("winch_torque", winch_torque),
        ("thrust", thrust),
        ("steering", steering),
    ] {
        out.set_item(name, column.into_pyarray(py))?;
    }
    let positions = positions.into_pyarray(py).reshape([n_t, points, 3])?;
    out.set_item("positions", positions)?;
    out.set_item("point_names", result.point_names)?;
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
    meta.set_item("events", result.events)?;
    meta.set_item("tether_length", result.tether_length)?;
    meta.set_item("warmup", result.warmup)?;
    meta.set_item("drone_energy", result.drone_energy)?;
    let outcome = PyDict::new(py);
    outcome.set_item("status", result.outcome.reason.name())?;
    outcome.set_item("t", result.outcome.t)?;
    outcome.set_item("reason", result.outcome.message)?;
    meta.set_item("outcome", outcome)?;
    out.set_item("metadata", meta)?;
    Ok(out)
}
