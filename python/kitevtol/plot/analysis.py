"""Figures 4-6 of the paper: equilibrium elevation maps (steady-state analysis, section II).

Contour lines are the equilibrium elevation β in degrees (the highest feasible root of each
cell, see :class:`kitevtol.analysis.EquilibriumMap`); cells without a feasible equilibrium
are hatched ``//``, the region β > 90° (the kite overshoots the ground station) is hatched
``\\\\`` and bounded by a dashed line, and a cross marks the minimum wind speed of the
parking equilibrium (v_ro = 0) at the figure's pitch, computed by
:func:`kitevtol.analysis.min_wind_speed`. Axes are in degrees and m/s, as in the paper.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import analysis
from ..config import SystemConfig

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["figure4", "figure5", "figure6", "parking_map_figure", "reel_map_figure"]

_LEVELS_DEG = np.arange(40.0, 96.0, 2.0)


def _axes(ax: Axes | None) -> tuple[Figure, Axes]:
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(6.4, 4.8), layout="constrained")
        return fig, ax
    return ax.figure, ax  # type: ignore[return-value]


def _draw(ax: Axes, x: np.ndarray, emap: analysis.EquilibriumMap, xlabel: str) -> None:
    """Contours of β [deg], hatched infeasible and β > 90° regions."""
    beta = np.degrees(emap.elevation)
    contours = ax.contour(x, emap.v_w, beta, levels=_LEVELS_DEG, cmap="viridis", linewidths=0.9)
    ax.clabel(contours, contours.levels[::2], fmt="%.0f°", fontsize=7)
    infeasible = (emap.root_count == 0).astype(float)
    if infeasible.any():
        ax.contourf(x, emap.v_w, infeasible, levels=[0.5, 1.5], colors="none", hatches=["//"])
    over = np.where(np.isnan(beta), 0.0, (beta > 90.0).astype(float))
    if over.any():
        ax.contourf(x, emap.v_w, over, levels=[0.5, 1.5], colors="none", hatches=["\\\\"])
        ax.contour(x, emap.v_w, over, levels=[0.5], colors="k", linestyles="--", linewidths=0.8)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(r"wind speed $v_w$ [m/s]")


def _cross(ax: Axes, x_deg_or_speed: float, pitch: float, config: SystemConfig | None) -> None:
    v_min, beta = analysis.min_wind_speed(pitch, 0.0, config)
    ax.plot(
        [x_deg_or_speed],
        [v_min],
        "kx",
        markersize=9,
        label=rf"min. wind {v_min:.2f} m/s, $\beta$ = {math.degrees(beta):.0f}°",
    )
    ax.legend(loc="upper right", fontsize=8)


def parking_map_figure(
    config: SystemConfig | None = None,
    *,
    pitch_deg: tuple[float, float] = (-20.0, 0.0),
    v_w: tuple[float, float] = (5.0, 15.0),
    n: int = 121,
    ax: Axes | None = None,
) -> Figure:
    """Parking elevation over pitch Θ_t [deg] × wind speed (figure 4), ``n`` × ``n`` cells."""
    fig, ax = _axes(ax)
    pitches_deg = np.linspace(pitch_deg[0], pitch_deg[1], n)
    winds = np.linspace(v_w[0], v_w[1], n)
    emap = analysis.parking_map(winds, np.radians(pitches_deg), config)
    _draw(ax, pitches_deg, emap, r"pitch angle $\Theta_t$ [°]")
    if pitch_deg[0] <= 0.0 <= pitch_deg[1]:
        _cross(ax, 0.0, 0.0, config)
    if pitch_deg[1] > 0.0:
        # Positive pitch is not reached in practice (paper, fig. 4): hatched rectangle.
        ax.axvspan(0.0, pitch_deg[1], facecolor="none", hatch="..", edgecolor="0.5")
    ax.set_title("Parking equilibrium elevation β (fig. 4)")
    return fig


def reel_map_figure(
    pitch: float = 0.0,
    config: SystemConfig | None = None,
    *,
    v_ro: tuple[float, float] = (-3.0, 3.0),
    v_w: tuple[float, float] = (5.0, 15.0),
    n: int = 121,
    ax: Axes | None = None,
) -> Figure:
    """Equilibrium elevation over reel speed v_ro × wind speed at ``pitch`` [rad] (fig. 5, 6)."""
    fig, ax = _axes(ax)
    reels = np.linspace(v_ro[0], v_ro[1], n)
    winds = np.linspace(v_w[0], v_w[1], n)
    emap = analysis.reel_map(winds, reels, pitch, config)
    _draw(ax, reels, emap, r"reel-out speed $v_{ro}$ [m/s]")
    if v_ro[0] <= 0.0 <= v_ro[1]:
        _cross(ax, 0.0, pitch, config)
    ax.set_title(rf"Equilibrium elevation β at $\Theta_t$ = {math.degrees(pitch):.1f}°")
    return fig


def figure4(config: SystemConfig | None = None, **kwargs: Any) -> Figure:
    """The paper's figure 4: parking elevation, Θ_t ∈ [−20°, 0°], v_w ∈ [5, 15] m/s."""
    return parking_map_figure(config, **kwargs)


def figure5(config: SystemConfig | None = None, **kwargs: Any) -> Figure:
    """The paper's figure 5: elevation over v_ro ∈ [−3, 3] m/s and v_w at Θ_t = 0."""
    return reel_map_figure(0.0, config, **kwargs)


def figure6(config: SystemConfig | None = None, **kwargs: Any) -> Figure:
    """The paper's figure 6: elevation over v_ro ∈ [−3, 3] m/s and v_w at Θ_t = −7.5°."""
    return reel_map_figure(math.radians(-7.5), config, **kwargs)
