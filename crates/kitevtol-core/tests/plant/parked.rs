//! The parked kite: the Newton equilibrium at full stiffness stays put and attracts nearby
//! states; its elevation compared with the point-kite steady state (docs/analysis.md) for the same
//! polars.

use super::support::{plant, rk4};
use kitevtol_core::SystemConfig;
use kitevtol_core::aero::Polar;
use kitevtol_core::model::{PlantOptions, parked_state};
use std::f64::consts::FRAC_PI_2;

/// Point-kite parking elevation (docs/analysis.md, eq. 1-4) for pitch Θ_t: the highest root β of
/// tan β − (L − m g)/D with α = π/2 − β + Θ_t, by bisection on a 0.1° grid.
fn point_kite_beta(cfg: &SystemConfig, vw: f64, pitch: f64) -> Option<f64> {
    let polar = Polar::new(&cfg.kite.polar).unwrap();
    let q = 0.5 * cfg.environment.air_density * vw * vw * cfg.kite.area;
    let mg = cfg.kite.total_mass() * cfg.environment.gravity;
    let f = |b: f64| {
        let a = FRAC_PI_2 - b + pitch;
        b.tan() - (q * polar.cl(a) - mg) / (q * polar.cd(a))
    };
    let grid: Vec<f64> = (100..=899).map(|d| (d as f64 * 0.1).to_radians()).collect();
    let w = grid.windows(2).rev().find(|w| f(w[0]) * f(w[1]) <= 0.0)?;
    let (mut lo, mut hi) = (w[0], w[1]);
    for _ in 0..60 {
        let m = 0.5 * (lo + hi);
        if f(lo) * f(m) <= 0.0 { hi = m } else { lo = m }
    }
    Some(0.5 * (lo + hi))
}

#[test]
fn parked_kite_settles_and_matches_the_point_kite() {
    let cfg = SystemConfig::default();
    for (vw, segments) in [(10.0, 6), (8.0, 6), (12.0, 10)] {
        let p = plant(&cfg, segments, PlantOptions::default(), vw);
        let parked = parked_state(&p, 100.0).unwrap();
        let lay = p.layout();
        let eq = parked.state.clone();
        // Kick the kite along the wind and up (1 m/s on every kite point; a symmetric kick keeps
        // the motion in the x-z plane), integrate 30 s.
        let mut x = eq.clone();
        for i in lay.kcu()..lay.drone() {
            x[lay.vel(i)] += 1.0;
            x[lay.vel(i) + 2] += 1.0;
        }
        let (mut peak, mut worst_late) = (0.0f64, 0.0f64);
        rk4(&p, 0.0, &mut x, 2e-4, 150_000, |t, x| {
            let d = (lay.kcu()..lay.drone())
                .map(|i| (lay.position(x, i) - lay.position(&eq, i)).norm())
                .fold(0.0, f64::max);
            peak = peak.max(d);
            if t > 28.0 {
                worst_late = worst_late.max(d);
            }
        });
        let o = p.outputs(0.0, &eq);
        let beta_pm = point_kite_beta(&cfg, vw, o.pitch).unwrap();
        let beta_pm0 = point_kite_beta(&cfg, vw, 0.0).unwrap();
        eprintln!(
            "vw {vw} n {segments}: iters {} residual {:.1e} N; beta {:.2} deg, pitch {:.2} deg, point kite at this pitch {:.2} deg (at 0: {:.2}); alpha {:?} deg; T {:.1} N; back within {:.4} m",
            parked.iterations,
            parked.residual,
            o.elevation.to_degrees(),
            o.pitch.to_degrees(),
            beta_pm.to_degrees(),
            beta_pm0.to_degrees(),
            o.alpha.map(f64::to_degrees),
            o.tether_force,
            worst_late
        );
        // Converged to the solver's tolerance at full stiffness.
        assert!(parked.residual <= 1e-6);
        // Settles: after 28-30 s the kick has decayed to under 20 % of its peak (we measure
        // 0.2 % at 10 m/s, 0.1 % at 12 m/s and 15 % at 8 m/s, whose longitudinal mode is the
        // least damped: less aerodynamic damping at low wind).
        assert!(worst_late < 0.2 * peak, "peak {peak} late {worst_late}");
        // Elevation within 2° of the point kite at the same pitch Θ_t (we measure 0.4-1.4°: the
        // 4-point kite's extra drag of the side plates and KCU, tether drag and weight lower it),
        // and several degrees below the point kite at Θ_t = 0 (the KCU weight and the tether
        // pull the bridle forward: Θ_t < 0).
        assert!((o.elevation - beta_pm).abs() < 2f64.to_radians());
        assert!(o.pitch < -5f64.to_radians() && o.pitch > -15f64.to_radians());
        // Symmetric flight in the x-z plane: no roll, heading to the zenith, zero azimuth
        // (1e-6 rad: the solver's residual).
        assert!(o.roll.abs() < 1e-6 && o.heading.abs() < 1e-6 && o.azimuth.abs() < 1e-6);
        assert!(beta_pm0 - o.elevation > 2f64.to_radians());
    }
}

/// The solver converges at full stiffness over the range the scenarios use, and the
/// parked elevation is a property of the physics, not of the discretisation.
#[test]
fn parked_state_over_lengths_segments_and_winds() {
    let cfg = SystemConfig::default();
    for vw in [7.0, 9.0, 14.0] {
        let mut previous = f64::INFINITY;
        for l in [20.0, 50.0, 150.0, 300.0] {
            let beta: Vec<f64> = [6, 15, 30]
                .iter()
                .map(|&n| {
                    let p = plant(&cfg, n, PlantOptions::default(), vw);
                    let s = parked_state(&p, l).unwrap();
                    p.outputs(0.0, &s.state).elevation
                })
                .collect();
            // Measured: 6 and 30 segments agree to 0.02°.
            assert!(
                (beta[0] - beta[2]).abs() < 0.05f64.to_radians(),
                "{vw} {l} {beta:?}"
            );
            // A longer tether weighs and drags more: the kite parks lower (measured 66.9° →
            // 53.3° from 20 m to 300 m at 7 m/s).
            assert!(beta[2] < previous);
            previous = beta[2];
        }
    }
}
