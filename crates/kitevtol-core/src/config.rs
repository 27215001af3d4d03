//! The system configuration: kite, tether, winch, drone, wind, environment and launch
//! parameters, with the paper's defaults. It is (de)serialised with serde (TOML files, JSON
//! across the Python boundary) and validated once, at the boundary, by [`SystemConfig::validate`].
//! Missing fields take their defaults, unknown fields are errors. Angles in files carry a
//! `_deg` suffix; everything else is SI.

use crate::error::{Error, Result, check_positive, check_range};
use serde::{Deserialize, Serialize};

/// One foot [m].
pub const FOOT: f64 = 0.3048;

/// The whole system of the paper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct SystemConfig {
    /// The kite and its steering unit (KCU).
    pub kite: KiteConfig,
    /// The tether.
    pub tether: TetherConfig,
    /// The ground-station winch.
    pub winch: WinchConfig,
    /// The multicopter and its sizing inputs (SPEC §3, Tables 1-2).
    pub drone: DroneConfig,
    /// The wind (SPEC §4).
    pub wind: WindConfig,
    /// Air and gravity.
    pub environment: EnvironmentConfig,
    /// The launch/landing decision (SPEC §2, last paragraph; §4 release altitude).
    pub launch: LaunchConfig,
}

/// The HYDRA leading-edge-inflatable kite with its KCU (reference/kps4.md §1-2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KiteConfig {
    /// Projected reference area S_k [m²].
    pub area: f64,
    /// Kite mass without the KCU [kg].
    pub mass: f64,
    /// Mass of the kite control unit (KCU) [kg].
    pub kcu_mass: f64,
    /// Kite height h_k, KCU-plane to top particle minus bridle [m].
    pub height: f64,
    /// Bridle height h_b, KCU to the kite's side plane [m].
    pub bridle_height: f64,
    /// Span w between the tip particles [m].
    pub width: f64,
    /// Offset of the nose particle, as a fraction of the width [-].
    pub nose_offset: f64,
    /// Fraction of the kite mass in the nose particle [-].
    pub rel_nose_mass: f64,
    /// Fraction of the remaining mass in the top particle [-].
    pub rel_top_mass: f64,
    /// Area fraction of each side plate [-].
    pub side_fraction: f64,
    /// Angle-of-attack offset of the top plate [deg].
    pub alpha_zero_deg: f64,
    /// Angle-of-attack offset of the side plates [deg].
    pub alpha_zero_tip_deg: f64,
    /// Side-plate angle-of-attack change at full steering u_s = 1 [deg].
    pub max_steering_deg: f64,
    /// Lift and drag polars.
    pub polar: PolarConfig,
}

/// Polar tables (angles in degrees) and the drag factor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PolarConfig {
    /// Angles of attack of the lift table [deg], strictly increasing.
    pub alpha_cl_deg: Vec<f64>,
    /// Lift coefficients C_L at `alpha_cl_deg` [-].
    pub cl_values: Vec<f64>,
    /// Angles of attack of the drag table [deg], strictly increasing.
    pub alpha_cd_deg: Vec<f64>,
    /// Drag coefficients C_D at `alpha_cd_deg` [-].
    pub cd_values: Vec<f64>,
    /// Factor applied to every C_D [-]. 1.0 uses the tables as published; KiteModels.jl's
    /// default model version multiplies them by 0.93 (reference/kps4.md §2).
    pub drag_factor: f64,
}

/// The tether (reference/kps4.md §3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TetherConfig {
    /// Diameter d_t [m].
    pub diameter: f64,
    /// Material density ρ_t [kg/m³] (mass per length ρ_t π d²/4).
    pub density: f64,
    /// Axial stiffness per unit length c_spring = EA [N]; a segment of rest length L has k = c_spring/L.
    pub stiffness: f64,
    /// Axial damping per unit length [N s]; a segment of rest length L has c = damping/L.
    pub damping: f64,
    /// Drag coefficient of the tether cross-flow c_d,t [-].
    pub drag_coefficient: f64,
    /// Number of tether segments n [-].
    pub segments: usize,
}

/// The TU Delft ground-station winch, motor side as published (reference/kps4.md §4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WinchConfig {
    /// Drum radius r_w [m].
    pub drum_radius: f64,
    /// Gear ratio n (motor turns per drum turn) [-].
    pub gear_ratio: f64,
    /// Motor-side inertia I [kg m²].
    pub motor_inertia: f64,
    /// Viscous friction coefficient c_vf [N s/m].
    pub viscous_friction: f64,
    /// Largest tether force the winch may hold [N].
    pub max_force: f64,
    /// Largest reel speed magnitude [m/s].
    pub max_speed: f64,
    /// Largest reel acceleration magnitude [m/s²].
    pub max_acceleration: f64,
    /// Tether length the drum holds [m] (choice: 1000 m, the order of the TU Delft ground
    /// station's drum); reeling out to it ends a run.
    pub drum_capacity: f64,
}

/// The multicopter and the inputs of its sizing (SPEC §3, Tables 1-2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DroneConfig {
    /// Battery specific energy γ_E [Wh/kg].
    pub energy_density_wh_per_kg: f64,
    /// Tether mass carried m_t [kg].
    pub tether_mass: f64,
    /// Total rotor disc area A_p [m²].
    pub rotor_area: f64,
    /// Motor specific mass λ_M [kg/kW].
    pub motor_mass_per_kw: f64,
    /// Frame (empty) mass m_0 [kg].
    pub frame_mass: f64,
    /// Thrust-to-weight ratio λ [-].
    pub thrust_to_weight: f64,
    /// Electrical efficiency η_e [-].
    pub efficiency: f64,
    /// Launch (flight) time t_L [s].
    pub flight_time: f64,
}

/// How the shear profile is continued below its validity limit of 3 ft.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NearGround {
    /// Hold the 3 ft value down to the ground.
    Hold,
    /// Taper linearly from the 3 ft value to zero at the ground.
    Taper,
}

/// The mean-wind profile over height.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WindProfile {
    /// The MIL-F-8785C logarithmic shear of eq. 24 (with `near_ground` below 3 ft).
    Shear,
    /// W20 at every height, down to the ground (analytic checks and tests).
    Uniform,
}

/// The wind (SPEC §4): mean profile, Dryden turbulence, and how the turbulence field is
/// sampled (`crate::wind::WindField` documents the design).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WindConfig {
    /// Mean wind speed W20 at 20 ft (6.096 m) [m/s].
    pub w20: f64,
    /// Wind direction ξ, from north [deg] (the paper uses 0).
    pub direction_deg: f64,
    /// Roughness length z0 [m] (0.15 ft for MIL-F-8785C category C).
    pub roughness_length: f64,
    /// Treatment of the shear below 3 ft.
    pub near_ground: NearGround,
    /// Mean-wind profile: the shear of eq. 24, or uniform W20 (constant-wind mode).
    pub profile: WindProfile,
    /// Superimpose Dryden turbulence (MIL-F-8785C low altitude) on the mean wind.
    pub turbulence: bool,
    /// Factor on all three turbulence intensities σ_u, σ_v, σ_w [-] (1 = MIL-F-8785C).
    pub intensity_scale: f64,
    /// Seed of the turbulence (ChaCha12); the same seed gives the same bits on every run.
    pub seed: u64,
    /// Number of height levels carrying independent turbulence processes [-].
    pub levels: usize,
    /// Height of the lowest level [m]; below it the lowest level's gusts are held.
    pub level_min: f64,
    /// Height of the highest level [m]; above it the highest level's gusts are held.
    pub level_max: f64,
    /// Sampling of each level: scale lengths L_w flown per stored sample, V·Δt/L_w [-].
    pub resolution: f64,
    /// Floor of the speed V through the frozen field (the Dryden "airspeed") [m/s].
    pub speed_floor: f64,
    /// Upwind extent of the frozen field, x_W ≥ -upwind_extent [m].
    pub upwind_extent: f64,
    /// Downwind extent of the frozen field, x_W ≤ downwind_extent [m].
    pub downwind_extent: f64,
}

/// Air and gravity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EnvironmentConfig {
    /// Air density ρ [kg/m³].
    pub air_density: f64,
    /// Gravitational acceleration g [m/s²].
    pub gravity: f64,
}

/// Parameters of the launch/landing decision and the release altitude (SPEC §2, §4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LaunchConfig {
    /// Lowest W20 for a launch from the mast without the drone [m/s].
    pub w20_mast_min: f64,
    /// Wind speed v_w,req needed for a parking equilibrium at the release altitude [m/s].
    pub v_required: f64,
    /// Lowest release altitude h_r,min [m].
    pub release_altitude_min: f64,
    /// Longest launch time [s] (bounds the path length, hence h_r,max).
    pub max_launch_time: f64,
    /// Nominal launch speed along the path v_d [m/s].
    pub launch_speed: f64,
    /// Launch path angle γ_l [deg].
    pub path_angle_deg: f64,
    /// Smallest and largest angle of attack of a feasible equilibrium [deg].
    pub alpha_min_deg: f64,
    /// See `alpha_min_deg` [deg].
    pub alpha_max_deg: f64,
}

impl Default for KiteConfig {
    fn default() -> Self {
        Self {
            area: 10.18,
            mass: 6.21,
            kcu_mass: 8.4,
            height: 2.23,
            bridle_height: 4.9,
            width: 5.77,
            nose_offset: 0.2,
            rel_nose_mass: 0.47,
            rel_top_mass: 0.4,
            side_fraction: 0.306,
            alpha_zero_deg: 4.0,
            alpha_zero_tip_deg: 10.0,
            max_steering_deg: 16.834,
            polar: PolarConfig::default(),
        }
    }
}

impl Default for PolarConfig {
    fn default() -> Self {
        Self {
            alpha_cl_deg: vec![
                -180., -160., -90., -20., -10., -5., 0., 20., 40., 90., 160., 180.,
            ],
            cl_values: vec![
                0.0, 0.5, 0.0, 0.08, 0.125, 0.15, 0.2, 1.0, 1.0, 0.0, -0.5, 0.0,
            ],
            alpha_cd_deg: vec![
                -180., -170., -140., -90., -20., 0., 20., 90., 140., 170., 180.,
            ],
            cd_values: vec![0.5, 0.5, 0.5, 1.0, 0.2, 0.1, 0.2, 1.0, 0.5, 0.5, 0.5],
            drag_factor: 1.0,
        }
    }
}

impl Default for TetherConfig {
    fn default() -> Self {
        Self {
            diameter: 0.004,
            density: 724.0,
            stiffness: 614_600.0,
            damping: 473.0,
            drag_coefficient: 0.958,
            segments: 6,
        }
    }
}

impl Default for WinchConfig {
    fn default() -> Self {
        Self {
            drum_radius: 0.1615,
            gear_ratio: 6.2,
            motor_inertia: 0.204,
            viscous_friction: 30.6,
            max_force: 4000.0,
            max_speed: 8.0,
            max_acceleration: 4.0,
            drum_capacity: 1000.0,
        }
    }
}

impl Default for DroneConfig {
    fn default() -> Self {
        Self {
            energy_density_wh_per_kg: 130.0,
            tether_mass: 1.3,
            rotor_area: 0.28,
            motor_mass_per_kw: 0.2,
            frame_mass: 0.5,
            thrust_to_weight: 1.2,
            efficiency: 0.8,
            flight_time: 180.0,
        }
    }
}

impl Default for WindConfig {
    fn default() -> Self {
        Self {
            w20: 8.0,
            direction_deg: 0.0,
            roughness_length: 0.04572,
            near_ground: NearGround::Hold,
            profile: WindProfile::Shear,
            turbulence: true,
            intensity_scale: 1.0,
            seed: 0,
            levels: 12,
            level_min: 10.0 * FOOT,
            level_max: 1000.0 * FOOT,
            resolution: 0.02,
            speed_floor: 0.5,
            upwind_extent: 100.0,
            downwind_extent: 500.0,
        }
    }
}

impl Default for EnvironmentConfig {
    fn default() -> Self {
        Self {
            air_density: 1.225,
            gravity: 9.81,
        }
    }
}

impl Default for LaunchConfig {
    fn default() -> Self {
        Self {
            w20_mast_min: 8.0,
            v_required: 8.0,
            release_altitude_min: 100.0,
            max_launch_time: 180.0,
            launch_speed: 1.0,
            path_angle_deg: 72.0,
            alpha_min_deg: 0.0,
            alpha_max_deg: 30.0,
        }
    }
}

impl KiteConfig {
    /// Mass of kite and KCU together, m = m_kite + m_KCU [kg] (the paper's m_k = 14.61 kg).
    pub fn total_mass(&self) -> f64 {
        self.mass + self.kcu_mass
    }

    fn validate(&self) -> Result<()> {
        check_positive("kite.area", self.area, 1000.0)?;
        check_positive("kite.mass", self.mass, 1000.0)?;
        check_range("kite.kcu_mass", self.kcu_mass, 0.0, 1000.0)?;
        check_positive("kite.height", self.height, 100.0)?;
        check_positive("kite.bridle_height", self.bridle_height, 100.0)?;
        check_positive("kite.width", self.width, 100.0)?;
        check_range("kite.nose_offset", self.nose_offset, 0.0, 1.0)?;
        check_range("kite.rel_nose_mass", self.rel_nose_mass, 0.0, 1.0)?;
        check_range("kite.rel_top_mass", self.rel_top_mass, 0.0, 1.0)?;
        check_range("kite.side_fraction", self.side_fraction, 0.0, 0.5)?;
        check_range("kite.alpha_zero_deg", self.alpha_zero_deg, -45.0, 45.0)?;
        check_range(
            "kite.alpha_zero_tip_deg",
            self.alpha_zero_tip_deg,
            -45.0,
            45.0,
        )?;
        check_range("kite.max_steering_deg", self.max_steering_deg, 0.0, 45.0)?;
        self.polar.validate("kite.polar")
    }
}

impl PolarConfig {
    /// Checks the tables (finite, ≥ 4 points, increasing, matching lengths) and the drag factor.
    pub fn validate(&self, path: &str) -> Result<()> {
        for (name, x, y) in [
            ("cl", &self.alpha_cl_deg, &self.cl_values),
            ("cd", &self.alpha_cd_deg, &self.cd_values),
        ] {
            let field = format!("{path}.{name}_values");
            crate::aero::spline::check_table_shape(&field, x, y)?;
            for (i, &a) in x.iter().enumerate() {
                check_range(&format!("{path}.alpha_{name}_deg[{i}]"), a, -360.0, 360.0)?;
            }
            for (i, &c) in y.iter().enumerate() {
                check_range(&format!("{field}[{i}]"), c, -10.0, 10.0)?;
            }
            if let Some(i) = x.windows(2).position(|w| w[1] <= w[0]) {
                return Err(Error::config(
                    format!("{path}.alpha_{name}_deg[{}]", i + 1),
                    x[i + 1],
                    format!("> {} (angles strictly increasing)", x[i]),
                ));
            }
        }
        check_positive(&format!("{path}.drag_factor"), self.drag_factor, 10.0)
    }
}

impl TetherConfig {
    /// Mass per unit length ρ_t π d²/4 [kg/m].
    pub fn mass_per_length(&self) -> f64 {
        self.density * std::f64::consts::PI * 0.25 * self.diameter * self.diameter
    }

    fn validate(&self) -> Result<()> {
        check_positive("tether.diameter", self.diameter, 0.1)?;
        check_positive("tether.density", self.density, 20_000.0)?;
        check_positive("tether.stiffness", self.stiffness, 1e10)?;
        check_range("tether.damping", self.damping, 0.0, 1e8)?;
        check_range("tether.drag_coefficient", self.drag_coefficient, 0.0, 5.0)?;
        if !(1..=64).contains(&self.segments) {
            return Err(Error::config(
                "tether.segments",
                self.segments,
                "an integer in [1, 64]",
            ));
        }
        Ok(())
    }
}

impl WinchConfig {
    fn validate(&self) -> Result<()> {
        check_positive("winch.drum_radius", self.drum_radius, 10.0)?;
        check_positive("winch.gear_ratio", self.gear_ratio, 1000.0)?;
        check_positive("winch.motor_inertia", self.motor_inertia, 1e4)?;
        check_range("winch.viscous_friction", self.viscous_friction, 0.0, 1e6)?;
        check_positive("winch.max_force", self.max_force, 1e7)?;
        check_positive("winch.max_speed", self.max_speed, 100.0)?;
        check_positive("winch.max_acceleration", self.max_acceleration, 1000.0)?;
        check_positive("winch.drum_capacity", self.drum_capacity, 1e5)
    }
}

impl DroneConfig {
    fn validate(&self) -> Result<()> {
        check_positive(
            "drone.energy_density_wh_per_kg",
            self.energy_density_wh_per_kg,
            10_000.0,
        )?;
        check_range("drone.tether_mass", self.tether_mass, 0.0, 1000.0)?;
        check_positive("drone.rotor_area", self.rotor_area, 1000.0)?;
        check_range(
            "drone.motor_mass_per_kw",
            self.motor_mass_per_kw,
            0.0,
            100.0,
        )?;
        check_range("drone.frame_mass", self.frame_mass, 0.0, 1000.0)?;
        check_range("drone.thrust_to_weight", self.thrust_to_weight, 1.0, 10.0)?;
        check_positive("drone.efficiency", self.efficiency, 1.0)?;
        check_positive("drone.flight_time", self.flight_time, 1e5)
    }
}

impl WindConfig {
    /// Checks every wind field (the names in errors are `wind.<field>`).
    pub fn validate(&self) -> Result<()> {
        check_range("wind.w20", self.w20, 0.0, 60.0)?;
        check_range("wind.direction_deg", self.direction_deg, -360.0, 360.0)?;
        check_positive("wind.roughness_length", self.roughness_length, 0.9)?;
        check_range("wind.intensity_scale", self.intensity_scale, 0.0, 10.0)?;
        if self.seed > i64::MAX as u64 {
            return Err(Error::config(
                "wind.seed",
                self.seed,
                format!("an integer in [0, {}]", i64::MAX),
            ));
        }
        if !(2..=64).contains(&self.levels) {
            return Err(Error::config(
                "wind.levels",
                self.levels,
                "an integer in [2, 64]",
            ));
        }
        check_positive("wind.level_min", self.level_min, 1000.0)?;
        check_range(
            "wind.level_max",
            self.level_max,
            1.01 * self.level_min,
            3000.0,
        )?;
        check_positive("wind.resolution", self.resolution, 0.5)?;
        check_positive("wind.speed_floor", self.speed_floor, 10.0)?;
        check_range("wind.upwind_extent", self.upwind_extent, 0.0, 1e5)?;
        check_range("wind.downwind_extent", self.downwind_extent, 0.0, 1e5)
    }
}

impl EnvironmentConfig {
    fn validate(&self) -> Result<()> {
        check_positive("environment.air_density", self.air_density, 10.0)?;
        check_positive("environment.gravity", self.gravity, 100.0)
    }
}

impl LaunchConfig {
    fn validate(&self) -> Result<()> {
        check_range("launch.w20_mast_min", self.w20_mast_min, 0.0, 60.0)?;
        check_positive("launch.v_required", self.v_required, 60.0)?;
        check_positive(
            "launch.release_altitude_min",
            self.release_altitude_min,
            300.0,
        )?;
        check_positive("launch.max_launch_time", self.max_launch_time, 1e5)?;
        check_positive("launch.launch_speed", self.launch_speed, 20.0)?;
        check_positive("launch.path_angle_deg", self.path_angle_deg, 89.0)?;
        check_range("launch.alpha_min_deg", self.alpha_min_deg, -30.0, 60.0)?;
        check_range(
            "launch.alpha_max_deg",
            self.alpha_max_deg,
            self.alpha_min_deg,
            60.0,
        )
    }
}

impl SystemConfig {
    /// Checks every field; the first violation is returned as [`Error::Config`].
    pub fn validate(&self) -> Result<()> {
        self.kite.validate()?;
        self.tether.validate()?;
        self.winch.validate()?;
        self.drone.validate()?;
        self.wind.validate()?;
        self.environment.validate()?;
        self.launch.validate()
    }

    /// Parses and validates a configuration from TOML text; missing fields take defaults.
    pub fn from_toml_str(text: &str) -> Result<Self> {
        let de = toml::Deserializer::parse(text)
            .map_err(|e| Error::config("toml", e.message(), "valid TOML"))?;
        let cfg: Self = serde_path_to_error::deserialize(de).map_err(path_error)?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// Serialises the configuration as TOML text.
    pub fn to_toml_string(&self) -> Result<String> {
        toml::to_string(self).map_err(|e| Error::Io(format!("cannot write TOML: {e}")))
    }

    /// Parses and validates a configuration from JSON text (the form that crosses from Python).
    pub fn from_json_str(text: &str) -> Result<Self> {
        let mut de = serde_json::Deserializer::from_str(text);
        let cfg: Self = serde_path_to_error::deserialize(&mut de).map_err(path_error)?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// Serialises the configuration as JSON text.
    pub fn to_json_string(&self) -> String {
        // Serialising plain structs of numbers, strings and vectors cannot fail.
        serde_json::to_string(self).unwrap_or_default()
    }
}

pub(crate) fn path_error<E: std::fmt::Display>(e: serde_path_to_error::Error<E>) -> Error {
    let field = e.path().to_string();
    Error::config(
        if field == "." {
            "config".to_owned()
        } else {
            field
        },
        e.inner(),
        "of the documented type",
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_valid_and_round_trips() {
        let cfg = SystemConfig::default();
        cfg.validate().unwrap();
        let text = cfg.to_toml_string().unwrap();
        let back = SystemConfig::from_toml_str(&text);
        assert_eq!(back, Ok(cfg.clone()), "{text}");
        assert_eq!(
            SystemConfig::from_json_str(&cfg.to_json_string()).unwrap(),
            cfg
        );
        assert!((cfg.kite.total_mass() - 14.61).abs() < 1e-12);
        assert!((cfg.tether.mass_per_length() - 0.009098).abs() < 1e-6);
    }

    #[test]
    fn partial_toml_takes_defaults_and_bad_fields_are_named() {
        let cfg = SystemConfig::from_toml_str("[kite]\narea = 12.0\n").unwrap();
        assert_eq!(cfg.kite.area, 12.0);
        assert_eq!(cfg.kite.mass, 6.21);
        let e = SystemConfig::from_toml_str("[kite]\narea = -1.0\n").unwrap_err();
        assert!(
            matches!(e, Error::Config { ref field, .. } if field == "kite.area"),
            "{e}"
        );
        let e = SystemConfig::from_toml_str("[kite]\nareas = 1.0\n").unwrap_err();
        assert!(e.to_string().contains("areas"), "{e}");
        let e = SystemConfig::from_json_str(r#"{"tether": {"segments": "six"}}"#).unwrap_err();
        assert!(
            matches!(e, Error::Config { ref field, .. } if field == "tether.segments"),
            "{e}"
        );
        let e = SystemConfig::from_json_str(
            r#"{"kite": {"polar": {"alpha_cl_deg": [0, 2, 1, 3], "cl_values": [0, 0, 0, 0]}}}"#,
        )
        .unwrap_err();
        assert!(e.to_string().contains("alpha_cl_deg"), "{e}");
    }
}
