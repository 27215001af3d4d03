//! The launch and landing scenarios across the boundary (`kitevtol_core::scenario`): JSON in
//! (configuration and `ScenarioOptions`), a dict of numpy arrays, the verdict, the metrics,
//! the phases, the planned path and metadata out.
//!
//! As for `simulate` (`crate::sim`) the run holds no GIL; between control samples it
//! re-attaches at most every `SIGNAL_CHECK_INTERVAL` of wall time to call the optional
//! `progress(t)` callable (simulated time [s]) and to let Python run its signal handlers:
//! Ctrl-C stops the run and raises `KeyboardInterrupt`, an exception raised by `progress`
//! stops it and propagates. The recorded columns move into numpy arrays without copies.

use crate::config::parse;
use crate::errors::{detached_observed, to_py};
use kitevtol_core::scenario::{
    Resolved, Scenario, ScenarioOptions, ScenarioResult, Series, run_scenario_observed,
};
use nalgebra::Vector3;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// Points of the sampled planned path in the result.
const PATH_SAMPLES: usize = 400;

/// The scenario names, as the command line spells them.
#[pyfunction]
pub fn scenario_names() -> Vec<&'static str> {
    Scenario::ALL.iter().map(|s| s.name()).collect()
}

/// The default options (`ScenarioOptions::default()`) as JSON text.
#[pyfunction]
pub fn default_scenario_options_json() -> String {
    serde_json::to_string(&ScenarioOptions::default()).unwrap_or_default()
}

/// Validates options (JSON text) for `scenario` (unknown fields, and parameters the
/// scenario does not use, are errors); returns them completed with the defaults as JSON
/// text, and the scenario's parameters with its defaults filled in (`None`: not used).
#[pyfunction]
pub fn validate_scenario_options<'py>(
    py: Python<'py>,
    scenario: &str,
    options_json: &str,
) -> PyResult<(String, Bound<'py, PyDict>)> {
    let scenario = Scenario::from_name(scenario).map_err(to_py)?;
    let options = ScenarioOptions::from_json_str(scenario, options_json).map_err(to_py)?;
    let resolved = options.resolve(scenario).map_err(to_py)?;
    Ok((
        serde_json::to_string(&options).unwrap_or_default(),
        parameters(py, &resolved)?,
    ))
}

/// The resolved parameters as a dict, `None` for the ones the scenario does not use. By
/// field, not by an exhaustive pattern: the core grows parameters while this is written; one
/// missing here is still used by the run, only not reported in `parameters`.
fn parameters<'py>(py: Python<'py>, r: &Resolved) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    for (name, value) in [
        ("w20", r.w20),
        ("time_limit", r.time_limit),
        ("release_altitude", r.release_altitude),
        ("path_angle", r.path_angle),
        ("drone_speed", r.drone_speed),
        ("initial_height", r.initial_height),
        ("tether_slack", r.tether_slack),
        ("return_speed", r.return_speed),
        ("reel_speed", r.reel_speed),
        ("parking_altitude", r.parking_altitude),
        ("min_tether_length", r.min_tether_length),
        ("mast_elevation", r.mast_elevation),
        ("mast_tether_length", r.mast_tether_length),
    ] {
        out.set_item(name, value.is_finite().then_some(value))?;
    }
    Ok(out)
}

/// Points as an (N, 3) array [m], shifted by `origin`.
fn rows<'py>(
    py: Python<'py>,
    points: &[Vector3<f64>],
    origin: &Vector3<f64>,
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((points.len(), 3), |(i, j)| points[i][j] + origin[j]).into_pyarray(py)
}

/// Runs `scenario` on the system `config_json` with `options_json` (the fields of
/// `ScenarioOptions`). Returns a dict: one 1-D array per scalar signal, (n_t, 3) arrays for
/// the 3-vectors, `positions` (n_t, n_points, 3), `point_names`, `verdict` (success,
/// reason, t, message), `metrics` (`None`: did not happen), `phases` ([(name, t_start)]),
/// `parameters`, `path` (the planned path in W, or `None`) and `metadata`.
#[pyfunction]
#[pyo3(signature = (config_json, scenario, options_json, progress = None))]
pub fn run_scenario<'py>(
    py: Python<'py>,
    config_json: &str,
    scenario: &str,
    options_json: &str,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let config = parse(config_json)?;
    let scenario = Scenario::from_name(scenario).map_err(to_py)?;
    let options = ScenarioOptions::from_json_str(scenario, options_json).map_err(to_py)?;
    let result = detached_observed(py, progress.as_ref(), |observer| {
        run_scenario_observed(&config, scenario, &options, observer)
    })?;
    convert(py, result)
}

/// The recorded columns of `series` into `out`, moved into numpy arrays without copies: one
/// 1-D array per scalar signal (`phase` as integers), (n_t, 3) arrays for the 3-vectors,
/// `positions` (n_t, n_points, 3) and `point_names`.
pub(crate) fn put_series<'py>(
    py: Python<'py>,
    out: &Bound<'py, PyDict>,
    series: Series,
    point_names: Vec<String>,
) -> PyResult<()> {
    let n_t = series.len();
    let points = point_names.len();
    // Every field named: a column added to `Series` fails to compile here until passed on.
    let Series {
        t,
        phase,
        positions,
        kite_position,
        drone_position,
        drone_velocity,
        drone_velocity_reference,
        drone_velocity_command,
        thrust,
        tether_force,
        link_force,
        tether_length,
        reel_speed,
        reel_speed_set_point,
        elevation,
        azimuth,
        pitch,
        roll,
        heading,
        heading_reference,
        steering,
        apparent_wind_speed,
    } = series;
    let phase: Vec<i64> = phase.into_iter().map(|p| p as i64).collect();
    out.set_item("phase", phase.into_pyarray(py))?;
    for (name, column) in [
        ("t", t),
        ("tether_force", tether_force),
        ("link_force", link_force),
        ("tether_length", tether_length),
        ("reel_speed", reel_speed),
        ("reel_speed_set_point", reel_speed_set_point),
        ("elevation", elevation),
        ("azimuth", azimuth),
        ("pitch", pitch),
        ("roll", roll),
        ("heading", heading),
        ("heading_reference", heading_reference),
        ("steering", steering),
        ("apparent_wind_speed", apparent_wind_speed),
    ] {
        out.set_item(name, column.into_pyarray(py))?;
    }
    for (name, column) in [
        ("kite_position", kite_position),
        ("drone_position", drone_position),
        ("drone_velocity", drone_velocity),
        ("drone_velocity_reference", drone_velocity_reference),
        ("drone_velocity_command", drone_velocity_command),
        ("thrust", thrust),
    ] {
        out.set_item(name, column.into_pyarray(py).reshape([n_t, 3])?)?;
    }
    out.set_item(
        "positions",
        positions.into_pyarray(py).reshape([n_t, points, 3])?,
    )?;
    out.set_item("point_names", point_names)?;
    Ok(())
}

/// The result as a dict of numpy arrays and plain values.
fn convert<'py>(py: Python<'py>, result: ScenarioResult) -> PyResult<Bound<'py, PyDict>> {
    let ScenarioResult {
        scenario,
        parameters: resolved,
        verdict,
        metrics,
        phases,
        series,
        point_names,
        segments,
        path,
        path_origin,
        max_thrust,
        stats,
        wall_time,
        real_time_factor,
    } = result;
    let out = PyDict::new(py);
    put_series(py, &out, series, point_names)?;

    let v = PyDict::new(py);
    v.set_item("success", verdict.success())?;
    v.set_item("reason", verdict.reason())?;
    v.set_item("t", verdict.t)?;
    v.set_item("message", &verdict.message)?;
    out.set_item("verdict", v)?;

    // An infinity is an extremum over no sample (the run could not start): `None`, as
    // for what did not happen. NaN passes through, so that tests see it.
    let m = PyDict::new(py);
    for (name, value) in metrics.named() {
        m.set_item(name, value.filter(|x| !x.is_infinite()))?;
    }
    out.set_item("metrics", m)?;

    let ph = PyList::empty(py);
    for (p, t) in &phases {
        ph.append((p.name(), *t))?;
    }
    out.set_item("phases", ph)?;
    out.set_item("parameters", parameters(py, &resolved)?)?;

    match path {
        Some(path) => {
            let p = PyDict::new(py);
            p.set_item("waypoints", rows(py, path.waypoints(), &path_origin))?;
            p.set_item("centers", rows(py, path.centers(), &path_origin))?;
            p.set_item("radii", path.radii().to_vec().into_pyarray(py))?;
            p.set_item("length", path.length())?;
            p.set_item("origin", path_origin.as_slice().to_vec().into_pyarray(py))?;
            let sampled = path.sample(PATH_SAMPLES).map_err(to_py)?;
            p.set_item("polyline", rows(py, &sampled, &path_origin))?;
            out.set_item("path", p)?;
        }
        None => out.set_item("path", py.None())?,
    }

    let meta = PyDict::new(py);
    meta.set_item("scenario", scenario.name())?;
    meta.set_item("wall_time", wall_time)?;
    meta.set_item("real_time_factor", real_time_factor)?;
    meta.set_item("segments", segments)?;
    meta.set_item("max_thrust", max_thrust)?;
    meta.set_item("rhs_calls", stats.rhs_calls)?;
    meta.set_item("jacobians", stats.jacobians)?;
    meta.set_item("factorizations", stats.factorizations)?;
    meta.set_item("dense_factorizations", stats.dense_factorizations)?;
    meta.set_item("accepted_steps", stats.accepted)?;
    meta.set_item("rejected_steps", stats.rejected)?;
    out.set_item("metadata", meta)?;
    Ok(out)
}
