//! The launch from a mast (paper section V-B, Fig. 15-17; docs/scenarios.md): the kite held
//! by its mast at elevation β_0 on a short tether is let go when its lift carries its weight
//! (the mast's vertical support vanishes, checked from `SETTLE` on: the start puts the kite
//! exactly on the mast's anchors, where the mast pushes nothing until the kite has settled
//! into it), climbs on a tether-force controlled reel-out
//! (eq. 64) at the nominal speed v̄_ro until its top reaches the target altitude, then the
//! winch holds the tether and the kite parks under heading control (Ψ_t,c = 0).

use nalgebra::Vector3;

use super::kite_control::{ForceReel, KiteControl};
use super::mission::{Mission, Start};
use super::options::{Resolved, ScenarioOptions};
use super::parking::ParkingMonitor;
use super::phase::Phase;
use super::series::Commands;
use crate::config::SystemConfig;
use crate::error::Result;
use crate::model::mast_state;
use crate::model::{Plant, PlantInputs, PlantOutputs, WinchInput};
use crate::wind::Wind;

/// Time the kite settles into its mast before the release check [s] (choice: 1 s, eight
/// periods of the 16 Hz mast support, which is critically damped).
const SETTLE: f64 = 1.0;

struct MastLaunch {
    phase: Phase,
    kite: KiteControl,
    winch: ForceReel,
    target_altitude: f64,
    parking: ParkingMonitor,
}

/// The start of the mast launch in the plant's (mean) wind: the KCU at elevation β_0 at
/// 99.5 % of the tether length from the winch (the tether nearly straight).
pub(super) fn start<W: Wind>(
    plant: &Plant<W>,
    _config: &SystemConfig,
    options: &ScenarioOptions,
    r: &Resolved,
) -> Result<Start> {
    let (l0, beta) = (r.mast_tether_length, r.mast_elevation);
    let kcu = Vector3::new(beta.cos(), 0.0, beta.sin()) * (0.995 * l0);
    let (state, mast) = mast_state(plant, l0, &kcu)?;
    let x0 = state.state;
    let heading = plant.outputs(0.0, &x0).heading;
    let drum = *plant.winch();
    let mission = MastLaunch {
        phase: Phase::OnMast,
        kite: KiteControl::new(options, drum, heading)?,
        winch: ForceReel::new(options, drum, r.reel_speed)?,
        target_altitude: r.release_altitude,
        parking: ParkingMonitor::default(),
    };
    Ok(Start {
        x0,
        mast: Some(mast),
        mission: Box::new(mission),
        min_tether_length: 0.2,
        path: None,
        path_origin: Vector3::zeros(),
        mast_attached: true,
        link_attached: false,
    })
}

impl Mission for MastLaunch {
    fn phase(&self) -> Phase {
        self.phase
    }

    fn control(&mut self, t: f64, dt: f64, y: &PlantOutputs, inputs: &mut PlantInputs) -> Commands {
        // Lift carries the weight when the mast no longer pushes the kite up.
        if self.phase == Phase::OnMast && t >= SETTLE && y.mast_force.z <= 0.0 {
            self.phase = Phase::ReelOut;
            inputs.mast_attached = false;
            self.kite.restart_heading(y.heading);
        }
        if self.phase == Phase::ReelOut && y.kite_position.z >= self.target_altitude {
            self.phase = Phase::Parking;
        }
        let (torque, v_set) = self.winch.torque(dt, self.phase == Phase::ReelOut, y);
        inputs.winch = WinchInput::Torque(torque);
        let mut c = Commands {
            reel_speed_set_point: v_set,
            ..Commands::default()
        };
        if self.phase != Phase::OnMast {
            let (u, reference) = self.kite.steer(dt, y);
            inputs.kite.steering = u;
            c.steering = u;
            c.heading_reference = reference;
        }
        c
    }

    fn goal(&mut self, t: f64, y: &PlantOutputs) -> Option<String> {
        (self.phase == Phase::Parking && self.parking.parked(t, y.elevation)).then(|| {
            format!(
                "the kite is parked at {:.1} m, elevation {:.1}°",
                y.kite_position.z,
                y.elevation.to_degrees()
            )
        })
    }
}
