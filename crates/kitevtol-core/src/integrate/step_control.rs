//! Step-size control, separate from the schemes: the weighted error norm, a PI controller
//! and the starting step.

use super::OdeSystem;

/// Weighted RMS norm of the error estimate `err`:
/// √(1/n Σ (err_i / (atol + rtol·max(|x_i|, |x_new,i|)))²) (Hairer, Nørsett and Wanner I, II.4).
pub fn error_norm(err: &[f64], x: &[f64], x_new: &[f64], rtol: f64, atol: f64) -> f64 {
    let mut sum = 0.0;
    for ((e, a), b) in err.iter().zip(x).zip(x_new) {
        let sc = atol + rtol * a.abs().max(b.abs());
        let r = e / sc;
        sum += r * r;
    }
    (sum / err.len().max(1) as f64).sqrt()
}

/// PI step-size controller (Gustafsson 1991, as in Hairer and Wanner II, IV.2 and DOPRI5):
/// h_new = h · safety · err^(−β₁) · err_prev^(β₂), β₁ = 0.7/k, β₂ = 0.4/k with k the order of the
/// error estimate plus one, the factor bounded to [fac_min, fac_max] (fac_max = 1 right after a
/// rejection).
#[derive(Debug, Clone)]
pub struct PiController {
    beta1: f64,
    beta2: f64,
    err_prev: f64,
    rejected_last: bool,
}

/// Safety factor on the predicted step.
const SAFETY: f64 = 0.9;
/// Smallest factor of one step change.
const FAC_MIN: f64 = 0.2;
/// Largest factor of one step change.
const FAC_MAX: f64 = 5.0;

impl PiController {
    /// Controller for an error estimate of order `order_err` (local error O(h^{order_err+1})).
    pub fn new(order_err: u32) -> Self {
        let k = (order_err + 1) as f64;
        PiController {
            beta1: 0.7 / k,
            beta2: 0.4 / k,
            err_prev: 1.0,
            rejected_last: false,
        }
    }

    /// Forgets the step history (after an input change or an event restart).
    pub fn reset(&mut self) {
        self.err_prev = 1.0;
        self.rejected_last = false;
    }

    /// Decides on a step with error norm `err` (accepted when `err ≤ 1`) and returns the
    /// factor for the next step size. A non-finite `err` is a rejection with the smallest factor.
    pub fn factor(&mut self, err: f64) -> (bool, f64) {
        if !err.is_finite() {
            self.rejected_last = true;
            return (false, FAC_MIN);
        }
        if err <= 1.0 {
            let e = err.max(1e-10);
            let mut fac = SAFETY * e.powf(-self.beta1) * self.err_prev.powf(self.beta2);
            let max = if self.rejected_last { 1.0 } else { FAC_MAX };
            fac = fac.clamp(FAC_MIN, max);
            self.err_prev = e.max(1e-4);
            self.rejected_last = false;
            (true, fac)
        } else {
            self.rejected_last = true;
            let fac = (SAFETY * err.powf(-self.beta1)).clamp(FAC_MIN, 1.0);
            (false, fac)
        }
    }
}

/// Starting step of Hairer, Nørsett and Wanner I, II.4 (algorithm of `hinit`): from the size of
/// x, f and a second-derivative estimate, for a method of order `order`; uses one RHS call and
/// the `f0 = f(t0, x0)` given. `work` holds two vectors of length `x0.len()`.
#[allow(clippy::too_many_arguments)]
pub fn initial_step<S: OdeSystem + ?Sized>(
    sys: &S,
    t0: f64,
    x0: &[f64],
    f0: &[f64],
    order: u32,
    rtol: f64,
    atol: f64,
    h_max: f64,
    work: &mut [f64],
) -> f64 {
    let n = x0.len();
    let (x1, f1) = work.split_at_mut(n);
    let norm = |v: &[f64]| -> f64 {
        let s: f64 = v
            .iter()
            .zip(x0)
            .map(|(a, x)| (a / (atol + rtol * x.abs())).powi(2))
            .sum();
        (s / n.max(1) as f64).sqrt()
    };
    let d0 = norm(x0);
    let d1 = norm(f0);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    }
    .min(h_max);
    for i in 0..n {
        x1[i] = x0[i] + h0 * f0[i];
    }
    sys.rhs(t0 + h0, x1, &mut f1[..n]);
    for i in 0..n {
        x1[i] = f1[i] - f0[i];
    }
    let d2 = norm(x1) / h0;
    let h1 = if d1.max(d2) <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(1.0 / (order as f64 + 1.0))
    };
    let h = (100.0 * h0).min(h1).min(h_max);
    if h.is_finite() && h > 0.0 {
        h
    } else {
        1e-6f64.min(h_max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_norm_is_weighted_rms() {
        // err/sc = (1, 2) with sc = 1e-3 + 1e-3·1 → rms = √((1 + 4)/2).
        let sc = 1e-3 + 1e-3 * 1.0;
        let n = error_norm(&[sc, 2.0 * sc], &[1.0, -1.0], &[0.5, 0.5], 1e-3, 1e-3);
        assert!((n - (2.5f64).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn controller_grows_on_small_error_and_shrinks_on_rejection() {
        let mut c = PiController::new(4);
        let (ok, f) = c.factor(1e-3);
        assert!(ok && f > 1.0 && f <= FAC_MAX);
        let (ok, f) = c.factor(10.0);
        assert!(!ok && (FAC_MIN..1.0).contains(&f));
        // Right after a rejection the step may not grow.
        let (ok, f) = c.factor(1e-6);
        assert!(ok && f <= 1.0);
        let (ok, f) = c.factor(f64::NAN);
        assert!(!ok && f == FAC_MIN);
    }
}
