//! The coupled plant across the boundary: right-hand side, parked and mast states, outputs
//! and derived parameters (for users and for the independent NumPy check). Uniform wind.

use crate::config::parse;
use crate::errors::{detached, to_py};
use kitevtol_core::Error;
use kitevtol_core::integrate::OdeSystem;
use kitevtol_core::model::{
    KiteControls, ParkedState, Plant as CorePlant, PlantInputs, PlantOptions, PlantParams,
    WinchInput, mast_state, parked_state,
};
use kitevtol_core::wind::UniformWind;
use nalgebra::Vector3;
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The plant of kitevtol.model (state layout, RHS, equilibria) in a uniform wind.
#[pyclass(module = "kitevtol._core", name = "Plant")]
pub struct Plant {
    inner: CorePlant<UniformWind>,
}

fn vec3(field: &str, v: &[f64]) -> PyResult<Vector3<f64>> {
    if v.len() != 3 || v.iter().any(|c| !c.is_finite()) {
        return Err(to_py(Error::config(
            field,
            format!("{v:?}"),
            "three finite numbers",
        )));
    }
    Ok(Vector3::new(v[0], v[1], v[2]))
}

fn finite(field: &str, v: f64) -> PyResult<f64> {
    in_range(field, v, f64::NEG_INFINITY, f64::INFINITY)
}

fn in_range(field: &str, v: f64, min: f64, max: f64) -> PyResult<f64> {
    kitevtol_core::error::check_range(field, v, min, max).map_err(to_py)?;
    Ok(v)
}

impl Plant {
    fn state(&self, x: &PyReadonlyArray1<'_, f64>) -> PyResult<Vec<f64>> {
        let x: Vec<f64> = x.as_array().iter().copied().collect();
        let dim = self.inner.dim();
        if x.len() != dim {
            return Err(to_py(Error::config(
                "x",
                format!("{} numbers", x.len()),
                format!("{dim} numbers"),
            )));
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(to_py(Error::config(
                "x",
                "non-finite entries",
                "finite numbers",
            )));
        }
        Ok(x)
    }

    fn parked_dict<'py>(py: Python<'py>, s: &ParkedState) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("state", PyArray1::from_slice(py, &s.state))?;
        d.set_item("holding_torque", s.holding_torque)?;
        d.set_item("residual", s.residual)?;
        d.set_item("iterations", s.iterations)?;
        Ok(d)
    }
}

#[pymethods]
impl Plant {
    /// A plant for `segments` tether segments in the uniform wind `wind` [m/s] (W frame);
    /// `aerodynamics=False` switches all air forces off (conservation checks).
    #[new]
    #[pyo3(signature = (config_json, segments = 6, wind = vec![0.0, 0.0, 0.0], aerodynamics = true))]
    fn new(config_json: &str, segments: i64, wind: Vec<f64>, aerodynamics: bool) -> PyResult<Self> {
        let cfg = parse(config_json)?;
        let wind = vec3("wind", &wind)?;
        let options = PlantOptions {
            aerodynamics,
            ..PlantOptions::default()
        };
        let segments = usize::try_from(segments)
            .map_err(|_| to_py(Error::config("segments", segments, "a positive integer")))?;
        let params = PlantParams::new(&cfg, segments, options).map_err(to_py)?;
        Ok(Self {
            inner: CorePlant::new(params, UniformWind(wind)),
        })
    }

    /// State dimension 6 (n + 5) + 2.
    #[getter]
    fn dim(&self) -> usize {
        self.inner.dim()
    }

    /// Names of the state components in order (`tether_1.x`, …, `kcu.vz`, `theta_w`, `omega_w`).
    #[getter]
    fn names(&self) -> Vec<String> {
        self.inner.layout().names()
    }

    /// Sets the inputs held until the next call (all reset to their defaults first). The winch
    /// follows `winch_torque` [N m] if given, otherwise the speed set-point `winch_speed` [m/s].
    #[pyo3(signature = (*, winch_torque = None, winch_speed = 0.0, steering = 0.0, depower = 0.0,
        thrust = vec![0.0, 0.0, 0.0], disturbance = vec![0.0, 0.0, 0.0], link_attached = false,
        mast_attached = false))]
    #[allow(clippy::too_many_arguments)]
    fn set_inputs(
        &mut self,
        winch_torque: Option<f64>,
        winch_speed: f64,
        steering: f64,
        depower: f64,
        thrust: Vec<f64>,
        disturbance: Vec<f64>,
        link_attached: bool,
        mast_attached: bool,
    ) -> PyResult<()> {
        let winch = match winch_torque {
            Some(m) => WinchInput::Torque(finite("winch_torque", m)?),
            None => WinchInput::DriveSpeed(finite("winch_speed", winch_speed)?),
        };
        self.inner.inputs = PlantInputs {
            winch,
            kite: KiteControls {
                steering: in_range("steering", steering, -1.0, 1.0)?,
                depower: finite("depower", depower)?,
            },
            thrust: vec3("thrust", &thrust)?,
            disturbance: vec3("disturbance", &disturbance)?,
            link_attached,
            mast_attached,
        };
        Ok(())
    }

    /// ẋ = f(t, x) with the current inputs.
    fn rhs<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        x: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let x = self.state(&x)?;
        let mut dx = vec![0.0; x.len()];
        self.inner.rhs(finite("t", t)?, &x, &mut dx);
        if dx.iter().any(|v| !v.is_finite()) {
            // Coincident points (a zero-length spring or plate) have no direction.
            return Err(to_py(Error::config(
                "x",
                "a degenerate state (coincident points)",
                "a state whose connected points are apart",
            )));
        }
        Ok(dx.into_pyarray(py))
    }

    /// The kite parked at `tether_length` [m] (static equilibrium at full stiffness): a dict
    /// with `state`, `holding_torque` [N m], `residual` [N], `iterations`.
    fn parked_state<'py>(
        &self,
        py: Python<'py>,
        tether_length: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let s = detached(py, || parked_state(&self.inner, tether_length))?;
        Self::parked_dict(py, &s)
    }

    /// The kite held by a mast with its KCU at `kcu` [m], the tether hanging: the same dict
    /// as `parked_state`. The plant keeps this mast (it holds while `mast_attached`).
    fn mast_state<'py>(
        &mut self,
        py: Python<'py>,
        tether_length: f64,
        kcu: Vec<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let kcu = vec3("kcu", &kcu)?;
        let (s, mast) = detached(py, || mast_state(&self.inner, tether_length, &kcu))?;
        self.inner.mast = Some(mast);
        Self::parked_dict(py, &s)
    }

    /// Sensed outputs at (t, x): positions, forces, attitude (eq. 45-50), apparent wind, α.
    fn outputs<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        x: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let x = self.state(&x)?;
        let o = self.inner.outputs(finite("t", t)?, &x);
        let d = PyDict::new(py);
        let v = |v: Vector3<f64>| [v.x, v.y, v.z];
        d.set_item("kite_position", v(o.kite_position))?;
        d.set_item("kite_velocity", v(o.kite_velocity))?;
        d.set_item("kcu_position", v(o.kcu_position))?;
        d.set_item("drone_position", v(o.drone_position))?;
        d.set_item("drone_velocity", v(o.drone_velocity))?;
        d.set_item("tether_length", o.tether_length)?;
        d.set_item("reel_speed", o.reel_speed)?;
        d.set_item("tether_force", o.tether_force)?;
        d.set_item("winch_torque", o.winch_torque)?;
        d.set_item("link_force", v(o.link_force))?;
        d.set_item("link_tension", o.link_tension)?;
        d.set_item("thrust", v(o.thrust))?;
        d.set_item("mast_force", v(o.mast_force))?;
        d.set_item("elevation", o.elevation)?;
        d.set_item("azimuth", o.azimuth)?;
        d.set_item("roll", o.roll)?;
        d.set_item("pitch", o.pitch)?;
        d.set_item("heading", o.heading)?;
        d.set_item("apparent_wind", v(o.apparent_wind))?;
        d.set_item("alpha", o.alpha)?;
        Ok(d)
    }

    /// Mechanical energy [J] (kinetic, gravitational, elastic; ground, mast, link excluded).
    fn mechanical_energy(&self, x: PyReadonlyArray1<'_, f64>) -> PyResult<f64> {
        let x = self.state(&x)?;
        Ok(self.inner.mechanical_energy(&x))
    }

    /// Derived parameters the configuration does not spell out: drone mass and thrust limit
    /// (sizing, eq. 9-10), the plant options' defaults, the drum-side winch parameters.
    fn derived<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let p = &self.inner.params;
        let o = &p.options;
        let d = PyDict::new(py);
        d.set_item("drone_mass", p.drone_mass)?;
        d.set_item("max_thrust", p.max_thrust)?;
        d.set_item("winch_inertia", p.winch_inertia)?;
        d.set_item("winch_friction", p.winch_friction)?;
        d.set_item("winch_speed_gain", o.winch_speed_gain)?;
        d.set_item("min_tether_length", p.min_tether_length)?;
        d.set_item("bridle_stiffness", o.bridle_stiffness)?;
        d.set_item("kcu_drag_area", o.kcu_drag_area)?;
        d.set_item("drone_drag_area", o.drone_drag_area)?;
        d.set_item(
            "link",
            (
                o.link.length,
                o.link.stiffness,
                o.link.damping,
                o.link.smoothing,
            ),
        )?;
        let g = &o.ground;
        d.set_item(
            "ground",
            (g.stiffness, g.damping, g.friction, g.friction_speed),
        )?;
        Ok(d)
    }
}
