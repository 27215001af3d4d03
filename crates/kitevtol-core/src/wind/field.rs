//! [`WindField`]: the mean shear plus a spatially consistent Dryden turbulence field that
//! every body queries with pure, allocation-free lookups.
//!
//! # Design
//!
//! **Frozen field on height levels.** At construction, `levels` heights h_k are spaced
//! geometrically from `level_min` to `level_max` (the Dryden scale length L_w = h grows with
//! height, so geometric spacing keeps the spacing a fixed fraction of L_w). Each level
//! carries one independent, normalised Dryden process per component (u, v, w), generated
//! with the exact recursion of docs/wind.md for the parameters at h_k, and stored
//! as a function of the frozen-field coordinate s = t − x/V_k (Taylor's hypothesis: the
//! field is advected downwind with speed V_k, x along the mean wind). A query at (x, z, t)
//! interpolates linearly in s on the two levels around z and blends them with the
//! variance-preserving weights (w_a ζ_a + w_b ζ_b)/sqrt(w_a² + w_b²) (w linear in ln z),
//! then multiplies by the local σ(z): the intensity follows the local height exactly, the
//! variance is σ(z)² at every height, and the gust varies continuously along a tether.
//!
//! **Spatial consistency.** The gust is a function of (x, z, t) only: two bodies at the same
//! place and time see the same gust; bodies a short distance apart see strongly correlated
//! gusts (identical processes, nearly identical weights and s), and a tether from 0 to 150 m
//! crosses a handful of levels instead of drawing independent gusts per particle. Along x,
//! a gust met at x at time t is met at x + V_k·τ at time t + τ (exactly at the level
//! heights). The field is uniform across the wind (y): the crosswind extent of a kite
//! system (tens of metres) is small against L_u, L_v (≥ 23 m at 10 ft, ~250 m at 100 m).
//!
//! **"Airspeed" V.** The Dryden time scale needs the speed V through the frozen field.
//! For the bodies of a VTOL launch (a parked kite, a hovering drone, a tether at rest) the
//! speed relative to the mean air mass is the mean wind itself (docs/wind.md), so
//! V_k = max(U(h_k), `speed_floor`). The same V_k advects the field, so a body fixed in the
//! ground frame sees exactly the temporal Dryden spectrum with V = U(h), and a body moving
//! along x sees it Doppler-shifted by t − x/V_k, as Taylor's hypothesis says. The floor
//! (default 0.5 m/s) keeps the time scale finite in calm air or under the tapered profile.
//!
//! **Vertical coherence** is set by the level spacing, a height ratio
//! r = (level_max/level_min)^(1/(levels − 1)) (1.52 for the default 12 levels from 10 ft to
//! 1000 ft): two points share processes only within one spacing, so their correlation falls
//! from 1 to 0 over a height ratio r. Mean correlation between z and ρz for ρ = 1.05, 1.1,
//! 1.25, 1.5, 2 is 0.98, 0.94, 0.70, 0.31, 0.01 with 12 levels (0.93, 0.76, 0.20, 0, 0 with
//! 24), against 0.95, 0.91, 0.80, 0.66, 0.49 for the isotropic longitudinal correlation of w
//! with L_w = h: nearby tether particles are coherent, widely separated ones less than in
//! nature. Fewer levels give more coherence and a coarser blend of scale lengths.
//!
//! **Approximations.** Between levels the blend of two processes
//! with the scale lengths of h_a and h_b stands for the process at z (the variance is exact,
//! the spectrum shape lies between the two). Linear interpolation in s between stored samples
//! lowers the variance by at most ≈ 0.75·`resolution` (−1.5 % at the default 0.02 scale
//! lengths per sample) midway between samples and leaves it exact at the samples.
//!
//! **Outside the generated span** (t ∉ [0, duration] or x ∉ [−upwind_extent,
//! downwind_extent]) the gust at the nearest end of the stored record is held; the mean wind
//! is always exact. [`WindField::covers`] says whether a query is inside the span.

use super::dryden::{DrydenParams, DrydenState, DrydenStep};
use super::ratio_table::RatioTable;
use super::shear::{Shear, ln_height};
use super::{Wind, cell, clamp_ordered};
use crate::config::WindConfig;
use crate::error::{Error, Result, check_positive};
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha12Rng;
use rayon::prelude::*;

/// Largest number of stored samples (all levels; 3 components each, 24 bytes per sample).
pub const MAX_FIELD_SAMPLES: usize = 4_000_000;

/// One height level of the frozen field.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Level {
    height: f64,
    speed: f64,
    inv_speed: f64,
    s_start: f64,
    dt: f64,
    inv_dt: f64,
    offset: usize,
    len: usize,
    /// Largest fractional sample index, (len − 1) as f64.
    r_max: f64,
}

/// Mean shear plus Dryden turbulence, queried by position (W frame) and time.
#[derive(Debug, Clone)]
pub struct WindField {
    shear: Shear,
    turbulence: bool,
    sigma_w: f64,
    w20: f64,
    ln_level_min: f64,
    ln_level_max: f64,
    inv_ln_ratio: f64,
    duration: f64,
    upwind_extent: f64,
    downwind_extent: f64,
    levels: Vec<Level>,
    samples: Vec<[f64; 3]>,
    ratio: RatioTable,
}

impl WindField {
    /// Builds the field of `config` (validated here) for times 0 ≤ t ≤ `duration` [s]; the
    /// turbulence of every level is generated now (in parallel, one ChaCha12 stream per
    /// level, so the bits do not depend on the thread count).
    pub fn new(config: &WindConfig, duration: f64) -> Result<Self> {
        config.validate()?;
        check_positive("duration", duration, 1e6)?;
        let shear = Shear::new(config);
        let n = config.levels;
        let ratio = (config.level_max / config.level_min).ln() / (n - 1) as f64;
        let mut levels = Vec::with_capacity(n);
        let mut offset = 0usize;
        for k in 0..n {
            // Geometric heights; the last one set exactly to level_max.
            let height = if k + 1 == n {
                config.level_max
            } else {
                config.level_min * (ratio * k as f64).exp()
            };
            let speed = shear.speed(height).max(config.speed_floor);
            let length_w = DrydenParams::at(height, config.w20).length_w;
            let dt = config.resolution * length_w / speed;
            let s_start = -config.downwind_extent / speed;
            let s_end = duration + config.upwind_extent / speed;
            let len = ((s_end - s_start) / dt).ceil() as usize + 1;
            levels.push(Level {
                height,
                speed,
                inv_speed: 1.0 / speed,
                s_start,
                dt,
                inv_dt: 1.0 / dt,
                offset,
                len,
                r_max: (len - 1) as f64,
            });
            offset = offset.saturating_add(len);
        }
        if config.turbulence && offset > MAX_FIELD_SAMPLES {
            return Err(Error::config(
                "wind.resolution",
                config.resolution,
                format!(
                    "coarse enough for at most {MAX_FIELD_SAMPLES} stored samples ({offset} \
                     needed; shorten the duration or the extents, or raise the resolution)"
                ),
            ));
        }
        let samples = if config.turbulence {
            let w20 = config.w20;
            let seed = config.seed;
            let parts: Vec<Vec<[f64; 3]>> = levels
                .par_iter()
                .enumerate()
                .map(|(k, level)| generate_level(level, w20, seed, k as u64 + 1))
                .collect();
            parts.concat()
        } else {
            Vec::new()
        };
        Ok(Self {
            shear,
            turbulence: config.turbulence,
            sigma_w: 0.1 * config.w20 * config.intensity_scale,
            w20: config.w20,
            ln_level_min: config.level_min.ln(),
            ln_level_max: config.level_max.ln(),
            inv_ln_ratio: 1.0 / ratio,
            duration,
            upwind_extent: config.upwind_extent,
            downwind_extent: config.downwind_extent,
            levels,
            samples,
            ratio: RatioTable::new(),
        })
    }

    /// The mean-wind profile.
    pub fn shear(&self) -> &Shear {
        &self.shear
    }

    /// Heights of the turbulence levels [m].
    pub fn level_heights(&self) -> Vec<f64> {
        self.levels.iter().map(|l| l.height).collect()
    }

    /// Speed V_k through the frozen field at each level, max(U(h_k), speed_floor) [m/s].
    pub fn level_speeds(&self) -> Vec<f64> {
        self.levels.iter().map(|l| l.speed).collect()
    }

    /// Whether (position, t) lies inside the generated span (0 ≤ t ≤ duration and
    /// −upwind_extent ≤ x ≤ downwind_extent); outside it the turbulence is held.
    pub fn covers(&self, position: &Vector3<f64>, t: f64) -> bool {
        (0.0..=self.duration).contains(&t)
            && (-self.upwind_extent..=self.downwind_extent).contains(&position.x)
    }

    /// The unit-variance gust (u, v, w) at along-wind position `x` [m], height `z` [m] and
    /// time `t` [s] (given as `ln_z` = ln z), before scaling by σ(z).
    #[inline(always)]
    fn normalised_gust(&self, x: f64, ln_z: f64, t: f64) -> [f64; 3] {
        let q = (clamp_ordered(ln_z, self.ln_level_min, self.ln_level_max) - self.ln_level_min)
            * self.inv_ln_ratio;
        let (k, frac) = cell(q, self.levels.len() - 2);
        let wb = clamp_ordered(frac, 0.0, 1.0);
        let wa = 1.0 - wb;
        let norm = 1.0 / (wa * wa + wb * wb).sqrt();
        let a = self.sample(&self.levels[k], x, t);
        let b = self.sample(&self.levels[k + 1], x, t);
        std::array::from_fn(|c| (wa * a[c] + wb * b[c]) * norm)
    }

    /// Linear interpolation of one level at s = t − x/V_k, held at the ends of the record.
    #[inline(always)]
    fn sample(&self, level: &Level, x: f64, t: f64) -> [f64; 3] {
        let r = clamp_ordered(
            (t - x * level.inv_speed - level.s_start) * level.inv_dt,
            0.0,
            level.r_max,
        );
        let (i, f) = cell(r, level.len - 2);
        let (p0, p1) = (
            self.samples[level.offset + i],
            self.samples[level.offset + i + 1],
        );
        std::array::from_fn(|c| p0[c] + f * (p1[c] - p0[c]))
    }
}

/// The stored record of one level: normalised (u, v, w) every `level.dt` in s.
fn generate_level(level: &Level, w20: f64, seed: u64, stream: u64) -> Vec<[f64; 3]> {
    let mut rng = ChaCha12Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    let step = DrydenStep::new(&DrydenParams::at(level.height, w20), level.speed, level.dt);
    let mut state = DrydenState::stationary(&mut rng);
    let mut out = Vec::with_capacity(level.len);
    out.push(state.normalised());
    for _ in 1..level.len {
        state.advance(&step, &mut rng);
        out.push(state.normalised());
    }
    out
}

impl Wind for WindField {
    /// Mean wind (U(z), 0, 0) plus the gust σ(z)·(u, v, w) in W (x_W downwind, z_W up) [m/s].
    #[inline]
    fn velocity(&self, position: &Vector3<f64>, t: f64) -> Vector3<f64> {
        let z = position.z;
        let ln_z = ln_height(z);
        let mean = self.w20 * self.shear.factor_ln(z, ln_z);
        if !self.turbulence {
            return Vector3::new(mean, 0.0, 0.0);
        }
        let g = self.normalised_gust(position.x, ln_z, t);
        let sigma_w = self.sigma_w * self.shear.ground_factor(z);
        let sigma_u = sigma_w * self.ratio.ratio_ln(ln_z);
        Vector3::new(mean + sigma_u * g[0], sigma_u * g[1], sigma_w * g[2])
    }
}
