//! The drone (paper eq. 11-15): a point mass m_drone in W with gravity, propulsion, link force
//! (in [`super::link`]), a disturbance and (our choice) a quadratic drag ½ ρ C_D A ‖v_a‖ v_a.
//! Rotational dynamics are neglected as in the paper: the thrust vector F_p = M_WB (0, 0, T)
//! is commanded directly, with total thrust T = ‖F_p‖ limited to [0, T_max].

use nalgebra::Vector3;

/// The propulsion force actually applied for a commanded thrust vector `command` [N]: its
/// direction kept, its magnitude limited to `max_thrust` (eq. 14-15, T ∈ [0, T_max]).
#[inline]
pub fn limited_thrust(command: &Vector3<f64>, max_thrust: f64) -> Vector3<f64> {
    let t = command.norm();
    if t > max_thrust {
        command * (max_thrust / t)
    } else {
        *command
    }
}

/// Electrical power [W] the rotors draw for a total thrust `thrust` [N] in hover, by the
/// momentum theory of eq. 9: P = sqrt(T³ / (2 ρ A_p)) / η_e, with air density `rho`
/// [kg/m³], rotor disc area `rotor_area` A_p [m²] and electrical efficiency `efficiency` η_e.
#[inline]
pub fn electrical_power(thrust: f64, rho: f64, rotor_area: f64, efficiency: f64) -> f64 {
    (thrust.max(0.0).powi(3) / (2.0 * rho * rotor_area)).sqrt() / efficiency
}

/// Aerodynamic drag of the drone [N] in the apparent wind `va` = v_w − v_D.
#[inline]
pub fn drone_drag(rho: f64, drag_area: f64, va: &Vector3<f64>) -> Vector3<f64> {
    va * (0.5 * rho * drag_area * va.norm())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thrust_keeps_direction_and_saturates() {
        let c = Vector3::new(300.0, 0.0, 400.0);
        assert_eq!(limited_thrust(&c, 1000.0), c);
        let t = limited_thrust(&c, 250.0);
        assert!((t.norm() - 250.0).abs() < 1e-12 && (t.normalize() - c.normalize()).norm() < 1e-15);
        // Momentum theory: 100 N on 0.28 m² at sea level needs 100^1.5/sqrt(0.686) = 1207.4 W
        // of induced power, 1509.2 W electrical at η_e = 0.8.
        let p = electrical_power(100.0, 1.225, 0.28, 0.8);
        assert!(
            (p - 1000.0 / (2.0f64 * 1.225 * 0.28).sqrt() / 0.8).abs() < 1e-9,
            "{p}"
        );
        assert!((p - 1509.2).abs() < 0.1, "{p}");
        let d = drone_drag(1.225, 0.1, &Vector3::new(-5.0, 0.0, 0.0));
        assert!((d.x + 0.5 * 1.225 * 0.1 * 25.0).abs() < 1e-12);
    }
}
