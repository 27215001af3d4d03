//! What the controllers sense: positions, velocities, forces, the kite attitude relative to
//! the tangential plane (eq. 45-50, docs/model.md) from the particles, apparent wind and angles of
//! attack; and the mechanical energy used by the conservation tests.
//!
//! "The kite" is the top particle B (the link attachment and the kite position of the
//! published model); elevation, azimuth and the T frame are taken at B.

use super::kite::PlateForces;
use super::state::{MAX_POINTS, StateLayout, read3};
use super::system::Plant;
use super::tether::{SpringLaw, spring_energy, spring_tension};
use crate::frames::{body_axes, elevation_azimuth, m_wb, m_wt, tangential_euler};
use crate::wind::Wind;
use nalgebra::Vector3;

/// Sensed outputs of the plant at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantOutputs {
    /// Position of the kite top particle B [m] (W).
    pub kite_position: Vector3<f64>,
    /// Velocity of B [m/s] (W).
    pub kite_velocity: Vector3<f64>,
    /// Position of the KCU [m] (W).
    pub kcu_position: Vector3<f64>,
    /// Position of the drone [m] (W).
    pub drone_position: Vector3<f64>,
    /// Velocity of the drone [m/s] (W).
    pub drone_velocity: Vector3<f64>,
    /// Tether length l_t = r_w θ_w [m].
    pub tether_length: f64,
    /// Reel speed v_ro = r_w ω_w [m/s] (positive out).
    pub reel_speed: f64,
    /// Tether force at the winch ‖F_s,1‖ [N].
    pub tether_force: f64,
    /// Winch torque M_c applied [N m].
    pub winch_torque: f64,
    /// Link force on the kite [N] (W) and its magnitude [N].
    pub link_force: Vector3<f64>,
    /// Magnitude of `link_force` [N].
    pub link_tension: f64,
    /// Propulsion force applied to the drone [N] (W).
    pub thrust: Vector3<f64>,
    /// Mast support on the kite [N] (W).
    pub mast_force: Vector3<f64>,
    /// Elevation φ (β) and azimuth λ of B [rad].
    pub elevation: f64,
    /// See `elevation` [rad].
    pub azimuth: f64,
    /// Roll Φ_t, pitch Θ_t and tangential heading Ψ_t [rad] (eq. 50).
    pub roll: f64,
    /// See `roll` [rad].
    pub pitch: f64,
    /// See `roll` [rad].
    pub heading: f64,
    /// Apparent wind at B [m/s] (W).
    pub apparent_wind: Vector3<f64>,
    /// Angles of attack of top, right (C) and left (D) plates [rad] (NaN with aerodynamics off).
    pub alpha: [f64; 3],
}

/// The kite's place and attitude from the particles (eq. 45-50): elevation φ and azimuth λ of
/// B, and roll Φ_t, pitch Θ_t, tangential heading Ψ_t of eq. 50 [rad].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attitude {
    /// Elevation φ (β) of B [rad].
    pub elevation: f64,
    /// Azimuth λ of B [rad].
    pub azimuth: f64,
    /// Roll Φ_t [rad].
    pub roll: f64,
    /// Pitch Θ_t [rad].
    pub pitch: f64,
    /// Tangential heading Ψ_t [rad].
    pub heading: f64,
}

/// The [`Attitude`] of the kite in state `x` (layout `lay`); eq. 46-50 at the top particle B.
pub fn attitude(lay: &StateLayout, x: &[f64]) -> Attitude {
    let b = read3(x, lay.pos(lay.top()));
    let (elevation, azimuth) = elevation_azimuth(&b);
    let axes = body_axes(
        &b,
        &read3(x, lay.pos(lay.left())),
        &read3(x, lay.pos(lay.right())),
    );
    let (roll, pitch, heading) =
        tangential_euler(&m_wb(&axes).transpose(), &m_wt(elevation, azimuth));
    Attitude {
        elevation,
        azimuth,
        roll,
        pitch,
        heading,
    }
}

impl<W: Wind> Plant<W> {
    /// The sensed outputs at time `t` for state `x`.
    pub fn outputs(&self, t: f64, x: &[f64]) -> PlantOutputs {
        let lay = self.layout();
        let diag = self.diagnostics(t, x);
        let b = read3(x, lay.pos(lay.top()));
        let Attitude {
            elevation,
            azimuth,
            roll,
            pitch,
            heading,
        } = attitude(&lay, x);
        let r = self.params.drum_radius;
        PlantOutputs {
            kite_position: b,
            kite_velocity: read3(x, lay.vel(lay.top())),
            kcu_position: read3(x, lay.pos(lay.kcu())),
            drone_position: read3(x, lay.pos(lay.drone())),
            drone_velocity: read3(x, lay.vel(lay.drone())),
            tether_length: r * x[lay.theta()],
            reel_speed: r * x[lay.omega()],
            tether_force: diag.winch_tension,
            winch_torque: diag.winch_torque,
            link_force: diag.link_force,
            link_tension: diag.link_force.norm(),
            thrust: diag.thrust,
            mast_force: diag.mast_force,
            elevation,
            azimuth,
            roll,
            pitch,
            heading,
            apparent_wind: diag.apparent_wind,
            alpha: diag.plates.map_or([f64::NAN; 3], |p: PlateForces| p.alpha),
        }
    }

    /// Mechanical energy [J]: kinetic energy of all points and of the drum (½ J_w ω²),
    /// gravitational energy (z = 0 reference) and the elastic energy of the tether and the
    /// kite springs. Ground, mast and link are not included (the conservation tests keep
    /// them inactive).
    pub fn mechanical_energy(&self, x: &[f64]) -> f64 {
        let p = &self.params;
        let lay = p.layout;
        let mut mass = [0.0; MAX_POINTS];
        let l_t = p.drum_radius * x[lay.theta()];
        p.masses(l_t, &mut mass);
        let mut e = 0.5 * p.winch_inertia * x[lay.omega()].powi(2);
        for (i, m) in mass.iter().enumerate().take(lay.points()) {
            let v = read3(x, lay.vel(i));
            e += m * (0.5 * v.norm_squared() + p.gravity * x[lay.pos(i) + 2]);
        }
        let seg = p.segment_length(l_t);
        let mut prev = Vector3::zeros();
        for j in 0..lay.segments {
            let pj = read3(x, lay.pos(j));
            e += spring_energy(
                (pj - prev).norm(),
                seg,
                p.tether_stiffness / seg,
                p.tether_law(seg),
            );
            prev = pj;
        }
        let k0 = lay.kcu();
        for s in &p.springs {
            let (a, b) = s.ends;
            let (pa, pb) = (read3(x, lay.pos(k0 + a)), read3(x, lay.pos(k0 + b)));
            e += spring_energy(
                (pb - pa).norm(),
                s.rest_length,
                s.stiffness,
                SpringLaw::TwoSided,
            );
        }
        e
    }

    /// Tension of tether segment 1 at the winch ‖F_s,1‖ [N] (the same number as
    /// [`PlantOutputs::tether_force`] and the drum's load in the right-hand side).
    pub fn winch_tension(&self, x: &[f64]) -> f64 {
        let p = &self.params;
        let lay = p.layout;
        let seg = p.segment_length(p.drum_radius * x[lay.theta()]);
        let (k, c) = (p.tether_stiffness / seg, p.tether_damping / seg);
        let zero = Vector3::zeros();
        let (p0, v0) = (read3(x, lay.pos(0)), read3(x, lay.vel(0)));
        spring_tension(&zero, &p0, &zero, &v0, seg, k, c, p.tether_law(seg)).tension
    }

    /// Tension of every tether segment [N] (segment 1 at the winch first) into `out`
    /// (len ≥ n).
    pub fn segment_tensions(&self, x: &[f64], out: &mut [f64]) {
        let p = &self.params;
        let lay = p.layout;
        let seg = p.segment_length(p.drum_radius * x[lay.theta()]);
        let (k, c) = (p.tether_stiffness / seg, p.tether_damping / seg);
        let (mut pa, mut va) = (Vector3::zeros(), Vector3::zeros());
        for (j, o) in out.iter_mut().enumerate().take(lay.segments) {
            let (pb, vb) = (read3(x, lay.pos(j)), read3(x, lay.vel(j)));
            *o = spring_tension(&pa, &pb, &va, &vb, seg, k, c, p.tether_law(seg)).tension;
            pa = pb;
            va = vb;
        }
    }
}
