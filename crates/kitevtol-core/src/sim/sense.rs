//! What the heading controller senses at each control sample, computed from the state
//! alone (no right-hand side evaluation): heading Ψ_t and pitch Θ_t of the kite (eq. 50,
//! from the particles as in [`crate::model::PlantOutputs`]), the apparent wind speed at B, the
//! drone's position and velocity, the drum speed and the tether force at the drum.

use crate::model::Plant;
use crate::model::attitude::{Attitude, attitude};
use crate::model::state::read3;
use crate::wind::Wind;
use nalgebra::Vector3;

/// The controller's measurements.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensed {
    /// Tangential heading Ψ_t [rad].
    pub heading: f64,
    /// Pitch Θ_t [rad].
    pub pitch: f64,
    /// Apparent wind speed at the kite top B [m/s].
    pub apparent_speed: f64,
    /// Drone position [m] and velocity [m/s] (W).
    pub drone_position: Vector3<f64>,
    /// See `drone_position`.
    pub drone_velocity: Vector3<f64>,
    /// Drum speed ω_w [rad/s] (eq. 22).
    pub drum_speed: f64,
    /// Tether force at the drum ‖F_s,1‖ [N].
    pub tether_force: f64,
}

/// Measurements at time `t` [s] for state `x`; the same numbers as `plant.outputs(t, x)`
/// at the cost of one wind query instead of a right-hand side.
pub fn sense<W: Wind>(plant: &Plant<W>, t: f64, x: &[f64]) -> Sensed {
    let lay = plant.layout();
    let b = read3(x, lay.pos(lay.top()));
    let Attitude { pitch, heading, .. } = attitude(&lay, x);
    let va = plant.wind.velocity(&b, t) - read3(x, lay.vel(lay.top()));
    Sensed {
        heading,
        pitch,
        apparent_speed: va.norm(),
        drone_position: read3(x, lay.pos(lay.drone())),
        drone_velocity: read3(x, lay.vel(lay.drone())),
        drum_speed: x[lay.omega()],
        tether_force: plant.winch_tension(x),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SystemConfig;
    use crate::model::{PlantOptions, PlantParams, parked_state};
    use crate::wind::UniformWind;

    #[test]
    fn agrees_with_the_plant_outputs_bit_for_bit() {
        let cfg = SystemConfig::default();
        let params = PlantParams::new(&cfg, 6, PlantOptions::default()).unwrap();
        let plant = Plant::new(params, UniformWind(Vector3::new(9.0, 1.0, 0.0)));
        let mut x = parked_state(&plant, 80.0).unwrap().state;
        let lay = plant.layout();
        x[lay.vel(lay.top())] += 0.7; // a moving, turned kite
        x[lay.pos(lay.right()) + 2] += 0.2;
        let y = plant.outputs(1.0, &x);
        let s = sense(&plant, 1.0, &x);
        assert_eq!(s.heading, y.heading);
        assert_eq!(s.tether_force, y.tether_force);
        assert_eq!(s.drum_speed * plant.params.drum_radius, y.reel_speed);
        assert_eq!(s.pitch, y.pitch);
        assert_eq!(s.apparent_speed, y.apparent_wind.norm());
        assert_eq!(s.drone_position, y.drone_position);
        assert_eq!(s.drone_velocity, y.drone_velocity);
    }
}
