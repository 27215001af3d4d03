//! The state vector of the coupled plant and its indexing.
//!
//! With n tether segments there are P = n + 5 moving points, in this order:
//!
//! | index | point |
//! |---|---|
//! | 0 … n−2 | tether particles 1 … n−1 (particle 0 is the winch exit point, fixed at the origin) |
//! | n−1 | KCU (steering unit), the upper end of tether segment n |
//! | n | A, kite nose |
//! | n+1 | B, kite top (the "kite position"; the drone link attaches here) |
//! | n+2 | C, right side tip (+y_B) |
//! | n+3 | D, left side tip (−y_B) |
//! | n+4 | drone |
//!
//! The state is `x = [p_0 … p_{P−1}, v_0 … v_{P−1}, θ_w, ω_w]`: all positions (3 P numbers,
//! W frame [m]), then all velocities (3 P numbers [m/s]), then the drum angle θ_w [rad] and
//! drum speed ω_w [rad/s] (eq. 22-23). Its dimension is 6 P + 2 (68 for n = 6).
//! Tether segment j (0 ≤ j < n) joins point j−1 (the winch for j = 0) to point j.

use nalgebra::Vector3;

/// Smallest and largest number of tether segments the plant supports.
pub const SEGMENTS_RANGE: (usize, usize) = (1, 64);

/// Largest number of points: n + 5 for the most segments (the n − 1 tether particles, KCU,
/// four kite points and the drone; buffers of the right-hand side live on the stack).
pub(crate) const MAX_POINTS: usize = SEGMENTS_RANGE.1 + 5;

/// Index arithmetic of the state vector for `segments` tether segments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateLayout {
    /// Number of tether segments n.
    pub segments: usize,
}

impl StateLayout {
    /// Layout for `segments` tether segments (checked by the plant's constructor).
    pub const fn new(segments: usize) -> Self {
        Self { segments }
    }
    /// Number of moving points P = n + 5.
    #[inline]
    pub const fn points(&self) -> usize {
        self.segments + 5
    }
    /// State dimension 6 P + 2.
    #[inline]
    pub const fn dim(&self) -> usize {
        6 * self.points() + 2
    }
    /// Point index of the KCU.
    #[inline]
    pub const fn kcu(&self) -> usize {
        self.segments - 1
    }
    /// Point index of the kite nose A.
    #[inline]
    pub const fn nose(&self) -> usize {
        self.segments
    }
    /// Point index of the kite top B.
    #[inline]
    pub const fn top(&self) -> usize {
        self.segments + 1
    }
    /// Point index of the right tip C.
    #[inline]
    pub const fn right(&self) -> usize {
        self.segments + 2
    }
    /// Point index of the left tip D.
    #[inline]
    pub const fn left(&self) -> usize {
        self.segments + 3
    }
    /// Point index of the drone.
    #[inline]
    pub const fn drone(&self) -> usize {
        self.segments + 4
    }
    /// Offset of the position of point `i` in the state.
    #[inline]
    pub const fn pos(&self, i: usize) -> usize {
        3 * i
    }
    /// Offset of the velocity of point `i` in the state.
    #[inline]
    pub const fn vel(&self, i: usize) -> usize {
        3 * (self.points() + i)
    }
    /// Index of the drum angle θ_w [rad].
    #[inline]
    pub const fn theta(&self) -> usize {
        6 * self.points()
    }
    /// Index of the drum speed ω_w [rad/s].
    #[inline]
    pub const fn omega(&self) -> usize {
        6 * self.points() + 1
    }
    /// Position of point `i` read from the state `x`.
    #[inline]
    pub fn position(&self, x: &[f64], i: usize) -> Vector3<f64> {
        read3(x, self.pos(i))
    }
    /// Velocity of point `i` read from the state `x`.
    #[inline]
    pub fn velocity(&self, x: &[f64], i: usize) -> Vector3<f64> {
        read3(x, self.vel(i))
    }
    /// Name of point `i` (`tether_1` …, `kcu`, `nose`, `top`, `right`, `left`, `drone`).
    pub fn point_name(&self, i: usize) -> String {
        match i {
            _ if i + 1 < self.segments => format!("tether_{}", i + 1),
            _ if i == self.kcu() => "kcu".into(),
            _ if i == self.nose() => "nose".into(),
            _ if i == self.top() => "top".into(),
            _ if i == self.right() => "right".into(),
            _ if i == self.left() => "left".into(),
            _ => "drone".into(),
        }
    }
    /// Names of all state components in order, e.g. `kcu.x`, `drone.vz`, `theta_w`, `omega_w`.
    pub fn names(&self) -> Vec<String> {
        let mut names = Vec::with_capacity(self.dim());
        for prefix in ["", "v"] {
            for i in 0..self.points() {
                let point = self.point_name(i);
                names.extend(
                    ["x", "y", "z"]
                        .iter()
                        .map(|c| format!("{point}.{prefix}{c}")),
                );
            }
        }
        names.push("theta_w".into());
        names.push("omega_w".into());
        names
    }
}

/// Reads three consecutive numbers starting at `offset` (one bounds check, not three).
#[inline]
pub fn read3(x: &[f64], offset: usize) -> Vector3<f64> {
    let s = &x[offset..offset + 3];
    Vector3::new(s[0], s[1], s[2])
}

/// Writes three consecutive numbers starting at `offset`.
#[inline]
pub fn write3(x: &mut [f64], offset: usize, v: &Vector3<f64>) {
    x[offset..offset + 3].copy_from_slice(v.as_slice());
}

/// Adds `v` to three consecutive numbers starting at `offset` (one bounds check).
#[inline]
pub fn add3(x: &mut [f64], offset: usize, v: &Vector3<f64>) {
    for (xi, vi) in x[offset..offset + 3].iter_mut().zip(v.iter()) {
        *xi += vi;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_of_six_segments() {
        let l = StateLayout::new(6);
        assert_eq!((l.points(), l.dim()), (11, 68));
        assert_eq!((l.kcu(), l.top(), l.drone()), (5, 7, 10));
        assert_eq!((l.vel(0), l.theta(), l.omega()), (33, 66, 67));
        let names = l.names();
        assert_eq!(names.len(), 68);
        assert_eq!(names[0], "tether_1.x");
        assert_eq!(names[3 * 5 + 2], "kcu.z");
        assert_eq!(names[l.vel(10) + 2], "drone.vz");
        assert_eq!(names[67], "omega_w");
        // One segment: no tether particle, the KCU is point 0.
        assert_eq!(StateLayout::new(1).point_name(0), "kcu");
    }
}
