//! State and step-size logic shared by every scheme: the current point, the previous point
//! for dense output, the proposed step and the counters.

use super::options::IntegratorOptions;
use super::step_control::PiController;
use crate::error::{Error, Result};

/// Work counters of an integrator since its creation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Calls of `OdeSystem::rhs`, including those of finite-difference Jacobians.
    pub rhs_calls: u64,
    /// Jacobian evaluations.
    pub jacobians: u64,
    /// LU factorisations.
    pub factorizations: u64,
    /// Those of them done by the pivoting dense LU and successful: all of them for a system
    /// without 3-D point structure (n_q = 0 or not a multiple of 3), else only where the
    /// block LU refused.
    pub dense_factorizations: u64,
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected steps.
    pub rejected: u64,
}

/// The part of an integrator that does not depend on the scheme.
#[derive(Debug, Clone)]
pub(crate) struct Common {
    pub t: f64,
    pub x: Vec<f64>,
    pub t_prev: f64,
    pub x_prev: Vec<f64>,
    /// Work space of 2n numbers (starting step, finite differences).
    pub scratch: Vec<f64>,
    /// Step to try next [s]; 0 until chosen.
    pub h: f64,
    pub ctrl: PiController,
    pub stats: Stats,
    pub rtol: f64,
    pub atol: f64,
    pub h_max: f64,
    pub h_min: f64,
    pub h_init: f64,
    pub fixed_step: f64,
    /// The last rejection was caused by a non-finite error (state or derivative).
    pub non_finite: bool,
}

/// Below this many steps to the stop time, the steps are made equal so the last one lands on
/// it without a sliver step (and the stiff method can keep its factorisation).
const EQUALISE_STEPS: f64 = 4.0;

impl Common {
    pub fn new(n: usize, o: &IntegratorOptions, order_err: u32) -> Self {
        Common {
            t: 0.0,
            x: vec![0.0; n],
            t_prev: 0.0,
            x_prev: vec![0.0; n],
            scratch: vec![0.0; 2 * n],
            h: 0.0,
            ctrl: PiController::new(order_err),
            stats: Stats::default(),
            rtol: o.rtol,
            atol: o.atol,
            h_max: o.h_max,
            h_min: o.h_min,
            h_init: o.h_init,
            fixed_step: o.fixed_step,
            non_finite: false,
        }
    }

    /// The step to try now towards `t_stop` (> t) and whether it lands exactly on `t_stop`.
    /// Errors when the step has collapsed below `h_min` or the resolution of t.
    pub fn step_size(&self, t_stop: f64, method: &str) -> Result<(f64, bool)> {
        let rest = t_stop - self.t;
        let mut h = if self.fixed_step > 0.0 {
            self.fixed_step
        } else {
            self.h.min(self.h_max)
        };
        let tiny = 16.0 * f64::EPSILON * self.t.abs().max(1e-300);
        if self.fixed_step == 0.0 && (h < self.h_min || h <= tiny) && h < rest {
            let why = if self.non_finite {
                "the state or its derivative is not finite"
            } else {
                "the error estimate stays above the tolerance"
            };
            return Err(Error::Simulation {
                t: self.t,
                reason: format!("{method}: step size collapsed to {h:.3e} s ({why})"),
            });
        }
        if h >= rest * (1.0 - 1e-12) {
            return Ok((rest, true));
        }
        // The tolerance keeps n stable when h was itself rest/n up to rounding.
        let steps = (rest / h * (1.0 - 1e-9)).ceil();
        if steps <= EQUALISE_STEPS {
            h = rest / steps;
        }
        Ok((h, false))
    }

    /// Records an accepted step of size `h` ending at `x_new` (swapped in).
    pub fn accept(&mut self, h: f64, lands: bool, t_stop: f64, x_new: &mut Vec<f64>) {
        self.t_prev = self.t;
        self.t = if lands { t_stop } else { self.t + h };
        std::mem::swap(&mut self.x_prev, &mut self.x);
        std::mem::swap(&mut self.x, x_new);
        self.stats.accepted += 1;
        self.non_finite = false;
    }

    /// Moves the state to (t, x) without a step: after an event or a reset.
    pub fn set_state(&mut self, t: f64, x: &[f64]) {
        self.t = t;
        self.t_prev = t;
        self.x.copy_from_slice(x);
        self.x_prev.copy_from_slice(x);
        self.ctrl.reset();
    }
}
