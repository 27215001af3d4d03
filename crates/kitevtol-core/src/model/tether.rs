//! Spring-dampers and tether drag (paper eq. 21; docs/model.md).
//!
//! Our choices against the published code (docs/model.md): the tether is a **rope** — it
//! cannot push, so a slack segment carries no force at all (the published code keeps 10 %
//! stiffness in compression), and damping never pushes either (the tension is floored at
//! zero). A rope's tension rises from zero through a C¹ **toe** of strain width w (choice:
//! `tether.toe_strain`, 0.1 %): over 0 < ε < δ = w L the tension is k ε²/(2δ) + c ε̇ s(ε/δ)
//! with the smoothstep s(r) = r²(3 − 2r), beyond it k (ε − δ/2) + c ε̇. The tension and its
//! slopes ∂T/∂ε, ∂T/∂ε̇ are continuous at both ends of the toe, so the stiff integrator's
//! Jacobian does not jump between k and 0 where a segment goes slack (with the sharp law a
//! slack, hanging tether chatters there), nor by c ε̇/δ where the damping comes in (with a
//! linear ramp ε/δ it did: on a 0.33 m segment closing at 1 m/s, 4·10⁶ N/m against
//! k = 1.8·10⁶ N/m). The toe ends at T = ½ EA w (307 N by default) whatever
//! the segment length; beyond it each segment is δ/2 longer than with the sharp law. w = 0
//! gives the sharp law k ε + c ε̇ for ε > 0. The stiffness follows the rest length,
//! k = EA/L, c = damping/L.

use nalgebra::Vector3;

/// How a spring-damper carries load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpringLaw {
    /// T = k ε + c ε̇ in tension and compression (kite springs, the static solver's first stage).
    TwoSided,
    /// Tension only, with a C¹ toe of width `toe` = δ [m] (0: sharp) — the tether.
    Rope {
        /// Width δ of the toe [m], ≥ 0.
        toe: f64,
    },
}

/// A spring-damper's state between its ends a and b.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringState {
    /// Tension T [N] (negative only for a two-sided spring in compression).
    pub tension: f64,
    /// Unit vector from a to b (zero when the ends coincide).
    pub u: Vector3<f64>,
    /// Length ℓ [m].
    pub len: f64,
    /// ∂T/∂ε [N/m] (the stiffness the Jacobian sees).
    pub dt_dstrain: f64,
    /// ∂T/∂ε̇ [N s/m].
    pub dt_drate: f64,
}

/// The state of a spring-damper between points (`pa`, `va`) and (`pb`, `vb`) with rest length
/// `l0`, stiffness `k` [N/m], damping `c` [N s/m] and load law `law`. The force on `a` is
/// +T u, on `b` it is −T u.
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
    law: SpringLaw,
) -> SpringState {
    let d = pb - pa;
    let len = d.norm();
    let slack = SpringState {
        tension: 0.0,
        u: Vector3::zeros(),
        len,
        dt_dstrain: 0.0,
        dt_drate: 0.0,
    };
    if len <= 0.0 {
        return slack;
    }
    let u = d / len;
    let strain = len - l0;
    let rate = u.dot(&(vb - va));
    let (tension, dt_dstrain, dt_drate) = match law {
        SpringLaw::TwoSided => (k * strain + c * rate, k, c),
        SpringLaw::Rope { .. } if strain <= 0.0 => (0.0, 0.0, 0.0),
        SpringLaw::Rope { toe } if strain < toe => {
            let r = strain / toe;
            let ramp = r * r * (3.0 - 2.0 * r);
            let ramp_slope = 6.0 * r * (1.0 - r) / toe;
            (
                0.5 * k * strain * r + c * rate * ramp,
                k * r + c * rate * ramp_slope,
                c * ramp,
            )
        }
        SpringLaw::Rope { toe } => (k * (strain - 0.5 * toe) + c * rate, k, c),
    };
    if tension < 0.0 && law != SpringLaw::TwoSided {
        return SpringState { u, ..slack };
    }
    SpringState {
        tension,
        u,
        len,
        dt_dstrain,
        dt_drate,
    }
}

/// Elastic energy [J] of a spring stretched to `len` with rest length `l0` and stiffness `k`:
/// ½ k ε² two-sided; for a rope with toe δ, k ε³/(6δ) inside the toe and
/// ½ k (ε² − δ ε + δ²/3) beyond it (the integral of its elastic tension), 0 when slack.
#[inline]
pub fn spring_energy(len: f64, l0: f64, k: f64, law: SpringLaw) -> f64 {
    let e = len - l0;
    match law {
        SpringLaw::TwoSided => 0.5 * k * e * e,
        SpringLaw::Rope { .. } if e <= 0.0 => 0.0,
        SpringLaw::Rope { toe } if e < toe => k * e * e * e / (6.0 * toe),
        SpringLaw::Rope { toe } => 0.5 * k * (e * e - toe * e + toe * toe / 3.0),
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

    const SHARP: SpringLaw = SpringLaw::Rope { toe: 0.0 };

    #[test]
    fn rope_never_pushes_and_two_sided_does() {
        let (a, b) = (Vector3::zeros(), Vector3::new(0.0, 0.0, 9.0));
        let (v0, vin) = (Vector3::zeros(), Vector3::new(0.0, 0.0, -1.0));
        let at =
            |l0: f64, vb: &Vector3<f64>, law| spring_tension(&a, &b, &v0, vb, l0, 100.0, 5.0, law);
        // Compressed by 1 m: no force as a rope, k·ε two-sided.
        assert_eq!(at(10.0, &v0, SHARP).tension, 0.0);
        assert_eq!(at(10.0, &v0, SpringLaw::TwoSided).tension, -100.0);
        // Stretched by 0.01 m but closing fast: damping would push, the floor stops it.
        let s = at(8.99, &vin, SHARP);
        assert_eq!((s.tension, s.dt_dstrain), (0.0, 0.0));
        assert_eq!((s.u, s.len), (Vector3::z(), 9.0));
        assert!((at(8.0, &v0, SHARP).tension - 100.0).abs() < 1e-12);
        assert_eq!(spring_energy(9.0, 10.0, 100.0, SHARP), 0.0);
        assert!((spring_energy(9.0, 10.0, 100.0, SpringLaw::TwoSided) - 50.0).abs() < 1e-12);
    }

    /// The toe's elastic tension is C¹ in the strain, its slopes are the derivatives of its tension
    /// (central differences, relative 1e-7), beyond it the law is k (ε − δ/2) + c ε̇, and the
    /// energy is the integral of the elastic tension.
    #[test]
    fn rope_toe_is_smooth_and_consistent() {
        let (k, c, l0, toe) = (1.2e6, 946.0, 0.5, 5e-4);
        let law = SpringLaw::Rope { toe };
        let a = Vector3::zeros();
        let at = |strain: f64, rate: f64| {
            let (b, vb) = (
                Vector3::new(0.0, 0.0, l0 + strain),
                Vector3::new(0.0, 0.0, rate),
            );
            spring_tension(&a, &b, &a, &vb, l0, k, c, law)
        };
        // Continuous where it goes slack and where the toe ends.
        assert_eq!(at(0.0, 0.01).tension, 0.0);
        assert!(at(1e-12, 0.01).tension < 1e-6);
        // Both slopes are continuous at both ends of the toe, with the damping moving
        // (ε̇ = 0.01 m/s: c ε̇/δ = 1.9e4 N/m, what a linear ramp of the damping would jump by).
        for (lo, hi) in [(-1e-12, 1e-12), (toe * (1.0 - 1e-9), toe * (1.0 + 1e-9))] {
            let (below, above) = (at(lo, 0.01), at(hi, 0.01));
            assert!((below.tension - above.tension).abs() < 1e-3);
            assert!((below.dt_dstrain - above.dt_dstrain).abs() < 1e-5 * k);
            assert!((below.dt_drate - above.dt_drate).abs() < 1e-6 * c);
        }
        // Beyond the toe: the linear law shifted by δ/2.
        let s = at(3e-3, 0.02);
        assert!((s.tension - (k * (3e-3 - 0.5 * toe) + c * 0.02)).abs() < 1e-9);
        for (strain, rate) in [(1e-4, 0.0), (3e-4, 0.05), (2e-3, -0.1)] {
            let s = at(strain, rate);
            let h = 1e-9;
            let ds = (at(strain + h, rate).tension - at(strain - h, rate).tension) / (2.0 * h);
            let dr = (at(strain, rate + 1e-6).tension - at(strain, rate - 1e-6).tension) / 2e-6;
            assert!(
                (s.dt_dstrain - ds).abs() < 1e-7 * k,
                "{strain}: {} vs {ds}",
                s.dt_dstrain
            );
            assert!(
                (s.dt_drate - dr).abs() < 1e-7 * c,
                "{strain}: {} vs {dr}",
                s.dt_drate
            );
            // dE/dε is the elastic tension (the rate-free part).
            let de = (spring_energy(l0 + strain + h, l0, k, law)
                - spring_energy(l0 + strain - h, l0, k, law))
                / (2.0 * h);
            assert!(
                (de - at(strain, 0.0).tension).abs() < 1e-6 * k * toe,
                "{strain}"
            );
        }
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
