//! The controllers' design tools across the boundary: the launch path (paper eq. 25-30) and
//! the LQR gain (the Riccati solve behind the winch's length controller, eq. 61-62).

use crate::errors::{detached, to_py};
use kitevtol_core::control::LaunchPath;
use nalgebra::{DMatrix, Vector3};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

/// Points as an (N, 3) array [m].
fn rows<'py>(py: Python<'py>, points: &[Vector3<f64>]) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((points.len(), 3), |(i, j)| points[i][j]).into_pyarray(py)
}

/// The launch path of eq. 25-30 in the W frame (x downwind, z up).
#[pyclass(name = "LaunchPath", module = "kitevtol._core", frozen)]
pub struct PyLaunchPath {
    inner: LaunchPath,
}

#[pymethods]
impl PyLaunchPath {
    /// The path for h_i `initial_height` [m], γ_l `path_angle` [rad], h_r `release_altitude` [m].
    #[new]
    fn new(initial_height: f64, path_angle: f64, release_altitude: f64) -> PyResult<Self> {
        LaunchPath::new(initial_height, path_angle, release_altitude)
            .map(|inner| Self { inner })
            .map_err(to_py)
    }

    /// Waypoints w1 … w6 (6, 3) [m].
    #[getter]
    fn waypoints<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, self.inner.waypoints())
    }

    /// Circle centres c1 … c3 (3, 3) [m].
    #[getter]
    fn centers<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, self.inner.centers())
    }

    /// Radii r1 … r3 (3,) [m].
    #[getter]
    fn radii<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.radii().to_vec().into_pyarray(py)
    }

    /// Total length [m].
    #[getter]
    fn length(&self) -> f64 {
        self.inner.length()
    }

    /// `n` ≥ 2 points (n, 3) [m] equally spaced in arc length from w1 round to w1.
    fn sample<'py>(&self, py: Python<'py>, n: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let points = self.inner.sample(n).map_err(to_py)?;
        Ok(rows(py, &points))
    }
}

/// A 2-D float array as a matrix.
fn matrix(a: &PyReadonlyArray2<'_, f64>) -> DMatrix<f64> {
    let view = a.as_array();
    let [rows, cols] = [a.shape()[0], a.shape()[1]];
    DMatrix::from_fn(rows, cols, |i, j| view[[i, j]])
}

/// The LQR gain K (m, n) of u = −K x for ẋ = A x + B u with weights Q, R.
#[pyfunction]
pub fn lqr<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'py, f64>,
    b: PyReadonlyArray2<'py, f64>,
    q: PyReadonlyArray2<'py, f64>,
    r: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (a, b, q, r) = (matrix(&a), matrix(&b), matrix(&q), matrix(&r));
    let k = detached(py, move || kitevtol_core::control::lqr(&a, &b, &q, &r))?;
    Ok(Array2::from_shape_fn((k.nrows(), k.ncols()), |(i, j)| k[(i, j)]).into_pyarray(py))
}
