//! The one mapping from engine errors to Python exceptions (`kitevtol.errors`): one class per
//! error kind, all rooted at `KitevtolError`.

use kitevtol_core::Error;
use pyo3::prelude::*;

/// Converts an engine error into the matching exception of `kitevtol.errors`.
pub fn to_py(err: Error) -> PyErr {
    Python::attach(|py| match build(py, &err) {
        Ok(e) => e,
        Err(import_failure) => import_failure,
    })
}

fn build(py: Python<'_>, err: &Error) -> PyResult<PyErr> {
    let module = py.import("kitevtol.errors")?;
    let message = err.to_string();
    let instance = match err {
        Error::Config {
            field,
            value,
            allowed,
        } => module.getattr("ConfigError")?.call1((
            message,
            field.as_str(),
            value.as_str(),
            allowed.as_str(),
        ))?,
        Error::NoSolution(_) => module.getattr("NoSolutionError")?.call1((message,))?,
        Error::Simulation { t, reason } => {
            module
                .getattr("SimulationError")?
                .call1((message, *t, reason.as_str()))?
        }
        Error::Io(_) => module.getattr("KitevtolError")?.call1((message,))?,
        Error::Interrupted { .. } => {
            return Ok(pyo3::exceptions::PyKeyboardInterrupt::new_err(message));
        }
    };
    Ok(PyErr::from_value(instance))
}

/// Runs `work` without the GIL (inputs must already be Rust values) and converts its error.
/// Without the GIL the work cannot see Ctrl-C; every call is bounded instead (simulations to
/// 3600 s simulated), and a pending Ctrl-C is raised when it returns.
pub fn detached<T: Send>(
    py: Python<'_>,
    work: impl Send + FnOnce() -> kitevtol_core::Result<T>,
) -> PyResult<T> {
    py.detach(work).map_err(to_py)
}
