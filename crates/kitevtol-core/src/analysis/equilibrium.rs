//! Steady-state equilibria of the point kite (paper section II.A): the parking equilibrium
//! (eq. 1-4) is the reel-out equilibrium (eq. 5-8) at v_ro = 0, so there is one solver.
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
//!    `|α − α*| ≲ 1e-15`, i.e. a normalised residual of order 1e-15;
//! 3. **tangencies**: where the residual comes close to zero without a sign change on the
//!    samples (a local minimum of |R| in the interior of a run, or at a run end where the
//!    midpoint of the end interval dips below the end value) Brent's minimiser looks for the
//!    extremum between the neighbouring samples. If it crosses zero, the two roots on either side
//!    are refined as in 2; if its |R|/F_ref is at most [`DOUBLE_ROOT_TOL`] it is reported once,
//!    as a double root with [`Stability::Marginal`] (this is what happens at the minimum wind
//!    speed); otherwise there is no root. A pair of roots closer than one scan step to the end
//!    of a run whose midpoint probe does not dip can be missed; no other pair can.
//!
//! A root counts only if the tether pulls (T > 0). Roots are sorted by elevation.

use super::point_kite::{AlphaPoint, Flow, PointKite};
use super::roots::{brent_min, brent_root};
use crate::error::{Error, Result, check_positive, check_range};
use std::f64::consts::FRAC_PI_2;

/// Largest scan step in α [deg].
pub const SCAN_STEP_DEG: f64 = 0.5;
/// |R|/F_ref below which an extremum without sign change is a double root (tangency) [-].
pub const DOUBLE_ROOT_TOL: f64 = 1e-12;
/// Largest accepted wind speed v_w [m/s].
pub const MAX_WIND: f64 = 60.0;
/// Largest accepted reel speed magnitude |v_ro| [m/s].
pub const MAX_REEL_SPEED: f64 = 30.0;
/// Bisection steps that locate the end of a feasible run (0.5° / 2⁴⁰ ≈ 1e-14 rad).
const BOUNDARY_BISECTIONS: usize = 40;
/// Absolute tolerance of the α refinement [rad].
const ALPHA_TOL: f64 = 1e-15;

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

/// Checks a wind speed: finite, in (0, [`MAX_WIND`]] m/s.
pub fn check_wind(field: &str, v_w: f64) -> Result<()> {
    check_positive(field, v_w, MAX_WIND)
}

/// Checks a reel speed: finite, in [−[`MAX_REEL_SPEED`], [`MAX_REEL_SPEED`]] m/s.
pub fn check_reel_speed(field: &str, v_ro: f64) -> Result<()> {
    check_range(field, v_ro, -MAX_REEL_SPEED, MAX_REEL_SPEED)
}

/// Checks a pitch angle Θ_t: finite, in [−π/2, π/2] rad.
pub fn check_pitch(field: &str, pitch: f64) -> Result<()> {
    check_range(field, pitch, -FRAC_PI_2, FRAC_PI_2)
}

/// The α samples of one pitch angle, with C_L, C_D and sin c, cos c precomputed: everything
/// of the balance that does not depend on the flow, shared by all cells of a map row.
#[derive(Debug, Clone)]
pub(crate) struct Scan<'k> {
    kite: &'k PointKite,
    pitch: f64,
    points: Vec<AlphaPoint>,
}

/// A sample of the scan: α and the residual; a NaN residual separates feasible runs.
type Sample = (f64, f64);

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
            .collect();
        Self {
            kite,
            pitch,
            points,
        }
    }

    fn residual_at(&self, flow: &Flow, alpha: f64) -> Option<f64> {
        flow.residual(&self.kite.alpha_point(self.pitch, alpha))
    }

    /// All equilibria of `flow` (validated speeds), sorted by elevation, written to `out`.
    /// `samples` is scratch space, reused between calls.
    pub(crate) fn solve(&self, flow: &Flow, samples: &mut Vec<Sample>, out: &mut Vec<Equilibrium>) {
        out.clear();
        self.sample(flow, samples);
        for run in samples.split(|s| s.1.is_nan()) {
            self.solve_run(flow, run, out);
        }
        out.sort_by(|a, b| a.elevation.total_cmp(&b.elevation));
    }

    /// Residuals on the α grid; the ends of feasible runs are located by bisection.
    fn sample(&self, flow: &Flow, samples: &mut Vec<Sample>) {
        samples.clear();
        let mut prev: Option<(f64, bool)> = None;
        for p in &self.points {
            let r = flow.residual(p);
            if let Some((a_prev, feasible_prev)) = prev
                && feasible_prev != r.is_some()
            {
                let (mut ok, mut bad) = if feasible_prev {
                    (a_prev, p.alpha)
                } else {
                    (p.alpha, a_prev)
                };
                for _ in 0..BOUNDARY_BISECTIONS {
                    let mid = 0.5 * (ok + bad);
                    if self.residual_at(flow, mid).is_some() {
                        ok = mid
                    } else {
                        bad = mid
                    }
                }
                if let Some(r_ok) = self.residual_at(flow, ok) {
                    samples.push((ok, r_ok));
                }
                if feasible_prev {
                    samples.push((p.alpha, f64::NAN));
                }
            }
            if let Some(r) = r {
                samples.push((p.alpha, r));
            }
            prev = Some((p.alpha, r.is_some()));
        }
    }

    /// Roots within one feasible run of samples `(α, r)`.
    fn solve_run(&self, flow: &Flow, run: &[(f64, f64)], out: &mut Vec<Equilibrium>) {
        // Inside a run every α has a geometry, up to rounding at the located ends: evaluate
        // with the last good value as a guard so the solvers always see a number.
        let f = |a: f64| self.residual_at(flow, a).unwrap_or(0.0);
        for (j, &(a, r)) in run.iter().enumerate() {
            if r == 0.0 {
                self.push(flow, a, Stability::Marginal, out);
            }
            if let Some(&(b, rb)) = run.get(j + 1)
                && r * rb < 0.0
            {
                let root = brent_root(f, a, b, r, rb, ALPHA_TOL);
                self.push(flow, root, stability(r), out);
            }
        }
        let m = run.len();
        for j in 0..m {
            let (_, r) = run[j];
            let sigma = r.signum();
            let up = |k: usize| sigma * run[k].1;
            let interval = if j > 0 && j + 1 < m {
                (up(j - 1) > 0.0 && up(j + 1) > 0.0 && up(j) < up(j - 1) && up(j) <= up(j + 1))
                    .then(|| (run[j - 1].0, run[j + 1].0))
            } else if m >= 2 && r != 0.0 {
                let k = if j == 0 { 1 } else { m - 2 };
                let mid = 0.5 * (run[j].0 + run[k].0);
                (up(k) > 0.0 && sigma * f(mid) < up(j)).then(|| (run[j].0, run[k].0))
            } else {
                None
            };
            if let Some((lo, hi)) = interval {
                self.tangency(flow, sigma, lo.min(hi), lo.max(hi), out);
            }
        }
    }

    /// Looks for roots near an extremum of σ R on `[lo, hi]`, where σ R > 0 at both ends.
    fn tangency(&self, flow: &Flow, sigma: f64, lo: f64, hi: f64, out: &mut Vec<Equilibrium>) {
        let g = |a: f64| sigma * self.residual_at(flow, a).unwrap_or(0.0);
        let (x, gx) = brent_min(g, lo, hi, 1e-13, 0.0);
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
        let p = self.kite.alpha_point(self.pitch, alpha);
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

/// Stability of a simple root where the residual (over increasing α) leaves `r_left`:
/// R decreasing in α is R increasing in β (dα/dβ < 0), which restores.
fn stability(r_left: f64) -> Stability {
    if r_left > 0.0 {
        Stability::Stable
    } else {
        Stability::Unstable
    }
}

/// All equilibria at wind `v_w` [m/s], reel-out speed `v_ro` [m/s] (negative: reel-in) and
/// pitch Θ_t = `pitch` [rad], sorted by elevation (eq. 5-8; eq. 1-4 when `v_ro = 0`).
pub fn equilibria(kite: &PointKite, v_w: f64, v_ro: f64, pitch: f64) -> Result<Vec<Equilibrium>> {
    check_wind("v_w", v_w)?;
    check_reel_speed("v_ro", v_ro)?;
    check_pitch("pitch", pitch)?;
    let mut out = Vec::with_capacity(2);
    Scan::new(kite, pitch).solve(&kite.flow(v_w, v_ro), &mut Vec::new(), &mut out);
    Ok(out)
}

/// Parking equilibria (eq. 1-4): [`equilibria`] with v_ro = 0.
pub fn parking_equilibria(kite: &PointKite, v_w: f64, pitch: f64) -> Result<Vec<Equilibrium>> {
    equilibria(kite, v_w, 0.0, pitch)
}

/// Wind-speed step of the search for the first feasible wind [m/s].
const MIN_WIND_SCAN_STEP: f64 = 0.25;
/// Width of the final bisection bracket [m/s].
const MIN_WIND_TOL: f64 = 1e-6;

/// The lowest wind speed with a feasible equilibrium at `pitch` [rad] and `v_ro` [m/s], and
/// the elevation of its (highest, at the limit double) root: `(v_w [m/s], β [rad])`.
///
/// Scans v_w upwards in steps of 0.25 m/s from 0.25 m/s to [`MAX_WIND`] for the first
/// feasible speed, then bisects on feasibility to 1e-6 m/s; β is taken at the feasible end.
/// A feasible window narrower than the scan step below the first one found would be missed.
/// [`Error::NoSolution`] when nothing up to [`MAX_WIND`] is feasible.
pub fn min_wind_speed(kite: &PointKite, pitch: f64, v_ro: f64) -> Result<(f64, f64)> {
    check_reel_speed("v_ro", v_ro)?;
    check_pitch("pitch", pitch)?;
    let scan = Scan::new(kite, pitch);
    let (mut samples, mut out) = (Vec::new(), Vec::new());
    let mut highest = |v: f64| {
        scan.solve(&kite.flow(v, v_ro), &mut samples, &mut out);
        out.last().map(|e| e.elevation)
    };
    let steps = (MAX_WIND / MIN_WIND_SCAN_STEP).round() as usize;
    let first = (1..=steps)
        .map(|i| i as f64 * MIN_WIND_SCAN_STEP)
        .find(|&v| highest(v).is_some())
        .ok_or_else(|| {
            Error::NoSolution(format!(
                "no feasible equilibrium for v_w up to {MAX_WIND} m/s at pitch {pitch} rad, v_ro {v_ro} m/s"
            ))
        })?;
    let (mut lo, mut hi) = (first - MIN_WIND_SCAN_STEP, first);
    while hi - lo > MIN_WIND_TOL {
        let mid = 0.5 * (lo + hi);
        if mid > 0.0 && highest(mid).is_some() {
            hi = mid
        } else {
            lo = mid
        }
    }
    let beta = highest(hi).ok_or_else(|| Error::NoSolution("lost the feasible bracket".into()))?;
    Ok((hi, beta))
}
