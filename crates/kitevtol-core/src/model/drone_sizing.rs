//! Drone sizing (paper section II.B, eq. 9-10): the electrical power a multicopter needs to
//! lift the kite and tether with a given thrust-to-weight margin, and the masses that follow.
//! A property of the drone model: [`super::PlantParams`] takes the drone mass and T_max from
//! it; the steady-state analysis re-exports it (`analysis::size_drone`, docs/analysis.md).

use crate::config::{DroneConfig, EnvironmentConfig};
use crate::error::{Error, Result};

/// Seconds per hour, to turn the battery's Wh/kg into J/kg.
const SECONDS_PER_HOUR: f64 = 3600.0;

/// The result of sizing the drone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DroneSizing {
    /// Required electrical power P [W] (eq. 9).
    pub power: f64,
    /// Battery mass m_B = P t_L / γ_E [kg] (eq. 10).
    pub battery_mass: f64,
    /// Motor mass m_M = P λ_M [kg].
    pub motor_mass: f64,
    /// Drone mass m_drone = m_0 + m_B + m_M [kg].
    pub drone_mass: f64,
    /// Largest total thrust T_max = λ (m_drone + m_k + m_t) g [N] (docs/model.md).
    pub max_thrust: f64,
}

/// Eq. 9 as printed, written as P = c (a + b P)^{3/2}: a = m_0 + m_k + m_t [kg],
/// b = t_L/γ_E + λ_M [kg/W], c = (g λ)^{3/2} / (η_e sqrt(2 ρ A_p)).
struct Eq9 {
    a: f64,
    b: f64,
    c: f64,
}

impl Eq9 {
    fn rhs(&self, power: f64) -> f64 {
        self.c * (self.a + self.b * power).powf(1.5)
    }
}

/// Solves eq. 9 for the smallest power P ≥ 0 and derives the masses of eq. 10.
///
/// `payload_mass` is the kite with its KCU, m_k [kg]. The right-hand side of eq. 9 is convex
/// in P and grows like P^{3/2}, so it meets the line P twice or never: the smallest crossing is
/// the design point; when the minimum of (rhs − P) is positive the mass spiral has no fixed
/// point and [`Error::NoSolution`] says so.
pub fn size_drone(
    drone: &DroneConfig,
    payload_mass: f64,
    env: &EnvironmentConfig,
) -> Result<DroneSizing> {
    if !(payload_mass.is_finite() && payload_mass >= 0.0) {
        return Err(Error::config(
            "payload_mass",
            payload_mass,
            "finite and >= 0",
        ));
    }
    let energy_per_kg = drone.energy_density_wh_per_kg * SECONDS_PER_HOUR;
    let motor_kg_per_w = drone.motor_mass_per_kw / 1000.0;
    let eq = Eq9 {
        a: drone.frame_mass + payload_mass + drone.tether_mass,
        b: drone.flight_time / energy_per_kg + motor_kg_per_w,
        c: (env.gravity * drone.thrust_to_weight).powf(1.5)
            / (drone.efficiency * (2.0 * env.air_density * drone.rotor_area).sqrt()),
    };
    // Where d(rhs)/dP = 1: 1.5 c b sqrt(a + b P*) = 1.
    let p_star = ((1.0 / (1.5 * eq.c * eq.b)).powi(2) - eq.a) / eq.b;
    let no_solution = || {
        Error::NoSolution(format!(
            "eq. 9 has no fixed point: the drone mass grows faster with power than the power it buys \
             (lifted mass {:.2} kg; lower the payload or the flight time, or raise the rotor area, \
             efficiency or battery energy density)",
            eq.a
        ))
    };
    if p_star <= 0.0 || eq.rhs(p_star) > p_star {
        return Err(no_solution());
    }
    // Bisection on [0, P*], where rhs − P goes from positive to non-positive.
    let (mut lo, mut hi) = (0.0, p_star);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if eq.rhs(mid) > mid {
            lo = mid
        } else {
            hi = mid
        }
        if hi - lo <= 1e-12 * hi.max(1.0) {
            break;
        }
    }
    let power = hi;
    let battery_mass = power * drone.flight_time / energy_per_kg;
    let motor_mass = power * motor_kg_per_w;
    let drone_mass = drone.frame_mass + battery_mass + motor_mass;
    let max_thrust =
        drone.thrust_to_weight * (drone_mass + payload_mass + drone.tether_mass) * env.gravity;
    Ok(DroneSizing {
        power,
        battery_mass,
        motor_mass,
        drone_mass,
        max_thrust,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::SystemConfig;

    #[test]
    fn default_sizing_solves_eq9_as_printed() {
        let cfg = SystemConfig::default();
        let s = size_drone(&cfg.drone, cfg.kite.total_mass(), &cfg.environment).unwrap();
        // Independent check: the printed eq. 9 evaluated directly at the solution.
        let d = &cfg.drone;
        let lifted =
            s.battery_mass + d.frame_mass + cfg.kite.total_mass() + d.tether_mass + s.motor_mass;
        let rhs = ((lifted * 9.81 * d.thrust_to_weight).powi(3) / (2.0 * 1.225 * d.rotor_area))
            .sqrt()
            / d.efficiency;
        assert!(
            (rhs - s.power).abs() < 1e-6 * s.power,
            "{rhs} vs {}",
            s.power
        );
        // Eq. 9 as printed gives about 5.2 kW, 2.0 kg battery, 1.05 kg motors (docs/analysis.md).
        assert!((s.power - 5200.0).abs() < 100.0, "P = {}", s.power);
        assert!((s.battery_mass - 2.0).abs() < 0.05);
        assert!((s.motor_mass - 1.05).abs() < 0.03);
        assert!((s.drone_mass - (0.5 + s.battery_mass + s.motor_mass)).abs() < 1e-12);
    }

    #[test]
    fn heavy_payload_has_no_solution() {
        let cfg = SystemConfig::default();
        let e = size_drone(&cfg.drone, 200.0, &cfg.environment).unwrap_err();
        assert!(matches!(e, Error::NoSolution(_)), "{e}");
        assert!(size_drone(&cfg.drone, f64::NAN, &cfg.environment).is_err());
    }
}
