//! The column recorder of a run: one vector per signal, one entry per output sample.

use crate::model::PlantOutputs;

/// Recorded signals (SI units, radians, W frame), one entry per output sample; `positions`
/// holds all points of every sample, flattened sample-major (n_t × n_points × 3).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Record {
    /// Time [s].
    pub t: Vec<f64>,
    /// Positions of all moving points [m] (order of [`crate::model::StateLayout`]).
    pub positions: Vec<f64>,
    /// Tether force at the winch [N].
    pub winch_force: Vec<f64>,
    /// Magnitude of the kite-drone link force [N].
    pub link_force: Vec<f64>,
    /// Elevation β of the kite top B [rad].
    pub elevation: Vec<f64>,
    /// Azimuth λ of B [rad].
    pub azimuth: Vec<f64>,
    /// Pitch Θ_t [rad] (eq. 50).
    pub pitch: Vec<f64>,
    /// Roll Φ_t [rad].
    pub roll: Vec<f64>,
    /// Tangential heading Ψ_t [rad].
    pub heading: Vec<f64>,
    /// Heading reference Ψ_t,r of the controller [rad].
    pub heading_reference: Vec<f64>,
    /// Wind speed at B [m/s] (mean + turbulence).
    pub wind_speed_at_kite: Vec<f64>,
    /// Apparent wind speed at B [m/s].
    pub apparent_wind_speed: Vec<f64>,
    /// Angle of attack of the top plate [rad].
    pub alpha: Vec<f64>,
    /// Tether length l_t [m].
    pub tether_length: Vec<f64>,
    /// Reel speed v_ro [m/s].
    pub reel_speed: Vec<f64>,
    /// Winch torque applied [N m].
    pub winch_torque: Vec<f64>,
    /// Magnitude of the drone's propulsion force applied [N].
    pub thrust: Vec<f64>,
    /// Steering input u_s held over the sample that ends at this time [-] (the first entry:
    /// the input of the first sample).
    pub steering: Vec<f64>,
}

impl Record {
    /// An empty record with room for `samples` samples of `points` points.
    pub fn with_capacity(samples: usize, points: usize) -> Self {
        let c = || Vec::with_capacity(samples);
        Self {
            t: c(),
            positions: Vec::with_capacity(samples * points * 3),
            winch_force: c(),
            link_force: c(),
            elevation: c(),
            azimuth: c(),
            pitch: c(),
            roll: c(),
            heading: c(),
            heading_reference: c(),
            wind_speed_at_kite: c(),
            apparent_wind_speed: c(),
            alpha: c(),
            tether_length: c(),
            reel_speed: c(),
            winch_torque: c(),
            thrust: c(),
            steering: c(),
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// No samples yet.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Appends one sample: time, the first `3 points` numbers of the state (positions), the
    /// outputs, the wind speed at the kite, the held steering and the heading reference.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn push(
        &mut self,
        t: f64,
        positions: &[f64],
        y: &PlantOutputs,
        wind_speed: f64,
        steering: f64,
        heading_reference: f64,
    ) {
        self.t.push(t);
        self.positions.extend_from_slice(positions);
        self.winch_force.push(y.tether_force);
        self.link_force.push(y.link_tension);
        self.elevation.push(y.elevation);
        self.azimuth.push(y.azimuth);
        self.pitch.push(y.pitch);
        self.roll.push(y.roll);
        self.heading.push(y.heading);
        self.heading_reference.push(heading_reference);
        self.wind_speed_at_kite.push(wind_speed);
        self.apparent_wind_speed.push(y.apparent_wind.norm());
        self.alpha.push(y.alpha[0]);
        self.tether_length.push(y.tether_length);
        self.reel_speed.push(y.reel_speed);
        self.winch_torque.push(y.winch_torque);
        self.thrust.push(y.thrust.norm());
        self.steering.push(steering);
    }

    /// The scalar columns by name (for the bindings), `positions` excluded.
    pub fn columns(&self) -> [(&'static str, &[f64]); 17] {
        [
            ("t", &self.t),
            ("winch_force", &self.winch_force),
            ("link_force", &self.link_force),
            ("elevation", &self.elevation),
            ("azimuth", &self.azimuth),
            ("pitch", &self.pitch),
            ("roll", &self.roll),
            ("heading", &self.heading),
            ("heading_reference", &self.heading_reference),
            ("wind_speed_at_kite", &self.wind_speed_at_kite),
            ("apparent_wind_speed", &self.apparent_wind_speed),
            ("alpha", &self.alpha),
            ("tether_length", &self.tether_length),
            ("reel_speed", &self.reel_speed),
            ("winch_torque", &self.winch_torque),
            ("thrust", &self.thrust),
            ("steering", &self.steering),
        ]
    }
}
