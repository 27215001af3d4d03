//! reel_map on the 200 × 200 grid of figures 5/6 (v_w ∈ [5, 15] m/s × v_ro ∈ [−3, 3] m/s,
//! Θ_t = −7.5°). Target: under 20 ms on one core (run with RAYON_NUM_THREADS=1 as well).

use criterion::{Criterion, criterion_group, criterion_main};
use kitevtol_core::SystemConfig;
use kitevtol_core::analysis::{PointKite, reel_map};
use std::hint::black_box;

fn axis(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

fn bench(c: &mut Criterion) {
    let kite = PointKite::new(&SystemConfig::default()).expect("default config is valid");
    let winds = axis(5.0, 15.0, 200);
    let reels = axis(-3.0, 3.0, 200);
    let pitch = (-7.5f64).to_radians();
    c.bench_function("reel_map 200x200", |b| {
        b.iter(|| reel_map(black_box(&kite), &winds, &reels, pitch).expect("valid grid"))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
