//! Integration tests of kitevtol-core: one binary made of modules, one per area.

mod equilibrium;
mod integrators;
mod plant;
mod sim;
