//! Explicit embedded Runge-Kutta schemes (any FSAL [`ExplicitTableau`]) with dense output.

use super::OdeSystem;
use super::options::IntegratorOptions;
use super::step_control::{error_norm, initial_step};
use super::stepper::Common;
use super::tableau::ExplicitTableau;
use crate::error::{Error, Result};

/// An explicit Runge-Kutta integrator; all work arrays are allocated once here.
#[derive(Debug, Clone)]
pub(crate) struct ExplicitRk {
    tab: &'static ExplicitTableau,
    pub c: Common,
    /// Stage derivatives, stage i at `k[i·n..(i+1)·n]`.
    k: Vec<f64>,
    xs: Vec<f64>,
    x_new: Vec<f64>,
    err: Vec<f64>,
    /// Size of the last accepted step (for dense output).
    h_last: f64,
    /// State of `k[0]`: `Fresh` = f(t, x); `InLast` = f(t, x) is the last stage; `Stale`.
    k0: K0,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum K0 {
    Fresh,
    InLast,
    Stale,
}

impl ExplicitRk {
    pub fn new(tab: &'static ExplicitTableau, n: usize, o: &IntegratorOptions) -> Self {
        let s = tab.c.len();
        ExplicitRk {
            tab,
            c: Common::new(n, o, tab.order_err),
            k: vec![0.0; s * n],
            xs: vec![0.0; n],
            x_new: vec![0.0; n],
            err: vec![0.0; n],
            h_last: 0.0,
            k0: K0::Stale,
        }
    }

    /// Forgets f(t, x) (the inputs of the system changed) and the controller history.
    pub fn invalidate(&mut self) {
        self.k0 = K0::Stale;
        self.c.ctrl.reset();
    }

    /// Takes one accepted step towards `t_stop` (> t), never beyond it.
    pub fn step<S: OdeSystem + ?Sized>(&mut self, sys: &S, t_stop: f64) -> Result<()> {
        let n = self.c.x.len();
        let s = self.tab.c.len();
        match self.k0 {
            K0::Fresh => {}
            K0::InLast => self.k.copy_within((s - 1) * n..s * n, 0),
            K0::Stale => {
                sys.rhs(self.c.t, &self.c.x, &mut self.k[..n]);
                self.c.stats.rhs_calls += 1;
            }
        }
        self.k0 = K0::Fresh;
        if self.c.h == 0.0 {
            self.c.h = if self.c.h_init > 0.0 {
                self.c.h_init
            } else {
                self.c.stats.rhs_calls += 1;
                initial_step(
                    sys,
                    self.c.t,
                    &self.c.x,
                    &self.k[..n],
                    self.tab.order,
                    self.c.rtol,
                    self.c.atol,
                    self.c.h_max,
                    &mut self.c.scratch,
                )
            };
        }
        loop {
            let (h, lands) = self.c.step_size(t_stop, self.tab.name)?;
            let t = self.c.t;
            for i in 1..s {
                let target = if i == s - 1 {
                    &mut self.x_new
                } else {
                    &mut self.xs
                };
                target.copy_from_slice(&self.c.x);
                for (j, &a) in self.tab.a[i].iter().enumerate() {
                    if a != 0.0 {
                        let kj = &self.k[j * n..(j + 1) * n];
                        for (x, k) in target.iter_mut().zip(kj) {
                            *x += h * a * k;
                        }
                    }
                }
                let ti = if i == s - 1 && lands {
                    t_stop
                } else {
                    t + self.tab.c[i] * h
                };
                sys.rhs(ti, target, &mut self.k[i * n..(i + 1) * n]);
            }
            self.c.stats.rhs_calls += (s - 1) as u64;
            let errn = if self.c.fixed_step > 0.0 {
                0.0
            } else {
                self.err.fill(0.0);
                for (j, &e) in self.tab.e.iter().enumerate() {
                    let kj = &self.k[j * n..(j + 1) * n];
                    for (x, k) in self.err.iter_mut().zip(kj) {
                        *x += h * e * k;
                    }
                }
                error_norm(&self.err, &self.c.x, &self.x_new, self.c.rtol, self.c.atol)
            };
            let finite = self.x_new.iter().all(|v| v.is_finite())
                && self.k[(s - 1) * n..].iter().all(|v| v.is_finite());
            if self.c.fixed_step > 0.0 && !finite {
                return Err(Error::Simulation {
                    t,
                    reason: format!(
                        "{}: state not finite with fixed step {h:.3e} s",
                        self.tab.name
                    ),
                });
            }
            let (ok, fac) = self.c.ctrl.factor(if finite { errn } else { f64::NAN });
            if ok {
                self.c.accept(h, lands, t_stop, &mut self.x_new);
                self.h_last = h;
                self.c.h = h * fac;
                self.k0 = K0::InLast;
                return Ok(());
            }
            self.c.non_finite = !finite;
            self.c.h = h * fac;
            self.c.stats.rejected += 1;
        }
    }

    /// The dense-output state at t in the last accepted step [t_prev, t].
    pub fn interpolate(&self, t: f64, out: &mut [f64]) {
        let n = self.c.x.len();
        if self.c.t == self.c.t_prev || self.h_last == 0.0 {
            out.copy_from_slice(&self.c.x);
            return;
        }
        let theta = (t - self.c.t_prev) / self.h_last;
        out.copy_from_slice(&self.c.x_prev);
        for (i, p) in self.tab.p.iter().enumerate() {
            let mut w = 0.0;
            let mut th = theta;
            for &pij in p.iter() {
                w += pij * th;
                th *= theta;
            }
            if w != 0.0 {
                let ki = &self.k[i * n..(i + 1) * n];
                for (o, k) in out.iter_mut().zip(ki) {
                    *o += self.h_last * w * k;
                }
            }
        }
    }
}
