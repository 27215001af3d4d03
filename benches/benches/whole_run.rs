//! Whole runs of the real plant (issue 4): 6 segments, 100 m tether, parked start, 100 s with
//! ROS34PW2 at its default options, inputs held between control samples, the state recorded
//! at every control sample.
//!
//! Before timing, each case prints its real-time factor (simulated time / wall time of one
//! run), its counters, and — for the turbulent cases — the kite position error after 10 s
//! against a DOPRI5 run at rtol = atol = 1e-10 in the same control loop.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use kitevtol_benches::{Case, Setup, Variant, kite_distance, setup, whole_run};
use kitevtol_core::integrate::{IntegratorOptions, Method};

const T_END: f64 = 100.0;

fn tight() -> IntegratorOptions {
    IntegratorOptions {
        rtol: 1e-10,
        atol: 1e-10,
        ..IntegratorOptions::with_method(Method::Dopri5)
    }
}

/// Kite position error at 10 s of `o` against the tight reference.
fn error_10s(s: &mut Setup, case: Case, o: &IntegratorOptions, hz: f64) -> f64 {
    let r = whole_run(s, case, Variant::Shipped, &tight(), hz, 10.0);
    let a = whole_run(s, case, Variant::Shipped, o, hz, 10.0);
    kite_distance(s, r.samples.last().unwrap(), a.samples.last().unwrap())
}

/// On-CPU time of this process [s] (/proc/self/schedstat, ns): on the shared 2-core VM the
/// wall time includes time the bench was descheduled, this does not.
fn cpu_time() -> f64 {
    std::fs::read_to_string("/proc/self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

fn report(s: &mut Setup, name: &str, case: Case, v: Variant, o: &IntegratorOptions, hz: f64) {
    let (mut wall, mut cpu) = (f64::INFINITY, f64::INFINITY);
    let mut r = None;
    for _ in 0..3 {
        let (t0, c0) = (Instant::now(), cpu_time());
        r = Some(whole_run(s, case, v, o, hz, T_END));
        wall = wall.min(t0.elapsed().as_secs_f64());
        cpu = cpu.min(cpu_time() - c0);
    }
    let r = r.unwrap();
    let st = r.stats;
    let last = r.samples.last().unwrap();
    let psi = s.plant.outputs(T_END, last).heading;
    println!(
        "{name}: {:.0}x real time by CPU time ({:.0}x by wall; {:.1} ms CPU per 100 s), steps {} (+{} rejected), \
         RHS {}, Jac {}, LU {}; tether {:.2} m, heading {:.3} deg at 100 s, {} samples",
        T_END / cpu,
        T_END / wall,
        cpu * 1e3,
        st.accepted,
        st.rejected,
        st.rhs_calls,
        st.jacobians,
        st.factorizations,
        s.plant.tether_length(last),
        psi.to_degrees(),
        r.samples.len(),
    );
}

fn bench_whole_run(c: &mut Criterion) {
    let o = IntegratorOptions::default();
    let mut g = c.benchmark_group("whole_run_100s_6_segments");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(4))
        .warm_up_time(Duration::from_millis(500));
    let variants = [
        (Variant::Plain, "plain"),
        (Variant::Reduced, "reduced"),
        (Variant::Shipped, "shipped"),
    ];
    for turbulence in [true, false] {
        let mut s = setup(6, turbulence, T_END);
        let wname = if turbulence { "turbulent" } else { "steady" };
        for (case, cname) in [(Case::Parked, "parked"), (Case::ReelOut, "reel_out")] {
            for hz in [20.0, 50.0, 100.0] {
                let name = format!("{cname}_{wname}_{hz:.0}Hz");
                report(&mut s, &name, case, Variant::Shipped, &o, hz);
            }
            let name = format!("{cname}_{wname}_20Hz");
            if turbulence {
                println!(
                    "{name}: kite position error after 10 s vs DOPRI5 1e-10: {:.2e} m",
                    error_10s(&mut s, case, &o, 20.0)
                );
            }
            for (v, vname) in variants {
                g.bench_function(format!("{name}_{vname}"), |b| {
                    b.iter(|| black_box(whole_run(&mut s, case, v, &o, 20.0, T_END).stats))
                });
            }
        }
    }
    g.finish();
}

criterion_group!(benches, bench_whole_run);
criterion_main!(benches);
