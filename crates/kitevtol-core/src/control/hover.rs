//! Position hold of the drone (the hover case): PID on the drone position with a feed-forward
//! thrust F_ff (the thrust that holds the drone at rest at the start: its weight, the link's
//! pull and its drag), F_p = m_D (k_p e − k_d v + k_i ∫e dt) + F_ff, e = p_ref − p_D.
//! The integral takes up what the feed-forward misses (changes of the load and the wind).
//! Thrust limits are the plant's (eq. 14-15); the integral is frozen while the command
//! exceeds the limit (anti-windup).

use nalgebra::Vector3;

use crate::error::{Result, check_positive};

/// Gains of the position hold [1/s², 1/s³, 1/s] (per unit drone mass): k_p = 4, k_d = 4
/// (ω = 2 rad/s, ζ = 1), k_i = 1.
pub const HOVER_GAINS: (f64, f64, f64) = (4.0, 1.0, 4.0);

/// The drone position hold.
#[derive(Debug, Clone, PartialEq)]
pub struct DroneHold {
    reference: Vector3<f64>,
    integral: Vector3<f64>,
    drone_mass: f64,
    feedforward: Vector3<f64>,
    max_thrust: f64,
}

impl DroneHold {
    /// Holds `reference` [m]; `drone_mass` [kg], `feedforward` thrust [N] (W), `max_thrust` [N].
    pub fn new(
        reference: Vector3<f64>,
        drone_mass: f64,
        feedforward: Vector3<f64>,
        max_thrust: f64,
    ) -> Result<Self> {
        check_positive("drone_mass", drone_mass, 1e4)?;
        check_positive("max_thrust", max_thrust, 1e7)?;
        Ok(Self {
            reference,
            integral: Vector3::zeros(),
            drone_mass,
            feedforward,
            max_thrust,
        })
    }

    /// Thrust command [N] (W) for the sample of length `dt` [s] from the drone position `p`
    /// [m] and velocity `v` [m/s].
    pub fn update(&mut self, dt: f64, p: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        let (kp, ki, kd) = HOVER_GAINS;
        let e = self.reference - p;
        let mut f = (e * kp - v * kd + self.integral * ki) * self.drone_mass;
        f += self.feedforward;
        if f.norm() <= self.max_thrust {
            self.integral += e * dt;
        }
        f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a free point mass m_D with the feed-forward equal to its weight, the closed loop
    /// is s³ + k_d s² + k_p s + k_i = (s + 1)(s² + 3 s + 1) (poles −1, −0.38, −2.62 1/s):
    /// a 1 m offset dies out, and an unknown extra load of 10 N is taken up by the integral.
    #[test]
    fn holds_a_point_mass_and_integrates_an_unknown_load() {
        let (m, g, dt) = (3.5, 9.81, 0.001);
        let reference = Vector3::new(0.0, 0.0, 30.0);
        let mut hold = DroneHold::new(reference, m, Vector3::new(0.0, 0.0, m * g), 1e3).unwrap();
        let (mut p, mut v) = (Vector3::new(1.0, 0.0, 29.0), Vector3::zeros());
        for _ in 0..30_000 {
            let f = hold.update(dt, &p, &v);
            let a = (f - Vector3::new(0.0, 0.0, m * g + 10.0)) / m;
            v += a * dt;
            p += v * dt;
        }
        // 30 s against the slowest pole −0.38 1/s: e^-11 of the metre-scale offsets left,
        // bounded here by 1 cm.
        assert!((p - reference).norm() < 0.01, "{p}");
        assert!(DroneHold::new(reference, -1.0, Vector3::zeros(), 1.0).is_err());
    }
}
