//! The events of a run, located to `integrator.event_tol` on the integrator's dense output
//! (`integrate/events.rs`) instead of being noticed at the next control sample:
//! - kite touchdown: the lowest of the KCU and the four kite points reaches z = 0 (terminal:
//!   the run ends with the outcome `kite_touchdown` at that time);
//! - minimal tether length: l_t = r_w θ_w falls to `min_tether_length` (terminal: the end of a
//!   reel-in);
//! - drum full: l_t rises to the drum's capacity `winch.drum_capacity` (terminal);
//! - link taut and link slack: the kite-drone distance crosses the link's rest length l_s
//!   upwards or downwards (logged, eq. 16-19).

use crate::integrate::{Direction, Event, Events};
use crate::model::state::StateLayout;

/// Index of the kite-touchdown event in [`run_events`].
pub const KITE_TOUCHDOWN: usize = 0;
/// Index of the minimal-tether-length event in [`run_events`].
pub const MIN_TETHER_LENGTH: usize = 1;
/// Index of the drum-full event in [`run_events`].
pub const DRUM_FULL: usize = 2;

/// The events of a run of the plant with layout `lay`, drum radius r_w [m], link rest length
/// l_s [m], minimal tether length [m] and drum capacity [m].
pub fn run_events(
    lay: StateLayout,
    drum_radius: f64,
    link_length: f64,
    min_tether_length: f64,
    drum_capacity: f64,
) -> Events {
    let lowest_kite_point = move |_t: f64, x: &[f64]| {
        (lay.kcu()..lay.drone())
            .map(|i| x[lay.pos(i) + 2])
            .fold(f64::INFINITY, f64::min)
    };
    let link_elongation = move |_t: f64, x: &[f64]| {
        let (b, d) = (lay.pos(lay.top()), lay.pos(lay.drone()));
        let dist =
            ((x[d] - x[b]).powi(2) + (x[d + 1] - x[b + 1]).powi(2) + (x[d + 2] - x[b + 2]).powi(2))
                .sqrt();
        dist - link_length
    };
    Events::new(vec![
        Event::new(
            "kite touchdown",
            Direction::Falling,
            true,
            lowest_kite_point,
        ),
        Event::new(
            "minimal tether length",
            Direction::Falling,
            true,
            move |_t, x| drum_radius * x[lay.theta()] - min_tether_length,
        ),
        Event::new("drum full", Direction::Rising, true, move |_t, x| {
            drum_radius * x[lay.theta()] - drum_capacity
        }),
        Event::new("link taut", Direction::Rising, false, link_elongation),
        Event::new("link slack", Direction::Falling, false, link_elongation),
    ])
}
