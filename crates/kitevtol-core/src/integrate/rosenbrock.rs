//! Linearly implicit Rosenbrock(-W) integrator for stiff systems (any tableau of
//! [`rosenbrock_tableau`](super::rosenbrock_tableau)).
//!
//! Per step: s right-hand sides and s solves with one LU of (I/(γh) − W), no Newton iteration.
//! A W-method keeps its order for any W, so the Jacobian W is reused over many steps; the
//! other methods need W = ∂f/∂x and ∂f/∂t for their order, and reuse W only as far as
//! `jacobian_max_age` allows (1 = a fresh Jacobian every step). The LU is reused while h is
//! unchanged (small changes of h proposed by the controller are ignored, see [`KEEP_H`]).
//! W is refreshed after a rejected step, after `jacobian_max_age` accepted steps, after a
//! reset of the state (not when only the inputs change: that costs one RHS call), and when a
//! new h needs a new LU anyway and W is [`REFRESH_WITH_LU`] steps old.
//! Dense output: cubic Hermite through (x_n, f_n) and (x_{n+1}, f_{n+1}), where f_{n+1} is the first stage of the next step.
//! f_{n+1} is computed lazily: by the next step, or by [`RosenbrockW::ensure_dense`] when the
//! dense output is wanted. A caller that changes the inputs at t_{n+1} (a control sample) and
//! never interpolates saves that call: f_{n+1} with the old inputs is never needed.

use super::OdeSystem;
use super::fd_step;
use super::options::IntegratorOptions;
use super::rosenbrock_tableau::RosenbrockTableau;
use super::stage_matrix::StageMatrix;
use super::step_control::{error_norm, initial_step};
use super::stepper::Common;
use crate::error::{Error, Result};

/// Relative mismatch of h up to which the LU factorisation is reused. A mismatch ε only shifts
/// W by ε/(γh)·I (the order is kept), but measured on the stiff chain a 20 % window doubled
/// the steps through rejections: keep it at rounding level.
pub const LU_REUSE: f64 = 1e-6;

/// Age (accepted steps) from which W is refreshed when a new step size needs a new LU anyway.
/// A fresher W lets the following steps grow, but the plant's Jacobian costs more than an
/// LU (107.6 k against 24.6 k instructions, docs/performance.md). The age was chosen at
/// commit a53a930, when an LU took 43 k: instructions under callgrind, default assisted
/// launch / 100 s parked / reel-out (`benches/examples/work_precision.rs`): never
/// 1 934 M / 466 M / 391 M; age ≥ 1: 1 971 / 473 / 386; ≥ 5: 1 786 / 459 / 383;
/// ≥ 10: 1 746 / 456 / 381; ≥ 20: 1 804 M on the launch. Again at 930de72 with the
/// 24.6 k LU, on the launch: ≥ 6: 1 705 M; ≥ 10: 1 642 M; ≥ 14: 1 687 M; ≥ 20: 1 691 M;
/// ≥ 30: 1 715 M; never: 1 809 M.
pub const REFRESH_WITH_LU: u32 = 10;

/// The controller's proposal is ignored (h kept, LU reused) when it would change the step by
/// a factor in [KEEP_LOW, KEEP_H] (RADAU5 keeps h for [1, 1.2], Hairer and Wanner II, IV.8).
/// Measured on the 66-state tether in a 100 Hz control loop at rtol 1e-4: [1, 1.2] → 135 LUs
/// per simulated second, [0.9, 1.2] → 59, [0.8, 1.2] → 39, with the same rejections.
pub const KEEP_H: f64 = 1.2;
/// Lower end of the window of [`KEEP_H`].
pub const KEEP_LOW: f64 = 0.8;

/// The stiff integrator; all work arrays are allocated once here.
#[derive(Debug, Clone)]
pub(crate) struct RosenbrockW {
    tab: &'static RosenbrockTableau,
    pub c: Common,
    /// Number of stages s.
    s: usize,
    /// Stage times α_i = Σ_j a_ij.
    alpha: Vec<f64>,
    /// Weights γ_i = Σ_{j≤i} γ_ij of h f_t, all 0 for a W-method (which needs no f_t).
    gamma_i: Vec<f64>,
    /// Transformed coefficients (Hairer and Wanner II, IV.7): ã = A Γ⁻¹, c̃ = diag(1/γ) − Γ⁻¹
    /// (row-major s × s), m = b Γ⁻¹, m_err = (b − b̂) Γ⁻¹, acting on u_i = Σ_{j≤i} γ_ij k_j.
    at: Vec<f64>,
    ct: Vec<f64>,
    m: Vec<f64>,
    m_err: Vec<f64>,
    jac: Vec<f64>,
    /// ∂f/∂t at the Jacobian's point (forward difference), for the methods that need it.
    ft: Vec<f64>,
    /// Accepted steps since the Jacobian was computed; `None` = no valid Jacobian.
    jac_age: Option<u32>,
    jac_max_age: u32,
    /// Measure (I − γhW)⁻¹·err ([`IntegratorOptions::filter_error`]).
    filter_error: bool,
    /// I/(γh) − W, factored; `None` until the first step tells the system's structure.
    stage: Option<StageMatrix>,
    u: Vec<f64>,
    xs: Vec<f64>,
    fs: Vec<f64>,
    x_new: Vec<f64>,
    err: Vec<f64>,
    /// f(t, x) while `fx_valid` or `dense_ready`, else stale; f(t_prev, x_prev).
    fx: Vec<f64>,
    f_prev: Vec<f64>,
    fx_valid: bool,
    /// `fx` is f(t, x) with the inputs of the last step, so `interpolate` may use it.
    dense_ready: bool,
    h_last: f64,
}

impl RosenbrockW {
    pub fn new(tab: &'static RosenbrockTableau, n: usize, o: &IntegratorOptions) -> Self {
        let mx = tab.matrices();
        let s = mx.s;
        let flat = |m: &[Vec<f64>]| m.iter().flatten().copied().collect::<Vec<f64>>();
        let gamma_i = if tab.w_method {
            vec![0.0; s]
        } else {
            mx.gamma_i.clone()
        };
        RosenbrockW {
            tab,
            c: Common::new(n, o, tab.order_err),
            s,
            alpha: mx.alpha.clone(),
            gamma_i,
            at: flat(&mx.at),
            ct: flat(&mx.ct),
            m: mx.m.clone(),
            m_err: mx.m_err.clone(),
            jac: vec![0.0; n * n],
            ft: vec![0.0; if tab.w_method { 0 } else { n }],
            jac_age: None,
            jac_max_age: o.jacobian_max_age,
            filter_error: o.filter_error,
            stage: None,
            u: vec![0.0; s * n],
            xs: vec![0.0; n],
            fs: vec![0.0; n],
            x_new: vec![0.0; n],
            err: vec![0.0; n],
            fx: vec![0.0; n],
            f_prev: vec![0.0; n],
            fx_valid: false,
            dense_ready: false,
            h_last: 0.0,
        }
    }

    /// Forgets f(t, x) and the controller history (the inputs changed): the next step
    /// recomputes f with the new inputs (one RHS call). The Jacobian and its LU are kept (a
    /// W-method needs only an approximation), and so is an end-of-step f the dense output of
    /// the last step already has (it belongs to the old inputs).
    pub fn invalidate(&mut self) {
        self.fx_valid = false;
        self.c.ctrl.reset();
    }

    /// Also forgets the Jacobian and the dense output (the state jumped or the model switched);
    /// the Jacobian's buffer is zeroed, as [`OdeSystem::jacobian`] may expect.
    pub fn forget_jacobian(&mut self) {
        self.invalidate();
        self.dense_ready = false;
        self.jac_age = None;
        self.jac.fill(0.0);
        self.invalidate_lu();
    }

    fn invalidate_lu(&mut self) {
        if let Some(st) = &mut self.stage {
            st.h = 0.0;
        }
    }

    fn lu_h(&self) -> f64 {
        self.stage.as_ref().map_or(0.0, |st| st.h)
    }

    fn refresh_jacobian<Sy: OdeSystem + ?Sized>(&mut self, sys: &Sy) {
        let calls = sys.jacobian(
            self.c.t,
            &self.c.x,
            &self.fx,
            &mut self.jac,
            &mut self.c.scratch,
        );
        self.c.stats.rhs_calls += calls;
        self.c.stats.jacobians += 1;
        if let Some(st) = &mut self.stage {
            st.set_jacobian(&self.jac);
        }
        if !self.tab.w_method {
            // f_t ≈ (f(t + δ, x) − f(t, x))/δ; `xs` and `fs` are free between steps.
            let t = self.c.t;
            let dt = (t + fd_step(t)) - t;
            sys.rhs(t + dt, &self.c.x, &mut self.fs);
            for (d, (a, b)) in self.ft.iter_mut().zip(self.fs.iter().zip(&self.fx)) {
                *d = (a - b) / dt;
            }
            self.c.stats.rhs_calls += 1;
        }
        self.jac_age = Some(0);
        self.invalidate_lu();
    }

    /// Builds and factors I/(γh) − W. Errors when it is singular.
    fn factor(&mut self, h: f64) -> Result<()> {
        let d = 1.0 / (self.tab.gamma * h);
        self.c.stats.factorizations += 1;
        let ok = self
            .stage
            .as_mut()
            .is_some_and(|st| st.factor(&self.jac, d, h));
        if ok {
            if self.stage.as_ref().is_some_and(|st| !st.blocked) {
                self.c.stats.dense_factorizations += 1;
            }
            Ok(())
        } else {
            Err(Error::Simulation {
                t: self.c.t,
                reason: format!(
                    "{}: I/(γh) − J is singular or not finite at h = {h:.3e} s",
                    self.tab.name
                ),
            })
        }
    }

    /// Takes one accepted step towards `t_stop` (> t), never beyond it.
    pub fn step<Sy: OdeSystem + ?Sized>(&mut self, sys: &Sy, t_stop: f64) -> Result<()> {
        let n = self.c.x.len();
        if self.stage.is_none() {
            let nq = sys.second_order_dim();
            if 2 * nq > n {
                return Err(Error::config(
                    "system.second_order_dim",
                    nq,
                    format!("<= dim/2 = {}", n / 2),
                ));
            }
            self.stage = Some(StageMatrix::new(n, nq));
        }
        if !self.fx_valid {
            sys.rhs(self.c.t, &self.c.x, &mut self.fx);
            self.c.stats.rhs_calls += 1;
            self.fx_valid = true;
            self.dense_ready = false;
        }
        if self.c.h == 0.0 {
            self.c.h = if self.c.h_init > 0.0 {
                self.c.h_init
            } else {
                self.c.stats.rhs_calls += 1;
                let (x, f) = (&self.c.x, &self.fx);
                let (o, r, a, hm) = (self.tab.order, self.c.rtol, self.c.atol, self.c.h_max);
                initial_step(sys, self.c.t, x, f, o, r, a, hm, &mut self.c.scratch)
            };
        }
        if self.jac_age.is_none_or(|age| age >= self.jac_max_age) {
            self.refresh_jacobian(sys);
        }
        loop {
            let (h, lands) = self.c.step_size(t_stop, self.tab.name)?;
            let lu_h = self.lu_h();
            if lu_h == 0.0 || (h / lu_h - 1.0).abs() > LU_REUSE {
                if self.jac_age.is_some_and(|age| age >= REFRESH_WITH_LU) {
                    self.refresh_jacobian(sys);
                }
                self.factor(h)?;
            }
            let d = 1.0 / (self.tab.gamma * self.lu_h());
            let t = self.c.t;
            let s = self.s;
            for i in 0..s {
                if i == 0 {
                    self.fs.copy_from_slice(&self.fx);
                } else {
                    self.xs.copy_from_slice(&self.c.x);
                    for j in 0..i {
                        let a = self.at[i * s + j];
                        if a != 0.0 {
                            for (x, u) in self.xs.iter_mut().zip(&self.u[j * n..(j + 1) * n]) {
                                *x += a * u;
                            }
                        }
                    }
                    sys.rhs(t + self.alpha[i] * h, &self.xs, &mut self.fs);
                }
                for j in 0..i {
                    let c = self.ct[i * s + j] / h;
                    if c != 0.0 {
                        for (f, u) in self.fs.iter_mut().zip(&self.u[j * n..(j + 1) * n]) {
                            *f += c * u;
                        }
                    }
                }
                let g = self.gamma_i[i] * h;
                if g != 0.0 {
                    for (f, d) in self.fs.iter_mut().zip(&self.ft) {
                        *f += g * d;
                    }
                }
                if let Some(st) = &mut self.stage {
                    st.solve(&mut self.fs, d);
                }
                self.u[i * n..(i + 1) * n].copy_from_slice(&self.fs);
            }
            self.c.stats.rhs_calls += (s - 1) as u64;
            self.x_new.copy_from_slice(&self.c.x);
            self.err.fill(0.0);
            for i in 0..s {
                let ui = &self.u[i * n..(i + 1) * n];
                let (m, me) = (self.m[i], self.m_err[i]);
                for ((x, e), u) in self.x_new.iter_mut().zip(self.err.iter_mut()).zip(ui) {
                    *x += m * u;
                    *e += me * u;
                }
            }
            let finite = self.x_new.iter().all(|v| v.is_finite());
            if self.c.fixed_step > 0.0 {
                if !finite {
                    return Err(Error::Simulation {
                        t,
                        reason: format!(
                            "{}: state not finite with fixed step {h:.3e} s",
                            self.tab.name
                        ),
                    });
                }
                self.finish(h, lands, t_stop, 1.0);
                return Ok(());
            }
            if finite && self.filter_error {
                // (I − γhW)⁻¹ = d·(dI − W)⁻¹ with d = 1/(γh).
                if let Some(st) = &mut self.stage {
                    st.solve(&mut self.err, d);
                }
                self.err.iter_mut().for_each(|e| *e *= d);
            }
            let errn = if finite {
                error_norm(&self.err, &self.c.x, &self.x_new, self.c.rtol, self.c.atol)
            } else {
                f64::NAN
            };
            let (ok, fac) = self.c.ctrl.factor(errn);
            if ok {
                self.finish(h, lands, t_stop, fac);
                return Ok(());
            }
            self.c.non_finite = !finite;
            self.c.h = h * fac;
            self.c.stats.rejected += 1;
            if self.jac_age != Some(0) {
                self.refresh_jacobian(sys);
            }
        }
    }

    /// Accepts the step; f at its end is left to the next step or to `ensure_dense`.
    fn finish(&mut self, h: f64, lands: bool, t_stop: f64, fac: f64) {
        self.c.accept(h, lands, t_stop, &mut self.x_new);
        self.h_last = h;
        let keep = self.lu_h() == h && (KEEP_LOW..=KEEP_H).contains(&fac);
        self.c.h = if keep { h } else { h * fac };
        std::mem::swap(&mut self.fx, &mut self.f_prev);
        self.fx_valid = false;
        self.dense_ready = false;
        self.jac_age = self.jac_age.map(|a| a + 1);
    }

    /// Computes f at the end of the last step if it is not there yet (one RHS call), so that
    /// [`interpolate`](Self::interpolate) is valid; call it before the inputs change.
    pub fn ensure_dense<Sy: OdeSystem + ?Sized>(&mut self, sys: &Sy) {
        if !self.dense_ready && self.c.t != self.c.t_prev {
            sys.rhs(self.c.t, &self.c.x, &mut self.fx);
            self.c.stats.rhs_calls += 1;
            self.fx_valid = true;
            self.dense_ready = true;
        }
    }

    /// Whether [`interpolate`](Self::interpolate) is valid inside the last step.
    pub fn dense_ready(&self) -> bool {
        self.dense_ready || self.c.t == self.c.t_prev || self.h_last == 0.0
    }

    /// The dense-output state at t in the last accepted step [t_prev, t] (after
    /// [`ensure_dense`](Self::ensure_dense); without it only t = t_prev and t = t_end are exact).
    pub fn interpolate(&self, t: f64, out: &mut [f64]) {
        if self.c.t == self.c.t_prev || self.h_last == 0.0 || t == self.c.t {
            out.copy_from_slice(&self.c.x);
            return;
        }
        if t == self.c.t_prev {
            out.copy_from_slice(&self.c.x_prev);
            return;
        }
        let h = self.h_last;
        let s = (t - self.c.t_prev) / h;
        let h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s);
        let h10 = s * (1.0 - s) * (1.0 - s) * h;
        let h01 = s * s * (3.0 - 2.0 * s);
        let h11 = s * s * (s - 1.0) * h;
        let ends = self
            .c
            .x_prev
            .iter()
            .zip(&self.f_prev)
            .zip(self.c.x.iter().zip(&self.fx));
        for (o, ((x0, f0), (x1, f1))) in out.iter_mut().zip(ends) {
            *o = h00 * x0 + h10 * f0 + h01 * x1 + h11 * f1;
        }
    }
}
