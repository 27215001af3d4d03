//! The run loop: control sample → inputs → `inputs_changed` → `advance_to` → record.

use std::time::Instant;

use super::cases::CaseControl;
use super::events::{DRUM_FULL, KITE_TOUCHDOWN, MIN_TETHER_LENGTH, run_events};
use super::outcome::{Outcome, StopReason};
use super::record::Record;
use super::sense::sense;
use super::{Case, HOVER_ELEVATION, SimOptions};
use crate::config::SystemConfig;
use crate::control::hover::DroneHold;
use crate::error::{Error, Result};
use crate::integrate::{Integrator, Stats, Stop};
use crate::model::drone::limited_thrust;
use crate::model::state::{read3, write3};
use crate::model::{Plant, PlantOptions, PlantParams, hanging_state, mast_state, parked_state};
use crate::wind::{Wind, WindField};
use nalgebra::Vector3;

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
    /// Simulated time (warm-up included) / `wall_time` [-].
    pub real_time_factor: f64,
    /// Initial tether length [m] (the given one or the case's default).
    pub tether_length: f64,
    /// Warm-up flown before the record [s]; the record's t = 0 is its end. The integrator
    /// counters, `wall_time` and `real_time_factor` include it.
    pub warmup: f64,
    /// The events that happened, by name, with their times [s] (`sim::events`).
    pub events: Vec<(String, f64)>,
    /// Why and when the run ended.
    pub outcome: Outcome,
    /// Electrical energy the drone drew [J] (eq. 9's momentum theory on the applied thrust).
    pub drone_energy: f64,
}

/// Runs `options.case` on the system `config` (both validated here).
pub fn simulate(config: &SystemConfig, options: &SimOptions) -> Result<SimResult> {
    simulate_observed(config, options, &mut |_| true)
}

/// [`simulate`], calling `observer` with the simulated time [s] (warm-up included) after
/// every control sample; when it returns `false` the run stops with [`Error::Interrupted`].
/// The Python bindings use it to see Ctrl-C and to draw progress.
pub fn simulate_observed(
    config: &SystemConfig,
    options: &SimOptions,
    observer: &mut dyn FnMut(f64) -> bool,
) -> Result<SimResult> {
    config.validate()?;
    options.validate()?;
    let capacity = config.winch.drum_capacity;
    if options.tether_length()? >= capacity {
        return Err(Error::config(
            "tether_length",
            options.tether_length()?,
            format!("< winch.drum_capacity = {capacity} m"),
        ));
    }
    let start = Instant::now();
    let segments = options.segments.unwrap_or(config.tether.segments);
    let span = options.warmup + options.duration + WIND_MARGIN;
    let wind = WindField::new(&config.wind, span)?;
    let params = PlantParams::new(config, segments, PlantOptions::default())?;
    // The start: the parked equilibrium in the mean wind (shear without turbulence; a static
    // state in a frozen gust field need not exist, and the gusts are the run's business).
    let mut mean_wind = config.wind.clone();
    mean_wind.turbulence = false;
    let mean_field = WindField::new(&mean_wind, span)?;
    let mean_plant = Plant::new(params.clone(), &mean_field);
    let mut plant = Plant::new(params, &wind);
    let (x0, hover) = if options.case == Case::Hover {
        let (x0, hold) = hover_start(&mean_plant, options)?;
        plant.inputs.link_attached = true;
        (x0, Some(hold))
    } else {
        (
            parked_state(&mean_plant, options.tether_length()?)?.state,
            None,
        )
    };
    let lay = plant.layout();
    let mut integrator = Integrator::new(&options.integrator, lay.dim())?;
    let mut events = run_events(
        lay,
        plant.params.drum_radius,
        plant.params.options.link.length,
        options.min_tether_length,
        capacity,
    );
    integrator.reset(0.0, &x0, &mut events)?;
    let setup_time = start.elapsed().as_secs_f64();

    let start = Instant::now();
    // Samples k < n_w are the warm-up; the record's time is t = k dt − warmup.
    let n_w = options.warmup_samples();
    let warmup = n_w as f64 / options.control_rate;
    let n = n_w + options.control_samples();
    let decimation = options.decimation();
    let dt = 1.0 / options.control_rate;
    let npos = 3 * lay.points();
    let mut record = Record::with_capacity((n - n_w) / decimation + 1, lay.points());
    let drum = *plant.winch();
    let mut control = CaseControl::new(options, drum, &sense(&plant, 0.0, &x0), hover)?;
    let max_thrust = plant.params.max_thrust;
    let mut drone_energy = 0.0;
    let mut outcome = Outcome {
        reason: StopReason::Completed,
        t: options.duration,
        message: format!("ran the full {} s", options.duration),
    };
    let kite_wind =
        |t: f64, y: &crate::model::PlantOutputs| wind.velocity(&y.kite_position, t).norm();
    for k in 0..n {
        let t = k as f64 * dt;
        // The case's clock from the sample index (exactly 0 at the first recorded sample).
        let t_case = (k as f64 - n_w as f64) * dt;
        let inputs = control.update(t_case, &sense(&plant, t, integrator.x()));
        let steering = inputs.steering;
        plant.inputs.winch = inputs.winch;
        plant.inputs.kite.steering = steering;
        plant.inputs.thrust = inputs.thrust;
        if k == n_w {
            // The first sample, with the inputs of the first control interval.
            let x = integrator.x();
            let y = plant.outputs(t, x);
            let w = kite_wind(t, &y);
            record.push(
                0.0,
                &x[..npos],
                &y,
                w,
                steering,
                control.heading_reference(),
            );
        }
        integrator.inputs_changed();
        let t_next = (k + 1) as f64 * dt;
        let stop = integrator
            .advance_to(&plant, t_next, &mut events)
            .map_err(|e| match e {
                Error::Simulation { t, reason } => Error::Simulation {
                    t: t - warmup,
                    reason,
                },
                other => other,
            })?;
        let (t_now, x) = (integrator.t(), integrator.x());
        check_state(t_now - warmup, x)?;
        drone_energy += dt
            * plant
                .params
                .drone_power(limited_thrust(&inputs.thrust, max_thrust).norm());
        let ended = match stop {
            Stop::Event(hit) => stop_reason(hit.index).map(|r| (r, hit.t)),
            _ => None,
        }
        .or_else(|| kite_below_ground(x, &plant).map(|_| (StopReason::KiteTouchdown, t_now)))
        .or_else(|| {
            (drone_energy >= plant.params.battery_energy)
                .then_some((StopReason::BatteryEmpty, t_now))
        });
        if k >= n_w && (ended.is_some() || (k + 1 - n_w).is_multiple_of(decimation)) {
            let y = plant.outputs(t_now, x);
            let w = kite_wind(t_now, &y);
            let r = control.heading_reference();
            record.push(t_now - warmup, &x[..npos], &y, w, steering, r);
        }
        if let Some((reason, t_end)) = ended {
            let y = plant.outputs(t_now, x);
            outcome = Outcome {
                reason,
                t: t_end - warmup,
                message: describe(reason, &y, drone_energy, &plant),
            };
            break;
        }
        if !observer(t_now) {
            return Err(Error::Interrupted { t: t_now - warmup });
        }
    }
    let wall_time = start.elapsed().as_secs_f64();
    Ok(SimResult {
        tether_length: options.tether_length()?,
        warmup,
        record,
        point_names: (0..lay.points()).map(|i| lay.point_name(i)).collect(),
        segments,
        stats: integrator.stats(),
        wall_time,
        setup_time,
        real_time_factor: integrator.t() / wall_time.max(1e-12),
        events: events
            .log
            .iter()
            .map(|hit| (events.list()[hit.index].name.clone(), hit.t - warmup))
            .collect(),
        outcome,
        drone_energy,
    })
}

/// The outcome of a terminal event of [`run_events`] (the link events are not terminal).
fn stop_reason(event: usize) -> Option<StopReason> {
    match event {
        KITE_TOUCHDOWN => Some(StopReason::KiteTouchdown),
        MIN_TETHER_LENGTH => Some(StopReason::MinTetherLength),
        DRUM_FULL => Some(StopReason::DrumFull),
        _ => None,
    }
}

/// The outcome's message: what ended the run, with the state that tells why.
fn describe<W: Wind>(
    reason: StopReason,
    y: &crate::model::PlantOutputs,
    energy: f64,
    plant: &Plant<W>,
) -> String {
    match reason {
        StopReason::Completed => "ran the full duration".into(),
        StopReason::KiteTouchdown => format!(
            "the kite touched the ground (elevation {:.1}°, heading {:.1}°)",
            y.elevation.to_degrees(),
            y.heading.to_degrees()
        ),
        StopReason::MinTetherLength => format!(
            "reeled in to the minimal tether length {:.2} m",
            y.tether_length
        ),
        StopReason::DrumFull => {
            format!("reeled out to the drum's capacity {:.1} m", y.tether_length)
        }
        StopReason::BatteryEmpty => format!(
            "the drone's battery is empty ({:.0} kJ used of {:.0} kJ)",
            energy / 1e3,
            plant.params.battery_energy / 1e3
        ),
    }
}

/// Divergence check after each sample: a finite state.
fn check_state(t: f64, x: &[f64]) -> Result<()> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(Error::Simulation {
            t,
            reason: format!("state component {i} is not finite"),
        }),
        None => Ok(()),
    }
}

/// The first kite point (the four kite points and the KCU) at or below the ground, if any:
/// a touchdown the event locator did not see within a sample (a graze).
fn kite_below_ground<W: Wind>(x: &[f64], plant: &Plant<W>) -> Option<usize> {
    let lay = plant.layout();
    (lay.kcu()..lay.drone()).find(|&i| x[lay.pos(i) + 2] <= 0.0)
}

/// The hover case's start: the KCU placed at `hover_height` and elevation 60° with the
/// tether hanging to it in equilibrium (the mast solver of the plant) and the drone one link
/// length straight above the kite top B; then the kite, KCU and tether at rest on the link in
/// the mean wind ([`hanging_state`]), the drone held there. The position hold keeps the
/// drone there, its feed-forward the thrust that holds it at rest; a start that needs more
/// than the drone's T_max is an error.
fn hover_start<W: Wind>(plant: &Plant<W>, options: &SimOptions) -> Result<(Vec<f64>, DroneHold)> {
    let h = options.hover_height;
    let kcu = Vector3::new(h / HOVER_ELEVATION.tan(), 0.0, h);
    let (state, _) = mast_state(plant, options.tether_length()?, &kcu)?;
    let mut x0 = state.state;
    let lay = plant.layout();
    let p = &plant.params;
    let top = read3(&x0, lay.pos(lay.top()));
    let drone = top + Vector3::new(0.0, 0.0, p.options.link.length);
    write3(&mut x0, lay.pos(lay.drone()), &drone);
    let (hanging, thrust) = hanging_state(plant, &x0).map_err(|e| match e {
        Error::NoSolution(why) => Error::NoSolution(format!(
            "hover start at hover_height = {h} m: the kite found no rest on the link ({why})"
        )),
        other => other,
    })?;
    if thrust.norm() > p.max_thrust {
        return Err(Error::config(
            "hover_height",
            h,
            format!(
                "a hover the drone can hold in this wind: it needs {:.1} N of thrust, \
                 T_max = {:.1} N (a lower hover, a shorter tether or less wind)",
                thrust.norm(),
                p.max_thrust
            ),
        ));
    }
    let hold = DroneHold::new(drone, p.drone_mass, thrust, p.max_thrust)?;
    Ok((hanging.state, hold))
}
