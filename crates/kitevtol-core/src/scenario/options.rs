//! The options of a scenario run (docs/scenarios.md). Scenario parameters are optional: an
//! absent one takes the scenario's default (the paper's case); one that the scenario does not
//! use is an error naming it, so a typo or a mix-up never passes silently.

use serde::{Deserialize, Serialize};

use super::Scenario;
use crate::config::path_error;
use crate::control::{
    DroneVelocityParams, HeadingParams, PathFollowerParams, SpeedProfile, WinchForceParams,
    WinchSpeedParams,
};
use crate::error::{Error, Result, check_positive, check_range};
use crate::integrate::IntegratorOptions;
use crate::sim::check_sampling;

/// Options of one scenario run; serde with defaults and unknown fields refused.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScenarioOptions {
    /// Mean wind at 20 ft W20 [m/s] (eq. 24), replacing the configuration's `wind.w20`;
    /// default: the scenario's (assisted launch 5, mast launch 8, landing 7).
    pub w20: Option<f64>,
    /// Turbulence seed, replacing the configuration's `wind.seed`.
    pub seed: Option<u64>,
    /// Longest simulated time [s]; the goal not reached by then is a failure (default:
    /// assisted launch 400, mast launch and landing 300).
    pub time_limit: Option<f64>,
    /// Control rate [Hz] (default 20): every controller runs at it, zero-order hold.
    pub control_rate: f64,
    /// Output rate [Hz] (default 10), a divisor of the control rate.
    pub output_rate: f64,
    /// Tether segments; `None` takes the configuration's.
    pub segments: Option<usize>,
    /// Assisted launch: release altitude h_r of the drone [m] (default 130). Mast launch:
    /// kite altitude at which the reel-out stops [m] (default 100).
    pub release_altitude: Option<f64>,
    /// Assisted launch: path angle γ_l [rad] (default 72°, docs/scenarios.md).
    pub path_angle: Option<f64>,
    /// Assisted launch: drone speed along the path v_d [m/s] (default 1).
    pub drone_speed: Option<f64>,
    /// Assisted launch: the drone's speed profile v_d(d) along the launch path, d the path
    /// length still to fly (eq. 31-38), instead of `drone_speed`; default: `drone_speed`,
    /// ramped down over the last 5 m to the landing speed.
    pub speed_profile: Option<SpeedProfile>,
    /// Assisted launch: height of the vertical climb h_i [m] (eq. 25, default 10).
    pub initial_height: Option<f64>,
    /// Assisted launch: tether slack Δ_s of the length set-point [m] (eq. 63; choice: default
    /// 2, the paper gives no value; with 0.5 the short tether between winch and KCU snaps
    /// between slack and taut, takes 5.7 times the integrator steps and pulls the kite back
    /// hard enough to saturate the drone's thrust for 27 s instead of 0.1 s,
    /// docs/scenarios.md).
    pub tether_slack: Option<f64>,
    /// Assisted launch: the drone's speed back to the ground station after the release [m/s]
    /// (choice, the paper does not give it: default 3, a multicopter's usual descent speed).
    pub return_speed: Option<f64>,
    /// Mast launch and landing: nominal reel speed v̄_ro [m/s] (eq. 64; default 1 for the
    /// launch, −1 for the landing).
    pub reel_speed: Option<f64>,
    /// Landing: altitude of the parked kite at the start h_p [m] (default 100).
    pub parking_altitude: Option<f64>,
    /// Landing: tether length that ends it [m] (default 10).
    pub min_tether_length: Option<f64>,
    /// Mast launch: elevation of the kite on the mast β_0 [rad] (default 62°).
    pub mast_elevation: Option<f64>,
    /// Mast and assisted launch: tether length with the kite on its mast [m] (default 10
    /// for the mast launch, 2 for the assisted launch).
    pub mast_tether_length: Option<f64>,
    /// Tether force whose excess fails the run [N] (default 5000).
    pub tether_force_limit: f64,
    /// Link force whose excess fails the run [N] (default 3000).
    pub link_force_limit: f64,
    /// Kite heading controller (eq. 45-60).
    pub heading: HeadingParams,
    /// Winch speed controller.
    pub winch_speed: WinchSpeedParams,
    /// Tether-force state machine (eq. 64) of the mast launch and the landing; its nominal
    /// speed is the scenario's `reel_speed`.
    pub winch_force: WinchForceParams,
    /// Drone velocity controller (eq. 39-44).
    pub drone_velocity: DroneVelocityParams,
    /// Path follower (eq. 31-38).
    pub path_follower: PathFollowerParams,
    /// Integrator (default ROS34PW2, rtol = atol = 1e-3).
    pub integrator: IntegratorOptions,
}

impl Default for ScenarioOptions {
    fn default() -> Self {
        Self {
            w20: None,
            seed: None,
            time_limit: None,
            control_rate: 20.0,
            output_rate: 10.0,
            segments: None,
            release_altitude: None,
            path_angle: None,
            drone_speed: None,
            speed_profile: None,
            initial_height: None,
            tether_slack: None,
            return_speed: None,
            reel_speed: None,
            parking_altitude: None,
            min_tether_length: None,
            mast_elevation: None,
            mast_tether_length: None,
            tether_force_limit: 5000.0,
            link_force_limit: 3000.0,
            heading: HeadingParams::default(),
            winch_speed: WinchSpeedParams::default(),
            winch_force: WinchForceParams::default(),
            drone_velocity: DroneVelocityParams::default(),
            path_follower: PathFollowerParams::default(),
            integrator: IntegratorOptions::default(),
        }
    }
}

/// The scenario parameters with every default filled in (SI units, radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resolved {
    /// W20 [m/s].
    pub w20: f64,
    /// Time limit [s].
    pub time_limit: f64,
    /// h_r [m] (assisted), or the reel-out's end altitude [m] (mast).
    pub release_altitude: f64,
    /// γ_l [rad].
    pub path_angle: f64,
    /// v_d [m/s].
    pub drone_speed: f64,
    /// h_i [m].
    pub initial_height: f64,
    /// Δ_s [m].
    pub tether_slack: f64,
    /// Return speed of the drone [m/s].
    pub return_speed: f64,
    /// v̄_ro [m/s].
    pub reel_speed: f64,
    /// h_p [m].
    pub parking_altitude: f64,
    /// Landing's end length [m].
    pub min_tether_length: f64,
    /// β_0 [rad].
    pub mast_elevation: f64,
    /// Tether length on the mast [m].
    pub mast_tether_length: f64,
}

impl ScenarioOptions {
    /// Parses and validates options for `scenario` from JSON text.
    pub fn from_json_str(scenario: Scenario, text: &str) -> Result<Self> {
        let mut de = serde_json::Deserializer::from_str(text);
        let options: Self = serde_path_to_error::deserialize(&mut de).map_err(path_error)?;
        options.resolve(scenario)?;
        Ok(options)
    }

    /// The scenario parameters: each one given or the scenario's default, validated; a
    /// parameter the scenario does not use is an error naming it.
    pub fn resolve(&self, scenario: Scenario) -> Result<Resolved> {
        self.check_common()?;
        let deg = f64::to_radians;
        let (assisted, mast, landing) = (
            scenario == Scenario::AssistedLaunch,
            scenario == Scenario::MastLaunch,
            scenario == Scenario::Landing,
        );
        let pick = |name: &str, given: Option<f64>, default: Option<f64>| -> Result<f64> {
            match (given, default) {
                (Some(v), Some(_)) => Ok(v),
                (None, Some(d)) => Ok(d),
                (Some(v), None) => Err(Error::config(
                    name,
                    v,
                    format!("unset: {} does not use it", scenario.name()),
                )),
                (None, None) => Ok(f64::NAN),
            }
        };
        let only = |yes: bool, v: f64| yes.then_some(v);
        let r = Resolved {
            w20: pick("w20", self.w20, Some(scenario.default_w20()))?,
            time_limit: pick(
                "time_limit",
                self.time_limit,
                Some(if assisted { 400.0 } else { 300.0 }),
            )?,
            release_altitude: pick(
                "release_altitude",
                self.release_altitude,
                only(assisted, 130.0).or(only(mast, 100.0)),
            )?,
            path_angle: pick("path_angle", self.path_angle, only(assisted, deg(72.0)))?,
            drone_speed: pick("drone_speed", self.drone_speed, only(assisted, 1.0))?,
            initial_height: pick("initial_height", self.initial_height, only(assisted, 10.0))?,
            tether_slack: pick("tether_slack", self.tether_slack, only(assisted, 2.0))?,
            return_speed: pick("return_speed", self.return_speed, only(assisted, 3.0))?,
            reel_speed: pick(
                "reel_speed",
                self.reel_speed,
                only(mast, 1.0).or(only(landing, -1.0)),
            )?,
            parking_altitude: pick(
                "parking_altitude",
                self.parking_altitude,
                only(landing, 100.0),
            )?,
            min_tether_length: pick(
                "min_tether_length",
                self.min_tether_length,
                only(landing, 10.0),
            )?,
            mast_elevation: pick("mast_elevation", self.mast_elevation, only(mast, deg(62.0)))?,
            mast_tether_length: pick(
                "mast_tether_length",
                self.mast_tether_length,
                only(mast, 10.0).or(only(assisted, 2.0)),
            )?,
        };
        if let Some(profile) = &self.speed_profile {
            if !assisted {
                return Err(Error::config(
                    "speed_profile",
                    "set",
                    format!("unset: {} does not use it", scenario.name()),
                ));
            }
            if self.drone_speed.is_some() {
                return Err(Error::config(
                    "speed_profile",
                    "set with drone_speed",
                    "one of speed_profile and drone_speed",
                ));
            }
            profile.validate()?;
        }
        check_range("w20", r.w20, 0.0, 30.0)?;
        check_positive("time_limit", r.time_limit, 7200.0)?;
        if assisted {
            check_range("release_altitude", r.release_altitude, 20.0, 300.0)?;
            check_range("path_angle", r.path_angle, deg(30.0), deg(85.0))?;
            check_positive("drone_speed", r.drone_speed, 10.0)?;
            check_positive("return_speed", r.return_speed, 10.0)?;
            check_range("tether_slack", r.tether_slack, 0.0, 20.0)?;
            check_range("initial_height", r.initial_height, 2.0, 50.0)?;
            check_range("mast_tether_length", r.mast_tether_length, 1.0, 10.0)?;
        }
        if mast {
            check_range("release_altitude", r.release_altitude, 20.0, 500.0)?;
            check_range("reel_speed", r.reel_speed, 0.05, 5.0)?;
            check_range("mast_elevation", r.mast_elevation, deg(20.0), deg(85.0))?;
            check_range("mast_tether_length", r.mast_tether_length, 3.0, 50.0)?;
        }
        if landing {
            check_range("reel_speed", r.reel_speed, -5.0, -0.05)?;
            check_range("parking_altitude", r.parking_altitude, 20.0, 500.0)?;
            check_range(
                "min_tether_length",
                r.min_tether_length,
                2.0,
                0.5 * r.parking_altitude,
            )?;
        }
        Ok(r)
    }

    fn check_common(&self) -> Result<()> {
        check_positive("control_rate", self.control_rate, 1000.0)?;
        check_sampling(self.control_rate, self.output_rate, self.segments)?;
        check_positive("tether_force_limit", self.tether_force_limit, 1e6)?;
        check_positive("link_force_limit", self.link_force_limit, 1e6)?;
        self.heading.validate()?;
        self.winch_speed.validate()?;
        self.winch_force.validate()?;
        self.drone_velocity.validate()?;
        self.path_follower.validate()?;
        self.integrator.validate()
    }

    /// Control samples per output sample.
    pub fn decimation(&self) -> usize {
        (self.control_rate / self.output_rate).round() as usize
    }
}
