//! Tests of [`WindField`]: modes, reproducibility, the choice of V, spatial consistency and
//! the behaviour outside the generated span. The statistics of the processes themselves are
//! tested in `tests/test_wind_stats.py` (variance, Welch spectra, autocorrelation, Taylor).

use super::dryden::DrydenParams;
use super::shear::Shear;
use super::{Wind, WindField};
use crate::config::{FOOT, NearGround, WindConfig, WindProfile};
use crate::error::Error;
use nalgebra::Vector3;

fn config(w20: f64, seed: u64) -> WindConfig {
    WindConfig {
        w20,
        seed,
        ..WindConfig::default()
    }
}

fn at(x: f64, z: f64) -> Vector3<f64> {
    Vector3::new(x, 0.0, z)
}

/// Sample autocorrelation of `x` at lag `k` (mean removed).
fn autocorr(x: &[f64], k: usize) -> f64 {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    let c = |k: usize| {
        x.iter()
            .zip(&x[k..])
            .map(|(a, b)| (a - m) * (b - m))
            .sum::<f64>()
            / x.len() as f64
    };
    c(k) / c(0)
}

/// Bartlett's standard error of the sample autocorrelation at lag `k` for a process with
/// autocorrelation `rho(j)` and `n` samples.
fn bartlett_se(rho: impl Fn(i64) -> f64, k: i64, n: usize, horizon: i64) -> f64 {
    let rk = rho(k);
    let sum: f64 = (-horizon..=horizon)
        .map(|j| {
            let (rj, rjk, rjmk) = (rho(j), rho(j + k), rho(j - k));
            rj * rj + rjk * rjmk - 4.0 * rk * rj * rjmk + 2.0 * rk * rk * rj * rj
        })
        .sum();
    (sum / n as f64).sqrt()
}

#[test]
fn constant_and_shear_modes_without_turbulence_are_exact() {
    let uniform = WindConfig {
        profile: WindProfile::Uniform,
        turbulence: false,
        w20: 6.5,
        ..WindConfig::default()
    };
    let f = WindField::new(&uniform, 10.0).unwrap();
    for (x, z, t) in [(0.0, 0.0, 0.0), (30.0, 150.0, 3.0), (-1e4, -2.0, 1e9)] {
        assert_eq!(f.velocity(&at(x, z), t), Vector3::new(6.5, 0.0, 0.0));
    }
    let cfg = WindConfig {
        turbulence: false,
        ..config(5.0, 0)
    };
    let f = WindField::new(&cfg, 10.0).unwrap();
    let shear = Shear::new(&cfg);
    for z in [0.0, 1.0, 6.096, 100.0, 400.0] {
        assert_eq!(
            f.velocity(&at(3.0, z), 2.0),
            Vector3::new(shear.speed(z), 0.0, 0.0)
        );
    }
}

#[test]
fn same_seed_same_bits_for_any_thread_count() {
    let cfg = config(7.0, 1234);
    let build = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| WindField::new(&cfg, 60.0).unwrap())
    };
    let (one, two) = (build(1), build(2));
    let other = WindField::new(&config(7.0, 1235), 60.0).unwrap();
    let mut differs = false;
    for i in 0..500 {
        let (p, t) = (at(i as f64 * 0.7 - 50.0, i as f64 * 0.31), i as f64 * 0.113);
        let v = one.velocity(&p, t);
        assert_eq!(v, two.velocity(&p, t));
        differs |= v != other.velocity(&p, t);
    }
    assert!(differs, "another seed must give another field");
}

#[test]
fn airspeed_is_the_mean_wind_at_the_level_with_a_floor() {
    // V_k = max(U(h_k), speed_floor), and the field is advected with exactly V_k: at a level
    // height the gust met at x at t is met at x + V_k τ at t + τ (to round-off, 1e-12).
    let cfg = config(0.5, 3);
    let f = WindField::new(&cfg, 100.0).unwrap();
    let shear = Shear::new(&cfg);
    for (h, v) in f.level_heights().into_iter().zip(f.level_speeds()) {
        assert_eq!(v, shear.speed(h).max(cfg.speed_floor));
    }
    assert_eq!(
        f.level_speeds()[0],
        0.5,
        "U(3 m) = 0.858 · 0.5 m/s is below the floor"
    );
    let f = WindField::new(&config(8.0, 3), 100.0).unwrap();
    for (h, v) in f.level_heights().into_iter().zip(f.level_speeds()) {
        for (x, t, tau) in [(0.0, 10.0, 3.0), (-20.0, 40.0, 7.5)] {
            let a = f.velocity(&at(x, h), t);
            let b = f.velocity(&at(x + v * tau, h), t + tau);
            assert!((a - b).abs().max() < 1e-12, "h = {h}: {a} vs {b}");
        }
    }
}

#[test]
fn a_body_at_rest_sees_the_dryden_time_scale_of_v_equal_u() {
    // At a fixed point on a level (h ≈ 33 m) the autocorrelation of w must be
    // (1 − Vτ/2L)e^(−Vτ/L) with V = U(h) (docs/wind.md), at τ = 0.5, 1, 2 L/V, within 4
    // Bartlett standard errors of the sample autocorrelation (record 3000 s ≈ 1000 L/V).
    let f = WindField::new(&config(8.0, 11), 3000.0).unwrap();
    let k = 6;
    let (h, v) = (f.level_heights()[k], f.level_speeds()[k]);
    let l = DrydenParams::at(h, 8.0).length_w;
    let tau = l / v;
    let dt = tau / 20.0;
    let n = (3000.0 / dt) as usize;
    let w: Vec<f64> = (0..n)
        .map(|i| f.velocity(&at(0.0, h), i as f64 * dt).z)
        .collect();
    let rho = |j: i64| {
        let s = (j as f64 / 20.0).abs();
        (1.0 - s / 2.0) * (-s).exp()
    };
    for lag in [10usize, 20, 40] {
        let se = bartlett_se(rho, lag as i64, n, 400);
        let r = autocorr(&w, lag);
        assert!(
            (r - rho(lag as i64)).abs() < 4.0 * se,
            "lag {lag}: {r} vs {}, se {se}",
            rho(lag as i64)
        );
    }
}

/// Unit-variance weights of every level at height `z` (the documented blend).
fn blend(f: &WindField, z: f64) -> Vec<f64> {
    let hs = f.level_heights();
    let k = hs.iter().rposition(|&h| h <= z).unwrap().min(hs.len() - 2);
    let wb = (z / hs[k]).ln() / (hs[k + 1] / hs[k]).ln();
    let n = ((1.0 - wb).powi(2) + wb * wb).sqrt();
    let mut w = vec![0.0; hs.len()];
    w[k] = (1.0 - wb) / n;
    w[k + 1] = wb / n;
    w
}

#[test]
fn tether_particles_see_correlated_gusts_and_the_local_variance() {
    // Particles of a vertical tether at rest (x = 0): gusts at two heights share level
    // processes, so their correlation is the closed form of the blend, Σ_k ŵ_k(z1) ŵ_k(z2),
    // and the variance is σ(z)² at every height. Record: 4000 s, w component (correlation
    // time L_w/V ≤ 10 s below 150 m). Tolerances: the standard error of a sample correlation
    // and of a normalised sample variance are below sqrt(1.25 τ/T) = 0.056; 4 standard
    // errors: 0.22.
    let f = WindField::new(&config(8.0, 5), 4000.0).unwrap();
    let dt = 0.5;
    let n = 8000;
    let series = |z: f64| -> Vec<f64> {
        (0..n)
            .map(|i| f.velocity(&at(0.0, z), i as f64 * dt).z)
            .collect()
    };
    let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(p, q)| p * q).sum::<f64>();
    let sigma_w = 0.1 * 8.0;
    for (z1, z2, near) in [
        (100.0, 105.0, true),
        (40.0, 44.0, true),
        (20.0, 21.0, true),
        (10.0, 11.0, true),
        (20.0, 100.0, false),
    ] {
        let expected = dot(&blend(&f, z1), &blend(&f, z2));
        let (s1, s2) = (series(z1), series(z2));
        let r = dot(&s1, &s2) / (dot(&s1, &s1) * dot(&s2, &s2)).sqrt();
        assert!(
            (r - expected).abs() < 0.22,
            "{z1}-{z2} m: {r} vs {expected}"
        );
        if near {
            // Designed property: particles 5-10 % of their height apart are not independent.
            assert!(expected > 0.7, "{z1}-{z2} m: {expected}");
        } else {
            assert_eq!(expected, 0.0);
        }
        let var = dot(&s1, &s1) / n as f64;
        assert!(
            (var / (sigma_w * sigma_w) - 1.0).abs() < 0.22,
            "{z1} m: {var}"
        );
    }
}

#[test]
fn ground_span_and_degenerate_inputs_stay_finite() {
    let taper = WindConfig {
        near_ground: NearGround::Taper,
        ..config(9.0, 2)
    };
    let f = WindField::new(&taper, 20.0).unwrap();
    // The tapered wind is exactly zero at and below the ground, turbulence included.
    assert_eq!(f.velocity(&at(0.0, 0.0), 5.0), Vector3::zeros());
    assert_eq!(f.velocity(&at(0.0, -1.0), 5.0), Vector3::zeros());
    assert!(
        f.velocity(&at(0.0, 0.5 * FOOT), 5.0)
            .iter()
            .all(|c| c.is_finite())
    );
    // Hold (the default): on and below the ground the 3 ft mean wind and the 10 ft gust
    // statistics are held, finite; the lowest level is used below level_min.
    let hold = WindField::new(&config(9.0, 2), 20.0).unwrap();
    for z in [0.0, -1.0, 1e-300] {
        let v = hold.velocity(&at(0.0, z), 5.0);
        assert!(v.iter().all(|c| c.is_finite()), "{z}: {v}");
        assert_eq!(v, hold.velocity(&at(0.0, 0.5 * FOOT), 5.0));
    }
    // Outside the span the gust is held (never garbage), and covers() says so.
    let far = f.velocity(&at(1e5, 50.0), 1e7);
    assert_eq!(far, f.velocity(&at(2e5, 50.0), 2e7));
    assert!(far.iter().all(|c| c.is_finite()));
    assert!(!f.covers(&at(0.0, 50.0), 21.0) && !f.covers(&at(-101.0, 50.0), 1.0));
    assert!(f.covers(&at(499.0, 50.0), 20.0));
    // Calm air: finite and exactly zero.
    let calm = WindField::new(&config(0.0, 2), 20.0).unwrap();
    assert_eq!(calm.velocity(&at(3.0, 40.0), 1.0), Vector3::zeros());
    // Bad construction inputs are named errors.
    let field = |r: crate::Result<WindField>| match r {
        Err(Error::Config { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    assert_eq!(field(WindField::new(&taper, 0.0)), "duration");
    let fine = WindConfig {
        resolution: 1e-4,
        ..taper.clone()
    };
    assert_eq!(field(WindField::new(&fine, 600.0)), "wind.resolution");
    let bad = WindConfig {
        intensity_scale: -1.0,
        ..taper
    };
    assert_eq!(field(WindField::new(&bad, 10.0)), "wind.intensity_scale");
}
