//! One scenario run in a release build, for measurements and the validation tables:
//!
//! `target/release/examples/scenario_once NAME [OPTIONS_JSON [SERIES_CSV]]`
//!
//! with NAME = assisted-launch | mast-launch | landing and OPTIONS_JSON the scenario options
//! as JSON (e.g. `'{"w20": 7, "reel_speed": 2, "seed": 3}'`); SERIES_CSV, if given, is
//! written with the scalar series, the altitudes of kite top and drone and the drone's total
//! thrust, one row per output sample.
//! Prints one JSON line: the verdict, the phases, the metrics, the integrator counters, wall
//! time and real-time factor, and `stats`: mean and standard deviation of the pitch, the reel
//! speed and the elevation over the winch's force-controlled phase (reel-in or reel-out;
//! `null` in the assisted launch), of the heading over the whole run, and the largest elevation
//! of the kite top in the x_W z_W plane (radians, m/s).

use kitevtol_core::SystemConfig;
use kitevtol_core::scenario::{Phase, Scenario, ScenarioOptions, run_scenario};

/// Mean and standard deviation of `x`, `null` when empty.
fn mean_std(x: &[f64]) -> String {
    if x.is_empty() {
        return "null".into();
    }
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
    format!("[{mean}, {}]", var.sqrt())
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let name = args.first().map_or("assisted-launch", String::as_str);
    let json = args.get(1).map_or("{}", String::as_str);
    let outcome = Scenario::from_name(name).and_then(|scenario| {
        let options = ScenarioOptions::from_json_str(scenario, json)?;
        run_scenario(&SystemConfig::default(), scenario, &options)
    });
    let r = match outcome {
        Ok(r) => r,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    if let Some(path) = args.get(2) {
        let columns = r.series.scalars();
        let names: Vec<&str> = columns.iter().map(|(k, _)| *k).collect();
        let mut csv = names.join(",") + ",kite_z,drone_z,thrust\n";
        let (kite, drone, thrust) = (
            &r.series.kite_position,
            &r.series.drone_position,
            &r.series.thrust,
        );
        for k in 0..r.series.len() {
            let row: Vec<String> = columns.iter().map(|(_, x)| x[k].to_string()).collect();
            let f = &thrust[3 * k..3 * k + 3];
            let f = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
            let (kz, dz) = (kite[3 * k + 2], drone[3 * k + 2]);
            csv += &format!("{},{kz},{dz},{f}\n", row.join(","));
        }
        if let Err(e) = std::fs::write(path, csv) {
            eprintln!("{path}: {e}");
            std::process::exit(2);
        }
    }
    // A metric that is not finite (the clearance of a run that never started) prints as null.
    let metrics: Vec<String> = r
        .metrics
        .named()
        .iter()
        .map(|(k, v)| match v {
            Some(v) if v.is_finite() => format!("\"{k}\": {v}"),
            _ => format!("\"{k}\": null"),
        })
        .collect();
    let phases: Vec<String> = r
        .phases
        .iter()
        .map(|(p, t)| format!("[\"{}\", {t}]", p.name()))
        .collect();
    // Samples of the force-controlled phase (reel-in or reel-out), by index into r.phases.
    let winch_phase = r
        .phases
        .iter()
        .position(|(p, _)| matches!(p, Phase::ReelIn | Phase::ReelOut));
    let pick = |x: &[f64]| -> Vec<f64> {
        let in_phase = |k: &usize| Some(r.series.phase[*k] as usize) == winch_phase;
        (0..x.len()).filter(in_phase).map(|k| x[k]).collect()
    };
    // The elevation in the x_W z_W plane, atan2(z, x) of B: past 90° the kite is upwind of
    // the winch (the paper's β > 90°, Fig. 21); the elevation of the outputs stops at 90°.
    let kite = &r.series.kite_position;
    let plane_elevation = (0..r.series.len())
        .map(|k| kite[3 * k + 2].atan2(kite[3 * k]))
        .fold(f64::NEG_INFINITY, f64::max);
    let stats = format!(
        "{{\"pitch\": {}, \"reel_speed\": {}, \"elevation\": {}, \"heading\": {}, \
         \"max_plane_elevation\": {}}}",
        mean_std(&pick(&r.series.pitch)),
        mean_std(&pick(&r.series.reel_speed)),
        mean_std(&pick(&r.series.elevation)),
        mean_std(&r.series.heading),
        if plane_elevation.is_finite() {
            plane_elevation.to_string()
        } else {
            "null".into()
        }
    );
    let s = r.stats;
    println!(
        "{{\"scenario\": \"{}\", \"options\": {json}, \"success\": {}, \"reason\": \"{}\", \
         \"t\": {}, \"message\": \"{}\", \"phases\": [{}], \"metrics\": {{{}}}, \
         \"steps\": {}, \"rhs_calls\": {}, \"factorizations\": {}, \"wall_time\": {}, \
         \"real_time_factor\": {}, \"max_thrust\": {}, \"stats\": {}}}",
        r.scenario.name(),
        r.verdict.success(),
        r.verdict.reason(),
        r.verdict.t,
        r.verdict.message.replace('"', "'"),
        phases.join(", "),
        metrics.join(", "),
        s.accepted,
        s.rhs_calls,
        s.factorizations,
        r.wall_time,
        r.real_time_factor,
        r.max_thrust,
        stats
    );
}
