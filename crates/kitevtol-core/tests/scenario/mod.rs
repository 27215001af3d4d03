//! The launch and landing scenarios end to end: verdicts, phases and metrics against the
//! paper's section V.

mod assisted;
mod landing;
mod mast;

use kitevtol_core::SystemConfig;
use kitevtol_core::scenario::{Scenario, ScenarioOptions, ScenarioResult, run_scenario};

/// Runs `scenario` on the default system with `options`, printing the verdict, the phases,
/// the metrics and a trace every `every` output samples (seen with `--nocapture`).
fn run(scenario: Scenario, options: &ScenarioOptions, every: usize) -> ScenarioResult {
    let r = run_scenario(&SystemConfig::default(), scenario, options).unwrap();
    eprintln!(
        "{}: {:?}\nphases {:?}\n{:?}\nreal-time factor {:.0}",
        scenario.name(),
        r.verdict,
        r.phases,
        r.metrics,
        r.real_time_factor
    );
    let s = &r.series;
    for i in (0..s.len()).step_by(every) {
        eprintln!(
            "t {:6.1} ph {} kite x {:6.1} z {:6.1} drone x {:6.1} z {:6.1} l {:6.1} v {:5.2} \
             vset {:5.2} T {:5.0} link {:4.0} beta {:5.1} pitch {:5.1} psi {:5.1}",
            s.t[i],
            s.phase[i],
            s.kite_position[3 * i],
            s.kite_position[3 * i + 2],
            s.drone_position[3 * i],
            s.drone_position[3 * i + 2],
            s.tether_length[i],
            s.reel_speed[i],
            s.reel_speed_set_point[i],
            s.tether_force[i],
            s.link_force[i],
            s.elevation[i].to_degrees(),
            s.pitch[i].to_degrees(),
            s.heading[i].to_degrees(),
        );
    }
    r
}
