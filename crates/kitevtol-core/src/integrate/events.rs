//! Events: scalar functions g(t, x) whose sign changes are detected after every step and
//! located on the dense output by the Illinois variant of regula falsi.

/// Which sign changes of g count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// g goes from < 0 to ≥ 0.
    Rising,
    /// g goes from > 0 to ≤ 0.
    Falling,
    /// Either.
    Either,
}

impl Direction {
    /// Whether g going from `ga` to `gb` is a crossing in this direction.
    fn crossed(self, ga: f64, gb: f64) -> bool {
        let rising = ga < 0.0 && gb >= 0.0;
        let falling = ga > 0.0 && gb <= 0.0;
        match self {
            Direction::Rising => rising,
            Direction::Falling => falling,
            Direction::Either => rising || falling,
        }
    }
}

/// The event function type: g(t, x), an event where it changes sign.
pub type EventFn = dyn Fn(f64, &[f64]) -> f64 + Send + Sync;

/// One event: a function g(t, x), a direction and whether it stops the integration.
pub struct Event {
    /// Name, for logs and results (e.g. `touchdown`).
    pub name: String,
    /// g(t, x); its root is the event.
    pub g: Box<EventFn>,
    /// Which sign changes count.
    pub direction: Direction,
    /// Stop the integration at the event (the state is set to the event point).
    pub terminal: bool,
}

impl std::fmt::Debug for Event {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Event")
            .field("name", &self.name)
            .field("direction", &self.direction)
            .field("terminal", &self.terminal)
            .finish()
    }
}

impl Event {
    /// An event named `name` at the roots of `g` in `direction`, terminal or not.
    pub fn new(
        name: impl Into<String>,
        direction: Direction,
        terminal: bool,
        g: impl Fn(f64, &[f64]) -> f64 + Send + Sync + 'static,
    ) -> Self {
        Event {
            name: name.into(),
            g: Box::new(g),
            direction,
            terminal,
        }
    }
}

/// An event that happened: which one (index into the [`Events`] list) and when [s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventHit {
    /// Index of the event in the list.
    pub index: usize,
    /// Time of the event [s], within `event_tol` after the root.
    pub t: f64,
}

/// A set of events with the memory of their last values and a log of the non-terminal hits.
#[derive(Debug, Default)]
pub struct Events {
    list: Vec<Event>,
    g_prev: Vec<f64>,
    /// g at the end of the step just taken, from [`crosses`](Self::crosses).
    g_next: Vec<f64>,
    armed: bool,
    /// Every event hit so far (terminal and non-terminal), in time order.
    pub log: Vec<EventHit>,
}

impl Events {
    /// No events.
    pub fn none() -> Self {
        Events::default()
    }

    /// The given events.
    pub fn new(list: Vec<Event>) -> Self {
        let k = list.len();
        Events {
            list,
            g_prev: vec![0.0; k],
            g_next: vec![0.0; k],
            armed: false,
            log: Vec::new(),
        }
    }

    /// The events.
    pub fn list(&self) -> &[Event] {
        &self.list
    }

    /// Whether there are no events.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// Evaluates every g at (t, x) as the reference for the next sign check.
    pub(crate) fn arm(&mut self, t: f64, x: &[f64]) {
        for (e, g) in self.list.iter().zip(self.g_prev.iter_mut()) {
            *g = (e.g)(t, x);
        }
        self.armed = true;
    }

    pub(crate) fn is_armed(&self) -> bool {
        self.armed
    }

    pub(crate) fn disarm(&mut self) {
        self.armed = false;
    }

    /// Evaluates every g at the end (t1, x1) of a step and tells whether any changed sign (in
    /// its direction) since the last reference, i.e. whether [`check`](Self::check), which
    /// must follow for the same step, will need the dense output.
    pub(crate) fn crosses(&mut self, t1: f64, x1: &[f64]) -> bool {
        let mut any = false;
        for ((e, g), &ga) in self.list.iter().zip(&mut self.g_next).zip(&self.g_prev) {
            *g = (e.g)(t1, x1);
            any |= e.direction.crossed(ga, *g);
        }
        any
    }

    /// After a step [t0, t1] whose end values g were taken by [`crosses`](Self::crosses): the
    /// earliest terminal hit (if any) and the non-terminal hits up to it, pushed to the log in
    /// time order. `interp(t, out)` is the dense output of the step; `buf` a work vector of the
    /// state's length.
    pub(crate) fn check(
        &mut self,
        t0: f64,
        t1: f64,
        tol: f64,
        interp: &dyn Fn(f64, &mut [f64]),
        buf: &mut [f64],
    ) -> Option<EventHit> {
        let first_log = self.log.len();
        let mut terminal: Option<EventHit> = None;
        for (index, e) in self.list.iter().enumerate() {
            let (ga, gb) = (self.g_prev[index], self.g_next[index]);
            self.g_prev[index] = gb;
            if !e.direction.crossed(ga, gb) {
                continue;
            }
            let t = illinois(
                &mut |t| {
                    interp(t, buf);
                    (e.g)(t, buf)
                },
                t0,
                ga,
                t1,
                gb,
                tol,
            );
            let hit = EventHit { index, t };
            if e.terminal {
                if terminal.is_none_or(|h| t < h.t) {
                    terminal = Some(hit);
                }
            } else {
                self.log.push(hit);
            }
        }
        if let Some(term) = terminal {
            let mut i = first_log;
            while i < self.log.len() {
                if self.log[i].t > term.t {
                    self.log.swap_remove(i);
                } else {
                    i += 1;
                }
            }
            self.log.push(term);
        }
        self.log[first_log..].sort_by(|a, b| a.t.total_cmp(&b.t));
        terminal
    }
}

/// A root of g in [a, b] with g(a)·g(b) ≤ 0 (g(b) on the far side), by the Illinois method
/// (Dowell and Jarratt 1971): regula falsi with the stale end's value halved. Returns a point
/// on the far side of the root, at most `tol` after it.
pub(crate) fn illinois(
    g: &mut dyn FnMut(f64) -> f64,
    mut a: f64,
    mut ga: f64,
    mut b: f64,
    mut gb: f64,
    tol: f64,
) -> f64 {
    let far_positive = if gb != 0.0 { gb > 0.0 } else { ga < 0.0 };
    let mut side = 0i8;
    for _ in 0..200 {
        if b - a <= tol {
            break;
        }
        let mut m = (a * gb - b * ga) / (gb - ga);
        if !(m > a && m < b) {
            m = 0.5 * (a + b);
        }
        let gm = g(m);
        if gm == 0.0 || (gm > 0.0) == far_positive {
            b = m;
            gb = gm;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        } else {
            a = m;
            ga = gm;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    /// cos has its root at π/2; Illinois converges to 1e-14 on the far side.
    #[test]
    fn illinois_finds_root_on_far_side() {
        let r = illinois(
            &mut |t: f64| t.cos(),
            1.0,
            1.0f64.cos(),
            2.0,
            2.0f64.cos(),
            1e-14,
        );
        assert!(r >= std::f64::consts::FRAC_PI_2 - 1e-15);
        assert!(r - std::f64::consts::FRAC_PI_2 <= 1e-13);
        assert!(r.cos() <= 0.0);
    }
}
