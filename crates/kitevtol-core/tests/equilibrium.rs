//! Steady-state equilibria (docs/analysis.md): residuals, root counts against an independent dense scan,
//! maps against scalar calls, the paper's point values, minimum wind speeds, input errors.

use kitevtol_core::analysis::{
    EquilibriumMap, PointKite, Stability, equilibria, min_wind_speed, parking_map, reel_map,
};
use kitevtol_core::{Error, SystemConfig};
use std::f64::consts::{FRAC_PI_2, PI};

fn kite() -> PointKite {
    PointKite::new(&SystemConfig::default()).unwrap()
}

/// The balance at elevation β written directly from the vectors of docs/analysis.md, independently of
/// the solver's α parametrisation: v_a = (v_w, 0, 0) − v_ro e_r, λ_a = atan2(−v_a,z, v_a,x),
/// α = π/2 − λ_a − β + Θ_t, F = L + D + W. Returns (R / F_ref, α, T).
fn direct(k: &PointKite, v_w: f64, v_ro: f64, pitch: f64, beta: f64) -> (f64, f64, f64) {
    let (vax, vaz) = (v_w - v_ro * beta.cos(), -v_ro * beta.sin());
    let va = vax.hypot(vaz);
    let lambda = (-vaz).atan2(vax);
    let alpha = FRAC_PI_2 - lambda - beta + pitch;
    let q = 0.5 * k.air_density * k.area * va * va;
    let (ex, ez) = (vax / va, vaz / va);
    let (lx, lz) = (-ez, ex);
    let fx = q * (k.polar.cl(alpha) * lx + k.polar.cd(alpha) * ex);
    let fz = q * (k.polar.cl(alpha) * lz + k.polar.cd(alpha) * ez) - k.mass * k.gravity;
    let f_ref = 0.5 * k.air_density * k.area * (v_w + v_ro.abs()).powi(2) + k.mass * k.gravity;
    (
        (fx * beta.sin() - fz * beta.cos()) / f_ref,
        alpha,
        fx * beta.cos() + fz * beta.sin(),
    )
}

/// Roots counted by a dense scan of β over (0, π) on the direct balance: sign changes between
/// neighbours that are both feasible (α in range, tether pulling, v_a blowing downwind).
fn dense_count(k: &PointKite, v_w: f64, v_ro: f64, pitch: f64) -> usize {
    const N: usize = 40_000;
    let mut prev: Option<f64> = None;
    let mut count = 0;
    for i in 1..N {
        let beta = PI * i as f64 / N as f64;
        let (r, alpha, t) = direct(k, v_w, v_ro, pitch, beta);
        let ok = alpha >= k.alpha_min
            && alpha <= k.alpha_max
            && t > 0.0
            && v_w - v_ro * beta.cos() > 0.0;
        if let (true, Some(p)) = (ok, prev)
            && p * r < 0.0
        {
            count += 1;
        }
        prev = ok.then_some(r);
    }
    count
}

#[test]
fn every_root_satisfies_the_direct_balance() {
    let k = kite();
    let mut roots = 0;
    for v_w in [5.5, 6.0, 6.4, 7.0, 8.0, 10.0, 12.0, 15.0, 25.0] {
        for v_ro in [-3.0, -1.6, 0.0, 0.5, 1.0, 3.0] {
            for pitch_deg in [-20.0_f64, -7.5, 0.0, 5.0] {
                let pitch = pitch_deg.to_radians();
                for e in equilibria(&k, v_w, v_ro, pitch).unwrap() {
                    let (r, alpha, t) = direct(&k, v_w, v_ro, pitch, e.elevation);
                    // Residual = tangential force / F_ref (F_ref = ½ρS(v_w+|v_ro|)² + mg):
                    // the brief asks 1e-9; Brent (α to 1e-13 rad) reaches ~1e-13 or better, the
                    // tangency test accepts ≤ 1e-12 for double roots.
                    assert!(r.abs() < 1e-9, "R/F = {r} at {v_w} {v_ro} {pitch_deg}");
                    // The closed-form β(α) agrees with the atan2 route to rounding.
                    assert!((alpha - e.alpha).abs() < 1e-12, "{alpha} vs {}", e.alpha);
                    assert!(t > 0.0 && (t - e.tether_force).abs() < 1e-9 * t);
                    assert!((0.0..=30.0_f64.to_radians() + 1e-12).contains(&e.alpha));
                    roots += 1;
                }
            }
        }
    }
    // 134 of the 216 cells have a root (the rest: too little wind or α out of range).
    assert!(roots >= 130, "only {roots} roots checked");
}

#[test]
fn root_counts_match_an_independent_dense_scan() {
    let k = kite();
    let mut seen = [0usize; 3];
    // A grid that crosses the two-root band just above the minimum wind (6.377-6.41 m/s at
    // Θ_t = 0) at several pitches and reel speeds.
    for i in 0..=48 {
        let v_w = 5.0 + 0.0625 * i as f64;
        for v_ro in [-1.0, 0.0, 0.5] {
            for pitch_deg in [-20.0_f64, -7.5, 0.0] {
                let pitch = pitch_deg.to_radians();
                let ours = equilibria(&k, v_w, v_ro, pitch).unwrap();
                let dense = dense_count(&k, v_w, v_ro, pitch);
                assert_eq!(
                    ours.len(),
                    dense,
                    "v_w {v_w} v_ro {v_ro} pitch {pitch_deg}: {ours:?}"
                );
                seen[ours.len()] += 1;
            }
        }
    }
    // Two-root cells near the minimum wind: the scan sees pairs 0.5°-2° apart.
    for (v_w, v_ro, pitch_deg) in [(6.38, 0.0, 0.0), (6.4, 0.0, 0.0), (5.71, 0.0, -7.5)] {
        let e = equilibria(&k, v_w, v_ro, f64::to_radians(pitch_deg)).unwrap();
        assert_eq!(
            e.len(),
            dense_count(&k, v_w, v_ro, f64::to_radians(pitch_deg))
        );
        assert_eq!(e.len(), 2, "{v_w} {pitch_deg}: {e:?}");
        // The higher root is the stable one (what the maps show).
        assert_eq!(e[1].stability, Stability::Stable);
        assert_eq!(e[0].stability, Stability::Unstable);
        seen[2] += 1;
    }
    assert!(seen.iter().all(|&n| n > 0), "counts seen: {seen:?}");
}

#[test]
fn paper_point_values_within_a_degree() {
    let k = kite();
    let top = |v_w: f64, v_ro: f64, pitch_deg: f64| {
        let e = equilibria(&k, v_w, v_ro, f64::to_radians(pitch_deg)).unwrap();
        assert_eq!(e.len(), 1, "{v_w} {v_ro} {pitch_deg}: {e:?}");
        e[0].elevation.to_degrees()
    };
    // docs/analysis.md, paper section II: quoted elevations. The paper reads them off its figures, to
    // about a degree; we get (drag factor 1.0) 72.4°, 67.0°, 75.6°, 77.0°, 89.2°.
    for (v_w, v_ro, pitch, paper) in [
        (8.0, 0.0, 0.0, 72.0),
        (8.0, 0.5, 0.0, 67.0),
        (11.0, 0.0, 0.0, 76.0),
        (15.0, 0.0, 0.0, 77.0),
        (8.0, -2.0, -7.5, 90.0),
        (8.0, -1.6, 0.0, 90.0),
    ] {
        let ours = top(v_w, v_ro, pitch);
        assert!(
            (ours - paper).abs() < 1.0,
            "{v_w} {v_ro} {pitch}: {ours} vs {paper}"
        );
    }
}

#[test]
fn minimum_wind_is_a_tangency() {
    let k = kite();
    // Ours vs paper (docs/analysis.md): 6.377 vs ≈7.9 m/s (Θ_t = 0), 5.707 vs 6.2 (−7.5°), 5.194 vs
    // ≈5.4 (−20°): with α allowed up to 30° equilibria exist below the paper's limits; an
    // independent SciPy scan (tests/test_analysis.py) gives the same values.
    for (pitch_deg, v_ro, expected) in [
        (0.0, 0.0, 6.3771),
        (-7.5, 0.0, 5.7072),
        (-20.0, 0.0, 5.1938),
        (0.0, 0.5, 6.9838),
        (0.0, 1.0, 7.5358),
    ] {
        let pitch = f64::to_radians(pitch_deg);
        let (v, beta) = min_wind_speed(&k, pitch, v_ro).unwrap();
        // 1e-4: rounding of the independently computed value quoted above.
        assert!((v - expected).abs() < 1e-4, "{pitch_deg} {v_ro}: {v}");
        // Just below: nothing; just above: a root pair (or a double root) at β.
        assert!(equilibria(&k, v - 1e-5, v_ro, pitch).unwrap().is_empty());
        let above = equilibria(&k, v + 1e-5, v_ro, pitch).unwrap();
        assert!(!above.is_empty());
        for e in &above {
            // Roots of a near-double root are within a small fraction of a degree.
            assert!(
                (e.elevation - beta).abs() < 0.2_f64.to_radians(),
                "{above:?} vs {beta}"
            );
        }
    }
}

fn assert_map_matches(map: &EquilibriumMap, cell: impl Fn(usize, usize) -> Vec<f64>) {
    for r in 0..map.rows {
        for c in 0..map.cols {
            let roots = cell(r, c);
            let i = r * map.cols + c;
            assert_eq!(map.root_count[i] as usize, roots.len());
            match roots.last() {
                Some(&b) => assert_eq!(map.elevation[i].to_bits(), b.to_bits()),
                None => assert!(map.elevation[i].is_nan()),
            }
        }
    }
}

#[test]
fn maps_agree_with_scalar_calls_for_any_thread_count() {
    let k = kite();
    let winds: Vec<f64> = (0..21).map(|i| 5.0 + 0.5 * i as f64).collect();
    let pitches: Vec<f64> = (0..9)
        .map(|i| f64::to_radians(-20.0 + 2.5 * i as f64))
        .collect();
    let reels: Vec<f64> = (0..13).map(|i| -3.0 + 0.5 * i as f64).collect();
    let pm = parking_map(&k, &winds, &pitches).unwrap();
    assert_map_matches(&pm, |r, c| {
        equilibria(&k, winds[r], 0.0, pitches[c])
            .unwrap()
            .iter()
            .map(|e| e.elevation)
            .collect()
    });
    let pitch = f64::to_radians(-7.5);
    let rm = reel_map(&k, &winds, &reels, pitch).unwrap();
    assert_map_matches(&rm, |r, c| {
        equilibria(&k, winds[r], reels[c], pitch)
            .unwrap()
            .iter()
            .map(|e| e.elevation)
            .collect()
    });
    let (one, four) = (crate::pool(1), crate::pool(4));
    let a = one.install(|| reel_map(&k, &winds, &reels, pitch).unwrap());
    let b = four.install(|| reel_map(&k, &winds, &reels, pitch).unwrap());
    assert_eq!(a.root_count, b.root_count);
    assert!(
        a.elevation
            .iter()
            .zip(&b.elevation)
            .all(|(x, y)| x.to_bits() == y.to_bits())
    );
}

#[test]
fn bad_inputs_name_the_argument() {
    let k = kite();
    let field = |e: Error| match e {
        Error::Config { field, .. } => field,
        other => panic!("not a config error: {other}"),
    };
    assert_eq!(
        field(equilibria(&k, f64::NAN, 0.0, 0.0).unwrap_err()),
        "v_w"
    );
    assert_eq!(field(equilibria(&k, 0.0, 0.0, 0.0).unwrap_err()), "v_w");
    assert_eq!(field(equilibria(&k, 1e3, 0.0, 0.0).unwrap_err()), "v_w");
    assert_eq!(
        field(equilibria(&k, 8.0, f64::INFINITY, 0.0).unwrap_err()),
        "v_ro"
    );
    assert_eq!(field(equilibria(&k, 8.0, 0.0, 2.0).unwrap_err()), "pitch");
    assert_eq!(
        field(parking_map(&k, &[8.0, -1.0], &[0.0]).unwrap_err()),
        "v_w[1]"
    );
    assert_eq!(
        field(reel_map(&k, &[8.0], &[0.0, f64::NAN], 0.0).unwrap_err()),
        "v_ro[1]"
    );
    assert_eq!(
        field(min_wind_speed(&k, f64::NAN, 0.0).unwrap_err()),
        "pitch"
    );
    let mut cfg = SystemConfig::default();
    cfg.launch.alpha_max_deg = cfg.launch.alpha_min_deg;
    assert_eq!(
        field(PointKite::new(&cfg).unwrap_err()),
        "launch.alpha_max_deg"
    );
    // A kite far too heavy to park in any wind up to 60 m/s.
    cfg = SystemConfig::default();
    (cfg.kite.mass, cfg.kite.kcu_mass, cfg.kite.area) = (1000.0, 1000.0, 1.0);
    let heavy = PointKite::new(&cfg).unwrap();
    assert!(matches!(
        min_wind_speed(&heavy, 0.0, 0.0),
        Err(Error::NoSolution(_))
    ));
}

#[test]
fn drag_factor_default_is_the_published_tables() {
    // The paper uses "the same values as in [11]": the published tables (docs/model.md
    // §2), i.e. drag factor 1.0. KiteModels.jl's code multiplies C_D by 0.93; with that the
    // quoted elevations rise by 0.6-0.9° and stay within about a degree of the paper too, so
    // the paper's numbers cannot decide between them and the published tables are kept.
    let cfg = SystemConfig::default();
    assert_eq!(cfg.kite.polar.drag_factor, 1.0);
    let mut low_drag = cfg.clone();
    low_drag.kite.polar.drag_factor = 0.93;
    let (k1, k093) = (kite(), PointKite::new(&low_drag).unwrap());
    let top = |k: &PointKite, v_w: f64, v_ro: f64, pitch_deg: f64| {
        let e = equilibria(k, v_w, v_ro, f64::to_radians(pitch_deg)).unwrap();
        e.last().unwrap().elevation.to_degrees()
    };
    for (v_w, v_ro, pitch, ours_1, ours_093) in [
        (8.0, 0.0, 0.0, 72.38, 73.23),
        (8.0, 0.5, 0.0, 67.02, 67.97),
        (11.0, 0.0, 0.0, 75.61, 76.28),
        (15.0, 0.0, 0.0, 76.97, 77.60),
        (8.0, -2.0, -7.5, 89.18, 90.06),
    ] {
        // 0.01°: the two-decimal rounding of the values quoted above (and in the README).
        assert!((top(&k1, v_w, v_ro, pitch) - ours_1).abs() < 0.01);
        assert!((top(&k093, v_w, v_ro, pitch) - ours_093).abs() < 0.01);
    }
    let (v, _) = min_wind_speed(&k093, 0.0, 0.0).unwrap();
    assert!((v - 6.1703).abs() < 1e-3, "{v}");
}
