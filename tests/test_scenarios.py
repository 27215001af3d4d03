"""kitevtol.run and kitevtol.ScenarioResult: verdicts, metrics and overrides of the three
scenarios (docs/scenarios.md), determinism, save/load, TOML options, the progress callback,
and ConfigError naming the field before a run starts.

The runs are short: a landing at 0.5 m/s (110 s simulated, about 0.5 s wall) and mast launch,
and assisted launches cut by ``time_limit`` (the tow is slow, see docs/performance.md)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import kitevtol
import kitevtol.control
from kitevtol import scenario as sc


def _finite(r: kitevtol.ScenarioResult) -> None:
    """No NaN or infinity in any array, metric or used parameter of a result."""
    for f in dataclasses.fields(r):
        value = getattr(r, f.name)
        if isinstance(value, np.ndarray):
            assert np.all(np.isfinite(value)), f.name
    for group in (r.metrics, r.parameters):
        for name, value in group.items():
            assert value is None or math.isfinite(value), name
    if r.path is not None:
        for name in ("waypoints", "centers", "radii", "polyline", "origin"):
            assert np.all(np.isfinite(getattr(r.path, name))), name
    assert math.isfinite(r.t_end) and r.phases and r.message


@pytest.fixture(scope="module")
def landing() -> kitevtol.ScenarioResult:
    # At 0.5 m/s: at the default 1 m/s (W20 = 7 m/s) the kite climbs to the zenith and the
    # verdict turns on a tenth of a degree past 90° (docs/scenarios.md).
    return kitevtol.run("landing", reel_speed=-0.5)


@pytest.fixture(scope="module")
def assisted() -> kitevtol.ScenarioResult:
    # Lift-off (the link taut at 1.2 s) and the start of the tow, h_r = 100 m.
    return kitevtol.run("assisted_launch", seed=2, time_limit=2.0, release_altitude=100.0)


def test_slow_landing_reaches_the_minimal_tether_length_and_succeeds(landing) -> None:
    r = landing
    assert r.success and r.reason == "success"
    assert abs(r.metrics["final_tether_length"] - 10.0) < 1e-6
    assert abs(r.tether_length[-1] - 10.0) < 1e-6
    assert r.t[-1] == r.t_end == r.metrics["duration"]
    assert [n for n, _ in r.phases] == ["parked", "reel_in"]
    assert r.parameters["reel_speed"] == -0.5 and r.parameters["w20"] == 7.0 and r.parameters["path_angle"] is None
    # Parked at h_p = 100 m at the start (kite top B, within the parked equilibrium's 2 m).
    assert r.altitude[0] == pytest.approx(100.0, abs=2.0)
    # Reeled in: the set-point is negative from the reel-in's start on.
    assert np.all(r.reel_speed_set_point[r.t > r.phases[1][1] + 1.0] < 0.0)
    assert r.metrics["release_time"] is None and r.path is None
    assert r.wall_time > 0 and r.real_time_factor == pytest.approx(r.t_end / r.wall_time, rel=1e-6)
    _finite(r)


def test_series_shapes_and_names(landing) -> None:
    r = landing
    n = len(r.t)
    assert n > 100 and np.all(np.diff(r.t) > 0)
    for name in sc.VECTORS:
        assert getattr(r, name).shape == (n, 3), name
    assert r.positions.shape == (n, len(r.point_names), 3)
    assert {"kcu", "top", "nose", "left", "right", "drone"} <= set(r.point_names)
    np.testing.assert_array_equal(r.point("top"), r.kite_position)
    np.testing.assert_array_equal(r.point("drone"), r.drone_position)
    assert r.phase.dtype == np.int64 and set(r.phase) == {0, 1}
    assert r.phase_name[0] == "parked" and r.phase_name[-1] == "reel_in"
    with pytest.raises(kitevtol.ConfigError) as e:
        r.point("wing")
    assert e.value.field == "name"


def test_mast_launch_at_w20_4_is_a_completed_run_with_a_failure_verdict() -> None:
    r = kitevtol.run("mast-launch", w20=4.0)
    assert not r.success and r.reason == "kite_hit_ground"
    assert r.t_end < 30.0 and "ground" in r.message
    assert r.metrics["min_clearance"] <= 1e-9
    _finite(r)


def test_assisted_launch_plans_its_path_in_w(assisted) -> None:
    r = assisted
    assert r.reason == "time_limit" and not r.success and r.t_end == pytest.approx(2.0, abs=1e-9)
    assert [n for n, _ in r.phases] == ["lift_off", "tow"]
    p = r.path
    assert p is not None and p.waypoints.shape == (6, 3) and p.centers.shape == (3, 3) and p.radii.shape == (3,)
    # w1 is the drone's start; w5 (the release) lies h_r above it (eq. 25-30).
    np.testing.assert_allclose(p.waypoints[0], p.origin, atol=1e-12)
    np.testing.assert_allclose(r.drone_position[0], p.origin, atol=1e-9)
    assert p.waypoints[4, 2] - p.origin[2] == pytest.approx(100.0, abs=1e-9)
    # The same path as kitevtol.control.launch_path with the resolved parameters.
    plan = kitevtol.control.launch_path(r.parameters["initial_height"], r.parameters["path_angle"], 100.0)
    np.testing.assert_allclose(p.waypoints - p.origin, plan.waypoints - plan.waypoints[0], atol=1e-9)
    assert p.polyline.shape[1] == 3 and len(p.polyline) >= 100 and p.length == pytest.approx(plan.length, rel=1e-12)
    assert r.parameters["path_angle"] == pytest.approx(math.radians(72.0), abs=1e-12)
    assert r.parameters["reel_speed"] is None
    # The drone flies: thrust within [0, T_max], a velocity reference recorded.
    assert np.all(r.thrust_magnitude <= r.max_thrust * (1 + 1e-12)) and r.thrust_magnitude.max() > 10.0
    assert np.abs(r.drone_velocity_reference).max() > 0.1
    _finite(r)


@pytest.mark.parametrize(
    ("scenario", "overrides", "field"),
    [
        ("landing", {"path_angle": 1.2}, "path_angle"),
        ("landing", {"release_altitude": 100.0}, "release_altitude"),
        ("assisted-launch", {"reel_speed": -3.0}, "reel_speed"),
        ("mast-launch", {"parking_altitude": 100.0}, "parking_altitude"),
        ("mast-launch", {"drone_speed": 1.0}, "drone_speed"),
        ("landing", {"reel_speed": 1.0}, "reel_speed"),
        ("landing", {"w20": math.nan}, "w20"),
        ("landing", {"w20": "7"}, "w20"),
        ("landing", {"time_limit": -1.0}, "time_limit"),
        ("landing", {"wind_speed": 7.0}, "wind_speed"),
        ("landing", {"heading": {"kp": math.inf}}, "heading.kp"),
        ("landing", {"heading": {"gain": 1.0}}, "heading.gain"),
        ("landing", {"seed": -1}, "seed"),
        ("mast-launch", {"segments": 0}, "segments"),
        ("take-off", {}, "scenario"),
        ("landing", {"speed_profile": {"kind": "constant", "speed": 2.0}}, "speed_profile"),
        ("assisted-launch", {"speed_profile": {"kind": "constant", "speed": 2.0}, "drone_speed": 2.0}, "speed_profile"),
        ("assisted-launch", {"speed_profile": {"kind": "constant", "speed": -1.0}}, "speed_profile.speed"),
        ("assisted-launch", {"speed_profile": {"kind": "ramped_end", "speed": 2.0, "ramp_distance": 5.0, "final_speed": 3.0}}, "speed_profile.final_speed"),
        ("assisted-launch", {"speed_profile": {"kind": "wavy"}}, "speed_profile.kind"),
    ],
)
def test_bad_overrides_are_config_errors_naming_the_field_before_the_run(monkeypatch, scenario, overrides, field) -> None:
    def never(*_args, **_kwargs):
        raise AssertionError("the run started")

    monkeypatch.setattr(kitevtol._core, "run_scenario", never)
    with pytest.raises(kitevtol.ConfigError) as e:
        kitevtol.run(scenario, **overrides)
    assert e.value.field == field, e.value
    assert isinstance(e.value, ValueError)


def test_overrides_reach_the_run() -> None:
    r = kitevtol.run("landing", w20=8.0, reel_speed=-2.0, time_limit=20.0, parking_altitude=80.0, output_rate=5.0)
    assert r.parameters["w20"] == 8.0 and r.parameters["reel_speed"] == -2.0 and r.parameters["parking_altitude"] == 80.0
    assert r.metadata["options"]["output_rate"] == 5.0 and r.metadata["options"]["w20"] == 8.0
    # Output at 5 Hz; reel-in from 5 s at about 2 m/s (the force controller may slow it).
    assert np.diff(r.t[:-1]) == pytest.approx(0.2, abs=1e-9)
    assert r.tether_length[0] - r.tether_length[-1] > 15.0
    assert sc.parameters("assisted-launch", path_angle=1.2)["path_angle"] == 1.2


def test_the_users_speed_profile_flies_the_tow() -> None:
    # 2 m/s along the 138.6 m from w1 to w5 (docs/scenarios.md, "The release time"): released
    # after about 69 s plus the lift-off, against 142 s at the default 1 m/s.
    r = kitevtol.run("assisted-launch", speed_profile={"kind": "constant", "speed": 2.0}, time_limit=100.0)
    assert r.metrics["release_time"] == pytest.approx(138.6 / 2.0 + 1.2, abs=4.0)
    # Along the path the velocity reference is the profile's 2 m/s (the return flies at 3).
    towing = r.t < r.metrics["release_time"]
    assert np.linalg.norm(r.drone_velocity_reference[towing], axis=1).max() == pytest.approx(2.0, abs=0.05)


def test_same_seed_same_bits_other_seed_other_bits() -> None:
    a, b = (kitevtol.run("mast-launch", seed=5, time_limit=15.0) for _ in range(2))
    c = kitevtol.run("mast-launch", seed=6, time_limit=15.0)
    assert a.metrics == b.metrics and a.phases == b.phases and a.message == b.message
    for name in (*sc.SCALARS, *sc.VECTORS, "positions"):
        assert getattr(a, name).tobytes() == getattr(b, name).tobytes(), name
    assert a.kite_position.tobytes() != c.kite_position.tobytes()
    assert a.metadata["seed"] == 5 and c.metadata["seed"] == 6


def _same(a: kitevtol.ScenarioResult, b: kitevtol.ScenarioResult) -> None:
    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray):
            assert x.dtype == y.dtype and x.tobytes() == y.tobytes(), f.name
        elif f.name == "path":
            assert (x is None) == (y is None)
            if x is not None:
                for g in ("waypoints", "centers", "radii", "polyline", "origin"):
                    assert getattr(x, g).tobytes() == getattr(y, g).tobytes(), g
                assert x.length == y.length
        elif f.name == "metadata":
            assert x.keys() == y.keys() and x["config"] == y["config"] and x["options"] == y["options"]
        else:
            assert x == y, f.name


@pytest.mark.parametrize("which", ["landing", "assisted"])
def test_save_load_round_trip_is_exact(which, request, tmp_path) -> None:
    r = request.getfixturevalue(which)
    path = r.save(tmp_path / "run")
    assert path.name == "run.npz"
    _same(r, kitevtol.ScenarioResult.load(path))


def test_to_pandas_and_write(landing, tmp_path) -> None:
    df = landing.to_pandas()
    assert len(df) == len(landing.t) and df.index.name == "t"
    assert {"tether_force", "kite_position.z", "drone_velocity_reference.x", "top.z", "phase_name"} <= set(df.columns)
    np.testing.assert_array_equal(df["kite_position.z"].to_numpy(), landing.altitude)
    assert list(df["phase_name"].cat.categories) == ["parked", "reel_in"]
    written = landing.write(tmp_path, figures=False)
    assert [p.name for p in written] == ["series.csv", "metadata.json", "result.npz"]
    header = (tmp_path / "series.csv").read_text().splitlines()[0].split(",")
    rows = np.loadtxt(tmp_path / "series.csv", delimiter=",", skiprows=1)
    assert header[0] == "t" and rows.shape == (len(landing.t), len(header))
    np.testing.assert_array_equal(rows[:, header.index("tether_length")], landing.tether_length)


def test_options_from_toml_with_a_scenario_table(tmp_path) -> None:
    path = tmp_path / "run.toml"
    path.write_text(
        "[wind]\nseed = 11\n\n[scenario]\ntime_limit = 12.0\nw20 = 7.5\n\n[scenario.heading]\nkp = 1.2\n\n"
        "[scenario.landing]\nreel_speed = -1.5\n\n[scenario.mast_launch]\nreel_speed = 0.5\n"
    )
    cfg, options = sc.load_toml(path, "landing")
    assert cfg.wind.seed == 11 and options == {"time_limit": 12.0, "w20": 7.5, "heading": {"kp": 1.2}, "reel_speed": -1.5}
    r = kitevtol.run("landing", path, time_limit=10.0)
    assert r.parameters["reel_speed"] == -1.5 and r.parameters["w20"] == 7.5 and r.parameters["time_limit"] == 10.0
    assert r.metadata["options"]["heading"]["kp"] == 1.2 and r.metadata["seed"] == 11
    assert sc.load_toml(path, "mast-launch")[1]["reel_speed"] == 0.5
    # The same validation as the keywords: a value out of range names its field.
    path.write_text("[scenario]\nreel_speed = 2.0\n")
    with pytest.raises(kitevtol.ConfigError) as e:
        kitevtol.run("landing", path)
    assert e.value.field == "reel_speed"
    path.write_text("[scenario\n")
    with pytest.raises(kitevtol.ConfigError) as e:
        kitevtol.run("landing", options=path)
    assert e.value.field == "toml"
    # The scenario's name is no option: the message says where it goes.
    path.write_text('scenario = "landing"\n')
    with pytest.raises(kitevtol.ConfigError, match="chosen by name") as e:
        kitevtol.run("landing", path)
    assert e.value.field == "scenario"


def test_progress_reports_simulated_time_and_can_stop_the_run() -> None:
    seen: list[tuple[float, float]] = []
    kitevtol.run("landing", progress=lambda t, limit: seen.append((t, limit)))
    assert seen and all(limit == 300.0 for _, limit in seen)
    times = [t for t, _ in seen]
    assert times == sorted(times) and 0.0 < times[-1] <= 75.0

    class Stop(Exception):
        pass

    def stop(t: float, _limit: float) -> None:
        raise Stop(t)

    with pytest.raises(Stop):
        kitevtol.run("landing", progress=stop)


def test_a_control_period_longer_than_the_time_limit_stops_at_the_time_limit() -> None:
    r = kitevtol.run("landing", time_limit=0.5, control_rate=0.01, output_rate=0.01)
    assert r.t_end <= 0.5 + 1e-9


@pytest.mark.parametrize(
    ("scenario", "options"),
    [
        ("assisted-launch", {"segments": 1}),
        ("assisted-launch", {"segments": 2}),
        ("assisted-launch", {"segments": 20}),
        ("assisted-launch", {"mast_tether_length": 1.0}),
        ("mast-launch", {"segments": 1}),
        ("mast-launch", {"segments": 2}),
    ],
)
def test_every_valid_start_is_found(scenario, options) -> None:
    # Starts whose tether hangs slack or at near-zero tension from the KCU: one or two
    # segments (no chain in tension everywhere: the slack first guess from the ground up),
    # many short segments, a 1 m mast tether (the rope's C¹ toe, docs/model.md).
    r = kitevtol.run(scenario, time_limit=0.05, **options)
    assert r.t_end == pytest.approx(0.05) and r.reason == "time_limit"
    assert all(v is None or math.isfinite(v) for v in r.metrics.values())


def test_a_run_that_cannot_start_is_a_failure_verdict_that_still_writes(tmp_path) -> None:
    # No parking equilibrium in calm air: the landing cannot start.
    r = kitevtol.run("landing", w20=0.0)
    assert not r.success and r.reason != "success" and r.t_end == 0.0 and r.message
    assert all(v is None or math.isfinite(v) for v in r.metrics.values())
    names = [p.name for p in r.write(tmp_path)]
    assert "trajectory.png" in names and "overview.png" in names
