//! The open-loop and heading-controlled simulator of issue 4: the plant of [`crate::model`]
//! in the [`crate::wind::WindField`] of the configuration, integrated by
//! [`crate::integrate::Integrator`] between control samples (zero-order hold), recorded at
//! the output rate.
//!
//! Cases ([`Case`]): the parked kite (winch held, heading control), reel-out at an imposed
//! speed (heading control), constant steering (open loop, to identify c1 of the turn-rate
//! law, docs/control.md). Every run starts from the parked equilibrium
//! ([`crate::model::parked_state`]) at the requested tether length in the mean wind
//! (turbulence off) at t = 0.

pub mod cases;
pub mod events;
pub mod outcome;
pub mod record;
pub mod run;
pub mod sense;

pub use cases::Case;
pub use outcome::{Outcome, StopReason};
pub use record::Record;
pub use run::{SimResult, simulate, simulate_observed};

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::config::path_error;
use crate::control::{HeadingParams, WinchSpeedParams};
use crate::error::{Error, Result, check_positive, check_range};
use crate::integrate::IntegratorOptions;

/// Largest `hover_height` [m] without a `tether_length` (its lift-off length stays below the
/// 5000 m limit: 1.23 × the height).
pub const MAX_HOVER_HEIGHT: f64 = 4000.0;

/// Initial tether length of every case but hover when none is given [m].
pub const DEFAULT_TETHER_LENGTH: f64 = 100.0;

/// The hover case's default tether length [m] for a KCU at `hover_height` [m] and elevation
/// [`HOVER_ELEVATION`]: the lift-off length of [`crate::model::lift_off_length`], at which
/// the tether leaves the winch horizontally and hangs free of the ground (a longer one lies
/// on the ground near the winch; the static start solver may then fail in wind).
pub fn hover_tether_length(hover_height: f64) -> f64 {
    let kcu = Vector3::new(hover_height / HOVER_ELEVATION.tan(), 0.0, hover_height);
    crate::model::lift_off_length(&kcu)
}

/// Elevation of the KCU at the start of the hover case [rad] (60°).
pub const HOVER_ELEVATION: f64 = std::f64::consts::FRAC_PI_3;

/// Checks the output rate [Hz] against the control rate [Hz] (a divisor of it) and the
/// tether segments (within the plant's range); the control rate is checked by the caller.
pub(crate) fn check_sampling(
    control_rate: f64,
    output_rate: f64,
    segments: Option<usize>,
) -> Result<()> {
    check_positive("output_rate", output_rate, control_rate)?;
    let ratio = control_rate / output_rate;
    if (ratio - ratio.round()).abs() > 1e-9 * ratio {
        return Err(Error::config(
            "output_rate",
            output_rate,
            format!("a divisor of control_rate = {control_rate}"),
        ));
    }
    if let Some(n) = segments {
        let (lo, hi) = crate::model::state::SEGMENTS_RANGE;
        if !(lo..=hi).contains(&n) {
            return Err(Error::config("segments", n, format!("in [{lo}, {hi}]")));
        }
    }
    Ok(())
}

/// Options of one run (serde with defaults; [`SimOptions::validate`] names bad fields).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimOptions {
    /// What to simulate.
    pub case: Case,
    /// Simulated time [s], in (0, 3600] (bounded for the memory of the record: an hour at
    /// 20 Hz is about 30 MB).
    pub duration: f64,
    /// Warm-up before the recorded run [s], in [0, 600] and a whole number of control periods
    /// (default 0): the system flies this long first, winch held and controllers on, in the
    /// same wind field, and the record
    /// starts after it (its time 0 is the end of the warm-up). In turbulence the start in the
    /// mean wind's equilibrium is then forgotten (a frozen gust field has in general no
    /// parked equilibrium: the kite would need steering to stand still).
    pub warmup: f64,
    /// Control rate [Hz], in (0, 1000] (default 20): controllers run and inputs change at this
    /// rate. The heading loop's bandwidth is ≈ k_p = 1.5 rad/s (0.24 Hz); parked in turbulence
    /// for 60 s, 20, 50 and 100 Hz hold |Ψ_t| ≤ 1.38, 1.37, 1.37° (README "## Simulation"),
    /// while each control sample ends an integrator step (20 Hz: 1.9× faster than 100 Hz).
    pub control_rate: f64,
    /// Output rate [Hz]: the control rate must be an integer multiple of it.
    pub output_rate: f64,
    /// Tether segments n; `None` takes `config.tether.segments`.
    pub segments: Option<usize>,
    /// Initial tether length [m], in (0, 5000]; `None` (the default) takes
    /// [`DEFAULT_TETHER_LENGTH`], or for the hover case the lift-off length
    /// ([`hover_tether_length`]: the tether hangs free of the ground).
    pub tether_length: Option<f64>,
    /// Reel-out speed set-point of the reel-out case [m/s], in [−10, 10] (negative: reel-in).
    pub reel_speed: f64,
    /// Minimal tether length [m], > 0 and for the reel-out case < `tether_length`: a run that
    /// reels in stops when the tether is this short (the end of a landing; `sim::events`).
    pub min_tether_length: f64,
    /// Constant steering input u_s of the steering case [-], in [−1, 1].
    pub steering: f64,
    /// Time the steering case flies with heading control before the constant u_s is
    /// applied [s], ≥ 0 (lets the start settle).
    pub steering_delay: f64,
    /// Height of the KCU in the hover case [m], > 0: the KCU is placed at elevation 60°
    /// (chord `hover_height`/sin 60° ≤ 0.95 `tether_length`; without a `tether_length`,
    /// ≤ [`MAX_HOVER_HEIGHT`]) with the drone above the kite, and then settles with the kite
    /// on the link (a few metres lower or, in wind strong enough to fly, higher).
    pub hover_height: f64,
    /// Commanded tangential heading Ψ_t,c of the controlled cases [rad] (0 = zenith).
    pub heading_command: f64,
    /// Heading controller parameters.
    pub heading: HeadingParams,
    /// Winch speed controller parameters.
    pub winch_speed: WinchSpeedParams,
    /// Integrator (default ROS34PW2, rtol = atol = 1e-3).
    pub integrator: IntegratorOptions,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            case: Case::Parked,
            duration: 60.0,
            warmup: 0.0,
            control_rate: 20.0,
            output_rate: 20.0,
            segments: None,
            tether_length: None,
            reel_speed: 1.0,
            min_tether_length: 10.0,
            steering: 0.0,
            steering_delay: 2.0,
            heading_command: 0.0,
            hover_height: 30.0,
            heading: HeadingParams::default(),
            winch_speed: WinchSpeedParams::default(),
            integrator: IntegratorOptions::default(),
        }
    }
}

impl SimOptions {
    /// Parses and validates options from JSON text (unknown fields are errors).
    pub fn from_json_str(text: &str) -> Result<Self> {
        let mut de = serde_json::Deserializer::from_str(text);
        let options: Self = serde_path_to_error::deserialize(&mut de).map_err(path_error)?;
        options.validate()?;
        Ok(options)
    }

    /// Checks every field; errors name the field.
    pub fn validate(&self) -> Result<()> {
        check_positive("duration", self.duration, 3600.0)?;
        check_positive("control_rate", self.control_rate, 1000.0)?;
        check_range("warmup", self.warmup, 0.0, 600.0)?;
        let periods = self.warmup * self.control_rate;
        if (periods - periods.round()).abs() > 1e-9 * periods.max(1.0) {
            return Err(Error::config(
                "warmup",
                self.warmup,
                format!(
                    "a whole number of control periods 1/control_rate = {} s",
                    1.0 / self.control_rate
                ),
            ));
        }
        check_sampling(self.control_rate, self.output_rate, self.segments)?;
        let tether_length = self.tether_length()?;
        check_positive("tether_length", tether_length, 5000.0)?;
        check_range("reel_speed", self.reel_speed, -10.0, 10.0)?;
        // Only a reel-out (reel-in) run changes the length; the others hold the winch.
        let max_min = if self.case == Case::ReelOut {
            tether_length
        } else {
            f64::INFINITY
        };
        if !(self.min_tether_length.is_finite()
            && self.min_tether_length > 0.0
            && self.min_tether_length < max_min)
        {
            let allowed = if self.case == Case::ReelOut {
                format!("in (0, tether_length = {tether_length})")
            } else {
                "> 0".to_string()
            };
            return Err(Error::config(
                "min_tether_length",
                self.min_tether_length,
                allowed,
            ));
        }
        check_range("steering", self.steering, -1.0, 1.0)?;
        if self.case == Case::Steering {
            check_range("steering_delay", self.steering_delay, 0.0, self.duration)?;
        } else {
            check_range("steering_delay", self.steering_delay, 0.0, f64::INFINITY)?;
        }
        check_range(
            "heading_command",
            self.heading_command,
            -std::f64::consts::PI,
            std::f64::consts::PI,
        )?;
        if self.case == Case::Hover {
            let max_height = 0.95 * tether_length * HOVER_ELEVATION.sin();
            check_positive("hover_height", self.hover_height, max_height)?;
        }
        self.heading.validate()?;
        self.winch_speed.validate()?;
        self.integrator.validate()
    }

    /// The initial tether length [m]: the one given, else the default of the case.
    pub fn tether_length(&self) -> Result<f64> {
        match (self.tether_length, self.case) {
            (Some(l), _) => Ok(l),
            (None, Case::Hover) => {
                check_positive("hover_height", self.hover_height, MAX_HOVER_HEIGHT)?;
                Ok(hover_tether_length(self.hover_height))
            }
            (None, _) => Ok(DEFAULT_TETHER_LENGTH),
        }
    }

    /// Control samples of the warm-up.
    pub fn warmup_samples(&self) -> usize {
        (self.warmup * self.control_rate).round() as usize
    }

    /// Control samples in the run.
    pub fn control_samples(&self) -> usize {
        (self.duration * self.control_rate).round() as usize
    }

    /// Control samples per output sample.
    pub fn decimation(&self) -> usize {
        (self.control_rate / self.output_rate).round() as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field_of(e: Error) -> String {
        match e {
            Error::Config { field, .. } => field,
            other => panic!("not a config error: {other}"),
        }
    }

    #[test]
    fn hostile_options_name_their_field() {
        let bad = |text: &str| field_of(SimOptions::from_json_str(text).unwrap_err());
        assert_eq!(bad(r#"{"duration": -1}"#), "duration");
        assert_eq!(bad(r#"{"segments": 0}"#), "segments");
        assert_eq!(bad(r#"{"case": "loop"}"#), "case");
        assert_eq!(bad(r#"{"output_rate": 30}"#), "output_rate");
        assert_eq!(
            bad(r#"{"control_rate": 50, "output_rate": 20}"#),
            "output_rate"
        );
        assert_eq!(bad(r#"{"steering": 1.5}"#), "steering");
        assert_eq!(bad(r#"{"heading": {"c1": 0}}"#), "heading.c1");
        assert_eq!(bad(r#"{"integrator": {"rtol": -1}}"#), "integrator.rtol");
        assert!(
            bad(r#"{"nonsense": 1}"#).contains("nonsense") || bad(r#"{"nonsense": 1}"#) == "config"
        );
        let ok = SimOptions::from_json_str(r#"{"case": "reel_out", "duration": 5}"#).unwrap();
        assert_eq!(ok.case, Case::ReelOut);
        assert_eq!(ok.control_samples(), 100);
        assert_eq!(ok.decimation(), 1);
    }
}
