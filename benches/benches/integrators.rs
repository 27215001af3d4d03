//! Integrators on the stiff test problems: work and wall time per simulated second.
//!
//! Before timing, each case prints its counters (steps, RHS calls, Jacobians, LU
//! factorisations) and its error against a tight reference, so speed is read with accuracy.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use kitevtol_core::integrate::test_problems::{SpringChain, Tether3d};
use kitevtol_core::integrate::{Events, Integrator, IntegratorOptions, Method, OdeSystem, Stats};

/// Control period of the simulator loop [s] (100 Hz, zero-order hold).
const DT_CONTROL: f64 = 0.01;

fn opts(method: Method, tol: f64) -> IntegratorOptions {
    IntegratorOptions {
        rtol: tol,
        atol: tol,
        ..IntegratorOptions::with_method(method)
    }
}

/// One simulated second of the free stiff chain.
fn chain_second(c: &SpringChain, x0: &[f64], o: &IntegratorOptions) -> (Vec<f64>, Stats) {
    let mut it = Integrator::new(o, c.dim()).unwrap();
    let mut ev = Events::none();
    it.reset(0.0, x0, &mut ev).unwrap();
    it.advance_to(c, 1.0, &mut ev).unwrap();
    (it.x().to_vec(), it.stats())
}

/// The simulator's pattern: inputs (the kite's lift, 600 N ± 100 N at 0.5 Hz) changed every
/// control period, plant advanced to the next sample with the input held.
fn control_loop(
    sys: &Tether3d,
    x0: &[f64],
    o: &IntegratorOptions,
    t_end: f64,
) -> (Vec<f64>, Stats) {
    let mut sys = *sys;
    let mut it = Integrator::new(o, sys.dim()).unwrap();
    let mut ev = Events::none();
    it.reset(0.0, x0, &mut ev).unwrap();
    let steps = (t_end / DT_CONTROL).round() as usize;
    for k in 0..steps {
        let t = k as f64 * DT_CONTROL;
        sys.lift = 600.0 + 100.0 * (std::f64::consts::PI * t).sin();
        it.inputs_changed();
        it.advance_to(&sys, (k + 1) as f64 * DT_CONTROL, &mut ev)
            .unwrap();
    }
    (it.x().to_vec(), it.stats())
}

/// A settled start: 5 s with constant lift from the straight line.
fn settled(sys: &Tether3d) -> Vec<f64> {
    let o = opts(Method::Ros34pw2, 1e-8);
    let mut it = Integrator::new(&o, sys.dim()).unwrap();
    let mut ev = Events::none();
    it.reset(0.0, &sys.start(), &mut ev).unwrap();
    it.advance_to(sys, 5.0, &mut ev).unwrap();
    it.x().to_vec()
}

fn max_pos_err(a: &[f64], b: &[f64], n_pos: usize) -> f64 {
    a[..n_pos]
        .iter()
        .zip(&b[..n_pos])
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn bench_chain(c: &mut Criterion) {
    let chain = SpringChain::stiff();
    let x0 = chain.slow_start(0.1);
    let (xref, _) = chain_second(&chain, &x0, &opts(Method::Dopri5, 1e-12));
    let mut g = c.benchmark_group("stiff_chain_70_states_1s");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_millis(500));
    for (method, tol) in [
        (Method::Dopri5, 1e-6),
        (Method::Ros34pw2, 1e-6),
        (Method::Ros34pw2, 1e-4),
    ] {
        let o = opts(method, tol);
        let (x, s) = chain_second(&chain, &x0, &o);
        println!(
            "chain {method:?} tol {tol:e}: max position error {:.2e} m; {s:?}",
            max_pos_err(&x, &xref, chain.n + 1)
        );
        g.bench_function(format!("{method:?}_tol{tol:e}"), |b| {
            b.iter(|| chain_second(black_box(&chain), black_box(&x0), &o))
        });
    }
    g.finish();
}

fn bench_tether(c: &mut Criterion) {
    let long = Tether3d::plant_like();
    let short = Tether3d {
        n: 6,
        length: 10.0,
        ..long
    };
    for (name, sys) in [
        ("tether_50m_66_states", long),
        ("tether_10m_36_states", short),
    ] {
        let x0 = settled(&sys);
        let (xref, _) = control_loop(&sys, &x0, &opts(Method::Dopri5, 1e-11), 1.0);
        let (xref10, _) = control_loop(&sys, &x0, &opts(Method::Dopri5, 1e-11), 10.0);
        let (x10, s10) = control_loop(&sys, &x0, &IntegratorOptions::default(), 10.0);
        println!(
            "{name} default options over 10 s: max position error {:.2e} m; {s10:?}",
            max_pos_err(&x10, &xref10, 3 * sys.n)
        );
        let mut g = c.benchmark_group(format!("{name}_control_loop_100Hz_1s"));
        g.sample_size(10)
            .measurement_time(Duration::from_secs(3))
            .warm_up_time(Duration::from_millis(500));
        for (method, tol) in [
            (Method::Dopri5, 1e-4),
            (Method::BogackiShampine3, 1e-4),
            (Method::Ros34pw2, 1e-3),
            (Method::Ros34pw2, 1e-4),
            (Method::Ros34pw2, 1e-6),
        ] {
            let o = opts(method, tol);
            let (x, s) = control_loop(&sys, &x0, &o, 1.0);
            println!(
                "{name} {method:?} tol {tol:e}: max position error {:.2e} m; {s:?}",
                max_pos_err(&x, &xref, 3 * sys.n)
            );
            g.bench_function(format!("{method:?}_tol{tol:e}"), |b| {
                b.iter(|| control_loop(black_box(&sys), black_box(&x0), &o, 1.0))
            });
        }
        g.finish();
    }
}

fn bench_rhs(c: &mut Criterion) {
    let sys = Tether3d::plant_like();
    let x = settled(&sys);
    let mut dx = vec![0.0; sys.dim()];
    c.bench_function("tether3d_66_rhs", |b| {
        b.iter(|| sys.rhs(0.0, black_box(&x), &mut dx))
    });
}

criterion_group!(benches, bench_rhs, bench_chain, bench_tether);
criterion_main!(benches);
