//! Supports: the ground z_W = 0 and the mast that holds the kite before a mast launch.
//!
//! Both are penalty contacts written per unit mass (an acceleration times the body's mass),
//! so that a light tether particle and the heavy KCU sink and settle alike.
//! - Ground (choice): below z = 0 a body feels the normal force m max(−k z − c v_z, 0) (it
//!   never sticks) and a smoothed Coulomb friction −μ N v_h/√(‖v_h‖² + v_ε²) on its horizontal
//!   velocity. Touching the ground is an event for the simulator (landing or crash).
//! - Mast (choice): while attached, KCU and the four kite particles are each pulled to their
//!   anchor points by m (−k_m (p − p_anchor) − c_m v). The sum of these forces is the mast's
//!   support; the kite can be released when its vertical part vanishes (lift ≥ weight).

use super::params::GroundOptions;
use nalgebra::Vector3;

/// Ground force [N] on a body of mass `m` at `p` moving with `v` (zero above the ground).
#[inline]
pub fn ground_force(g: &GroundOptions, m: f64, p: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    if p.z >= 0.0 {
        return Vector3::zeros();
    }
    let normal = m * (-g.stiffness * p.z - g.damping * v.z).max(0.0);
    let speed2 = v.x * v.x + v.y * v.y;
    let scale = -g.friction * normal / (speed2 + g.friction_speed * g.friction_speed).sqrt();
    Vector3::new(scale * v.x, scale * v.y, normal)
}

/// The mast: anchor points of KCU, A, B, C, D [m] and its per-mass stiffness and damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mast {
    /// Anchors of KCU, A (nose), B (top), C (right), D (left) in W [m].
    pub anchors: [Vector3<f64>; 5],
    /// Stiffness per unit mass k_m [1/s²].
    pub stiffness: f64,
    /// Damping per unit mass c_m [1/s].
    pub damping: f64,
}

impl Mast {
    /// A mast holding the kite with the given anchors; k_m = 1e4 1/s² and c_m = 200 1/s
    /// (choice: a 16 Hz support, critically damped).
    pub fn new(anchors: [Vector3<f64>; 5]) -> Self {
        Self {
            anchors,
            stiffness: 1e4,
            damping: 200.0,
        }
    }

    /// Support force [N] on kite point `i` (0 = KCU … 4 = D) of mass `m`.
    #[inline]
    pub fn force(&self, i: usize, m: f64, p: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        ((p - self.anchors[i]) * (-self.stiffness) - v * self.damping) * m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ground_pushes_only_below_and_resists_sliding() {
        let g = GroundOptions {
            stiffness: 1000.0,
            damping: 60.0,
            friction: 0.5,
            friction_speed: 0.05,
        };
        let v0 = Vector3::zeros();
        assert_eq!(ground_force(&g, 2.0, &Vector3::new(0.0, 0.0, 0.1), &v0), v0);
        // At rest at the static sink depth g/k the normal force carries the weight.
        let f = ground_force(&g, 2.0, &Vector3::new(0.0, 0.0, -9.81 / 1000.0), &v0);
        assert!((f.z - 2.0 * 9.81).abs() < 1e-12);
        // Sliding fast: friction ≈ μ N against the motion. Leaving fast: no adhesion.
        let f = ground_force(
            &g,
            2.0,
            &Vector3::new(0.0, 0.0, -0.00981),
            &Vector3::new(5.0, 0.0, 0.0),
        );
        assert!((f.x + 0.5 * 2.0 * 9.81).abs() < 1e-3 * 9.81);
        let f = ground_force(
            &g,
            2.0,
            &Vector3::new(0.0, 0.0, -0.001),
            &Vector3::new(0.0, 0.0, 1.0),
        );
        assert_eq!(f.z, 0.0);
        let m = Mast::new([Vector3::zeros(); 5]);
        assert_eq!(
            m.force(2, 1.0, &Vector3::new(0.0, 0.0, 1e-3), &v0),
            Vector3::new(0.0, 0.0, -10.0)
        );
    }
}
