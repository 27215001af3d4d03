//! The system configuration: kite, tether, winch, drone, wind, environment and launch
//! parameters, with the paper's defaults. It is (de)serialised with serde (TOML files, JSON
//! across the Python boundary) and validated once, at the boundary, by [`SystemConfig::validate`].
//! Missing fields take their defaults, unknown fields are errors. Angles in files carry a
//! `_deg` suffix; everything else is SI.

mod drone;
mod environment;
mod kite;
mod launch;
mod polar;
mod tether;
mod winch;
mod wind;

pub use drone::DroneConfig;
pub use environment::EnvironmentConfig;
pub use kite::KiteConfig;
pub use launch::LaunchConfig;
pub use polar::PolarConfig;
pub use tether::TetherConfig;
pub use winch::WinchConfig;
pub use wind::{NearGround, WindConfig, WindProfile};

use crate::error::{Error, Result};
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
    /// The multicopter and its sizing inputs (eq. 9-10, Tables 1-2).
    pub drone: DroneConfig,
    /// The wind (eq. 24 and Dryden turbulence, docs/wind.md).
    pub wind: WindConfig,
    /// Air and gravity.
    pub environment: EnvironmentConfig,
    /// The launch/landing decision (paper section VI) and the release altitude.
    pub launch: LaunchConfig,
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
    // serde_json ends its message with the position in the JSON text the bindings wrote,
    // which the user never saw: " at line 1 column 13".
    let inner = e.inner().to_string();
    let what = match inner.rsplit_once(" at line ") {
        Some((what, at)) if at.contains(" column ") => what.to_owned(),
        _ => inner,
    };
    Error::config(
        if field == "." {
            "config".to_owned()
        } else {
            field
        },
        what,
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
