//! The exceptions of kitevtol, defined here and re-exported by `kitevtol.errors`: one class
//! per kind of engine error, all rooted at `KitevtolError`, and the one mapping from
//! [`kitevtol_core::Error`] to them.
//!
//! `KitevtolError`, `NoSolutionError` and `IoError` are plain exception types
//! ([`pyo3::create_exception!`]). `ConfigError` must also be a `ValueError` and carries
//! `field`, `value`, `allowed`; `SimulationError` carries `t` and `reason`. An exception
//! `#[pyclass]` can have one base only (and none under the abi3 of Python < 3.12), so these
//! two are made once, at import, the way the C API makes an exception with several bases
//! (`type(name, bases, namespace)`): `ConfigError(KitevtolError, ValueError)`,
//! `SimulationError(KitevtolError)`, each with an `__init__` written here in Rust that
//! stores the message as the only argument (so `str(e)` is the message) and the fields as
//! attributes.

use std::time::{Duration, Instant};

use kitevtol_core::Error;
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyCFunction, PyDict, PyTuple, PyType};

create_exception!(
    kitevtol,
    KitevtolError,
    PyException,
    "Base class of every error kitevtol raises on purpose."
);
create_exception!(
    kitevtol,
    NoSolutionError,
    KitevtolError,
    "A well-posed problem without a solution (e.g. drone sizing eq. 9 has no fixed point)."
);
create_exception!(
    kitevtol,
    IoError,
    KitevtolError,
    "Reading or writing a file or a format failed."
);

/// `ConfigError.__init__(self, message, field="", value="", allowed="")`.
#[pyfunction]
#[pyo3(signature = (instance, /, message, field = String::new(), value = String::new(), allowed = String::new()))]
fn config_error_init(
    instance: &Bound<'_, PyAny>,
    message: String,
    field: String,
    value: String,
    allowed: String,
) -> PyResult<()> {
    exception_init(instance, message)?;
    instance.setattr("field", field)?;
    instance.setattr("value", value)?;
    instance.setattr("allowed", allowed)
}

/// `SimulationError.__init__(self, message, t=nan, reason="")`.
#[pyfunction]
#[pyo3(signature = (instance, /, message, t = f64::NAN, reason = String::new()))]
fn simulation_error_init(
    instance: &Bound<'_, PyAny>,
    message: String,
    t: f64,
    reason: String,
) -> PyResult<()> {
    exception_init(instance, message)?;
    instance.setattr("t", t)?;
    instance.setattr("reason", reason)
}

/// `Exception.__init__(instance, message)`: `args == (message,)`, so `str(e) == message`.
fn exception_init(instance: &Bound<'_, PyAny>, message: String) -> PyResult<()> {
    let py = instance.py();
    py.get_type::<PyException>()
        .getattr("__init__")?
        .call1((instance, message))?;
    Ok(())
}

static CONFIG_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static SIMULATION_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

/// `type(name, bases, {...})`: a public exception class of module `kitevtol` whose
/// `__init__` is the Rust function `init` (bound to the instance by `functools.partialmethod`,
/// as a builtin function is not a descriptor).
fn exception_type<'py>(
    py: Python<'py>,
    name: &str,
    bases: Bound<'py, PyTuple>,
    init: Bound<'py, PyCFunction>,
    doc: &str,
) -> PyResult<Py<PyType>> {
    let namespace = PyDict::new(py);
    namespace.set_item("__module__", "kitevtol")?;
    namespace.set_item("__doc__", doc)?;
    let partialmethod = py.import("functools")?.getattr("partialmethod")?;
    namespace.set_item("__init__", partialmethod.call1((init,))?)?;
    let made = py.get_type::<PyType>().call1((name, bases, namespace))?;
    Ok(made.cast_into::<PyType>()?.unbind())
}

/// `kitevtol.ConfigError(message, field="", value="", allowed="")`.
pub fn config_error_type(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    CONFIG_ERROR
        .get_or_try_init(py, || {
            let bases = PyTuple::new(
                py,
                [
                    py.get_type::<KitevtolError>(),
                    py.get_type::<PyValueError>(),
                ],
            )?;
            exception_type(
                py,
                "ConfigError",
                bases,
                wrap_pyfunction!(config_error_init, py)?,
                "An input outside its allowed range or of the wrong form (a ValueError).\n\n\
                 Attributes: ``field`` (dotted path, e.g. ``\"kite.area\"``), ``value`` (as \
                 text) and ``allowed`` (the allowed range or form).",
            )
        })
        .map(|t| t.bind(py))
}

/// `kitevtol.SimulationError(message, t=nan, reason="")`.
pub fn simulation_error_type(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    SIMULATION_ERROR
        .get_or_try_init(py, || {
            let bases = PyTuple::new(py, [py.get_type::<KitevtolError>()])?;
            exception_type(
                py,
                "SimulationError",
                bases,
                wrap_pyfunction!(simulation_error_init, py)?,
                "A simulation that diverged or broke an invariant; ``t`` is when [s], \
                 ``reason`` why.",
            )
        })
        .map(|t| t.bind(py))
}

/// Adds every exception class to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("KitevtolError", py.get_type::<KitevtolError>())?;
    m.add("NoSolutionError", py.get_type::<NoSolutionError>())?;
    m.add("IoError", py.get_type::<IoError>())?;
    m.add("ConfigError", config_error_type(py)?)?;
    m.add("SimulationError", simulation_error_type(py)?)?;
    Ok(())
}

/// Converts an engine error into the matching exception.
pub fn to_py(err: Error) -> PyErr {
    Python::attach(|py| build(py, &err).unwrap_or_else(|failure| failure))
}

fn build(py: Python<'_>, err: &Error) -> PyResult<PyErr> {
    let message = err.to_string();
    let instance = match err {
        Error::Config {
            field,
            value,
            allowed,
        } => config_error_type(py)?.call1((message, field, value, allowed))?,
        Error::NoSolution(_) => return Ok(NoSolutionError::new_err(message)),
        Error::Simulation { t, reason } => {
            simulation_error_type(py)?.call1((message, *t, reason))?
        }
        Error::Io(_) => return Ok(IoError::new_err(message)),
        Error::Interrupted { .. } => return Ok(PyKeyboardInterrupt::new_err(message)),
    };
    Ok(PyErr::from_value(instance))
}

/// Longest wall time between two looks at Python's pending signals during a long run.
pub const SIGNAL_CHECK_INTERVAL: Duration = Duration::from_millis(20);

/// Runs a long computation without the GIL. `work` gets an observer to call with the
/// simulated time [s] after each step of its own; at most every [`SIGNAL_CHECK_INTERVAL`] of
/// wall time the observer re-attaches, calls `progress(t)` if given and lets Python run its
/// signal handlers. An exception from either (KeyboardInterrupt for Ctrl-C) stops the work
/// (the observer returns `false`, the work returns [`Error::Interrupted`]) and is raised as
/// itself; any other error is converted.
pub fn detached_observed<T: Send>(
    py: Python<'_>,
    progress: Option<&Py<PyAny>>,
    work: impl Send + FnOnce(&mut dyn FnMut(f64) -> bool) -> kitevtol_core::Result<T>,
) -> PyResult<T> {
    let mut stop: Option<PyErr> = None;
    let outcome = py.detach(|| {
        let mut last_check = Instant::now();
        let mut observer = |t: f64| {
            if last_check.elapsed() < SIGNAL_CHECK_INTERVAL {
                return true;
            }
            last_check = Instant::now();
            let polled = Python::attach(|py| {
                if let Some(callback) = progress {
                    callback.call1(py, (t,))?;
                }
                py.check_signals()
            });
            match polled {
                Ok(()) => true,
                Err(e) => {
                    stop = Some(e);
                    false
                }
            }
        };
        work(&mut observer)
    });
    match outcome {
        Ok(value) => Ok(value),
        Err(Error::Interrupted { t }) => Err(stop
            .take()
            .unwrap_or_else(|| to_py(Error::Interrupted { t }))),
        Err(e) => Err(to_py(e)),
    }
}

/// Runs `work` without the GIL (inputs must already be Rust values) and converts its error.
/// For calls that end in well under a second; a long run polls for Ctrl-C instead
/// ([`detached_observed`]).
pub fn detached<T: Send>(
    py: Python<'_>,
    work: impl Send + FnOnce() -> kitevtol_core::Result<T>,
) -> PyResult<T> {
    py.detach(work).map_err(to_py)
}
