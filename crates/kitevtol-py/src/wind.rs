//! The wind across the boundary: shear, release altitude, Dryden series and the WindField.

use crate::config::parse;
use crate::errors::{detached, to_py};
use kitevtol_core::wind::{self, Shear, Wind};
use kitevtol_core::{Error, Result};
use nalgebra::Vector3;
use numpy::ndarray::{Array2, ArrayD};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayDyn, PyReadonlyArray1, PyReadonlyArray2};
use numpy::{PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;

type Series<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
);

/// Applies a fallible scalar function element-wise, keeping the shape.
fn map_array(values: ArrayD<f64>, f: impl Fn(f64) -> Result<f64>) -> Result<ArrayD<f64>> {
    let mut out = values;
    for x in out.iter_mut() {
        *x = f(*x)?;
    }
    Ok(out)
}

/// Mean wind U(h) [m/s] of the shear in `config_json` (its `wind` section, `w20` replaced
/// by the argument) at heights `h` [m], element-wise.
#[pyfunction]
pub fn wind_shear_speed<'py>(
    py: Python<'py>,
    config_json: &str,
    w20: f64,
    h: PyReadonlyArrayDyn<'py, f64>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let mut config = parse(config_json)?.wind;
    config.w20 = w20;
    let h = h.as_array().to_owned();
    let out = detached(py, move || {
        config.validate()?;
        let shear = Shear::new(&config);
        Ok(h.mapv(|z| shear.speed(z)))
    })?;
    Ok(out.into_pyarray(py))
}

/// Release altitude h_r [m] for each W20 in `w20` [m/s] (paper IV.A.1, docs/wind.md).
#[pyfunction]
pub fn wind_release_altitude<'py>(
    py: Python<'py>,
    w20: PyReadonlyArrayDyn<'py, f64>,
    v_required: f64,
    z0: f64,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let w20 = w20.as_array().to_owned();
    let out = detached(py, move || {
        map_array(w20, |w| wind::release_altitude(w, v_required, z0))
    })?;
    Ok(out.into_pyarray(py))
}

/// Smallest W20 [m/s] whose release altitude stays below each `h_max` [m] (docs/wind.md).
#[pyfunction]
pub fn wind_min_w20<'py>(
    py: Python<'py>,
    h_max: PyReadonlyArrayDyn<'py, f64>,
    v_required: f64,
    z0: f64,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let h_max = h_max.as_array().to_owned();
    let out = detached(py, move || {
        map_array(h_max, |h| wind::min_w20(h, v_required, z0))
    })?;
    Ok(out.into_pyarray(py))
}

/// Dryden turbulence at a fixed height and speed: (t, u, v, w) as arrays.
#[pyfunction]
pub fn wind_turbulence_series<'py>(
    py: Python<'py>,
    w20: f64,
    height: f64,
    speed: f64,
    dt: f64,
    duration: f64,
    seed: u64,
) -> PyResult<Series<'py>> {
    let s = detached(py, move || {
        wind::turbulence_series(w20, height, speed, dt, duration, seed)
    })?;
    Ok((
        s.t.into_pyarray(py),
        s.u.into_pyarray(py),
        s.v.into_pyarray(py),
        s.w.into_pyarray(py),
    ))
}

/// The engine's WindField (mean shear plus Dryden turbulence), queried in the W frame.
#[pyclass(name = "WindField", module = "kitevtol._core", frozen)]
pub struct PyWindField {
    inner: wind::WindField,
}

#[pymethods]
impl PyWindField {
    /// Builds the field of the configuration (JSON text) for times 0 ≤ t ≤ duration [s].
    #[new]
    fn new(py: Python<'_>, config_json: &str, duration: f64) -> PyResult<Self> {
        let config = parse(config_json)?.wind;
        let inner = detached(py, move || wind::WindField::new(&config, duration))?;
        Ok(Self { inner })
    }

    /// Wind velocity (N, 3) [m/s] at `points` (N, 3) [m] and times `t` (N,) [s].
    fn velocity<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
        t: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = points.shape()[0];
        if points.shape()[1] != 3 {
            return Err(to_py(Error::config(
                "points",
                format!("shape {:?}", points.shape()),
                "an array of shape (N, 3)",
            )));
        }
        if t.len() != n {
            return Err(to_py(Error::config(
                "t",
                format!("{} times for {n} points", t.len()),
                "one time per point (or a scalar)",
            )));
        }
        let (p, t) = (points.as_array(), t.as_array());
        let mut out = Array2::<f64>::zeros((n, 3));
        for (i, mut row) in out.rows_mut().into_iter().enumerate() {
            let v = self
                .inner
                .velocity(&Vector3::new(p[(i, 0)], p[(i, 1)], p[(i, 2)]), t[i]);
            row[0] = v.x;
            row[1] = v.y;
            row[2] = v.z;
        }
        Ok(out.into_pyarray(py))
    }

    /// Heights of the turbulence levels [m].
    fn level_heights(&self) -> Vec<f64> {
        self.inner.level_heights()
    }

    /// Speed V_k through the frozen field at each level [m/s] (the Dryden "airspeed").
    fn level_speeds(&self) -> Vec<f64> {
        self.inner.level_speeds()
    }

    /// Whether the point (x, y, z) [m] at time t [s] lies inside the generated span.
    fn covers(&self, point: [f64; 3], t: f64) -> bool {
        self.inner.covers(&Vector3::from(point), t)
    }
}
