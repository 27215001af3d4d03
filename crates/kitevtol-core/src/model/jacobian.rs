//! Forward-difference Jacobian of the plant with column grouping (Curtis, Powell and Reid
//! 1974): columns whose rows never overlap are perturbed in the same right-hand-side call.
//!
//! Structure of ẋ = f(x) (layout in [`super::state`]): the velocity rows of point i depend
//! only on the positions and velocities of its *neighbours* N[i] (itself; its tether
//! neighbours through a segment's spring, damping and drag at the midpoint; every other point
//! of the kite cluster KCU, A, B, C, D through the bridle springs and the plate aerodynamics
//! built on B, C, D; the drone and B through the link) and on θ_w (rest lengths and particle
//! masses of the tether and the KCU). Position rows are the identity on the velocities; the
//! drum rows depend on ω_w and on point 0 (the winch tension) and θ_w. Ground and mast forces
//! are local. Two points whose closed neighbourhoods are disjoint (distance ≥ 3 in the
//! interaction graph) can therefore be perturbed together, component by component; a greedy
//! distance-2 colouring of the ≤ 69 points gives 6 colours for any number of segments (the
//! five-point kite cluster is a clique, plus one), so a Jacobian costs 6·6 + 2 = 38 RHS calls
//! instead of dim = 6 (n + 5) + 2 (68 for 6 segments, 212 for 30). Perturbations δ_j are those
//! of [`forward_difference_jacobian`](crate::integrate::forward_difference_jacobian), so the
//! result equals the dense forward differences (tested).

use super::state::{MAX_POINTS, StateLayout};

/// Most neighbours of one point (kite cluster: 4 others, its tether particle, the drone).
const MAX_NEIGHBOURS: usize = 8;

/// The interaction graph of the points and its distance-2 colouring (computed once).
#[derive(Debug, Clone)]
pub struct Coloring {
    /// Closed neighbourhood N[i] of every point (itself first).
    neighbours: Vec<([usize; MAX_NEIGHBOURS], usize)>,
    /// Points of every colour.
    groups: Vec<Vec<usize>>,
}

/// Whether points i ≠ k interact directly.
fn adjacent(lay: &StateLayout, i: usize, k: usize) -> bool {
    let (kcu, top) = (lay.kcu(), lay.top());
    let cluster = kcu..=lay.left();
    let chain = i.abs_diff(k) == 1 && i.max(k) <= kcu;
    let kite = cluster.contains(&i) && cluster.contains(&k);
    let link = (i.min(k), i.max(k)) == (top, lay.drone());
    i != k && (chain || kite || link)
}

impl Coloring {
    /// The graph and a greedy colouring (kite cluster first) for `lay`.
    pub fn new(lay: &StateLayout) -> Self {
        let np = lay.points();
        let neighbours: Vec<([usize; MAX_NEIGHBOURS], usize)> = (0..np)
            .map(|i| {
                let mut list = [i; MAX_NEIGHBOURS];
                let mut len = 1;
                for k in (0..np).filter(|&k| adjacent(lay, i, k)) {
                    list[len] = k;
                    len += 1;
                }
                (list, len)
            })
            .collect();
        let conflict = |i: usize, k: usize| {
            let (a, la) = &neighbours[i];
            let (b, lb) = &neighbours[k];
            a[..*la].iter().any(|p| b[..*lb].contains(p))
        };
        let order = (lay.kcu()..np).chain(0..lay.kcu());
        let mut color = vec![usize::MAX; np];
        let mut groups: Vec<Vec<usize>> = Vec::new();
        for i in order {
            let c = (0..)
                .find(|&c| (0..np).all(|k| color[k] != c || !conflict(i, k)))
                .unwrap_or(0);
            color[i] = c;
            if c == groups.len() {
                groups.push(Vec::new());
            }
            groups[c].push(i);
        }
        Self { neighbours, groups }
    }

    /// The closed neighbourhood N[i] of point `i` (itself first): the points whose positions
    /// and velocities the velocity rows of i can depend on, whatever the plant's inputs.
    pub fn neighbours(&self, i: usize) -> &[usize] {
        let (list, len) = &self.neighbours[i];
        &list[..*len]
    }

    /// Number of colours.
    pub fn colors(&self) -> usize {
        self.groups.len()
    }

    /// RHS calls per Jacobian: 6 per colour, one each for θ_w and ω_w.
    pub fn calls(&self) -> usize {
        6 * self.groups.len() + 2
    }

    /// Writes the Jacobian of `f` (row-major, `jac[i·n + j]`) at (t, x) given fx = f(t, x);
    /// `scratch` holds 2n numbers. Returns the number of `f` calls.
    pub fn jacobian(
        &self,
        lay: &StateLayout,
        f: impl Fn(&[f64], &mut [f64]),
        x: &[f64],
        fx: &[f64],
        jac: &mut [f64],
        scratch: &mut [f64],
    ) -> u64 {
        let n = x.len();
        let (xp, fp) = scratch.split_at_mut(n);
        let fp = &mut fp[..n];
        xp.copy_from_slice(x);
        jac.fill(0.0);
        let delta = |j: usize| crate::integrate::fd_step(x[j]);
        let mut d = [0.0; MAX_POINTS];
        for group in &self.groups {
            for comp in 0..6 {
                let col = |i: usize| {
                    if comp < 3 {
                        lay.pos(i) + comp
                    } else {
                        lay.vel(i) + comp - 3
                    }
                };
                for (slot, &i) in group.iter().enumerate() {
                    let j = col(i);
                    xp[j] = x[j] + delta(j);
                    d[slot] = xp[j] - x[j];
                }
                f(xp, fp);
                for (slot, &i) in group.iter().enumerate() {
                    let j = col(i);
                    xp[j] = x[j];
                    let dj = d[slot];
                    let mut set = |r: usize| jac[r * n + j] = (fp[r] - fx[r]) / dj;
                    for &p in self.neighbours(i) {
                        (0..3).for_each(|c| set(lay.vel(p) + c));
                    }
                    if comp >= 3 {
                        set(lay.pos(i) + comp - 3);
                    }
                    if i == 0 {
                        set(lay.omega());
                    }
                }
            }
        }
        // θ_w and ω_w: one dense column each.
        for j in [lay.theta(), lay.omega()] {
            xp[j] = x[j] + delta(j);
            let dj = xp[j] - x[j];
            f(xp, fp);
            xp[j] = x[j];
            for r in 0..n {
                jac[r * n + j] = (fp[r] - fx[r]) / dj;
            }
        }
        self.calls() as u64
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::SystemConfig;
    use crate::integrate::{OdeSystem, forward_difference_jacobian};
    use crate::model::{Plant, PlantOptions, PlantParams, WinchInput, parked_state};
    use crate::wind::{UniformWind, Wind, WindField};
    use nalgebra::Vector3;

    /// Grouped and dense forward differences at `x`: largest |difference| and largest |J|.
    fn compare<W: Wind>(p: &Plant<W>, t: f64, x: &[f64]) -> (f64, f64) {
        let n = p.dim();
        let mut fx = vec![0.0; n];
        p.rhs(t, x, &mut fx);
        let (mut a, mut b, mut s) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; 2 * n]);
        let calls = p.grouped_jacobian(t, x, &fx, &mut a, &mut s);
        assert_eq!(calls, 38);
        forward_difference_jacobian(p, t, x, &fx, &mut b, &mut s);
        let diff = a
            .iter()
            .zip(&b)
            .map(|(u, v)| (u - v).abs())
            .fold(0.0, f64::max);
        (diff, b.iter().fold(0.0f64, |m, v| m.max(v.abs())))
    }

    /// Moves every component away from equilibrium (deterministic pattern, ±0.3 m, ±0.3 m/s).
    pub(crate) fn disturbed(x: &[f64]) -> Vec<f64> {
        x.iter()
            .enumerate()
            .map(|(i, v)| v + 0.05 * ((i * 7 % 13) as f64 - 6.0))
            .collect()
    }

    #[test]
    fn six_colours_for_any_segment_count() {
        for n in [1, 2, 3, 6, 30, 64] {
            assert_eq!(Coloring::new(&StateLayout::new(n)).colors(), 6, "{n}");
        }
    }

    /// The grouped Jacobian equals the dense forward differences: the same perturbations and
    /// the same rows computed from the same inputs, so they agree to the last bit wherever
    /// the structure is right; a dependency missing from the graph would show as a nonzero
    /// dense entry where the grouped one is 0 (or mixed into another column).
    #[test]
    fn grouped_equals_dense_forward_differences() {
        let cfg = SystemConfig::default();
        for n in [6, 30] {
            let params = PlantParams::new(&cfg, n, PlantOptions::default()).unwrap();
            let mut p = Plant::new(params, UniformWind(Vector3::new(10.0, 0.0, 0.0)));
            let x0 = parked_state(&p, 100.0).unwrap().state;
            let (d, m) = compare(&p, 0.0, &x0);
            assert!(d == 0.0, "{n} segments, parked: {d:e} of {m:e}");
            // Link pulling, drone in the ground, reel-out, steering, away from equilibrium.
            p.inputs.link_attached = true;
            p.inputs.thrust = Vector3::new(0.0, 0.0, 500.0);
            p.inputs.winch = WinchInput::DriveSpeed(1.0);
            p.inputs.kite.steering = 0.3;
            let mut x = disturbed(&x0);
            let lay = p.layout();
            x[lay.pos(lay.drone()) + 2] = -0.05;
            let (d, m) = compare(&p, 0.4, &x);
            assert!(d == 0.0, "{n} segments, disturbed: {d:e} of {m:e}");
            // Turbulent wind field: the drag of a segment sees the gust at its midpoint.
            let field = WindField::new(&cfg.wind, 10.0).unwrap();
            let mut q = Plant::new(p.params.clone(), field);
            q.inputs = p.inputs;
            let (d, m) = compare(&q, 3.0, &x);
            assert!(d == 0.0, "{n} segments, turbulence: {d:e} of {m:e}");
        }
    }
}
