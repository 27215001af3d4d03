"""Launch/landing decision (paper section VI) and the analysis command."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest

import kitevtol
from kitevtol import analysis, report, wind


def test_decision_modes_follow_the_thresholds() -> None:
    assert wind.launch_decision(10.0).mode == "mast"
    d = wind.launch_decision(5.0)
    assert d.mode == "drone"
    # The drone releases where the shear model gives v_required = 8 m/s (eq. 24: 114.8 m).
    assert d.release_altitude == pytest.approx(float(wind.release_altitude(5.0, 8.0)), rel=1e-12)
    assert float(wind.shear_speed(d.release_altitude, 5.0)) == pytest.approx(8.0, abs=1e-9)
    # The parking elevation returned is a root of the parking equilibrium at that wind.
    roots = analysis.parking_elevations(d.wind_at_release, 0.0)
    assert d.parking_elevation == pytest.approx(roots.max(), abs=1e-12)
    assert d.path_angle <= d.parking_elevation
    # Below W20,min = 4.76 m/s (h_r,max = 171 m) nothing can launch.
    none = wind.launch_decision(4.5)
    assert none.mode == "none" and math.isnan(none.release_altitude) and "h_r,max" in none.reason


def test_decision_bad_input() -> None:
    with pytest.raises(kitevtol.ConfigError) as info:
        wind.launch_decision(float("nan"))
    assert info.value.field == "w20"
    with pytest.raises(kitevtol.ConfigError):
        wind.launch_decision("windy")  # type: ignore[arg-type]


def test_landing_reel_speed_is_the_edge_of_feasibility() -> None:
    v = analysis.landing_reel_speed(8.0, 0.0)
    # Bisected to 1e-6 m/s: an equilibrium with β <= 90° exists at v, none 1e-4 m/s faster.
    assert (analysis.equilibrium_elevations(8.0, v, 0.0) <= math.pi / 2).any()
    assert not (analysis.equilibrium_elevations(8.0, v - 1e-4, 0.0) <= math.pi / 2).any()
    assert v == pytest.approx(-1.6, abs=0.2)  # paper: about -1.6 m/s (Fig. 5)


def test_report_rows_are_finite_and_close_where_the_paper_is_reproduced() -> None:
    rows = {r.claim: r for r in report.paper_comparison()}
    assert all(math.isfinite(r.ours) for r in rows.values())
    # docs/validation.md: the quoted elevations come out within about a degree.
    assert abs(rows["parking elevation at v_w = 8 m/s, pitch 0 (highest root)"].ours - 72.0) < 1.0
    assert abs(rows["lowest W20 for h_r = 170 m"].ours - 4.76) < 0.01


@pytest.mark.slow
def test_analyze_command_json(tmp_path) -> None:
    out = subprocess.run(
        [sys.executable, "-c", "from kitevtol.cli import main; main()", "analyze", "--json", "--out", str(tmp_path)],
        capture_output=True, text=True, check=True,
    )
    data = json.loads(out.stdout)
    assert {r["claim"] for r in data["comparison"]} == {r.claim for r in report.paper_comparison()}
    assert data["decisions"]["5"]["mode"] == "drone"
    assert len(data["figures"]) == 5
    assert all((tmp_path / p.split("/")[-1]).stat().st_size > 10_000 for p in data["figures"])


def test_cli_reports_config_errors_cleanly(tmp_path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("[kite]\narea = -2.0\n")
    out = subprocess.run(
        [sys.executable, "-c", "from kitevtol.cli import main; main()", "analyze", "--no-figures", "--config", str(bad)],
        capture_output=True, text=True,
    )
    assert out.returncode == 2
    assert "kite.area" in out.stderr and "Traceback" not in out.stderr
