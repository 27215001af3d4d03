"""kitevtol.simulate: parked kite vs the steady-state toolkit, reel-out tracking, steering
(c1), determinism, hostile inputs, CLI JSON."""

from __future__ import annotations

import dataclasses
import json
import math
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import example, given, settings
from hypothesis import strategies as st

import kitevtol
from kitevtol import analysis
from kitevtol.cli import cli
from kitevtol.sim import identify_c1
from helpers import must_reach, reached, steady


def test_parked_kite_settles_at_the_toolkit_elevation() -> None:
    r = kitevtol.simulate("parked", duration=30.0, config=steady(8.0))
    last = r.t >= r.t[-1] - 20.0
    beta, pitch = r.elevation[last].mean(), r.pitch[last].mean()
    # Constant wind, static start: the last 20 s vary by less than 0.05°.
    assert r.elevation[last].std() < math.radians(0.05)
    point = analysis.parking_elevations(float(r.wind_speed_at_kite[-1]), float(pitch))[-1]
    # The four-point kite (KCU, side plates, tether weight and drag) parks within 3° of the
    # point kite at its own settled pitch (measured 67.17° vs 65.76°, Θ_t = −12.5°).
    assert abs(beta - point) < math.radians(3.0)
    assert -0.25 < pitch < -0.15
    assert np.abs(r.heading).max() < math.radians(0.5)
    assert r.positions.shape == (len(r.t), 11, 3) and r.point_names[7] == "top"
    top = r.point("top")
    # The recorded elevation is that of the recorded top point B (exact geometry).
    np.testing.assert_allclose(np.arcsin(top[:, 2] / np.linalg.norm(top, axis=1)), r.elevation, atol=1e-12)


def test_reel_out_tracks_one_metre_per_second() -> None:
    r = kitevtol.simulate("reel-out", duration=15.0, config=steady(10.0), reel_speed=1.0)
    after = r.t >= 5.0
    # After the ≤ 1 s ramp the winch speed controller holds 1 m/s within 5e-3 m/s (its torque
    # is held over each 50 ms sample while the tether force changes: r_w² ΔF Δt / J_w, about
    # 1.7e-4 m/s per 10 N; the Rust test measured 2.9e-3 worst); length +10 m within 1 cm.
    assert np.abs(r.reel_speed[after] - 1.0).max() < 5e-3
    assert abs((r.tether_length[-1] - r.tether_length[after][0]) - 10.0) < 0.01


def test_steering_identifies_a_consistent_c1() -> None:
    values = []
    for u_s in (0.1, 0.2):
        r = kitevtol.simulate("steering", duration=3.6, config=steady(8.0), steering=u_s, steering_delay=2.0)
        assert r.heading[-1] * u_s > 0  # turns the way it is steered
        values.append(identify_c1(r, 2.5, 3.5))
    # Linear in u_s to 5 % (Rust test: 0.147-0.155 rad/m over 8-10 m/s, ±0.05-0.2).
    assert abs(values[0] - values[1]) < 0.05 * values[0]
    assert 0.1 < values[0] < 0.2


def test_same_seed_same_bits_other_seed_differs() -> None:
    a = kitevtol.simulate("parked", duration=4.0, seed=7)
    b = kitevtol.simulate("parked", duration=4.0, seed=7)
    c = kitevtol.simulate("parked", duration=4.0, seed=8)
    for name in ("positions", "elevation", "heading", "winch_force", "wind_speed_at_kite"):
        assert np.array_equal(getattr(a, name), getattr(b, name))
    assert not np.array_equal(a.positions, c.positions)
    assert a.metadata["seed"] == 7
    # In turbulence every stage matrix of the plant factors by 3×3 blocks: the pivoting
    # dense LU is only the fallback for a matrix the block LU refuses.
    assert a.metadata["factorizations"] > 0 and a.metadata["dense_factorizations"] == 0


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"duration": -1.0}, "duration"),
        ({"w20": float("nan")}, "wind.w20"),
        ({"segments": 0}, "segments"),
        ({"tether_length": float("inf")}, "tether_length"),
        ({"steering": 2.0}, "steering"),
        ({"heading": {"c1": -1.0}}, "heading.c1"),
        ({"seed": -3}, "seed"),
    ],
)
def test_hostile_inputs_name_the_field(kwargs: dict, field: str) -> None:
    with pytest.raises(kitevtol.ConfigError) as e:
        kitevtol.simulate("parked", **kwargs)
    assert e.value.field == field


def test_unknown_case() -> None:
    with pytest.raises(kitevtol.ConfigError) as e:
        kitevtol.simulate("loop")
    assert e.value.field == "case"


def test_cli_json_keys_present_and_finite() -> None:
    out = CliRunner().invoke(cli, ["simulate", "reel-out", "--duration", "3", "--w20", "9", "--seed", "1", "--json"])
    assert out.exit_code == 0, out.output
    data = json.loads(out.output)
    for key in ("elevation", "pitch", "heading", "wind_speed_at_kite", "winch_force", "wall_time", "real_time_factor"):
        assert math.isfinite(data[key]), key
    # 3 s of reel-out minus the ramp (1 m/s reached after 0.25 s at 4 m/s²).
    assert 2.8 < data["tether_length"] - 100.0 < 3.0
    assert 0.9 < data["elevation"] < 1.45 and data["winch_force"] > 0
    # --warmup: 1 s flown with the winch held first; the record is still 3 s of reel-out.
    out = CliRunner().invoke(cli, ["simulate", "reel-out", "--duration", "3", "--warmup", "1", "--w20", "9", "--seed", "1", "--json"])
    assert out.exit_code == 0, out.output
    warm = json.loads(out.output)
    assert warm["warmup"] == 1.0 and warm["duration"] == pytest.approx(3.0, abs=1e-9)
    assert 2.8 < warm["tether_length"] - 100.0 < 3.0


def test_simulation_figure_draws_the_recorded_path() -> None:
    from kitevtol import plot

    r = kitevtol.simulate("reel_out", duration=2.0, config=steady(10.0))
    fig = plot.simulation(r)
    path = fig.axes[-1].lines[0]
    # The x-z panel's first line is B's path, exactly the recorded positions.
    np.testing.assert_array_equal(path.get_ydata(), r.point("top")[:, 2])


@pytest.mark.slow
@pytest.mark.parametrize("factor", [0.5, 4.0])
def test_heading_control_tolerates_a_wrong_c1(factor: float) -> None:
    # Paper, after eq. 60: c1 is a multiplicative uncertainty. Parked in the default turbulence for 30 s
    # with the controller's c1 off by ×0.5 / ×4 (loop gain ×2 / ×¼): measured |Ψ_t| ≤ 1.2° /
    # 3.0° over 60 s in the runs of docs/control.md (correct c1: 1.4°); here 30 s; the bound 5° is far below the open loop's > 90°.
    r = kitevtol.simulate("parked", duration=30.0, heading={"c1": 0.15 * factor})
    assert np.abs(r.heading).max() < math.radians(5.0)


@pytest.mark.slow
@must_reach("run")
@settings(max_examples=15, deadline=None)
@given(
    # Half of each draw from the range that flies, half from a wider, partly hostile one.
    case=st.sampled_from(["parked", "reel_out", "steering"]),
    w20=st.one_of(st.floats(6.0, 20.0), st.floats(-5.0, 30.0)),
    tether_length=st.one_of(st.floats(50.0, 300.0), st.floats(-10.0, 400.0)),
    reel_speed=st.one_of(st.floats(-3.0, 3.0), st.floats(-12.0, 12.0)),
    steering=st.one_of(st.floats(-0.3, 0.3), st.floats(-1.5, 1.5)),
    seed=st.integers(0, 2**32),
)
@example(case="steering", w20=9.0, tether_length=120.0, reel_speed=0.0, steering=0.2, seed=3)
def test_any_input_gives_an_error_or_finite_arrays(case: str, w20: float, tether_length: float, reel_speed: float, steering: float, seed: int) -> None:
    # Never a panic or NaN output: a named error, or every recorded array finite.
    try:
        r = kitevtol.simulate(
            case, duration=1.0, w20=w20, seed=seed, tether_length=tether_length, reel_speed=reel_speed, steering=steering, steering_delay=0.5
        )
    except kitevtol.ConfigError as e:
        assert e.field in {"wind.w20", "tether_length", "reel_speed", "steering", "min_tether_length", "steering_delay"}, e.field
        return
    except (kitevtol.NoSolutionError, kitevtol.SimulationError) as e:
        return
    reached("run")
    for name in ("positions", "elevation", "pitch", "heading", "winch_force", "tether_length", "wind_speed_at_kite"):
        assert np.isfinite(getattr(r, name)).all(), name


def test_hover_drone_carries_the_kite_in_calm_air() -> None:
    r = kitevtol.simulate("hover", duration=20.0, config=steady(0.0), tether_length=100.0, hover_height=30.0)
    drone = r.point("drone")
    # The start is the static hanging state and the hold's feed-forward its thrust: the
    # drone stays within 1e-6 m of its start (measured 6.6e-10 m over 30 s in the Rust test).
    assert np.linalg.norm(drone - drone[0], axis=1).max() < 1e-6
    cfg = r.metadata["config"]
    kite_weight = (cfg.kite.mass + cfg.kite.kcu_mass) * cfg.environment.gravity
    # The link carries the kite and KCU (143.3 N) plus a little of the hanging tether.
    assert kite_weight < r.link_force[-1] < 1.05 * kite_weight


def test_hover_start_in_wind_hangs_the_tether_free_of_the_ground() -> None:
    # Without tether_length the hover case takes the lift-off length: the catenary from the
    # winch to the KCU (30 m high at 60° elevation, 17.32 m out) with its vertex at the winch,
    # a = 7.59 m, length a·sinh(17.32/a) = 36.81 m (closed form, checked with SciPy brentq).
    r = kitevtol.simulate("hover", duration=2.0, w20=4.0, turbulence=False, hover_height=30.0)
    assert r.tether_length[0] == pytest.approx(36.81, abs=0.01)
    tether = [i for i, name in enumerate(r.point_names) if name.startswith("tether")]
    assert (r.positions[0, tether, 2] > 0.0).all()
    # The kite starts hanging at rest on the taut link (no taut/slack crossing is logged).
    assert r.link_force[0] > 0.0 and r.metadata["events"] == []
    assert r.metadata["tether_length"] == pytest.approx(36.81, abs=0.01)
    # A low hover: the lift-off length (6.1 m) is below the default minimal length (10 m),
    # which only a reel-out checks.
    low = kitevtol.simulate("hover", duration=0.5, w20=0.0, turbulence=False, hover_height=5.0)
    assert low.tether_length[0] < 10.0


def test_warm_up_holds_the_winch_and_the_record_starts_after_it() -> None:
    # Reel-out after a 5 s warm-up in steady 10 m/s: the winch is held during the warm-up and
    # the kite stays in its parked equilibrium (length 100 m to 1e-6 m), then the run is the
    # run without warm-up (5 s at 1 m/s after the 0.25 s ramp at 4 m/s²: 4.870 m). With the
    # discrete winch speed controller the warm-up's held torques leave the integrator other
    # step histories than the cold start's, so the lengths agree to its tolerance (1.9e-5 m
    # measured): 1e-3 m. The Rust test checks a turbulent record against the tail of a longer
    # run bit for bit.
    # At 30 Hz a warm-up of 3.7 s (111 periods) must start the reel-out at the first
    # recorded sample too (the case's clock comes from the sample index, not t − warmup,
    # which rounds to −4e-16 there; a start one period late is 0.033 m short). There the
    # step histories differ from the cold run's, so the lengths agree to the integrator's
    # tolerance only (2.2e-4 m measured): 1e-3 m.
    for rate, warmup, tol in ((20.0, 5.0, 1e-3), (30.0, 3.7, 1e-3)):
        kw = dict(duration=5.0, w20=10.0, turbulence=False, reel_speed=1.0, control_rate=rate, output_rate=rate)
        r = kitevtol.simulate("reel_out", warmup=warmup, **kw)
        cold = kitevtol.simulate("reel_out", **kw)
        assert r.t[0] == 0.0 and r.t[-1] == pytest.approx(5.0, abs=1e-9)
        assert r.tether_length[0] == pytest.approx(100.0, abs=1e-6)
        assert r.tether_length[-1] == pytest.approx(cold.tether_length[-1], abs=tol)
        assert r.metadata["warmup"] == pytest.approx(warmup, abs=1e-12)
    for bad in (-1.0, 0.01):  # negative; not a whole number of 1/20 s periods
        with pytest.raises(kitevtol.ConfigError) as info:
            kitevtol.simulate("parked", warmup=bad)
        assert info.value.field == "warmup"


def test_reel_in_ends_at_the_minimal_tether_length_event() -> None:
    # The minimal-length event is located on the dense output (event_tol 1e-12 s): the run
    # stops with exactly the minimal length, between control samples, and logs the event.
    r = kitevtol.simulate("reel_out", reel_speed=-1.0, min_tether_length=90.0, duration=30.0, w20=10.0, turbulence=False)
    assert r.tether_length[-1] == pytest.approx(90.0, abs=1e-9)
    # 10 m at 1 m/s after the 0.25 s ramp at 4 m/s² (0.125 s lost) and the speed loop's lag.
    assert r.t[-1] == pytest.approx(10.125, abs=0.1)
    assert r.metadata["events"] == [("minimal tether length", r.t[-1])]
    with pytest.raises(kitevtol.ConfigError) as info:
        kitevtol.simulate("reel_out", min_tether_length=150.0)  # only a reel-out changes the length
    assert info.value.field == "min_tether_length"


def test_short_runs_of_other_cases_ignore_the_steering_delay() -> None:
    # steering_delay only applies to the steering case: a 1 s parked run is valid.
    r = kitevtol.simulate("parked", duration=1.0, turbulence=False)
    assert r.t[-1] == pytest.approx(1.0, abs=1e-12)
    with pytest.raises(kitevtol.ConfigError) as info:
        kitevtol.simulate("steering", duration=1.0)
    assert info.value.field == "steering_delay"
    with pytest.raises(kitevtol.ConfigError) as info:
        kitevtol.simulate("parked", duration="long")  # type: ignore[arg-type]
    assert info.value.field == "duration"


def test_sim_options_mirror_the_engine_options() -> None:
    # The dataclass lists exactly the engine's fields, with its defaults (nested parameter
    # sets as None: the engine's own defaults).
    engine = json.loads(kitevtol._core.default_sim_options_json())
    fields = {f.name: getattr(kitevtol.SimOptions(), f.name) for f in dataclasses.fields(kitevtol.SimOptions)}
    assert set(fields) == set(engine)
    for name, value in fields.items():
        assert value == (None if isinstance(engine[name], dict) else engine[name]), name
    # Bad options are refused when made, naming the field.
    with pytest.raises(kitevtol.ConfigError) as info:
        kitevtol.SimOptions(warmup=0.01)
    assert info.value.field == "warmup"
    with pytest.raises(kitevtol.ConfigError) as info:
        kitevtol.SimOptions(case="reel-out").replace(nonsense=1)
    assert info.value.field == "nonsense"
    # One options object, overridden by keywords: the same run as the keywords alone.
    opts = kitevtol.SimOptions(case="reel-out", duration=2.0, reel_speed=0.5)
    assert opts.case == "reel_out"
    a = kitevtol.simulate(config=steady(10.0), options=opts)
    b = kitevtol.simulate("reel_out", steady(10.0), duration=2.0, reel_speed=0.5)
    np.testing.assert_array_equal(a.tether_length, b.tether_length)
    assert a.metadata["options"]["reel_speed"] == 0.5


def test_result_to_pandas_and_save_load_round_trip(tmp_path) -> None:
    r = kitevtol.simulate("reel_out", duration=2.0, config=steady(10.0))
    df = r.to_pandas()
    assert df.index.name == "t" and len(df) == len(r.t)
    np.testing.assert_array_equal(df["elevation"].to_numpy(), r.elevation)
    np.testing.assert_array_equal(df["top.z"].to_numpy(), r.point("top")[:, 2])
    back = kitevtol.SimulationResult.load(r.save(tmp_path / "run"))
    for name in ("t", "positions", "elevation", "winch_force", "tether_length", "steering"):
        np.testing.assert_array_equal(getattr(back, name), getattr(r, name))
    assert back.point_names == r.point_names and back.case == "reel_out"
    assert back.metadata["config"] == r.metadata["config"] and back.outcome["status"] == "completed"


def test_reel_in_to_the_minimal_length_is_an_outcome_not_an_error() -> None:
    r = kitevtol.simulate("reel_out", reel_speed=-1.0, min_tether_length=95.0, duration=30.0, config=steady(10.0))
    assert r.outcome["status"] == "min_tether_length"
    assert r.outcome["t"] == pytest.approx(r.t[-1], abs=1e-12) and r.t[-1] < 10.0
    assert r.summary()["outcome"] == "min_tether_length"


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", "from kitevtol.cli import main; main()", *args], capture_output=True, text=True, timeout=600)


@pytest.mark.slow
def test_cli_simulate_writes_the_series_and_accepts_both_case_spellings(tmp_path) -> None:
    out = _cli("simulate", "reel_out", "--duration", "2", "--w20", "10", "--tether-length", "120", "--segments", "4", "--out", str(tmp_path), "--json")
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    # 2 s at 1 m/s from 120 m, less the ramp's 0.125 s (4 m/s²) and at most the speed
    # controller's lag 1/bandwidth = 0.1 s (measured 121.850 m).
    assert 121.875 - 0.1 - 0.005 < summary["tether_length"] < 121.875 + 0.005 and summary["outcome"] == "completed"
    header = (tmp_path / "series.csv").read_text().splitlines()[0].split(",")
    rows = np.loadtxt(tmp_path / "series.csv", delimiter=",", skiprows=1)
    assert header[:2] == ["t", "elevation"] and rows.shape == (41, len(header))
    meta = json.loads((tmp_path / "metadata.json").read_text())
    assert meta["metadata"]["segments"] == 4 and meta["case"] == "reel_out"
    assert (tmp_path / "simulation.png").stat().st_size > 10_000
    back = kitevtol.SimulationResult.load(tmp_path / "result.npz")
    np.testing.assert_allclose(back.tether_length, rows[:, header.index("tether_length")], rtol=0, atol=0)


def test_cli_reports_a_ground_contact_as_an_outcome_with_exit_status_0() -> None:
    # Open loop, the default u_s = 0 (the same in Python and on the command line) drifts
    # down: the kite touches the ground at 37.8 s; the summary says when and why.
    assert kitevtol.SimOptions().steering == 0.0
    out = _cli("simulate", "steering", "--duration", "45", "--json")
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    assert summary["outcome"] == "kite_touchdown" and summary["outcome_reason"]
    assert summary["outcome_time"] == pytest.approx(37.78, abs=0.5)
    assert summary["duration"] == pytest.approx(summary["outcome_time"], abs=0.05)


def test_cli_bad_input_is_one_line_and_exit_status_2() -> None:
    for args, text in [
        (("analyze", "--out", "/proc/nope"), "/proc/nope"),
        (("simulate", "loop"), "loop"),
        (("simulate", "parked", "--duration", "-1"), "duration"),
    ]:
        out = _cli(*args)
        assert out.returncode == 2, (args, out.stderr)
        assert text in out.stderr and "Traceback" not in out.stderr


def test_cli_config_prints_commented_toml_that_reads_back(tmp_path) -> None:
    out = _cli("config")
    assert out.returncode == 0
    assert "# Projected reference area S_k [m²]\n# allowed: in (0, 1000]\narea = 10.18" in out.stdout
    path = tmp_path / "printed.toml"
    path.write_text(out.stdout)
    assert kitevtol.SystemConfig.from_toml(path) == kitevtol.SystemConfig.default()


_LONG_RUN = """
import sys, time, kitevtol
print("start", flush=True)
t0 = time.perf_counter()
try:
    kitevtol.simulate("parked", duration=3600.0, segments=30, control_rate=100.0)
except KeyboardInterrupt:
    print(f"interrupted {time.perf_counter() - t0:.3f}", flush=True)
    sys.exit(0)
print("finished", flush=True)
sys.exit(1)
"""


@pytest.mark.slow
def test_ctrl_c_interrupts_a_long_run_promptly() -> None:
    # A 3600 s turbulent run with 30 segments and 100 Hz control takes 17 s on the AMD EPYC
    # VM of docs/performance.md (the default 6-segment, 20 Hz one can end in under 2 s);
    # SIGINT 2 s after the start (past the set-up of the wind field and the parked state,
    # about 0.3 s) must end it within 1 s as KeyboardInterrupt (the run polls signals every
    # 20 ms of wall time).
    proc = subprocess.Popen([sys.executable, "-c", _LONG_RUN], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert proc.stdout is not None and proc.stdout.readline().strip() == "start"
    time.sleep(2.0)
    sent = time.perf_counter()
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    elapsed = time.perf_counter() - sent
    assert proc.returncode == 0, (stdout, stderr)
    assert stdout.startswith("interrupted") and elapsed < 1.0, (stdout, elapsed)
