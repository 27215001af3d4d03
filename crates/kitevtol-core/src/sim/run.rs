//! The run loop: control sample → inputs → `inputs_changed` → `advance_to` → record.

use std::time::Instant;

use super::SimOptions;
use super::cases::CaseControl;
use super::record::Record;
use super::sense::sense;
use crate::config::SystemConfig;
use crate::error::{Error, Result};
use crate::integrate::{Events, Integrator, Stats};
use crate::model::{Plant, PlantOptions, PlantParams, parked_state};
use crate::wind::{Wind, WindField};

/// Wind field margin beyond the run [s] (the field must cover every time the RHS is asked).
const WIND_MARGIN: f64 = 1.0;

/// A finished run.
#[derive(Debug, Clone)]
pub struct SimResult {
    /// Recorded signals.
    pub record: Record,
    /// Names of the points in `record.positions` (tether_1 … kcu, a, b, c, d, drone).
    pub point_names: Vec<String>,
    /// Tether segments used.
    pub segments: usize,
    /// Integrator work counters.
    pub stats: Stats,
    /// Wall time of the integration loop [s] (the wind field and the parked state excluded;
    /// they are in `setup_time`).
    pub wall_time: f64,
    /// Wall time of the wind field and the initial state [s].
    pub setup_time: f64,
    /// Simulated time / `wall_time` [-].
    pub real_time_factor: f64,
}

/// Runs `options.case` on the system `config` (both validated here).
pub fn simulate(config: &SystemConfig, options: &SimOptions) -> Result<SimResult> {
    config.validate()?;
    options.validate()?;
    let start = Instant::now();
    let segments = options.segments.unwrap_or(config.tether.segments);
    let wind = WindField::new(&config.wind, options.duration + WIND_MARGIN)?;
    let params = PlantParams::new(config, segments, PlantOptions::default())?;
    // The start: the parked equilibrium in the mean wind (shear without turbulence; a static
    // state in a frozen gust field need not exist, and the gusts are the run's business).
    let mut mean_wind = config.wind.clone();
    mean_wind.turbulence = false;
    let mean_field = WindField::new(&mean_wind, options.duration + WIND_MARGIN)?;
    let x0 = parked_state(
        &Plant::new(params.clone(), &mean_field),
        options.tether_length,
    )?
    .state;
    let mut plant = Plant::new(params, &wind);
    let lay = plant.layout();
    let mut integrator = Integrator::new(&options.integrator, lay.dim())?;
    let mut events = Events::new(Vec::new());
    integrator.reset(0.0, &x0, &mut events)?;
    let setup_time = start.elapsed().as_secs_f64();

    let start = Instant::now();
    let n = options.control_samples();
    let decimation = options.decimation();
    let dt = 1.0 / options.control_rate;
    let npos = 3 * lay.points();
    let mut record = Record::with_capacity(n / decimation + 1, lay.points());
    let mut control = CaseControl::new(options, &sense(&plant, 0.0, &x0))?;
    let kite_wind =
        |t: f64, y: &crate::model::PlantOutputs| wind.velocity(&y.kite_position, t).norm();
    for k in 0..n {
        let t = k as f64 * dt;
        let (winch, steering) = control.update(t, &sense(&plant, t, integrator.x()));
        plant.inputs.winch = winch;
        plant.inputs.kite.steering = steering;
        if k == 0 {
            // The first sample, with the inputs of the first control interval.
            let y = plant.outputs(0.0, &x0);
            let w = kite_wind(0.0, &y);
            record.push(
                0.0,
                &x0[..npos],
                &y,
                w,
                steering,
                control.heading_reference(),
            );
        }
        integrator.inputs_changed();
        let t_next = (k + 1) as f64 * dt;
        integrator.advance_to(&plant, t_next, &mut events)?;
        let x = integrator.x();
        check_state(t_next, x, &plant)?;
        if (k + 1) % decimation == 0 {
            let y = plant.outputs(t_next, x);
            let w = kite_wind(t_next, &y);
            record.push(
                t_next,
                &x[..npos],
                &y,
                w,
                steering,
                control.heading_reference(),
            );
        }
    }
    let wall_time = start.elapsed().as_secs_f64();
    Ok(SimResult {
        record,
        point_names: (0..lay.points()).map(|i| lay.point_name(i)).collect(),
        segments,
        stats: integrator.stats(),
        wall_time,
        setup_time,
        real_time_factor: options.duration / wall_time.max(1e-12),
    })
}

/// Divergence checks after each sample: a finite state, and the kite (its four points and
/// the KCU) above the ground — none of the cases lands.
fn check_state<W: Wind>(t: f64, x: &[f64], plant: &Plant<W>) -> Result<()> {
    if let Some(i) = x.iter().position(|v| !v.is_finite()) {
        return Err(Error::Simulation {
            t,
            reason: format!("state component {i} is not finite"),
        });
    }
    let lay = plant.layout();
    for i in lay.kcu()..lay.drone() {
        let z = x[lay.pos(i) + 2];
        if z <= 0.0 {
            return Err(Error::Simulation {
                t,
                reason: format!(
                    "the kite hit the ground ({} at z = {z:.3} m)",
                    lay.point_name(i)
                ),
            });
        }
    }
    Ok(())
}
