//! The coupled plant of the paper's section III: four-point kite with KCU and bridle
//! (reference/kps4.md §1-2), particle tether with reel-out by rest length (eq. 21), winch
//! (eq. 22-23), drone point mass (eq. 11-15), kite-drone link (eq. 16-19), ground and mast.
//! [`Plant`] implements [`crate::integrate::OdeSystem`]; [`equilibrium`] finds the parked
//! initial state.

pub mod attitude;
pub mod drone;
pub mod element_jacobian;
pub mod equilibrium;
pub mod ground;
pub mod hanging;
pub mod jacobian;
pub mod kite;
pub mod link;
pub mod params;
pub mod state;
pub mod system;
pub mod tether;
pub mod winch;

pub use attitude::PlantOutputs;
pub use equilibrium::{ParkedState, hanging_state, parked_state};
pub use ground::Mast;
pub use hanging::lift_off_length;
pub use kite::KiteControls;
pub use params::{GroundOptions, LinkOptions, PlantOptions, PlantParams};
pub use state::StateLayout;
pub use system::{Diagnostics, Plant, PlantInputs};
pub use winch::WinchInput;
