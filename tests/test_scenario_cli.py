"""``kitevtol run`` and the plots of a scenario run (kitevtol.plot.scenario), with the GIF
animation; short runs only (the default landing, a mast launch at W20 = 4 m/s)."""

from __future__ import annotations

import json
import subprocess
import sys

import matplotlib.pyplot as plt
import numpy as np
import pytest
from click.testing import CliRunner
from PIL import Image

import kitevtol
from kitevtol.cli import cli
from kitevtol.plot import scenario as plots

_KEYS = {"scenario", "success", "reason", "metrics", "phases", "wall_time", "real_time_factor"}


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", "from kitevtol.cli import main; main()", *args], capture_output=True, text=True, timeout=600)


def test_run_json_has_exactly_the_documented_keys_and_writes_the_series_and_plots(tmp_path) -> None:
    out = CliRunner().invoke(cli, ["run", "landing", "--seed", "0", "--set", "reel_speed=-0.5", "--set", "heading.kp=1.4", "--out", str(tmp_path), "--json"])
    assert out.exit_code == 0, out.output
    data = json.loads(out.stdout)
    assert set(data) == _KEYS
    assert data["scenario"] == "landing" and data["success"] is True and data["reason"] == "success"
    assert set(data["metrics"]) == set(kitevtol.run("landing", time_limit=0.1).metrics)
    assert abs(data["metrics"]["final_tether_length"] - 10.0) < 1e-6 and data["metrics"]["release_time"] is None
    assert [p["name"] for p in data["phases"]] == ["parked", "reel_in"]
    for name in ("series.csv", "metadata.json", "result.npz", *(f"{f}.png" for f in plots.FIGURES), "overview.png"):
        assert (tmp_path / name).stat().st_size > 1000, name
    meta = json.loads((tmp_path / "metadata.json").read_text())
    assert meta["parameters"]["reel_speed"] == -0.5 and meta["metadata"]["options"]["heading"]["kp"] == 1.4 and meta["metadata"]["seed"] == 0
    back = kitevtol.ScenarioResult.load(tmp_path / "result.npz")
    rows = np.loadtxt(tmp_path / "series.csv", delimiter=",", skiprows=1)
    header = (tmp_path / "series.csv").read_text().splitlines()[0].split(",")
    np.testing.assert_array_equal(rows[:, header.index("tether_force")], back.tether_force)


def test_a_failure_verdict_exits_0_and_is_printed() -> None:
    out = _cli("run", "mast_launch", "--w20", "4", "--set", "time_limit=30")
    assert out.returncode == 0, out.stderr
    assert "FAILURE (kite_hit_ground)" in out.stdout and "peak_tether_force" in out.stdout
    out = _cli("run", "mast-launch", "--w20", "4", "--json")
    assert out.returncode == 0 and json.loads(out.stdout)["success"] is False


@pytest.mark.parametrize(
    ("args", "text"),
    [
        (("run", "take-off"), "take-off"),
        (("run", "landing", "--set", "path_angle=1.2"), "path_angle"),
        (("run", "landing", "--set", "reel_speed=fast"), "reel_speed"),
        (("run", "landing", "--set", "nope"), "key=value"),
        (("run", "landing", "--set", "bogus=1"), "bogus"),
        (("run", "landing", "--w20", "-3"), "w20"),
        (("run", "landing", "--seed", "-3"), "seed"),
        (("run", "landing", "--config", "/nonexistent.toml"), "nonexistent"),
        (("run", "landing", "--out", "/proc/nope"), "/proc/nope"),
    ],
)
def test_bad_input_is_one_line_and_exit_status_2(args, text) -> None:
    out = _cli(*args)
    assert out.returncode == 2, (args, out.stdout, out.stderr)
    assert text in out.stderr and "Traceback" not in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1, out.stderr
    assert out.stdout == ""


def test_config_file_with_a_scenario_table(tmp_path) -> None:
    path = tmp_path / "run.toml"
    path.write_text("[scenario]\ntime_limit = 8.0\n\n[scenario.landing]\nreel_speed = -0.5\n")
    out = CliRunner().invoke(cli, ["run", "landing", "--config", str(path), "--json"])
    assert out.exit_code == 0, out.output
    data = json.loads(out.stdout)
    assert data["reason"] == "time_limit" and data["metrics"]["duration"] == pytest.approx(8.0, abs=1e-9)


def test_every_plot_draws_and_the_animation_is_a_gif_with_frames(tmp_path) -> None:
    r = kitevtol.run("assisted-launch", time_limit=1.5, release_altitude=100.0)
    for name, draw in plots.FIGURES.items():
        fig = draw(r)
        assert fig.axes, name
        plt.close(fig)
    fig = plots.trajectory(r)
    labels = {line.get_label() for line in fig.axes[0].lines}
    assert {"planned path", "kite top B", "drone", "ground station"} <= labels
    plt.close(fig)
    fig = plots.thrust(r)
    assert any(abs(line.get_ydata()[0] - r.max_thrust) < 1e-9 for line in fig.axes[0].lines if len(line.get_ydata()) == 2)
    plt.close(fig)
    plt.close(plots.overview(r))
    gif = kitevtol.plot.animation(r, tmp_path / "launch.gif", frames=4)
    with Image.open(gif) as im:
        assert im.format == "GIF" and im.n_frames > 1
