//! The one error type of the engine. Every fallible public function returns [`Result`].

/// Everything that can go wrong in kitevtol, by kind. The Python bindings map each kind to
/// its own exception class (`ConfigError`, `NoSolutionError`, `SimulationError`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// An input is outside its allowed range, or malformed.
    #[error("invalid {field} = {value}: must be {allowed}")]
    Config {
        /// Dotted path of the field, e.g. `kite.area`.
        field: String,
        /// The offending value, as text.
        value: String,
        /// The allowed range or form, e.g. `> 0` or `in [0, 30]`.
        allowed: String,
    },
    /// A well-posed problem that has no solution (e.g. eq. 9 without a fixed point).
    #[error("no solution: {0}")]
    NoSolution(String),
    /// A simulation that diverged or broke an invariant, with the time it happened.
    #[error("simulation failed at t = {t:.4} s: {reason}")]
    Simulation {
        /// Simulation time [s].
        t: f64,
        /// What went wrong.
        reason: String,
    },
    /// Reading or writing a file failed.
    #[error("{0}")]
    Io(String),
    /// The caller asked a long computation to stop (Ctrl-C from Python), at time `t` [s].
    #[error("interrupted at t = {t:.4} s")]
    Interrupted {
        /// Simulation time reached [s].
        t: f64,
    },
}

/// Result with the engine's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// A configuration error for `field` holding `value`, which must be `allowed`.
    pub fn config(
        field: impl Into<String>,
        value: impl ToString,
        allowed: impl Into<String>,
    ) -> Self {
        Error::Config {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

/// Checks that `value` is finite and lies in `[min, max]` (either bound may be infinite).
pub fn check_range(field: &str, value: f64, min: f64, max: f64) -> Result<()> {
    if value.is_finite() && value >= min && value <= max {
        Ok(())
    } else {
        Err(Error::config(field, value, describe_range(min, max, false)))
    }
}

/// Checks that `value` is finite and strictly positive, and at most `max`.
pub fn check_positive(field: &str, value: f64, max: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 && value <= max {
        Ok(())
    } else {
        Err(Error::config(field, value, describe_range(0.0, max, true)))
    }
}

fn describe_range(min: f64, max: f64, open_min: bool) -> String {
    let lower = if open_min {
        format!("> {min}")
    } else {
        format!(">= {min}")
    };
    if max.is_infinite() {
        format!("finite and {lower}")
    } else if open_min {
        format!("in ({min}, {max}]")
    } else {
        format!("in [{min}, {max}]")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_messages_name_field_value_and_range() {
        let e = check_range("kite.area", f64::NAN, 0.0, 100.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid kite.area = NaN: must be in [0, 100]"
        );
        let e = check_positive("kite.mass", -1.0, f64::INFINITY).unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid kite.mass = -1: must be finite and > 0"
        );
        assert!(check_positive("x", 1.0, 2.0).is_ok());
        assert!(check_range("x", f64::INFINITY, 0.0, f64::INFINITY).is_err());
    }
}
