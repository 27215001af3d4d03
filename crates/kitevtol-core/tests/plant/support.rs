//! Test helpers: a fixed-step classical Runge-Kutta integrator (test-local; the shipped
//! integrators live in src/integrate/) and plant constructors.

use kitevtol_core::SystemConfig;
use kitevtol_core::integrate::OdeSystem;
use kitevtol_core::model::{Plant, PlantOptions, PlantParams};
use kitevtol_core::wind::UniformWind;
use nalgebra::Vector3;

/// Integrates `sys` from `t0` over `steps` steps of `h` with classical RK4, calling
/// `observe(t, x)` after every step.
pub fn rk4(
    sys: &impl OdeSystem,
    t0: f64,
    x: &mut [f64],
    h: f64,
    steps: usize,
    mut observe: impl FnMut(f64, &[f64]),
) {
    let n = x.len();
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
    );
    let mut t = t0;
    for _ in 0..steps {
        sys.rhs(t, x, &mut k1);
        for i in 0..n {
            tmp[i] = x[i] + 0.5 * h * k1[i];
        }
        sys.rhs(t + 0.5 * h, &tmp, &mut k2);
        for i in 0..n {
            tmp[i] = x[i] + 0.5 * h * k2[i];
        }
        sys.rhs(t + 0.5 * h, &tmp, &mut k3);
        for i in 0..n {
            tmp[i] = x[i] + h * k3[i];
        }
        sys.rhs(t + h, &tmp, &mut k4);
        for i in 0..n {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        t += h;
        observe(t, x);
    }
}

/// A plant in uniform wind `wind` [m/s] along x with `segments` segments.
pub fn plant(
    cfg: &SystemConfig,
    segments: usize,
    options: PlantOptions,
    wind: f64,
) -> Plant<UniformWind> {
    let params = PlantParams::new(cfg, segments, options).expect("valid test configuration");
    Plant::new(params, UniformWind(Vector3::new(wind, 0.0, 0.0)))
}
