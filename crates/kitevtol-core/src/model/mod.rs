//! The coupled plant of the paper's section III (docs/model.md): four-point kite with KCU and
//! bridle, particle tether with reel-out by rest length (eq. 21), winch (eq. 22-23), drone
//! point mass (eq. 11-15) and its sizing (eq. 9-10), kite-drone link (eq. 16-19), ground and
//! mast. [`Plant`] implements [`crate::integrate::OdeSystem`]; [`initial_state`] finds the
//! parked, mast and hanging initial states. The point kite of section II ([`point_kite`],
//! [`point_kite_equilibria`]) lives here too: the plant's initial state starts from it, and
//! the steady-state analysis uses it.

pub mod attitude;
pub mod drone;
pub mod drone_sizing;
pub mod element_jacobian;
pub mod ground;
pub mod hanging;
pub mod initial_state;
pub mod jacobian;
pub mod kite;
pub mod link;
pub mod params;
pub mod point_kite;
pub mod point_kite_equilibria;
pub mod state;
pub mod system;
pub mod tether;
pub mod winch;

pub use attitude::PlantOutputs;
pub use ground::Mast;
pub use hanging::lift_off_length;
pub use initial_state::{ParkedState, hanging_state, mast_state, parked_state};
pub use kite::KiteControls;
pub use params::{GroundOptions, LinkOptions, PlantOptions, PlantParams};
pub use state::StateLayout;
pub use system::{Diagnostics, Plant, PlantInputs};
pub use winch::WinchInput;
