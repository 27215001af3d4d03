//! The scenario loop: at each control sample the mission reads the plant's outputs and sets
//! its inputs (zero-order hold), the integrator advances to the next sample with the run's
//! events located on its dense output, and the verdict checks run on the outputs at the
//! sample's end. Every way a run can end is a [`Verdict`]; only bad input is an error.

use std::time::Instant;

use super::metrics::{Metrics, plane_elevation};
use super::mission::{DRONE_ON_GROUND, Mission, Start};
use super::options::{Resolved, ScenarioOptions};
use super::phase::Phase;
use super::series::{Commands, Series};
use super::verdict::{Failure, Verdict};
use super::{Scenario, assisted_launch, landing, mast_launch};
use crate::config::SystemConfig;
use crate::control::LaunchPath;
use crate::error::{Error, Result};
use crate::integrate::{Integrator, Stats, Stop};
use crate::model::drone::limited_thrust;
use crate::model::{Plant, PlantOptions, PlantOutputs, PlantParams};
use crate::sim::events::{DRUM_FULL, KITE_TOUCHDOWN, MIN_TETHER_LENGTH, run_events};
use crate::wind::WindField;
use nalgebra::Vector3;

/// Wind field margin beyond the time limit [s].
const WIND_MARGIN: f64 = 1.0;
/// A finished scenario run.
#[derive(Debug, Clone)]
pub struct ScenarioResult {
    /// Which scenario.
    pub scenario: Scenario,
    /// Its parameters, defaults filled in.
    pub parameters: Resolved,
    /// How it ended.
    pub verdict: Verdict,
    /// Its metrics.
    pub metrics: Metrics,
    /// The phases in order with their start times [s].
    pub phases: Vec<(Phase, f64)>,
    /// Recorded signals.
    pub series: Series,
    /// Names of the points in `series.positions`.
    pub point_names: Vec<String>,
    /// Tether segments used.
    pub segments: usize,
    /// The planned launch path (assisted launch), relative to `path_origin`.
    pub path: Option<LaunchPath>,
    /// Where the path's w1 lies in W [m] (the drone's start).
    pub path_origin: Vector3<f64>,
    /// Largest total thrust of the drone T_max [N].
    pub max_thrust: f64,
    /// Integrator work counters.
    pub stats: Stats,
    /// Wall time of the loop [s] (set-up excluded).
    pub wall_time: f64,
    /// Simulated time / wall time [-].
    pub real_time_factor: f64,
}

/// Runs `scenario` on the system `config` with `options` (validated here).
pub fn run_scenario(
    config: &SystemConfig,
    scenario: Scenario,
    options: &ScenarioOptions,
) -> Result<ScenarioResult> {
    run_scenario_observed(config, scenario, options, &mut |_| true)
}

/// [`run_scenario`], calling `observer` with the simulated time [s] after every control
/// sample; when it returns `false` the run stops with [`Error::Interrupted`].
pub fn run_scenario_observed(
    config: &SystemConfig,
    scenario: Scenario,
    options: &ScenarioOptions,
    observer: &mut dyn FnMut(f64) -> bool,
) -> Result<ScenarioResult> {
    let r = options.resolve(scenario)?;
    let mut cfg = config.clone();
    cfg.wind.w20 = r.w20;
    if let Some(seed) = options.seed {
        cfg.wind.seed = seed;
    }
    cfg.validate()?;
    let segments = options.segments.unwrap_or(cfg.tether.segments);
    let span = r.time_limit + WIND_MARGIN;
    let wind = WindField::new(&cfg.wind, span)?;
    let mut mean = cfg.wind.clone();
    mean.turbulence = false;
    let mean_wind = WindField::new(&mean, span)?;
    let params = PlantParams::new(&cfg, segments, PlantOptions::default())?;
    let mean_plant = Plant::new(params.clone(), &mean_wind);
    let start = match scenario {
        Scenario::Landing => landing::start(&mean_plant, &cfg, options, &r),
        Scenario::MastLaunch => mast_launch::start(&mean_plant, &cfg, options, &r),
        Scenario::AssistedLaunch => assisted_launch::start(&mean_plant, &cfg, options, &r),
    };
    let start = match start {
        Ok(start) => start,
        Err(Error::NoSolution(why)) if scenario == Scenario::Landing => {
            return Ok(hopeless(scenario, r, &mean_plant, why));
        }
        Err(other) => return Err(other),
    };
    let Start {
        x0,
        mast,
        mut mission,
        min_tether_length,
        path,
        path_origin,
        mast_attached,
        link_attached,
    } = start;
    let mut plant = Plant::new(params, &wind);
    plant.mast = mast;
    plant.inputs.mast_attached = mast_attached;
    plant.inputs.link_attached = link_attached;
    let lay = plant.layout();
    let mut integrator = Integrator::new(&options.integrator, lay.dim())?;
    let mut events = run_events(
        lay,
        plant.params.drum_radius,
        plant.params.options.link.length,
        min_tether_length,
        cfg.winch.drum_capacity,
    );
    integrator.reset(0.0, &x0, &mut events)?;

    let clock = Instant::now();
    let dt = 1.0 / options.control_rate;
    let decimation = options.decimation();
    let npos = 3 * lay.points();
    let max_thrust = plant.params.max_thrust;
    let mut metrics = Metrics::new(plant.params.battery_energy);
    let mut series = Series::default();
    let mut phases = vec![(mission.phase(), 0.0)];
    let lowest = |x: &[f64]| {
        (lay.kcu()..lay.drone())
            .map(|i| x[lay.pos(i) + 2])
            .fold(f64::INFINITY, f64::min)
    };
    let mut y = plant.outputs(0.0, &x0);
    metrics.observe(&y, lowest(&x0));
    let mut commands = Commands::default();
    let mut k = 0usize;
    let verdict = loop {
        let t = integrator.t();
        if let Some(v) = check(&*mission, &y, lowest(integrator.x()), options, &metrics, t) {
            break v;
        }
        if let Some(message) = mission.goal(t, &y) {
            break Verdict {
                failure: None,
                t,
                message,
            };
        }
        if t >= r.time_limit - 1e-9 {
            break Verdict {
                failure: Some(Failure::TimeLimit),
                t,
                message: format!(
                    "the goal was not reached within the time limit of {} s (phase {})",
                    r.time_limit,
                    mission.phase().name()
                ),
            };
        }
        commands = mission.control(t, dt, &y, &mut plant.inputs);
        if mission.phase() != phases.last().map_or(mission.phase(), |p| p.0) {
            phases.push((mission.phase(), t));
        }
        if k.is_multiple_of(decimation) {
            series.push(t, phases.len() - 1, &integrator.x()[..npos], &y, &commands);
        }
        integrator.inputs_changed();
        let t_next = ((k + 1) as f64 * dt).min(r.time_limit);
        let stop = match integrator.advance_to(&plant, t_next, &mut events) {
            Ok(stop) => stop,
            Err(Error::Simulation { t, reason }) => break failed(t, reason),
            Err(other) => return Err(other),
        };
        let (t_now, x) = (integrator.t(), integrator.x());
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            break failed(t_now, format!("state component {i} is not finite"));
        }
        let thrust = limited_thrust(&plant.inputs.thrust, max_thrust).norm();
        metrics.fly(dt, plant.params.drone_power(thrust), commands.saturated);
        y = plant.outputs(t_now, x);
        metrics.observe(&y, lowest(x));
        k += 1;
        if let Stop::Event(hit) = stop {
            match hit.index {
                KITE_TOUCHDOWN => {
                    break Verdict {
                        failure: Some(Failure::KiteHitGround),
                        t: hit.t,
                        message: format!(
                            "the kite touched the ground (elevation {:.1}°, phase {})",
                            y.elevation.to_degrees(),
                            mission.phase().name()
                        ),
                    };
                }
                DRUM_FULL => {
                    break Verdict {
                        failure: Some(Failure::DrumFull),
                        t: hit.t,
                        message: format!("the drum is full at {:.1} m", y.tether_length),
                    };
                }
                MIN_TETHER_LENGTH if mission.ends_at_min_length() => {
                    break Verdict {
                        failure: None,
                        t: hit.t,
                        message: format!(
                            "reeled in to the minimal tether length {:.2} m, kite at {:.1} m",
                            y.tether_length, y.kite_position.z
                        ),
                    };
                }
                MIN_TETHER_LENGTH => {
                    break Verdict {
                        failure: Some(Failure::KiteHitGround),
                        t: hit.t,
                        message: "the winch reeled the kite in to the ground station".into(),
                    };
                }
                _ => {}
            }
        }
        if !observer(t_now) {
            return Err(Error::Interrupted { t: t_now });
        }
    };
    let t_end = integrator.t();
    series.push(
        t_end,
        phases.len() - 1,
        &integrator.x()[..npos],
        &y,
        &commands,
    );
    metrics.duration = verdict.t;
    if let Some((t, h)) = mission.release() {
        metrics.release_time = Some(t);
        metrics.release_altitude = Some(h);
    }
    let wall_time = clock.elapsed().as_secs_f64();
    Ok(ScenarioResult {
        scenario,
        parameters: r,
        verdict,
        metrics,
        phases,
        series,
        point_names: (0..lay.points()).map(|i| lay.point_name(i)).collect(),
        segments,
        path,
        path_origin,
        max_thrust,
        stats: integrator.stats(),
        wall_time,
        real_time_factor: t_end / wall_time.max(1e-12),
    })
}

/// The result of a scenario whose start does not exist (no parked kite in this wind): a
/// failure verdict at t = 0 with no samples.
fn hopeless(
    scenario: Scenario,
    parameters: Resolved,
    plant: &Plant<&WindField>,
    why: String,
) -> ScenarioResult {
    let lay = plant.layout();
    ScenarioResult {
        scenario,
        parameters,
        verdict: Verdict {
            failure: Some(Failure::NoParkingEquilibrium),
            t: 0.0,
            message: format!("the scenario cannot start: {why}"),
        },
        metrics: Metrics::new(plant.params.battery_energy),
        phases: Vec::new(),
        series: Series::default(),
        point_names: (0..lay.points()).map(|i| lay.point_name(i)).collect(),
        segments: lay.segments,
        path: None,
        path_origin: Vector3::zeros(),
        max_thrust: plant.params.max_thrust,
        stats: Stats::default(),
        wall_time: 0.0,
        real_time_factor: 0.0,
    }
}

/// The verdict of an integrator failure at `t`.
fn failed(t: f64, reason: String) -> Verdict {
    Verdict {
        failure: Some(Failure::IntegratorFailed),
        t,
        message: format!("the integrator failed: {reason}"),
    }
}

/// The failure checks on the outputs `y` at the end of a sample at `t`.
fn check(
    mission: &dyn Mission,
    y: &PlantOutputs,
    lowest: f64,
    options: &ScenarioOptions,
    metrics: &Metrics,
    t: f64,
) -> Option<Verdict> {
    let fail = |failure, message| {
        Some(Verdict {
            failure: Some(failure),
            t,
            message,
        })
    };
    if lowest <= 0.0 {
        return fail(
            Failure::KiteHitGround,
            format!("the kite is on the ground ({lowest:.3} m)"),
        );
    }
    let beta = plane_elevation(y);
    if mission.overshoot_counts() && beta > std::f64::consts::FRAC_PI_2 {
        return fail(
            Failure::Overshoot,
            format!(
                "the kite overshot the ground station (elevation {:.1}° > 90° in the x_W z_W \
                 plane)",
                beta.to_degrees()
            ),
        );
    }
    if y.tether_force > options.tether_force_limit {
        return fail(
            Failure::TetherForceLimit,
            format!(
                "tether force {:.0} N over its limit {:.0} N",
                y.tether_force, options.tether_force_limit
            ),
        );
    }
    if y.link_tension > options.link_force_limit {
        return fail(
            Failure::LinkForceLimit,
            format!(
                "link force {:.0} N over its limit {:.0} N",
                y.link_tension, options.link_force_limit
            ),
        );
    }
    if metrics.drone_energy >= metrics.battery_energy {
        return fail(
            Failure::BatteryEmpty,
            format!(
                "the drone's battery is empty ({:.0} kJ used)",
                metrics.drone_energy / 1e3
            ),
        );
    }
    if !mission.drone_may_touch_ground() && y.drone_position.z < DRONE_ON_GROUND {
        return fail(
            Failure::DroneHitGround,
            format!(
                "the drone hit the ground (phase {}, speed {:.2} m/s)",
                mission.phase().name(),
                y.drone_velocity.norm()
            ),
        );
    }
    None
}
