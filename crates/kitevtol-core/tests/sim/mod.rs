//! The simulator: parked kite under heading control, reel-out, steering (c1), determinism.

mod cases;
