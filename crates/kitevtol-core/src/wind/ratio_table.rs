//! σ_u/σ_w = (0.177 + 0.000823 h)^-0.4 (MIL-F-8785C, h in ft) tabulated in ln h for the
//! [`super::WindField`]'s per-query hot path: a `powf` per wind query was 11 % of a whole
//! turbulent plant run (`perf`), the table lookup reuses the ln h the query already has.
//!
//! Cubic Hermite interpolation with exact slopes on [`POINTS`] nodes evenly spaced in
//! u = ln h over [10 ft, 1000 ft] (the fit's range; outside it the ends are held, as in
//! [`DrydenParams::horizontal_ratio`]). The function is smooth in u; the interpolation error
//! is ≤ Δu⁴/384 · max|f⁗| ≈ 1e-10 relative (tested against `powf`: < 1e-9).

use super::dryden::{DRYDEN_MAX_HEIGHT, DRYDEN_MIN_HEIGHT, DrydenParams};
use crate::config::FOOT;

/// Number of nodes (Δu = ln 100 / 128 = 0.036).
pub const POINTS: usize = 129;

/// The tabulated horizontal-to-vertical intensity ratio.
#[derive(Debug, Clone)]
pub struct RatioTable {
    u_min: f64,
    u_max: f64,
    inv_du: f64,
    du: f64,
    /// (f, df/du) at every node.
    nodes: Box<[[f64; 2]; POINTS]>,
}

impl RatioTable {
    /// Builds the table (129 `powf` calls).
    pub fn new() -> Self {
        let (u_min, u_max) = (DRYDEN_MIN_HEIGHT.ln(), DRYDEN_MAX_HEIGHT.ln());
        let du = (u_max - u_min) / (POINTS - 1) as f64;
        let nodes = Box::new(std::array::from_fn(|k| {
            let h = if k + 1 == POINTS {
                DRYDEN_MAX_HEIGHT
            } else {
                (u_min + k as f64 * du).exp()
            };
            let h_ft = h / FOOT;
            let base = 0.177 + 0.000823 * h_ft;
            let f = DrydenParams::horizontal_ratio(h);
            // d/du of base^-0.4 with d(base)/du = 0.000823 h_ft.
            [f, -0.4 * f / base * 0.000823 * h_ft]
        }));
        Self {
            u_min,
            u_max,
            inv_du: 1.0 / du,
            du,
            nodes,
        }
    }

    /// σ_u/σ_w at ln h = `ln_h` (−∞ for h ≤ 0 gives the 10 ft value).
    #[inline]
    pub fn ratio_ln(&self, ln_h: f64) -> f64 {
        let r = (super::clamp_ordered(ln_h, self.u_min, self.u_max) - self.u_min) * self.inv_du;
        let (k, s) = super::cell(r, POINTS - 2);
        let ([f0, d0], [f1, d1]) = (self.nodes[k], self.nodes[k + 1]);
        let (s2, s3) = (s * s, s * s * s);
        f0 * (2.0 * s3 - 3.0 * s2 + 1.0)
            + d0 * self.du * (s3 - 2.0 * s2 + s)
            + f1 * (3.0 * s2 - 2.0 * s3)
            + d1 * self.du * (s3 - s2)
    }
}

impl Default for RatioTable {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wind::shear::ln_height;

    #[test]
    fn table_equals_the_fit() {
        let t = RatioTable::new();
        let mut worst = 0.0f64;
        // 20 001 heights from 0 to 400 m (below, inside and above the fit's range), plus h ≤ 0.
        for i in 0..=20_000 {
            let h = i as f64 * 0.02;
            let exact = DrydenParams::horizontal_ratio(h);
            worst = worst.max((t.ratio_ln(ln_height(h)) / exact - 1.0).abs());
        }
        // Hermite error bound ≈ 1e-10 (module doc); 1e-9 leaves room for rounding.
        assert!(worst < 1e-9, "{worst:e}");
        assert_eq!(
            t.ratio_ln(ln_height(-1.0)),
            DrydenParams::horizontal_ratio(0.0)
        );
    }
}
