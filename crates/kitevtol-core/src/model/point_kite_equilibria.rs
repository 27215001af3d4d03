//! Every equilibrium of the point kite (paper section II.A, eq. 1-8) at one pitch angle: the
//! one solver of the balance of [`super::point_kite`]. The parking equilibrium (eq. 1-4) is the
//! reel-out equilibrium (eq. 5-8) at v_ro = 0. The analysis (`analysis::equilibria`, maps,
//! minimum wind, launch decision; docs/analysis.md) and the plant's initial state
//! ([`super::initial_state`]) call it.
//!
//! Every root in the feasible range α ∈ [α_min, α_max] is returned (0, 1 or 2 for the paper's
//! kite), found as follows on the residual of [`super::point_kite`] (tangential force over
//! F_ref, a smooth function of α without the tan β singularity):
//!
//! 1. a scan of α on a uniform grid of step ≤ 0.5° (the α ↦ β map is one-to-one, so this is
//!    the scan over the admissible β interval); where a sample has no geometry (apparent wind
//!    not blowing downwind, kite below ground) the end of the feasible run is located by
//!    bisection and added as a sample;
//! 2. every sign change between neighbouring samples is refined by Brent's method to
//!    `|α − α*| ≲ 1e-13` rad, i.e. a normalised residual below ~1e-13;
//! 3. **tangencies**: where the residual comes close to zero without a sign change on the
//!    samples (a local minimum of |R| in the interior of a run whose parabola through the three
//!    samples dips below a quarter of the middle value, or at a run end where the midpoint of
//!    the end interval dips below both of its ends) Brent's minimiser looks for the
//!    extremum between the neighbouring samples. If it crosses zero, the two roots on either side
//!    are refined as in 2; if its |R|/F_ref is at most [`DOUBLE_ROOT_TOL`] it is reported once,
//!    as a double root with [`Stability::Marginal`] (this is what happens at the minimum wind
//!    speed); otherwise there is no root. A root pair can be missed only if both roots lie
//!    within one scan step and the samples give no hint of them: inside an end interval whose
//!    midpoint does not dip, or where the parabola screen misjudges the dip by more than 75 %.
//!
//! A root counts only if the tether pulls (T > 0). Roots are sorted by elevation.

use super::point_kite::{AlphaPoint, Flow, PointKite};
use crate::numerics::{brent_min, brent_root};

/// Largest scan step in α [deg].
pub const SCAN_STEP_DEG: f64 = 0.5;
/// |R|/F_ref below which an extremum without sign change is a double root (tangency) [-].
pub const DOUBLE_ROOT_TOL: f64 = 1e-12;
/// An interior extremum of σR is refined only when the parabola through its three samples
/// dips below this fraction of the middle sample: 0.5°-spaced samples of the smooth residual
/// predict the depth far better than 75 %, and at a tangency the predicted vertex is ~0.
const SCREEN: f64 = 0.25;
/// Bisection steps that locate the end of a feasible run (0.5° / 2⁴⁰ ≈ 1e-14 rad).
const BOUNDARY_BISECTIONS: usize = 40;
/// Absolute tolerance of the α refinement [rad].
const ALPHA_TOL: f64 = 1e-13;

/// Static stability of an equilibrium in elevation: the tangential force restores (stable),
/// repels (unstable) or vanishes to first order (marginal: a double root, at a tangency).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stability {
    /// dR/dβ > 0: a small rise in β makes a force back down.
    Stable,
    /// dR/dβ < 0.
    Unstable,
    /// A double root (the residual touches zero).
    Marginal,
}

/// One steady-state equilibrium.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equilibrium {
    /// Elevation β [rad].
    pub elevation: f64,
    /// Angle of attack α [rad].
    pub alpha: f64,
    /// Signed angle λ_a of the apparent wind below the horizontal [rad] (eq. 8, signed).
    pub apparent_wind_angle: f64,
    /// Tether force T = F·e_r [N] (> 0).
    pub tether_force: f64,
    /// Normalised residual R / F_ref at the root [-], F_ref = ½ρS_k(v_w + |v_ro|)² + m g.
    pub residual: f64,
    /// Static stability in elevation.
    pub stability: Stability,
}

/// The α samples of one pitch angle, with C_L, C_D and sin c, cos c precomputed: everything
/// of the balance that does not depend on the flow, shared by all cells of a map row.
#[derive(Debug, Clone)]
pub(crate) struct Scan<'k> {
    kite: &'k PointKite,
    pitch: f64,
    points: Vec<AlphaPoint>,
    /// Midpoints of the first and the last grid interval, for the run-end probes.
    end_mids: [AlphaPoint; 2],
}

/// A sample of the scan: α [rad] and the normalised residual.
type Sample = (f64, f64);

/// The search state along one feasible run of samples: its first two and last two samples.
#[derive(Debug, Default)]
struct Run {
    first: [Sample; 2],
    prev: [Sample; 2],
    len: usize,
}

impl<'k> Scan<'k> {
    /// The scan of `kite` at pitch Θ_t = `pitch` [rad] (already validated).
    pub(crate) fn new(kite: &'k PointKite, pitch: f64) -> Self {
        let span = kite.alpha_max - kite.alpha_min;
        let n = (span / SCAN_STEP_DEG.to_radians()).ceil().max(1.0) as usize + 1;
        let points = (0..n)
            .map(|i| {
                let alpha = if i + 1 == n {
                    kite.alpha_max
                } else {
                    kite.alpha_min + span * i as f64 / (n - 1) as f64
                };
                kite.alpha_point(pitch, alpha)
            })
            .collect::<Vec<_>>();
        let mid =
            |a: &AlphaPoint, b: &AlphaPoint| kite.alpha_point(pitch, 0.5 * (a.alpha + b.alpha));
        let end_mids = [
            mid(&points[0], &points[1]),
            mid(&points[n - 2], &points[n - 1]),
        ];
        Self {
            kite,
            pitch,
            points,
            end_mids,
        }
    }

    /// The α-dependent part of the balance at any `alpha`: sin c and cos c by the angle
    /// difference from the nearest grid sample, δ = α − α_i with |δ| ≤ half a step (≤ 0.0044
    /// rad), whose sine and cosine Taylor polynomials to δ⁷ and δ⁶ are exact to rounding (next
    /// terms < 1e-20); this spares a `sin_cos` per solver iteration. C_L, C_D from the polar.
    fn point(&self, alpha: f64) -> AlphaPoint {
        let n = self.points.len();
        let h = (self.kite.alpha_max - self.kite.alpha_min) / (n - 1) as f64;
        let i = ((alpha - self.kite.alpha_min) / h)
            .round()
            .clamp(0.0, (n - 1) as f64) as usize;
        let grid = &self.points[i];
        let d = alpha - grid.alpha;
        if d.abs() > h {
            return self.kite.alpha_point(self.pitch, alpha);
        }
        let d2 = d * d;
        let sin_d = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0)));
        let cos_d = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0));
        // c = c_i − δ.
        AlphaPoint {
            alpha,
            c: grid.c - d,
            sin_c: grid.sin_c * cos_d - grid.cos_c * sin_d,
            cos_c: grid.cos_c * cos_d + grid.sin_c * sin_d,
            cl: self.kite.polar.cl(alpha),
            cd: self.kite.polar.cd(alpha),
        }
    }

    fn residual_at(&self, flow: &Flow, alpha: f64) -> Option<f64> {
        flow.residual(&self.point(alpha))
    }

    /// All equilibria of `flow` (validated speeds), sorted by elevation, written to `out`.
    /// One pass over the α grid: each sample is fed to the search of its feasible run as it
    /// is computed, and the ends of feasible runs are located by bisection.
    pub(crate) fn solve(&self, flow: &Flow, out: &mut Vec<Equilibrium>) {
        out.clear();
        let mut run = Run::default();
        let mut prev: Option<(f64, bool)> = None;
        for p in &self.points {
            let r = flow.residual(p);
            if let Some((a_prev, feasible_prev)) = prev
                && feasible_prev != r.is_some()
            {
                if let Some(b) = self.boundary(flow, a_prev, p.alpha, feasible_prev) {
                    self.feed(flow, &mut run, b, out);
                }
                if feasible_prev {
                    self.finish(flow, &mut run, out);
                }
            }
            if let Some(r) = r {
                self.feed(flow, &mut run, (p.alpha, r), out);
            }
            prev = Some((p.alpha, r.is_some()));
        }
        self.finish(flow, &mut run, out);
        if out.len() > 1 {
            out.sort_unstable_by(|a, b| a.elevation.total_cmp(&b.elevation));
        }
    }

    /// The feasible end `(α, r)` of a run between grid samples `a_prev` and `a`, by bisection.
    fn boundary(&self, flow: &Flow, a_prev: f64, a: f64, feasible_prev: bool) -> Option<Sample> {
        let (mut ok, mut bad) = if feasible_prev {
            (a_prev, a)
        } else {
            (a, a_prev)
        };
        for _ in 0..BOUNDARY_BISECTIONS {
            let mid = 0.5 * (ok + bad);
            if self.residual_at(flow, mid).is_some() {
                ok = mid
            } else {
                bad = mid
            }
        }
        self.residual_at(flow, ok).map(|r| (ok, r))
    }

    /// Adds the next sample `s` of a run. The common case (no zero, no sign change, no local
    /// minimum of |R|) is this inlined test; everything else goes to [`Scan::events`].
    #[inline(always)]
    fn feed(&self, flow: &Flow, run: &mut Run, s: Sample, out: &mut Vec<Equilibrium>) {
        let r = s.1;
        let [w0, w1] = run.prev;
        let event = r == 0.0
            || (run.len >= 1 && w1.1 * r < 0.0)
            || (run.len >= 2 && w1.1.abs() < w0.1.abs() && w1.1.abs() <= r.abs());
        if event {
            self.events(flow, run, s, out);
        }
        if run.len < 2 {
            run.first[run.len] = s;
        }
        run.prev = [w1, s];
        run.len += 1;
    }

    /// Exact zeros, sign changes against the previous sample, and interior minima of |R|
    /// without a sign change (screened by a parabola), at the new sample `s` of a run.
    #[inline(never)]
    fn events(&self, flow: &Flow, run: &Run, s: Sample, out: &mut Vec<Equilibrium>) {
        let (a, r) = s;
        if r == 0.0 {
            self.push(flow, a, Stability::Marginal, out);
        }
        if run.len >= 1 {
            let (pa, pr) = run.prev[1];
            if pr * r < 0.0 {
                // Inside a run every α has a geometry, up to rounding at the located ends,
                // where a missing value reads as 0 (`push` re-checks the root).
                let f = |x: f64| self.residual_at(flow, x).unwrap_or(0.0);
                let root = brent_root(f, pa, a, pr, r, ALPHA_TOL);
                self.push(flow, root, stability(pr), out);
            }
        }
        if run.len >= 2 {
            let [w0, w1] = run.prev;
            let (g0, g1, g2) = (w0.1.abs(), w1.1.abs(), r.abs());
            if g1 < g0 && g1 <= g2 && w0.1 * w1.1 > 0.0 && w1.1 * r > 0.0 {
                let sigma = w1.1.signum();
                let pts = [w0, w1, s].map(|(x, y)| (x, sigma * y));
                if parabola_min(pts) <= SCREEN * g1 {
                    self.tangency(flow, sigma, w0.0, a, out);
                }
            }
        }
    }

    /// Closes a run: a dip inside either end interval, seen by its midpoint.
    fn finish(&self, flow: &Flow, run: &mut Run, out: &mut Vec<Equilibrium>) {
        if run.len >= 2 {
            self.end_probe(flow, run.first[0], run.first[1], out);
        }
        if run.len >= 3 {
            self.end_probe(flow, run.prev[1], run.prev[0], out);
        }
        run.len = 0;
    }

    /// At a run end `(a0, r0)` with neighbour `(a1, r1)` of the same sign, looks for a root
    /// pair between them when the midpoint residual dips below both.
    fn end_probe(
        &self,
        flow: &Flow,
        (a0, r0): Sample,
        (a1, r1): Sample,
        out: &mut Vec<Equilibrium>,
    ) {
        if r0 * r1 > 0.0 {
            let sigma = r0.signum();
            if sigma * self.probe(flow, a0, a1) < r0.abs().min(r1.abs()) {
                self.tangency(flow, sigma, a0.min(a1), a0.max(a1), out);
            }
        }
    }

    /// The residual midway between `a` and `b`, from the precomputed end midpoints when
    /// `[a, b]` is the first or last grid interval (the common case: runs end at α_min, α_max).
    fn probe(&self, flow: &Flow, a: f64, b: f64) -> f64 {
        let (lo, hi) = (a.min(b), a.max(b));
        let n = self.points.len();
        let cached = if lo == self.points[0].alpha && hi == self.points[1].alpha {
            flow.residual(&self.end_mids[0])
        } else if lo == self.points[n - 2].alpha && hi == self.points[n - 1].alpha {
            flow.residual(&self.end_mids[1])
        } else {
            self.residual_at(flow, 0.5 * (lo + hi))
        };
        cached.unwrap_or(0.0)
    }

    /// Looks for roots near an extremum of σ R on `[lo, hi]`, where σ R > 0 at both ends.
    fn tangency(&self, flow: &Flow, sigma: f64, lo: f64, hi: f64, out: &mut Vec<Equilibrium>) {
        let g = |a: f64| sigma * self.residual_at(flow, a).unwrap_or(0.0);
        let (x, gx) = brent_min(g, lo, hi, 1e-10, 0.0);
        if gx < 0.0 {
            let (glo, ghi) = (g(lo), g(hi));
            let r1 = brent_root(g, lo, x, glo, gx, ALPHA_TOL);
            let r2 = brent_root(g, x, hi, gx, ghi, ALPHA_TOL);
            self.push(flow, r1, stability(sigma), out);
            self.push(flow, r2, stability(-sigma), out);
        } else if gx <= DOUBLE_ROOT_TOL {
            self.push(flow, x, Stability::Marginal, out);
        }
    }

    /// Records the root at `alpha` if its geometry exists and the tether pulls.
    fn push(&self, flow: &Flow, alpha: f64, stability: Stability, out: &mut Vec<Equilibrium>) {
        let p = self.point(alpha);
        if let Some(b) = flow.balance(&p)
            && b.tension > 0.0
        {
            out.push(Equilibrium {
                elevation: b.elevation,
                alpha,
                apparent_wind_angle: b.lambda,
                tether_force: b.tension,
                residual: b.residual,
                stability,
            });
        }
    }
}

/// Vertex value of the parabola through three points `(x, g)` with increasing `x` (convex
/// when the middle value is the lowest).
fn parabola_min([(x0, g0), (x1, g1), (x2, g2)]: [(f64, f64); 3]) -> f64 {
    let d1 = (g1 - g0) / (x1 - x0);
    let d2 = (g2 - g1) / (x2 - x1);
    let a = (d2 - d1) / (x2 - x0);
    let b = d1 + a * (x1 - x0);
    if a > 0.0 { g1 - b * b / (4.0 * a) } else { g1 }
}

/// Stability of a simple root where the residual (over increasing α) leaves `r_left`:
/// R decreasing in α is R increasing in β (dα/dβ < 0), which restores.
fn stability(r_left: f64) -> Stability {
    if r_left > 0.0 {
        Stability::Stable
    } else {
        Stability::Unstable
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::SystemConfig;

    #[test]
    fn grid_angle_difference_matches_direct_sin_cos() {
        let kite = PointKite::new(&SystemConfig::default()).unwrap();
        let scan = Scan::new(&kite, -0.3);
        for i in 0..=1000 {
            let alpha = kite.alpha_min + (kite.alpha_max - kite.alpha_min) * i as f64 / 1000.0;
            let (fast, direct) = (scan.point(alpha), kite.alpha_point(-0.3, alpha));
            // A few ulp: the Taylor terms dropped are < 1e-20, the rest is rounding.
            assert!((fast.sin_c - direct.sin_c).abs() < 4e-16, "{alpha}");
            assert!((fast.cos_c - direct.cos_c).abs() < 4e-16, "{alpha}");
            assert!((fast.c - direct.c).abs() < 4e-16);
        }
    }
}
