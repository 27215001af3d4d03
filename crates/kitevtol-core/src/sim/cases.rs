//! What each case does at a control sample: the winch input and the steering input.

use serde::{Deserialize, Serialize};

use super::SimOptions;
use super::sense::Sensed;
use crate::control::HeadingController;
use crate::model::WinchInput;

/// The simulated cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Case {
    /// Winch held (speed set-point 0), heading controller on.
    Parked,
    /// Winch reels out at `reel_speed` (through the plant's speed loop and its ramp limits),
    /// heading controller on.
    ReelOut,
    /// Winch held; heading control until `steering_delay`, then the constant `steering`
    /// input, open loop.
    Steering,
}

impl Case {
    /// The case name as the CLI and Python spell it.
    pub fn name(&self) -> &'static str {
        match self {
            Case::Parked => "parked",
            Case::ReelOut => "reel_out",
            Case::Steering => "steering",
        }
    }
}

/// The control law of a case: winch input and steering u_s for the sample starting at `t`.
pub(super) struct CaseControl {
    case: Case,
    heading: HeadingController,
    dt: f64,
    reel_speed: f64,
    steering: f64,
    steering_delay: f64,
    command: f64,
}

impl CaseControl {
    /// The controller of `options.case`, its heading reference starting at `y.heading`.
    pub(super) fn new(options: &SimOptions, y: &Sensed) -> crate::Result<Self> {
        Ok(Self {
            case: options.case,
            heading: HeadingController::new(options.heading, y.heading)?,
            dt: 1.0 / options.control_rate,
            reel_speed: options.reel_speed,
            steering: options.steering,
            steering_delay: options.steering_delay,
            command: options.heading_command,
        })
    }

    /// Inputs for the sample [t, t + dt) from the measurements `y` at t.
    pub(super) fn update(&mut self, t: f64, y: &Sensed) -> (WinchInput, f64) {
        let v_a = y.apparent_speed;
        let winch = match self.case {
            Case::ReelOut => WinchInput::Speed(self.reel_speed),
            Case::Parked | Case::Steering => WinchInput::Speed(0.0),
        };
        let open_loop = self.case == Case::Steering && t >= self.steering_delay - 1e-9;
        let u_s = if open_loop {
            self.steering
        } else {
            self.heading
                .update(self.dt, self.command, y.heading, y.pitch, v_a)
        };
        (winch, u_s)
    }

    /// Current heading reference Ψ_t,r [rad].
    pub(super) fn heading_reference(&self) -> f64 {
        self.heading.reference()
    }
}
