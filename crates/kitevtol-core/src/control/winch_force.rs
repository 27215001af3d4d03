//! Tether-force control of the winch for the mast launch and the landing (paper eq. 64,
//! docs/control.md): a state machine with hysteresis picks a reel-speed set-point, and the
//! speed controller of [`super::winch_speed`] turns it into the motor torque.
//!
//! States s0 (nominal), s1 (tension high), s2 (tension low), thresholds
//! T_min,l < T_min,u < T_max,l < T_max,u:
//!
//! * s0 → s1 when T > T_max,u, s1 → s0 when T < T_max,l;
//! * s0 → s2 when T < T_min,l, s2 → s0 when T > T_min,u;
//! * set-point s0: v̄_ro; s1: v̄_ro + K_p (T − T_max,l) (reel out faster); s2:
//!   v̄_ro − K_p (T_min,u − T) (reel in), limited to the winch's ±v_max.
//!
//! The extracted eq. 64 reads −K_p |T − T_max,l| in s1 and K_p |T − T_min,u| in s2; its text
//! says the reel-out speed is increased in s1 and a higher reel-in speed issued in s2, which
//! is what the set-points above do (positive v_ro reels out). Both are continuous where the
//! machine returns to s0 (T = T_max,l, T = T_min,u). One transition at most per sample.
//! A force that moves by less than the hysteresis width between two switches cannot switch
//! back: noise of peak-to-peak amplitude below T_max,u − T_max,l (or T_min,u − T_min,l)
//! causes no chattering.

use serde::{Deserialize, Serialize};

use super::Controller;
use super::winch_speed::{WinchSpeedController, WinchSpeedInput};
use crate::error::{Error, Result, check_positive, check_range};

/// Thresholds, gain and nominal speed of the state machine.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WinchForceParams {
    /// T_min,l [N]: below it, reel in (default 300).
    pub min_lower: f64,
    /// T_min,u [N]: above it, back to nominal (default 500).
    pub min_upper: f64,
    /// T_max,l [N]: below it, back to nominal (default 2000).
    pub max_lower: f64,
    /// T_max,u [N]: above it, reel out faster (default 2500).
    pub max_upper: f64,
    /// Gain K_p [m/(s N)] (default 2e-3: 1 m/s more per 500 N).
    pub gain: f64,
    /// Nominal reel speed v̄_ro [m/s] (> 0 launch, < 0 landing; default 1).
    pub nominal_speed: f64,
}

impl Default for WinchForceParams {
    fn default() -> Self {
        Self {
            min_lower: 300.0,
            min_upper: 500.0,
            max_lower: 2000.0,
            max_upper: 2500.0,
            gain: 2e-3,
            nominal_speed: 1.0,
        }
    }
}

impl WinchForceParams {
    /// Checks every field and the order of the thresholds; errors name the field as
    /// `winch_force.<name>`.
    pub fn validate(&self) -> Result<()> {
        check_range("winch_force.min_lower", self.min_lower, 0.0, 1e6)?;
        let order = [
            (
                "winch_force.min_upper",
                self.min_upper,
                self.min_lower,
                "min_lower",
            ),
            (
                "winch_force.max_lower",
                self.max_lower,
                self.min_upper,
                "min_upper",
            ),
            (
                "winch_force.max_upper",
                self.max_upper,
                self.max_lower,
                "max_lower",
            ),
        ];
        for (field, value, below, name) in order {
            if !(value.is_finite() && value > below && value <= 1e6) {
                return Err(Error::config(
                    field,
                    value,
                    format!("in ({below}, 1e6] N (above {name})"),
                ));
            }
        }
        check_positive("winch_force.gain", self.gain, 1.0)?;
        check_range(
            "winch_force.nominal_speed",
            self.nominal_speed,
            -100.0,
            100.0,
        )
    }
}

/// The state of eq. 64.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TensionState {
    /// s0: nominal reel speed.
    Nominal,
    /// s1: tension high, reel out faster.
    High,
    /// s2: tension low, reel in.
    Low,
}

/// The state machine of eq. 64: from the measured tether force T [N] a reel-speed set-point.
#[derive(Debug, Clone, PartialEq)]
pub struct TensionStateMachine {
    params: WinchForceParams,
    max_speed: f64,
    state: TensionState,
}

impl TensionStateMachine {
    /// A machine in s0 whose set-points are limited to ±`max_speed` [m/s] (the winch's).
    pub fn new(params: WinchForceParams, max_speed: f64) -> Result<Self> {
        params.validate()?;
        check_positive("winch.max_speed", max_speed, 100.0)?;
        Ok(Self {
            params,
            max_speed,
            state: TensionState::Nominal,
        })
    }

    /// The current state.
    pub fn state(&self) -> TensionState {
        self.state
    }
}

impl Controller for TensionStateMachine {
    /// Measured tether force at the winch T [N].
    type Input = f64;
    /// The state after this sample's transition and the reel-speed set-point [m/s].
    type Output = (TensionState, f64);

    fn update(&mut self, _dt: f64, tension: &f64) -> (TensionState, f64) {
        let p = &self.params;
        let t = *tension;
        self.state = match self.state {
            TensionState::Nominal if t > p.max_upper => TensionState::High,
            TensionState::Nominal if t < p.min_lower => TensionState::Low,
            TensionState::High if t < p.max_lower => TensionState::Nominal,
            TensionState::Low if t > p.min_upper => TensionState::Nominal,
            s => s,
        };
        let v = match self.state {
            TensionState::Nominal => p.nominal_speed,
            TensionState::High => p.nominal_speed + p.gain * (t - p.max_lower),
            TensionState::Low => p.nominal_speed - p.gain * (p.min_upper - t),
        };
        let v = if v.is_finite() { v } else { p.nominal_speed };
        (self.state, v.clamp(-self.max_speed, self.max_speed))
    }
}

/// What the force controller reads at a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WinchForceInput {
    /// Measured tether force at the drum [N].
    pub tension: f64,
    /// Measured drum speed ω_w [rad/s].
    pub omega: f64,
}

/// The command of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WinchForceOutput {
    /// Motor torque M_c [N m].
    pub torque: f64,
    /// Reel-speed set-point [m/s].
    pub set_point: f64,
    /// State of the machine.
    pub state: TensionState,
}

/// The force controller: the state machine followed by the speed controller.
#[derive(Debug, Clone, PartialEq)]
pub struct WinchForceController {
    machine: TensionStateMachine,
    speed: WinchSpeedController,
}

impl WinchForceController {
    /// The machine of `params` limited to the speed controller's drum speed, composed with
    /// `speed`.
    pub fn new(params: WinchForceParams, speed: WinchSpeedController) -> Result<Self> {
        let drum = speed.drum();
        let machine = TensionStateMachine::new(params, drum.max_omega * drum.radius)?;
        Ok(Self { machine, speed })
    }
}

impl Controller for WinchForceController {
    type Input = WinchForceInput;
    type Output = WinchForceOutput;

    fn update(&mut self, dt: f64, input: &WinchForceInput) -> WinchForceOutput {
        let (state, set_point) = self.machine.update(dt, &input.tension);
        let speed_input = WinchSpeedInput {
            set_point,
            omega: input.omega,
            tension: input.tension,
        };
        WinchForceOutput {
            torque: self.speed.update(dt, &speed_input),
            set_point,
            state,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::winch_speed::WinchSpeedParams;
    use crate::model::winch::WinchModel;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn machine() -> TensionStateMachine {
        TensionStateMachine::new(WinchForceParams::default(), 8.0).unwrap()
    }

    /// Every transition at its threshold (strict inequalities), the set-point of each state,
    /// and no direct s1 ↔ s2.
    #[test]
    fn every_transition_and_set_point() {
        use TensionState::*;
        let mut m = machine();
        let mut step = |t: f64| m.update(0.02, &t);
        assert_eq!(step(1000.0), (Nominal, 1.0));
        assert_eq!(step(2500.0), (Nominal, 1.0)); // not above T_max,u
        let (s, v) = step(2600.0);
        assert_eq!(s, High); // s0 → s1
        assert!((v - (1.0 + 2e-3 * 600.0)).abs() < 1e-12);
        assert_eq!(step(2000.0).0, High); // not below T_max,l; v = v̄ there
        assert_eq!(step(2000.0).1, 1.0);
        assert_eq!(step(100.0).0, Nominal); // s1 → s0 (one transition per sample)
        let (s, v) = step(100.0);
        assert_eq!(s, Low); // s0 → s2
        assert!((v - (1.0 - 2e-3 * 400.0)).abs() < 1e-12);
        assert_eq!(step(500.0).0, Low); // not above T_min,u
        assert_eq!(step(5000.0).0, Nominal); // s2 → s0
        assert_eq!(step(300.0).0, Nominal); // not below T_min,l
        // Limited to the winch speed: 1 + 2e-3 (10⁴ − 2000) = 17 → 8 m/s.
        assert_eq!(step(1e4), (High, 8.0));
    }

    /// Counts the state switches for a force `signal(t)` plus seeded uniform noise of
    /// amplitude `noise` [N], 100 s at 50 Hz.
    fn switches(params: WinchForceParams, signal: impl Fn(f64) -> f64, noise: f64) -> usize {
        let mut rng = ChaCha8Rng::seed_from_u64(64);
        let mut m = TensionStateMachine::new(params, 8.0).unwrap();
        let mut last = m.state();
        let mut count = 0;
        for k in 0..5000 {
            let t = signal(k as f64 * 0.02) + rng.random_range(-noise..noise);
            let (s, _) = m.update(0.02, &t);
            count += usize::from(s != last);
            last = s;
        }
        count
    }

    /// Noise of ±200 N (400 N peak to peak, below the 500 N hysteresis) on a force that sits
    /// at T_max,u = 2500 N: one switch into s1 and none back. A sinusoid 1400 ± 1300 N
    /// (period 20 s) with noise of ±90 N (180 N peak to peak, below the narrower 200 N
    /// hysteresis at T_min) visits s1 and s2 once per period: exactly 4 switches per period,
    /// 20 in 100 s. Without hysteresis (T_max,l 1 mN below T_max,u) the first case chatters:
    /// over 1000 switches.
    #[test]
    fn no_chattering_on_a_noisy_force() {
        let p = WinchForceParams::default();
        assert_eq!(switches(p, |_| 2500.0, 200.0), 1);
        let wave = |t: f64| 1400.0 + 1300.0 * (std::f64::consts::TAU * t / 20.0).sin();
        assert_eq!(switches(p, wave, 90.0), 20);
        let narrow = WinchForceParams {
            max_lower: 2499.999,
            ..p
        };
        let n = switches(narrow, |_| 2500.0, 200.0);
        assert!(n > 1000, "{n}");
    }

    /// Composed with the speed controller: in s1 the torque it commands makes a drum at the
    /// nominal speed speed up towards the s1 set-point (positive torque beyond the tether's).
    #[test]
    fn composes_with_the_speed_controller() {
        let drum = WinchModel {
            radius: 0.1615,
            inertia: 7.84176,
            friction: 0.798,
            max_torque: 646.0,
            max_omega: 8.0 / 0.1615,
            max_alpha: 4.0 / 0.1615,
            speed_gain: 20.0,
        };
        let speed = WinchSpeedController::new(WinchSpeedParams::default(), drum).unwrap();
        let mut c = WinchForceController::new(WinchForceParams::default(), speed).unwrap();
        let input = WinchForceInput {
            tension: 3000.0,
            omega: 1.0 / drum.radius,
        };
        let o = c.update(0.02, &input);
        assert_eq!(o.state, TensionState::High);
        assert!((o.set_point - 3.0).abs() < 1e-12);
        // The drum accelerates: (r F − ν ω + M)/J > 0, at most a_max.
        let accel = drum.acceleration_with(o.torque, input.omega, input.tension);
        assert!(accel > 0.0 && accel <= drum.max_alpha + 1e-9, "{accel}");
    }

    #[test]
    fn thresholds_must_be_ordered() {
        let p = WinchForceParams::default();
        let field = |p: WinchForceParams| match TensionStateMachine::new(p, 8.0) {
            Err(Error::Config { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        assert_eq!(
            field(WinchForceParams {
                min_upper: 300.0,
                ..p
            }),
            "winch_force.min_upper"
        );
        assert_eq!(
            field(WinchForceParams {
                max_lower: 400.0,
                ..p
            }),
            "winch_force.max_lower"
        );
        assert_eq!(
            field(WinchForceParams {
                max_upper: f64::NAN,
                ..p
            }),
            "winch_force.max_upper"
        );
        assert_eq!(
            field(WinchForceParams { gain: 0.0, ..p }),
            "winch_force.gain"
        );
    }
}
