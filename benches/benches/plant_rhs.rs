//! Right-hand side of the coupled plant (kite + KCU + tether + winch + drone) at the parked
//! state, for 6 and 30 tether segments (target ≤ 0.5 µs for 6 segments).

use criterion::{Criterion, criterion_group, criterion_main};
use kitevtol_core::SystemConfig;
use kitevtol_core::integrate::OdeSystem;
use kitevtol_core::model::{Plant, PlantOptions, PlantParams, parked_state};
use kitevtol_core::wind::UniformWind;
use nalgebra::Vector3;
use std::hint::black_box;

fn bench_rhs(c: &mut Criterion) {
    let cfg = SystemConfig::default();
    for segments in [6, 30] {
        let params =
            PlantParams::new(&cfg, segments, PlantOptions::default()).expect("default config");
        let plant = Plant::new(params, UniformWind(Vector3::new(10.0, 0.0, 0.0)));
        let x = parked_state(&plant, 100.0).expect("parked state").state;
        let mut dx = vec![0.0; plant.dim()];
        c.bench_function(&format!("plant_rhs_{segments}_segments"), |b| {
            b.iter(|| plant.rhs(black_box(0.0), black_box(&x), black_box(&mut dx)))
        });
    }
}

criterion_group!(benches, bench_rhs);
criterion_main!(benches);
