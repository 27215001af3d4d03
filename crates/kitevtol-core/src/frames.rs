//! Frames and rotations of the paper (docs/model.md, eq. 45-50): the wind frame W (x downwind,
//! z up, origin at the winch), the tangential-plane frame T at the kite, and the kite body
//! frame B built from the particle positions.

use nalgebra::{Matrix3, Vector3};

/// Elevation φ (the paper's β) and azimuth λ [rad] of a point `p` seen from the origin of W:
/// φ = atan2(p_z, ‖(p_x, p_y)‖), λ = atan2(p_y, p_x).
pub fn elevation_azimuth(p: &Vector3<f64>) -> (f64, f64) {
    let horizontal = p.x.hypot(p.y);
    (p.z.atan2(horizontal), p.y.atan2(p.x))
}

/// M_WT of eq. 49: columns are x_T, y_T, z_T expressed in W, for elevation φ and azimuth λ
/// [rad]. z_T points from the kite to the origin, x_T up the sphere (towards the zenith).
pub fn m_wt(elevation: f64, azimuth: f64) -> Matrix3<f64> {
    let (sp, cp) = elevation.sin_cos();
    let (sl, cl) = azimuth.sin_cos();
    Matrix3::new(
        -sp * cl,
        -sl,
        -cp * cl, //
        -sp * sl,
        cl,
        -cp * sl, //
        cp,
        0.0,
        -sp,
    )
}

/// M_WO of eq. 48 for wind direction ξ [rad] (from north): maps north-east-down to W.
pub fn m_wo(direction: f64) -> Matrix3<f64> {
    let (s, c) = direction.sin_cos();
    Matrix3::new(c, s, 0.0, s, -c, 0.0, 0.0, 0.0, -1.0)
}

/// Unit vectors of the kite body frame B in W (eq. 46-47) from the top particle `top` and the
/// side particles `left` (p2) and `right` (p3): p0 = ½(p2 + p3), e_z = n̂(p0 − p1) (towards
/// the KCU), e_y = n̂(p3 − p2), e_x = n̂(e_y × e_z) (along the chord, towards the nose).
/// With the particle names of docs/model.md: top = B, left = D, right = C.
pub fn body_axes(
    top: &Vector3<f64>,
    left: &Vector3<f64>,
    right: &Vector3<f64>,
) -> [Vector3<f64>; 3] {
    let ez = (0.5 * (left + right) - top).normalize();
    let ey = (right - left).normalize();
    let ex = ey.cross(&ez).normalize();
    [ex, ey, ez]
}

/// M_WB: the columns are the body axes in W (so M_BW = M_WBᵀ has them as rows).
pub fn m_wb(axes: &[Vector3<f64>; 3]) -> Matrix3<f64> {
    Matrix3::from_columns(axes)
}

/// Roll Φ_t, pitch Θ_t and tangential heading Ψ_t [rad] of the kite relative to the
/// tangential plane (eq. 50) from M_BT = M_BW · M_WT:
/// Φ_t = atan2(M_BT(2,3), M_BT(3,3)), Θ_t = asin(−M_BT(1,3)), Ψ_t = atan2(M_BT(1,2), M_BT(1,1))
/// (the paper's 1-based indices).
pub fn tangential_euler(m_bw: &Matrix3<f64>, m_wt: &Matrix3<f64>) -> (f64, f64, f64) {
    let m = m_bw * m_wt;
    let roll = m[(1, 2)].atan2(m[(2, 2)]);
    let pitch = (-m[(0, 2)]).clamp(-1.0, 1.0).asin();
    let heading = m[(0, 1)].atan2(m[(0, 0)]);
    (roll, pitch, heading)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOL: f64 = 1e-12; // exact rotations: only rounding

    #[test]
    fn m_wt_is_a_rotation_with_z_towards_the_origin() {
        let (phi, lam) = (0.9, -0.3);
        let m = m_wt(phi, lam);
        assert!((m.transpose() * m - Matrix3::identity()).norm() < TOL);
        assert!((m.determinant() - 1.0).abs() < TOL);
        let p = Vector3::new(phi.cos() * lam.cos(), phi.cos() * lam.sin(), phi.sin()) * 50.0;
        let (e, a) = elevation_azimuth(&p);
        assert!((e - phi).abs() < TOL && (a - lam).abs() < TOL);
        // z_T = −p/‖p‖; x_T has a positive vertical component.
        assert!((m.column(2) + p.normalize()).norm() < TOL);
        assert!(m[(2, 0)] > 0.0);
        assert!((m_wo(0.4).determinant() - 1.0).abs() < TOL);
    }

    #[test]
    fn kite_aligned_with_t_has_zero_angles_and_pitch_has_the_paper_sign() {
        // Kite at elevation φ, zero azimuth, body axes equal to T: all angles zero.
        let phi: f64 = 1.2;
        let mt = m_wt(phi, 0.0);
        let (r, p, h) = tangential_euler(&mt.transpose(), &mt);
        assert!(r.abs() < TOL && p.abs() < TOL && h.abs() < TOL);
        // Rotate the nose (x_B) towards z_T by 5°: e_x·z_T = sin 5°, so Θ_t = −5°.
        let th = -5f64.to_radians();
        let ex = mt.column(0) * th.cos() - mt.column(2) * th.sin();
        let ez = mt.column(0) * th.sin() + mt.column(2) * th.cos();
        let axes = [ex.into_owned(), mt.column(1).into_owned(), ez.into_owned()];
        let (_, p, _) = tangential_euler(&m_wb(&axes).transpose(), &mt);
        assert!((p - th).abs() < TOL, "{p}");
    }

    #[test]
    fn body_axes_of_the_reference_geometry() {
        // docs/model.md: B = (0,0,7.13), C = (0,2.885,4.9), D = (0,−2.885,4.9).
        let b = Vector3::new(0.0, 0.0, 7.13);
        let c = Vector3::new(0.0, 2.885, 4.9);
        let d = Vector3::new(0.0, -2.885, 4.9);
        let [ex, ey, ez] = body_axes(&b, &d, &c);
        assert!((ex - Vector3::new(-1.0, 0.0, 0.0)).norm() < TOL);
        assert!((ey - Vector3::new(0.0, 1.0, 0.0)).norm() < TOL);
        assert!((ez - Vector3::new(0.0, 0.0, -1.0)).norm() < TOL);
    }
}
