//! Dryden turbulence as a time series seen by one body: a streaming generator whose height
//! and speed may change every step, and [`turbulence_series`] for a fixed height and speed.

use super::dryden::{DrydenParams, DrydenState, DrydenStep};
use crate::error::{Error, Result, check_positive, check_range};
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha12Rng;

/// Largest number of samples [`turbulence_series`] returns.
pub const MAX_SERIES_SAMPLES: usize = 50_000_000;

/// One body's Dryden turbulence, advanced step by step (ChaCha12 stream 0 of `seed`).
///
/// Each [`advance`](Self::advance) applies the exact transition for the current height and
/// speed, so variance and spectrum stay right while they change (docs/wind.md).
#[derive(Debug, Clone)]
pub struct DrydenTurbulence {
    state: DrydenState,
    rng: ChaCha12Rng,
    w20: f64,
}

impl DrydenTurbulence {
    /// A stationary start for the reference wind `w20` [m/s] and `seed`.
    pub fn new(w20: f64, seed: u64) -> Result<Self> {
        check_range("w20", w20, 0.0, 60.0)?;
        let mut rng = ChaCha12Rng::seed_from_u64(seed);
        let state = DrydenState::stationary(&mut rng);
        Ok(Self { state, rng, w20 })
    }

    /// Advances by `dt` [s] ≥ 0 at speed `speed` [m/s] ≥ 0 through the field at height `h`
    /// [m]. Zero distance (V = 0 or Δt = 0) leaves the gust unchanged (frozen field).
    pub fn advance(&mut self, h: f64, speed: f64, dt: f64) -> Result<()> {
        check_range("speed", speed, 0.0, f64::INFINITY)?;
        check_range("dt", dt, 0.0, f64::INFINITY)?;
        let step = DrydenStep::new(&DrydenParams::at(h, self.w20), speed, dt);
        self.state.advance(&step, &mut self.rng);
        Ok(())
    }

    /// The gust (u along the mean wind, v crosswind, w up) [m/s] at height `h` [m].
    pub fn gust(&self, h: f64) -> Vector3<f64> {
        let p = DrydenParams::at(h, self.w20);
        let [u, v, w] = self.state.normalised();
        Vector3::new(p.sigma_u * u, p.sigma_v * v, p.sigma_w * w)
    }
}

/// Samples t_k = k·Δt [s] and the gust components u, v, w [m/s].
#[derive(Debug, Clone, PartialEq)]
pub struct TurbulenceSeries {
    /// Time [s].
    pub t: Vec<f64>,
    /// Along the mean wind [m/s].
    pub u: Vec<f64>,
    /// Horizontal crosswind [m/s].
    pub v: Vec<f64>,
    /// Vertical [m/s].
    pub w: Vec<f64>,
}

/// Dryden turbulence at a fixed height `height` [m] and speed `speed` [m/s] through the
/// frozen field, sampled every `dt` [s] over `duration` [s] (floor(duration/dt) + 1 samples),
/// for the reference wind `w20` [m/s] and `seed`; the same samples as stepping a
/// [`DrydenTurbulence`] with the same arguments. `speed = 0` gives a constant (frozen) gust.
pub fn turbulence_series(
    w20: f64,
    height: f64,
    speed: f64,
    dt: f64,
    duration: f64,
    seed: u64,
) -> Result<TurbulenceSeries> {
    check_range("height", height, 0.0, 1e4)?;
    check_range("speed", speed, 0.0, 1000.0)?;
    check_positive("dt", dt, 100.0)?;
    check_range("duration", duration, 0.0, 1e9)?;
    let steps = (duration / dt * (1.0 + 1e-12)).floor();
    if steps >= MAX_SERIES_SAMPLES as f64 {
        return Err(Error::config(
            "duration",
            duration,
            format!("at most {MAX_SERIES_SAMPLES} time steps dt"),
        ));
    }
    let n = steps as usize + 1;
    let mut turb = DrydenTurbulence::new(w20, seed)?;
    let p = DrydenParams::at(height, w20);
    let step = DrydenStep::new(&p, speed, dt);
    let mut out = TurbulenceSeries {
        t: Vec::with_capacity(n),
        u: Vec::with_capacity(n),
        v: Vec::with_capacity(n),
        w: Vec::with_capacity(n),
    };
    for k in 0..n {
        if k > 0 {
            turb.state.advance(&step, &mut turb.rng);
        }
        let [u, v, w] = turb.state.normalised();
        out.t.push(k as f64 * dt);
        out.u.push(p.sigma_u * u);
        out.v.push(p.sigma_v * v);
        out.w.push(p.sigma_w * w);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_reproduces_bits_and_stepping_matches_the_series() {
        let a = turbulence_series(7.717, 30.48, 50.0, 0.01, 20.0, 42).unwrap();
        let b = turbulence_series(7.717, 30.48, 50.0, 0.01, 20.0, 42).unwrap();
        let c = turbulence_series(7.717, 30.48, 50.0, 0.01, 20.0, 43).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.t.len(), 2001);
        assert_ne!(a.u, c.u);
        let mut turb = DrydenTurbulence::new(7.717, 42).unwrap();
        for k in 0..a.t.len() {
            if k > 0 {
                turb.advance(30.48, 50.0, 0.01).unwrap();
            }
            let g = turb.gust(30.48);
            assert_eq!([g.x, g.y, g.z], [a.u[k], a.v[k], a.w[k]]);
        }
    }

    #[test]
    fn degenerate_inputs_give_finite_output_or_a_named_error() {
        // h = 0 (10 ft parameters), V = 0 and Δt = 0 (frozen gust): finite, no NaN.
        let s = turbulence_series(5.0, 0.0, 0.0, 0.1, 1.0, 1).unwrap();
        assert!(s.u.iter().chain(&s.v).chain(&s.w).all(|x| x.is_finite()));
        assert!(s.u.iter().all(|&x| x == s.u[0]) && s.w.iter().all(|&x| x == s.w[0]));
        let mut turb = DrydenTurbulence::new(5.0, 1).unwrap();
        let before = turb.gust(0.0);
        turb.advance(0.0, 3.0, 0.0).unwrap();
        assert_eq!(turb.gust(0.0), before);
        let field = |r: Result<TurbulenceSeries>| match r {
            Err(Error::Config { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        assert_eq!(field(turbulence_series(5.0, 10.0, 10.0, 0.0, 1.0, 1)), "dt");
        assert_eq!(
            field(turbulence_series(5.0, 10.0, -1.0, 0.1, 1.0, 1)),
            "speed"
        );
        assert_eq!(
            field(turbulence_series(f64::NAN, 10.0, 1.0, 0.1, 1.0, 1)),
            "w20"
        );
        assert!(turb.advance(10.0, f64::NAN, 0.1).is_err());
    }

    #[test]
    fn variance_stays_right_while_height_and_speed_change() {
        // A body climbing 3 → 150 m and back while its speed varies 2-30 m/s: the gust divided
        // by the local σ must have unit variance. Samples every 0.05 s over 4000 s, decimated
        // to every 2 s (lag ≥ 0.5 L_w/V at the worst point); ~2000 weakly correlated samples
        // of u whose correlation time is up to ~20 s give a relative standard error of the
        // variance of about sqrt(2·20/4000) = 0.1 for u, so the bound is 4 × that = 0.4 for
        // u and 0.25 for v, w (shorter correlation).
        let mut turb = DrydenTurbulence::new(8.0, 7).unwrap();
        let (dt, n) = (0.05, 80_000);
        let mut sums = [0.0f64; 3];
        let mut count = 0.0;
        for k in 0..n {
            let phase = k as f64 / n as f64 * std::f64::consts::TAU * 5.0;
            let h = 3.0 + 147.0 * 0.5 * (1.0 - phase.cos());
            let speed = 16.0 + 14.0 * (1.7 * phase).sin();
            turb.advance(h, speed, dt).unwrap();
            if k % 40 == 0 {
                let p = DrydenParams::at(h, 8.0);
                let g = turb.gust(h);
                sums[0] += (g.x / p.sigma_u).powi(2);
                sums[1] += (g.y / p.sigma_v).powi(2);
                sums[2] += (g.z / p.sigma_w).powi(2);
                count += 1.0;
            }
        }
        let var = sums.map(|s| s / count);
        assert!((var[0] - 1.0).abs() < 0.4, "{var:?}");
        assert!(
            (var[1] - 1.0).abs() < 0.25 && (var[2] - 1.0).abs() < 0.25,
            "{var:?}"
        );
    }
}
