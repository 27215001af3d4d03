//! The plant's Jacobian ∂f/∂x assembled force element by force element, for the stiff
//! integrator's W (a W-method keeps its order for any W; the closer W is to the true
//! Jacobian, the fewer steps it takes).
//!
//! Every force of the right-hand side depends on the state of at most four points, so its
//! derivative is a few 3×3 blocks:
//! - **springs** (tether segments, bridle and kite springs) analytically: with d = p_b − p_a,
//!   ℓ = ‖d‖, u = d/ℓ, P = I − u uᵀ, Δv = v_b − v_a and tension T, the force T u on end a has
//!   ∂/∂p_b = k u uᵀ + (c/ℓ) u (P Δv)ᵀ + (T/ℓ) P and ∂/∂v_b = c u uᵀ with k = ∂T/∂ε and
//!   c = ∂T/∂ε̇ of the spring's law (the opposite on end b and for the other end's columns;
//!   zero where a rope carries nothing);
//! - **the other elements** — plates (against each plate's apparent wind, and against the
//!   three plate points through the body axes), tether drag, KCU and drone drag, the
//!   kite–drone link with its smoothed ramp, ground contact — by forward differences of the
//!   element's own force function in its few inputs, not of the whole right-hand side; the
//!   mast analytically;
//! - **the drum**: the θ_w column (rest lengths, particle masses) by one forward difference
//!   of the whole right-hand side; θ̇_w = ω_w, and ω̇_w against ω_w and (by the chain rule
//!   through the first segment's tension) against the first particle, by differences of the
//!   winch model.
//!
//! Left out: the spatial gradient of the wind (the wind at each element is held; in
//! turbulence the true Jacobian differs by it by up to ~10 1/s², measured in the test).
//! It costs 1 right-hand side plus the element work, against 38 right-hand sides for the
//! grouped forward differences of [`super::jacobian`].

use super::drone::drone_drag;
use super::ground::ground_force;
use super::jacobian::Coloring;
use super::kite::plate_force;
use super::link::link_force;
use super::state::{MAX_POINTS, StateLayout, read3};
use super::system::Plant;
use super::tether::{SpringLaw, segment_drag, spring_tension};
use crate::frames::body_axes;
use crate::integrate::{OdeSystem, fd_step};
use crate::wind::Wind;
use nalgebra::{Matrix3, Vector3};

/// ∂(T u)/∂p_b and ∂(T u)/∂v_b of a spring-damper's force T u on its end a (T and u from
/// [`spring_tension`]), or `None` where it carries no force.
#[allow(clippy::too_many_arguments)]
fn spring_blocks(
    pa: &Vector3<f64>,
    pb: &Vector3<f64>,
    va: &Vector3<f64>,
    vb: &Vector3<f64>,
    l0: f64,
    k: f64,
    c: f64,
    law: SpringLaw,
) -> Option<(Matrix3<f64>, Matrix3<f64>)> {
    let s = spring_tension(pa, pb, va, vb, l0, k, c, law);
    // A rope that carries nothing is slack or held at the floor T = 0.
    if s.len <= 0.0 || (law != SpringLaw::TwoSided && s.tension <= 0.0) {
        return None;
    }
    let (u, len, k, c) = (s.u, s.len, s.dt_dstrain, s.dt_drate);
    let dv = vb - va;
    let uu = u * u.transpose();
    let p = Matrix3::identity() - uu;
    let kp = uu * k + u * (p * dv).transpose() * (c / len) + p * (s.tension / len);
    Some((kp, uu * c))
}

/// Forward-difference step for an element input y: √(ε · max(|y|, 1)). The inputs are
/// positions [m], velocities and apparent winds [m/s] and tensions [N] of order one or more; a
/// step of order √ε balances truncation and rounding (RADAU5's floor of 1e-5 in
/// [`fd_step`] would make the step ~5e-11 at an input that is exactly 0, and the rounding
/// of forces of 1e3-1e6 N then dominates).
fn element_step(y: f64) -> f64 {
    (f64::EPSILON * y.abs().max(1.0)).sqrt()
}

/// ∂f/∂y of a 3-vector function at y (forward differences, steps [`element_step`]), given
/// f0 = f(y).
fn fd_block(
    f: impl Fn(&Vector3<f64>) -> Vector3<f64>,
    y: &Vector3<f64>,
    f0: &Vector3<f64>,
) -> Matrix3<f64> {
    let mut m = Matrix3::zeros();
    for c in 0..3 {
        let mut yp = *y;
        yp[c] += element_step(y[c]);
        let h = yp[c] - y[c];
        m.set_column(c, &((f(&yp) - f0) / h));
    }
    m
}

/// The acceleration rows of a row-major Jacobian, filled with force derivatives: a force
/// block on point i is divided by its mass m_i as it is added.
struct Rows<'a> {
    jac: &'a mut [f64],
    n: usize,
    lay: StateLayout,
    inv_mass: [f64; MAX_POINTS],
    /// The interaction graph: the blocks outside it are never written.
    graph: &'a Coloring,
}

impl Rows<'_> {
    /// Adds ∂F_i/∂y = `m` (y the 3 states from column `col`) to the rows of point i.
    fn add(&mut self, i: usize, col: usize, m: &Matrix3<f64>) {
        debug_assert!(
            self.graph
                .neighbours(i)
                .contains(&((col % self.lay.vel(0)) / 3)),
            "column {col} is outside the neighbourhood of point {i}"
        );
        let (n, row, s) = (self.n, self.lay.vel(i), self.inv_mass[i]);
        for r in 0..3 {
            let line = &mut self.jac[(row + r) * n + col..(row + r) * n + col + 3];
            for (c, v) in line.iter_mut().enumerate() {
                *v += s * m[(r, c)];
            }
        }
    }

    /// A spring-like element between points a (`None`: the fixed winch end) and b, with
    /// ∂F_a/∂p_b = `kp`, ∂F_a/∂v_b = `cv` and F_b = −F_a, both depending on p_b − p_a and
    /// v_b − v_a only.
    fn pair(&mut self, a: Option<usize>, b: usize, kp: &Matrix3<f64>, cv: &Matrix3<f64>) {
        let lay = self.lay;
        self.add(b, lay.pos(b), &-kp);
        self.add(b, lay.vel(b), &-cv);
        if let Some(a) = a {
            self.add(a, lay.pos(b), kp);
            self.add(a, lay.vel(b), cv);
            self.add(a, lay.pos(a), &-kp);
            self.add(a, lay.vel(a), &-cv);
            self.add(b, lay.pos(a), kp);
            self.add(b, lay.vel(a), cv);
        }
    }
}

impl<W: Wind> Plant<W> {
    /// Writes the element Jacobian at (t, x), given fx = f(t, x), into `jac` (row-major);
    /// `scratch` holds 2n numbers. Returns the number of right-hand-side calls (1, for the
    /// θ_w column). Entries outside the points' interaction graph are left as they are: pass
    /// zeros there (a zeroed buffer or one this function wrote, see [`OdeSystem::jacobian`]).
    pub fn element_jacobian(
        &self,
        t: f64,
        x: &[f64],
        fx: &[f64],
        jac: &mut [f64],
        scratch: &mut [f64],
    ) -> u64 {
        let p = &self.params;
        let lay = p.layout;
        let (n, np) = (lay.dim(), lay.points());
        let (th, om) = (lay.theta(), lay.omega());
        // Only the neighbours' blocks of the velocity rows can be nonzero; every other entry
        // keeps the zero `jac` came with (see [`OdeSystem::jacobian`]) or is assigned below.
        for i in 0..np {
            for &k in self.coloring.neighbours(i) {
                for r in 0..3 {
                    let row = &mut jac[(lay.vel(i) + r) * n..][..n];
                    row[lay.pos(k)..lay.pos(k) + 3].fill(0.0);
                    row[lay.vel(k)..lay.vel(k) + 3].fill(0.0);
                }
            }
        }
        for i in 0..3 * np {
            jac[i * n + lay.vel(0) + i] = 1.0;
        }
        let l_t = p.drum_radius * x[th];
        let mut mass = [0.0; MAX_POINTS];
        p.masses(l_t, &mut mass);
        let mut rows = Rows {
            jac,
            n,
            lay,
            inv_mass: mass.map(|m| if m > 0.0 { 1.0 / m } else { 0.0 }),
            graph: &self.coloring,
        };
        let seg = p.segment_length(l_t);
        let (k_t, c_t) = (p.tether_stiffness / seg, p.tether_damping / seg);
        let (mut pa, mut va) = (Vector3::zeros(), Vector3::zeros());
        let mut winch_gradient = (Vector3::zeros(), Vector3::zeros());
        for j in 0..lay.segments {
            let (pb, vb) = (read3(x, lay.pos(j)), read3(x, lay.vel(j)));
            if let Some((kp, cv)) =
                spring_blocks(&pa, &pb, &va, &vb, seg, k_t, c_t, p.tether_law(seg))
            {
                if j == 0 {
                    // T u = (kp, cv) applied to the direction u: ∂T/∂p_b = uᵀ kp, ∂T/∂v_b = uᵀ cv.
                    let u = pb.normalize();
                    winch_gradient = (kp.transpose() * u, cv.transpose() * u);
                }
                rows.pair(j.checked_sub(1), j, &kp, &cv);
            }
            if p.options.aerodynamics {
                self.drag_blocks(t, j, (&pa, &pb), (&va, &vb), &mut rows);
            }
            (pa, va) = (pb, vb);
        }
        let k0 = lay.kcu();
        let kp: [Vector3<f64>; 5] = std::array::from_fn(|i| read3(x, lay.pos(k0 + i)));
        let kv: [Vector3<f64>; 5] = std::array::from_fn(|i| read3(x, lay.vel(k0 + i)));
        for s in &p.springs {
            let (a, b) = s.ends;
            let (ka, kb, va, vb) = (&kp[a], &kp[b], &kv[a], &kv[b]);
            let (l0, k, c) = (s.rest_length, s.stiffness, s.damping);
            if let Some((kpb, cvb)) = spring_blocks(ka, kb, va, vb, l0, k, c, SpringLaw::TwoSided) {
                rows.pair(Some(k0 + a), k0 + b, &kpb, &cvb);
            }
        }
        let d = lay.drone();
        let (pd, vd) = (read3(x, lay.pos(d)), read3(x, lay.vel(d)));
        if p.options.aerodynamics {
            self.aero_blocks(t, &kp, &kv, &pd, &vd, &mut rows);
        }
        if self.inputs.link_attached {
            // Force on the kite top (local 2) f(p_K, p_D, v_K, v_D), the opposite on the drone.
            let link = &p.options.link;
            let f =
                |pk: &Vector3<f64>, pdr: &Vector3<f64>, vk: &Vector3<f64>, vdr: &Vector3<f64>| {
                    link_force(link, pk, pdr, vk, vdr).0
                };
            let f0 = f(&kp[2], &pd, &kv[2], &vd);
            let top = k0 + 2;
            let cols = [
                (
                    lay.pos(top),
                    fd_block(|y| f(y, &pd, &kv[2], &vd), &kp[2], &f0),
                ),
                (
                    lay.pos(d),
                    fd_block(|y| f(&kp[2], y, &kv[2], &vd), &pd, &f0),
                ),
                (
                    lay.vel(top),
                    fd_block(|y| f(&kp[2], &pd, y, &vd), &kv[2], &f0),
                ),
                (
                    lay.vel(d),
                    fd_block(|y| f(&kp[2], &pd, &kv[2], y), &vd, &f0),
                ),
            ];
            for (col, m) in &cols {
                rows.add(top, *col, m);
                rows.add(d, *col, &-m);
            }
        }
        for (i, &m) in mass[..np].iter().enumerate() {
            let (pi, vi) = (read3(x, lay.pos(i)), read3(x, lay.vel(i)));
            if pi.z < 0.0 {
                let g = &p.options.ground;
                let f0 = ground_force(g, m, &pi, &vi);
                rows.add(
                    i,
                    lay.pos(i),
                    &fd_block(|y| ground_force(g, m, y, &vi), &pi, &f0),
                );
                rows.add(
                    i,
                    lay.vel(i),
                    &fd_block(|y| ground_force(g, m, &pi, y), &vi, &f0),
                );
            }
        }
        if let (Some(mast), true) = (&self.mast, self.inputs.mast_attached) {
            let id = Matrix3::<f64>::identity();
            for (i, m) in mass.iter().enumerate().skip(k0).take(5) {
                rows.add(i, lay.pos(i), &(id * (-mast.stiffness * m)));
                rows.add(i, lay.vel(i), &(id * (-mast.damping * m)));
            }
        }
        // Drum rows: θ̇_w = ω_w; ω̇_w depends on ω_w and on the first segment's tension.
        let omega = x[om];
        let tension = self.winch_tension(x);
        let acc = |omega: f64, tension: f64| {
            self.winch()
                .acceleration(&self.inputs.winch, omega, tension)
        };
        let a0 = acc(omega, tension);
        let (dt, dw) = (element_step(tension), element_step(omega));
        let da_dt = (acc(omega, tension + dt) - a0) / dt;
        let jac = rows.jac;
        for c in 0..3 {
            jac[om * n + lay.pos(0) + c] = da_dt * winch_gradient.0[c];
            jac[om * n + lay.vel(0) + c] = da_dt * winch_gradient.1[c];
        }
        jac[th * n + om] = 1.0;
        jac[om * n + om] = (acc(omega + dw, tension) - a0) / dw;
        // θ_w (rest lengths and particle masses): one forward-difference column.
        let (xp, fp) = scratch.split_at_mut(n);
        xp.copy_from_slice(x);
        xp[th] = x[th] + fd_step(x[th]);
        let dj = xp[th] - x[th];
        self.rhs(t, xp, &mut fp[..n]);
        for r in 0..n {
            jac[r * n + th] = (fp[r] - fx[r]) / dj;
        }
        1
    }

    /// The drag of tether segment j (from point j − 1, the winch for j = 0, to point j), half
    /// on each end, against the segment vector p_b − p_a (its length and direction) and the
    /// end velocities (through the apparent wind v_w(mid) − ½ (v_a + v_b)).
    fn drag_blocks(
        &self,
        t: f64,
        j: usize,
        (pa, pb): (&Vector3<f64>, &Vector3<f64>),
        (va, vb): (&Vector3<f64>, &Vector3<f64>),
        rows: &mut Rows,
    ) {
        let p = &self.params;
        let lay = p.layout;
        let rho_cd_d = p.air_density * p.tether_drag_coefficient * p.tether_diameter;
        let d = pb - pa;
        if d.norm() <= 0.0 {
            // The right-hand side gives a segment of zero length no drag (no direction).
            return;
        }
        let v_app = self.wind.velocity(&(0.5 * (pa + pb)), t) - 0.5 * (va + vb);
        let half = |d: &Vector3<f64>, v: &Vector3<f64>| {
            let len = d.norm();
            segment_drag(rho_cd_d, len, &(d / len), v) * 0.5
        };
        let f0 = half(&d, &v_app);
        let dd = fd_block(|y| half(y, &v_app), &d, &f0);
        let dv = fd_block(|y| half(&d, y), &v_app, &f0) * -0.5;
        // (point, sign of its position in p_b − p_a); the winch end (j = 0) is fixed.
        let both = [(j, 1.0), (j.wrapping_sub(1), -1.0)];
        let ends = &both[..if j > 0 { 2 } else { 1 }];
        for &(row, _) in ends {
            for &(col, sign) in ends {
                rows.add(row, lay.pos(col), &(dd * sign));
                rows.add(row, lay.vel(col), &dv);
            }
        }
    }

    /// The plates' forces on B, C, D against the apparent winds (velocity columns, each plate
    /// alone) and the three plate points (position columns, through the body axes), and the
    /// KCU and drone drag against their velocities; the wind itself is held.
    fn aero_blocks(
        &self,
        t: f64,
        kp: &[Vector3<f64>; 5],
        kv: &[Vector3<f64>; 5],
        pd: &Vector3<f64>,
        vd: &Vector3<f64>,
        rows: &mut Rows,
    ) {
        let p = &self.params;
        let lay = p.layout;
        let k0 = lay.kcu();
        let va3: [Vector3<f64>; 3] =
            std::array::from_fn(|i| self.wind.velocity(&kp[2 + i], t) - kv[2 + i]);
        let plate = |i: usize, axes: &[Vector3<f64>; 3], v: &Vector3<f64>| {
            let (pol, rho, a, r) = (&p.polar, p.air_density, p.area, p.side_fraction);
            let z0 = [p.alpha_zero, p.alpha_zero_tip];
            plate_force(
                i,
                pol,
                rho,
                a,
                r,
                z0,
                p.max_steering,
                axes,
                v,
                &self.inputs.kite,
            )
            .0
        };
        // Body axes from B (top), D (left), C (right).
        let axes_of = |pts: &[Vector3<f64>; 3]| body_axes(&pts[0], &pts[2], &pts[1]);
        let pts = [kp[2], kp[3], kp[4]];
        let axes = axes_of(&pts);
        let f0: [Vector3<f64>; 3] = std::array::from_fn(|i| plate(i, &axes, &va3[i]));
        for i in 0..3 {
            // v_a = v_w − v: ∂F/∂v = −∂F/∂v_a.
            let m = fd_block(|y| plate(i, &axes, y), &va3[i], &f0[i]);
            rows.add(k0 + 2 + i, lay.vel(k0 + 2 + i), &-m);
        }
        for j in 0..3 {
            let mut cols = [Matrix3::zeros(); 3];
            for c in 0..3 {
                let mut pp = pts;
                pp[j][c] += element_step(pts[j][c]);
                let h = pp[j][c] - pts[j][c];
                let ax = axes_of(&pp);
                for (i, col) in cols.iter_mut().enumerate() {
                    col.set_column(c, &((plate(i, &ax, &va3[i]) - f0[i]) / h));
                }
            }
            for (i, m) in cols.iter().enumerate() {
                rows.add(k0 + 2 + i, lay.pos(k0 + 2 + j), m);
            }
        }
        let mut drag = |area: f64, point: usize, pos: &Vector3<f64>, vel: &Vector3<f64>| {
            let va = self.wind.velocity(pos, t) - vel;
            let f = |y: &Vector3<f64>| drone_drag(p.air_density, area, y);
            rows.add(point, lay.vel(point), &-fd_block(f, &va, &f(&va)));
        };
        drag(p.options.kcu_drag_area, k0, &kp[0], &kv[0]);
        drag(p.options.drone_drag_area, lay.drone(), pd, vd);
    }
}

#[cfg(test)]
mod tests {
    use crate::SystemConfig;
    use crate::integrate::OdeSystem;
    use crate::model::jacobian::tests::disturbed;
    use crate::model::{Mast, Plant, PlantOptions, PlantParams, WinchInput, parked_state};
    use crate::wind::{UniformWind, Wind, WindField};
    use nalgebra::Vector3;

    /// Central differences of the whole right-hand side (2n calls) with steps h = ε^(1/3):
    /// truncation O(h²) and rounding O(ε max(|x_j|, 1)/h), both ≤ ~1e-10 relative for states
    /// up to 1e3. An absolute step, not one growing with |x_j|: at 100 m a step of 6e-4 m
    /// would straddle the end of a tether segment's toe (a jump of its curvature).
    fn central<W: Wind>(p: &Plant<W>, t: f64, x: &[f64]) -> Vec<f64> {
        let n = p.dim();
        let mut jac = vec![0.0; n * n];
        let (mut xp, mut fp, mut fm) = (x.to_vec(), vec![0.0; n], vec![0.0; n]);
        for j in 0..n {
            let h = f64::EPSILON.cbrt();
            xp[j] = x[j] + h;
            p.rhs(t, &xp, &mut fp);
            xp[j] = x[j] - h;
            p.rhs(t, &xp, &mut fm);
            xp[j] = x[j];
            for r in 0..n {
                jac[r * n + j] = (fp[r] - fm[r]) / (2.0 * h);
            }
        }
        jac
    }

    /// The largest |element − central| of an entry in units of `rel` × the largest |entry|
    /// of its row plus `floor` (≤ 1 passes); the element Jacobian must be finite.
    fn worst<W: Wind>(p: &Plant<W>, t: f64, x: &[f64], rel: f64, floor: f64) -> f64 {
        let n = p.dim();
        let mut fx = vec![0.0; n];
        p.rhs(t, x, &mut fx);
        let (mut a, mut s) = (vec![0.0; n * n], vec![0.0; 2 * n]);
        assert_eq!(p.element_jacobian(t, x, &fx, &mut a, &mut s), 1);
        assert!(a.iter().all(|v| v.is_finite()));
        let b = central(p, t, x);
        let mut worst = 0.0f64;
        for (ra, rb) in a.chunks_exact(n).zip(b.chunks_exact(n)) {
            let scale = rb.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (u, v) in ra.iter().zip(rb) {
                let d = (u - v).abs();
                if d > 0.0 {
                    worst = worst.max(d / (rel * scale + floor));
                }
            }
        }
        worst
    }

    /// Against central differences of the whole right-hand side, every entry agrees to
    /// 2e-6 of its row's largest entry (measured ≤ 8.6e-7: the element forward differences'
    /// truncation and rounding at steps √ε): parked; with a torque-controlled winch (the
    /// winch row's chain rule); away from equilibrium with the link pulling, the drone in the
    /// ground, slack segments, reel-out and steering; on the mast; for 6 and 30 segments. In
    /// turbulence the omitted wind gradient adds an absolute 20 (1/s², measured ≤ 10): small
    /// against (1/(γh))² ≥ 1e4 1/s² of the stage matrix at the steps taken. With zero-length
    /// segments (non-smooth there) the Jacobian stays finite and within 1e-2 of the row.
    #[test]
    fn element_jacobian_matches_central_differences() {
        let cfg = SystemConfig::default();
        for n in [6, 30] {
            let params = PlantParams::new(&cfg, n, PlantOptions::default()).unwrap();
            let mut p = Plant::new(params, UniformWind(Vector3::new(10.0, 0.0, 0.0)));
            let x0 = parked_state(&p, 100.0).unwrap().state;
            let lay = p.layout();
            let check = |w: f64, what: &str| assert!(w < 1.0, "{n} segments, {what}: {w}");
            check(worst(&p, 0.0, &x0, 2e-6, 0.0), "parked");
            p.inputs.winch = WinchInput::Torque(-100.0);
            check(worst(&p, 0.0, &x0, 2e-6, 0.0), "torque");
            p.inputs.link_attached = true;
            p.inputs.thrust = Vector3::new(0.0, 0.0, 500.0);
            p.inputs.winch = WinchInput::DriveSpeed(1.0);
            p.inputs.kite.steering = 0.3;
            let mut x = disturbed(&x0);
            x[lay.pos(lay.drone()) + 2] = -0.05;
            check(worst(&p, 0.4, &x, 2e-6, 0.0), "disturbed");
            let field = WindField::new(&cfg.wind, 10.0).unwrap();
            let mut q = Plant::new(p.params.clone(), field);
            q.inputs = p.inputs;
            check(worst(&q, 3.0, &x, 2e-6, 20.0), "turbulence");
            let mut m = Plant::new(p.params.clone(), UniformWind(Vector3::new(10.0, 0.0, 0.0)));
            m.mast = Some(Mast::new(std::array::from_fn(|i| {
                lay.position(&x0, lay.kcu() + i)
            })));
            m.inputs.mast_attached = true;
            check(worst(&m, 0.0, &x0, 2e-6, 0.0), "mast");
            // Point 0 at the winch (segment 1 of zero length), point 2 on point 1 (segment 3).
            let mut z = x0.clone();
            z[lay.pos(0)..lay.pos(0) + 3].fill(0.0);
            let p1: Vec<f64> = z[lay.pos(1)..lay.pos(1) + 3].to_vec();
            z[lay.pos(2)..lay.pos(2) + 3].copy_from_slice(&p1);
            check(worst(&p, 0.0, &z, 1e-2, 0.0), "zero-length segments");
        }
    }

    /// The Jacobian leaves the entries outside the interaction graph as it finds them, so a
    /// buffer that held the Jacobian of another state with other elements active (the link
    /// pulling, the kite on the mast, the drone in the ground, steering) must come out bit for
    /// bit as a zeroed one, in both orders.
    #[test]
    fn reused_buffer_gives_the_fresh_jacobian() {
        let cfg = SystemConfig::default();
        let params = PlantParams::new(&cfg, 6, PlantOptions::default()).unwrap();
        let parked = Plant::new(params, UniformWind(Vector3::new(10.0, 0.0, 0.0)));
        let lay = parked.layout();
        let x0 = parked_state(&parked, 100.0).unwrap().state;
        let mut busy = parked.clone();
        busy.inputs.link_attached = true;
        busy.inputs.thrust = Vector3::new(0.0, 0.0, 500.0);
        busy.inputs.kite.steering = 0.3;
        busy.mast = Some(Mast::new(std::array::from_fn(|i| {
            lay.position(&x0, lay.kcu() + i)
        })));
        busy.inputs.mast_attached = true;
        let mut x1 = disturbed(&x0);
        x1[lay.pos(lay.drone()) + 2] = -0.05;
        let n = parked.dim();
        let jacobian = |p: &Plant<UniformWind>, x: &[f64], jac: &mut [f64]| {
            let mut fx = vec![0.0; n];
            p.rhs(0.0, x, &mut fx);
            p.element_jacobian(0.0, x, &fx, jac, &mut vec![0.0; 2 * n]);
        };
        let cases = [(&parked, &x0, &busy, &x1), (&busy, &x1, &parked, &x0)];
        for (first, x_first, second, x_second) in cases {
            let mut fresh = vec![0.0; n * n];
            jacobian(second, x_second, &mut fresh);
            let mut reused = vec![0.0; n * n];
            jacobian(first, x_first, &mut reused);
            assert_ne!(reused, fresh);
            jacobian(second, x_second, &mut reused);
            for (k, (a, b)) in reused.iter().zip(&fresh).enumerate() {
                assert_eq!(a.to_bits(), b.to_bits(), "entry ({}, {})", k / n, k % n);
            }
        }
    }
}
