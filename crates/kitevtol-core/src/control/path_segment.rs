//! The pieces of a drone path in the x_W z_W plane (paper IV.A.1-2): straight lines and
//! circular arcs, parameterised by arc length s [m] from the segment's start.
//!
//! An arc is the start point turned about the centre by the rotation of eq. 37,
//!
//! ```text
//! R_y(φ) = [[cos φ, 0, sin φ], [0, 1, 0], [−sin φ, 0, cos φ]],
//! ```
//!
//! the right-handed rotation by φ about y_W. Seen with x_W to the right and z_W up, φ > 0
//! turns clockwise (from x_W towards −z_W) and φ < 0 counter-clockwise. `turn` is the signed
//! angle from the start to the end [rad]; the point at arc length s is c + R_y(sgn(turn) s/r)
//! (p_start − c), and the direction of travel is sgn(turn) ŷ_W × (p − c)/r.

use nalgebra::Vector3;

use crate::error::{Error, Result};

/// A line or an arc of a path, both in the x_W z_W plane (y_W = 0 is not required of a line).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Segment {
    /// Straight line from `start` to `end` [m] (W).
    Line {
        /// First point [m].
        start: Vector3<f64>,
        /// Last point [m].
        end: Vector3<f64>,
    },
    /// Arc about `center` [m] (W) from `start`, turned by `turn` [rad] about y_W.
    Arc {
        /// Centre of the circle [m], with y_W equal to the start's.
        center: Vector3<f64>,
        /// Radius r = ‖start − center‖ [m].
        radius: f64,
        /// First point [m].
        start: Vector3<f64>,
        /// Signed turn about y_W [rad], 0 < |turn| < 2π (> 0 clockwise in the x_W z_W picture).
        turn: f64,
    },
}

/// The right-handed rotation of `v` by `angle` [rad] about y_W (eq. 37).
pub fn rotate_y(v: &Vector3<f64>, angle: f64) -> Vector3<f64> {
    let (s, c) = angle.sin_cos();
    Vector3::new(c * v.x + s * v.z, v.y, -s * v.x + c * v.z)
}

impl Segment {
    /// The line from `start` to `end` [m]; they must be finite and distinct.
    pub fn line(start: Vector3<f64>, end: Vector3<f64>) -> Result<Self> {
        let length = (end - start).norm();
        if !(length.is_finite() && length > 0.0) {
            return Err(Error::config(
                "segment.line",
                format!("{start:?} -> {end:?}"),
                "two distinct finite points",
            ));
        }
        Ok(Segment::Line { start, end })
    }

    /// The arc about `center` from `start`, turning by `turn` [rad] about y_W (sign: module
    /// doc). `start` must lie in the plane y_W = center.y at a finite, positive distance.
    pub fn arc(center: Vector3<f64>, start: Vector3<f64>, turn: f64) -> Result<Self> {
        let radius = (start - center).norm();
        if !(radius.is_finite() && radius > 0.0 && start.y == center.y) {
            return Err(Error::config(
                "segment.arc.start",
                format!("{start:?} about {center:?}"),
                "a finite point at a positive distance from the centre, in its x_W z_W plane",
            ));
        }
        if !(turn.is_finite() && turn != 0.0 && turn.abs() < std::f64::consts::TAU) {
            return Err(Error::config("segment.arc.turn", turn, "0 < |turn| < 2π"));
        }
        Ok(Segment::Arc {
            center,
            radius,
            start,
            turn,
        })
    }

    /// First point [m].
    pub fn start(&self) -> Vector3<f64> {
        match *self {
            Segment::Line { start, .. } | Segment::Arc { start, .. } => start,
        }
    }

    /// Last point [m].
    pub fn end(&self) -> Vector3<f64> {
        match *self {
            Segment::Line { end, .. } => end,
            Segment::Arc {
                center,
                start,
                turn,
                ..
            } => center + rotate_y(&(start - center), turn),
        }
    }

    /// Length [m] (r |turn| for an arc).
    pub fn length(&self) -> f64 {
        match *self {
            Segment::Line { start, end } => (end - start).norm(),
            Segment::Arc { radius, turn, .. } => radius * turn.abs(),
        }
    }

    /// The point at arc length `s` [m] from the start (not clamped: beyond [0, length] it
    /// continues the line or the circle).
    pub fn point_at(&self, s: f64) -> Vector3<f64> {
        match *self {
            Segment::Line { start, end } => start + (end - start) * (s / self.length()),
            Segment::Arc {
                center,
                radius,
                start,
                turn,
            } => center + rotate_y(&(start - center), turn.signum() * s / radius),
        }
    }

    /// Unit direction of travel at arc length `s` [m].
    pub fn direction_at(&self, s: f64) -> Vector3<f64> {
        match *self {
            Segment::Line { start, end } => (end - start) / self.length(),
            Segment::Arc {
                center,
                radius,
                turn,
                ..
            } => Vector3::y().cross(&(self.point_at(s) - center)) * (turn.signum() / radius),
        }
    }

    /// Arc length [m] of the point of the segment's line or circle closest to `p` [m]:
    /// for a line the signed projection (p − start)ᵀ ŝ (eq. 33, negative behind the start);
    /// for an arc the angle of p − c projected onto the x_W z_W plane (eq. 35-36), measured
    /// from the start in the direction of travel, times r, in
    /// [−(2π − |turn|) r/2, (|turn| + (2π − |turn|)/2) r): a point off the arc counts as
    /// before its start or past its end, whichever end is nearer in angle. `None` for a
    /// point on the circle's axis (any angle is as close).
    pub fn progress(&self, p: &Vector3<f64>) -> Option<f64> {
        match *self {
            Segment::Line { start, end } => Some((p - start).dot(&(end - start)) / self.length()),
            Segment::Arc {
                center,
                radius,
                start,
                turn,
            } => {
                let mut u = p - center;
                u.y = 0.0;
                if u.norm() <= 1e-12 * radius {
                    return None;
                }
                let a = start - center;
                let about_y = Vector3::y().dot(&a.cross(&u)).atan2(a.dot(&u));
                let tau = std::f64::consts::TAU;
                let travelled = (about_y * turn.signum()).rem_euclid(tau);
                let gap = tau - turn.abs();
                let angle = if travelled > turn.abs() + 0.5 * gap {
                    travelled - tau
                } else {
                    travelled
                };
                Some(angle * radius)
            }
        }
    }

    /// Shortest distance [m] from `p` to the segment (its end points included).
    pub fn distance(&self, p: &Vector3<f64>) -> f64 {
        let ends = (p - self.start()).norm().min((p - self.end()).norm());
        match self.progress(p) {
            Some(s) if (0.0..=self.length()).contains(&s) => (p - self.point_at(s)).norm(),
            _ => ends,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    /// The rotation of eq. 37 with a positive angle turns x_W towards −z_W (clockwise with
    /// z_W up), and an arc's end is its start turned by `turn`.
    #[test]
    fn rotation_sign_and_arc_ends() {
        let r = rotate_y(&Vector3::x(), FRAC_PI_2);
        assert!((r - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-15);
        // Quarter circle of radius 2 about the origin from (−2, 0, 0), clockwise: to (0, 0, 2),
        // heading first up (+z) and last downwind (+x).
        let a = Segment::arc(Vector3::zeros(), Vector3::new(-2.0, 0.0, 0.0), FRAC_PI_2).unwrap();
        assert!((a.end() - Vector3::new(0.0, 0.0, 2.0)).norm() < 1e-15);
        assert!((a.direction_at(0.0) - Vector3::z()).norm() < 1e-15);
        assert!((a.direction_at(a.length()) - Vector3::x()).norm() < 1e-15);
        assert!((a.length() - PI).abs() < 1e-15);
    }

    /// Progress on an arc: the projection's angle (eq. 35-36) in the direction of travel; a
    /// point off the arc goes to the nearer end; the distance of an off-arc point is to the
    /// nearer end point; the centre has no projection.
    #[test]
    fn progress_and_distance_on_an_arc() {
        let a = Segment::arc(Vector3::zeros(), Vector3::new(-2.0, 0.0, 0.0), FRAC_PI_2).unwrap();
        // 45° along, 1 m outside the circle and 3 m off the plane.
        let p = Vector3::new(-3.0, 3.0, 3.0) * std::f64::consts::FRAC_1_SQRT_2;
        let p = Vector3::new(p.x, 3.0, p.z);
        assert!((a.progress(&p).unwrap() - 2.0 * PI / 4.0).abs() < 1e-14);
        assert!((a.distance(&p) - 10f64.sqrt()).abs() < 1e-14);
        // Just behind the start (below (−2, 0, 0)) is before it, negative.
        let s = a.progress(&Vector3::new(-2.0, 0.0, -0.2)).unwrap();
        assert!(s < 0.0 && s > -0.2, "{s}");
        // Opposite the arc's middle (at 315°) it is 135° past the end and 135° before the
        // start; slightly clockwise of it counts as past the end.
        let s = a.progress(&Vector3::new(1.0, 0.0, -0.9)).unwrap();
        assert!(s > a.length(), "{s}");
        assert!(a.progress(&Vector3::new(0.0, 5.0, 0.0)).is_none());
        assert!((a.distance(&Vector3::new(2.0, 0.0, 0.0)) - 8f64.sqrt()).abs() < 1e-14);
    }

    #[test]
    fn degenerate_segments_are_refused() {
        let o = Vector3::zeros();
        assert!(Segment::line(o, o).is_err());
        assert!(Segment::line(o, Vector3::new(f64::NAN, 0.0, 0.0)).is_err());
        assert!(Segment::arc(o, o, 1.0).is_err());
        assert!(Segment::arc(o, Vector3::x(), 0.0).is_err());
        assert!(Segment::arc(o, Vector3::x(), 7.0).is_err());
        assert!(Segment::arc(o, Vector3::new(1.0, 1.0, 0.0), 1.0).is_err());
    }
}
