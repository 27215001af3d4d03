//! The landing (paper section V-C, Fig. 18-21; docs/scenarios.md): the kite parked at the
//! altitude h_p is reeled in under tether-force control (eq. 64) at the nominal speed
//! v̄_ro < 0 to the minimal tether length, the heading controller holding Ψ_t = 0.
//!
//! Start: the parked equilibrium of the plant in the mean wind (turbulence off) at the
//! tether length whose kite top B is at h_p; the gusts switch on at t = 0, and the winch
//! holds the tether for `HOLD` seconds before the reel-in starts.

use super::kite_control::{ForceReel, KiteControl};
use super::mission::{Mission, Start};
use super::options::{Resolved, ScenarioOptions};
use super::phase::Phase;
use super::series::Commands;
use crate::config::SystemConfig;
use crate::error::{Error, Result};
use crate::model::{Plant, PlantInputs, PlantOutputs, WinchInput, parked_state};
use crate::wind::Wind;
use nalgebra::Vector3;

/// Time the winch holds the parked kite before reeling in [s] (choice).
const HOLD: f64 = 5.0;

struct Landing {
    phase: Phase,
    kite: KiteControl,
    winch: ForceReel,
}

/// The tether length [m] at which the parked kite's top is at `altitude` [m]: the parked
/// state's altitude scales almost linearly with the length, so a few secant-free rescalings
/// converge (to 1 cm in 3-4 of them).
fn parking_length<W: Wind>(plant: &Plant<W>, altitude: f64) -> Result<f64> {
    let mut length = altitude / 70f64.to_radians().sin();
    for _ in 0..8 {
        let x = parked_state(plant, length)?.state;
        let z = plant.outputs(0.0, &x).kite_position.z;
        if (z - altitude).abs() < 0.01 {
            return Ok(length);
        }
        length *= altitude / z;
    }
    Err(Error::NoSolution(format!(
        "no parked kite at the parking altitude {altitude} m"
    )))
}

/// The start of the landing in the plant's (mean) wind.
pub(super) fn start<W: Wind>(
    plant: &Plant<W>,
    _config: &SystemConfig,
    options: &ScenarioOptions,
    r: &Resolved,
) -> Result<Start> {
    let length = parking_length(plant, r.parking_altitude).map_err(|e| match e {
        Error::NoSolution(why) => Error::NoSolution(format!(
            "landing at W20 = {} m/s: the kite has no parking equilibrium at {} m ({why})",
            r.w20, r.parking_altitude
        )),
        other => other,
    })?;
    let x0 = parked_state(plant, length)?.state;
    let heading = plant.outputs(0.0, &x0).heading;
    let drum = *plant.winch();
    let mission = Landing {
        phase: Phase::Parked,
        kite: KiteControl::new(options, drum, heading)?,
        winch: ForceReel::new(options, drum, r.reel_speed)?,
    };
    Ok(Start {
        x0,
        mast: None,
        mission: Box::new(mission),
        min_tether_length: r.min_tether_length,
        path: None,
        path_origin: Vector3::zeros(),
        mast_attached: false,
        link_attached: false,
    })
}

impl Mission for Landing {
    fn phase(&self) -> Phase {
        self.phase
    }

    fn control(&mut self, t: f64, dt: f64, y: &PlantOutputs, inputs: &mut PlantInputs) -> Commands {
        if self.phase == Phase::Parked && t >= HOLD - 1e-9 {
            self.phase = Phase::ReelIn;
        }
        let (torque, v_set) = self.winch.torque(dt, self.phase == Phase::ReelIn, y);
        inputs.winch = WinchInput::Torque(torque);
        let (u, reference) = self.kite.steer(dt, y);
        inputs.kite.steering = u;
        Commands {
            steering: u,
            heading_reference: reference,
            reel_speed_set_point: v_set,
            ..Commands::default()
        }
    }

    fn goal(&mut self, _t: f64, _y: &PlantOutputs) -> Option<String> {
        None
    }

    fn ends_at_min_length(&self) -> bool {
        true
    }
}
