//! What each case does at a control sample: the winch torque (from the winch speed
//! controller) and the steering input.

use serde::{Deserialize, Serialize};

use super::SimOptions;
use super::sense::Sensed;
use crate::control::hover::DroneHold;
use crate::control::{Controller, HeadingController, WinchSpeedController, WinchSpeedInput};
use crate::model::WinchInput;
use crate::model::winch::WinchModel;
use nalgebra::Vector3;

/// The simulated cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Case {
    /// Winch held (speed set-point 0 of the winch speed controller), heading controller on.
    Parked,
    /// Winch reels out at `reel_speed` (the winch speed controller within the drive's speed
    /// and acceleration limits), heading controller on.
    ReelOut,
    /// Winch held; heading control until `steering_delay`, then the constant `steering`
    /// input, open loop.
    Steering,
    /// The drone hovers (position hold) with the kite hanging on the link below it, the
    /// tether hanging from the held winch to the KCU; no steering.
    Hover,
}

impl Case {
    /// The case name as the CLI and Python spell it.
    pub fn name(&self) -> &'static str {
        match self {
            Case::Parked => "parked",
            Case::ReelOut => "reel_out",
            Case::Steering => "steering",
            Case::Hover => "hover",
        }
    }
}

/// The control law of a case: winch input and steering u_s for the sample starting at `t`.
pub(super) struct CaseControl {
    case: Case,
    heading: HeadingController,
    winch: WinchSpeedController,
    dt: f64,
    reel_speed: f64,
    steering: f64,
    steering_delay: f64,
    command: f64,
    hover: Option<DroneHold>,
}

/// The inputs a case sets at a control sample.
pub(super) struct CaseInputs {
    pub winch: WinchInput,
    pub steering: f64,
    pub thrust: Vector3<f64>,
}

impl CaseControl {
    /// The controller of `options.case` for the drum `drum`, its heading reference starting
    /// at `y.heading`. `hover` is the drone position hold of the hover case.
    pub(super) fn new(
        options: &SimOptions,
        drum: WinchModel,
        y: &Sensed,
        hover: Option<DroneHold>,
    ) -> crate::Result<Self> {
        Ok(Self {
            case: options.case,
            heading: HeadingController::new(options.heading, y.heading)?,
            winch: WinchSpeedController::new(options.winch_speed, drum)?,
            dt: 1.0 / options.control_rate,
            reel_speed: options.reel_speed,
            steering: options.steering,
            steering_delay: options.steering_delay,
            command: options.heading_command,
            hover,
        })
    }

    /// Inputs for the sample [t, t + dt) from the measurements `y` at t (t < 0 in the
    /// warm-up: winch held, the controllers of the case on, no open-loop steering yet).
    pub(super) fn update(&mut self, t: f64, y: &Sensed) -> CaseInputs {
        let v_a = y.apparent_speed;
        let set_point = match self.case {
            Case::ReelOut if t >= 0.0 => self.reel_speed,
            _ => 0.0,
        };
        let winch = WinchInput::Torque(self.winch.update(
            self.dt,
            &WinchSpeedInput {
                set_point,
                omega: y.drum_speed,
                tension: y.tether_force,
            },
        ));
        if let Some(hold) = self.hover.as_mut() {
            let thrust = hold.update(self.dt, &y.drone_position, &y.drone_velocity);
            return CaseInputs {
                winch,
                steering: 0.0,
                thrust,
            };
        }
        let open_loop = self.case == Case::Steering && t >= self.steering_delay - 1e-9;
        let steering = if open_loop {
            self.steering
        } else {
            self.heading
                .update(self.dt, self.command, y.heading, y.pitch, v_a)
        };
        CaseInputs {
            winch,
            steering,
            thrust: Vector3::zeros(),
        }
    }

    /// Current heading reference Ψ_t,r [rad].
    pub(super) fn heading_reference(&self) -> f64 {
        self.heading.reference()
    }
}
