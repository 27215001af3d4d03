//! Spring-dampers and tether drag (paper eq. 21; docs/model.md).
//!
//! Our choices against the published code (docs/model.md): the tether is
//! **tension-only** — a rope cannot push, so a slack segment carries no force at all (the
//! published code keeps 10 % stiffness in compression); the tension k ε + c ε̇ is floored at
//! zero so that damping never pushes either. The force is continuous when a segment goes
//! slack (k ε + c ε̇ reaches 0 before ε does when ε̇ < 0) and jumps by at most c ε̇ when it
//! becomes taut again. The stiffness follows the rest length, k = EA/L, c = damping/L.

use nalgebra::Vector3;

/// Tension T [N] and unit vector u from `a` to `b` of a spring-damper between points
/// (`pa`, `va`) and (`pb`, `vb`) with rest length `l0`, stiffness `k` [N/m], damping `c`
/// [N s/m]. The force on `a` is +T u, on `b` it is −T u.
/// Tension-only: T = max(k ε + c ε̇, 0) for ε > 0, else 0. Two-sided: T = k ε + c ε̇.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn spring_tension(
    pa: &Vector3<f64>,
    pb: &Vector3<f64>,
    va: &Vector3<f64>,
    vb: &Vector3<f64>,
    l0: f64,
    k: f64,
    c: f64,
    tension_only: bool,
) -> (f64, Vector3<f64>, f64) {
    let d = pb - pa;
    let len = d.norm();
    if len <= 0.0 {
        return (0.0, Vector3::zeros(), 0.0);
    }
    let u = d / len;
    let strain = len - l0;
    let rate = u.dot(&(vb - va));
    let t = if tension_only {
        if strain > 0.0 {
            (k * strain + c * rate).max(0.0)
        } else {
            0.0
        }
    } else {
        k * strain + c * rate
    };
    (t, u, len)
}

/// Elastic energy [J] of a spring stretched to `len` with rest length `l0` and stiffness `k`
/// (½ k ε², only for ε > 0 when tension-only).
#[inline]
pub fn spring_energy(len: f64, l0: f64, k: f64, tension_only: bool) -> f64 {
    let e = len - l0;
    if tension_only && e <= 0.0 {
        0.0
    } else {
        0.5 * k * e * e
    }
}

/// Cross-flow drag [N] of a tether segment of current length `len`, direction `u`, in the
/// apparent wind `v_app` = v_w(midpoint) − ½(v_a + v_b): ½ ρ c_d d len ‖v⊥‖ v⊥ with
/// v⊥ = v_app − (v_app·u) u (half goes to each end).
#[inline]
pub fn segment_drag(
    rho_cd_d: f64,
    len: f64,
    u: &Vector3<f64>,
    v_app: &Vector3<f64>,
) -> Vector3<f64> {
    let v_perp = v_app - u * u.dot(v_app);
    v_perp * (0.5 * rho_cd_d * len * v_perp.norm())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tension_only_never_pushes_and_two_sided_does() {
        let (a, b) = (Vector3::zeros(), Vector3::new(0.0, 0.0, 9.0));
        let (v0, vin) = (Vector3::zeros(), Vector3::new(0.0, 0.0, -1.0));
        // Compressed by 1 m: no force tension-only, k·ε two-sided.
        assert_eq!(
            spring_tension(&a, &b, &v0, &v0, 10.0, 100.0, 5.0, true).0,
            0.0
        );
        assert_eq!(
            spring_tension(&a, &b, &v0, &v0, 10.0, 100.0, 5.0, false).0,
            -100.0
        );
        // Stretched by 0.01 m but closing fast: damping would push, the floor stops it.
        let (t, u, len) = spring_tension(&a, &b, &v0, &vin, 8.99, 100.0, 5.0, true);
        assert_eq!(t, 0.0);
        assert_eq!((u, len), (Vector3::z(), 9.0));
        let (t, ..) = spring_tension(&a, &b, &v0, &v0, 8.0, 100.0, 5.0, true);
        assert!((t - 100.0).abs() < 1e-12);
        assert_eq!(spring_energy(9.0, 10.0, 100.0, true), 0.0);
        assert!((spring_energy(9.0, 10.0, 100.0, false) - 50.0).abs() < 1e-12);
    }

    #[test]
    fn drag_is_perpendicular_to_the_segment() {
        let u = Vector3::new(0.6, 0.0, 0.8);
        let v = Vector3::new(10.0, 0.0, 0.0);
        let f = segment_drag(1.225 * 0.958 * 0.004, 10.0, &u, &v);
        assert!(f.dot(&u).abs() < 1e-12);
        // v⊥ = v − 6 u = (6.4, 0, −4.8), ‖v⊥‖ = 8: F = ½ ρ c_d d L · 8 · v⊥.
        let want = 0.5 * 1.225 * 0.958 * 0.004 * 10.0 * 8.0 * 6.4;
        assert!((f.x - want).abs() < 1e-12);
    }
}
