//! Controllers of the paper's section IV (docs/control.md). Each is a discrete-time
//! [`Controller`]: it owns its state, is called once per control sample with what it senses,
//! and its output is held (zero-order hold) until the next call. The plant never reads a
//! controller, and a controller never integrates the plant.

pub mod drone_velocity;
pub mod heading;
pub mod hover;
pub mod lqr;
pub mod path_follower;
pub mod path_planner;
pub mod path_segment;
pub mod winch_force;
pub mod winch_length;
pub mod winch_speed;

pub use drone_velocity::{
    DroneLimits, DroneVelocityController, DroneVelocityInput, DroneVelocityOutput,
    DroneVelocityParams,
};
pub use heading::{HeadingController, HeadingInput, HeadingParams};
pub use lqr::lqr;
pub use path_follower::{FollowerCommand, PathFollower, PathFollowerParams, SpeedProfile};
pub use path_planner::LaunchPath;
pub use path_segment::Segment;
pub use winch_force::{
    TensionState, TensionStateMachine, WinchForceController, WinchForceInput, WinchForceOutput,
    WinchForceParams,
};
pub use winch_length::{
    LengthSetPoint, WinchLengthController, WinchLengthInput, WinchLengthParams,
};
pub use winch_speed::{WinchSpeedController, WinchSpeedInput, WinchSpeedParams};

/// The shape every controller shares: discrete time, own state, zero-order hold.
pub trait Controller {
    /// What the controller reads at a sample: its references and the measurements.
    type Input;
    /// What it commands; the caller holds it constant over the sample.
    type Output;

    /// Advances the controller over one sample of length `dt` [s] from `input` (measured at
    /// the sample's start) and returns the command for that sample.
    fn update(&mut self, dt: f64, input: &Self::Input) -> Self::Output;
}
