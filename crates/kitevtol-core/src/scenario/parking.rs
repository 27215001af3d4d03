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

/// Tracks the elevation over a sliding window, with its smallest and largest values kept by
/// monotonic queues (the window holds 400 samples at 20 Hz; a scan of it at every sample was
/// 0.6 % of a default assisted launch's instructions).
#[derive(Debug, Clone, Default)]
pub struct ParkingMonitor {
    /// Times of the samples in the window [s].
    times: VecDeque<f64>,
    /// The samples that are the smallest of all later ones, elevation increasing.
    lows: VecDeque<(f64, f64)>,
    /// The samples that are the largest of all later ones, elevation decreasing.
    highs: VecDeque<(f64, f64)>,
}

impl ParkingMonitor {
    /// Takes the elevation `beta` [rad] at `t` [s]; returns whether the kite has been parked
    /// over the whole window.
    pub fn parked(&mut self, t: f64, beta: f64) -> bool {
        self.times.push_back(t);
        while self.lows.back().is_some_and(|&(_, b)| b >= beta) {
            self.lows.pop_back();
        }
        self.lows.push_back((t, beta));
        while self.highs.back().is_some_and(|&(_, b)| b <= beta) {
            self.highs.pop_back();
        }
        self.highs.push_back((t, beta));
        while self
            .times
            .front()
            .is_some_and(|&t0| t - t0 > PARKING_WINDOW)
        {
            self.times.pop_front();
        }
        let start = self.times.front().copied().unwrap_or(t);
        for queue in [&mut self.lows, &mut self.highs] {
            while queue.front().is_some_and(|&(t0, _)| t0 < start) {
                queue.pop_front();
            }
        }
        if t - start < PARKING_WINDOW - 1e-9 {
            return false;
        }
        let (lo, hi) = (self.lows[0].1, self.highs[0].1);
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

    /// The monotonic queues give the range of a scan of the window, sample by sample, on an
    /// elevation swinging by a growing amplitude (parked at first, then not), with repeated
    /// values.
    #[test]
    fn range_is_that_of_a_scan_of_the_window() {
        let mut m = ParkingMonitor::default();
        let mut window: VecDeque<(f64, f64)> = VecDeque::new();
        let mut verdicts = [0; 2];
        for k in 0..4000 {
            let t = k as f64 * 0.05;
            let swing = 0.05 + 0.3 * k as f64 / 4000.0;
            let beta = 1.0 + swing * (0.013 * k as f64).sin() + 0.01 * (k * 37 % 3) as f64;
            window.push_back((t, beta));
            while window
                .front()
                .is_some_and(|&(t0, _)| t - t0 > PARKING_WINDOW)
            {
                window.pop_front();
            }
            let full = t - window[0].0 >= PARKING_WINDOW - 1e-9;
            let lo = window.iter().map(|s| s.1).fold(f64::INFINITY, f64::min);
            let hi = window.iter().map(|s| s.1).fold(f64::NEG_INFINITY, f64::max);
            let parked = m.parked(t, beta);
            assert_eq!(parked, full && hi - lo <= PARKING_TOLERANCE, "{t}");
            if full {
                assert_eq!((m.lows[0].1, m.highs[0].1), (lo, hi), "{t}");
                verdicts[parked as usize] += 1;
            }
        }
        assert!(verdicts[0] > 100 && verdicts[1] > 100, "{verdicts:?}");
    }
}
