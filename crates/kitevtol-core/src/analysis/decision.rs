//! The launch/landing decision of the paper's section VI (docs/analysis.md): from a
//! measured W20, whether to launch from the mast or with the drone, where to release, along
//! which path angle, and how fast to reel in for landing.

use super::equilibrium::{check_pitch, equilibria};
use crate::SystemConfig;
use crate::error::{Error, Result, check_range};
use crate::model::point_kite::PointKite;
use crate::wind::{Shear, release_altitude};
use std::f64::consts::FRAC_PI_2;

/// Step of the reel-in speed scan of [`landing_reel_speed`] [m/s].
const REEL_SCAN_STEP: f64 = 0.05;
/// Width of the final bisection bracket of [`landing_reel_speed`] [m/s].
const REEL_TOL: f64 = 1e-6;

/// How to launch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LaunchMode {
    /// From the mast with the force-controlled winch, without the drone (W20 ≥ W20,min,mast).
    Mast,
    /// Dragged up by the drone and released at the release altitude.
    Drone,
    /// Neither: no parking equilibrium, or the release altitude is out of reach.
    NotPossible,
}

impl LaunchMode {
    /// The mode's name in the API: `"mast"`, `"drone"` or `"none"`.
    pub fn name(self) -> &'static str {
        match self {
            LaunchMode::Mast => "mast",
            LaunchMode::Drone => "drone",
            LaunchMode::NotPossible => "none",
        }
    }
}

/// The decision for one measured W20.
#[derive(Debug, Clone, PartialEq)]
pub struct LaunchDecision {
    /// How to launch.
    pub mode: LaunchMode,
    /// Operational (release, or for the mast the reel-out end) altitude h_r [m]; NaN for `NotPossible`.
    pub release_altitude: f64,
    /// Mean wind at that altitude from the shear model [m/s]; NaN for `NotPossible`.
    pub wind_at_release: f64,
    /// Parking elevation β* at that wind and pitch [rad]: the highest root, the statically
    /// stable one where there are two; NaN when there is none.
    pub parking_elevation: f64,
    /// Launch path angle γ_l [rad]: the configured one, or β* where that is lower, so the kite
    /// stays below its parking elevation and moves towards it after release.
    pub path_angle: f64,
    /// Nominal reel-out speed of the launch v̄_ro [m/s] (config `launch.launch_speed`).
    pub reel_out_speed: f64,
    /// Nominal reel-in speed for landing from that altitude, v̄_ro < 0 [m/s]; NaN when the
    /// landing is not predictable (W20 < W20,min,mast) or no equilibrium exists.
    pub landing_reel_speed: f64,
    /// Why, in words.
    pub reason: String,
}

/// The fastest reel-in speed v_ro ≤ 0 [m/s] at wind `v_w` [m/s] and pitch [rad] for which a
/// feasible equilibrium (eq. 5-8, α in the trusted range) with β ≤ 90° still exists: the
/// landing speed read off the reel-in equilibrium map (Figs. 5-6). Scans v_ro downwards from 0
/// in steps of 0.05 m/s to the winch's speed limit, then bisects to 1e-6 m/s. A feasible
/// window narrower than the step beyond the first infeasible speed would be missed.
pub fn landing_reel_speed(kite: &PointKite, v_w: f64, pitch: f64, max_speed: f64) -> Result<f64> {
    check_pitch("pitch", pitch)?;
    let feasible = |v_ro: f64| -> Result<bool> {
        Ok(equilibria(kite, v_w, v_ro, pitch)?
            .iter()
            .any(|e| e.elevation <= FRAC_PI_2))
    };
    if !feasible(0.0)? {
        return Err(Error::NoSolution(format!(
            "no parking equilibrium with elevation <= 90 deg at v_w = {v_w} m/s, pitch {pitch} rad"
        )));
    }
    let steps = (max_speed / REEL_SCAN_STEP).floor() as usize;
    let mut good = 0.0;
    for i in 1..=steps {
        let v = -(i as f64) * REEL_SCAN_STEP;
        if !feasible(v)? {
            let mut bad = v;
            while good - bad > REEL_TOL {
                let mid = 0.5 * (good + bad);
                if feasible(mid)? {
                    good = mid
                } else {
                    bad = mid
                }
            }
            return Ok(good);
        }
        good = v;
    }
    Ok(-max_speed)
}

/// The decision of section VI for a measured `w20` [m/s] and an assumed pitch Θ_t [rad].
///
/// 1. W20 ≥ `launch.w20_mast_min`: launch from the mast; the kite parks at h_r,min.
/// 2. Otherwise the drone releases at h_r = max(h_r(W20), h_r,min) (eq. 24 solved for the
///    height, paper section IV.A.1; docs/wind.md), which must not
///    exceed h_r,max = t_max · v_d · sin γ_l (the flight-time bound).
/// 3. At that altitude the shear-model wind must give a parking equilibrium.
/// 4. Landing reels in at [`landing_reel_speed`], predictable only for W20 ≥ W20,min,mast.
pub fn launch_decision(config: &SystemConfig, w20: f64, pitch: f64) -> Result<LaunchDecision> {
    config.validate()?;
    check_range("w20", w20, 0.0, 60.0)?;
    check_pitch("pitch", pitch)?;
    let launch = &config.launch;
    let kite = PointKite::new(config)?;
    let shear = Shear::new(&crate::config::WindConfig {
        w20,
        ..config.wind.clone()
    });
    let gamma = launch.path_angle_deg.to_radians();
    let h_max = launch.max_launch_time * launch.launch_speed * gamma.sin();
    let not_possible = |reason: String| LaunchDecision {
        mode: LaunchMode::NotPossible,
        release_altitude: f64::NAN,
        wind_at_release: f64::NAN,
        parking_elevation: f64::NAN,
        path_angle: gamma,
        reel_out_speed: launch.launch_speed,
        landing_reel_speed: f64::NAN,
        reason,
    };
    let mast = w20 >= launch.w20_mast_min;
    let (mode, h_r, why) = if mast {
        (
            LaunchMode::Mast,
            launch.release_altitude_min,
            format!(
                "W20 = {w20} m/s >= {} m/s: mast launch",
                launch.w20_mast_min
            ),
        )
    } else if w20 <= 0.0 {
        return Ok(not_possible("no wind: W20 = 0".to_owned()));
    } else {
        let h = release_altitude(w20, launch.v_required, config.wind.roughness_length)?;
        if h.max(launch.release_altitude_min) > h_max {
            return Ok(not_possible(format!(
                "W20 = {w20} m/s needs a release altitude of {h:.1} m for {} m/s, above h_r,max = {h_max:.1} m",
                launch.v_required
            )));
        }
        (
            LaunchMode::Drone,
            h.max(launch.release_altitude_min),
            format!(
                "W20 = {w20} m/s < {} m/s: drone-assisted launch, release where the shear model gives {} m/s",
                launch.w20_mast_min, launch.v_required
            ),
        )
    };
    let v_r = shear.speed(h_r);
    let Some(park) = equilibria(&kite, v_r, 0.0, pitch)?
        .last()
        .map(|e| e.elevation)
    else {
        return Ok(not_possible(format!(
            "no parking equilibrium at {h_r:.1} m (v_w = {v_r:.2} m/s, pitch {:.1} deg)",
            pitch.to_degrees()
        )));
    };
    let (landing, landing_note) = if mast {
        match landing_reel_speed(&kite, v_r, pitch, config.winch.max_speed) {
            Ok(v) => (v, None),
            Err(Error::NoSolution(why)) => (f64::NAN, Some(why)),
            Err(e) => return Err(e),
        }
    } else {
        (f64::NAN, None)
    };
    let path_angle = gamma.min(park);
    let mut reason = format!(
        "{why}; parking elevation {:.1} deg at {h_r:.1} m",
        park.to_degrees()
    );
    if path_angle < gamma {
        reason += &format!(
            "; path angle lowered to the parking elevation from {} deg",
            launch.path_angle_deg
        );
    }
    if let Some(why) = landing_note {
        reason += &format!("; landing: {why}");
    }
    if !mast {
        reason += "; landing below W20,min,mast is not predictable (paper section VI)";
    }
    Ok(LaunchDecision {
        mode,
        release_altitude: h_r,
        wind_at_release: v_r,
        parking_elevation: park,
        path_angle,
        reel_out_speed: launch.launch_speed,
        landing_reel_speed: landing,
        reason,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decide(w20: f64) -> LaunchDecision {
        launch_decision(&SystemConfig::default(), w20, 0.0).unwrap()
    }

    #[test]
    fn modes_follow_the_paper_thresholds() {
        // Section VI: mast at W20 >= 8 m/s, drone below, nothing when h_r exceeds h_r,max.
        let strong = decide(10.0);
        assert_eq!(strong.mode, LaunchMode::Mast);
        assert_eq!(strong.release_altitude, 100.0);
        assert!(strong.landing_reel_speed < 0.0, "{strong:?}");
        let weak = decide(5.0);
        assert_eq!(weak.mode, LaunchMode::Drone);
        // h_r(5 m/s) = 114.8 m for v_req = 8 m/s (docs/analysis.md), and the shear model gives
        // 8 m/s there.
        assert!((weak.release_altitude - 114.8).abs() < 0.1, "{weak:?}");
        assert!((weak.wind_at_release - 8.0).abs() < 1e-9);
        assert!(weak.landing_reel_speed.is_nan());
        // Below W20,min = 4.76 m/s the release altitude exceeds h_r,max = 171 m.
        assert_eq!(decide(4.5).mode, LaunchMode::NotPossible);
        assert_eq!(decide(0.0).mode, LaunchMode::NotPossible);
        assert!(launch_decision(&SystemConfig::default(), f64::NAN, 0.0).is_err());
    }

    #[test]
    fn path_angle_stays_below_the_parking_elevation() {
        for w20 in [5.0, 6.0, 8.0, 12.0] {
            let d = decide(w20);
            assert!(d.path_angle <= d.parking_elevation, "{d:?}");
            assert!(d.path_angle <= 72f64.to_radians() + 1e-15);
        }
    }

    #[test]
    fn path_angle_is_lowered_to_a_lower_parking_elevation() {
        // At a strongly negative pitch the kite parks below the configured γ_l = 72°: the
        // path angle must then be the parking elevation, and the reason must say so.
        let d = launch_decision(&SystemConfig::default(), 10.0, (-20f64).to_radians()).unwrap();
        assert!(d.parking_elevation < 72f64.to_radians(), "{d:?}");
        assert_eq!(d.path_angle, d.parking_elevation);
        assert!(d.reason.contains("lowered"), "{}", d.reason);
    }

    #[test]
    fn landing_speed_is_the_edge_of_the_feasible_reel_in_range() {
        let cfg = SystemConfig::default();
        let kite = PointKite::new(&cfg).unwrap();
        let v = landing_reel_speed(&kite, 8.0, 0.0, 8.0).unwrap();
        let ok = |v_ro: f64| {
            equilibria(&kite, 8.0, v_ro, 0.0)
                .unwrap()
                .iter()
                .any(|e| e.elevation <= FRAC_PI_2)
        };
        // Bisected to 1e-6 m/s: feasible at v, infeasible 1e-5 m/s faster.
        assert!(ok(v) && !ok(v - 1e-5), "v = {v}");
        // Paper: about -1.6 m/s at 8 m/s and pitch 0 (section II.A, Fig. 5; docs/analysis.md).
        assert!((v + 1.6).abs() < 0.2, "v = {v}");
    }
}
