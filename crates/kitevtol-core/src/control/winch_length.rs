//! Tether-length control of the winch during the assisted launch (paper eq. 61-63,
//! docs/control.md): an LQR with integral (servo) action on the drum model
//!
//! ```text
//! d/dt (θ_w, ω_w, ∫e_θ) = A x + B M_c,  A = [[0, 1, 0], [0, −ν_w/J_w, 0], [−1, 0, 0]],
//! B = (0, 1/J_w, 0),  e_θ = θ_w,c − θ_w          (eq. 61)
//! ```
//!
//! with the gains K = (k_θ, k_ω, −k_i) from the Riccati solve of [`super::lqr`] (no numbers
//! hard-coded). The law is eq. 62 written on the errors to the set-point,
//!
//! ```text
//! M_c = −k_θ (θ_w − θ̄_c) − k_ω (ω_w − ω̄_c) + k_i ∫(θ̄_c − θ_w) dt + ν_w ω̄_c + J_w ᾱ_c − r_w F_t,
//! ```
//!
//! which for a constant set-point is eq. 62 up to the integral's
//! starting value. The set-point's rate ω̄_c, with its friction ν_w ω̄_c, and its acceleration
//! ᾱ_c are fed forward so that a ramp (the reel-out of the launch) is tracked without steady
//! error, and the measured tether torque r_w F_t is fed forward (recommended,
//! `tension_feedforward`; without it the integral has to carry the whole tether torque,
//! about 130 N m at 800 N).
//!
//! The set-point (θ̄_c, ω̄_c, ᾱ_c) is the caller's θ_w,c (eq. 63, [`LengthSetPoint`]) shaped
//! so the drum can follow it: it moves at the caller's rate (the difference of its last two
//! set-points) plus an approach to its angle, the braking curve √(2 α_max |gap|) and, near
//! it, |gap|/0.25 s, with its rate limited to the launch reel-out speed (the paper's
//! "reeling-out speed additionally constrained by the launching velocity") and to the drum's
//! speed for reel-in, and its acceleration to the drum's α_max. It starts at the measured drum
//! angle and speed. The torque is limited to ±r_w F_max and the integral frozen while the limit
//! cuts a command that the error would push further (anti-windup).
//!
//! Default weights (Bryson's rule, Q = diag((r_w/δl)², (r_w/δv)², (r_w/δi)²), R = 1/M²):
//! δl = 0.2 m length error, δv = 1 m/s speed error, δi = 0.2 m s integral, M = half the
//! torque limit. For the default drum the closed-loop poles are −5.21 ± 2.34i and −1.02 1/s:
//! well below a 50 Hz control rate (|λ| Δt ≤ 0.11) and faster than the drone's path loop
//! (3 s), and a 0.2 m step asks for about 420 N m, inside the 646 N m limit.

use nalgebra::{DMatrix, Vector3};
use serde::{Deserialize, Serialize};

use super::Controller;
use super::lqr::lqr;
use crate::error::{Result, check_positive, check_range};
use crate::model::winch::WinchModel;

/// Weights and limits of the length controller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WinchLengthParams {
    /// Tolerated tether-length error δl [m] (Q weight of θ_w, default 0.2).
    pub length_error: f64,
    /// Tolerated reel-speed error δv [m/s] (Q weight of ω_w, default 1).
    pub speed_error: f64,
    /// Tolerated integral of the length error δi [m s] (Q weight of ∫e_θ, default 0.2).
    pub integral_error: f64,
    /// Torque scale M [N m] of the R weight, as a fraction of the drum's torque limit
    /// (default 0.5).
    pub torque_fraction: f64,
    /// Largest reel-out speed of the set-point [m/s] (default 1, the launch velocity v_d).
    pub max_reel_out_speed: f64,
    /// Feed the measured tether torque r_w F_t forward (default true).
    pub tension_feedforward: bool,
}

impl Default for WinchLengthParams {
    fn default() -> Self {
        Self {
            length_error: 0.2,
            speed_error: 1.0,
            integral_error: 0.2,
            torque_fraction: 0.5,
            max_reel_out_speed: 1.0,
            tension_feedforward: true,
        }
    }
}

impl WinchLengthParams {
    /// Checks every field; errors name it as `winch_length.<name>`.
    pub fn validate(&self) -> Result<()> {
        check_positive("winch_length.length_error", self.length_error, 1e3)?;
        check_positive("winch_length.speed_error", self.speed_error, 1e3)?;
        check_positive("winch_length.integral_error", self.integral_error, 1e4)?;
        check_positive("winch_length.torque_fraction", self.torque_fraction, 1.0)?;
        check_positive(
            "winch_length.max_reel_out_speed",
            self.max_reel_out_speed,
            100.0,
        )
    }
}

/// The geometry of eq. 63: the tether ends where the kite stack below the drone ends.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LengthSetPoint {
    /// Length of the kite-drone link l_KD [m].
    pub link_length: f64,
    /// Height of the kite h_K [m].
    pub kite_height: f64,
    /// Bridle length h_B [m].
    pub bridle_length: f64,
    /// Slack Δ_s [m] added so the tether stays slightly slack.
    pub slack: f64,
}

impl LengthSetPoint {
    /// Checks every field; errors name it as `length_set_point.<name>`.
    pub fn validate(&self) -> Result<()> {
        check_range("length_set_point.link_length", self.link_length, 0.0, 1e3)?;
        check_range("length_set_point.kite_height", self.kite_height, 0.0, 100.0)?;
        check_range(
            "length_set_point.bridle_length",
            self.bridle_length,
            0.0,
            100.0,
        )?;
        check_range("length_set_point.slack", self.slack, -100.0, 100.0)
    }

    /// θ_w,c = (‖p_D‖ − l_KD − h_K − h_B + Δ_s)/r_w [rad] (eq. 63) for the drone at
    /// `drone_position` [m] (W, from the winch) and drum radius `drum_radius` [m].
    pub fn theta(&self, drone_position: &Vector3<f64>, drum_radius: f64) -> f64 {
        (drone_position.norm() - self.link_length - self.kite_height - self.bridle_length
            + self.slack)
            / drum_radius
    }
}

/// What the length controller reads at a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WinchLengthInput {
    /// Drum-angle set-point θ_w,c [rad] (eq. 63).
    pub set_point: f64,
    /// Measured drum angle θ_w [rad] (l_t = r_w θ_w).
    pub theta: f64,
    /// Measured drum speed ω_w [rad/s].
    pub omega: f64,
    /// Measured tether force at the drum [N].
    pub tension: f64,
}

/// The length controller: LQR gains, error integral and the rate-limited set-point.
#[derive(Debug, Clone, PartialEq)]
pub struct WinchLengthController {
    params: WinchLengthParams,
    drum: WinchModel,
    /// k_θ [N m/rad], k_ω [N m s/rad], k_i [N m/(rad s)].
    gains: [f64; 3],
    integral: f64,
    reference: Option<Reference>,
}

/// The shaped set-point: angle θ̄ [rad], rate ω̄ [rad/s], and the caller's last θ_w,c [rad].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Reference {
    theta: f64,
    omega: f64,
    last_input: f64,
}

/// Time constant [s] with which the shaped set-point closes a small gap to the caller's
/// (linear zone of the braking curve; 12 samples at 50 Hz, so it does not chatter).
const GAP_TIME: f64 = 0.25;

impl WinchLengthController {
    /// A controller for `drum` with gains from the LQR of eq. 61 under the weights of `params`.
    pub fn new(params: WinchLengthParams, drum: WinchModel) -> Result<Self> {
        params.validate()?;
        check_positive("winch.inertia", drum.inertia, 1e6)?;
        check_range("winch.friction", drum.friction, 0.0, 1e6)?;
        check_positive("winch.radius", drum.radius, 100.0)?;
        check_positive("winch.max_torque", drum.max_torque, 1e8)?;
        check_positive("winch.max_omega", drum.max_omega, 1e5)?;
        let (a, b) = model(&drum);
        let r = drum.radius;
        let q = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
            (r / params.length_error).powi(2),
            (r / params.speed_error).powi(2),
            (r / params.integral_error).powi(2),
        ]));
        let r_w = DMatrix::from_element(1, 1, (params.torque_fraction * drum.max_torque).powi(-2));
        let k = lqr(&a, &b, &q, &r_w)?;
        Ok(Self {
            params,
            drum,
            gains: [k[0], k[1], -k[2]],
            integral: 0.0,
            reference: None,
        })
    }

    /// The gains (k_θ [N m/rad], k_ω [N m s/rad], k_i [N m/(rad s)]) of eq. 62.
    pub fn gains(&self) -> [f64; 3] {
        self.gains
    }
}

/// A and B of eq. 61 for `drum`.
pub fn model(drum: &WinchModel) -> (DMatrix<f64>, DMatrix<f64>) {
    let a = DMatrix::from_row_slice(
        3,
        3,
        &[
            0.0,
            1.0,
            0.0,
            0.0,
            -drum.friction / drum.inertia,
            0.0,
            -1.0,
            0.0,
            0.0,
        ],
    );
    let b = DMatrix::from_column_slice(3, 1, &[0.0, 1.0 / drum.inertia, 0.0]);
    (a, b)
}

impl Controller for WinchLengthController {
    type Input = WinchLengthInput;
    /// The motor torque M_c [N m] to hold over the sample.
    type Output = f64;

    fn update(&mut self, dt: f64, input: &WinchLengthInput) -> f64 {
        let d = &self.drum;
        let r = self.reference.unwrap_or(Reference {
            theta: input.theta,
            omega: input.omega,
            last_input: input.set_point,
        });
        let [k_theta, k_omega, k_i] = self.gains;
        let error = r.theta - input.theta;
        // Shape the next set-point: the caller's rate plus the approach to its angle (the
        // braking curve √(2 α_max |gap|), linear with GAP_TIME near it), within the reel-out
        // and drum speed limits and the drum's acceleration limit.
        let out = (self.params.max_reel_out_speed / d.radius).min(d.max_omega);
        let gap = input.set_point - r.theta;
        let input_rate = (input.set_point - r.last_input) / dt;
        let approach = (2.0 * d.max_alpha * gap.abs())
            .sqrt()
            .min(gap.abs() / GAP_TIME);
        let wanted = (input_rate + approach.copysign(gap)).clamp(-d.max_omega, out);
        let omega = wanted.clamp(r.omega - d.max_alpha * dt, r.omega + d.max_alpha * dt);
        let alpha = (omega - r.omega) / dt;
        self.reference = Some(Reference {
            theta: r.theta + 0.5 * (r.omega + omega) * dt,
            omega,
            last_input: input.set_point,
        });
        let tether = if self.params.tension_feedforward {
            d.radius * input.tension
        } else {
            0.0
        };
        let feedforward = d.inertia * alpha + d.friction * r.omega - tether;
        let raw =
            k_theta * error - k_omega * (input.omega - r.omega) + k_i * self.integral + feedforward;
        let m = raw.clamp(-d.max_torque, d.max_torque);
        let pushing_out =
            (raw > d.max_torque && error > 0.0) || (raw < -d.max_torque && error < 0.0);
        if !pushing_out {
            self.integral += error * dt;
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::SystemConfig;
    use crate::control::lqr::riccati_residual;
    use crate::model::params::{PlantOptions, PlantParams};

    /// The drum of the default configuration (model/params.rs: r_w = 0.1615 m,
    /// J_w = 7.842 kg m², ν_w = 0.798 N m s, 646 N m).
    fn drum() -> WinchModel {
        let p = PlantParams::new(&SystemConfig::default(), 6, PlantOptions::default()).unwrap();
        WinchModel::new(&p)
    }

    /// Runs the drum ω̇ = (r_w F − ν ω + M_c)/J (eq. 22) under the controller at 50 Hz with
    /// RK4 substeps (error far below the asserted 1e-6 m), set-point length `l_c(t)` [m] and
    /// tension `f(t)` [N] (measured exactly); returns (t, l_c, l_t, M_c) per sample.
    fn run(
        params: WinchLengthParams,
        l0: f64,
        l_c: impl Fn(f64) -> f64,
        f: impl Fn(f64) -> f64,
        t_end: f64,
    ) -> Vec<(f64, f64, f64, f64)> {
        let d = drum();
        let mut c = WinchLengthController::new(params, d).unwrap();
        let (dt, n_sub) = (0.02, 20);
        let (mut theta, mut omega) = (l0 / d.radius, 0.0);
        let mut out = vec![];
        for k in 0..(t_end / dt) as usize {
            let t = k as f64 * dt;
            let input = WinchLengthInput {
                set_point: l_c(t) / d.radius,
                theta,
                omega,
                tension: f(t),
            };
            let m = c.update(dt, &input);
            out.push((t, l_c(t), theta * d.radius, m));
            let h = dt / n_sub as f64;
            let accel = |tt: f64, w: f64| d.acceleration_with(m, w, f(tt));
            for i in 0..n_sub {
                let s = t + i as f64 * h;
                let k1 = (omega, accel(s, omega));
                let k2 = (
                    omega + 0.5 * h * k1.1,
                    accel(s + 0.5 * h, omega + 0.5 * h * k1.1),
                );
                let k3 = (
                    omega + 0.5 * h * k2.1,
                    accel(s + 0.5 * h, omega + 0.5 * h * k2.1),
                );
                let k4 = (omega + h * k3.1, accel(s + h, omega + h * k3.1));
                theta += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
                omega += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            }
        }
        out
    }

    /// The gains solve the Riccati equation of eq. 61 to rounding, and the closed loop has the
    /// poles SciPy's solve_continuous_are gives for the same A, B, Q, R (−5.205 ± 2.342i,
    /// −1.021 1/s, computed once with SciPy 1.16).
    #[test]
    fn gains_come_from_the_riccati_solution() {
        let d = drum();
        let c = WinchLengthController::new(WinchLengthParams::default(), d).unwrap();
        let (a, b) = model(&d);
        let [kt, kw, ki] = c.gains();
        let k = DMatrix::from_row_slice(1, 3, &[kt, kw, -ki]);
        let mut eig: Vec<_> = (&a - &b * &k)
            .complex_eigenvalues()
            .iter()
            .copied()
            .collect();
        eig.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        let want = [(-5.205, -2.342), (-5.205, 2.342), (-1.021, 0.0)];
        for (l, (re, im)) in eig.iter().zip(want) {
            assert!(
                (l.re - re).abs() < 2e-3 && (l.im - im).abs() < 2e-3,
                "{eig:?}"
            );
        }
        let r = d.radius;
        let q = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
            (r / 0.2f64).powi(2),
            (r / 1.0f64).powi(2),
            (r / 0.2f64).powi(2),
        ]));
        let rr = DMatrix::from_element(1, 1, (0.5 * d.max_torque).powi(-2));
        let x = crate::control::lqr::solve_care(&a, &b, &q, &rr).unwrap();
        assert!(riccati_residual(&a, &b, &q, &rr, &x).unwrap() < 1e-12);
        assert!(ki > 0.0 && kt > 0.0 && kw > 0.0);
    }

    /// A reel-out ramp at 0.8 m/s (below the 1 m/s limit) under an 800 N tether that grows by
    /// 20 N/s, from rest: after 15 s (the slow pole, 1.02 1/s, has decayed by e^-15) the
    /// length error is below 1e-6 m at every sample (zero steady error: the ramp's rate and
    /// friction are fed forward and the integral takes up the rest), and the torque never
    /// reaches its limit.
    #[test]
    fn tracks_a_ramp_without_steady_error() {
        let d = drum();
        let ramp = |t: f64| 20.0 + 0.8 * t;
        let tension = |t: f64| 800.0 + 20.0 * t;
        let out = run(WinchLengthParams::default(), 20.0, ramp, tension, 30.0);
        let late = out
            .iter()
            .filter(|r| r.0 > 5.0)
            .map(|r| (r.1 - r.2).abs())
            .fold(0.0, f64::max);
        assert!(late < 1e-6, "{late}");
        let peak = out.iter().map(|r| r.3.abs()).fold(0.0, f64::max);
        assert!(peak < d.max_torque, "{peak}");
    }

    /// Steps of +0.2 m and −0.2 m (reel-out, then reel-in) with the tension feed-forward off
    /// (the integral must carry the 129 N m of an unmeasured 800 N pull): the length settles to
    /// the set-point (error < 1e-6 m after 8 s), with the torque inside ±646 N m at every sample.
    #[test]
    fn settles_after_steps_with_an_unmeasured_tension() {
        let d = drum();
        let params = WinchLengthParams {
            tension_feedforward: false,
            ..Default::default()
        };
        let steps = |t: f64| if t < 10.0 { 50.2 } else { 50.0 };
        // Start at rest at 50.2 m with the integral already holding the pull: warm up 10 s on
        // the first set-point, then step down; and one run stepping up from 50.0.
        for (l0, lc) in [
            (50.0, &(|_t: f64| 50.2) as &dyn Fn(f64) -> f64),
            (50.2, &steps),
        ] {
            let out = run(params, l0, lc, |_| 800.0, 20.0);
            let peak = out.iter().map(|r| r.3.abs()).fold(0.0, f64::max);
            assert!(peak < d.max_torque, "{peak}");
            let late = out
                .iter()
                .filter(|r| r.0 > 18.0)
                .map(|r| (r.1 - r.2).abs())
                .fold(0.0, f64::max);
            assert!(late < 1e-6, "{late}");
        }
    }

    /// A 10 m set-point jump is flown at the reel-out limit: the reel-out speed (length change
    /// per sample) reaches 1 m/s and never exceeds it by more than 1 %, and the length
    /// reaches the set-point to 1e-6 m.
    #[test]
    fn reel_out_speed_is_limited() {
        let out = run(
            WinchLengthParams::default(),
            20.0,
            |_| 30.0,
            |_| 500.0,
            25.0,
        );
        let fastest = out
            .windows(2)
            .map(|w| (w[1].2 - w[0].2) / 0.02)
            .fold(0.0, f64::max);
        assert!(fastest < 1.01 && fastest > 0.99, "{fastest}");
        assert!((out.last().unwrap().2 - 30.0).abs() < 1e-6);
        // Eq. 63: drone 40 m out, link 10 m, kite 2 m, bridle 3 m, slack 0.5 m → 25.5 m.
        let sp = LengthSetPoint {
            link_length: 10.0,
            kite_height: 2.0,
            bridle_length: 3.0,
            slack: 0.5,
        };
        let theta = sp.theta(&Vector3::new(24.0, 0.0, 32.0), 0.1615);
        assert!((theta * 0.1615 - 25.5).abs() < 1e-12);
        let bad = WinchLengthParams {
            length_error: 0.0,
            ..Default::default()
        };
        assert!(WinchLengthController::new(bad, drum()).is_err());
    }
}
