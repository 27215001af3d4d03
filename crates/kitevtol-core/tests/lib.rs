//! Integration tests of kitevtol-core: one binary made of modules.

mod integrators;
