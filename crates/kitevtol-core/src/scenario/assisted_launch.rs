//! The drone-assisted launch (paper section IV-V, Fig. 10-14; docs/scenarios.md).
//!
//! Start: the kite on its mast above the winch, KCU at the end of a short tether
//! (`mast_tether_length`) at elevation 85° (near vertical; the plant's hanging-tether start
//! solver needs a tether that is not quite vertical), the drone hovering one link length minus 0.5 m above the kite's top, the
//! link slack. The planned path (eq. 25-30) starts at the drone (w1 is the drone's start
//! position; our reading: the whole stack of link, kite, bridle and tether sits between the
//! winch and the drone, docs/scenarios.md).
//! * Lift-off: the drone follows the path's vertical climb; when the link is taut the mast
//!   lets the kite go (tow).
//! * Tow: the path follower (eq. 31-38) commands the drone's velocity, the velocity
//!   controller with hedging (eq. 39-44) its thrust, with the measured link force fed
//!   forward; the winch pays out the tether under length control (eq. 61-63) so that the
//!   tether stays slightly slack behind the kite.
//! * Release at w5: the link is detached, the winch holds the tether, the heading controller
//!   takes the kite (Ψ_t,c = 0) and the kite flies to its parking position; the drone flies arc
//!   c3 and the descent to w1 at the return speed, then straight down to the ground.
//! * Goal: the drone on the ground and the kite parked.

use nalgebra::Vector3;

use super::kite_control::KiteControl;
use super::mission::{DRONE_ON_GROUND, Mission, Start};
use super::options::{Resolved, ScenarioOptions};
use super::parking::ParkingMonitor;
use super::phase::Phase;
use super::series::Commands;
use crate::config::SystemConfig;
use crate::control::{
    Controller, DroneLimits, DroneVelocityController, DroneVelocityInput, LaunchPath,
    LengthSetPoint, PathFollower, SpeedProfile, WinchLengthController, WinchLengthInput,
    WinchLengthParams,
};
use crate::error::Result;
use crate::model::mast_state;
use crate::model::state::{read3, write3};
use crate::model::{Plant, PlantInputs, PlantOutputs};
use crate::wind::Wind;

/// Slack of the link at the start [m] (choice: the drone 0.5 m closer than the link length).
const START_SLACK: f64 = 0.5;
/// Link tension [N] above which the link counts as taut and the mast lets go.
const TAUT: f64 = 1.0;
/// Descent speed of the drone's landing below w1 [m/s] (choice).
const LANDING_SPEED: f64 = 0.5;
/// Elevation of the KCU at the start [rad] (85°).
const START_ELEVATION: f64 = 85.0 * std::f64::consts::PI / 180.0;

struct AssistedLaunch {
    phase: Phase,
    path_origin: Vector3<f64>,
    follower: PathFollower,
    return_follower: PathFollower,
    velocity: DroneVelocityController,
    length: WinchLengthController,
    set_point: LengthSetPoint,
    kite: KiteControl,
    parking: ParkingMonitor,
    drum_radius: f64,
    release: Option<(f64, f64)>,
    descending: bool,
}

/// The start of the assisted launch in the plant's (mean) wind.
pub(super) fn start<W: Wind>(
    plant: &Plant<W>,
    config: &SystemConfig,
    options: &ScenarioOptions,
    r: &Resolved,
) -> Result<Start> {
    let l0 = r.mast_tether_length;
    let kcu = Vector3::new(START_ELEVATION.cos(), 0.0, START_ELEVATION.sin()) * (0.995 * l0);
    let (state, mast) = mast_state(plant, l0, &kcu)?;
    let mut x0 = state.state;
    let lay = plant.layout();
    let p = &plant.params;
    let link = p.options.link.length;
    let drone = read3(&x0, lay.pos(lay.top())) + Vector3::new(0.0, 0.0, link - START_SLACK);
    // The drone at rest there (the link slack: the velocity controller starts at its weight).
    write3(&mut x0, lay.pos(lay.drone()), &drone);
    let path = LaunchPath::new(r.initial_height, r.path_angle, r.release_altitude)?;
    let tow = options.speed_profile.unwrap_or(SpeedProfile::RampedEnd {
        speed: r.drone_speed,
        ramp_distance: 5.0,
        final_speed: LANDING_SPEED.min(r.drone_speed),
    });
    let follower = PathFollower::new(path.segments(), options.path_follower, tow)?;
    let return_follower = PathFollower::new(
        &path.segments()[LaunchPath::RELEASE_SEGMENT + 1..],
        options.path_follower,
        SpeedProfile::RampedEnd {
            speed: r.return_speed,
            ramp_distance: 5.0 * r.return_speed,
            final_speed: LANDING_SPEED.min(r.return_speed),
        },
    )?;
    let velocity = DroneVelocityController::new(
        options.drone_velocity,
        DroneLimits::from_plant(p),
        Vector3::zeros(),
    )?;
    let drum = *plant.winch();
    let length = WinchLengthController::new(
        WinchLengthParams {
            max_reel_out_speed: tow.top_speed(),
            ..WinchLengthParams::default()
        },
        drum,
    )?;
    let set_point = LengthSetPoint {
        link_length: link,
        kite_height: config.kite.height,
        bridle_length: config.kite.bridle_height,
        slack: r.tether_slack,
    };
    let heading = plant.outputs(0.0, &x0).heading;
    let mission = AssistedLaunch {
        phase: Phase::LiftOff,
        path_origin: drone,
        follower,
        return_follower,
        velocity,
        length,
        set_point,
        kite: KiteControl::new(options, drum, heading)?,
        parking: ParkingMonitor::default(),
        drum_radius: drum.radius,
        release: None,
        descending: false,
    };
    Ok(Start {
        x0,
        mast: Some(mast),
        mission: Box::new(mission),
        min_tether_length: 0.2,
        path: Some(path),
        path_origin: drone,
        mast_attached: true,
        link_attached: true,
    })
}

impl AssistedLaunch {
    /// The drone's velocity command: the path follower's (on the path relative to its
    /// origin), then the vertical descent to the ground once the path is flown.
    fn drone_command(&mut self, dt: f64, y: &PlantOutputs) -> Vector3<f64> {
        if self.phase == Phase::DroneLanded {
            return Vector3::zeros();
        }
        let p = y.drone_position - self.path_origin;
        let cmd = if self.phase == Phase::Released {
            self.return_follower.update(dt, &p)
        } else {
            self.follower.update(dt, &p)
        };
        if self.phase == Phase::Tow && cmd.segment > LaunchPath::RELEASE_SEGMENT {
            self.phase = Phase::Released;
        }
        if cmd.finished {
            self.descending = true;
            Vector3::new(0.0, 0.0, -LANDING_SPEED)
        } else {
            cmd.velocity
        }
    }
}

impl Mission for AssistedLaunch {
    fn phase(&self) -> Phase {
        self.phase
    }

    fn control(&mut self, t: f64, dt: f64, y: &PlantOutputs, inputs: &mut PlantInputs) -> Commands {
        if self.phase == Phase::LiftOff && y.link_tension > TAUT {
            self.phase = Phase::Tow;
            inputs.mast_attached = false;
        }
        let was_towing = self.phase == Phase::Tow;
        let command = self.drone_command(dt, y);
        if was_towing && self.phase == Phase::Released {
            inputs.link_attached = false;
            self.release = Some((t, y.kite_position.z));
            // Heading control takes the kite from here (eq. 45-60).
            self.kite.restart_heading(y.heading);
        }
        if self.phase == Phase::Released && self.descending && y.drone_position.z < DRONE_ON_GROUND
        {
            self.phase = Phase::DroneLanded;
        }
        let mut c = Commands::default();
        if self.phase == Phase::DroneLanded {
            inputs.thrust = Vector3::zeros();
        } else {
            let link_on_drone = if inputs.link_attached {
                -y.link_force
            } else {
                Vector3::zeros()
            };
            let out = self.velocity.update(
                dt,
                &DroneVelocityInput {
                    command,
                    velocity: y.drone_velocity,
                    link_force: link_on_drone,
                },
            );
            inputs.thrust = out.thrust;
            c.drone_velocity_reference = out.reference;
            c.drone_velocity_command = command;
            c.saturated = out.saturated;
        }
        if matches!(self.phase, Phase::LiftOff | Phase::Tow) {
            let theta = y.tether_length / self.drum_radius;
            let set = self.set_point.theta(&y.drone_position, self.drum_radius);
            inputs.winch = crate::model::WinchInput::Torque(self.length.update(
                dt,
                &WinchLengthInput {
                    set_point: set,
                    theta,
                    omega: y.reel_speed / self.drum_radius,
                    tension: y.tether_force,
                },
            ));
            c.reel_speed_set_point = y.reel_speed;
            inputs.kite.steering = 0.0;
        } else {
            inputs.winch = crate::model::WinchInput::Torque(self.kite.reel(dt, 0.0, y));
            let (u, reference) = self.kite.steer(dt, y);
            inputs.kite.steering = u;
            c.steering = u;
            c.heading_reference = reference;
        }
        c
    }

    fn goal(&mut self, t: f64, y: &PlantOutputs) -> Option<String> {
        if !matches!(self.phase, Phase::Released | Phase::DroneLanded) {
            return None;
        }
        let parked = self.parking.parked(t, y.elevation);
        (self.phase == Phase::DroneLanded && parked).then(|| {
            format!(
                "the drone has landed and the kite is parked at {:.1} m, elevation {:.1}°",
                y.kite_position.z,
                y.elevation.to_degrees()
            )
        })
    }

    fn overshoot_counts(&self) -> bool {
        matches!(self.phase, Phase::Released | Phase::DroneLanded)
    }

    fn drone_may_touch_ground(&self) -> bool {
        self.descending || self.phase == Phase::DroneLanded
    }

    fn release(&self) -> Option<(f64, f64)> {
        self.release
    }
}
