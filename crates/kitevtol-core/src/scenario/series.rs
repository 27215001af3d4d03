//! The time series of a scenario run: one vector per signal, one entry per output sample;
//! 3-vectors flattened sample-major (n_t × 3), positions n_t × n_points × 3.

use nalgebra::Vector3;

use crate::model::PlantOutputs;

/// What the controllers commanded over a sample, recorded beside the plant's outputs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Commands {
    /// Steering input u_s [-].
    pub steering: f64,
    /// Heading reference Ψ_t,r [rad].
    pub heading_reference: f64,
    /// Reel-speed set-point of the winch [m/s].
    pub reel_speed_set_point: f64,
    /// Drone velocity reference v_r [m/s] (W; zero when the drone is not flown).
    pub drone_velocity_reference: Vector3<f64>,
    /// Commanded drone velocity v_c of the path follower [m/s] (W).
    pub drone_velocity_command: Vector3<f64>,
    /// Drone thrust at its limit.
    pub saturated: bool,
}

/// Recorded signals (SI units, radians, W frame).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Time [s].
    pub t: Vec<f64>,
    /// Index into the run's phase list of the phase at each sample.
    pub phase: Vec<f64>,
    /// Positions of all points [m], n_t × n_points × 3.
    pub positions: Vec<f64>,
    /// Kite top B position [m], n_t × 3.
    pub kite_position: Vec<f64>,
    /// Drone position [m], n_t × 3.
    pub drone_position: Vec<f64>,
    /// Drone velocity [m/s], n_t × 3.
    pub drone_velocity: Vec<f64>,
    /// Drone velocity reference v_r [m/s], n_t × 3.
    pub drone_velocity_reference: Vec<f64>,
    /// Path follower's velocity command v_c [m/s], n_t × 3.
    pub drone_velocity_command: Vec<f64>,
    /// Applied thrust vector [N], n_t × 3.
    pub thrust: Vec<f64>,
    /// Tether force at the winch [N].
    pub tether_force: Vec<f64>,
    /// Link force magnitude [N].
    pub link_force: Vec<f64>,
    /// Tether length [m].
    pub tether_length: Vec<f64>,
    /// Reel speed [m/s].
    pub reel_speed: Vec<f64>,
    /// Reel-speed set-point [m/s].
    pub reel_speed_set_point: Vec<f64>,
    /// Elevation β of B [rad].
    pub elevation: Vec<f64>,
    /// Azimuth of B [rad].
    pub azimuth: Vec<f64>,
    /// Pitch Θ_t [rad].
    pub pitch: Vec<f64>,
    /// Roll Φ_t [rad].
    pub roll: Vec<f64>,
    /// Tangential heading Ψ_t [rad].
    pub heading: Vec<f64>,
    /// Heading reference Ψ_t,r [rad].
    pub heading_reference: Vec<f64>,
    /// Steering input u_s [-].
    pub steering: Vec<f64>,
    /// Apparent wind speed at B [m/s].
    pub apparent_wind_speed: Vec<f64>,
}

impl Series {
    /// Appends one sample at `t` in phase `phase` with the point positions `positions`.
    pub fn push(
        &mut self,
        t: f64,
        phase: usize,
        positions: &[f64],
        y: &PlantOutputs,
        c: &Commands,
    ) {
        self.t.push(t);
        self.phase.push(phase as f64);
        self.positions.extend_from_slice(positions);
        self.kite_position.extend(y.kite_position.iter());
        self.drone_position.extend(y.drone_position.iter());
        self.drone_velocity.extend(y.drone_velocity.iter());
        self.drone_velocity_reference
            .extend(c.drone_velocity_reference.iter());
        self.drone_velocity_command
            .extend(c.drone_velocity_command.iter());
        self.thrust.extend(y.thrust.iter());
        self.tether_force.push(y.tether_force);
        self.link_force.push(y.link_tension);
        self.tether_length.push(y.tether_length);
        self.reel_speed.push(y.reel_speed);
        self.reel_speed_set_point.push(c.reel_speed_set_point);
        self.elevation.push(y.elevation);
        self.azimuth.push(y.azimuth);
        self.pitch.push(y.pitch);
        self.roll.push(y.roll);
        self.heading.push(y.heading);
        self.heading_reference.push(c.heading_reference);
        self.steering.push(c.steering);
        self.apparent_wind_speed.push(y.apparent_wind.norm());
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether no sample was recorded.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The scalar columns by name.
    pub fn scalars(&self) -> [(&'static str, &[f64]); 15] {
        [
            ("t", &self.t),
            ("phase", &self.phase),
            ("tether_force", &self.tether_force),
            ("link_force", &self.link_force),
            ("tether_length", &self.tether_length),
            ("reel_speed", &self.reel_speed),
            ("reel_speed_set_point", &self.reel_speed_set_point),
            ("elevation", &self.elevation),
            ("azimuth", &self.azimuth),
            ("pitch", &self.pitch),
            ("roll", &self.roll),
            ("heading", &self.heading),
            ("heading_reference", &self.heading_reference),
            ("steering", &self.steering),
            ("apparent_wind_speed", &self.apparent_wind_speed),
        ]
    }

    /// The 3-vector columns (n_t × 3) by name.
    pub fn vectors(&self) -> [(&'static str, &[f64]); 6] {
        [
            ("kite_position", &self.kite_position),
            ("drone_position", &self.drone_position),
            ("drone_velocity", &self.drone_velocity),
            ("drone_velocity_reference", &self.drone_velocity_reference),
            ("drone_velocity_command", &self.drone_velocity_command),
            ("thrust", &self.thrust),
        ]
    }
}
