//! One whole run of the real plant, for deterministic instruction counts under callgrind
//! (the shared VM's wall times vary up to 2×):
//!
//! `valgrind --tool=callgrind target/release/examples/whole_run_once VARIANT CASE WIND T HZ SEG`
//! with VARIANT = plain | reduced | shipped, CASE = parked | reel, WIND = turb | steady,
//! T the simulated seconds (0 = set-up only), HZ the control rate and SEG the tether
//! segments; defaults `shipped parked turb 100 20 6`. Prints the integrator counters.

use kitevtol_benches::{Case, Variant, setup, whole_run};
use kitevtol_core::integrate::IntegratorOptions;

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, default: &str| a.get(i).cloned().unwrap_or_else(|| default.into());
    let variant = match arg(0, "shipped").as_str() {
        "plain" => Variant::Plain,
        "reduced" => Variant::Reduced,
        _ => Variant::Shipped,
    };
    let case = if arg(1, "parked") == "parked" {
        Case::Parked
    } else {
        Case::ReelOut
    };
    let turbulence = arg(2, "turb") == "turb";
    let t_end: f64 = arg(3, "100").parse().unwrap_or(100.0);
    let hz: f64 = arg(4, "20").parse().unwrap_or(20.0);
    let segments: usize = arg(5, "6").parse().unwrap_or(6);
    let mut s = setup(segments, turbulence, 100.0);
    if t_end > 0.0 {
        let r = whole_run(
            &mut s,
            case,
            variant,
            &IntegratorOptions::default(),
            hz,
            t_end,
        );
        println!("{:?}", r.stats);
    }
}
