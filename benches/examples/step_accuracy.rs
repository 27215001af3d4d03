//! Accuracy against cost of the bench's whole run (`kitevtol_benches::whole_run`, 6 segments,
//! 20 Hz control, turbulence of the default configuration) for integrator settings given on
//! the command line, each compared with a reference run at rtol = atol = 1e-8:
//!
//! `target/release/examples/step_accuracy CASE T SPEC…` with CASE = parked | reel, T the
//! simulated seconds and each SPEC `rtol,jacobian_max_age[,fixed_step]` (rtol = atol;
//! `fixed_step` > 0 switches the error control off and steps by that size [s]).
//!
//! Prints per setting the accepted steps, RHS calls, Jacobians and LUs, and the largest
//! differences from the reference over all control samples: position (any coordinate of any
//! point) [mm], tether force at the winch [% of the reference's mean] and tangential heading
//! Ψ_t [deg]. A setting whose run
//! diverges stops the program with the integrator's error (time and reason).

use kitevtol_benches::{Case, RunResult, Setup, Variant, setup, whole_run};
use kitevtol_core::integrate::IntegratorOptions;

/// Control rate of the runs [Hz].
const CONTROL_HZ: f64 = 20.0;

fn run(s: &mut Setup, case: Case, options: &IntegratorOptions, t_end: f64) -> RunResult {
    whole_run(s, case, Variant::Shipped, options, CONTROL_HZ, t_end)
}

fn options(spec: &str) -> IntegratorOptions {
    let p: Vec<f64> = spec
        .split(',')
        .map(|v| {
            v.parse()
                .expect("SPEC is rtol,jacobian_max_age[,fixed_step]")
        })
        .collect();
    assert!(p.len() >= 2, "SPEC is rtol,jacobian_max_age[,fixed_step]");
    IntegratorOptions {
        rtol: p[0],
        atol: p[0],
        jacobian_max_age: p[1] as u32,
        fixed_step: p.get(2).copied().unwrap_or(0.0),
        ..IntegratorOptions::default()
    }
}

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    assert!(a.len() >= 3, "usage: step_accuracy parked|reel T SPEC…");
    let case = match a[0].as_str() {
        "parked" => Case::Parked,
        "reel" => Case::ReelOut,
        other => panic!("CASE is parked or reel, not {other:?}"),
    };
    let t_end: f64 = a[1].parse().expect("T in seconds");
    let mut s = setup(6, true, t_end);
    let reference = IntegratorOptions {
        rtol: 1e-8,
        atol: 1e-8,
        max_steps: u64::MAX,
        ..IntegratorOptions::default()
    };
    let r0 = run(&mut s, case, &reference, t_end);
    let dt = 1.0 / CONTROL_HZ;
    let outputs = |s: &Setup, r: &RunResult| -> Vec<(f64, f64)> {
        let o = r.samples.iter().enumerate();
        o.map(|(k, x)| s.plant.outputs(k as f64 * dt, x))
            .map(|o| (o.tether_force, o.heading))
            .collect()
    };
    let o0 = outputs(&s, &r0);
    let f_mean = o0.iter().map(|o| o.0).sum::<f64>() / o0.len() as f64;
    let n_pos = 3 * s.plant.layout().points();
    println!(
        "reference (rtol = atol = 1e-8): {} steps; mean winch force {f_mean:.1} N",
        r0.stats.accepted
    );
    for spec in &a[2..] {
        let r = run(&mut s, case, &options(spec), t_end);
        let o = outputs(&s, &r);
        let pairs = r.samples.iter().zip(&r0.samples);
        let dp = pairs
            .flat_map(|(x, y)| x[..n_pos].iter().zip(&y[..n_pos]))
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        let (df, dpsi) = o.iter().zip(&o0).fold((0.0f64, 0.0f64), |(f, p), (a, b)| {
            (f.max((a.0 - b.0).abs()), p.max((a.1 - b.1).abs()))
        });
        let st = r.stats;
        println!(
            "{spec:>16}: steps {:5}  rhs {:6}  jac {:5}  lu {:5}  position {:6.2} mm  \
             force {:.3} %  heading {:.4} deg",
            st.accepted,
            st.rhs_calls,
            st.jacobians,
            st.factorizations,
            dp * 1e3,
            df / f_mean * 100.0,
            dpsi.to_degrees()
        );
    }
}
