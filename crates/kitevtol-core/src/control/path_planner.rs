//! The launch path of the drone (paper eq. 25-30, docs/control.md), in the x_W z_W plane
//! (x_W downwind, z_W up, y_W = 0), from the initial vertical height h_i, the path angle γ_l
//! and the release altitude h_r:
//!
//! * w1 = (0, 0, 0), w2 = (0, 0, h_i): vertical climb above the ground station;
//! * circle 1, r1 = h_i tan(π/4 − γ_l/2), c1 = (r1, 0, h_i) (eq. 25): a quarter turn from
//!   vertical to horizontal (downwind), ending at its top w3 = c1 + (0, 0, r1) (eq. 26);
//! * circle 2 (eq. 27-28): w4 = w3 + d (1 + cos γ_l, 0, sin γ_l) with
//!   d = w3,z/tan γ_l − w3,x, r2 = (w4,x − w3,x)/sin γ_l, c2 = c1 + (0, 0, r1 + r2): a turn up
//!   by γ_l onto the ray z = x tan γ_l from the ground station;
//! * the line w4 → w5 on that ray, w5 = (h_r/tan γ_l, 0, h_r) (eq. 30): the kite is released
//!   at w5;
//! * circle 3 (eq. 29), R = h_r/sin γ_l = ‖w5‖, r3 = R tan(π/4 − γ_l/2), c3 = (r3, 0, R): a
//!   turn of 270° − γ_l over the top, back to w6 = (0, 0, R) heading down;
//! * the line w6 → w1: the descent to the ground station.
//!
//! The formulas check out geometrically (tests): d is the distance from w3 to the point
//! P = (w3,z/tan γ_l, 0, w3,z) where the horizontal through w3 meets the ray, so w4 = P +
//! d (cos γ_l, 0, sin γ_l) is the second tangent point of the circle inscribed in that corner
//! (equal tangent lengths), and r2 = d/tan(γ_l/2) = d (1 + cos γ_l)/sin γ_l is its radius.
//! Circle 3 is inscribed in the angle between the vertical and the ray with both tangent
//! points at the distance R from the ground station, w5 on the ray and w6 on the vertical.
//! Circle 1's radius is the paper's choice (any radius is tangent to the vertical at w2 and to
//! the horizontal at w3): it is the circle inscribed in the same angle with tangent points at
//! the distance h_i, so it also touches the ray. The turns are in the direction of the
//! rotation of eq. 37 noted in [`super::path_segment`]: circle 1 clockwise in the x_W z_W
//! picture (z_W up), circles 2 and 3 counter-clockwise.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

use nalgebra::Vector3;

use super::path_segment::Segment;
use crate::error::{Error, Result, check_positive};

/// The planned launch path: waypoints, circles and the six segments in flying order.
#[derive(Debug, Clone, PartialEq)]
pub struct LaunchPath {
    waypoints: [Vector3<f64>; 6],
    centers: [Vector3<f64>; 3],
    radii: [f64; 3],
    segments: [Segment; 6],
}

impl LaunchPath {
    /// Index of the line w4 → w5, at whose end the kite is released.
    pub const RELEASE_SEGMENT: usize = 3;

    /// The path for the initial vertical height `initial_height` h_i [m] (> 0, ≤ 10 km), the
    /// path angle `path_angle` γ_l [rad] (in (0, π/2), open) and the release altitude
    /// `release_altitude` h_r [m] (above w4, so that the line w4 → w5 exists; ≤ 10 km).
    pub fn new(initial_height: f64, path_angle: f64, release_altitude: f64) -> Result<Self> {
        check_positive("launch_path.initial_height", initial_height, 1e4)?;
        if !(path_angle.is_finite() && path_angle > 0.0 && path_angle < FRAC_PI_2) {
            return Err(Error::config(
                "launch_path.path_angle",
                path_angle,
                "in (0, π/2) rad, open (0° to 90°)",
            ));
        }
        let (h_i, g) = (initial_height, path_angle);
        let half = (FRAC_PI_4 - 0.5 * g).tan();
        let r1 = h_i * half;
        let c1 = Vector3::new(r1, 0.0, h_i);
        let w3 = c1 + Vector3::new(0.0, 0.0, r1);
        let d = w3.z / g.tan() - w3.x;
        let w4 = w3 + Vector3::new(1.0 + g.cos(), 0.0, g.sin()) * d;
        let r2 = (w4.x - w3.x) / g.sin();
        let c2 = c1 + Vector3::new(0.0, 0.0, r1 + r2);
        if !(release_altitude.is_finite() && release_altitude > w4.z && release_altitude <= 1e4) {
            return Err(Error::config(
                "launch_path.release_altitude",
                release_altitude,
                format!(
                    "in ({:.6}, 10000] m (above w4, the end of the turn onto the path angle)",
                    w4.z
                ),
            ));
        }
        let big_r = release_altitude / g.sin();
        let r3 = big_r * half;
        let c3 = Vector3::new(r3, 0.0, big_r);
        let w1 = Vector3::zeros();
        let w2 = Vector3::new(0.0, 0.0, h_i);
        let w5 = Vector3::new(release_altitude / g.tan(), 0.0, release_altitude);
        let w6 = Vector3::new(0.0, 0.0, big_r);
        let segments = [
            Segment::line(w1, w2)?,
            Segment::arc(c1, w2, FRAC_PI_2)?,
            Segment::arc(c2, w3, -g)?,
            Segment::line(w4, w5)?,
            Segment::arc(c3, w5, -(3.0 * FRAC_PI_2 - g))?,
            Segment::line(w6, w1)?,
        ];
        Ok(Self {
            waypoints: [w1, w2, w3, w4, w5, w6],
            centers: [c1, c2, c3],
            radii: [r1, r2, r3],
            segments,
        })
    }

    /// Waypoints w1 … w6 [m] (W).
    pub fn waypoints(&self) -> &[Vector3<f64>; 6] {
        &self.waypoints
    }

    /// Circle centres c1, c2, c3 [m] (W).
    pub fn centers(&self) -> &[Vector3<f64>; 3] {
        &self.centers
    }

    /// Radii r1, r2, r3 [m].
    pub fn radii(&self) -> [f64; 3] {
        self.radii
    }

    /// The six segments in flying order: line w1→w2, arc c1 (w2→w3), arc c2 (w3→w4), line
    /// w4→w5, arc c3 (w5→w6), line w6→w1.
    pub fn segments(&self) -> &[Segment; 6] {
        &self.segments
    }

    /// Total length [m].
    pub fn length(&self) -> f64 {
        self.segments.iter().map(Segment::length).sum()
    }

    /// The point at arc length `s` [m] from w1, clamped to [0, length].
    pub fn point_at(&self, s: f64) -> Vector3<f64> {
        let mut rest = s.max(0.0);
        for seg in &self.segments {
            if rest <= seg.length() {
                return seg.point_at(rest);
            }
            rest -= seg.length();
        }
        self.waypoints[0]
    }

    /// `n` ≥ 2 points [m] equally spaced in arc length from w1 round to w1 (for plots).
    pub fn sample(&self, n: usize) -> Result<Vec<Vector3<f64>>> {
        if n < 2 {
            return Err(Error::config("n", n, "an integer >= 2"));
        }
        let step = self.length() / (n - 1) as f64;
        Ok((0..n).map(|k| self.point_at(k as f64 * step)).collect())
    }

    /// Shortest distance [m] from `p` to the path.
    pub fn distance(&self, p: &Vector3<f64>) -> f64 {
        self.segments
            .iter()
            .map(|s| s.distance(p))
            .fold(f64::INFINITY, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;

    /// Distance of `p` from the infinite line through `a` and `b` in the x_W z_W plane.
    fn line_distance(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
        let u = (b - a).normalize();
        let r = p - a;
        (r - u * r.dot(&u)).norm()
    }

    /// Every joint is continuous in position and heading (the turns join their lines
    /// tangentially), each circle is tangent to the lines it joins (distance from its centre
    /// = its radius, the radius at the tangent point perpendicular to the line), and each
    /// arc ends where the formulas put the next waypoint, over a grid of h_i, γ_l and h_r.
    #[test]
    fn joints_are_continuous_and_tangent() {
        for h_i in [2.0, 10.0, 40.0] {
            for deg in [5.0, 30.0, 60.0, 72.0, 85.0, 89.0] {
                let g = f64::to_radians(deg);
                // Release 20 m above w4.
                let w4z = LaunchPath::new(h_i, g, 1e4).unwrap().waypoints()[3].z;
                let path = LaunchPath::new(h_i, g, w4z + 20.0).unwrap();
                let segs = path.segments();
                let scale = path.length();
                for k in 0..5 {
                    let (a, b) = (&segs[k], &segs[k + 1]);
                    assert!(
                        (a.end() - b.start()).norm() < 1e-12 * scale,
                        "{h_i} {deg} joint {k}"
                    );
                    let heading = a.direction_at(a.length()) - b.direction_at(0.0);
                    assert!(heading.norm() < 1e-12, "{h_i} {deg} joint {k}: {heading}");
                }
                let w = path.waypoints();
                let c = path.centers();
                let r = path.radii();
                // Circle j against the lines it joins: 1 vertical (x = 0) and horizontal
                // through w3; 2 horizontal and the ray; 3 the ray and the vertical.
                let vertical = (Vector3::zeros(), Vector3::z());
                let horizontal = (w[2], w[2] + Vector3::x());
                let ray = (w[0], w[4]);
                let tangents = [
                    (0, vertical, w[1]),
                    (0, horizontal, w[2]),
                    (1, horizontal, w[2]),
                    (1, ray, w[3]),
                    (2, ray, w[4]),
                    (2, vertical, w[5]),
                ];
                for (j, (a, b), touch) in tangents {
                    let tol = 1e-12 * scale;
                    assert!(
                        (line_distance(&c[j], &a, &b) - r[j]).abs() < tol,
                        "{deg} circle {j}"
                    );
                    assert!(line_distance(&touch, &a, &b) < tol, "{deg} circle {j}");
                    assert!(((touch - c[j]).norm() - r[j]).abs() < tol);
                    assert!((touch - c[j]).dot(&(b - a)).abs() < tol * (b - a).norm());
                }
                // The ray passes through the ground station: w4 and w5 at the path angle.
                assert!((w[3].z.atan2(w[3].x) - g).abs() < 1e-12);
                assert!(w.iter().all(|p| p.y == 0.0));
            }
        }
    }

    /// Fig. 8 (γ_l = 60°, h_r = 100 m; the paper does not give h_i, 10 m here), against
    /// values worked out by hand from the tangency conditions: circle 3 is inscribed in the
    /// 30° angle between the vertical and the 60° ray with both tangent points at
    /// R = 100/sin 60° = 115.470 m, so r3 = R tan 15° = 30.940 m and the path tops out at
    /// R + r3 = 146.410 m; circle 2 touches z = 12.679 m (top of circle 1, r1 = 10 tan 15°)
    /// and the ray, whose tangent length from their intersection (7.321 m) less w3,x is d.
    #[test]
    fn figure_8_geometry() {
        let path = LaunchPath::new(10.0, 60f64.to_radians(), 100.0).unwrap();
        let w = path.waypoints();
        let close = |a: f64, b: f64| (a - b).abs() < 5e-4;
        assert!(close(w[4].x, 57.735) && close(w[4].z, 100.0));
        assert!(close(w[5].z, 115.470) && w[5].x == 0.0);
        let [r1, r2, r3] = path.radii();
        assert!(close(r1, 2.679) && close(r3, 30.940), "{r1} {r3}");
        let c = path.centers();
        assert!(close(c[2].x, 30.940) && close(c[2].z, 115.470));
        // Top of the path: the highest of 20 000 samples is the top of circle 3.
        let top = path
            .sample(20_000)
            .unwrap()
            .iter()
            .map(|p| p.z)
            .fold(0.0, f64::max);
        assert!((top - 146.410).abs() < 1e-3, "{top}");
        // Circle 2: d = 12.679 492/tan 60° − 2.679 492 = 4.641 016 m, w4 = w3 + d (1.5, 0,
        // 0.866 025), r2 = d/tan 30° = 8.038 m.
        let d = 4.641_016;
        assert!(close(w[2].z, 12.679) && close(w[3].x, 2.679_492 + 1.5 * d));
        assert!(close(w[3].z, 12.679_492 + 0.866_025 * d), "{}", w[3].z);
        assert!(close(r2, d * 3f64.sqrt()), "{r2}");
        // Length: 10 + π/2 r1 + π/3 r2 + (R − ‖w4‖) + (210° in rad) r3 + R.
        let w4 = w[3].norm();
        let want = 10.0
            + 0.5 * std::f64::consts::PI * (r1 + 7.0 / 3.0 * r3)
            + std::f64::consts::PI / 3.0 * r2
            + (115.470 - w4)
            + 115.470;
        assert!(
            (path.length() - want).abs() < 2e-3,
            "{} {want}",
            path.length()
        );
        // The samples run from w1 to w1, every one on the path.
        let s = path.sample(1000).unwrap();
        assert_eq!(s[0], w[0]);
        assert!(s[999].norm() < 1e-9);
        assert!(s.iter().all(|p| path.distance(p) < 1e-9));
    }

    #[test]
    fn bad_inputs_name_their_field() {
        let field = |r: Result<LaunchPath>| match r {
            Err(Error::Config { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        let g = 1.0;
        assert_eq!(
            field(LaunchPath::new(0.0, g, 100.0)),
            "launch_path.initial_height"
        );
        assert_eq!(
            field(LaunchPath::new(f64::NAN, g, 100.0)),
            "launch_path.initial_height"
        );
        for bad in [0.0, FRAC_PI_2, -0.1, f64::INFINITY] {
            assert_eq!(
                field(LaunchPath::new(10.0, bad, 100.0)),
                "launch_path.path_angle"
            );
        }
        // h_r must be above w4 (16.70 m for h_i = 10 m at 60°).
        let g = 60f64.to_radians();
        assert_eq!(
            field(LaunchPath::new(10.0, g, 16.6)),
            "launch_path.release_altitude"
        );
        assert!(LaunchPath::new(10.0, g, 16.8).is_ok());
        let path = LaunchPath::new(10.0, g, 100.0).unwrap();
        assert!(matches!(path.sample(1), Err(Error::Config { .. })));
    }
}
