"""The wind API: shear (eq. 24), release altitude (paper IV.A.1), WindField queries and errors."""

from __future__ import annotations

import numpy as np
import pytest

import kitevtol
from kitevtol.wind import FOOT, WindField, min_w20, release_altitude, shear_speed, turbulence_series


def test_shear_table_of_the_reference() -> None:
    # MIL-F-8785C profile table (docs/wind.md), factors printed to 3 decimals: tolerance 1e-3.
    h = np.array([3, 10, 20, 10 / FOOT, 50, 100, 200, 100 / FOOT, 500, 1000]) * FOOT
    table = [0.612, 0.858, 1.000, 1.101, 1.187, 1.329, 1.471, 1.572, 1.658, 1.800]
    np.testing.assert_allclose(shear_speed(h, 1.0), table, atol=1e-3)
    np.testing.assert_allclose(shear_speed(h.reshape(2, 5), 7.0), 7.0 * np.reshape(table, (2, 5)), atol=7e-3)


def test_near_ground_choices_and_uniform_mode() -> None:
    cfg = kitevtol.SystemConfig.default()
    h = np.array([-1.0, 0.0, 0.5 * 3 * FOOT, 3 * FOOT, 2000.0])
    hold = shear_speed(h, 5.0, cfg)
    assert np.all(hold[:4] == hold[3]) and hold[4] == pytest.approx(5.0 * 1.800, abs=5e-3)
    taper = shear_speed(h, 5.0, cfg.replace(wind={"near_ground": "taper"}))
    np.testing.assert_allclose(taper[:4], [0.0, 0.0, 0.5 * hold[3], hold[3]], atol=1e-12)
    np.testing.assert_array_equal(shear_speed(h, 5.0, cfg.replace(wind={"profile": "uniform"})), 5.0)


def test_release_altitude_and_min_w20_reproduce_the_paper() -> None:
    # docs/validation.md: W20 = 5 → 115 m with v_req = 8.0, 126 m (the paper's number) with 8.1; ±1 m.
    assert release_altitude(5.0) == pytest.approx(114.8, abs=1.0)
    assert release_altitude(5.0, v_required=8.1) == pytest.approx(126.0, abs=1.0)
    # W20,min = 4.76 m/s for h_r,max = 170 m (paper); ±0.005 (two decimals printed).
    assert min_w20(170.0) == pytest.approx(4.76, abs=0.005)
    w = np.linspace(4.0, 12.0, 9)
    np.testing.assert_allclose(min_w20(release_altitude(w)), w, rtol=1e-12)
    with pytest.raises(kitevtol.ConfigError) as err:
        release_altitude([5.0, 0.0])
    assert err.value.field == "w20"


def test_series_reproducible_and_degenerate_inputs() -> None:
    a = turbulence_series(7.0, 30.0, 20.0, 0.01, 5.0, seed=3)
    b = turbulence_series(7.0, 30.0, 20.0, 0.01, 5.0, seed=3)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)
    assert a[0].size == 501 and a[0][-1] == pytest.approx(5.0)
    # h = 0 and V = 0: finite (frozen gust), no NaN.
    t, u, v, w = turbulence_series(7.0, 0.0, 0.0, 0.1, 2.0)
    assert np.all(np.isfinite(np.concatenate([u, v, w]))) and np.ptp(u) == 0.0
    with pytest.raises(kitevtol.ConfigError) as err:
        turbulence_series(7.0, 30.0, 20.0, 0.0, 5.0)
    assert err.value.field == "dt"


def test_windfield_queries_are_consistent_and_vectorised() -> None:
    cfg = kitevtol.SystemConfig.default().replace(wind={"w20": 6.0, "seed": 17})
    field = WindField(cfg, duration=60.0)
    rng = np.random.default_rng(0)
    points = np.column_stack([rng.uniform(-50, 300, 200), rng.uniform(-20, 20, 200), rng.uniform(0, 200, 200)])
    times = rng.uniform(0, 60, 200)
    many = field.velocity(points, times)
    one_by_one = np.array([field.velocity(p, t) for p, t in zip(points, times, strict=True)])
    np.testing.assert_array_equal(many, one_by_one)
    # Same place and time, another field object with the same seed: the same gust.
    np.testing.assert_array_equal(WindField(cfg, duration=60.0).velocity(points, times), many)
    # Frozen-field advection at a level height with the level's V: u(x, t) = u(x + Vτ, t + τ).
    h, v = field.level_heights()[10], field.level_speeds()[10]
    assert v == pytest.approx(float(shear_speed(h, 6.0, cfg)), rel=1e-12)
    a = field.velocity([0.0, 0.0, h], 10.0)
    b = field.velocity([v * 4.0, 0.0, h], 14.0)
    np.testing.assert_allclose(a, b, atol=1e-12)
    assert field.covers([0, 0, 10], 30.0) and not field.covers([0, 0, 10], 61.0)
    # Turbulence off: exactly the shear.
    calm = WindField(cfg.replace(wind={"turbulence": False}), duration=10.0)
    np.testing.assert_array_equal(calm.velocity(points, 1.0)[:, 0], shear_speed(points[:, 2], 6.0, cfg))
    with pytest.raises(kitevtol.ConfigError) as err:
        field.velocity(np.zeros((4, 2)), 0.0)
    assert err.value.field == "points"
    with pytest.raises(kitevtol.ConfigError) as err:
        field.velocity(np.zeros((4, 3)), np.zeros(3))
    assert err.value.field == "t"
    with pytest.raises(kitevtol.ConfigError) as err:
        WindField(cfg.replace(wind={"levels": 1}), duration=10.0)
    assert err.value.field == "wind.levels"


def test_wind_figures_hold_the_model_data() -> None:
    from kitevtol import plot

    fig = plot.shear_profiles()
    lines = fig.axes[0].get_lines()[:4]
    for line, w20 in zip(lines, (3.0, 5.0, 7.0, 9.0), strict=True):
        x, h = line.get_data()
        # The curves are eq. 24: W20 at 20 ft (interpolated on the 0.5 m grid, ±1 %).
        assert np.interp(20 * FOOT, h, x) == pytest.approx(w20, rel=1e-2)
    fig = plot.release_altitude_map()
    w, h = fig.axes[0].get_lines()[0].get_data()
    assert np.interp(4.76, w, h) == pytest.approx(171.2, abs=1.5)  # h_r,max = 180 sin 72°
    fig = plot.turbulence_spectra(duration=500.0)
    # Time series panel: three gust components over the first 60 s.
    assert len(fig.axes[0].get_lines()) == 3 and fig.axes[0].get_lines()[0].get_xdata()[-1] <= 60.0


@pytest.mark.parametrize(
    ("call", "field"),
    [
        (lambda: kitevtol.wind.shear_speed([10.0, float("nan")], 5.0), "h"),
        (lambda: kitevtol.wind.turbulence_series(5.0, 50.0, 10.0, 0.01, 10.0, -1), "seed"),
        (lambda: kitevtol.wind.WindField(None, 10.0).velocity([0.0, float("inf"), 50.0], 0.0), "points"),
        (lambda: kitevtol.wind.WindField(None, 10.0).velocity([0.0, 0.0, 50.0], float("nan")), "t"),
    ],
)
def test_non_finite_inputs_are_config_errors(call, field) -> None:
    # Never NaN out for NaN in: the boundary names the offending argument.
    with pytest.raises(kitevtol.ConfigError) as info:
        call()
    assert info.value.field == field
