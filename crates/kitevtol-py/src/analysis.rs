//! Steady-state analysis across the boundary: equilibria, maps, minimum wind, drone sizing.
//! Configurations arrive as JSON text, axes as 1-D numpy arrays (copied), results leave as
//! numpy arrays; the work runs without the GIL.

use crate::config::parse;
use crate::errors::detached;
use kitevtol_core::analysis::{self, PointKite};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;

/// Elevations β [rad] of every feasible equilibrium at wind `v_w`, reel speed `v_ro` [m/s] and
/// pitch [rad], sorted (eq. 5-8; eq. 1-4 for `v_ro = 0`).
#[pyfunction]
pub fn equilibrium_elevations<'py>(
    py: Python<'py>,
    config_json: &str,
    v_w: f64,
    v_ro: f64,
    pitch: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let config = parse(config_json)?;
    let roots = detached(py, move || {
        let kite = PointKite::new(&config)?;
        Ok(analysis::equilibria(&kite, v_w, v_ro, pitch)?
            .iter()
            .map(|e| e.elevation)
            .collect::<Vec<_>>())
    })?;
    Ok(roots.into_pyarray(py))
}

type MapArrays<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<u8>>);

fn map_out<'py>(py: Python<'py>, map: analysis::EquilibriumMap) -> PyResult<MapArrays<'py>> {
    let shape = [map.rows, map.cols];
    let elevation = map.elevation.into_pyarray(py).reshape(shape)?;
    let count = map.root_count.into_pyarray(py).reshape(shape)?;
    Ok((elevation, count))
}

/// Parking map (figure 4): `(elevation, root_count)` of shape `(len(v_w), len(pitch))`.
#[pyfunction]
pub fn parking_map<'py>(
    py: Python<'py>,
    config_json: &str,
    v_w: PyReadonlyArray1<'py, f64>,
    pitch: PyReadonlyArray1<'py, f64>,
) -> PyResult<MapArrays<'py>> {
    let config = parse(config_json)?;
    let (winds, pitches) = (v_w.as_array().to_vec(), pitch.as_array().to_vec());
    let map = detached(py, move || {
        analysis::parking_map(&PointKite::new(&config)?, &winds, &pitches)
    })?;
    map_out(py, map)
}

/// Reel map (figures 5, 6): `(elevation, root_count)` of shape `(len(v_w), len(v_ro))`.
#[pyfunction]
pub fn reel_map<'py>(
    py: Python<'py>,
    config_json: &str,
    v_w: PyReadonlyArray1<'py, f64>,
    v_ro: PyReadonlyArray1<'py, f64>,
    pitch: f64,
) -> PyResult<MapArrays<'py>> {
    let config = parse(config_json)?;
    let (winds, reels) = (v_w.as_array().to_vec(), v_ro.as_array().to_vec());
    let map = detached(py, move || {
        analysis::reel_map(&PointKite::new(&config)?, &winds, &reels, pitch)
    })?;
    map_out(py, map)
}

/// Lowest wind speed with a feasible equilibrium and its elevation: `(v_w [m/s], β [rad])`.
#[pyfunction]
pub fn min_wind_speed(
    py: Python<'_>,
    config_json: &str,
    pitch: f64,
    v_ro: f64,
) -> PyResult<(f64, f64)> {
    let config = parse(config_json)?;
    detached(py, move || {
        analysis::min_wind_speed(&PointKite::new(&config)?, pitch, v_ro)
    })
}

/// Drone sizing (eq. 9-10): `(power [W], battery, motor, drone mass [kg], max thrust [N])`.
#[pyfunction]
pub fn size_drone(py: Python<'_>, config_json: &str) -> PyResult<(f64, f64, f64, f64, f64)> {
    let config = parse(config_json)?;
    detached(py, move || {
        let s = analysis::size_drone(&config.drone, config.kite.total_mass(), &config.environment)?;
        Ok((
            s.power,
            s.battery_mass,
            s.motor_mass,
            s.drone_mass,
            s.max_thrust,
        ))
    })
}

/// Fastest reel-in speed [m/s] at wind `v_w` [m/s] and pitch [rad] that keeps a feasible
/// equilibrium with β ≤ 90° (the landing speed of the reel-in map).
#[pyfunction]
pub fn landing_reel_speed(
    py: Python<'_>,
    config_json: &str,
    v_w: f64,
    pitch: f64,
) -> PyResult<f64> {
    let config = parse(config_json)?;
    detached(py, move || {
        analysis::landing_reel_speed(
            &PointKite::new(&config)?,
            v_w,
            pitch,
            config.winch.max_speed,
        )
    })
}

/// `(mode, release_altitude, wind_at_release, parking_elevation, path_angle, reel_out_speed,
/// landing_reel_speed, reason)` of [`launch_decision`].
type Decision = (&'static str, f64, f64, f64, f64, f64, f64, String);

/// The launch/landing decision of section VI for a measured `w20` [m/s] and pitch [rad].
#[pyfunction]
pub fn launch_decision(
    py: Python<'_>,
    config_json: &str,
    w20: f64,
    pitch: f64,
) -> PyResult<Decision> {
    let config = parse(config_json)?;
    detached(py, move || {
        let d = analysis::launch_decision(&config, w20, pitch)?;
        Ok((
            d.mode.name(),
            d.release_altitude,
            d.wind_at_release,
            d.parking_elevation,
            d.path_angle,
            d.reel_out_speed,
            d.landing_reel_speed,
            d.reason,
        ))
    })
}
