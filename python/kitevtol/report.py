"""The analysis summary: the paper's reported numbers beside ours (paper sections II and IV.A;
docs/validation.md).

Each row names a claim of the paper, the paper's value and ours, so the comparison in
docs/validation.md and in ``kitevtol analyze`` is computed, never typed in.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from . import analysis, wind
from .config import SystemConfig, resolve


@dataclasses.dataclass(frozen=True, slots=True)
class Row:
    """One compared number: ``claim`` (what), ``paper`` and ``ours`` (same ``unit``; NaN if none)."""

    claim: str
    unit: str
    paper: float
    ours: float


def _deg(x: float) -> float:
    return math.degrees(x) if math.isfinite(x) else math.nan


def _first(roots: np.ndarray, pick: str = "low") -> float:
    if roots.size == 0:
        return math.nan
    return float(roots.min() if pick == "low" else roots.max())


def paper_comparison(config: SystemConfig | None = None, sizing: analysis.DroneSizing | None = None) -> list[Row]:
    """Every number of the paper's sections II and IV.A that the steady-state toolkit can reproduce, paper vs ours
    (``sizing``: the drone sizing of ``config`` if already computed)."""
    cfg = resolve(config)
    rows: list[Row] = []
    for pitch_deg, paper_v in ((0.0, 7.9), (-7.5, 6.2), (-20.0, 5.4)):
        v, beta = analysis.min_wind_speed(math.radians(pitch_deg), 0.0, cfg)
        rows.append(Row(f"minimum wind for parking, pitch {pitch_deg:g} deg", "m/s", paper_v, v))
        if pitch_deg == 0.0:
            rows.append(Row("elevation at that minimum, pitch 0", "deg", 72.0, _deg(beta)))
    for v_w, paper_beta in ((8.0, 72.0), (11.0, 76.0), (15.0, 77.0)):
        roots = analysis.parking_elevations(v_w, 0.0, cfg)
        rows.append(Row(f"parking elevation at v_w = {v_w:g} m/s, pitch 0 (highest root)", "deg", paper_beta, _deg(_first(roots, "high"))))
    roots = analysis.equilibrium_elevations(8.0, 0.5, 0.0, cfg)
    rows.append(Row("equilibrium elevation at v_w = 8, v_ro = 0.5 m/s (lowest root)", "deg", 67.0, _deg(_first(roots))))
    for v_ro in (0.5, 1.0):
        v, _ = analysis.min_wind_speed(0.0, v_ro, cfg)
        rows.append(Row(f"minimum wind for equilibrium at v_ro = {v_ro:g} m/s", "m/s", 8.1 if v_ro == 0.5 else 8.3, v))
    roots = analysis.equilibrium_elevations(8.0, -2.0, math.radians(-7.5), cfg)
    rows.append(Row("elevation at v_w = 8, v_ro = -2 m/s, pitch -7.5 deg (highest root)", "deg", 90.0, _deg(_first(roots, "high"))))
    for pitch_deg, paper_v in ((0.0, -1.6), (-7.5, -2.0)):
        rows.append(
            Row(f"fastest reel-in with elevation <= 90 deg at v_w = 8, pitch {pitch_deg:g}", "m/s", paper_v, analysis.landing_reel_speed(8.0, math.radians(pitch_deg), cfg))
        )
    sizing = sizing or analysis.size_drone(cfg)
    rows += [
        Row("drone power (eq. 9 as printed)", "kW", 6.6, sizing.power / 1000.0),
        Row("battery mass", "kg", 2.5, sizing.battery_mass),
        Row("motor mass", "kg", 1.3, sizing.motor_mass),
        Row("drone mass", "kg", 4.3, sizing.drone_mass),
    ]
    rows.append(Row("release altitude at W20 = 5 m/s, v_req = 8.0 m/s", "m", 126.0, float(wind.release_altitude(5.0, 8.0, cfg))))
    rows.append(Row("release altitude at W20 = 5 m/s, v_req = 8.1 m/s", "m", 126.0, float(wind.release_altitude(5.0, 8.1, cfg))))
    rows.append(Row("lowest W20 for h_r = 170 m", "m/s", 4.76, float(wind.min_w20(170.0, 8.0, cfg))))
    return rows


@dataclasses.dataclass(frozen=True, slots=True)
class Summary:
    """The analysis summary: the comparison rows, the drone sizing and launch decisions by W20."""

    rows: list[Row]
    drone: analysis.DroneSizing
    decisions: dict[float, analysis.LaunchDecision]


DECISION_WINDS = (4.0, 5.0, 6.0, 7.0, 8.0, 10.0)
"""Reference winds W20 [m/s] at which the summary shows the launch decision."""


def summary(config: SystemConfig | None = None) -> Summary:
    """Computes the whole summary for a configuration (default: the paper's system)."""
    cfg = resolve(config)
    drone = analysis.size_drone(cfg)
    return Summary(
        rows=paper_comparison(cfg, drone),
        drone=drone,
        decisions={w: analysis.launch_decision(w, cfg) for w in DECISION_WINDS},
    )


def format_summary(s: Summary) -> str:
    """The summary as plain text: the comparison table, then one line per launch decision."""
    lines = ["Steady-state analysis: the paper's numbers beside ours", "", format_rows(s.rows), "", "Launch decisions"]
    for w20, d in s.decisions.items():
        where = f"h_r = {d.release_altitude:6.1f} m, path angle {_deg(d.path_angle):4.1f} deg" if d.mode != "none" else ""
        lines.append(f"  W20 = {w20:4.1f} m/s: {d.mode:<5} {where}")
        lines.append(f"      {d.reason}")
    return "\n".join(lines)


def format_rows(rows: list[Row]) -> str:
    """A plain-text table of the rows."""
    width = max(len(r.claim) for r in rows)
    lines = [f"{'claim':<{width}}  {'unit':>4}  {'paper':>7}  {'ours':>7}"]
    lines += [f"{r.claim:<{width}}  {r.unit:>4}  {r.paper:>7.2f}  {r.ours:>7.2f}" for r in rows]
    return "\n".join(lines)
