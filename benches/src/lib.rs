//! Shared fixtures of the benches.
//!
//! [`whole_run`]: the real plant (six segments, 100 m tether, parked initial state) integrated
//! in the simulator's pattern — inputs held between control samples (zero-order hold), the
//! state recorded at every control sample — with a bench-local P-D heading feedback and the
//! winch speed controller of `kitevtol_core::control` commanding the motor torque.

use kitevtol_core::SystemConfig;
use kitevtol_core::control::{Controller, WinchSpeedController, WinchSpeedInput, WinchSpeedParams};
use kitevtol_core::integrate::{Events, Integrator, IntegratorOptions, OdeSystem, Stats};
use kitevtol_core::model::{Plant, PlantOptions, PlantParams, WinchInput, parked_state};
use kitevtol_core::wind::WindField;

/// Tether length of the runs [m].
pub const TETHER_LENGTH: f64 = 100.0;

/// Which whole run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Case {
    /// Parked kite, winch held (speed set-point 0).
    Parked,
    /// Reel-out at 1 m/s.
    ReelOut,
}

/// A plant flying in a wind field of the default configuration, and its parked start.
pub struct Setup {
    /// The plant (it owns the wind field).
    pub plant: Plant<WindField>,
    /// The parked state at t = 0 in that wind.
    pub x0: Vec<f64>,
}

/// The default configuration's wind (shear, W20 = 8 m/s, Dryden turbulence, seed 0), or with
/// `turbulence` false the constant-wind variant (the same mean shear, steady); `segments`
/// tether segments, field generated for `duration` seconds. The start is the parked state in
/// the mean wind (the static solver finds no equilibrium in the frozen gusts of t = 0, whose
/// vertical components differ along the tether), so the turbulent run starts with the gusts
/// switching on.
pub fn setup(segments: usize, turbulence: bool, duration: f64) -> Setup {
    let mut cfg = SystemConfig::default();
    cfg.wind.turbulence = false;
    let steady = WindField::new(&cfg.wind, duration).expect("default wind config");
    let params = PlantParams::new(&cfg, segments, PlantOptions::default()).expect("default config");
    let mut plant = Plant::new(params, steady);
    let x0 = parked_state(&plant, TETHER_LENGTH)
        .expect("parked state")
        .state;
    if turbulence {
        cfg.wind.turbulence = true;
        plant.wind = WindField::new(&cfg.wind, duration).expect("default wind config");
    }
    Setup { plant, x0 }
}

/// How the integrator sees the plant (to measure what each structure hint buys, in one run).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    /// Only `dim` and `rhs`: dense forward-difference Jacobian (dim RHS calls), full-size LU.
    Plain,
    /// Plus `second_order_dim`: the stage systems shrink to 3 P + 2.
    Reduced,
    /// The plant as shipped: also the grouped Jacobian (38 RHS calls).
    Shipped,
}

struct Plain<'a>(&'a Plant<WindField>);
impl OdeSystem for Plain<'_> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.0.rhs(t, x, dx)
    }
}

struct Reduced<'a>(&'a Plant<WindField>);
impl OdeSystem for Reduced<'_> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.0.rhs(t, x, dx)
    }
    fn second_order_dim(&self) -> usize {
        self.0.second_order_dim()
    }
}

/// Result of one whole run.
pub struct RunResult {
    /// The state at every control sample t_k = k / control rate, k = 0 … (inclusive of t_end).
    pub samples: Vec<Vec<f64>>,
    /// Integrator counters over the run.
    pub stats: Stats,
}

/// Bench-local heading feedback (the parked kite is unstable in heading open loop, ×1.56 per
/// 2 s; crates/kitevtol-core/tests/plant/steering.rs): u_s = clamp(−2 Ψ_t − 0.5 Ψ̇_t, ±1), the
/// rate by a backward difference over one control period. Not the paper's controller.
fn steering(psi: f64, psi_last: f64, dt: f64) -> f64 {
    (-2.0 * psi - 0.5 * (psi - psi_last) / dt).clamp(-1.0, 1.0)
}

/// Integrates `t_end` seconds with `options`, control at `control_hz` (inputs recomputed from
/// the outputs at every sample and held), the state recorded at every control sample with
/// `advance_to`, as `kitevtol_core::sim` does (no dense output is needed).
pub fn whole_run(
    s: &mut Setup,
    case: Case,
    variant: Variant,
    options: &IntegratorOptions,
    control_hz: f64,
    t_end: f64,
) -> RunResult {
    let plant = &mut s.plant;
    let reel_speed = match case {
        Case::Parked => 0.0,
        Case::ReelOut => 1.0,
    };
    let mut winch = WinchSpeedController::new(WinchSpeedParams::default(), *plant.winch())
        .expect("default winch speed parameters");
    plant.inputs.kite.steering = 0.0;
    let dt = 1.0 / control_hz;
    let mut it = Integrator::new(options, plant.dim()).expect("valid options");
    let mut ev = Events::none();
    it.reset(0.0, &s.x0, &mut ev).expect("finite start");
    let n_ctrl = (t_end / dt).round() as usize;
    let mut samples = Vec::with_capacity(n_ctrl + 1);
    samples.push(s.x0.clone());
    let mut psi_last = plant.outputs(0.0, &s.x0).heading;
    for k in 0..n_ctrl {
        let t = k as f64 * dt;
        let x = it.x();
        let psi = plant.outputs(t, x).heading;
        plant.inputs.kite.steering = steering(psi, psi_last, dt);
        let sensed = WinchSpeedInput {
            set_point: reel_speed,
            omega: x[plant.layout().omega()],
            tension: plant.winch_tension(x),
        };
        plant.inputs.winch = WinchInput::Torque(winch.update(dt, &sensed));
        psi_last = psi;
        it.inputs_changed();
        let t_next = if k + 1 == n_ctrl {
            t_end
        } else {
            (k + 1) as f64 * dt
        };
        let p: &Plant<WindField> = plant;
        match variant {
            Variant::Plain => it.advance_to(&Plain(p), t_next, &mut ev),
            Variant::Reduced => it.advance_to(&Reduced(p), t_next, &mut ev),
            Variant::Shipped => it.advance_to(p, t_next, &mut ev),
        }
        .expect("the run integrates");
        samples.push(it.x().to_vec());
    }
    RunResult {
        samples,
        stats: it.stats(),
    }
}

/// Largest distance [m] between the kite positions (top particle B) of two states.
pub fn kite_distance(s: &Setup, a: &[f64], b: &[f64]) -> f64 {
    let lay = s.plant.layout();
    let i = lay.top();
    (lay.position(a, i) - lay.position(b, i)).norm()
}
