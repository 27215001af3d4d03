//! Right-hand side of the coupled plant (kite + KCU + tether + winch + drone) at the parked
//! state, for 6 and 30 tether segments (target ≤ 0.5 µs for 6 segments), in uniform wind and
//! in the default configuration's turbulent `WindField` (11 or 35 wind queries per call), and
//! the plant's Jacobians: the element one the stiff integrator uses and the grouped
//! finite differences (38 RHS calls) it replaced.

use criterion::{Criterion, criterion_group, criterion_main};
use kitevtol_core::SystemConfig;
use kitevtol_core::integrate::OdeSystem;
use kitevtol_core::model::{Plant, PlantOptions, PlantParams, parked_state};
use kitevtol_core::wind::{UniformWind, WindField};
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
        let field = WindField::new(&cfg.wind, 100.0).expect("default wind");
        let turbulent = Plant::new(plant.params.clone(), field);
        c.bench_function(&format!("plant_rhs_{segments}_segments_turbulent"), |b| {
            b.iter(|| turbulent.rhs(black_box(3.0), black_box(&x), black_box(&mut dx)))
        });
        let n = plant.dim();
        let mut fx = vec![0.0; n];
        plant.rhs(0.0, &x, &mut fx);
        let (mut jac, mut scratch) = (vec![0.0; n * n], vec![0.0; 2 * n]);
        c.bench_function(&format!("plant_jacobian_{segments}_segments"), |b| {
            b.iter(|| plant.jacobian(black_box(0.0), black_box(&x), &fx, &mut jac, &mut scratch))
        });
        c.bench_function(
            &format!("plant_grouped_jacobian_{segments}_segments"),
            |b| {
                b.iter(|| {
                    plant.grouped_jacobian(
                        black_box(0.0),
                        black_box(&x),
                        &fx,
                        &mut jac,
                        &mut scratch,
                    )
                })
            },
        );
    }
}

criterion_group!(benches, bench_rhs);
criterion_main!(benches);
