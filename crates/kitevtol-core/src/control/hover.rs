//! Position hold of the drone (the hover case): PID on the drone position with gravity
//! compensation of the drone and the feed-forward weight of the load it carries,
//! F_p = m_D (k_p e − k_d v + k_i ∫e dt) + F_ff ẑ, e = p_ref − p_D.
//! The integral takes up what the feed-forward misses (the share of the tether weight, drag).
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
    feedforward: f64,
    max_thrust: f64,
}

impl DroneHold {
    /// Holds `reference` [m]; `drone_mass` [kg], `feedforward` vertical force [N] (drone and
    /// load weight), `max_thrust` [N].
    pub fn new(
        reference: Vector3<f64>,
        drone_mass: f64,
        feedforward: f64,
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
        f.z += self.feedforward;
        if f.norm() <= self.max_thrust {
            self.integral += e * dt;
        }
        f
    }
}
