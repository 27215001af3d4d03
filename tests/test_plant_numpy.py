"""The independent NumPy right-hand side (tests/numpy_plant.py), written from the model
equations, checked against the Rust engine on random states to 1e-10."""

from __future__ import annotations

import numpy as np
import pytest
from numpy_plant import NumpyPlant

import kitevtol
from kitevtol.model import Plant


@pytest.mark.parametrize("segments", [6, 13])
def test_numpy_rhs_agrees_with_rust(segments: int) -> None:
    cfg = kitevtol.SystemConfig.default()
    wind = np.array([9.0, 1.0, -0.5])
    plant = Plant(cfg, segments=segments, wind=wind)
    ref = NumpyPlant(cfg, segments, wind, plant.derived())
    x0 = plant.parked_state(100.0).state
    P = segments + 5
    rng = np.random.default_rng(20181102)
    worst = 0.0
    for trial in range(40):
        x = x0.copy()
        x[: 3 * P] += rng.normal(0.0, 0.3, 3 * P)
        x[3 * P : 6 * P] = rng.normal(0.0, 3.0, 3 * P)
        x[6 * P] *= rng.uniform(0.95, 1.05)
        x[6 * P + 1] = rng.normal(0.0, 5.0)
        top = x[3 * (P - 4) : 3 * (P - 3)]
        # The drone 4-6 m beyond the kite top: the 5 m link slack, on its ramp, or taut.
        x[3 * (P - 1) : 3 * P] = top + top / np.linalg.norm(top) * rng.uniform(4.0, 6.0)
        if trial % 5 == 0:
            x[2] = -0.05  # a tether particle in the ground
        inp = dict(
            steering=float(rng.uniform(-1.0, 1.0)),
            depower=float(rng.uniform(0.0, 0.2)),
            thrust=list(rng.normal(0.0, 300.0, 3)),
            disturbance=list(rng.normal(0.0, 5.0, 3)),
            link_attached=bool(trial % 2),
            winch_speed=float(rng.uniform(-10.0, 10.0)),
            winch_torque=None if trial % 3 else float(rng.uniform(-800.0, 800.0)),
        )
        plant.set_inputs(**{k: v for k, v in inp.items() if v is not None})
        got, want = plant.rhs(0.0, x), ref.rhs(x, inp)
        scale = np.abs(want).max()
        err = np.abs(got - want).max() / scale
        worst = max(worst, err)
        # Same equations, different code and operation order: rounding only (accelerations
        # reach 1e5 m/s² in the stiff tether, so the bound is relative to the largest one).
        assert err < 1e-10, (trial, err, int(np.argmax(np.abs(got - want))))
    print(f"worst relative difference over 40 random states: {worst:.2e}")


def test_parked_state_is_static_and_layout_is_named() -> None:
    plant = Plant(kitevtol.SystemConfig.default(), segments=6, wind=(10.0, 0.0, 0.0))
    s = plant.parked_state(100.0)
    assert s.residual < 1e-6
    assert plant.dim == 68 and plant.names[plant.index("omega_w")] == "omega_w"
    dx = plant.rhs(0.0, s.state)
    # Every acceleration vanishes to the solver's tolerance (1e-6 N on ≥ 0.15 kg particles),
    # except the drone's, which rests on the ground pushed by the wind (friction smoothing).
    acc = dx[3 * 11 : 6 * 11].reshape(11, 3)
    assert np.abs(acc[:10]).max() < 1e-5
    out = plant.outputs(0.0, s.state)
    assert 1.2 < out["elevation"] < 1.3 and -0.2 < out["pitch"] < -0.1


def test_bad_inputs_raise_config_errors() -> None:
    cfg = kitevtol.SystemConfig.default()
    with pytest.raises(kitevtol.ConfigError) as e:
        Plant(cfg, segments=0)
    assert e.value.field == "segments"
    plant = Plant(cfg, segments=6, wind=(10.0, 0.0, 0.0))
    with pytest.raises(kitevtol.ConfigError) as e:
        plant.rhs(0.0, np.zeros(5))
    assert e.value.field == "x"
    with pytest.raises(kitevtol.ConfigError):
        plant.set_inputs(thrust=[1.0, 2.0])
    # u_s beyond full steering is an error, not a silent clamp.
    with pytest.raises(kitevtol.ConfigError) as e:
        plant.set_inputs(steering=1.2)
    assert e.value.field == "steering"
    # A degenerate state (all points at the origin) has no spring directions: an error, not NaN.
    with pytest.raises(kitevtol.ConfigError) as e:
        plant.rhs(0.0, np.zeros(plant.dim))
    assert e.value.field == "x"
    with pytest.raises(kitevtol.ConfigError) as e:
        Plant(cfg, segments=-1)
    assert e.value.field == "segments"
    with pytest.raises(kitevtol.NoSolutionError):
        Plant(cfg, segments=6).parked_state(100.0)
