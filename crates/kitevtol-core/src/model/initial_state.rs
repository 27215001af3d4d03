//! Consistent initial states of the plant at **full stiffness**: the kite parked at a given
//! tether length in the plant's wind ([`parked_state`]), resting on its mast with the tether
//! hanging ([`mast_state`]), and hanging from the drone on the link ([`hanging_state`]).
//!
//! Method: the static equilibrium (all velocities zero, all accelerations zero) is solved by
//! pseudo-transient continuation (damped relaxation steps that turn into Newton steps) on the
//! positions of the free points, with the force residual r_i = m_i a_i from the plant's own
//! right-hand side and a central finite-difference Jacobian (dense LU, 3 (n + 4) unknowns).
//! The initial guess is the straight-tether point-kite parking equilibrium (eq. 1-4, solved by
//! [`super::point_kite_equilibria`] with the top plate's angle-of-attack offset α_0 as the
//! pitch and the wind at the guessed kite position; docs/model.md), with the kite's body axes
//! in the tangential plane. No stiffness reduction is needed: the relaxation steps carry the
//! kite to its pitch, the Newton steps converge quadratically. The result is checked by its
//! residual (≤ 1e-6 N per point) and by integration in the tests.

use super::ground::Mast;
use super::point_kite::PointKite;
use super::point_kite_equilibria::Scan;
use super::state::{read3, write3};
use super::system::Plant;
use crate::error::{Error, Result};
use crate::wind::Wind;
use nalgebra::{DMatrix, DVector, Vector3};
use std::f64::consts::FRAC_PI_2;

/// A solved static state.
#[derive(Debug, Clone, PartialEq)]
pub struct ParkedState {
    /// The state vector (layout of [`super::state`]), velocities zero.
    pub state: Vec<f64>,
    /// Drum torque M_c that holds the tether [N m] (= −r_w ‖F_s,1‖; the default speed
    /// set-point 0 applies it).
    pub holding_torque: f64,
    /// Largest force residual ‖m_i a_i‖ over the free points [N].
    pub residual: f64,
    /// Solver iterations used (both stages).
    pub iterations: usize,
}

/// Largest accepted residual per point [N].
const TOLERANCE: f64 = 1e-6;
/// Most solver iterations of the smooth first stage (two-sided tether), and of the second.
/// A hanging tether in wind needs up to ~320 in the second (measured, 6 segments).
const MAX_ITERATIONS: [usize; 2] = [200, 1000];

/// The kite parked at tether length `tether_length` [m] in the plant's wind (at t = 0), with
/// the current inputs (steering, depower; the mast and the link are ignored). The drone rests
/// on the ground 3 m upwind of the winch.
pub fn parked_state<W: Wind>(plant: &Plant<W>, tether_length: f64) -> Result<ParkedState> {
    crate::error::check_positive("tether_length", tether_length, 1e5)?;
    let mut p = plant.clone_without_supports();
    p.inputs.winch = super::winch::WinchInput::DriveSpeed(0.0);
    let beta = point_kite_elevation(&p, tether_length);
    let mut x0 = straight_pose(&p, tether_length, tether_length, beta);
    // Turn the guess downwind: the azimuth of the wind at the guessed kite position.
    let guess = Vector3::new(beta.cos(), 0.0, beta.sin()) * tether_length;
    let w = plant.wind.velocity(&guess, 0.0);
    if w.x.hypot(w.y) > 0.0 {
        rotate_about_z(&mut x0, p.layout().drone(), w.y.atan2(w.x));
    }
    let free = p.layout().kcu() + 5;
    let solved = solve_in_stages(&mut p, x0, 0..free)?;
    // A parked kite flies: every point above the ground and every segment taut.
    let lay = p.layout();
    let mut tensions = vec![0.0; lay.segments];
    plant.segment_tensions(&solved.state, &mut tensions);
    let grounded = (0..free).any(|i| solved.state[lay.pos(i) + 2] <= 0.0);
    if grounded || tensions.iter().any(|&t| t <= 0.0) {
        return Err(Error::NoSolution(format!(
            "no parking equilibrium at tether length {tether_length} m in this wind: the static \
             solution has the kite on the ground or a slack tether"
        )));
    }
    Ok(solved)
}

/// The kite held by a mast with its KCU at `kcu` [m] and its body axes in the tangential
/// plane there, the tether of length `tether_length` hanging from the winch to the KCU in
/// equilibrium (first guess by shooting, [`super::hanging`], or where no chain is in tension
/// everywhere its slack guess from the ground up, then the plant's solver with drag and the
/// rope law). A very slack tether in strong wind, whose drag is as
/// large as its tension, can defeat the solver ([`Error::NoSolution`]); solve in calm air then
/// and let the dynamics blow the tether into shape. Returns the state and the [`Mast`] whose
/// anchors are the kite's points; set `plant.mast` and `inputs.mast_attached` to hold the kite.
pub fn mast_state<W: Wind>(
    plant: &Plant<W>,
    tether_length: f64,
    kcu: &Vector3<f64>,
) -> Result<(ParkedState, Mast)> {
    crate::error::check_positive("tether_length", tether_length, 1e5)?;
    let chord = kcu.norm();
    if !(chord.is_finite() && chord > 0.0 && chord <= tether_length && kcu.z > 0.0) {
        return Err(Error::config(
            "kcu",
            format!("({:.3}, {:.3}, {:.3})", kcu.x, kcu.y, kcu.z),
            "above the ground, at a distance in (0, tether_length] from the winch",
        ));
    }
    let mut p = plant.clone_without_supports();
    p.inputs.winch = super::winch::WinchInput::DriveSpeed(0.0);
    let beta = kcu.z.atan2(kcu.x.hypot(kcu.y));
    let mut x0 = straight_pose(&p, tether_length, chord, beta);
    rotate_about_z(&mut x0, p.layout().drone(), kcu.y.atan2(kcu.x));
    let lay = p.layout();
    let anchors = std::array::from_fn(|i| read3(&x0, lay.pos(lay.kcu() + i)));
    let params = &plant.params;
    let rest = params.segment_length(tether_length);
    let chain = super::hanging::Chain {
        segments: lay.segments,
        rest,
        stiffness: params.tether_stiffness / rest,
        weight: params.tether_mass_per_length * rest * params.gravity,
    };
    // A chain in tension everywhere, or else a slack one from the ground up to the KCU.
    let hanging = match chain.hang(kcu) {
        Ok(points) => points,
        Err(Error::NoSolution(_)) => chain.slack_guess(kcu),
        Err(other) => return Err(other),
    };
    for (j, q) in hanging.iter().enumerate() {
        write3(&mut x0, lay.pos(j), q);
    }
    // Only the tether moves, from the chain's shape: solved with its real law at once. (The
    // two-sided first stage of `solve_in_stages` is there to form a kite pose; a slack
    // chain buckles under it and it does not converge.)
    let solved = solve(&p, x0, 0..lay.kcu(), MAX_ITERATIONS[1])?;
    Ok((solved, Mast::new(anchors)))
}

/// The kite on the link from the drone, at rest in the plant's wind (hanging below it, or in
/// wind strong enough flying on its tether beside it with the link light or slack): from `x0`
/// (e.g. a [`mast_state`] with the drone placed above the kite), the tether, KCU and kite
/// points are solved with the link attached, the drone held where `x0` has it and the winch
/// held. Returns the state and the thrust [N] (W) that holds the drone at rest there (its
/// weight, the link's pull and its drag).
pub fn hanging_state<W: Wind>(plant: &Plant<W>, x0: &[f64]) -> Result<(ParkedState, Vector3<f64>)> {
    let mut p = plant.clone_without_supports();
    p.inputs.link_attached = true;
    p.inputs.winch = super::winch::WinchInput::DriveSpeed(0.0);
    p.inputs.thrust = Vector3::zeros();
    let lay = p.layout();
    let solved = solve_in_stages(&mut p, x0.to_vec(), 0..lay.drone())?;
    let mut dx = vec![0.0; lay.dim()];
    p.plant
        .evaluate_impl(&p.inputs, 0.0, &solved.state, &mut dx, true);
    // Without thrust the drone accelerates with a = F/m_D: the thrust −m_D a holds it.
    let thrust = -read3(&dx, lay.vel(lay.drone())) * plant.params.drone_mass;
    Ok((solved, thrust))
}

impl<W: Wind> Plant<W> {
    /// A copy of the plant without the link and mast (for the static solves).
    fn clone_without_supports(&self) -> PlantRef<'_, W> {
        let mut inputs = self.inputs;
        inputs.link_attached = false;
        inputs.mast_attached = false;
        PlantRef {
            plant: self,
            inputs,
            tension_only: true,
        }
    }
}

/// A borrowed plant with its own inputs.
struct PlantRef<'a, W: Wind> {
    plant: &'a Plant<W>,
    inputs: super::system::PlantInputs,
    /// The tether as it is (true) or two-sided (false, the smooth first stage).
    tension_only: bool,
}

impl<W: Wind> PlantRef<'_, W> {
    fn layout(&self) -> super::state::StateLayout {
        self.plant.layout()
    }

    /// Force residuals m_i a_i of the points in `free` at state `x`.
    fn residual(&self, x: &[f64], free: &std::ops::Range<usize>, out: &mut DVector<f64>) {
        let lay = self.layout();
        let mut dx = vec![0.0; lay.dim()];
        self.plant
            .evaluate_impl(&self.inputs, 0.0, x, &mut dx, self.tension_only);
        let mut mass = vec![0.0; lay.points()];
        self.plant
            .params
            .masses(self.plant.tether_length(x), &mut mass);
        for (k, i) in free.clone().enumerate() {
            for c in 0..3 {
                out[3 * k + c] = mass[i] * dx[lay.vel(i) + c];
            }
        }
    }
}

/// Rotates the positions of the first `points` points of `x` by `angle` [rad] about z_W.
fn rotate_about_z(x: &mut [f64], points: usize, angle: f64) {
    let (s, c) = angle.sin_cos();
    for i in 0..points {
        let q = read3(x, 3 * i);
        write3(
            x,
            3 * i,
            &Vector3::new(c * q.x - s * q.y, s * q.x + c * q.y, q.z),
        );
    }
}

/// Tether along a chord of `chord` [m] at elevation `beta` in the x-z plane, rest length
/// `tether_length`, kite axes in the tangential plane, drone on the ground upwind.
fn straight_pose<W: Wind>(
    p: &PlantRef<'_, W>,
    tether_length: f64,
    chord: f64,
    beta: f64,
) -> Vec<f64> {
    let lay = p.layout();
    let params = &p.plant.params;
    let mut x = vec![0.0; lay.dim()];
    let er = Vector3::new(beta.cos(), 0.0, beta.sin());
    // A parabola whose length matches the rest length (c + 8 s²/3c = l), sagging
    // perpendicular to the chord in the vertical plane; straight when l ≤ c.
    let sag = (3.0 * chord * (tether_length - chord).max(0.0) / 8.0).sqrt();
    let down = Vector3::new(beta.sin(), 0.0, -beta.cos());
    let n = lay.segments;
    for j in 0..n {
        let f = (j + 1) as f64 / n as f64;
        write3(
            &mut x,
            lay.pos(j),
            &(er * (chord * f) + down * (4.0 * sag * f * (1.0 - f))),
        );
    }
    let axes = [
        Vector3::new(-beta.sin(), 0.0, beta.cos()),
        Vector3::y(),
        -er,
    ];
    let pts = params.kite.place(&(er * chord), &axes);
    for (i, q) in pts.iter().enumerate() {
        write3(&mut x, lay.pos(lay.kcu() + i), q);
    }
    let sink = params.gravity / params.options.ground.stiffness;
    write3(
        &mut x,
        lay.pos(lay.drone()),
        &Vector3::new(-3.0, 0.0, -sink),
    );
    x[lay.theta()] = tether_length / params.drum_radius;
    x
}

/// Elevation [rad] of the straight-tether point kite in parking (eq. 1-4): the highest of the
/// equilibria of [`super::point_kite_equilibria`] with pitch Θ_t = α_0 (so α = π/2 − β + α_0),
/// searched over β ∈ [10°, 89°], the kite with its KCU as the point mass. The wind is taken at
/// the kite's guessed position (two passes, from 60°); 60° stays when there is no wind or no
/// root.
fn point_kite_elevation<W: Wind>(p: &PlantRef<'_, W>, tether_length: f64) -> f64 {
    let params = &p.plant.params;
    let kite = PointKite {
        mass: params.kcu_mass + params.kite.masses.iter().sum::<f64>(),
        area: params.area,
        air_density: params.air_density,
        gravity: params.gravity,
        polar: params.polar.clone(),
        alpha_min: FRAC_PI_2 - 89f64.to_radians() + params.alpha_zero,
        alpha_max: FRAC_PI_2 - 10f64.to_radians() + params.alpha_zero,
    };
    let scan = Scan::new(&kite, params.alpha_zero);
    let mut roots = Vec::with_capacity(2);
    let mut beta = 60f64.to_radians();
    for _ in 0..2 {
        let pos = Vector3::new(beta.cos(), 0.0, beta.sin()) * tether_length;
        let vw = p.plant.wind.velocity(&pos, 0.0).norm();
        if vw > 0.0 {
            scan.solve(&kite.flow(vw, 0.0), &mut roots);
            if let Some(top) = roots.last() {
                beta = top.elevation;
            }
        }
    }
    beta
}

/// Solves with a two-sided tether first (smooth: no slack kinks while the shape forms), then
/// with the real tension-only tether from there (at a taut equilibrium both coincide, so the
/// second stage only confirms it, or continues if some segment is slack).
fn solve_in_stages<W: Wind>(
    p: &mut PlantRef<'_, W>,
    x0: Vec<f64>,
    free: std::ops::Range<usize>,
) -> Result<ParkedState> {
    p.tension_only = false;
    let (start, used) = solve(p, x0.clone(), free.clone(), MAX_ITERATIONS[0])
        .map_or((x0, 0), |s| (s.state, s.iterations));
    p.tension_only = true;
    let mut solved = solve(p, start, free, MAX_ITERATIONS[1])?;
    solved.iterations += used;
    Ok(solved)
}

/// Pseudo-transient continuation on the positions of the points in `free`: each step solves
/// (M/Δτ − J) δ = r (M the point masses, Δτ [s²] a pseudo time step), which is a damped
/// relaxation step while Δτ is small and Newton's step as Δτ grows (switched evolution
/// relaxation, Δτ ← Δτ ‖r_old‖/‖r_new‖, growing at least 1.5× while ‖r‖ falls). A step that raises ‖r‖ more than fourfold is retried
/// with Δτ/4.
fn solve<W: Wind>(
    p: &PlantRef<'_, W>,
    mut x: Vec<f64>,
    free: std::ops::Range<usize>,
    max_iterations: usize,
) -> Result<ParkedState> {
    let lay = p.layout();
    let m = 3 * free.len();
    let off = lay.pos(free.start);
    let mut mass = vec![0.0; lay.points()];
    p.plant.params.masses(p.plant.tether_length(&x), &mut mass);
    let mut r = DVector::zeros(m);
    let mut r_try = DVector::zeros(m);
    let mut jac = DMatrix::zeros(m, m);
    let (mut rp, mut rm) = (DVector::zeros(m), DVector::zeros(m));
    p.residual(&x, &free, &mut r);
    let max_point = |r: &DVector<f64>| {
        (0..m / 3)
            .map(|k| r.fixed_rows::<3>(3 * k).norm())
            .fold(0.0, f64::max)
    };
    let mut dtau = 0.01;
    for it in 0..max_iterations {
        let res = max_point(&r);
        if res <= TOLERANCE {
            return Ok(finish(p, x, res, it));
        }
        for c in 0..m {
            // Small enough to stay on one side of a tension-only kink: a hanging tether's
            // strain T/EA can be 1e-6 (Newton then fails with h = 1e-6 m).
            let h = 1e-8 * (1.0 + x[off + c].abs());
            let x0 = x[off + c];
            x[off + c] = x0 + h;
            p.residual(&x, &free, &mut rp);
            x[off + c] = x0 - h;
            p.residual(&x, &free, &mut rm);
            x[off + c] = x0;
            jac.set_column(c, &((&rp - &rm) / (2.0 * h)));
        }
        let norm0 = r.norm();
        loop {
            let mut a = -&jac;
            for (k, i) in free.clone().enumerate() {
                for c in 0..3 {
                    a[(3 * k + c, 3 * k + c)] += mass[i] / dtau;
                }
            }
            let step = a
                .lu()
                .solve(&r)
                .ok_or_else(|| Error::NoSolution("static equilibrium: singular Jacobian".into()))?;
            let mut xt = x.clone();
            for c in 0..m {
                xt[off + c] += step[c];
            }
            p.residual(&xt, &free, &mut r_try);
            let norm1 = r_try.norm();
            if norm1 < 4.0 * norm0 || dtau < 1e-8 {
                let ratio = norm0 / norm1.max(1e-300);
                dtau = (dtau * if ratio > 1.0 { ratio.max(1.5) } else { ratio }).min(1e12);
                x = xt;
                std::mem::swap(&mut r, &mut r_try);
                break;
            }
            dtau *= 0.25;
        }
    }
    Err(Error::NoSolution(format!(
        "static equilibrium not found in {max_iterations} iterations (residual {:.3e} N): \
         is there a parking equilibrium in this wind?",
        max_point(&r)
    )))
}

fn finish<W: Wind>(
    p: &PlantRef<'_, W>,
    x: Vec<f64>,
    residual: f64,
    iterations: usize,
) -> ParkedState {
    let diag = p.plant.diagnostics_with(&p.inputs, 0.0, &x);
    ParkedState {
        state: x,
        holding_torque: diag.winch_torque,
        residual,
        iterations,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::SystemConfig;
    use crate::model::params::{PlantOptions, PlantParams};
    use crate::wind::UniformWind;

    #[test]
    fn parked_kite_is_a_static_equilibrium() {
        let params =
            PlantParams::new(&SystemConfig::default(), 6, PlantOptions::default()).unwrap();
        let plant = Plant::new(params, UniformWind(Vector3::new(10.0, 0.0, 0.0)));
        let s = parked_state(&plant, 100.0).unwrap();
        assert!(s.residual <= TOLERANCE, "{s:?}");
        let o = plant.outputs(0.0, &s.state);
        // The winch holds the tether (M_c = −r T) and the kite is high in the sky.
        assert!((s.holding_torque + plant.params.drum_radius * o.tether_force).abs() < 1e-9);
        assert!(o.elevation > 0.9 && o.elevation < 1.45, "{}", o.elevation);
    }

    /// The kite hanging from a drone 5 m above its top in 4 m/s: with the returned thrust
    /// applied every point is at rest (the solver's 1e-6 N per point: below 2e-5 m/s² for the
    /// lightest, a 0.06 kg tether particle; the drone's balance is exact up to rounding), and
    /// the kite hangs above the ground.
    #[test]
    fn hanging_state_is_at_rest_with_its_thrust() {
        let params =
            PlantParams::new(&SystemConfig::default(), 6, PlantOptions::default()).unwrap();
        let mut plant = Plant::new(params, UniformWind(Vector3::new(4.0, 0.0, 0.0)));
        let kcu = Vector3::new(17.32, 0.0, 30.0);
        let (mast, _) = mast_state(&plant, 36.81, &kcu).unwrap();
        let mut x0 = mast.state;
        let lay = plant.layout();
        let top = read3(&x0, lay.pos(lay.top()));
        write3(
            &mut x0,
            lay.pos(lay.drone()),
            &(top + Vector3::new(0.0, 0.0, 5.0)),
        );
        let (s, thrust) = hanging_state(&plant, &x0).unwrap();
        plant.inputs.link_attached = true;
        plant.inputs.thrust = thrust;
        let mut dx = vec![0.0; lay.dim()];
        plant.evaluate_with(&plant.inputs, 0.0, &s.state, &mut dx);
        for i in 0..lay.points() {
            let a = read3(&dx, lay.vel(i)).norm();
            let bound = if i == lay.drone() { 1e-9 } else { 2e-5 };
            assert!(a < bound, "{}: {a:e}", lay.point_name(i));
        }
        assert!((lay.kcu()..lay.drone()).all(|i| s.state[lay.pos(i) + 2] > 1.0));
        // It hangs: the drone carries more than its own weight.
        assert!(thrust.z > plant.params.drone_mass * plant.params.gravity);
    }

    #[test]
    fn oblique_wind_parks_downwind() {
        // Wind from 6.3° off the x axis and slightly downward: the kite parks at that azimuth.
        let params =
            PlantParams::new(&SystemConfig::default(), 6, PlantOptions::default()).unwrap();
        let plant = Plant::new(params, UniformWind(Vector3::new(9.0, 1.0, -0.5)));
        let s = parked_state(&plant, 100.0).unwrap();
        let o = plant.outputs(0.0, &s.state);
        // The side force of a symmetric kite in its own wind axis vanishes, so the azimuth is
        // the wind's to within the tether's small asymmetric sag (0.5°).
        assert!(
            (o.azimuth - (1f64 / 9.0).atan()).abs() < 0.5f64.to_radians(),
            "{}",
            o.azimuth
        );
    }

    #[test]
    fn a_borrowed_wind_drives_the_plant() {
        let params =
            PlantParams::new(&SystemConfig::default(), 6, PlantOptions::default()).unwrap();
        let wind = UniformWind(Vector3::new(10.0, 0.0, 0.0));
        let owned = Plant::new(params.clone(), wind);
        let borrowed = Plant::new(params, &wind);
        let (a, b) = (
            parked_state(&owned, 80.0).unwrap(),
            parked_state(&borrowed, 80.0).unwrap(),
        );
        assert_eq!(a.state, b.state);
    }

    #[test]
    fn no_wind_means_no_parking() {
        let params =
            PlantParams::new(&SystemConfig::default(), 6, PlantOptions::default()).unwrap();
        let plant = Plant::new(params, UniformWind(Vector3::zeros()));
        assert!(matches!(
            parked_state(&plant, 100.0),
            Err(Error::NoSolution(_))
        ));
    }
}
