//! The point-mass kite of the paper's steady-state analysis (section II, eq. 1-8) and the force
//! balance along the tangential plane, written as a function of the angle of attack. The one
//! owner of that balance: the equilibria of the analysis (docs/analysis.md) and the first
//! guess of the plant's initial state ([`super::initial_state`]) are solved from it by
//! [`super::point_kite_equilibria`].
//!
//! The kite sits at elevation β on a straight tether, r = l (cos β, 0, sin β) in W, and moves
//! radially at v_ro. The apparent wind is v_a = (v_w, 0, 0) − v_ro (cos β, 0, sin β) (eq. 5),
//! inclined by the **signed** angle λ_a below the horizontal (positive when reeling out,
//! negative when reeling in; eq. 8 as printed is unsigned, docs/analysis.md). Drag is along
//! v_a, lift is v_a turned by +90° towards z_W, weight is (0, 0, −m g). The angle of attack is (eq. 4, 7)
//!
//! ```text
//! α = π/2 − λ_a − β + Θ_t,   i.e.   β + λ_a = c := π/2 + Θ_t − α.
//! ```
//!
//! c is the angle from v_a to the tether direction e_r. The velocity triangle v_w e_x = v_a +
//! v_ro e_r gives sin(β − c) = −(v_ro/v_w) sin c in closed form, so on the branch where the
//! apparent wind blows downwind (v_w − v_ro cos β > 0, |λ_a| < π/2)
//!
//! ```text
//! λ_a = asin(k sin c),  k = v_ro / v_w,   β = c − λ_a.
//! ```
//!
//! On that branch dα/dβ = −v_w (v_w − v_ro cos β)/‖v_a‖² < 0, so α ↦ β is one-to-one and the
//! equilibria can be searched over α ∈ [α_min, α_max] (where the polars are trusted) without
//! any tan singularity. The moment balance about the ground station, eq. 6 (and eq. 1 when
//! v_ro = 0), is the vanishing of the tangential force:
//!
//! ```text
//! R = F_x sin β − F_z cos β = q S_k (C_D sin c − C_L cos c) + m g cos β = 0,   q = ½ ρ ‖v_a‖²,
//! ```
//!
//! and the tether must pull: T = F·e_r = q S_k (C_L sin c + C_D cos c) − m g sin β > 0.
//! Equilibria with the apparent wind blowing upwind (only possible when v_ro ≥ v_w cos β) are
//! outside this model and are not searched.

use crate::aero::Polar;
use crate::config::SystemConfig;
use crate::error::{Error, Result};
use std::f64::consts::FRAC_PI_2;

/// The point-kite model: mass, area, air, gravity, polars and the trusted α range.
#[derive(Debug, Clone)]
pub struct PointKite {
    /// Mass of kite and KCU m [kg].
    pub mass: f64,
    /// Reference area S_k [m²].
    pub area: f64,
    /// Air density ρ [kg/m³].
    pub air_density: f64,
    /// Gravitational acceleration g [m/s²].
    pub gravity: f64,
    /// Lift and drag polars.
    pub polar: Polar,
    /// Smallest feasible angle of attack [rad] (config `launch.alpha_min_deg`).
    pub alpha_min: f64,
    /// Largest feasible angle of attack [rad] (config `launch.alpha_max_deg`).
    pub alpha_max: f64,
}

/// The quantities of the force balance at one angle of attack that depend only on the pitch
/// and the polars: `c = π/2 + Θ_t − α`, its sine and cosine, and C_L, C_D.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AlphaPoint {
    pub alpha: f64,
    pub c: f64,
    pub sin_c: f64,
    pub cos_c: f64,
    pub cl: f64,
    pub cd: f64,
}

/// A reel state: wind speed v_w [m/s] and reel-out speed v_ro [m/s] (negative: reel-in).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Flow {
    pub v_w: f64,
    pub v_ro: f64,
    /// k = v_ro / v_w [-].
    pub k: f64,
    /// ½ ρ S_k, for the dynamic pressure times the area [kg/m].
    pub half_rho_s: f64,
    /// m g [N].
    pub weight: f64,
    /// Inverse force scale of the normalised residual, 1/F_ref [1/N], with F_ref =
    /// ½ ρ S_k (v_w + |v_ro|)² + m g: ‖v_a‖ ≤ v_w + |v_ro| and the coefficients are O(1),
    /// so |R| ≤ O(F_ref).
    pub inv_force_scale: f64,
}

/// The geometry and forces of the balance at one α for one flow.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Balance {
    /// Tangential residual R / F_ref [-].
    pub residual: f64,
    /// Elevation β [rad].
    pub elevation: f64,
    /// Signed apparent-wind angle λ_a [rad].
    pub lambda: f64,
    /// Tether force T = F·e_r [N].
    pub tension: f64,
}

impl PointKite {
    /// The model of a validated system configuration; α range from `launch.alpha_*_deg`.
    pub fn new(config: &SystemConfig) -> Result<Self> {
        config.validate()?;
        let launch = &config.launch;
        if launch.alpha_max_deg <= launch.alpha_min_deg {
            return Err(Error::config(
                "launch.alpha_max_deg",
                launch.alpha_max_deg,
                format!("> launch.alpha_min_deg = {}", launch.alpha_min_deg),
            ));
        }
        Ok(Self {
            mass: config.kite.total_mass(),
            area: config.kite.area,
            air_density: config.environment.air_density,
            gravity: config.environment.gravity,
            polar: Polar::new(&config.kite.polar)?,
            alpha_min: launch.alpha_min_deg.to_radians(),
            alpha_max: launch.alpha_max_deg.to_radians(),
        })
    }

    /// The pitch- and polar-dependent part of the balance at angle of attack `alpha` [rad].
    #[inline]
    pub(crate) fn alpha_point(&self, pitch: f64, alpha: f64) -> AlphaPoint {
        let c = FRAC_PI_2 + pitch - alpha;
        let (sin_c, cos_c) = c.sin_cos();
        AlphaPoint {
            alpha,
            c,
            sin_c,
            cos_c,
            cl: self.polar.cl(alpha),
            cd: self.polar.cd(alpha),
        }
    }

    /// The flow constants for wind `v_w` and reel speed `v_ro` [m/s].
    pub(crate) fn flow(&self, v_w: f64, v_ro: f64) -> Flow {
        let half_rho_s = 0.5 * self.air_density * self.area;
        let weight = self.mass * self.gravity;
        let force_scale = half_rho_s * (v_w + v_ro.abs()).powi(2) + weight;
        Flow {
            v_w,
            v_ro,
            k: v_ro / v_w,
            half_rho_s,
            weight,
            inv_force_scale: 1.0 / force_scale,
        }
    }
}

impl Flow {
    /// The normalised tangential residual R / F_ref at `p`, or `None` where no equilibrium
    /// geometry exists: no downwind-blowing apparent wind (|k sin c| ≥ 1, or
    /// v_w − v_ro cos β ≤ 0 on the branch taken) or the kite below
    /// the ground (β outside [0, π]). This is the hot loop of the maps: no transcendental call.
    #[inline]
    pub(crate) fn residual(&self, p: &AlphaPoint) -> Option<f64> {
        let s = self.k * p.sin_c;
        if s.abs() >= 1.0 {
            return None;
        }
        let cos_l = (1.0 - s * s).sqrt();
        // β = c − λ_a: sin β = sin c cos λ − cos c sin λ, cos β = cos c cos λ + sin c sin λ.
        let sin_b = p.sin_c * cos_l - p.cos_c * s;
        if sin_b < 0.0 {
            return None;
        }
        let cos_b = p.cos_c * cos_l + p.sin_c * s;
        // The velocity triangle fixes λ_a only up to the direction of v_a: the branch taken
        // (cos λ_a ≥ 0) is the one where the apparent wind blows downwind, v_w − v_ro cos β > 0.
        // Reeling out faster than that (e.g. v_w = 2, v_ro = 10 m/s) gives a β whose v_a
        // blows upwind: no equilibrium of this model.
        if self.v_w - self.v_ro * cos_b <= 0.0 {
            return None;
        }
        let va2 = self.v_w * self.v_w + self.v_ro * self.v_ro - 2.0 * self.v_w * self.v_ro * cos_b;
        let qs = self.half_rho_s * va2;
        Some((qs * (p.cd * p.sin_c - p.cl * p.cos_c) + self.weight * cos_b) * self.inv_force_scale)
    }

    /// The full balance at `p` (elevation, λ_a, tension), where [`Flow::residual`] is defined.
    pub(crate) fn balance(&self, p: &AlphaPoint) -> Option<Balance> {
        let residual = self.residual(p)?;
        let lambda = (self.k * p.sin_c).asin();
        let elevation = p.c - lambda;
        let (sin_b, cos_b) = elevation.sin_cos();
        let va2 = self.v_w * self.v_w + self.v_ro * self.v_ro - 2.0 * self.v_w * self.v_ro * cos_b;
        let qs = self.half_rho_s * va2;
        Some(Balance {
            residual,
            elevation,
            lambda,
            tension: qs * (p.cl * p.sin_c + p.cd * p.cos_c) - self.weight * sin_b,
        })
    }
}
