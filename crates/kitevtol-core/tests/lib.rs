//! Integration tests of kitevtol-core (one binary, one module per area).

mod plant;
