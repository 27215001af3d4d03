//! Integrator configuration: which method, tolerances, step limits. Serde-able and validated.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_positive, check_range};

/// The integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Dormand-Prince 5(4), explicit, FSAL, order-4 dense output (Shampine 1986).
    Dopri5,
    /// Bogacki-Shampine 3(2), explicit, FSAL, cubic Hermite dense output.
    BogackiShampine3,
    /// ROS34PW2 (Rang and Angermann 2005): linearly implicit Rosenbrock-W method of order 3(2),
    /// L-stable and stiffly accurate, for stiff problems. Its order holds for any Jacobian
    /// approximation, so the Jacobian is reused over many steps. Its embedded method is not
    /// L-stable (R̂(−∞) = −0.478).
    Ros34pw2,
    /// ROS34PRW (Rang 2015): Rosenbrock-W method of order 3(2) like ROS34PW2, L-stable and
    /// stiffly accurate, with R̂(−∞) = −0.25.
    Ros34prw,
    /// Rodas4P (Steinebach's RODASP, 1995): Rosenbrock method of order 4(3), 6 stages; method
    /// and error estimate stiffly accurate and L-stable. Its order needs W = ∂f/∂x (and it
    /// uses ∂f/∂t); with `jacobian_max_age` > 1 the stale W lowers it.
    Rodas4p,
    /// Rodas5P (Steinebach 2023): Rosenbrock method of order 5(4), 8 stages; method and error
    /// estimate stiffly accurate and L-stable; needs W = ∂f/∂x like Rodas4P.
    Rodas5p,
}

impl Method {
    /// Every method.
    pub const ALL: [Method; 6] = [
        Method::Dopri5,
        Method::BogackiShampine3,
        Method::Ros34pw2,
        Method::Ros34prw,
        Method::Rodas4p,
        Method::Rodas5p,
    ];

    /// The name in options files (`"ros34pw2"`, …).
    pub fn name(self) -> &'static str {
        match self {
            Method::Dopri5 => "dopri5",
            Method::BogackiShampine3 => "bogacki_shampine3",
            Method::Ros34pw2 => "ros34pw2",
            Method::Ros34prw => "ros34prw",
            Method::Rodas4p => "rodas4p",
            Method::Rodas5p => "rodas5p",
        }
    }

    /// The method of that name; the error names the field `integrator.method` and the names.
    pub fn from_name(name: &str) -> Result<Self> {
        Self::ALL
            .into_iter()
            .find(|m| m.name() == name)
            .ok_or_else(|| {
                let names: Vec<&str> = Self::ALL.iter().map(|m| m.name()).collect();
                Error::config(
                    "integrator.method",
                    name,
                    format!("one of {}", names.join(", ")),
                )
            })
    }
}

/// Options of every integrator. Tolerances are per component: a step is accepted when the
/// RMS over components of `err_i / (atol + rtol·max(|x_i|, |x_i,new|))` is ≤ 1.
///
/// The default (ROS34PW2, rtol = atol = 1e-3) was chosen on the plant-like tether test problems
/// in a 100 Hz zero-order-hold loop (benches/benches/integrators.rs): position errors ~2e-4 m
/// per simulated second against a DOPRI5 reference at 1e-11, at 4-13× less work than DOPRI5.
/// On the turbulent whole runs (parked and reel-out, 20 Hz control) it is the cheapest measured
/// setting at its accuracy against ROS34PRW, Rodas4P and Rodas5P over tolerances and Jacobian
/// ages (docs/performance.md, "Work-precision").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IntegratorOptions {
    /// Method.
    pub method: Method,
    /// Relative tolerance [-], in (0, 0.1].
    pub rtol: f64,
    /// Absolute tolerance [state units], > 0.
    pub atol: f64,
    /// First step [s]; 0 picks it from the problem (Hairer, Nørsett and Wanner, II.4).
    pub h_init: f64,
    /// Largest step [s], > 0 (default 1000 s, i.e. no practical limit; JSON has no infinity).
    pub h_max: f64,
    /// Smallest step [s], ≥ 0: a step that would have to be smaller is an error.
    pub h_min: f64,
    /// Constant step [s] without error control (for convergence studies); 0 = adaptive.
    pub fixed_step: f64,
    /// Most steps (accepted or rejected) in one call of `advance_to`/`integrate`, ≥ 1.
    pub max_steps: u64,
    /// Rosenbrock-W only: recompute the Jacobian after this many accepted steps, ≥ 1
    /// (it is also recomputed after a rejected step and after a reset of the state).
    pub jacobian_max_age: u32,
    /// Time tolerance of event location [s], > 0.
    pub event_tol: f64,
    /// Rosenbrock-W only: measure the filtered error estimate (I − γhW)⁻¹·err instead of err
    /// (Shampine 1980; RADAU5 filters its estimate the same way, Hairer and Wanner II, IV.8).
    /// The filter leaves the slow components' estimate as it is and damps that of the stiff
    /// modes, which the method itself damps (R(−∞) = 0) but whose raw estimate does not
    /// vanish when the embedded method is not L-stable. Costs one stage solve per step.
    pub filter_error: bool,
}

impl Default for IntegratorOptions {
    fn default() -> Self {
        IntegratorOptions {
            method: Method::Ros34pw2,
            rtol: 1e-3,
            atol: 1e-3,
            h_init: 0.0,
            h_max: 1e3,
            h_min: 0.0,
            fixed_step: 0.0,
            max_steps: 10_000_000,
            jacobian_max_age: 50,
            event_tol: 1e-12,
            filter_error: false,
        }
    }
}

impl IntegratorOptions {
    /// Default options with another method.
    pub fn with_method(method: Method) -> Self {
        IntegratorOptions {
            method,
            ..Self::default()
        }
    }

    /// Checks every field; errors name the field as `integrator.<name>`.
    pub fn validate(&self) -> Result<()> {
        check_positive("integrator.rtol", self.rtol, 0.1)?;
        check_positive("integrator.atol", self.atol, f64::INFINITY)?;
        check_range("integrator.h_init", self.h_init, 0.0, f64::INFINITY)?;
        if self.h_max.is_nan() || self.h_max <= 0.0 {
            return Err(Error::config("integrator.h_max", self.h_max, "> 0"));
        }
        check_range("integrator.h_min", self.h_min, 0.0, f64::INFINITY)?;
        if self.h_min > self.h_max {
            return Err(Error::config(
                "integrator.h_min",
                self.h_min,
                format!("<= integrator.h_max = {}", self.h_max),
            ));
        }
        check_range("integrator.fixed_step", self.fixed_step, 0.0, f64::INFINITY)?;
        if self.max_steps == 0 {
            return Err(Error::config("integrator.max_steps", 0, ">= 1"));
        }
        if self.jacobian_max_age == 0 {
            return Err(Error::config("integrator.jacobian_max_age", 0, ">= 1"));
        }
        check_positive("integrator.event_tol", self.event_tol, f64::INFINITY)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field_of(o: IntegratorOptions) -> String {
        match o.validate() {
            Err(Error::Config { field, .. }) => field,
            other => panic!("expected a config error, got {other:?}"),
        }
    }

    #[test]
    fn bad_options_name_their_field() {
        let d = IntegratorOptions::default();
        assert!(d.validate().is_ok());
        for (o, f) in [
            (
                IntegratorOptions {
                    rtol: 0.0,
                    ..d.clone()
                },
                "integrator.rtol",
            ),
            (
                IntegratorOptions {
                    rtol: -1e-3,
                    ..d.clone()
                },
                "integrator.rtol",
            ),
            (
                IntegratorOptions {
                    rtol: f64::NAN,
                    ..d.clone()
                },
                "integrator.rtol",
            ),
            (
                IntegratorOptions {
                    atol: f64::NAN,
                    ..d.clone()
                },
                "integrator.atol",
            ),
            (
                IntegratorOptions {
                    h_max: 0.0,
                    ..d.clone()
                },
                "integrator.h_max",
            ),
            (
                IntegratorOptions {
                    h_max: -1.0,
                    ..d.clone()
                },
                "integrator.h_max",
            ),
            (
                IntegratorOptions {
                    h_max: f64::NAN,
                    ..d.clone()
                },
                "integrator.h_max",
            ),
            (
                IntegratorOptions {
                    h_min: 2.0,
                    h_max: 1.0,
                    ..d.clone()
                },
                "integrator.h_min",
            ),
            (
                IntegratorOptions {
                    h_init: f64::NAN,
                    ..d.clone()
                },
                "integrator.h_init",
            ),
            (
                IntegratorOptions {
                    fixed_step: -0.1,
                    ..d.clone()
                },
                "integrator.fixed_step",
            ),
            (
                IntegratorOptions {
                    max_steps: 0,
                    ..d.clone()
                },
                "integrator.max_steps",
            ),
            (
                IntegratorOptions {
                    jacobian_max_age: 0,
                    ..d.clone()
                },
                "integrator.jacobian_max_age",
            ),
            (
                IntegratorOptions {
                    event_tol: 0.0,
                    ..d.clone()
                },
                "integrator.event_tol",
            ),
        ] {
            assert_eq!(field_of(o), f);
        }
    }

    #[test]
    fn method_names_are_the_serde_names() {
        for m in Method::ALL {
            assert_eq!(
                serde_json::to_string(&m).unwrap(),
                format!("\"{}\"", m.name())
            );
            assert_eq!(Method::from_name(m.name()).unwrap(), m);
        }
        match Method::from_name("rodas") {
            Err(Error::Config { field, .. }) => assert_eq!(field, "integrator.method"),
            other => panic!("expected a config error, got {other:?}"),
        }
    }

    #[test]
    fn options_round_trip_through_json_and_reject_unknown_fields() {
        let o = IntegratorOptions {
            method: Method::Dopri5,
            rtol: 1e-6,
            ..Default::default()
        };
        let s = serde_json::to_string(&o).unwrap();
        assert!(s.contains("\"dopri5\""));
        let back: IntegratorOptions = serde_json::from_str(&s).unwrap();
        assert_eq!(back, o);
        let partial: IntegratorOptions = serde_json::from_str(r#"{"rtol": 1e-5}"#).unwrap();
        assert_eq!(partial.rtol, 1e-5);
        assert_eq!(partial.method, Method::Ros34pw2);
        assert!(serde_json::from_str::<IntegratorOptions>(r#"{"rtoll": 1e-5}"#).is_err());
    }
}
