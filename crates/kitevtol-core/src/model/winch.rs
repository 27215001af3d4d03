//! The winch, the paper's eq. 22-23 at the drum side:
//! θ̇_w = ω_w, ω̇_w = (r_w ‖F_s,1‖ − ν_w ω_w + M_c)/J_w, l_t = r_w θ_w.
//! Positive ω_w reels out. Parameters and their conversion: [`super::params`].
//!
//! The plant's input is the motor torque M_c, as the paper's controllers command it
//! (`control::winch_speed`, and the length and force controllers on top of it). A drive's
//! own fast speed loop (an inverter in speed mode) is offered as the option
//! [`WinchInput::DriveSpeed`], for plant-level tests and for holding the drum while an
//! initial state is solved; the simulator's cases and scenarios do not use it.

use super::params::PlantParams;

/// What drives the winch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WinchInput {
    /// Pseudo-control torque M_c at the drum [N m] (eq. 22), limited to ±r_w F_max.
    Torque(f64),
    /// The drive's inner speed loop, continuous in time (an option of the plant, not one of
    /// the paper's controllers): reel-speed set-point v_ro [m/s] (positive out), limited to
    /// ±v_max, tracked by cancelling the tether and friction torques and commanding
    /// ω̇ = k_ω (v_ro/r_w − ω_w), limited to ±a_max/r_w; the resulting M_c is limited to
    /// ±r_w F_max, so a tether force above F_max makes the drum slip out. Within the limits
    /// this is reel-out at an imposed speed with a first-order lag 1/k_ω.
    DriveSpeed(f64),
}

impl Default for WinchInput {
    fn default() -> Self {
        WinchInput::DriveSpeed(0.0)
    }
}

/// Drum-side winch parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WinchModel {
    /// Drum radius r_w [m].
    pub radius: f64,
    /// Inertia J_w [kg m²].
    pub inertia: f64,
    /// Viscous friction ν_w [N m s].
    pub friction: f64,
    /// Torque limit [N m].
    pub max_torque: f64,
    /// Speed limit [rad/s].
    pub max_omega: f64,
    /// Acceleration limit of the drive's speed loop [rad/s²].
    pub max_alpha: f64,
    /// Bandwidth k_ω of the drive's speed loop [1/s].
    pub speed_gain: f64,
}

impl WinchModel {
    /// The drum-side winch of the plant parameters `p` (eq. 22 and the drive's limits).
    pub fn new(p: &PlantParams) -> Self {
        Self {
            radius: p.drum_radius,
            inertia: p.winch_inertia,
            friction: p.winch_friction,
            max_torque: p.winch_max_torque,
            max_omega: p.winch_max_omega,
            max_alpha: p.winch_max_alpha,
            speed_gain: p.options.winch_speed_gain,
        }
    }

    /// The torque M_c [N m] that `input` applies at drum speed `omega` and tether force
    /// `tension` [N] (after limits).
    #[inline]
    pub fn torque(&self, input: &WinchInput, omega: f64, tension: f64) -> f64 {
        let m = match *input {
            WinchInput::Torque(m) => m,
            WinchInput::DriveSpeed(v) => {
                let target = (v / self.radius).clamp(-self.max_omega, self.max_omega);
                let accel =
                    (self.speed_gain * (target - omega)).clamp(-self.max_alpha, self.max_alpha);
                self.inertia * accel + self.friction * omega - self.radius * tension
            }
        };
        m.clamp(-self.max_torque, self.max_torque)
    }

    /// Drum acceleration ω̇_w [rad/s²] of eq. 22 under the applied torque `m` [N m].
    #[inline]
    pub fn acceleration_with(&self, m: f64, omega: f64, tension: f64) -> f64 {
        (self.radius * tension - self.friction * omega + m) / self.inertia
    }

    /// Drum acceleration ω̇_w [rad/s²] of eq. 22 for `input`.
    #[inline]
    pub fn acceleration(&self, input: &WinchInput, omega: f64, tension: f64) -> f64 {
        self.acceleration_with(self.torque(input, omega, tension), omega, tension)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> WinchModel {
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

    #[test]
    fn torque_mode_is_eq_22_and_is_limited() {
        let w = model();
        let a = w.acceleration(&WinchInput::Torque(-100.0), 2.0, 1000.0);
        let want = (0.1615 * 1000.0 - 0.798 * 2.0 - 100.0) / 7.84176;
        assert!((a - want).abs() < 1e-12);
        assert_eq!(w.torque(&WinchInput::Torque(-1e6), 0.0, 0.0), -646.0);
    }

    #[test]
    fn drive_speed_loop_tracks_and_slips_above_the_force_limit() {
        let w = model();
        // Near the set-point the loop is first order: ω̇ = k (ω_set − ω).
        let omega_set = 1.0 / 0.1615;
        let a = w.acceleration(&WinchInput::DriveSpeed(1.0), omega_set - 0.01, 800.0);
        assert!((a - 20.0 * 0.01).abs() < 1e-9, "{a}");
        // Far from it, the acceleration limit a_max/r applies.
        let a = w.acceleration(&WinchInput::DriveSpeed(8.0), 0.0, 800.0);
        assert!((a - 4.0 / 0.1615).abs() < 1e-9);
        // Above F_max the holding torque saturates and the drum reels out.
        let a = w.acceleration(&WinchInput::DriveSpeed(0.0), 0.0, 5000.0);
        assert!((a - 0.1615 * 1000.0 / 7.84176).abs() < 1e-9, "{a}");
    }
}
