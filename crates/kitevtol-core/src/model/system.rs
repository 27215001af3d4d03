//! The coupled plant: kite + KCU + tether + winch + drone + link + ground + mast, and its
//! right-hand side ẋ = f(t, x; inputs, wind) (state layout in [`super::state`]).
//!
//! The right-hand side is a pure function of t, x, the inputs held by the [`Plant`] and the
//! wind (queried at every body at the current time); it keeps no state and does not allocate.
//! The internal forces worth reporting ([`Diagnostics`]) come from [`Plant::diagnostics`],
//! which computes only them, with the same functions.

use super::drone::{drone_drag, limited_thrust};
use super::ground::{Mast, ground_force};
use super::jacobian::Coloring;
use super::kite::{KiteControls, PlateForces, plate_forces};
use super::link::link_force;
use super::params::PlantParams;
use super::state::{MAX_POINTS, StateLayout, add3, read3};
use super::tether::{SpringLaw, segment_drag, spring_tension};
use super::winch::{WinchInput, WinchModel};
use crate::frames::body_axes;
use crate::integrate::OdeSystem;
use crate::wind::Wind;
use nalgebra::Vector3;

/// A borrowed wind is a wind, so a simulator can lend its `WindField` to the plant
/// (`Plant<&WindField>`).
impl<W: Wind + ?Sized> Wind for &W {
    #[inline]
    fn velocity(&self, position: &Vector3<f64>, t: f64) -> Vector3<f64> {
        (**self).velocity(position, t)
    }
}

/// The inputs the controllers drive (held constant between control samples).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantInputs {
    /// Motor torque M_c at the drum, or the drive's inner speed loop (`WinchInput`).
    pub winch: WinchInput,
    /// Kite steering u_s and depower α_dp.
    pub kite: KiteControls,
    /// Commanded drone propulsion force F_p in W [N], magnitude limited to [0, T_max].
    pub thrust: Vector3<f64>,
    /// Disturbance force on the drone F_d in W [N].
    pub disturbance: Vector3<f64>,
    /// The kite-drone link transmits force (k = 1 in eq. 12) or is detached (k = 0).
    pub link_attached: bool,
    /// The mast holds the kite (only if the plant has a mast).
    pub mast_attached: bool,
}

impl Default for PlantInputs {
    /// Winch held by the drive's speed loop (set-point 0), no steering, no thrust, link
    /// detached, mast released.
    fn default() -> Self {
        Self {
            winch: WinchInput::default(),
            kite: KiteControls::default(),
            thrust: Vector3::zeros(),
            disturbance: Vector3::zeros(),
            link_attached: false,
            mast_attached: false,
        }
    }
}

/// Internal forces worth reporting at one state ([`Plant::diagnostics`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Diagnostics {
    /// Tension of tether segment 1 at the winch ‖F_s,1‖ [N].
    pub winch_tension: f64,
    /// Winch torque M_c actually applied [N m].
    pub winch_torque: f64,
    /// Link force on the kite [N] (W).
    pub link_force: Vector3<f64>,
    /// Propulsion force actually applied to the drone [N] (W).
    pub thrust: Vector3<f64>,
    /// Total mast support on the kite and KCU [N] (W).
    pub mast_force: Vector3<f64>,
    /// Aerodynamic forces on the kite plates and angles of attack.
    pub plates: Option<PlateForces>,
    /// Apparent wind at the top particle B [m/s] (W).
    pub apparent_wind: Vector3<f64>,
}

/// The plant: parameters, inputs, wind, and an optional mast.
#[derive(Debug, Clone)]
pub struct Plant<W: Wind> {
    /// Derived physical parameters.
    pub params: PlantParams,
    /// Current inputs (set by the simulator at each control sample).
    pub inputs: PlantInputs,
    /// The wind every body flies in.
    pub wind: W,
    /// The mast, if the kite starts on one.
    pub mast: Option<Mast>,
    winch: WinchModel,
    /// The points' interaction graph (the Jacobians' structure).
    pub(super) coloring: Coloring,
}

impl<W: Wind> Plant<W> {
    /// A plant with default inputs and no mast.
    pub fn new(params: PlantParams, wind: W) -> Self {
        let winch = WinchModel::new(&params);
        let coloring = Coloring::new(&params.layout);
        Self {
            params,
            inputs: PlantInputs::default(),
            wind,
            mast: None,
            winch,
            coloring,
        }
    }

    /// The state layout.
    #[inline]
    pub fn layout(&self) -> StateLayout {
        self.params.layout
    }

    /// Tether length l_t = r_w θ_w [m] (eq. 23) of state `x`.
    #[inline]
    pub fn tether_length(&self, x: &[f64]) -> f64 {
        self.params.drum_radius * x[self.layout().theta()]
    }

    /// The drum model (eq. 22) with its limits.
    pub fn winch(&self) -> &WinchModel {
        &self.winch
    }

    /// Writes ẋ into `dx`; the heart of [`OdeSystem::rhs`].
    #[inline]
    pub fn evaluate(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.evaluate_with(&self.inputs, t, x, dx)
    }

    /// Forward differences with column grouping by the tether's chain structure
    /// ([`Coloring`]): 38 RHS calls for any number of segments instead of `dim()`; equal to
    /// the dense forward differences (tested).
    pub fn grouped_jacobian(
        &self,
        t: f64,
        x: &[f64],
        fx: &[f64],
        jac: &mut [f64],
        scratch: &mut [f64],
    ) -> u64 {
        let f = |xp: &[f64], fp: &mut [f64]| {
            self.evaluate(t, xp, fp);
        };
        self.coloring
            .jacobian(&self.params.layout, f, x, fx, jac, scratch)
    }

    /// [`Plant::evaluate`] with other inputs.
    #[inline]
    pub fn evaluate_with(&self, inputs: &PlantInputs, t: f64, x: &[f64], dx: &mut [f64]) {
        self.evaluate_impl(inputs, t, x, dx, true)
    }

    /// The internal forces of the right-hand side at (t, x) with the plant's inputs, the
    /// same numbers as its evaluation uses (tested), without the rest of its work: about a
    /// third of its cost (four wind queries instead of twelve).
    pub fn diagnostics(&self, t: f64, x: &[f64]) -> Diagnostics {
        self.diagnostics_with(&self.inputs, t, x)
    }

    /// [`Plant::diagnostics`] with other inputs.
    pub fn diagnostics_with(&self, inputs: &PlantInputs, t: f64, x: &[f64]) -> Diagnostics {
        let p = &self.params;
        let lay = p.layout;
        let winch_tension = self.winch_tension(x);
        let k0 = lay.kcu();
        let kp: [Vector3<f64>; 5] = std::array::from_fn(|i| read3(x, lay.pos(k0 + i)));
        let kv: [Vector3<f64>; 5] = std::array::from_fn(|i| read3(x, lay.vel(k0 + i)));
        let (apparent_wind, plates) = self.kite_aero(inputs, t, &kp, &kv);
        let d = lay.drone();
        let link_force = if inputs.link_attached {
            let (pd, vd) = (read3(x, lay.pos(d)), read3(x, lay.vel(d)));
            link_force(&p.options.link, &kp[2], &pd, &kv[2], &vd).0
        } else {
            Vector3::zeros()
        };
        let mut mast_force = Vector3::zeros();
        if let (Some(mast), true) = (&self.mast, inputs.mast_attached) {
            let mut mass = [0.0; MAX_POINTS];
            p.masses(self.tether_length(x), &mut mass);
            for i in 0..5 {
                mast_force += mast.force(i, mass[k0 + i], &kp[i], &kv[i]);
            }
        }
        Diagnostics {
            winch_tension,
            winch_torque: self
                .winch
                .torque(&inputs.winch, x[lay.omega()], winch_tension),
            link_force,
            thrust: limited_thrust(&inputs.thrust, p.max_thrust),
            mast_force,
            plates,
            apparent_wind,
        }
    }

    /// The apparent wind at the top particle B and, with aerodynamics on, the plate forces
    /// for the kite points `kp` (KCU, A, B, C, D) moving at `kv`.
    #[inline]
    fn kite_aero(
        &self,
        inputs: &PlantInputs,
        t: f64,
        kp: &[Vector3<f64>; 5],
        kv: &[Vector3<f64>; 5],
    ) -> (Vector3<f64>, Option<PlateForces>) {
        let p = &self.params;
        let va_top = self.wind.velocity(&kp[2], t) - kv[2];
        if !p.options.aerodynamics {
            return (va_top, None);
        }
        let axes = body_axes(&kp[2], &kp[4], &kp[3]);
        let va3 = [
            va_top,
            self.wind.velocity(&kp[3], t) - kv[3],
            self.wind.velocity(&kp[4], t) - kv[4],
        ];
        let plates = plate_forces(
            &p.polar,
            p.air_density,
            p.area,
            p.side_fraction,
            [p.alpha_zero, p.alpha_zero_tip],
            p.max_steering,
            &axes,
            &va3,
            &inputs.kite,
        );
        (va_top, Some(plates))
    }

    /// The right-hand side; `tension_only` false lets the tether push (used only by the static
    /// solver as a smooth first stage: at a taut equilibrium both agree).
    pub(crate) fn evaluate_impl(
        &self,
        inputs: &PlantInputs,
        t: f64,
        x: &[f64],
        dx: &mut [f64],
        tension_only: bool,
    ) {
        let p = &self.params;
        let lay = p.layout;
        let n = lay.segments;
        let np = lay.points();
        let (vel0, th, om) = (lay.vel(0), lay.theta(), lay.omega());
        let mut winch_tension = 0.0;
        let mut mass = [0.0; MAX_POINTS];
        let l_t = p.drum_radius * x[th];
        p.masses(l_t, &mut mass);
        let g = Vector3::new(0.0, 0.0, -p.gravity);
        let aero = p.options.aerodynamics;
        // dx[vel0..] accumulates forces first, divided by the masses at the end.
        dx[..vel0].copy_from_slice(&x[vel0..th]);
        let force = &mut dx[vel0..th];
        for i in 0..np {
            let fg = g * mass[i];
            force[3 * i..3 * i + 3].copy_from_slice(fg.as_slice());
        }
        // Tether: segment j joins point j−1 (winch origin for j = 0) to point j.
        let seg = p.segment_length(l_t);
        let (k_t, c_t) = (p.tether_stiffness / seg, p.tether_damping / seg);
        let law = if tension_only {
            p.tether_law(seg)
        } else {
            SpringLaw::TwoSided
        };
        let rho_cd_d = p.air_density * p.tether_drag_coefficient * p.tether_diameter;
        let mut pa = Vector3::zeros();
        let mut va = Vector3::zeros();
        for j in 0..n {
            let pb = read3(x, lay.pos(j));
            let vb = read3(x, lay.vel(j));
            let s = spring_tension(&pa, &pb, &va, &vb, seg, k_t, c_t, law);
            let (tension, u, len) = (s.tension, s.u, s.len);
            let half_drag = if aero {
                let mid = 0.5 * (pa + pb);
                let v_app = self.wind.velocity(&mid, t) - 0.5 * (va + vb);
                segment_drag(rho_cd_d, len, &u, &v_app) * 0.5
            } else {
                Vector3::zeros()
            };
            let pull = u * tension;
            add3(force, 3 * j, &(half_drag - pull));
            if j == 0 {
                winch_tension = tension;
            } else {
                add3(force, 3 * (j - 1), &(half_drag + pull));
            }
            pa = pb;
            va = vb;
        }
        // Kite and bridle springs (local 0 = KCU … 4 = D).
        let k0 = lay.kcu();
        let kp: [Vector3<f64>; 5] = std::array::from_fn(|i| read3(x, lay.pos(k0 + i)));
        let kv: [Vector3<f64>; 5] = std::array::from_fn(|i| read3(x, lay.vel(k0 + i)));
        for s in &p.springs {
            let (a, b) = s.ends;
            let spring = spring_tension(
                &kp[a],
                &kp[b],
                &kv[a],
                &kv[b],
                s.rest_length,
                s.stiffness,
                s.damping,
                SpringLaw::TwoSided,
            );
            let f = spring.u * spring.tension;
            add3(force, 3 * (k0 + a), &f);
            add3(force, 3 * (k0 + b), &(-f));
        }
        // Aerodynamics of the plates (B, C, D) and the KCU drag.
        if let (_, Some(plates)) = self.kite_aero(inputs, t, &kp, &kv) {
            for (i, f) in plates.forces.iter().enumerate() {
                add3(force, 3 * (k0 + 2 + i), f);
            }
            let va_kcu = self.wind.velocity(&kp[0], t) - kv[0];
            add3(
                force,
                3 * k0,
                &drone_drag(p.air_density, p.options.kcu_drag_area, &va_kcu),
            );
        }
        // Drone: thrust, disturbance, drag; link to the top particle B.
        let d = lay.drone();
        let (pd, vd) = (read3(x, lay.pos(d)), read3(x, lay.vel(d)));
        let mut fd = limited_thrust(&inputs.thrust, p.max_thrust) + inputs.disturbance;
        if aero {
            fd += drone_drag(
                p.air_density,
                p.options.drone_drag_area,
                &(self.wind.velocity(&pd, t) - vd),
            );
        }
        if inputs.link_attached {
            let (fl, _) = link_force(&p.options.link, &kp[2], &pd, &kv[2], &vd);
            add3(force, 3 * (k0 + 2), &fl);
            fd -= fl;
        }
        add3(force, 3 * d, &fd);
        // Supports: ground for every point, mast for the kite while attached.
        for (i, &m) in mass[..np].iter().enumerate() {
            let pi = read3(x, lay.pos(i));
            if pi.z < 0.0 {
                let f = ground_force(&p.options.ground, m, &pi, &read3(x, lay.vel(i)));
                add3(force, 3 * i, &f);
            }
        }
        if let (Some(mast), true) = (&self.mast, inputs.mast_attached) {
            for i in 0..5 {
                let f = mast.force(i, mass[k0 + i], &kp[i], &kv[i]);
                add3(force, 3 * (k0 + i), &f);
            }
        }
        for (f, m) in force.chunks_exact_mut(3).zip(&mass[..np]) {
            let inv = 1.0 / m;
            f.iter_mut().for_each(|v| *v *= inv);
        }
        // Winch (eq. 22-23).
        let omega = x[om];
        let torque = self.winch.torque(&inputs.winch, omega, winch_tension);
        dx[th] = omega;
        dx[om] = self.winch.acceleration_with(torque, omega, winch_tension);
    }
}

impl<W: Wind> OdeSystem for Plant<W> {
    fn dim(&self) -> usize {
        self.params.layout.dim()
    }

    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.evaluate(t, x, dx);
    }

    /// All 3 P point positions come first and their derivatives are the 3 P velocities that
    /// follow, copied exactly (`dx[..vel(0)] = x[vel(0)..theta()]` in `evaluate_impl`); the
    /// drum pair (θ_w, ω_w) stays in the full part. The stiff integrator then solves systems
    /// of size 3 P + 2 instead of 6 P + 2.
    fn second_order_dim(&self) -> usize {
        self.params.layout.vel(0)
    }

    /// The element Jacobian ([`Plant::element_jacobian`]): 1 RHS call plus the work of the
    /// force elements.
    fn jacobian(&self, t: f64, x: &[f64], fx: &[f64], jac: &mut [f64], scratch: &mut [f64]) -> u64 {
        self.element_jacobian(t, x, fx, jac, scratch)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::SystemConfig;
    use crate::model::params::PlantOptions;
    use crate::model::parked_state;
    use crate::model::winch::WinchInput;
    use crate::wind::UniformWind;
    use std::alloc::{GlobalAlloc, Layout, System};
    use std::cell::Cell;

    /// Counts the allocations of the current thread (the test harness runs tests in threads).
    struct Counting;
    thread_local! {
        static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
    }
    // SAFETY: forwards to the system allocator; the counter is a const-initialised
    // thread-local Cell without destructor, so touching it never allocates.
    unsafe impl GlobalAlloc for Counting {
        unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
            let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
            // SAFETY: same contract as the caller's.
            unsafe { System.alloc(layout) }
        }
        unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
            // SAFETY: same contract as the caller's.
            unsafe { System.dealloc(ptr, layout) }
        }
    }
    #[global_allocator]
    static COUNTING: Counting = Counting;

    /// Mass times the acceleration of point i in `dx` = f(t, x) [N].
    fn force_on(plant: &Plant<UniformWind>, x: &[f64], dx: &[f64], i: usize) -> Vector3<f64> {
        let mut mass = [0.0; MAX_POINTS];
        plant.params.masses(plant.tether_length(x), &mut mass);
        read3(dx, plant.layout().vel(i)) * mass[i]
    }

    /// The reported forces are the ones the right-hand side applies: switching the link, the
    /// mast or the aerodynamics off changes m a of the points they act on by exactly the
    /// reported force (1e-9 relative: the other forces are summed in another order), and the
    /// drum's acceleration follows from the reported torque and tension bit for bit.
    #[test]
    fn diagnostics_are_the_forces_of_the_right_hand_side() {
        let cfg = SystemConfig::default();
        let wind = UniformWind(Vector3::new(9.0, 0.0, 1.0));
        let on = PlantParams::new(&cfg, 6, PlantOptions::default()).unwrap();
        let mut plant = Plant::new(on.clone(), wind);
        let mut x = parked_state(&plant, 60.0).unwrap().state;
        let lay = plant.layout();
        for (k, v) in x
            .iter_mut()
            .enumerate()
            .skip(lay.vel(0))
            .take(3 * lay.points())
        {
            *v += 0.3 * ((k * 7 % 11) as f64 - 5.0) / 5.0;
        }
        plant.mast = Some(Mast::new(std::array::from_fn(|i| {
            lay.position(&x, lay.kcu() + i) + Vector3::new(0.01, -0.02, 0.03)
        })));
        plant.inputs = PlantInputs {
            winch: WinchInput::DriveSpeed(0.7),
            kite: KiteControls {
                steering: 0.4,
                depower: 0.05,
            },
            thrust: Vector3::new(20.0, -5.0, 400.0),
            disturbance: Vector3::zeros(),
            link_attached: true,
            mast_attached: true,
        };
        let n = plant.dim();
        let (mut all, mut less) = (vec![0.0; n], vec![0.0; n]);
        plant.evaluate(0.0, &x, &mut all);
        let diag = plant.diagnostics(0.0, &x);
        let close = |a: Vector3<f64>, b: Vector3<f64>| {
            assert!((a - b).norm() <= 1e-9 * b.norm().max(1.0), "{a} vs {b}");
        };
        let (k0, d) = (lay.kcu(), lay.drone());
        let mut inputs = plant.inputs;
        inputs.link_attached = false;
        plant.evaluate_with(&inputs, 0.0, &x, &mut less);
        close(
            force_on(&plant, &x, &all, k0 + 2) - force_on(&plant, &x, &less, k0 + 2),
            diag.link_force,
        );
        close(
            force_on(&plant, &x, &less, d) - force_on(&plant, &x, &all, d),
            diag.link_force,
        );
        assert!(
            diag.link_force.norm() > 1.0,
            "the link pulls: {}",
            diag.link_force
        );
        let mut inputs = plant.inputs;
        inputs.mast_attached = false;
        plant.evaluate_with(&inputs, 0.0, &x, &mut less);
        let mast: Vector3<f64> = (k0..k0 + 5)
            .map(|i| force_on(&plant, &x, &all, i) - force_on(&plant, &x, &less, i))
            .sum();
        close(mast, diag.mast_force);
        assert!(
            diag.mast_force.norm() > 1.0,
            "the mast holds: {}",
            diag.mast_force
        );
        let mut off = on.clone();
        off.options.aerodynamics = false;
        let mut bare = Plant::new(off, wind);
        (bare.mast, bare.inputs) = (plant.mast, plant.inputs);
        bare.evaluate(0.0, &x, &mut less);
        let plates = diag.plates.expect("aerodynamics on");
        for (j, f) in plates.forces.iter().enumerate() {
            let i = k0 + 2 + j;
            close(
                force_on(&plant, &x, &all, i) - force_on(&plant, &x, &less, i),
                *f,
            );
        }
        assert!(bare.diagnostics(0.0, &x).plates.is_none());
        let omega = x[lay.omega()];
        let acc = plant
            .winch()
            .acceleration_with(diag.winch_torque, omega, diag.winch_tension);
        assert_eq!(acc, all[lay.omega()]);
        assert!(diag.winch_tension > 10.0, "{}", diag.winch_tension);
        // 400 N asked of a drone that gives at most 229 N: the limited thrust, in the asked
        // direction.
        let asked = plant.inputs.thrust;
        close(
            diag.thrust,
            asked * (plant.params.max_thrust / asked.norm()),
        );
        assert_eq!(diag.apparent_wind, wind.0 - read3(&x, lay.vel(k0 + 2)));
    }

    #[test]
    fn rhs_does_not_allocate() {
        let params =
            PlantParams::new(&SystemConfig::default(), 30, PlantOptions::default()).unwrap();
        let mut plant = Plant::new(params, UniformWind(Vector3::new(10.0, 0.0, 0.0)));
        let mut x = parked_state(&plant, 100.0).unwrap().state;
        let lay = plant.layout();
        x[lay.pos(lay.drone()) + 2] = -0.1; // in the ground
        plant.inputs.link_attached = true;
        plant.inputs.thrust = Vector3::new(0.0, 0.0, 1e3);
        plant.inputs.winch = WinchInput::DriveSpeed(1.0);
        let mut dx = vec![0.0; plant.dim()];
        let before = ALLOCATIONS.with(|c| c.get());
        for k in 0..100 {
            plant.rhs(k as f64 * 1e-3, &x, &mut dx);
        }
        assert_eq!(ALLOCATIONS.with(|c| c.get()), before);
        // The counter does count: one vector is one allocation.
        let v = std::hint::black_box(vec![0u8; 16]);
        assert_eq!(ALLOCATIONS.with(|c| c.get()), before + 1);
        drop(v);
    }

    #[test]
    fn rhs_in_the_turbulent_wind_field_does_not_allocate() {
        // The simulator's plant: the default WindField (shear + Dryden turbulence) queried by
        // every body, and the element Jacobian the stiff integrator calls.
        let cfg = SystemConfig::default();
        let field = crate::wind::WindField::new(&cfg.wind, 10.0).unwrap();
        let params = PlantParams::new(&cfg, 6, PlantOptions::default()).unwrap();
        // The start as the simulator makes it: parked in the mean wind (no static state exists
        // in a frozen gust field), then the gusts.
        let mut mean = cfg.wind.clone();
        mean.turbulence = false;
        let mean_field = crate::wind::WindField::new(&mean, 10.0).unwrap();
        let x = parked_state(&Plant::new(params.clone(), &mean_field), 100.0)
            .unwrap()
            .state;
        let mut plant = Plant::new(params, &field);
        plant.inputs.winch = WinchInput::DriveSpeed(1.0);
        let n = plant.dim();
        let (mut dx, mut jac, mut scratch) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; 2 * n]);
        plant.rhs(0.0, &x, &mut dx);
        let fx = dx.clone();
        let before = ALLOCATIONS.with(|c| c.get());
        for k in 0..100 {
            plant.rhs(k as f64 * 1e-2, &x, &mut dx);
        }
        plant.jacobian(0.0, &x, &fx, &mut jac, &mut scratch);
        assert_eq!(ALLOCATIONS.with(|c| c.get()), before);
    }
}
