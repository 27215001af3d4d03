//! Runs of the simulator's cases against independent expectations.

use kitevtol_core::analysis::{PointKite, parking_equilibria};
use kitevtol_core::config::WindProfile;
use kitevtol_core::sim::{Case, SimOptions, StopReason, simulate};
use kitevtol_core::{Error, SystemConfig};

/// Constant uniform wind of `v_w` [m/s] (no shear, no turbulence).
fn steady(v_w: f64) -> SystemConfig {
    let mut cfg = SystemConfig::default();
    cfg.wind.w20 = v_w;
    cfg.wind.profile = WindProfile::Uniform;
    cfg.wind.turbulence = false;
    cfg
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

fn std(v: &[f64]) -> f64 {
    let m = mean(v);
    (v.iter().map(|a| (a - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
}

#[test]
fn parked_kite_settles_near_the_point_kite_elevation() {
    let cfg = steady(8.0);
    let options = SimOptions {
        duration: 40.0,
        ..SimOptions::default()
    };
    let r = simulate(&cfg, &options).unwrap();
    let rec = &r.record;
    let last = rec.len() - 20 * 20; // the last 20 s at 20 Hz
    let beta = mean(&rec.elevation[last..]);
    let pitch = mean(&rec.pitch[last..]);
    let psi_max = rec.heading[last..]
        .iter()
        .fold(0.0f64, |m, a| m.max(a.abs()));
    let point = parking_equilibria(&PointKite::new(&cfg).unwrap(), 8.0, pitch).unwrap();
    let beta_point = point.last().unwrap().elevation;
    eprintln!(
        "parked 8 m/s: beta {:.3} deg (std {:.2e} deg), pitch {:.3} deg, point kite at this pitch \
         {:.3} deg, |heading| max {:.2e} deg, force {:.1} N, rtf {:.0}",
        beta.to_degrees(),
        std(&rec.elevation[last..]).to_degrees(),
        pitch.to_degrees(),
        beta_point.to_degrees(),
        psi_max.to_degrees(),
        rec.winch_force.last().unwrap(),
        r.real_time_factor
    );
    // Settled: the elevation varies by less than 0.05° over the last 20 s (constant wind; the
    // start is the static equilibrium, so only integration noise and the controller move it).
    assert!(std(&rec.elevation[last..]) < 0.05f64.to_radians());
    // Within a few degrees of the point kite (eq. 1-4, docs/analysis.md) at the settled pitch:
    // measured 67.2° vs 65.8°; the models differ (KCU, plates, tether weight/drag).
    assert!((beta - beta_point).abs() < 3f64.to_radians());
    // Heading held at the command 0 within 0.5° (no disturbance in constant wind).
    assert!(psi_max < 0.5f64.to_radians());
}

#[test]
fn reel_out_tracks_the_imposed_speed() {
    let cfg = steady(10.0);
    let options = SimOptions {
        case: Case::ReelOut,
        duration: 20.0,
        reel_speed: 1.0,
        ..SimOptions::default()
    };
    let r = simulate(&cfg, &options).unwrap();
    let rec = &r.record;
    // After the ramp (≤ 1 s: 4 m/s² limit and the 10 1/s winch speed controller) the reel
    // speed is the set-point within 5e-3 m/s: the torque is held over each 50 ms sample while
    // the tether force changes, and a change ΔF moves the drum speed by r_w² ΔF Δt / J_w
    // (1.7e-4 m/s per 10 N; measured 2.9e-3 m/s worst). The length grows at the set-point:
    // from t = 5 s to 20 s by 15 m within 1 cm (measured 15.002 m).
    let i5 = 5 * 20;
    let worst = rec.reel_speed[i5..]
        .iter()
        .fold(0.0f64, |m, v| m.max((v - 1.0).abs()));
    let grown = rec.tether_length.last().unwrap() - rec.tether_length[i5];
    eprintln!(
        "reel-out 1 m/s: worst speed error {worst:.2e} m/s, growth {grown:.4} m in 15 s, final \
         elevation {:.2} deg, force {:.0} N",
        rec.elevation.last().unwrap().to_degrees(),
        rec.winch_force.last().unwrap()
    );
    assert!(worst < 5e-3, "{worst}");
    assert!((grown - 15.0).abs() < 0.01, "{grown}");
    // The kite keeps flying: heading within 2° of zenith.
    assert!(rec.heading.iter().all(|h| h.abs() < 2f64.to_radians()));
}

#[test]
fn same_seed_same_bits_other_seed_other_run() {
    let cfg = SystemConfig::default(); // shear + turbulence
    let options = SimOptions {
        duration: 5.0,
        ..SimOptions::default()
    };
    let a = simulate(&cfg, &options).unwrap().record;
    let b = simulate(&cfg, &options).unwrap().record;
    assert_eq!(a, b); // bit for bit, every column
    // The same bits for any thread count (the wind field is generated in parallel).
    let (one, four) = (crate::pool(1), crate::pool(4));
    assert_eq!(one.install(|| simulate(&cfg, &options)).unwrap().record, a);
    assert_eq!(four.install(|| simulate(&cfg, &options)).unwrap().record, a);
    let mut other = cfg.clone();
    other.wind.seed = 1;
    let c = simulate(&other, &options).unwrap().record;
    assert_ne!(a.positions, c.positions);
    assert!(
        a.elevation
            .iter()
            .zip(&c.elevation)
            .any(|(x, y)| (x - y).abs() > 1e-6)
    );
}

#[test]
fn a_run_after_a_warm_up_is_the_tail_of_a_longer_run() {
    // Parked in turbulence: 10 s of warm-up and 20 s of record are the last 20 s of a 30 s
    // run without warm-up, bit for bit (same field: both are generated for 31 s from the
    // same seed; same inputs, integrator and controller state), the time shifted by 10 s.
    let cfg = SystemConfig::default();
    let long = SimOptions {
        duration: 30.0,
        ..SimOptions::default()
    };
    let warm = SimOptions {
        duration: 20.0,
        warmup: 10.0,
        ..SimOptions::default()
    };
    let (a, b) = (
        simulate(&cfg, &long).unwrap().record,
        simulate(&cfg, &warm).unwrap().record,
    );
    let skip = 200; // 10 s at 20 Hz
    assert_eq!(b.len(), a.len() - skip);
    for (ta, tb) in a.t[skip..].iter().zip(&b.t) {
        assert!((ta - 10.0 - tb).abs() < 1e-9, "{ta} {tb}");
    }
    let pts = a.positions.len() / a.len();
    assert_eq!(a.positions[skip * pts..], b.positions[..]);
    assert_eq!(a.elevation[skip..], b.elevation[..]);
    // The steering column holds the input of the interval ending at a sample, except at the
    // first sample, which shows the first interval's input (in both runs).
    assert_eq!(a.steering[skip + 1..], b.steering[1..]);
    let bad = SimOptions {
        warmup: -1.0,
        ..SimOptions::default()
    };
    assert!(matches!(simulate(&cfg, &bad), Err(Error::Config { field, .. }) if field == "warmup"));
}

#[test]
fn bad_inputs_are_config_errors() {
    let cfg = steady(8.0);
    let field = |o: SimOptions, c: &SystemConfig| match simulate(c, &o) {
        Err(Error::Config { field, .. }) => field,
        other => panic!("expected a config error, got {other:?}"),
    };
    let d = SimOptions::default;
    assert_eq!(
        field(
            SimOptions {
                duration: -1.0,
                ..d()
            },
            &cfg
        ),
        "duration"
    );
    assert_eq!(
        field(
            SimOptions {
                segments: Some(0),
                ..d()
            },
            &cfg
        ),
        "segments"
    );
    assert_eq!(
        field(
            SimOptions {
                tether_length: Some(f64::NAN),
                ..d()
            },
            &cfg
        ),
        "tether_length"
    );
    let mut nan = cfg.clone();
    nan.wind.w20 = f64::NAN;
    assert_eq!(field(d(), &nan), "wind.w20");
}

#[test]
fn heading_controller_holds_the_kite_in_turbulence() {
    // Shear + Dryden turbulence at W20 = 8 m/s (the default system): open loop the heading
    // diverges (README "Plant model": ×1.56 per 2 s); under control it stays near zenith.
    let cfg = SystemConfig::default();
    let options = SimOptions {
        duration: 30.0,
        ..SimOptions::default()
    };
    let r = simulate(&cfg, &options).unwrap();
    let rec = &r.record;
    let worst = rec.heading.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    let rms = (rec.heading.iter().map(|h| h * h).sum::<f64>() / rec.len() as f64).sqrt();
    eprintln!(
        "turbulent parked 30 s: |heading| max {:.2} deg, rms {:.2} deg, elevation {:.2} ± {:.2} deg, \
         steering rms {:.3}",
        worst.to_degrees(),
        rms.to_degrees(),
        mean(&rec.elevation).to_degrees(),
        std(&rec.elevation).to_degrees(),
        (rec.steering.iter().map(|u| u * u).sum::<f64>() / rec.len() as f64).sqrt()
    );
    // Within 10° of the command throughout (open loop it reaches > 90° in 30 s).
    assert!(worst < 10f64.to_radians());
}

/// c1 of the turn-rate law Ψ̇_t cos Θ_t = c1 v_a u_s (the heading model of eq. 45-60,
/// docs/control.md) from the
/// steering case: mean of Ψ̇ cos Θ/(v_a u_s) over 0.5-1.5 s after the step in u_s (the first
/// 0.5 s is the roll-in of the four-point kite; later the gravity term grows with Ψ_t).
fn identify_c1(v_w: f64, u_s: f64) -> f64 {
    let cfg = steady(v_w);
    let delay = 2.0;
    let options = SimOptions {
        case: Case::Steering,
        duration: delay + 1.6,
        steering: u_s,
        steering_delay: delay,
        ..SimOptions::default()
    };
    let rec = simulate(&cfg, &options).unwrap().record;
    let samples: Vec<f64> = (1..rec.len() - 1)
        .filter(|&i| rec.t[i] >= delay + 0.5 && rec.t[i] <= delay + 1.5)
        .map(|i| {
            let rate = (rec.heading[i + 1] - rec.heading[i - 1]) / (rec.t[i + 1] - rec.t[i - 1]);
            rate * rec.pitch[i].cos() / (rec.apparent_wind_speed[i] * u_s)
        })
        .collect();
    mean(&samples)
}

#[test]
fn steering_turns_the_kite_and_c1_is_consistent() {
    let mut all = Vec::new();
    for v_w in [8.0, 10.0] {
        for u_s in [0.05, 0.1, 0.2, -0.1] {
            let c1 = identify_c1(v_w, u_s);
            eprintln!("c1 at v_w = {v_w} m/s, u_s = {u_s}: {c1:.4} rad/m");
            all.push(c1);
        }
    }
    let (lo, hi) = all
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &c| (a.min(c), b.max(c)));
    // The kite turns the way it is steered (c1 > 0) and the law is linear in v_a u_s to
    // 10 % over these inputs and winds (measured 0.147-0.155 rad/m; the remaining spread is
    // the roll-in and the gravity term). The controller's default c1 lies in the range.
    assert!(lo > 0.0);
    assert!(hi / lo < 1.1, "{all:?}");
    let c1 = kitevtol_core::control::HeadingParams::default().c1;
    assert!(lo <= c1 * 1.05 && c1 <= hi * 1.05);
}

#[test]
fn full_steering_ends_with_a_touchdown_outcome() {
    // u_s = 1 open loop turns the kite through the wind window into the ground (uniform
    // 8 m/s; measured: the left tip touches z = 0 at t = 31.6 s). The run must stop there
    // with the time and the reason as its outcome, not return NaN or a kite below ground.
    let options = SimOptions {
        case: Case::Steering,
        duration: 60.0,
        steering: 1.0,
        ..SimOptions::default()
    };
    let r = simulate(&steady(8.0), &options).unwrap();
    assert_eq!(r.outcome.reason, StopReason::KiteTouchdown);
    let t = r.outcome.t;
    assert!(t > 2.0 && t < 60.0, "{t}");
    // Located on the dense output (the event log has it at the same time), and the record
    // ends there with the lowest kite point on the ground within the event tolerance.
    assert_eq!(r.events.last().map(|e| e.1), Some(t));
    assert_eq!(*r.record.t.last().unwrap(), t);
    let lay = kitevtol_core::model::StateLayout::new(r.segments);
    let last = &r.record.positions[r.record.positions.len() - 3 * lay.points()..];
    let lowest = (lay.kcu()..lay.drone())
        .map(|i| last[3 * i + 2])
        .fold(f64::INFINITY, f64::min);
    assert!(lowest.abs() < 1e-3, "{lowest}");
}

#[test]
fn hovering_drone_carries_the_hanging_kite() {
    // Calm air: the drone holds its position with the kite hanging on the link, the slack
    // tether hanging from the winch (partly on the ground). The start is the static hanging
    // state (`hanging_state`) and the feed-forward its thrust, so everything stays at rest.
    let cfg = steady(0.0);
    let options = SimOptions {
        case: Case::Hover,
        duration: 30.0,
        tether_length: Some(100.0), // slack, partly on the ground
        hover_height: 30.0,
        ..SimOptions::default()
    };
    let r = simulate(&cfg, &options).unwrap();
    let rec = &r.record;
    let pts = r.point_names.len();
    let drone = r.point_names.iter().position(|p| p == "drone").unwrap();
    let at = |k: usize| {
        let o = (k * pts + drone) * 3;
        [rec.positions[o], rec.positions[o + 1], rec.positions[o + 2]]
    };
    let d0 = at(0);
    let drift = |k: usize| {
        let d = at(k);
        ((d[0] - d0[0]).powi(2) + (d[1] - d0[1]).powi(2) + (d[2] - d0[2]).powi(2)).sqrt()
    };
    let n = rec.len();
    let params = kitevtol_core::model::PlantParams::new(
        &cfg,
        6,
        kitevtol_core::model::PlantOptions::default(),
    )
    .unwrap();
    let drone_weight = params.drone_mass * params.gravity;
    let thrust = rec.thrust[n - 1];
    let link = rec.link_force[n - 1];
    let worst = (0..n).map(drift).fold(0.0f64, f64::max);
    eprintln!(
        "hover: drone drift at most {worst:.2e} m, link force {link:.1} N, thrust {thrust:.1} N, \
         drone weight + link {:.1} N, kite + KCU weight {:.1} N",
        drone_weight + link,
        (params.kcu_mass + params.kite.masses.iter().sum::<f64>()) * params.gravity
    );
    // A static start stays at rest: the drone within 1e-6 m of its start for 30 s (measured
    // 6.6e-10 m; the integrator's tolerance is 1e-3 on a state whose derivative is ~0).
    assert!(worst < 1e-6, "{worst}");
    // The drone at rest under a vertical link (B 2e-10 m off the drone's vertical in calm
    // air): thrust = weight + link force to 1e-9 relative (rounding of the static solve).
    assert!((thrust - (drone_weight + link)).abs() < 1e-9 * thrust);
    // The link carries at least the kite and KCU weight (plus part of the hanging tether).
    let kite_weight = (params.kcu_mass + params.kite.masses.iter().sum::<f64>()) * params.gravity;
    assert!(link > kite_weight);
}

#[test]
fn hovering_drone_holds_the_kite_in_wind_with_the_tether_free_of_the_ground() {
    // 4 m/s of the MIL-F-8785C shear at 20 ft, steady (below the 5.2-6.4 m/s the kite needs to
    // park, so it hangs on the link): the default hover tether length is the lift-off
    // length, so the tether hangs free of the ground and the static start converges in wind.
    let mut cfg = SystemConfig::default();
    cfg.wind.w20 = 4.0;
    cfg.wind.turbulence = false;
    let options = SimOptions {
        case: Case::Hover,
        duration: 30.0,
        hover_height: 30.0,
        ..SimOptions::default()
    };
    let length = options.tether_length().unwrap();
    // KCU at 30 m and 60° elevation: chord 34.64 m, lift-off catenary a = 7.59 m.
    assert!((36.0..37.5).contains(&length), "{length}");
    let r = simulate(&cfg, &options).unwrap();
    let rec = &r.record;
    let pts = r.point_names.len();
    let index = |name: &str| r.point_names.iter().position(|p| p == name).unwrap();
    let at = |k: usize, i: usize| {
        let o = (k * pts + i) * 3;
        [rec.positions[o], rec.positions[o + 1], rec.positions[o + 2]]
    };
    let (drone, top) = (index("drone"), index("top"));
    // At the start every tether particle is above the ground.
    for j in 0..r
        .point_names
        .iter()
        .filter(|p| p.starts_with("tether"))
        .count()
    {
        assert!(at(0, j)[2] > 0.0, "particle {j} at {:?}", at(0, j));
    }
    let n = rec.len();
    let d0 = at(0, drone);
    let drift = |k: usize| {
        let d = at(k, drone);
        ((d[0] - d0[0]).powi(2) + (d[1] - d0[1]).powi(2) + (d[2] - d0[2]).powi(2)).sqrt()
    };
    let worst = (0..n).map(drift).fold(0.0f64, f64::max);
    let offset = at(n - 1, top)[0] - at(n - 1, drone)[0];
    eprintln!(
        "hover in 4 m/s: tether {length:.3} m, drone drift at most {worst:.2e} m, \
         kite {offset:.2} m downwind of the drone, link {:.1} N",
        rec.link_force[n - 1]
    );
    // The start is the static hanging state in this wind and the hold's feed-forward the
    // thrust that holds the drone there (link pull and drag included): the drone stays
    // within 1e-6 m of its start (measured 4.9e-8 m).
    assert!(worst < 1e-6, "{worst}");
    // The drag blows the hanging kite downwind of the drone (0.89 m), and the link stays
    // taut.
    assert!(offset > 0.2, "{offset}");
    assert!(rec.link_force.iter().all(|&f| f > 0.0));
}

#[test]
fn a_hover_the_drone_cannot_hold_is_a_config_error() {
    // KCU 500 m up in calm air: drone, kite, KCU and 614 m of tether need 232.8 N, more than
    // the drone's T_max = 229.2 N.
    let options = SimOptions {
        case: Case::Hover,
        duration: 1.0,
        hover_height: 500.0,
        ..SimOptions::default()
    };
    match simulate(&steady(0.0), &options) {
        Err(Error::Config { field, .. }) => assert_eq!(field, "hover_height"),
        other => panic!("expected a config error, got {other:?}"),
    }
}

#[test]
fn reel_in_stops_at_the_minimal_tether_length() {
    // Reel-in at 1 m/s from 100 m to 90 m in steady 10 m/s wind: the winch ramps at its
    // 4 m/s² limit (0.25 s, losing 0.125 s against an instant start) and its speed
    // controller (10 1/s) follows, so the 10 m are reeled in after ≈ 10.125 s (+ a few 0.05 s of loop
    // lag). The minimal-length event is located on the dense output to event_tol = 1e-12 s,
    // so the last sample holds 90 m to the integrator's accuracy, not to a control period.
    let options = SimOptions {
        case: Case::ReelOut,
        duration: 30.0,
        reel_speed: -1.0,
        min_tether_length: 90.0,
        ..SimOptions::default()
    };
    let r = simulate(&steady(10.0), &options).unwrap();
    let t_end = *r.record.t.last().unwrap();
    let l_end = *r.record.tether_length.last().unwrap();
    assert!((l_end - 90.0).abs() < 1e-9, "l = {l_end}");
    assert!((t_end - 10.125).abs() < 0.1, "t = {t_end}");
    assert_eq!(r.events.len(), 1, "{:?}", r.events);
    assert_eq!(r.events[0].0, "minimal tether length");
    assert_eq!(r.events[0].1, t_end);
    assert_eq!(r.outcome.reason, StopReason::MinTetherLength);
    assert_eq!(r.outcome.t, t_end);
}

#[test]
fn reel_out_stops_when_the_drum_is_full() {
    // A 110 m drum and 2 m/s from 100 m: the ramp (0.5 s at 4 m/s², 0.25 s lost) and the
    // controller lag put the end near 5.25 s; the event holds 110 m to the integrator's
    // accuracy.
    let mut cfg = steady(10.0);
    cfg.winch.drum_capacity = 110.0;
    let options = SimOptions {
        case: Case::ReelOut,
        duration: 30.0,
        reel_speed: 2.0,
        ..SimOptions::default()
    };
    let r = simulate(&cfg, &options).unwrap();
    assert_eq!(r.outcome.reason, StopReason::DrumFull);
    let l_end = *r.record.tether_length.last().unwrap();
    assert!((l_end - 110.0).abs() < 1e-9, "l = {l_end}");
    assert!((r.outcome.t - 5.25).abs() < 0.2, "t = {}", r.outcome.t);
    // A start beyond the drum is bad input, named.
    let long = SimOptions {
        tether_length: Some(120.0),
        ..options
    };
    match simulate(&cfg, &long) {
        Err(Error::Config { field, .. }) => assert_eq!(field, "tether_length"),
        other => panic!("expected a config error, got {other:?}"),
    }
}

#[test]
fn hovering_drone_stops_when_its_battery_is_empty() {
    // Calm air, the drone holding the hanging kite: it draws P(T) = sqrt(T³/(2 ρ A_p))/η_e
    // (eq. 9's momentum theory) for a thrust near its weight plus the kite's, so the battery
    // sized for t_L = 180 s at T_max = λ × that weight lasts t_L (T_max/T)^1.5, 237 s for
    // λ = 1.2 if the drone carried the whole kite and tether; the winch carries part of the
    // hanging tether, so T is lower and it lasts longer (measured 257.7 s). The run must
    // end there, not fly on.
    let cfg = steady(0.0);
    let options = SimOptions {
        case: Case::Hover,
        duration: 600.0,
        tether_length: Some(100.0),
        hover_height: 30.0,
        output_rate: 1.0,
        ..SimOptions::default()
    };
    let r = simulate(&cfg, &options).unwrap();
    assert_eq!(r.outcome.reason, StopReason::BatteryEmpty);
    let p = kitevtol_core::model::PlantParams::new(&cfg, 6, Default::default()).unwrap();
    // The energy drawn is the battery's to one control sample's worth.
    assert!(r.drone_energy >= p.battery_energy);
    assert!(r.drone_energy - p.battery_energy < 0.05 * p.drone_power(p.max_thrust));
    // Independent of the run's bookkeeping: E_B / P(mean recorded thrust).
    let thrust = mean(&r.record.thrust);
    let t_pred = p.battery_energy / p.drone_power(thrust);
    assert!(
        (r.outcome.t - t_pred).abs() < 2.0,
        "{} vs {t_pred}",
        r.outcome.t
    );
    assert!(
        r.outcome.t > 237.0 && r.outcome.t < 300.0,
        "{}",
        r.outcome.t
    );
}
