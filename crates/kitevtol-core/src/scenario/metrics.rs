//! The metrics of a run (SI units, radians), accumulated sample by sample.

use crate::model::PlantOutputs;

/// Elevation of the kite top B in the x_W z_W plane, atan2(z_W, x_W) [rad]: the elevation β
/// for a kite downwind of the winch at zero azimuth, and past 90° once the kite has crossed
/// over the winch (the paper's overshoot, Fig. 21), which the spherical elevation
/// atan2(z, √(x² + y²)) cannot show.
pub fn plane_elevation(y: &PlantOutputs) -> f64 {
    y.kite_position.z.atan2(y.kite_position.x)
}

/// Metrics of a launch or landing; the release metrics are `None` without a release.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    /// Time of the kite's release from the drone [s].
    pub release_time: Option<f64>,
    /// Altitude of the kite top B at release [m].
    pub release_altitude: Option<f64>,
    /// Largest tether force at the winch [N].
    pub peak_tether_force: f64,
    /// Largest kite-drone link force [N].
    pub peak_link_force: f64,
    /// Largest elevation of the kite top B in the x_W z_W plane, atan2(z, x) [rad]: past 90°
    /// when the kite is upwind of the winch (an overshoot; [`plane_elevation`]).
    pub max_elevation: f64,
    /// Time the drone's thrust was at its limit [s].
    pub saturation_time: f64,
    /// Electrical energy the drone drew [J] (eq. 9's momentum theory).
    pub drone_energy: f64,
    /// The drone's battery energy [J] (eq. 9-10).
    pub battery_energy: f64,
    /// Duration of the launch or landing [s] (to the goal, or to the end of a failed run).
    pub duration: f64,
    /// Smallest height above the ground of the kite (its four points and the KCU) [m].
    pub min_clearance: f64,
    /// Kite altitude at the end [m].
    pub final_altitude: f64,
    /// Tether length at the end [m].
    pub final_tether_length: f64,
}

impl Metrics {
    /// Metrics before the first sample, for a drone with `battery_energy` [J].
    pub fn new(battery_energy: f64) -> Self {
        Self {
            release_time: None,
            release_altitude: None,
            peak_tether_force: 0.0,
            peak_link_force: 0.0,
            max_elevation: 0.0,
            saturation_time: 0.0,
            drone_energy: 0.0,
            battery_energy,
            duration: 0.0,
            min_clearance: f64::INFINITY,
            final_altitude: 0.0,
            final_tether_length: 0.0,
        }
    }

    /// Takes in the outputs `y` at the end of a sample, with the lowest kite point's height
    /// `lowest` [m].
    pub fn observe(&mut self, y: &PlantOutputs, lowest: f64) {
        self.peak_tether_force = self.peak_tether_force.max(y.tether_force);
        self.peak_link_force = self.peak_link_force.max(y.link_tension);
        self.max_elevation = self.max_elevation.max(plane_elevation(y));
        self.min_clearance = self.min_clearance.min(lowest);
        self.final_altitude = y.kite_position.z;
        self.final_tether_length = y.tether_length;
    }

    /// Takes in one control sample of length `dt` [s] of the drone drawing `power` [W] with
    /// its thrust `saturated` or not.
    pub fn fly(&mut self, dt: f64, power: f64, saturated: bool) {
        self.drone_energy += power * dt;
        if saturated {
            self.saturation_time += dt;
        }
    }

    /// The metrics by name, in a fixed order (`None`: did not happen).
    pub fn named(&self) -> [(&'static str, Option<f64>); 12] {
        let some = Some;
        [
            ("release_time", self.release_time),
            ("release_altitude", self.release_altitude),
            ("peak_tether_force", some(self.peak_tether_force)),
            ("peak_link_force", some(self.peak_link_force)),
            ("max_elevation", some(self.max_elevation)),
            ("saturation_time", some(self.saturation_time)),
            ("drone_energy", some(self.drone_energy)),
            ("battery_energy", some(self.battery_energy)),
            ("duration", some(self.duration)),
            ("min_clearance", some(self.min_clearance)),
            ("final_altitude", some(self.final_altitude)),
            ("final_tether_length", some(self.final_tether_length)),
        ]
    }
}
