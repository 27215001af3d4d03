//! Dryden turbulence, MIL-F-8785C low altitude, category C (docs/wind.md):
//! the height-dependent intensities and scale lengths, and the exact discretisation of the
//! forming filters for any time step.
//!
//! The processes are kept normalised (unit variance); the gust is σ(h) times the output.
//! One step advances them by x = V·Δt/L scale lengths with the exact transition of the
//! continuous filter (docs/wind.md), so variance, spectrum and autocorrelation are those of
//! the continuous model sampled at Δt, for any Δt, and stay right when h and V change from
//! one step to the next (only x enters the transition, σ(h) multiplies the output).

use crate::config::FOOT;
use rand::RngExt;
use rand_chacha::ChaCha12Rng;
use rand_distr::StandardNormal;
use std::f64::consts::SQRT_2;

/// Heights below 10 ft use the 10 ft parameters (common practice, docs/wind.md) [m].
pub const DRYDEN_MIN_HEIGHT: f64 = 10.0 * FOOT;
/// The low-altitude fits end at 1000 ft, where they are isotropic; above it they are held [m].
pub const DRYDEN_MAX_HEIGHT: f64 = 1000.0 * FOOT;

/// Intensities [m/s] and scale lengths [m] of the three components at one height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrydenParams {
    /// σ_u (along the mean wind) [m/s].
    pub sigma_u: f64,
    /// σ_v (horizontal crosswind) [m/s].
    pub sigma_v: f64,
    /// σ_w (vertical) [m/s].
    pub sigma_w: f64,
    /// L_u [m].
    pub length_u: f64,
    /// L_v [m].
    pub length_v: f64,
    /// L_w [m].
    pub length_w: f64,
}

impl DrydenParams {
    /// The MIL-F-8785C low-altitude fits at height `h` [m] above ground for the reference
    /// wind `w20` [m/s]: σ_w = 0.1 W20, σ_u = σ_v = σ_w/(0.177 + 0.000823 h)^0.4, L_w = h,
    /// L_u = L_v = h/(0.177 + 0.000823 h)^1.2 (h, L in ft), with h clamped to 10-1000 ft.
    pub fn at(h: f64, w20: f64) -> Self {
        let h_ft = h.clamp(DRYDEN_MIN_HEIGHT, DRYDEN_MAX_HEIGHT) / FOOT;
        let base = 0.177 + 0.000823 * h_ft;
        let sigma_w = 0.1 * w20;
        let sigma_u = sigma_w * base.powf(-0.4);
        let length_u = h_ft * base.powf(-1.2) * FOOT;
        Self {
            sigma_u,
            sigma_v: sigma_u,
            sigma_w,
            length_u,
            length_v: length_u,
            length_w: h_ft * FOOT,
        }
    }

    /// σ_u/σ_w = (0.177 + 0.000823 h)^-0.4 at height `h` [m] (clamped as in [`Self::at`]).
    #[inline]
    pub fn horizontal_ratio(h: f64) -> f64 {
        let h_ft = h.clamp(DRYDEN_MIN_HEIGHT, DRYDEN_MAX_HEIGHT) / FOOT;
        (0.177 + 0.000823 * h_ft).powf(-0.4)
    }
}

/// Poisson tail e^(−y) Σ_{j≥m} y^j/j! = 1 − e^(−y) Σ_{j<m} y^j/j!, accurate for every y ≥ 0
/// (the series has no cancellation for small y, the closed form none for large y).
fn poisson_tail(y: f64, m: u32) -> f64 {
    if y > 1.0 {
        let mut term = 1.0;
        let mut head = 1.0;
        for j in 1..m {
            term *= y / f64::from(j);
            head += term;
        }
        1.0 - (-y).exp() * head
    } else {
        let mut term = 1.0;
        for j in 1..=m {
            term *= y / f64::from(j);
        }
        let mut sum = term;
        let mut j = m;
        while term > 1e-18 * sum {
            j += 1;
            term *= y / f64::from(j);
            sum += term;
        }
        (-y).exp() * sum
    }
}

/// Exact transition of the normalised first-order (u) process over x scale lengths:
/// ζ ← e^(−x) ζ + sqrt(1 − e^(−2x)) η.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstOrderStep {
    decay: f64,
    noise: f64,
}

impl FirstOrderStep {
    /// The transition over `x` = V·Δt/L_u ≥ 0 scale lengths.
    pub fn new(x: f64) -> Self {
        Self {
            decay: (-x).exp(),
            noise: (-(-2.0 * x).exp_m1()).sqrt(),
        }
    }

    /// Advances `z` with the standard normal draw `eta`.
    #[inline]
    pub fn apply(&self, z: f64, eta: f64) -> f64 {
        self.decay * z + self.noise * eta
    }
}

/// Exact transition of the normalised two-state (v, w) process over x scale lengths, with
/// stationary covariance P = [[1, 1/√2], [1/√2, 1]]: ζ ← F ζ + chol(Q) η (docs/wind.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SecondOrderStep {
    f11: f64,
    f21: f64,
    l11: f64,
    l21: f64,
    l22: f64,
}

impl SecondOrderStep {
    /// The transition over `x` = V·Δt/L ≥ 0 scale lengths.
    pub fn new(x: f64) -> Self {
        let y = 2.0 * x;
        let q11 = poisson_tail(y, 1);
        let q12 = poisson_tail(y, 2) / SQRT_2;
        let q22 = poisson_tail(y, 3);
        let (l11, l21, l22) = if q11 > 0.0 {
            let l11 = q11.sqrt();
            let l21 = q12 / l11;
            (l11, l21, ((q11 * q22 - q12 * q12) / q11).max(0.0).sqrt())
        } else {
            (0.0, 0.0, 0.0)
        };
        let decay = (-x).exp();
        Self {
            f11: decay,
            f21: decay * SQRT_2 * x,
            l11,
            l21,
            l22,
        }
    }

    /// Advances `z` with the independent standard normal draws `eta1`, `eta2`.
    #[inline]
    pub fn apply(&self, z: [f64; 2], eta1: f64, eta2: f64) -> [f64; 2] {
        [
            self.f11 * z[0] + self.l11 * eta1,
            self.f21 * z[0] + self.f11 * z[1] + self.l21 * eta1 + self.l22 * eta2,
        ]
    }
}

/// Unit-variance output of the two-state process: sqrt(3/2) ζ1 + ((1 − √3)/2) ζ2.
#[inline]
pub fn second_order_output(z: [f64; 2]) -> f64 {
    const A: f64 = 1.224_744_871_391_589; // sqrt(3/2)
    const B: f64 = -0.366_025_403_784_438_6; // (1 − √3)/2
    A * z[0] + B * z[1]
}

/// The transitions of all three components for one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrydenStep {
    u: FirstOrderStep,
    v: SecondOrderStep,
    w: SecondOrderStep,
}

impl DrydenStep {
    /// One step of `dt` [s] at speed `speed` [m/s] through the field with scale lengths `p`.
    pub fn new(p: &DrydenParams, speed: f64, dt: f64) -> Self {
        let d = speed * dt;
        Self {
            u: FirstOrderStep::new(d / p.length_u),
            v: SecondOrderStep::new(d / p.length_v),
            w: SecondOrderStep::new(d / p.length_w),
        }
    }
}

/// The normalised states of the u, v and w processes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrydenState {
    u: f64,
    v: [f64; 2],
    w: [f64; 2],
}

impl DrydenState {
    /// A state drawn from the stationary distribution (ζ0 = chol(P) η), so the processes are
    /// stationary from the first sample. Draws 5 normals in the order u, v1, v2, w1, w2.
    pub fn stationary(rng: &mut ChaCha12Rng) -> Self {
        let mut pair = || {
            let a: f64 = rng.sample(StandardNormal);
            let b: f64 = rng.sample(StandardNormal);
            [a, (a + b) / SQRT_2]
        };
        let v = pair();
        let w = pair();
        // u drawn last so that the v, w draws above do not depend on it.
        let u: f64 = rng.sample(StandardNormal);
        Self { u, v, w }
    }

    /// Advances all three processes by one step (5 normal draws, in a fixed order).
    #[inline]
    pub fn advance(&mut self, step: &DrydenStep, rng: &mut ChaCha12Rng) {
        let e: [f64; 5] = std::array::from_fn(|_| rng.sample(StandardNormal));
        self.u = step.u.apply(self.u, e[0]);
        self.v = step.v.apply(self.v, e[1], e[2]);
        self.w = step.w.apply(self.w, e[3], e[4]);
    }

    /// The unit-variance outputs (u, v, w).
    #[inline]
    pub fn normalised(&self) -> [f64; 3] {
        [
            self.u,
            second_order_output(self.v),
            second_order_output(self.w),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    fn p() -> Matrix2<f64> {
        Matrix2::new(1.0, 1.0 / SQRT_2, 1.0 / SQRT_2, 1.0)
    }

    fn transition(x: f64) -> (Matrix2<f64>, Matrix2<f64>) {
        let s = SecondOrderStep::new(x);
        let f = Matrix2::new(s.f11, 0.0, s.f21, s.f11);
        let l = Matrix2::new(s.l11, 0.0, s.l21, s.l22);
        (f, l)
    }

    #[test]
    fn transitions_preserve_the_stationary_covariance() {
        // F P Fᵀ + L Lᵀ = P and a² + b² = 1 for any step: the variance is exact for any Δt.
        // Round-off level tolerance (1e-13).
        for x in [
            0.0, 1e-9, 1e-5, 1e-3, 0.05, 0.3, 0.5, 0.51, 1.0, 3.0, 30.0, 800.0,
        ] {
            let (f, l) = transition(x);
            let err = (f * p() * f.transpose() + l * l.transpose() - p())
                .abs()
                .max();
            assert!(err < 1e-13, "x = {x}: {err}");
            let u = FirstOrderStep::new(x);
            assert!((u.decay * u.decay + u.noise * u.noise - 1.0).abs() < 1e-14);
            let c = Vector2::new(1.224_744_871_391_589, -0.366_025_403_784_438_6);
            assert!(((c.transpose() * p() * c)[0] - 1.0).abs() < 1e-14);
        }
    }

    #[test]
    fn process_noise_matches_the_small_step_series() {
        // docs/wind.md: Q11 ≈ 2x − 2x², Q12 ≈ √2(x² − 4x³/3), Q22 ≈ 4x³/3 − 2x⁴; at x = 1e-3
        // the neglected terms are O(x³), O(x⁴), O(x⁵): relative 1e-5 tolerance.
        let x: f64 = 1e-3;
        let (_, l) = transition(x);
        let q = l * l.transpose();
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        assert!(rel(q[(0, 0)], 2.0 * x - 2.0 * x * x) < 1e-5);
        assert!(rel(q[(1, 0)], SQRT_2 * (x * x - 4.0 * x.powi(3) / 3.0)) < 1e-5);
        assert!(rel(q[(1, 1)], 4.0 * x.powi(3) / 3.0 - 2.0 * x.powi(4)) < 1e-5);
    }

    #[test]
    fn lagged_covariance_is_the_analytic_autocorrelation() {
        // Cov(out_k, out_0) = cᵀ F^k P c must equal ρ(kx) = (1 − kx/2) e^(−kx) exactly
        // (docs/wind.md): the recursion samples the continuous process without error.
        let c = Vector2::new(1.224_744_871_391_589, -0.366_025_403_784_438_6);
        for x in [0.01, 0.2, 1.5] {
            let (f, _) = transition(x);
            let mut fk = Matrix2::identity();
            for k in 0..40 {
                let tau = k as f64 * x;
                let rho = (c.transpose() * fk * p() * c)[0];
                assert!(
                    (rho - (1.0 - tau / 2.0) * (-tau).exp()).abs() < 1e-13,
                    "{x} {k}"
                );
                fk *= f;
            }
        }
    }

    #[test]
    fn fits_match_the_reference_table_and_are_isotropic_at_1000_ft() {
        // docs/wind.md table: L_u printed to 0.1 m or 1 m, ratios to 0.001; the
        // tolerance is the printed rounding (half a unit) plus 1e-4 relative.
        for (h, l_u, ratio) in [
            (10.0 * FOOT, 23.1, 1.963),
            (100.0 * FOOT, 154.0, 1.716),
            (100.0, 263.0, 1.380),
            (500.0 * FOOT, 288.0, 1.236),
        ] {
            let q = DrydenParams::at(h, 1.0);
            let l_tol = if l_u < 100.0 { 0.05 } else { 0.5 } + 1e-4 * l_u;
            assert!((q.length_u - l_u).abs() < l_tol, "{h}: {}", q.length_u);
            assert!((q.sigma_u / q.sigma_w - ratio).abs() < 6e-4, "{h}");
            assert!((DrydenParams::horizontal_ratio(h) - ratio).abs() < 6e-4);
        }
        // At 1000 ft: 0.177 + 0.823 = 1 exactly, so σ_u = σ_v = σ_w and L_u = L_v = L_w.
        let q = DrydenParams::at(1000.0 * FOOT, 7.0);
        assert!((q.sigma_u - q.sigma_w).abs() < 1e-12 && q.sigma_v == q.sigma_u);
        assert!((q.length_u - q.length_w).abs() < 1e-9 && q.length_v == q.length_u);
        // h = 0 uses the 10 ft parameters: finite and positive.
        assert_eq!(
            DrydenParams::at(0.0, 5.0),
            DrydenParams::at(10.0 * FOOT, 5.0)
        );
    }
}
