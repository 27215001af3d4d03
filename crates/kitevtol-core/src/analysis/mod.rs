//! The paper's steady-state analysis (section II): equilibria, drone sizing, the launch decision.

pub mod sizing;
