"""Launch and landing envelopes from a sweep (beyond the paper; docs/batches.md): the success
probability at each grid point over the seeds, with its Wilson score interval, drawn as a map
over (W20, h_r) for the assisted launch and over (W20, v̄_ro) for the mast launch and the
landing, with the paper's analytic boundaries on top:

* assisted launch: the smallest W20 whose shear (eq. 24) gives the wind v_w,req for a
  parking equilibrium at the release altitude h_r (section IV.A.1, Fig. 9:
  :func:`kitevtol.wind.min_w20`);
* mast launch: the smallest W20 whose wind at the target altitude has an equilibrium at
  reel-out speed v̄_ro (eq. 5-8; :func:`kitevtol.analysis.min_wind_speed`; at v̄_ro = 0
  the minimum parking wind, Fig. 4), and the paper's mast threshold ``launch.w20_mast_min``;
* landing: the minimum parking wind at the parking altitude, and the fastest reel-in that
  keeps an equilibrium with β ≤ 90° (Figs. 5-6; :func:`kitevtol.analysis.landing_reel_speed`)
  at the wind of the parking altitude.

The boundaries are steady point-kite results at the mean wind (pitch 0); the maps are the
dynamic four-point kite in Dryden turbulence.
"""

from __future__ import annotations

import itertools
import math
import os
import pathlib
from typing import Any

import numpy as np
import numpy.typing as npt

from .. import analysis, wind
from .. import scenario as _scenario
from ..config import SystemConfig
from ..errors import ConfigError, NoSolutionError
from .store import read

Z95 = 1.959963984540054
"""Standard normal quantile of a two-sided 95 % interval."""

AXES = {"assisted-launch": ("w20", "release_altitude"), "mast-launch": ("w20", "reel_speed"), "landing": ("w20", "reel_speed")}
"""The map's axes (x, y) by scenario."""

_LABELS = {"w20": "W20 [m/s]", "release_altitude": "release altitude h_r [m]", "reel_speed": r"nominal reel speed $\bar{v}_{ro}$ [m/s]"}


def wilson(successes: npt.ArrayLike, n: npt.ArrayLike, z: float = Z95) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Wilson score interval (lower, upper) of a success probability from ``successes`` of
    ``n`` trials: (p̂ + z²/2n ± z √(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n)."""
    k, m = np.asarray(successes, dtype=float), np.asarray(n, dtype=float)
    if np.any(m < 1) or np.any(k < 0) or np.any(k > m):
        raise ConfigError("wilson: need 0 <= successes <= n and n >= 1", "n", repr((k, m)), "0 <= successes <= n, n >= 1")
    p = k / m
    denominator = 1 + z * z / m
    centre = (p + z * z / (2 * m)) / denominator
    half = z * np.sqrt(p * (1 - p) / m + z * z / (4 * m * m)) / denominator
    return np.clip(centre - half, 0.0, 1.0), np.clip(centre + half, 0.0, 1.0)


def table(results: Any) -> Any:
    """The envelope table of a sweep's results (a DataFrame from :func:`kitevtol.batch.sweep`
    or :func:`kitevtol.batch.read`): one row per grid point with ``n`` runs, ``successes``,
    ``p`` and the Wilson interval ``lower``, ``upper``."""
    fields = list(results.attrs["sweep"]["fields"])
    grouped = results.groupby(fields, sort=True)["success"]
    out = grouped.agg(n="size", successes="sum").reset_index()
    out["p"] = out["successes"] / out["n"]
    out["lower"], out["upper"] = wilson(out["successes"], out["n"])
    return out


def boundaries(scenario: str, config: SystemConfig, options: dict[str, Any], w20: npt.NDArray[np.float64], y: npt.NDArray[np.float64]) -> dict[str, tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]]:
    """The analytic boundaries of ``scenario`` (see the module docstring) as (x, y) lines
    over the map's W20 values ``w20`` and y values ``y``, by label."""
    params = _scenario.parameters(scenario, **options)
    v_park = analysis.min_wind_speed(0.0, 0.0, config)[0]
    lines: dict[str, tuple[Any, Any]] = {}
    if scenario == "assisted-launch":
        heights = np.linspace(y.min(), y.max(), 60)
        lines[f"smallest W20 for v_w,req = {config.launch.v_required:g} m/s at h_r (Fig. 9)"] = (wind.min_w20(heights, config.launch.v_required, config), heights)
        return lines
    h = float(params["release_altitude" if scenario == "mast-launch" else "parking_altitude"] or math.nan)
    span = np.array([y.min(), y.max()])
    w_park = float(wind.min_w20(h, v_park, config))
    lines[f"minimum parking wind {v_park:.2f} m/s at {h:g} m: W20 = {w_park:.2f} m/s (Fig. 4)"] = (np.full(2, w_park), span)
    if scenario == "mast-launch":
        speeds = np.linspace(max(y.min(), 0.0), y.max(), 30)
        lines[f"equilibrium at $\\bar{{v}}_{{ro}}$: smallest W20 at {h:g} m (eq. 5-8)"] = (np.array([float(wind.min_w20(h, analysis.min_wind_speed(0.0, v, config)[0], config)) for v in speeds]), speeds)
        lines[f"mast threshold W20 = {config.launch.w20_mast_min:g} m/s (section VI)"] = (np.full(2, config.launch.w20_mast_min), span)
    else:
        winds = np.linspace(w20.min(), w20.max(), 40)
        fastest = []
        for w in winds:
            try:
                fastest.append(analysis.landing_reel_speed(float(wind.shear_speed(h, float(w), config)), 0.0, config))
            except NoSolutionError:
                fastest.append(math.nan)
        lines[f"fastest reel-in with β ≤ 90° at {h:g} m (Figs. 5-6)"] = (winds, np.array(fastest))
    return lines


def _edges(values: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Cell edges around sorted centres (midpoints; the outer cells as wide as their neighbours)."""
    if len(values) == 1:
        return np.array([values[0] - 0.5, values[0] + 0.5])
    mid = (values[1:] + values[:-1]) / 2
    return np.concatenate([[2 * values[0] - mid[0]], mid, [2 * values[-1] - mid[-1]]])


def figure(cells: Any, scenario: str, config: SystemConfig, options: dict[str, Any], title: str = "") -> Any:
    """The map of one envelope table (the rows of one combination of the other grid fields):
    success probability as colour, ``k/n`` and the Wilson interval in each cell, the
    analytic boundaries as lines."""
    import matplotlib.pyplot as plt

    xf, yf = AXES[scenario]
    xs, ys = np.sort(cells[xf].unique()).astype(float), np.sort(cells[yf].unique()).astype(float)
    grid = np.full((len(ys), len(xs)), np.nan)
    fig, ax = plt.subplots(figsize=(8.0, 6.5), layout="constrained")
    for row in cells.itertuples():
        i, j = int(np.searchsorted(ys, getattr(row, yf))), int(np.searchsorted(xs, getattr(row, xf)))
        grid[i, j] = row.p
        ax.text(xs[j], ys[i], f"{row.successes}/{row.n}\n[{row.lower:.2f}, {row.upper:.2f}]", ha="center", va="center", fontsize=7)
    mesh = ax.pcolormesh(_edges(xs), _edges(ys), grid, cmap="RdYlGn", vmin=0.0, vmax=1.0)
    fig.colorbar(mesh, ax=ax, label="success probability (Wilson 95 % interval in the cells)")
    for (label, (bx, by)), style in zip(boundaries(scenario, config, options, _edges(xs), _edges(ys)).items(), ("k-", "k--", "k:"), strict=False):
        ax.plot(bx, by, style, lw=2, label=label)
    ax.set_xlim(float(_edges(xs)[0]), float(_edges(xs)[-1]))
    ax.set_ylim(float(_edges(ys)[0]), float(_edges(ys)[-1]))
    ax.set_xlabel(_LABELS[xf])
    ax.set_ylabel(_LABELS[yf])
    ax.set_title(f"{scenario}{title}")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), fontsize=8)
    return fig


def write(results: str | os.PathLike[str], out_dir: str | os.PathLike[str]) -> list[pathlib.Path]:
    """Reads the sweep ``results`` (Parquet) and writes into ``out_dir`` the envelope table
    as ``envelope.csv`` and one map per combination of the grid fields other than the axes
    (``envelope.png``, or ``envelope_<field>=<value>….png``). Returns the paths written."""
    import matplotlib

    matplotlib.use("Agg")
    from .._io import save_figure

    df = read(results)
    sweep = df.attrs["sweep"]
    scenario, fields = sweep["scenario"], list(sweep["fields"])
    axes = AXES[scenario]
    missing = [a for a in axes if a not in fields]
    if missing:
        raise ConfigError(f"{results}: an envelope of {scenario} needs a sweep over {axes[0]} and {axes[1]}; the grid has no {missing[0]}", missing[0], "not in the grid", f"grid fields {axes[0]} and {axes[1]}")
    cells = table(df)
    folder = pathlib.Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    cells.to_csv(folder / "envelope.csv", index=False)
    written = [folder / "envelope.csv"]
    config = SystemConfig.from_dict(sweep["config"])
    others = [f for f in fields if f not in axes]
    combos = itertools.product(*(sorted(cells[f].unique()) for f in others))
    for combo in combos:
        part = cells
        for f, v in zip(others, combo, strict=True):
            part = part[part[f] == v]
        named = [f"{f}={v:g}" if isinstance(v, (int, float)) else f"{f}={v}" for f, v in zip(others, combo, strict=True)]
        suffix = "".join(f"_{n}" for n in named)
        fig = figure(part, scenario, config, sweep["options"], f" ({', '.join(named)})" if named else "")
        written.append(save_figure(fig, folder / f"envelope{suffix}.png"))
    return written
