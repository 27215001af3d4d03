//! Error against cost of the integrator settings given on the command line, each compared with
//! a tight reference run of the same problem (driven by `benches/work_precision.py`):
//!
//! `target/release/examples/work_precision CASE T REPEAT REF SPEC…`
//!
//! - CASE = parked | reel: the bench's whole run (`kitevtol_benches::whole_run`: 6 segments,
//!   100 m tether, 20 Hz control, the default turbulent wind), parked or reeling out at 1 m/s;
//!   launch: the default assisted launch (`run_scenario`, 20 Hz control, 10 Hz output);
//! - T the simulated seconds (the launch's time limit);
//! - REPEAT the runs per setting (the wall time is the best of them);
//! - REF and each SPEC a setting `method,rtol,jacobian_max_age[,filtered|,fixed=H]` (rtol =
//!   atol; `filtered` sets `filter_error`; `fixed=H` steps H seconds without error control,
//!   for the cost of a step size under callgrind); REF = none runs
//!   the settings without a reference (for instruction counts under callgrind: with no SPEC
//!   the program only builds the problem, whose count is then subtracted).
//!
//! Prints one JSON line per setting: the integrator counters, the wall time [s] and, against
//! the reference over all samples (control samples of the whole runs, output samples of the
//! launch), the largest difference of the winch tether force [% of the reference's mean] and
//! of any position coordinate of any point [m]. A run that fails prints its error instead.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::Instant;

use kitevtol_benches::{Case, Setup, Variant, setup, whole_run};
use kitevtol_core::SystemConfig;
use kitevtol_core::integrate::{IntegratorOptions, Method, Stats};
use kitevtol_core::scenario::{Scenario, ScenarioOptions, run_scenario};

/// Control rate of the whole runs [Hz].
const CONTROL_HZ: f64 = 20.0;

/// The problem.
enum Problem {
    Whole(Case, Box<Setup>),
    Launch,
}

/// What one run gives: per sample the winch force [N] and the positions of all points [m].
struct Trace {
    force: Vec<f64>,
    positions: Vec<Vec<f64>>,
    stats: Stats,
}

fn parse(spec: &str) -> (String, IntegratorOptions) {
    let p: Vec<&str> = spec.split(',').collect();
    let extra = p.get(3).copied();
    let fixed = extra.and_then(|e| e.strip_prefix("fixed="));
    assert!(
        p.len() == 3 || (p.len() == 4 && (extra == Some("filtered") || fixed.is_some())),
        "SPEC is method,rtol,jacobian_max_age[,filtered|,fixed=H]: {spec:?}"
    );
    let method = Method::from_name(p[0]).unwrap_or_else(|e| panic!("{e}"));
    let tol: f64 = p[1].parse().expect("rtol");
    let age: u32 = p[2].parse().expect("jacobian_max_age");
    let o = IntegratorOptions {
        method,
        rtol: tol,
        atol: tol,
        jacobian_max_age: age,
        filter_error: extra == Some("filtered"),
        fixed_step: fixed.map_or(0.0, |h| h.parse().expect("fixed=H, H the step [s]")),
        max_steps: u64::MAX,
        ..IntegratorOptions::default()
    };
    let name = match (o.filter_error, fixed) {
        (true, _) => format!("{}+filter", p[0]),
        (_, Some(h)) => format!("{}+fixed{h}", p[0]),
        _ => p[0].to_string(),
    };
    (name, o)
}

fn run(problem: &mut Problem, o: &IntegratorOptions, t_end: f64) -> Result<Trace, String> {
    match problem {
        Problem::Whole(case, s) => {
            let case = *case;
            let r = catch_unwind(AssertUnwindSafe(|| {
                whole_run(s, case, Variant::Shipped, o, CONTROL_HZ, t_end)
            }))
            .map_err(|e| {
                e.downcast_ref::<String>()
                    .cloned()
                    .unwrap_or_else(|| "the run panicked".into())
            })?;
            let dt = 1.0 / CONTROL_HZ;
            let n_pos = 3 * s.plant.layout().points();
            let force = (r.samples.iter().enumerate())
                .map(|(k, x)| s.plant.outputs(k as f64 * dt, x).tether_force)
                .collect();
            let positions = r.samples.iter().map(|x| x[..n_pos].to_vec()).collect();
            Ok(Trace {
                force,
                positions,
                stats: r.stats,
            })
        }
        Problem::Launch => {
            let options = ScenarioOptions {
                time_limit: Some(t_end),
                integrator: o.clone(),
                ..ScenarioOptions::default()
            };
            let r = run_scenario(&SystemConfig::default(), Scenario::AssistedLaunch, &options)
                .map_err(|e| e.to_string())?;
            let ser = &r.series;
            let per = ser.positions.len() / ser.t.len().max(1);
            Ok(Trace {
                force: ser.tether_force.clone(),
                positions: ser.positions.chunks(per).map(<[f64]>::to_vec).collect(),
                stats: r.stats,
            })
        }
    }
}

/// Largest force difference [% of the reference's mean] and position difference [m] over the
/// samples both runs have.
fn errors(r: &Trace, reference: &Trace) -> (f64, f64) {
    let mean = reference.force.iter().sum::<f64>() / reference.force.len() as f64;
    let df = (r.force.iter().zip(&reference.force))
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let dp = (r.positions.iter().zip(&reference.positions))
        .flat_map(|(x, y)| x.iter().zip(y))
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    (100.0 * df / mean, dp)
}

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    assert!(
        a.len() >= 4,
        "usage: work_precision parked|reel|launch T REPEAT REF|none SPEC…"
    );
    let t_end: f64 = a[1].parse().expect("T in seconds");
    let repeat: usize = a[2].parse().expect("REPEAT");
    let mut problem = match a[0].as_str() {
        "parked" => Problem::Whole(Case::Parked, Box::new(setup(6, true, t_end))),
        "reel" => Problem::Whole(Case::ReelOut, Box::new(setup(6, true, t_end))),
        "launch" => Problem::Launch,
        other => panic!("CASE is parked, reel or launch, not {other:?}"),
    };
    let reference = (a[3] != "none").then(|| {
        let (_, o) = parse(&a[3]);
        let r = run(&mut problem, &o, t_end).expect("the reference run integrates");
        println!(
            "{{\"reference\": \"{}\", \"steps\": {}, \"samples\": {}}}",
            a[3],
            r.stats.accepted,
            r.force.len()
        );
        r
    });
    for spec in &a[4..] {
        let (method, o) = parse(spec);
        let mut best = f64::INFINITY;
        let mut last = None;
        for _ in 0..repeat.max(1) {
            let start = Instant::now();
            let r = run(&mut problem, &o, t_end);
            best = best.min(start.elapsed().as_secs_f64());
            last = Some(r);
        }
        let head = format!(
            "\"case\": \"{}\", \"t\": {t_end}, \"method\": \"{method}\", \"rtol\": {}, \"age\": {}",
            a[0], o.rtol, o.jacobian_max_age
        );
        match last.expect("one run") {
            Err(e) => println!("{{{head}, \"error\": {:?}}}", e),
            Ok(r) => {
                let s = r.stats;
                let (df, dp) = reference
                    .as_ref()
                    .map_or((f64::NAN, f64::NAN), |r0| errors(&r, r0));
                let num = |v: f64| {
                    if v.is_finite() {
                        v.to_string()
                    } else {
                        "null".into()
                    }
                };
                println!(
                    "{{{head}, \"steps\": {}, \"rejected\": {}, \"rhs_calls\": {}, \
                     \"jacobians\": {}, \"lus\": {}, \"samples\": {}, \"wall\": {best}, \
                     \"force_error\": {}, \"position_error\": {}}}",
                    s.accepted,
                    s.rejected,
                    s.rhs_calls,
                    s.jacobians,
                    s.factorizations,
                    r.force.len(),
                    num(df),
                    num(dp)
                );
            }
        }
    }
}
