//! Cost of one WindField query, of advancing a Dryden process one step, and of building a
//! field (default configuration, W20 = 8 m/s, 300 s).

use criterion::{Criterion, criterion_group, criterion_main};
use kitevtol_core::config::WindConfig;
use kitevtol_core::wind::{DrydenTurbulence, Wind, WindField};
use nalgebra::Vector3;
use std::hint::black_box;

fn wind(c: &mut Criterion) {
    let config = WindConfig::default();
    let field = match WindField::new(&config, 300.0) {
        Ok(f) => f,
        Err(e) => panic!("default wind config must build: {e}"),
    };
    // A tether of 16 particles from the ground to 150 m, queried at a moving time.
    let points: Vec<Vector3<f64>> = (0..16)
        .map(|i| Vector3::new(6.0 * i as f64, 0.5, 10.0 * i as f64))
        .collect();
    let mut t = 0.0;
    c.bench_function("wind_field_velocity (one query)", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % points.len();
            t += 0.0137;
            if t > 300.0 {
                t -= 300.0;
            }
            black_box(field.velocity(black_box(&points[i]), black_box(t)))
        })
    });
    let mut turb = match DrydenTurbulence::new(8.0, 1) {
        Ok(d) => d,
        Err(e) => panic!("{e}"),
    };
    let mut h = 0.0;
    c.bench_function("dryden_advance (one step, h and V changing)", |b| {
        b.iter(|| {
            h += 0.37;
            if h > 150.0 {
                h -= 150.0;
            }
            let _ = turb.advance(black_box(h), black_box(12.0), black_box(0.01));
            black_box(turb.gust(h))
        })
    });
    let mut group = c.benchmark_group("construction");
    group.sample_size(10);
    group.bench_function("wind_field_new (default config, 300 s)", |b| {
        b.iter(|| {
            black_box(
                WindField::new(black_box(&config), 300.0).map(|f| f.covers(&Vector3::zeros(), 0.0)),
            )
        })
    });
    group.finish();
}

criterion_group!(benches, wind);
criterion_main!(benches);
