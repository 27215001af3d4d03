//! The winch speed controller: the motor torque M_c that makes the drum follow a reel-speed
//! set-point v_set, computed once per control sample and held (docs/control.md).
//!
//! Over a sample of length Δt with the torque held, the drum of eq. 22 obeys
//! J_w ω̇_w = r_w F_t − ν_w ω_w + M_c. The controller asks for the drum speed change of a
//! first-order response with bandwidth k_ω sampled exactly,
//! Δω = (1 − e^(−k_ω Δt)) (ω_set − ω_w), limited to ±a_max Δt, and inverts the drum model at
//! the sample's start for it:
//! M_c = J_w Δω/Δt + ν_w ω_w − r_w F_t (the measured tether torque and the friction are
//! cancelled: the tether force enters as a measured disturbance, not as a model).
//! The set-point is limited to ±v_max and the torque to ±M_max = r_w F_max, the drive's limits.
//! On the nominal drum the speed error shrinks by e^(−k_ω Δt) per sample, whatever k_ω Δt;
//! what the tether force does within the sample is corrected at the next one.

use serde::{Deserialize, Serialize};

use super::Controller;
use crate::error::{Result, check_positive};
use crate::model::winch::WinchModel;

/// Parameters of the winch speed controller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WinchSpeedParams {
    /// Closed-loop bandwidth k_ω [1/s] (default 10: a speed step settles to 1 % in 0.46 s,
    /// ten times faster than the force controller's reactions to the tether force).
    pub bandwidth: f64,
}

impl Default for WinchSpeedParams {
    fn default() -> Self {
        Self { bandwidth: 10.0 }
    }
}

impl WinchSpeedParams {
    /// Checks every field; errors name it as `winch_speed.<name>`.
    pub fn validate(&self) -> Result<()> {
        check_positive("winch_speed.bandwidth", self.bandwidth, 1e4)
    }
}

/// What the speed controller reads at a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WinchSpeedInput {
    /// Reel-speed set-point v_set [m/s] (positive reels out).
    pub set_point: f64,
    /// Measured drum speed ω_w [rad/s].
    pub omega: f64,
    /// Measured tether force at the drum ‖F_s,1‖ [N].
    pub tension: f64,
}

/// The winch speed controller (no state but the drum model it inverts).
#[derive(Debug, Clone, PartialEq)]
pub struct WinchSpeedController {
    params: WinchSpeedParams,
    drum: WinchModel,
}

impl WinchSpeedController {
    /// A controller for the drum `drum` (radius, inertia, friction and limits; validated
    /// parameters).
    pub fn new(params: WinchSpeedParams, drum: WinchModel) -> Result<Self> {
        params.validate()?;
        Ok(Self { params, drum })
    }

    /// The drum model it inverts.
    pub fn drum(&self) -> &WinchModel {
        &self.drum
    }
}

impl Controller for WinchSpeedController {
    type Input = WinchSpeedInput;
    /// The motor torque M_c [N m] to hold over the sample.
    type Output = f64;

    fn update(&mut self, dt: f64, input: &WinchSpeedInput) -> f64 {
        let d = &self.drum;
        let target = (input.set_point / d.radius).clamp(-d.max_omega, d.max_omega);
        let gain = 1.0 - (-self.params.bandwidth * dt).exp();
        let dw = (gain * (target - input.omega)).clamp(-d.max_alpha * dt, d.max_alpha * dt);
        let m = d.inertia * dw / dt + d.friction * input.omega - d.radius * input.tension;
        m.clamp(-d.max_torque, d.max_torque)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The drum-side winch of the default configuration (model/params.rs).
    fn drum() -> WinchModel {
        WinchModel {
            radius: 0.1615,
            inertia: 7.84176,
            friction: 0.798,
            max_torque: 646.0,
            max_omega: 8.0 / 0.1615,
            max_alpha: 4.0 / 0.1615,
            speed_gain: 20.0,
        }
    }

    /// Integrates the drum (eq. 22) over one sample with the torque held, the tension
    /// `tension(t)` varying within it (explicit Euler with 1000 substeps: its error, ~1e-7
    /// of the speed change, is far below the tolerances asserted).
    fn drum_sample(
        d: &WinchModel,
        omega: f64,
        m: f64,
        dt: f64,
        tension: impl Fn(f64) -> f64,
        t0: f64,
    ) -> f64 {
        let n = 1000;
        let h = dt / n as f64;
        let mut w = omega;
        for i in 0..n {
            let t = t0 + i as f64 * h;
            w += h * d.acceleration_with(m.clamp(-d.max_torque, d.max_torque), w, tension(t));
        }
        w
    }

    /// Constant tension: the closed loop is the exact sampled first-order response, the speed
    /// error shrinking by e^(−k_ω Δt) per sample (here 0.6065 at 10 1/s and 20 Hz), after the
    /// acceleration-limited start (4 m/s² up to where the first-order step asks for less).
    #[test]
    fn follows_a_step_as_the_sampled_first_order_response() {
        let d = drum();
        let mut c = WinchSpeedController::new(WinchSpeedParams::default(), d).unwrap();
        let (dt, tension) = (0.05, 500.0);
        let mut omega = 0.0;
        let mut speeds = vec![];
        for k in 0..40 {
            let input = WinchSpeedInput {
                set_point: 1.0,
                omega,
                tension,
            };
            let m = c.update(dt, &input);
            omega = drum_sample(&d, omega, m, dt, |_| tension, k as f64 * dt);
            speeds.push(omega * d.radius);
        }
        // Acceleration-limited: 0.2 m/s per sample until the error is small enough.
        assert!((speeds[0] - 0.2).abs() < 1e-3, "{speeds:?}");
        // The error ratio of two late samples is e^(−0.5) (friction is cancelled at the
        // sample's start only: within the sample it changes by ν Δω Δt/J ≈ 5e-3 of Δω).
        let (e1, e2) = (1.0 - speeds[6], 1.0 - speeds[7]);
        assert!((e2 / e1 - (-0.5f64).exp()).abs() < 0.01, "{e1} {e2}");
        assert!((speeds[39] - 1.0).abs() < 1e-6, "{:?}", speeds[39]);
    }

    /// A tether force that changes within the sample acts as a disturbance; with a force
    /// ramp of 1000 N/s the speed stays within the one-sample effect
    /// r_w Ḟ Δt² / J_w · r_w ≈ 8.3e-3 m/s of the set-point, and returns to it once the force
    /// is constant.
    #[test]
    fn rejects_a_changing_tether_force() {
        let d = drum();
        let mut c = WinchSpeedController::new(WinchSpeedParams::default(), d).unwrap();
        let dt = 0.05;
        let force = |t: f64| 300.0 + 1000.0 * t.min(2.0);
        let mut omega = 1.0 / d.radius;
        let mut worst: f64 = 0.0;
        for k in 0..80 {
            let t = k as f64 * dt;
            let input = WinchSpeedInput {
                set_point: 1.0,
                omega,
                tension: force(t),
            };
            let m = c.update(dt, &input);
            omega = drum_sample(&d, omega, m, dt, force, t);
            worst = worst.max((omega * d.radius - 1.0).abs());
        }
        let bound = d.radius * d.radius * 1000.0 * dt * dt / d.inertia;
        assert!(worst < 2.0 * bound, "{worst} vs one-sample bound {bound}");
        assert!((omega * d.radius - 1.0).abs() < 1e-6);
    }

    /// Above the force limit the torque saturates and the drum slips out (the drive cannot
    /// hold it), and the set-point is limited to ±v_max.
    #[test]
    fn respects_the_drive_limits() {
        let d = drum();
        let mut c = WinchSpeedController::new(WinchSpeedParams::default(), d).unwrap();
        let hold = WinchSpeedInput {
            set_point: 0.0,
            omega: 0.0,
            tension: 5000.0,
        };
        assert_eq!(c.update(0.05, &hold), -d.max_torque);
        let fast = WinchSpeedInput {
            set_point: 100.0,
            omega: d.max_omega,
            tension: 0.0,
        };
        // At v_max already: only the friction torque is commanded.
        let m = c.update(0.05, &fast);
        assert!((m - d.friction * d.max_omega).abs() < 1e-9, "{m}");
        let bad = WinchSpeedParams { bandwidth: -1.0 };
        assert!(WinchSpeedController::new(bad, d).is_err());
    }
}
