//! Drone velocity control (paper eq. 39-44, docs/control.md) with pseudo-control hedging
//! (Johnson and Calise, the paper's ref. [14]).
//!
//! * Reference filter, state v_r: a_r = (v_c − v_r)/τ_r (eq. 43).
//! * Error e_v = v_r − v_k (eq. 39) and pseudo-control ν_r = a_r + K_v e_v + K_i ∫ e_v dt
//!   (eq. 42; K_v diagonal; K_i = 0 is the paper's law, see below).
//! * Thrust F_p = m_D (ν_r − g) − F_l (eq. 41 with F_g = m_D g, g = (0, 0, −9.81) m/s²):
//!   gravity compensated, and the link force F_l on the drone fed forward when it is measured
//!   (pass zero to leave the kite's pull to the feedback, as the paper does: eq. 44 then
//!   leaves a steady velocity error −F_l/(m_D K_v), e.g. 30 m/s for 200 N on the 3.56 kg
//!   drone at K_v = 2 1/s, so a measured or estimated link force is recommended).
//! * The magnitude of F_p is limited to [T_min, T_max] with its direction kept (eq. 14-15).
//! * Hedging: ν_h = ν_r − ν_a, with ν_a = (F_p,sat + F_l)/m_D + g the pseudo-control the
//!   saturated thrust achieves, is taken out of the reference's derivative:
//!   v̇_r = a_r − ν_h. As in Johnson and Calise, a_r in ν_r is the unhedged filter output (the
//!   hedge moves the reference, not the feed-forward; with the hedged value in ν_r, ν_h would
//!   depend on itself). Then v̇_r − v̇_k = −K_v e_v − K_i ∫e_v − Δ/m_D whether the thrust is
//!   saturated or not: the reference moves only as fast as the drone can, nothing winds up.
//!
//! Discrete form (one call per sample, thrust held): the reference and the integral advance by
//! the forward step, v_r ← v_r + Δt (a_r − ν_h), ∫e ← ∫e + Δt e_v. A point mass under the held
//! thrust (and a constant link force) changes its velocity by exactly Δt ν_a, so the sampled
//! error obeys e ← e − Δt (K_v e + K_i ∫e) with or without saturation. The forward step needs
//! Δt < 2τ_r and K_v Δt < 2 (at 50 Hz and the defaults the products are 0.02 and 0.04); the
//! filter step is capped at the deadbeat Δt/τ_r = 1.
//!
//! What hedging buys depends on the law. With the paper's P law (K_i = 0) a saturation cannot
//! make the drone overshoot: without hedging the reference simply runs ahead to v_c (the gap
//! v_r − v_k grows to about v_c − v_k) and the drone reacts late to a command that changes while
//! it is saturated. With integral action (K_i > 0, which removes the steady error of an
//! unmeasured pull) the unhedged integral winds up and the drone overshoots once the thrust
//! recovers; with hedging it does not (tests).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::Controller;
use crate::error::{Result, check_positive, check_range};
use crate::model::params::PlantParams;

/// Gains and switches of the velocity controller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DroneVelocityParams {
    /// Reference filter time constant τ_r [s] (default 1: the paper's v_d = 1 m/s commands
    /// then ask for at most 1 m/s², a third of what the loaded drone has to spare).
    pub tau: f64,
    /// Diagonal velocity gain K_v [1/s] per W axis (default 2: error time constant 0.5 s,
    /// twice as fast as the reference filter).
    pub kv: [f64; 3],
    /// Diagonal integral gain K_i [1/s²] per W axis (default 0, the paper's law; K_i ≤ K_v²/4
    /// keeps the error dynamics s² + K_v s + K_i free of oscillation).
    pub ki: [f64; 3],
    /// Pseudo-control hedging on (default true).
    pub hedging: bool,
}

impl Default for DroneVelocityParams {
    fn default() -> Self {
        Self {
            tau: 1.0,
            kv: [2.0; 3],
            ki: [0.0; 3],
            hedging: true,
        }
    }
}

impl DroneVelocityParams {
    /// Checks every field; errors name it as `drone_velocity.<name>`.
    pub fn validate(&self) -> Result<()> {
        check_positive("drone_velocity.tau", self.tau, 1e3)?;
        for (i, (kv, ki)) in self.kv.iter().zip(&self.ki).enumerate() {
            check_positive(&format!("drone_velocity.kv[{i}]"), *kv, 1e3)?;
            check_range(&format!("drone_velocity.ki[{i}]"), *ki, 0.0, 1e3)?;
        }
        Ok(())
    }
}

/// The drone as the controller sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DroneLimits {
    /// Drone mass m_D [kg].
    pub mass: f64,
    /// Gravitational acceleration g [m/s²] (positive).
    pub gravity: f64,
    /// Smallest total thrust T_min [N].
    pub min_thrust: f64,
    /// Largest total thrust T_max [N].
    pub max_thrust: f64,
}

impl DroneLimits {
    /// The plant's drone: m_D and T_max from the sizing, T_min = 0 (eq. 14-15).
    pub fn from_plant(p: &PlantParams) -> Self {
        Self {
            mass: p.drone_mass,
            gravity: p.gravity,
            min_thrust: 0.0,
            max_thrust: p.max_thrust,
        }
    }

    /// Checks every field; errors name it as `drone.<name>`.
    pub fn validate(&self) -> Result<()> {
        check_positive("drone.mass", self.mass, 1e4)?;
        check_positive("drone.gravity", self.gravity, 100.0)?;
        check_positive("drone.max_thrust", self.max_thrust, 1e7)?;
        check_range("drone.min_thrust", self.min_thrust, 0.0, self.max_thrust)
    }
}

/// What the velocity controller reads at a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DroneVelocityInput {
    /// Commanded velocity v_c [m/s] (W), e.g. from the path follower.
    pub command: Vector3<f64>,
    /// Measured drone velocity v_k [m/s] (W).
    pub velocity: Vector3<f64>,
    /// Measured or estimated link force on the drone F_l [N] (W); zero when detached or
    /// not measured.
    pub link_force: Vector3<f64>,
}

/// The command of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DroneVelocityOutput {
    /// Thrust vector to apply [N] (W), within [T_min, T_max].
    pub thrust: Vector3<f64>,
    /// Reference velocity v_r at the sample's start [m/s] (W).
    pub reference: Vector3<f64>,
    /// Whether the thrust limit cut the command.
    pub saturated: bool,
}

/// The velocity controller: reference v_r and error integral.
#[derive(Debug, Clone, PartialEq)]
pub struct DroneVelocityController {
    params: DroneVelocityParams,
    drone: DroneLimits,
    reference: Vector3<f64>,
    integral: Vector3<f64>,
}

impl DroneVelocityController {
    /// A controller whose reference starts at the measured velocity `velocity` [m/s].
    pub fn new(
        params: DroneVelocityParams,
        drone: DroneLimits,
        velocity: Vector3<f64>,
    ) -> Result<Self> {
        params.validate()?;
        drone.validate()?;
        Ok(Self {
            params,
            drone,
            reference: velocity,
            integral: Vector3::zeros(),
        })
    }

    /// Reference velocity v_r [m/s] (W).
    pub fn reference(&self) -> Vector3<f64> {
        self.reference
    }
}

impl Controller for DroneVelocityController {
    type Input = DroneVelocityInput;
    type Output = DroneVelocityOutput;

    fn update(&mut self, dt: f64, input: &DroneVelocityInput) -> DroneVelocityOutput {
        let (p, d) = (&self.params, &self.drone);
        let g = Vector3::new(0.0, 0.0, -d.gravity);
        let a_r = (input.command - self.reference) / p.tau;
        let e = self.reference - input.velocity;
        let kv = Vector3::from(p.kv);
        let ki = Vector3::from(p.ki);
        let nu = a_r + kv.component_mul(&e) + ki.component_mul(&self.integral);
        let wanted = (nu - g) * d.mass - input.link_force;
        let size = wanted.norm();
        let thrust = if !size.is_finite() {
            Vector3::new(0.0, 0.0, d.min_thrust)
        } else if size > d.max_thrust {
            wanted * (d.max_thrust / size)
        } else if size < d.min_thrust {
            if size > 0.0 {
                wanted * (d.min_thrust / size)
            } else {
                Vector3::new(0.0, 0.0, d.min_thrust)
            }
        } else {
            wanted
        };
        let hedge = if p.hedging {
            (wanted - thrust) / d.mass
        } else {
            Vector3::zeros()
        };
        let reference = self.reference;
        let step = (dt / p.tau).min(1.0) * p.tau;
        self.reference += (a_r - hedge) * step;
        self.integral += e * dt;
        DroneVelocityOutput {
            thrust,
            reference,
            saturated: thrust != wanted,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::SystemConfig;
    use crate::model::params::PlantOptions;

    /// The sized drone of the default configuration (3.56 kg, T_max = 229.2 N).
    fn drone() -> DroneLimits {
        let p = PlantParams::new(&SystemConfig::default(), 6, PlantOptions::default()).unwrap();
        DroneLimits::from_plant(&p)
    }

    /// A vertical run of a point mass (the drone) under the held thrust, a constant pull
    /// `pull` [N] straight down (the kite; `measured` feeds it forward), and a command that
    /// steps from `v0` to `v1` at 1 s; returns (t, v_c, v_r, v_k, saturated) per sample.
    fn climb(
        params: DroneVelocityParams,
        pull: f64,
        measured: bool,
        v0: f64,
        v1: f64,
    ) -> Vec<(f64, f64, f64, f64, bool)> {
        let d = drone();
        let dt = 0.02;
        let mut v = Vector3::new(0.0, 0.0, v0);
        let mut c = DroneVelocityController::new(params, d, v).unwrap();
        // Start in the steady state: the integral holding an unmeasured pull.
        if !measured && params.ki[2] > 0.0 {
            c.integral.z = pull / d.mass / params.ki[2];
        }
        let force = Vector3::new(0.0, 0.0, -pull);
        let mut out = vec![];
        for k in 0..1500 {
            let t = k as f64 * dt;
            let v_c = if t < 1.0 { v0 } else { v1 };
            let input = DroneVelocityInput {
                command: Vector3::new(0.0, 0.0, v_c),
                velocity: v,
                link_force: if measured { force } else { Vector3::zeros() },
            };
            let o = c.update(dt, &input);
            out.push((t, v_c, o.reference.z, v.z, o.saturated));
            v += (o.thrust + force) / d.mass * dt + Vector3::new(0.0, 0.0, -d.gravity) * dt;
        }
        out
    }

    /// Unsaturated, with the pull measured, the sampled error obeys e ← (1 − K_v Δt) e and the
    /// drone follows the reference filter: a 1 m/s step is tracked within 1e-12 m/s of the
    /// reference (the reference starts on the drone, so e stays 0), and v_r is the forward-step
    /// filter (1 − Δt/τ)^k.
    #[test]
    fn follows_the_reference_filter_when_not_saturated() {
        let run = climb(DroneVelocityParams::default(), 50.0, true, 0.0, 1.0);
        for &(t, _, v_r, v, sat) in &run {
            assert!(!sat);
            assert!((v_r - v).abs() < 1e-12, "{t}: {v_r} {v}");
            let k = ((t - 1.0) / 0.02).round();
            let want = if k <= 0.0 { 0.0 } else { 1.0 - 0.98f64.powf(k) };
            assert!((v_r - want).abs() < 1e-12, "{t}: {v_r} vs {want}");
        }
    }

    /// Climbing 1 → 5 m/s with a 190 N pull: the thrust left over gives 1.2 m/s², so the
    /// drone saturates for seconds. With the paper's P law, hedged, the reference stays on the
    /// drone (|v_r − v_k| < 1e-9 m/s: nothing winds up); unhedged it runs 1.37 m/s ahead. In
    /// neither run does the drone pass 5 m/s (a P law cannot overshoot here).
    #[test]
    fn hedging_keeps_the_reference_on_the_drone() {
        for hedging in [true, false] {
            let params = DroneVelocityParams {
                hedging,
                ..Default::default()
            };
            let run = climb(params, 190.0, true, 1.0, 5.0);
            let gap = run.iter().map(|r| (r.2 - r.3).abs()).fold(0.0, f64::max);
            let peak = run.iter().map(|r| r.3).fold(0.0, f64::max);
            let saturated = run.iter().filter(|r| r.4).count() as f64 * 0.02;
            assert!(saturated > 2.0, "{saturated}");
            assert!(peak <= 5.0 + 1e-9, "{peak}");
            if hedging {
                assert!(gap < 1e-9, "{gap}");
            } else {
                assert!((gap - 1.37).abs() < 0.01, "{gap}");
            }
        }
    }

    /// The same climb with integral action (K_i = 1 1/s², critically damped with K_v = 2)
    /// against an unmeasured 190 N pull: hedged, tracking resumes without overshoot and is
    /// within 2 % of 5 m/s 4.8 s after the step; unhedged the integral winds up during the
    /// 3.9 s of saturation and the drone overshoots to 6.0 m/s (20 %), settling only after
    /// 8.4 s.
    #[test]
    fn hedging_prevents_integral_windup_and_overshoot() {
        let settle = |run: &[(f64, f64, f64, f64, bool)]| {
            let last_out = run.iter().rposition(|r| (r.3 - 5.0).abs() > 0.1).unwrap();
            run[last_out + 1].0 - 1.0
        };
        let params = DroneVelocityParams {
            ki: [1.0; 3],
            ..Default::default()
        };
        let hedged = climb(params, 190.0, false, 1.0, 5.0);
        let peak = hedged.iter().map(|r| r.3).fold(0.0, f64::max);
        assert!(peak <= 5.0 + 1e-6, "{peak}");
        assert!((settle(&hedged) - 4.8).abs() < 0.1, "{}", settle(&hedged));
        let unhedged = climb(
            DroneVelocityParams {
                hedging: false,
                ..params
            },
            190.0,
            false,
            1.0,
            5.0,
        );
        let peak = unhedged.iter().map(|r| r.3).fold(0.0, f64::max);
        assert!((peak - 6.0).abs() < 0.02, "{peak}");
        assert!(
            (settle(&unhedged) - 8.4).abs() < 0.1,
            "{}",
            settle(&unhedged)
        );
        let saturated = unhedged.iter().filter(|r| r.4).count() as f64 * 0.02;
        assert!((saturated - 3.9).abs() < 0.05, "{saturated}");
    }

    /// Thrust limits: the direction is kept when the magnitude is cut to T_max or raised to
    /// T_min; bad parameters name their field.
    #[test]
    fn thrust_limits_keep_the_direction() {
        let d = DroneLimits {
            min_thrust: 10.0,
            ..drone()
        };
        let mut c =
            DroneVelocityController::new(DroneVelocityParams::default(), d, Vector3::zeros())
                .unwrap();
        let input = DroneVelocityInput {
            command: Vector3::new(500.0, 0.0, 0.0),
            velocity: Vector3::zeros(),
            link_force: Vector3::zeros(),
        };
        let o = c.update(0.02, &input);
        assert!(o.saturated && (o.thrust.norm() - d.max_thrust).abs() < 1e-9);
        // Wanted: m (500/τ, 0, g) → same direction.
        let wanted = Vector3::new(500.0, 0.0, d.gravity).normalize();
        assert!((o.thrust.normalize() - wanted).norm() < 1e-12);
        // Free fall commanded (ν = g): T_min straight up.
        let mut c =
            DroneVelocityController::new(DroneVelocityParams::default(), d, Vector3::zeros())
                .unwrap();
        let fall = DroneVelocityInput {
            command: Vector3::new(0.0, 0.0, -d.gravity),
            ..input
        };
        let o = c.update(0.02, &fall);
        assert!(
            o.saturated && (o.thrust - Vector3::new(0.0, 0.0, 10.0)).norm() < 1e-9,
            "{}",
            o.thrust
        );
        let bad = DroneVelocityParams {
            tau: 0.0,
            ..Default::default()
        };
        assert!(DroneVelocityController::new(bad, d, Vector3::zeros()).is_err());
        let bad = DroneLimits {
            min_thrust: 1e6,
            ..d
        };
        assert!(
            DroneVelocityController::new(DroneVelocityParams::default(), bad, Vector3::zeros())
                .is_err()
        );
    }
}
