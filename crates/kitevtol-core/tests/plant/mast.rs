//! The kite on its mast (docs/model.md): the mast holds the kite while attached, its support force
//! says whether the lift exceeds the weight, and a released kite rises in enough wind.

use super::support::{plant, rk4};
use kitevtol_core::SystemConfig;
use kitevtol_core::model::{PlantOptions, mast_state};
use nalgebra::Vector3;

/// Support force z after 1 s on the mast, largest displacement of a kite point, rise of the
/// kite top, and the calm-air prediction weight + tether pull (from the final state).
fn mast_run(wind: f64, release: bool) -> (f64, f64, f64, f64) {
    let cfg = SystemConfig::default();
    // KCU on the mast at 62° elevation (the paper's β_0), 10 m from the winch, the 10.5 m
    // tether hanging slack between them: solved in calm air, then the wind blows. (A static
    // solve in 12 m/s uniform wind fails here: the drag, as large as the 0.2-0.9 N tension of
    // the slack tether, blows it far from the calm shape — see the README.)
    let calm = plant(&cfg, 6, PlantOptions::default(), 0.0);
    let b0 = 62f64.to_radians();
    let kcu = Vector3::new(b0.cos(), 0.0, b0.sin()) * 10.0;
    let (s, mast) = mast_state(&calm, 10.5, &kcu).unwrap();
    let mut p = plant(&cfg, 6, PlantOptions::default(), wind);
    p.mast = Some(mast);
    p.inputs.mast_attached = !release;
    let mut x = s.state.clone();
    rk4(&p, 0.0, &mut x, 1e-4, 10_000, |_, _| {});
    let lay = p.layout();
    let moved = (lay.kcu()..lay.drone())
        .map(|i| (lay.position(&x, i) - lay.position(&s.state, i)).norm())
        .fold(0.0, f64::max);
    // The support once the penalty anchors have taken up the load (after 1 s held).
    let support = p.outputs(1.0, &x).mast_force.z;
    let rise = p.outputs(1.0, &x).kite_position.z - p.outputs(0.0, &s.state).kite_position.z;
    // Weight of kite, KCU and its half segment, plus the top segment's downward pull.
    let mut tensions = [0.0; 6];
    p.segment_tensions(&x, &mut tensions);
    let u = (lay.position(&x, lay.kcu()) - lay.position(&x, lay.kcu() - 1)).normalize();
    let mut mass = vec![0.0; lay.points()];
    p.params.masses(p.tether_length(&x), &mut mass);
    let weight: f64 = mass[lay.kcu()..lay.drone()].iter().sum::<f64>() * 9.81;
    (support, moved, rise, weight + tensions[5] * u.z)
}

#[test]
fn mast_holds_and_releases() {
    let (calm_support, calm_moved, _, calm_want) = mast_run(0.0, false);
    let (windy_support, windy_moved, ..) = mast_run(12.0, false);
    let (_, _, rise, _) = mast_run(12.0, true);
    eprintln!(
        "mast: support {calm_support:.1} N calm, {windy_support:.1} N at 12 m/s; held within {calm_moved:.2e} / {windy_moved:.2e} m; released rise {rise:.2} m"
    );
    // In calm air the mast carries the weight of kite + KCU (143 N) and the pull of the taut
    // hanging tether; the residual motion of the penalty
    // supports after 1 s leaves < 0.5 N.
    assert!(
        (calm_support - calm_want).abs() < 0.5,
        "{calm_support} vs {calm_want}"
    );
    // At 12 m/s the lift exceeds the weight: the mast holds the kite down.
    assert!(windy_support < 0.0, "{windy_support}");
    // Held: the points stay within the mast's compliance (support/(m k_m) ≲ a few cm).
    assert!(
        calm_moved < 0.05 && windy_moved < 0.05,
        "{calm_moved} {windy_moved}"
    );
    // Released at 12 m/s, the kite climbs.
    assert!(rise > 0.5, "{rise}");
}
