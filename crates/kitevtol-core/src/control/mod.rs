//! Controllers of the paper's section IV (SPEC §6). Each is a small discrete-time controller
//! with its own state, called at the control rate; its output is held (zero-order hold)
//! until the next call.

pub mod heading;

pub use heading::{HeadingController, HeadingParams};
pub mod hover;
