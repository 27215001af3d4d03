//! The four-point kite with its KCU (docs/model.md; Fechner et al. 2015): geometry,
//! particle masses, the nine bridle/kite springs and the aerodynamic forces of the top and
//! side plates.
//!
//! Local point numbers: 0 = KCU, 1 = A (nose), 2 = B (top), 3 = C (right tip, +y_B),
//! 4 = D (left tip). In the state they follow each other (`StateLayout::kcu() + local`).

use crate::aero::Polar;
use crate::config::KiteConfig;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// A spring-damper between two local kite points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spring {
    /// Local indices of its two ends.
    pub ends: (usize, usize),
    /// Rest length l₀ [m].
    pub rest_length: f64,
    /// Stiffness k = EA/l₀ [N/m].
    pub stiffness: f64,
    /// Damping c = damping/l₀ [N s/m].
    pub damping: f64,
}

/// Kite points relative to the KCU in body axes (x_B to the nose, y_B to the right tip C,
/// z_B from the kite towards the KCU) and their masses.
#[derive(Debug, Clone, PartialEq)]
pub struct KiteGeometry {
    /// Positions of A, B, C, D relative to the KCU, in body axes [m] (docs/model.md):
    /// B = −(h_k + h_b) z, A = −h_b z + m_k w x, C/D = −h_b z ± (w/2) y.
    pub body_offsets: [Vector3<f64>; 4],
    /// Masses of A, B, C, D [kg]: m_A = r_n m, m_B = r_t (1 − r_n) m,
    /// m_C = m_D = ½ (1 − r_t)(1 − r_n) m.
    pub masses: [f64; 4],
}

/// The nine springs of docs/model.md (local indices).
///
/// All nine are two-sided (choice): the three bridle elements KCU–A, KCU–C, KCU–D stand for a
/// bridle whose front and rear lines together hold the kite's pitch either way (the model has
/// no rear line, and a tension-only nose line leaves the pitch unconstrained whenever the
/// top-plate force leans forward, which makes the pitch dynamics and the static equilibrium
/// non-smooth); the six others are the inflated tubes and canopy, which carry compression.
/// The published code instead keeps 25 % stiffness in compression and 6× damping in tension.
const SPRING_ENDS: [(usize, usize); 9] = [
    (0, 1), // KCU–A, bridle
    (3, 1), // C–A
    (3, 4), // C–D, leading-edge span
    (2, 3), // B–C
    (4, 0), // D–KCU, bridle
    (3, 0), // C–KCU, bridle
    (2, 4), // B–D
    (4, 1), // D–A
    (1, 2), // A–B
];

impl KiteGeometry {
    /// Geometry and masses from the kite configuration.
    pub fn new(k: &KiteConfig) -> Self {
        let (hk, hb, w) = (k.height, k.bridle_height, k.width);
        let m = k.mass;
        let (rn, rt) = (k.rel_nose_mass, k.rel_top_mass);
        Self {
            body_offsets: [
                Vector3::new(k.nose_offset * w, 0.0, -hb),
                Vector3::new(0.0, 0.0, -(hk + hb)),
                Vector3::new(0.0, 0.5 * w, -hb),
                Vector3::new(0.0, -0.5 * w, -hb),
            ],
            masses: [
                rn * m,
                rt * (1.0 - rn) * m,
                0.5 * (1.0 - rt) * (1.0 - rn) * m,
                0.5 * (1.0 - rt) * (1.0 - rn) * m,
            ],
        }
    }

    /// The nine springs with rest lengths equal to the design distances (no pre-stress),
    /// k = EA/l₀ and c = damping/l₀ (`ea` [N], `damping` [N s]).
    pub fn springs(&self, ea: f64, damping: f64) -> [Spring; 9] {
        let point = |i: usize| {
            if i == 0 {
                Vector3::zeros()
            } else {
                self.body_offsets[i - 1]
            }
        };
        SPRING_ENDS.map(|(a, b)| {
            let l0 = (point(a) - point(b)).norm();
            Spring {
                ends: (a, b),
                rest_length: l0,
                stiffness: ea / l0,
                damping: damping / l0,
            }
        })
    }

    /// Positions of KCU, A, B, C, D in W for a KCU at `kcu` and body axes `axes` (x, y, z).
    pub fn place(&self, kcu: &Vector3<f64>, axes: &[Vector3<f64>; 3]) -> [Vector3<f64>; 5] {
        let mut out = [*kcu; 5];
        for (o, b) in out[1..].iter_mut().zip(&self.body_offsets) {
            *o += axes[0] * b.x + axes[1] * b.y + axes[2] * b.z;
        }
        out
    }
}

/// Kite steering and depower inputs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct KiteControls {
    /// Steering u_s in [−1, 1] (clamped): raises α_C and lowers α_D by u_s times the maximum.
    pub steering: f64,
    /// Depower angle α_dp [rad], subtracted from the top plate's angle of attack.
    pub depower: f64,
}

/// Aerodynamic forces on B, C, D [N] and the signed angles of attack α_B, α_C, α_D [rad]
/// (offsets and steering included) that gave them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateForces {
    /// Forces on B (top), C (right), D (left) in W [N].
    pub forces: [Vector3<f64>; 3],
    /// Angles of attack of top, right and left plates [rad].
    pub alpha: [f64; 3],
}

/// Wraps an angle into (−π, π].
#[inline]
fn wrap(a: f64) -> f64 {
    if a > PI {
        a - 2.0 * PI
    } else if a <= -PI {
        a + 2.0 * PI
    } else {
        a
    }
}

/// Unit vector or zero for a (near) zero vector.
#[inline]
fn unit_or_zero(v: Vector3<f64>) -> Vector3<f64> {
    let n = v.norm();
    if n > 1e-12 { v / n } else { Vector3::zeros() }
}

/// Plate aerodynamics of docs/model.md with **signed** angles of attack (our choice; the
/// published code uses an unsigned acos). With body axes (x, y, z) and the apparent wind
/// v_a = v_w − v at each plate:
/// - top (at B): α_B = atan2(−v_a·z, −v_a·x) + α_0 − α_dp; lift ½ρ‖v_a,xz‖² A C_L n̂(v_a × y),
///   drag ½ K ρ ‖v_a‖ A C_D v_a, with v_a,xz the part in the x-z plane and K = 1 − r;
/// - right (C): α_C = atan2(v_a·y, −v_a·x) + α_0,tip + u_s k_s; lift ½ρ‖v_a,xy‖² r A C_L n̂(v_a × z);
/// - left (D): α_D = atan2(−v_a·y, −v_a·x) + α_0,tip − u_s k_s; lift ½ρ‖v_a,xy‖² r A C_L n̂(z × v_a);
///   side drag ½ K ρ ‖v_a‖ r A C_D v_a.
///
/// `va` holds the apparent winds at B, C, D.
#[allow(clippy::too_many_arguments)]
pub fn plate_forces(
    polar: &Polar,
    rho: f64,
    area: f64,
    side_fraction: f64,
    alpha_zero: [f64; 2],
    max_steering: f64,
    axes: &[Vector3<f64>; 3],
    va: &[Vector3<f64>; 3],
    controls: &KiteControls,
) -> PlateForces {
    let plate = |i: usize| {
        plate_force(
            i,
            polar,
            rho,
            area,
            side_fraction,
            alpha_zero,
            max_steering,
            axes,
            &va[i],
            controls,
        )
    };
    let ((fb, ab), (fc, ac), (fd, ad)) = (plate(0), plate(1), plate(2));
    PlateForces {
        forces: [fb, fc, fd],
        alpha: [ab, ac, ad],
    }
}

/// Force [N] and angle of attack [rad] of one plate of [`plate_forces`]: 0 = top (B),
/// 1 = right (C), 2 = left (D), in the apparent wind `v` at it.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn plate_force(
    plate: usize,
    polar: &Polar,
    rho: f64,
    area: f64,
    side_fraction: f64,
    alpha_zero: [f64; 2],
    max_steering: f64,
    axes: &[Vector3<f64>; 3],
    v: &Vector3<f64>,
    controls: &KiteControls,
) -> (Vector3<f64>, f64) {
    let [x, y, z] = axes;
    let k_drag = 1.0 - side_fraction;
    let q = 0.5 * rho;
    if plate == 0 {
        // Top plate: flow in the x-z plane.
        let (bx, bz) = (v.dot(x), v.dot(z));
        let alpha = wrap((-bz).atan2(-bx) + alpha_zero[0] - controls.depower);
        let vxz2 = bx * bx + bz * bz;
        let lift = unit_or_zero(v.cross(y)) * (q * vxz2 * area * polar.cl(alpha));
        let drag = v * (q * k_drag * v.norm() * area * polar.cd(alpha));
        return (lift + drag, alpha);
    }
    let sign = if plate == 1 { 1.0 } else { -1.0 };
    let steer = controls.steering.clamp(-1.0, 1.0) * max_steering;
    let (vx, vy) = (v.dot(x), v.dot(y));
    let alpha = wrap((sign * vy).atan2(-vx) + alpha_zero[1] + sign * steer);
    let vxy2 = vx * vx + vy * vy;
    let a_side = side_fraction * area;
    let lift_dir = unit_or_zero(v.cross(z)) * sign;
    let lift = lift_dir * (q * vxy2 * a_side * polar.cl(alpha));
    let drag = v * (q * k_drag * v.norm() * a_side * polar.cd(alpha));
    (lift + drag, alpha)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::SystemConfig;

    #[test]
    fn reference_geometry_masses_and_rest_lengths() {
        let kc = SystemConfig::default().kite;
        let g = KiteGeometry::new(&kc);
        // docs/model.md with m = 6.2 kg: 2.914, 1.3144, 0.9858 kg; we use 6.21 kg.
        let m = 6.21 / 6.2;
        for (got, want) in g.masses.iter().zip([2.914, 1.3144, 0.9858, 0.9858]) {
            assert!((got - want * m).abs() < 1e-4, "{got}");
        }
        // Design distances; the reference's rest lengths are these × 0.9998 (its pre-stress).
        let s = g.springs(2.7e5, 473.0);
        let want = [
            5.033, 3.107, 5.769, 3.646, 5.685, 5.685, 3.646, 3.107, 2.510,
        ];
        for (sp, w) in s.iter().zip(want) {
            assert!(
                (sp.rest_length * 0.9998 - w).abs() < 1.5e-3,
                "{sp:?} vs {w}"
            );
        }
    }

    #[test]
    fn symmetric_flow_gives_lift_up_and_no_side_force() {
        let cfg = SystemConfig::default();
        let polar = Polar::new(&cfg.kite.polar).unwrap();
        let axes = [-Vector3::x(), Vector3::y(), -Vector3::z()];
        let va = [Vector3::new(10.0, 0.0, 0.0); 3];
        let z0 = [4f64.to_radians(), 10f64.to_radians()];
        let f = plate_forces(
            &polar,
            1.225,
            10.18,
            0.306,
            z0,
            0.3,
            &axes,
            &va,
            &Default::default(),
        );
        // α_B = α_0 = 4°: lift = ½ ρ v² A C_L(4°) upwards (C_L(4°) = 0.31292).
        assert!((f.alpha[0] - z0[0]).abs() < 1e-12 && (f.alpha[1] - z0[1]).abs() < 1e-12);
        let lift = 0.5 * 1.225 * 100.0 * 10.18 * 0.31292;
        let total = f.forces[0] + f.forces[1] + f.forces[2];
        assert!((total.z - lift).abs() < 0.01 * lift, "{total}");
        assert!(total.y.abs() < 1e-9 && total.x > 0.0);
        // Positive steering pulls towards C (+y).
        let c = KiteControls {
            steering: 0.5,
            depower: 0.0,
        };
        let f = plate_forces(&polar, 1.225, 10.18, 0.306, z0, 0.3, &axes, &va, &c);
        assert!((f.forces[1] + f.forces[2]).y > 10.0);
        // Flow from below raises α_B (signed angle of attack).
        let up = [Vector3::new(10.0, 0.0, 1.0); 3];
        let f = plate_forces(
            &polar,
            1.225,
            10.18,
            0.306,
            z0,
            0.3,
            &axes,
            &up,
            &Default::default(),
        );
        assert!((f.alpha[0] - z0[0] - 0.1f64.atan()).abs() < 1e-12);
    }
}
