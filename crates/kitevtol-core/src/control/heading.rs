//! The kite heading controller of the paper (eq. 45-60, docs/control.md): it tracks a commanded
//! tangential heading Ψ_t,c (0 = kite pointing to the zenith) with the steering input u_s.
//!
//! Turn-rate model (Jehle and Schmehl 2014, docs/model.md): Ψ̇_t cos Θ_t ≈ c1 v_a u_s
//! (+ a gravity term treated as a disturbance), so the dynamic inversion
//!
//! * reference filter Ψ̇_t,r = (Ψ_t,c − Ψ_t,r)/τ_Ψ (state Ψ_t,r),
//! * error e_Ψ = Ψ_t,r − Ψ_t (wrapped to (−π, π]),
//! * pseudo-control ν_Ψ = Ψ̇_t,r + k_p e_Ψ + k_i ∫ e_Ψ dt,
//! * u_s = cos Θ_t ν_Ψ / (c1 v_a), saturated to [−1, 1],
//!
//! with conditional-integration anti-windup: the integral is frozen while u_s is saturated
//! and the error would drive it further into the limit. Discretised exactly for a constant
//! command over a sample (the filter's exponential), integral by the forward rule.

use serde::{Deserialize, Serialize};

use super::Controller;
use crate::error::{Result, check_positive, check_range};

/// Parameters of the heading controller (defaults in `Default`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HeadingParams {
    /// Turn-rate coefficient c1 [rad/m] of our four-point kite, identified with the steering
    /// case (README "## Simulation": 0.147-0.155 rad/m at 8-10 m/s, default 0.15; published
    /// values for the real kite 0.0613 and 0.0786 rad/m).
    pub c1: f64,
    /// Proportional gain k_p [1/s] (default 1.5: above the ≈ 0.22 1/s open-loop growth rate
    /// of the parked kite's heading, below the ≈ 4 1/s where the roll lag of the four-point
    /// kite starts to matter).
    pub kp: f64,
    /// Integral gain k_i [1/s²] (default 0.3).
    pub ki: f64,
    /// Time constant τ_Ψ of the reference filter [s] (default 1).
    pub tau: f64,
    /// Floor of the apparent wind speed in the inversion [m/s] (default 1; protects the
    /// division in calm air).
    pub min_apparent_speed: f64,
}

impl Default for HeadingParams {
    fn default() -> Self {
        Self {
            c1: 0.15,
            kp: 1.5,
            ki: 0.3,
            tau: 1.0,
            min_apparent_speed: 1.0,
        }
    }
}

impl HeadingParams {
    /// Checks every field; errors name it as `heading.<name>`.
    pub fn validate(&self) -> Result<()> {
        check_positive("heading.c1", self.c1, 10.0)?;
        check_range("heading.kp", self.kp, 0.0, 100.0)?;
        check_range("heading.ki", self.ki, 0.0, 100.0)?;
        check_positive("heading.tau", self.tau, 1e3)?;
        check_positive("heading.min_apparent_speed", self.min_apparent_speed, 100.0)
    }
}

/// The controller's state: reference heading Ψ_t,r [rad] and error integral [rad s].
#[derive(Debug, Clone, PartialEq)]
pub struct HeadingController {
    params: HeadingParams,
    reference: f64,
    integral: f64,
}

/// Wraps an angle to (−π, π] [rad].
pub fn wrap_angle(a: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let w = a - two_pi * (a / two_pi).round();
    if w <= -std::f64::consts::PI {
        w + two_pi
    } else {
        w
    }
}

impl HeadingController {
    /// A controller whose reference starts at the measured heading `heading` [rad], so a
    /// kite that is not yet at the command is turned smoothly (validated parameters).
    pub fn new(params: HeadingParams, heading: f64) -> Result<Self> {
        params.validate()?;
        Ok(Self {
            params,
            reference: heading,
            integral: 0.0,
        })
    }

    /// Starts over from the measured heading `heading` [rad]: the reference there, the
    /// integral empty.
    pub fn restart(&mut self, heading: f64) {
        self.reference = heading;
        self.integral = 0.0;
    }

    /// The parameters.
    pub fn params(&self) -> &HeadingParams {
        &self.params
    }

    /// Current reference heading Ψ_t,r [rad].
    pub fn reference(&self) -> f64 {
        self.reference
    }

    /// One control sample of length `dt` [s]: from the command `command` Ψ_t,c, the measured
    /// heading Ψ_t and pitch Θ_t [rad] and apparent wind speed v_a [m/s], the steering input
    /// u_s ∈ [−1, 1] to hold until the next sample.
    pub fn update(&mut self, dt: f64, command: f64, heading: f64, pitch: f64, v_a: f64) -> f64 {
        let p = &self.params;
        let gap = wrap_angle(command - self.reference);
        let rate_r = gap / p.tau;
        let error = wrap_angle(self.reference - heading);
        let nu = rate_r + p.kp * error + p.ki * self.integral;
        let raw = pitch.cos() * nu / (p.c1 * v_a.max(p.min_apparent_speed));
        let u = if raw.is_finite() {
            raw.clamp(-1.0, 1.0)
        } else {
            0.0
        };
        // Anti-windup: integrate unless saturated with the error pushing further out.
        let saturated = raw.abs() > 1.0 && raw.signum() == error.signum();
        if !saturated {
            self.integral += error * dt;
        }
        // Exact step of the first-order reference filter over the sample.
        self.reference = wrap_angle(command - gap * (-dt / p.tau).exp());
        u
    }
}

/// What the heading controller reads at a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingInput {
    /// Commanded tangential heading Ψ_t,c [rad] (0 during launch and landing).
    pub command: f64,
    /// Measured tangential heading Ψ_t [rad].
    pub heading: f64,
    /// Measured pitch Θ_t relative to the tangential plane [rad].
    pub pitch: f64,
    /// Apparent wind speed v_a at the kite [m/s].
    pub apparent_speed: f64,
}

impl Controller for HeadingController {
    type Input = HeadingInput;
    /// Steering input u_s ∈ [−1, 1].
    type Output = f64;

    fn update(&mut self, dt: f64, i: &HeadingInput) -> f64 {
        HeadingController::update(self, dt, i.command, i.heading, i.pitch, i.apparent_speed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_keeps_angles_in_half_open_interval() {
        let pi = std::f64::consts::PI;
        assert_eq!(wrap_angle(pi), pi);
        assert!((wrap_angle(-pi) - pi).abs() < 1e-15);
        assert!((wrap_angle(3.0 * pi / 2.0) + pi / 2.0).abs() < 1e-15);
        assert_eq!(wrap_angle(0.3), 0.3);
    }

    /// On the model it inverts (Ψ̇ cos Θ = c1 v_a u_s), the loop is linear: the heading
    /// follows the reference filter exactly when started on it, and a step error decays.
    #[test]
    fn inverts_the_turn_rate_model() {
        let params = HeadingParams::default();
        let (dt, v_a, pitch) = (0.001, 10.0, -0.1);
        let mut c = HeadingController::new(params, 0.0).unwrap();
        let mut psi = 0.2; // initial error −0.2 rad
        for _ in 0..40_000 {
            let u = c.update(dt, 0.0, psi, pitch, v_a);
            psi += dt * params.c1 * v_a * u / pitch.cos();
        }
        // Closed-loop error dynamics s² + k_p s + k_i = 0: poles −1.26 and −0.24 1/s; after
        // 40 s the slow mode has decayed by e^-9.5 (measured 4e-4 rad left after 20 s).
        assert!(psi.abs() < 1e-4, "{psi}");
        // A 1 rad command through the filter: after 5 τ the heading is within 1 % of it
        // (e^-5 = 0.7 % of the step left in the reference, the tracking error is smaller).
        let mut c = HeadingController::new(params, 0.0).unwrap();
        let mut psi = 0.0;
        for _ in 0..5_000 {
            let u = c.update(dt, 1.0, psi, pitch, v_a);
            psi += dt * params.c1 * v_a * u / pitch.cos();
        }
        assert!((psi - 1.0).abs() < 0.01, "{psi}");
    }

    #[test]
    fn saturates_and_does_not_wind_up() {
        let params = HeadingParams::default();
        let mut c = HeadingController::new(params, 0.0).unwrap();
        // A kite that does not respond (v_a tiny → saturation), large error for 10 s.
        for _ in 0..1000 {
            let u = c.update(0.01, 0.0, 1.0, 0.0, 0.5);
            assert_eq!(u, -1.0);
        }
        // Frozen integral: nothing accumulated while saturated.
        assert_eq!(c.integral, 0.0);
        assert!(
            HeadingController::new(
                HeadingParams {
                    tau: -1.0,
                    ..params
                },
                0.0
            )
            .is_err()
        );
    }

    /// c1 off by a factor of 2 either way (the controller inverting c1_true/2 or 2 c1_true on
    /// the turn-rate model Ψ̇_t cos Θ_t = c1_true v_a u_s): the loop gain becomes g = 2 or 1/2
    /// and the error obeys ë + g k_p ė + g k_i e = 0 (in x = ∫e), stable for every g > 0.
    /// With k_p = 1.5, k_i = 0.3 1/s² the slowest rates are 0.215 1/s (g = 2, real roots
    /// −0.215 and −2.785) and 0.375 1/s (g = 1/2, −0.375 ± 0.097i). The sampled loop (50 Hz)
    /// follows the closed-form solution to within 5e-3 rad, and the error stays under the
    /// envelope ψ0 M e^(−0.95 σ t), σ the slowest rate, M = 1.2 for the real roots and 4.1 for
    /// the complex pair (its amplitude √(1 + (Re/Im)²) = 4.0: the error swings through zero).
    #[test]
    fn tolerates_c1_off_by_a_factor_of_two() {
        let c1_true = 0.15;
        let (dt, v_a, pitch, psi0) = (0.02, 10.0, -0.1, 0.3);
        for (factor, sigma, m) in [(0.5, 0.215, 1.2), (2.0, 0.375, 4.1)] {
            let params = HeadingParams {
                c1: c1_true * factor,
                ..HeadingParams::default()
            };
            let g = 1.0 / factor;
            let (a1, a0) = (g * params.kp, g * params.ki);
            // x = ∫ψ dt: ẍ + a1 ẋ + a0 x = 0, x(0) = 0, ẋ(0) = ψ0; ψ = ẋ.
            let disc = a1 * a1 - 4.0 * a0;
            let exact = |t: f64| -> f64 {
                if disc > 0.0 {
                    let (r1, r2) = ((-a1 + disc.sqrt()) / 2.0, (-a1 - disc.sqrt()) / 2.0);
                    psi0 * (r1 * (r1 * t).exp() - r2 * (r2 * t).exp()) / (r1 - r2)
                } else {
                    let (re, im) = (-a1 / 2.0, (-disc).sqrt() / 2.0);
                    psi0 * (re * t).exp() * ((im * t).cos() + re / im * (im * t).sin())
                }
            };
            let mut c = HeadingController::new(params, 0.0).unwrap();
            let mut psi = psi0;
            for k in 0..2000 {
                let t = k as f64 * dt;
                assert!(
                    (psi - exact(t)).abs() < 5e-3,
                    "factor {factor}, t {t}: {psi} vs {}",
                    exact(t)
                );
                assert!(
                    psi.abs() <= psi0 * m * (-0.95 * sigma * t).exp(),
                    "factor {factor}, t {t}: {psi}"
                );
                let input = HeadingInput {
                    command: 0.0,
                    heading: psi,
                    pitch,
                    apparent_speed: v_a,
                };
                let u = Controller::update(&mut c, dt, &input);
                assert!(u.abs() < 1.0, "linear: no saturation");
                psi += dt * c1_true * v_a * u / pitch.cos();
            }
        }
    }
}
