//! The driver: one [`Integrator`] for every method, stepping to a target time with events
//! (for a control loop with zero-order-hold inputs), and [`integrate`] for output on a grid.

use super::OdeSystem;
use super::events::{EventHit, Events};
use super::explicit::ExplicitRk;
use super::options::{IntegratorOptions, Method};
use super::rosenbrock::RosenbrockW;
use super::rosenbrock_tableau::{RODAS4P, RODAS5P, ROS34PRW, ROS34PW2};
use super::stepper::{Common, Stats};
use super::tableau::{BOGACKI_SHAMPINE3, DOPRI5};
use crate::error::{Error, Result};

#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
enum Scheme {
    Explicit(ExplicitRk),
    Rosenbrock(RosenbrockW),
}

/// A callback after every step of [`Integrator::advance_observed`].
type Observer<'a> = &'a mut dyn FnMut(&Integrator, f64);

/// Why [`Integrator::advance_to`] returned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stop {
    /// The target time was reached exactly.
    Reached,
    /// A terminal event fired; the integrator's state is the event point.
    Event(EventHit),
}

/// An ODE integrator for systems of a fixed dimension; all work arrays are allocated in
/// [`Integrator::new`], none per step.
#[derive(Debug, Clone)]
pub struct Integrator {
    scheme: Scheme,
    options: IntegratorOptions,
    buf: Vec<f64>,
}

impl Integrator {
    /// An integrator for systems of dimension `dim` with validated `options`, at t = 0, x = 0.
    pub fn new(options: &IntegratorOptions, dim: usize) -> Result<Self> {
        options.validate()?;
        if dim == 0 {
            return Err(Error::config("integrator.dim", 0, ">= 1"));
        }
        let scheme = match options.method {
            Method::Dopri5 => Scheme::Explicit(ExplicitRk::new(&DOPRI5, dim, options)),
            Method::BogackiShampine3 => {
                Scheme::Explicit(ExplicitRk::new(&BOGACKI_SHAMPINE3, dim, options))
            }
            Method::Ros34pw2 => Scheme::Rosenbrock(RosenbrockW::new(&ROS34PW2, dim, options)),
            Method::Ros34prw => Scheme::Rosenbrock(RosenbrockW::new(&ROS34PRW, dim, options)),
            Method::Rodas4p => Scheme::Rosenbrock(RosenbrockW::new(&RODAS4P, dim, options)),
            Method::Rodas5p => Scheme::Rosenbrock(RosenbrockW::new(&RODAS5P, dim, options)),
        };
        Ok(Integrator {
            scheme,
            options: options.clone(),
            buf: vec![0.0; dim],
        })
    }

    fn common(&self) -> &Common {
        match &self.scheme {
            Scheme::Explicit(s) => &s.c,
            Scheme::Rosenbrock(s) => &s.c,
        }
    }

    fn common_mut(&mut self) -> &mut Common {
        match &mut self.scheme {
            Scheme::Explicit(s) => &mut s.c,
            Scheme::Rosenbrock(s) => &mut s.c,
        }
    }

    /// The options.
    pub fn options(&self) -> &IntegratorOptions {
        &self.options
    }

    /// Current time [s].
    pub fn t(&self) -> f64 {
        self.common().t
    }

    /// Current state.
    pub fn x(&self) -> &[f64] {
        &self.common().x
    }

    /// Work counters.
    pub fn stats(&self) -> Stats {
        self.common().stats
    }

    /// Sets the state to (t, x), forgetting cached derivatives, the Jacobian and the controller
    /// history (the step size is kept as a first guess). Events are re-armed at the next advance.
    pub fn reset(&mut self, t: f64, x: &[f64], events: &mut Events) -> Result<()> {
        let n = self.common().x.len();
        if x.len() != n {
            return Err(Error::config(
                "integrator.x0",
                format!("{} values", x.len()),
                format!("{n} values"),
            ));
        }
        if !t.is_finite() {
            return Err(Error::config("integrator.t0", t, "finite"));
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(Error::config(format!("integrator.x0[{i}]"), x[i], "finite"));
        }
        self.common_mut().set_state(t, x);
        match &mut self.scheme {
            Scheme::Explicit(s) => s.invalidate(),
            Scheme::Rosenbrock(s) => s.forget_jacobian(),
        }
        events.disarm();
        Ok(())
    }

    /// Tells the integrator that the system's inputs changed at the current time (zero-order
    /// hold): f(t, x) is recomputed at the next step (one RHS call) and the controller history
    /// restarts; step size and the stiff method's Jacobian are kept.
    pub fn inputs_changed(&mut self) {
        match &mut self.scheme {
            Scheme::Explicit(s) => s.invalidate(),
            Scheme::Rosenbrock(s) => s.invalidate(),
        }
    }

    /// Takes one accepted step towards `t_stop` (> t), never past it. Like
    /// [`advance_to`](Self::advance_to) it leaves the Rosenbrock methods without the dense output of the step.
    pub fn step<S: OdeSystem + ?Sized>(&mut self, sys: &S, t_stop: f64) -> Result<()> {
        match &mut self.scheme {
            Scheme::Explicit(s) => s.step(sys, t_stop),
            Scheme::Rosenbrock(s) => s.step(sys, t_stop),
        }
    }

    /// The dense-output state at t within the last step, into `out`. Inside an observer of
    /// [`advance_observed`](Self::advance_observed) any t of the step is valid (and the explicit
    /// methods always have it). After [`advance_to`](Self::advance_to) or
    /// [`step`](Self::step), the Rosenbrock methods keep no dense output (it saves one RHS call per control
    /// sample whose inputs change next): only the two ends of the last step are exact, and any
    /// other t is an error naming `integrator.interpolate.t`.
    pub fn interpolate(&self, t: f64, out: &mut [f64]) -> Result<()> {
        let c = self.common();
        let ready = match &self.scheme {
            Scheme::Explicit(_) => true,
            Scheme::Rosenbrock(s) => s.dense_ready(),
        };
        if !ready && t != c.t_prev && t != c.t {
            return Err(Error::config(
                "integrator.interpolate.t",
                t,
                format!(
                    "t_prev = {} or t = {} (no dense output kept by advance_to or step; \
                     use advance_observed)",
                    c.t_prev, c.t
                ),
            ));
        }
        self.dense(t, out);
        Ok(())
    }

    fn dense(&self, t: f64, out: &mut [f64]) {
        match &self.scheme {
            Scheme::Explicit(s) => s.interpolate(t, out),
            Scheme::Rosenbrock(s) => s.interpolate(t, out),
        }
    }

    /// Integrates to `t_target` (lands on it exactly) or to the first terminal event, whichever
    /// comes first. Non-terminal events are appended to `events.log`. The dense output of the
    /// steps is computed only where events need it (see [`interpolate`](Self::interpolate)).
    /// `sys` is the system of the last [`reset`](Self::reset) (its Jacobian is kept between
    /// calls).
    pub fn advance_to<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &S,
        t_target: f64,
        events: &mut Events,
    ) -> Result<Stop> {
        self.advance(sys, t_target, events, None)
    }

    /// As [`advance_to`](Self::advance_to), calling `observer(self, t_end)` after every step:
    /// [`interpolate`](Self::interpolate) is valid on [t_end of the previous call, t_end].
    pub fn advance_observed<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &S,
        t_target: f64,
        events: &mut Events,
        observer: &mut dyn FnMut(&Integrator, f64),
    ) -> Result<Stop> {
        self.advance(sys, t_target, events, Some(observer))
    }

    fn advance<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &S,
        t_target: f64,
        events: &mut Events,
        mut observer: Option<Observer<'_>>,
    ) -> Result<Stop> {
        if t_target.is_nan() || t_target < self.t() || !t_target.is_finite() {
            return Err(Error::config(
                "integrator.t_target",
                t_target,
                format!(">= t = {}", self.t()),
            ));
        }
        if sys.dim() != self.buf.len() {
            return Err(Error::config(
                "integrator.dim",
                sys.dim(),
                format!("{} (the integrator's)", self.buf.len()),
            ));
        }
        if !events.is_empty() && !events.is_armed() {
            events.arm(self.t(), self.x());
        }
        let start = self.stats();
        while self.t() < t_target {
            let s = self.stats();
            if s.accepted + s.rejected - start.accepted - start.rejected >= self.options.max_steps {
                return Err(Error::Simulation {
                    t: self.t(),
                    reason: format!(
                        "{} steps without reaching t = {t_target} (integrator.max_steps)",
                        self.options.max_steps
                    ),
                });
            }
            self.step(sys, t_target)?;
            // The dense output costs the stiff method one RHS call: only for an observer or
            // to locate an event that happened in this step.
            let crossed = !events.is_empty() && events.crosses(self.t(), self.x());
            if let (true, Scheme::Rosenbrock(s)) = (observer.is_some() || crossed, &mut self.scheme)
            {
                s.ensure_dense(sys);
            }
            if events.is_empty() {
                if let Some(obs) = observer.as_mut() {
                    obs(self, self.t());
                }
                continue;
            }
            let (t0, t1) = (self.common().t_prev, self.t());
            let mut buf = std::mem::take(&mut self.buf);
            let hit = {
                let me = &*self;
                events.check(
                    t0,
                    t1,
                    self.options.event_tol,
                    &|t, out| me.dense(t, out),
                    &mut buf,
                )
            };
            match hit {
                None => {
                    self.buf = buf;
                    if let Some(obs) = observer.as_mut() {
                        obs(self, t1);
                    }
                }
                Some(h) => {
                    if let Some(obs) = observer.as_mut() {
                        obs(self, h.t);
                    }
                    self.dense(h.t, &mut buf);
                    let moved = self.reset(h.t, &buf, events);
                    self.buf = buf;
                    moved?;
                    return Ok(Stop::Event(h));
                }
            }
        }
        Ok(Stop::Reached)
    }
}

/// A trajectory on a fixed time grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Sample times [s]: t0, t0 + dt, … and the final time (t_end or a terminal event).
    pub t: Vec<f64>,
    /// States, row-major: sample k at `x[k·dim..(k+1)·dim]`.
    pub x: Vec<f64>,
    /// Dimension of the state.
    pub dim: usize,
    /// Every event hit, in time order.
    pub events: Vec<EventHit>,
    /// Why the integration ended.
    pub stop: Stop,
    /// Work counters.
    pub stats: Stats,
}

impl Solution {
    /// State at sample k.
    pub fn state(&self, k: usize) -> &[f64] {
        &self.x[k * self.dim..(k + 1) * self.dim]
    }
}

/// Integrates ẋ = f(t, x) from (t0, x0) to t_end (or the first terminal event) with output
/// every `dt_out` seconds taken from the dense output (the steps do not land on the samples).
pub fn integrate<S: OdeSystem + ?Sized>(
    sys: &S,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    dt_out: f64,
    options: &IntegratorOptions,
    events: &mut Events,
) -> Result<Solution> {
    crate::error::check_positive("integrator.dt_out", dt_out, f64::INFINITY)?;
    if t_end.is_nan() || t_end <= t0 {
        return Err(Error::config(
            "integrator.t_end",
            t_end,
            format!("> t0 = {t0}"),
        ));
    }
    let n = sys.dim();
    let mut it = Integrator::new(options, n)?;
    it.reset(t0, x0, events)?;
    let mut t = vec![t0];
    let mut x = x0.to_vec();
    let mut k = 1u64;
    let mut out = vec![0.0; n];
    let stop = it.advance_observed(sys, t_end, events, &mut |me, t_valid| {
        loop {
            let ts = t0 + k as f64 * dt_out;
            if ts > t_valid || ts > t_end {
                break;
            }
            me.dense(ts, &mut out);
            t.push(ts);
            x.extend_from_slice(&out);
            k += 1;
        }
    })?;
    let t_last = it.t();
    if t.last().is_some_and(|&tl| tl < t_last) {
        t.push(t_last);
        x.extend_from_slice(it.x());
    }
    Ok(Solution {
        t,
        x,
        dim: n,
        events: events.log.clone(),
        stop,
        stats: it.stats(),
    })
}
