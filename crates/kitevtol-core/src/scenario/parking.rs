//! When is a kite parked: over the last [`PARKING_WINDOW`] its elevation stayed within a band
//! of [`PARKING_TOLERANCE`] on a held tether. In turbulence the parked kite keeps moving with
//! the gusts, and near the edge of its envelope (the assisted launch's release in
//! W20 = 5 m/s) it swings by ±10° in elevation with a period of about a minute, so the band
//! is that of a kite holding its place in the sky, not of a static equilibrium.

use std::collections::VecDeque;

/// Elevation window of the parking criterion [s] (choice: 20 s).
pub const PARKING_WINDOW: f64 = 20.0;
/// Largest elevation range over the window [rad] (choice: 25°).
pub const PARKING_TOLERANCE: f64 = 25.0 * std::f64::consts::PI / 180.0;

/// Tracks the elevation over a sliding window.
#[derive(Debug, Clone, Default)]
pub struct ParkingMonitor {
    samples: VecDeque<(f64, f64)>,
}

impl ParkingMonitor {
    /// Takes the elevation `beta` [rad] at `t` [s]; returns whether the kite has been parked
    /// over the whole window.
    pub fn parked(&mut self, t: f64, beta: f64) -> bool {
        self.samples.push_back((t, beta));
        while let Some(&(t0, _)) = self.samples.front() {
            if t - t0 > PARKING_WINDOW {
                self.samples.pop_front();
            } else {
                break;
            }
        }
        let span =
            self.samples.back().map_or(0.0, |b| b.0) - self.samples.front().map_or(0.0, |f| f.0);
        if span < PARKING_WINDOW - 1e-9 {
            return false;
        }
        let (lo, hi) = self
            .samples
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &(_, b)| {
                (lo.min(b), hi.max(b))
            });
        hi - lo <= PARKING_TOLERANCE
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parked_only_after_a_quiet_window() {
        let mut m = ParkingMonitor::default();
        let dt = 0.1;
        let w = PARKING_WINDOW;
        // A still kite for less than a whole window: not yet parked.
        let n = (w / dt).round() as usize;
        for k in 0..n {
            assert!(!m.parked(k as f64 * dt, 1.2));
        }
        assert!(m.parked(w, 1.2 + 0.5 * PARKING_TOLERANCE));
        // A swing larger than the band unparks it until it has left the window.
        assert!(!m.parked(w + 0.1, 1.2 + 1.5 * PARKING_TOLERANCE));
        let mut t = w + 0.1;
        while t < 2.0 * w + 0.05 {
            t += dt;
            assert!(!m.parked(t, 1.2), "{t}");
        }
        assert!(m.parked(2.0 * w + 0.2, 1.2));
    }
}
