//! The two controllers every scenario flies the kite with once it is free: the heading
//! controller (eq. 45-60, Ψ_t,c = 0, the kite pointing to the zenith) and the winch speed
//! controller turning a reel-speed set-point into the motor torque.

use crate::control::{
    Controller, HeadingController, HeadingInput, WinchForceController, WinchForceInput,
    WinchForceParams, WinchSpeedController, WinchSpeedInput,
};
use crate::error::Result;
use crate::model::PlantOutputs;
use crate::model::winch::WinchModel;

use super::options::ScenarioOptions;

/// Heading and winch speed control of a free kite.
#[derive(Debug, Clone)]
pub(super) struct KiteControl {
    heading: HeadingController,
    winch: WinchSpeedController,
    drum_radius: f64,
}

impl KiteControl {
    /// The controllers of `options` for the drum `drum`, the heading reference starting at
    /// the measured heading `heading` [rad].
    pub fn new(options: &ScenarioOptions, drum: WinchModel, heading: f64) -> Result<Self> {
        Ok(Self {
            heading: HeadingController::new(options.heading, heading)?,
            winch: WinchSpeedController::new(options.winch_speed, drum)?,
            drum_radius: drum.radius,
        })
    }

    /// Restarts the heading controller at the measured heading `heading` [rad] (when
    /// heading control starts).
    pub fn restart_heading(&mut self, heading: f64) {
        self.heading.restart(heading);
    }

    /// Steering input u_s for the sample and the heading reference Ψ_t,r [rad].
    pub fn steer(&mut self, dt: f64, y: &PlantOutputs) -> (f64, f64) {
        let reference = self.heading.reference();
        let u = Controller::update(
            &mut self.heading,
            dt,
            &HeadingInput {
                command: 0.0,
                heading: y.heading,
                pitch: y.pitch,
                apparent_speed: y.apparent_wind.norm(),
            },
        );
        (u, reference)
    }

    /// Motor torque [N m] that follows the reel-speed set-point `v_set` [m/s].
    pub fn reel(&mut self, dt: f64, v_set: f64, y: &PlantOutputs) -> f64 {
        Controller::update(
            &mut self.winch,
            dt,
            &WinchSpeedInput {
                set_point: v_set,
                omega: y.reel_speed / self.drum_radius,
                tension: y.tether_force,
            },
        )
    }
}

/// The winch of the force-controlled scenarios (mast launch, landing): the tether-force state
/// machine (eq. 64) at the nominal speed v̄_ro while `reeling`, else held at speed 0.
#[derive(Debug, Clone)]
pub(super) struct ForceReel {
    force: WinchForceController,
    hold: WinchSpeedController,
    drum_radius: f64,
}

impl ForceReel {
    /// The force controller of `options` at the nominal speed `nominal_speed` [m/s] for the
    /// drum `drum`.
    pub fn new(options: &ScenarioOptions, drum: WinchModel, nominal_speed: f64) -> Result<Self> {
        let hold = WinchSpeedController::new(options.winch_speed, drum)?;
        let params = WinchForceParams {
            nominal_speed,
            ..options.winch_force
        };
        Ok(Self {
            force: WinchForceController::new(params, hold.clone())?,
            hold,
            drum_radius: drum.radius,
        })
    }

    /// Motor torque [N m] and reel-speed set-point [m/s] for the sample.
    pub fn torque(&mut self, dt: f64, reeling: bool, y: &PlantOutputs) -> (f64, f64) {
        let omega = y.reel_speed / self.drum_radius;
        if reeling {
            let input = WinchForceInput {
                tension: y.tether_force,
                omega,
            };
            let out = self.force.update(dt, &input);
            (out.torque, out.set_point)
        } else {
            let input = WinchSpeedInput {
                set_point: 0.0,
                omega,
                tension: y.tether_force,
            };
            (self.hold.update(dt, &input), 0.0)
        }
    }
}
