//! Path following by virtual-target pursuit (paper eq. 31-38, docs/control.md): the drone is
//! steered towards a target that runs a look-ahead distance Δ ahead of its projection onto
//! the active segment, with the commanded velocity (eq. 38)
//!
//! ```text
//! v_c = v_d (p_V − p_D)/‖p_V − p_D‖.
//! ```
//!
//! * Line (w−, w+) (eq. 31-34): s* = w+ − w−, the projection s_D = (p_D − w−)ᵀ s*/‖s*‖ and the
//!   target p_V = w− + (s_D + Δ) s*/‖s*‖. The paper writes ‖p_D,⊥‖ for s_D, the same for a
//!   drone ahead of w−; the signed projection keeps the target on the segment for a drone
//!   behind w−.
//! * Arc about c_j (eq. 35-37): p_D − c_j projected onto the x_W z_W plane and scaled to the
//!   radius r_j, then turned about y_W by the angle Δ/r_j in the direction of travel (Δ is an
//!   arc length on both kinds of segment, so one look-ahead serves the whole path).
//! * The target never passes the segment's end (nor falls behind its start): its arc length
//!   is clamped to [0, L].
//! * Switching: the next segment becomes active once the target sits at the end waypoint w+
//!   and the drone is within the switch distance of it. With the default switch distance Δ
//!   a drone on the path hands over at once, so the target runs on without a jump; a drone
//!   pushed off the path first flies to w+. At the end of the last segment the follower is
//!   finished and commands zero velocity (the caller lands the drone).
//!
//! The speed v_d comes from a [`SpeedProfile`] of the path length still to fly.
//!
//! On a line the cross-track error e of a drone that follows v_c exactly obeys
//! ė = −v_d e/√(e² + Δ²): it returns to the path with the time constant Δ/v_d (3 s for the
//! defaults at 1 m/s, slower than the velocity loop's τ_r = 1 s, so the loops do not
//! fight). On an arc of radius r it settles inside the circle at r cos(Δ/r), Δ²/(2r) off.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::Controller;
use super::path_segment::Segment;
use crate::error::{Error, Result, check_positive};

/// Parameters of the path follower.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PathFollowerParams {
    /// Look-ahead Δ [m] along the path (default 3: return time constant Δ/v_d = 3 s at
    /// 1 m/s; 0.75 m steady offset on a 6 m arc).
    pub look_ahead: f64,
    /// Distance from the segment's end waypoint [m] within which the next segment is taken
    /// (default 3, equal to the look-ahead).
    pub switch_distance: f64,
}

impl Default for PathFollowerParams {
    fn default() -> Self {
        Self {
            look_ahead: 3.0,
            switch_distance: 3.0,
        }
    }
}

impl PathFollowerParams {
    /// Checks every field; errors name it as `path_follower.<name>`.
    pub fn validate(&self) -> Result<()> {
        check_positive("path_follower.look_ahead", self.look_ahead, 1e4)?;
        check_positive("path_follower.switch_distance", self.switch_distance, 1e4)
    }
}

/// The speed v_d [m/s] along the path as a function of the path length d still to fly.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SpeedProfile {
    /// v_d = `speed` everywhere (the paper's 1 m/s launch velocity).
    Constant {
        /// Speed [m/s].
        speed: f64,
    },
    /// v_d = `speed` until `ramp_distance` [m] before the end, then linearly down to
    /// `final_speed` at the end: v_d = v_f + (v − v_f) min(d/d_ramp, 1).
    RampedEnd {
        /// Cruise speed [m/s].
        speed: f64,
        /// Length of the ramp [m].
        ramp_distance: f64,
        /// Speed at the end of the path [m/s], in (0, speed].
        final_speed: f64,
    },
}

impl Default for SpeedProfile {
    fn default() -> Self {
        SpeedProfile::Constant { speed: 1.0 }
    }
}

impl SpeedProfile {
    /// Checks every field; errors name it as `speed_profile.<name>`.
    pub fn validate(&self) -> Result<()> {
        match *self {
            SpeedProfile::Constant { speed } => check_positive("speed_profile.speed", speed, 100.0),
            SpeedProfile::RampedEnd {
                speed,
                ramp_distance,
                final_speed,
            } => {
                check_positive("speed_profile.speed", speed, 100.0)?;
                check_positive("speed_profile.ramp_distance", ramp_distance, 1e5)?;
                check_positive("speed_profile.final_speed", final_speed, speed)
            }
        }
    }

    /// The largest v_d of the profile [m/s].
    pub fn top_speed(&self) -> f64 {
        match *self {
            SpeedProfile::Constant { speed } | SpeedProfile::RampedEnd { speed, .. } => speed,
        }
    }

    /// v_d [m/s] with `remaining` [m] of path still to fly.
    pub fn speed(&self, remaining: f64) -> f64 {
        match *self {
            SpeedProfile::Constant { speed } => speed,
            SpeedProfile::RampedEnd {
                speed,
                ramp_distance,
                final_speed,
            } => {
                final_speed + (speed - final_speed) * (remaining.max(0.0) / ramp_distance).min(1.0)
            }
        }
    }
}

/// The command of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FollowerCommand {
    /// Commanded velocity v_c [m/s] (W); zero once finished.
    pub velocity: Vector3<f64>,
    /// Index of the active segment.
    pub segment: usize,
    /// Virtual target p_V [m] (W).
    pub target: Vector3<f64>,
    /// Whether the end of the last segment has been reached.
    pub finished: bool,
}

/// The path follower: the path, the active segment and the drone's last projection.
#[derive(Debug, Clone, PartialEq)]
pub struct PathFollower {
    params: PathFollowerParams,
    profile: SpeedProfile,
    segments: Vec<Segment>,
    /// Length of the path after each segment [m].
    after: Vec<f64>,
    index: usize,
    progress: f64,
    finished: bool,
}

impl PathFollower {
    /// A follower of `segments` (at least one; each starting where the previous ends, within
    /// 1e-9 of the path length), starting on the first.
    pub fn new(
        segments: &[Segment],
        params: PathFollowerParams,
        profile: SpeedProfile,
    ) -> Result<Self> {
        params.validate()?;
        profile.validate()?;
        if segments.is_empty() {
            return Err(Error::config(
                "path_follower.segments",
                "[]",
                "at least one segment",
            ));
        }
        let total: f64 = segments.iter().map(Segment::length).sum();
        for (k, pair) in segments.windows(2).enumerate() {
            let gap = (pair[0].end() - pair[1].start()).norm();
            if gap.is_nan() || gap > 1e-9 * total {
                return Err(Error::config(
                    format!("path_follower.segments[{}]", k + 1),
                    format!("a start {gap} m from the previous end"),
                    "the previous segment's end",
                ));
            }
        }
        let mut after = vec![0.0; segments.len()];
        for k in (0..segments.len() - 1).rev() {
            after[k] = after[k + 1] + segments[k + 1].length();
        }
        Ok(Self {
            params,
            profile,
            segments: segments.to_vec(),
            after,
            index: 0,
            progress: 0.0,
            finished: false,
        })
    }

    /// Index of the active segment.
    pub fn segment(&self) -> usize {
        self.index
    }

    /// Whether the end of the path has been reached.
    pub fn finished(&self) -> bool {
        self.finished
    }

    /// The target's arc length on the active segment for the drone at `p`, updating the
    /// stored projection (kept when the drone is on an arc's axis).
    fn target_progress(&mut self, p: &Vector3<f64>) -> f64 {
        let seg = &self.segments[self.index];
        if let Some(s) = seg.progress(p) {
            self.progress = s;
        }
        (self.progress + self.params.look_ahead).clamp(0.0, seg.length())
    }
}

impl Controller for PathFollower {
    /// The drone position p_D [m] (W).
    type Input = Vector3<f64>;
    type Output = FollowerCommand;

    fn update(&mut self, _dt: f64, p: &Vector3<f64>) -> FollowerCommand {
        let mut s_target = self.target_progress(p);
        while !self.finished {
            let seg = &self.segments[self.index];
            let at_end = s_target >= seg.length();
            if !(at_end && (p - seg.end()).norm() <= self.params.switch_distance) {
                break;
            }
            if self.index + 1 == self.segments.len() {
                self.finished = true;
            } else {
                self.index += 1;
                self.progress = 0.0;
                s_target = self.target_progress(p);
            }
        }
        let seg = &self.segments[self.index];
        let target = seg.point_at(s_target);
        if self.finished {
            return FollowerCommand {
                velocity: Vector3::zeros(),
                segment: self.index,
                target,
                finished: true,
            };
        }
        let remaining =
            seg.length() - self.progress.clamp(0.0, seg.length()) + self.after[self.index];
        let speed = self.profile.speed(remaining);
        let to_target = target - p;
        let distance = to_target.norm();
        // A drone on its target flies along the path.
        let direction = if distance > 1e-9 * seg.length() {
            to_target / distance
        } else {
            seg.direction_at(s_target)
        };
        FollowerCommand {
            velocity: direction * speed,
            segment: self.index,
            target,
            finished: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::path_planner::LaunchPath;

    /// Flies a point mass that follows v_c exactly (ṗ = v_c held over each sample) and
    /// returns its track, the segment of each sample and the time at which it finished.
    fn fly(
        follower: &mut PathFollower,
        start: Vector3<f64>,
        dt: f64,
        t_max: f64,
    ) -> (Vec<Vector3<f64>>, Vec<usize>, Option<f64>) {
        let (mut p, mut track, mut segs) = (start, vec![], vec![]);
        for k in 0..(t_max / dt) as usize {
            let c = follower.update(dt, &p);
            if c.finished {
                return (track, segs, Some(k as f64 * dt));
            }
            track.push(p);
            segs.push(c.segment);
            p += c.velocity * dt;
        }
        (track, segs, None)
    }

    /// The whole Fig. 8 path (h_i = 10 m) at 1 m/s from w1: every segment flown in order,
    /// finished at w1 in the time the path length takes (the corners cut save 0.5 %), and
    /// never farther from the path than the steady offset inside the tightest circle, circle 1
    /// (r1 = 2.68 m): r1 (1 − cos(Δ/r1)) = 1.52 m for Δ = 3 m (measured 0.79 m on circle 1
    /// and 1.12 m on circle 2, which the drone enters still inside from circle 1; 0.41 m on
    /// the ray, 0.14 m on circle 3 and the descent).
    #[test]
    fn a_point_mass_flies_the_whole_launch_path() {
        let path = LaunchPath::new(10.0, 60f64.to_radians(), 100.0).unwrap();
        let mut f = PathFollower::new(
            path.segments(),
            PathFollowerParams::default(),
            SpeedProfile::default(),
        )
        .unwrap();
        let (track, segs, done) = fly(&mut f, Vector3::zeros(), 0.01, 1000.0);
        let done = done.expect("finished");
        let mut order = segs.clone();
        order.dedup();
        assert_eq!(order, vec![0, 1, 2, 3, 4, 5]);
        let worst = track.iter().map(|p| path.distance(p)).fold(0.0, f64::max);
        let r1 = path.radii()[0];
        let bound = r1 * (1.0 - (3.0 / r1).cos());
        assert!(worst < bound, "{worst} vs {bound}");
        // Back on the path at the release point w5 (end of segment 3).
        let last_on_3 = segs.iter().rposition(|&s| s == 3).unwrap();
        assert!(path.distance(&track[last_on_3]) < 1e-3);
        // It finishes within the switch distance (3 m) of w1, i.e. 3 m short of the length.
        let flown = path.length() - 3.0;
        assert!((done - flown).abs() < 0.005 * flown, "{done} vs {flown}");
        assert!(track.last().unwrap().norm() <= 3.0 + 0.01);
    }

    /// A drone 4 m off a line returns to it as the closed form of ė = −v e/√(e² + Δ²) says:
    /// t(e) = (F(e0) − F(e))/v, F(e) = √(e² + Δ²) − Δ ln((Δ + √(e² + Δ²))/e). The samples
    /// (0.01 s, the position updated with the held command) follow it to 1e-3 m.
    #[test]
    fn returns_to_a_line_as_the_pursuit_law_predicts() {
        let line = Segment::line(Vector3::zeros(), Vector3::new(200.0, 0.0, 0.0)).unwrap();
        let params = PathFollowerParams::default();
        let mut f =
            PathFollower::new(&[line], params, SpeedProfile::Constant { speed: 2.0 }).unwrap();
        let (e0, v, d) = (4.0, 2.0, params.look_ahead);
        let big_f = |e: f64| (e * e + d * d).sqrt() - d * ((d + (e * e + d * d).sqrt()) / e).ln();
        let (track, _, _) = fly(&mut f, Vector3::new(0.0, 0.0, e0), 0.01, 20.0);
        for e in [3.0, 1.0, 0.1, 0.01] {
            let t = (big_f(e0) - big_f(e)) / v;
            let k = (t / 0.01).round() as usize;
            assert!(
                (track[k].z - e).abs() < 1e-3 + 0.01 * e,
                "{e}: {}",
                track[k].z
            );
        }
    }

    /// A target never passes the end waypoint: a drone held far behind a segment's end
    /// keeps it at w+ and does not switch; the ramped profile slows the drone to its final
    /// speed at the end.
    #[test]
    fn target_stops_at_the_end_and_speed_ramps() {
        let a = Segment::line(Vector3::zeros(), Vector3::new(10.0, 0.0, 0.0)).unwrap();
        let b = Segment::line(Vector3::new(10.0, 0.0, 0.0), Vector3::new(10.0, 0.0, 10.0)).unwrap();
        let profile = SpeedProfile::RampedEnd {
            speed: 2.0,
            ramp_distance: 10.0,
            final_speed: 0.5,
        };
        let mut f = PathFollower::new(&[a, b], PathFollowerParams::default(), profile).unwrap();
        // 9 m along but 5 m below: the projection is 9 m, the target clamped at w+ = (10, 0, 0).
        let c = f.update(0.1, &Vector3::new(9.0, 0.0, -5.0));
        assert_eq!(c.segment, 0);
        assert!((c.target - Vector3::new(10.0, 0.0, 0.0)).norm() < 1e-12);
        // 11 m of path left: full speed, towards w+.
        assert!((c.velocity.norm() - 2.0).abs() < 1e-12);
        // On the second line, 4 m left: v = 0.5 + 1.5 · 0.4 = 1.1 m/s.
        let c = f.update(0.1, &Vector3::new(10.0, 0.0, 1.0));
        assert_eq!(c.segment, 1);
        let c = f.update(0.1, &Vector3::new(10.0, 0.0, 6.0));
        assert!(
            (c.velocity.norm() - 1.1).abs() < 1e-12,
            "{}",
            c.velocity.norm()
        );
        assert!((c.velocity.normalize() - Vector3::z()).norm() < 1e-12);
        let c = f.update(0.1, &Vector3::new(10.0, 0.0, 9.0));
        assert!(c.finished && c.velocity == Vector3::zeros());
    }

    #[test]
    fn bad_paths_and_parameters_are_refused() {
        let a = Segment::line(Vector3::zeros(), Vector3::x()).unwrap();
        let b = Segment::line(Vector3::new(2.0, 0.0, 0.0), Vector3::z()).unwrap();
        let p = PathFollowerParams::default();
        let s = SpeedProfile::default();
        assert!(
            matches!(PathFollower::new(&[a, b], p, s), Err(Error::Config { field, .. }) if field == "path_follower.segments[1]")
        );
        assert!(PathFollower::new(&[], p, s).is_err());
        let bad = PathFollowerParams {
            look_ahead: 0.0,
            ..p
        };
        assert!(PathFollower::new(&[a], bad, s).is_err());
        let bad = SpeedProfile::RampedEnd {
            speed: 1.0,
            ramp_distance: 5.0,
            final_speed: 2.0,
        };
        assert!(
            matches!(PathFollower::new(&[a], p, bad), Err(Error::Config { field, .. }) if field == "speed_profile.final_speed")
        );
    }
}
