//! Physics checks of the coupled plant (model/): free fall, catenary, energy, link momentum,
//! the parked equilibrium.

mod catenary;
mod energy;
mod free_fall;
mod integrated;
mod link;
mod mast;
mod parked;
mod reel;
mod steering;
mod support;
