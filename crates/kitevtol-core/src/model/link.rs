//! The kite-drone link (paper eq. 16-19), a spring-damper between the kite's top particle K
//! and the drone D:
//! F_t = μ(e) (k (e − l_s) + d t_KDᵀ (v_D − v_K)) t_KD on the kite (towards the drone),
//! e = ‖p_D − p_K‖, t_KD = (p_D − p_K)/e, and the opposite force on the drone.
//!
//! Our reading of the smoothed Heaviside (docs/model.md discusses the extraction): the printed
//! μ(e) = min(max(e/Δ + 1, 0), 1) would ramp over e ∈ [l_s − Δ, l_s] where k (e − l_s) < 0,
//! i.e. the line would push. We use μ = min(max((e − l_s)/Δ, 0), 1), zero when slack and one
//! beyond l_s + Δ, and floor the result at zero so that damping cannot push either. The force
//! is continuous in e and vanishes at e ≤ l_s.

use super::params::LinkOptions;
use nalgebra::Vector3;

/// Link force on the kite [N] (the drone gets the opposite) and its magnitude.
#[inline]
pub fn link_force(
    link: &LinkOptions,
    p_kite: &Vector3<f64>,
    p_drone: &Vector3<f64>,
    v_kite: &Vector3<f64>,
    v_drone: &Vector3<f64>,
) -> (Vector3<f64>, f64) {
    let d = p_drone - p_kite;
    let e = d.norm();
    let stretch = e - link.length;
    if stretch <= 0.0 {
        return (Vector3::zeros(), 0.0);
    }
    let t = d / e;
    let mu = (stretch / link.smoothing).min(1.0);
    let f = (mu * (link.stiffness * stretch + link.damping * t.dot(&(v_drone - v_kite)))).max(0.0);
    (t * f, f)
}

#[cfg(test)]
mod tests {
    use super::*;

    const LINK: LinkOptions = LinkOptions {
        length: 5.0,
        stiffness: 1e4,
        damping: 100.0,
        smoothing: 0.02,
    };

    #[test]
    fn slack_ramp_and_taut() {
        let (k, v0) = (Vector3::zeros(), Vector3::zeros());
        let at = |z: f64, vz: f64| {
            link_force(
                &LINK,
                &k,
                &Vector3::new(0.0, 0.0, z),
                &v0,
                &Vector3::new(0.0, 0.0, vz),
            )
        };
        assert_eq!(at(4.9, 1.0).1, 0.0); // slack
        // Half-way up the ramp: μ = 0.5 on k·0.01 + d·1.
        assert!((at(5.01, 1.0).1 - 0.5 * (100.0 + 100.0)).abs() < 1e-9);
        // Taut: full force along t_KD, towards the drone.
        let (f, m) = at(5.1, 0.0);
        assert!((m - 1000.0).abs() < 1e-9 && (f - Vector3::new(0.0, 0.0, 1000.0)).norm() < 1e-9);
        // Closing fast: damping would push, the floor prevents it.
        assert_eq!(at(5.1, -20.0).1, 0.0);
    }
}
