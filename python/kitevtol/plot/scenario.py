"""Figures of a scenario run (:func:`kitevtol.run`) and its animation. matplotlib is
imported inside each function.

Every function returns the matplotlib Figure; the single-panel ones take an optional ``ax``
to draw into. Angles are drawn in degrees, the W frame has x downwind and z up.
"""

from __future__ import annotations

import os
import pathlib
from collections.abc import Callable
from typing import Any

import numpy as np

from ..scenario import ScenarioResult

_PHASE_COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd")


def _axes(ax: Any, size: tuple[float, float] = (7.0, 4.0)) -> tuple[Any, Any]:
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=size, layout="constrained")
        return fig, ax
    return ax.figure, ax


def _phases(ax: Any, r: ScenarioResult, labels: bool = True) -> None:
    """Shades each phase's span (alternating tints) and names it at the top."""
    starts = [t for _, t in r.phases] + [r.t_end]
    for i, (name, t0) in enumerate(r.phases):
        t1 = starts[i + 1]
        ax.axvspan(t0, t1, color=_PHASE_COLORS[i % len(_PHASE_COLORS)], alpha=0.07, lw=0)
        if i:
            ax.axvline(t0, color="0.4", lw=0.6, ls=":")
        if labels:
            ax.text(t0, 1.0, f" {name}", transform=ax.get_xaxis_transform(), fontsize=7, va="top", ha="left", color="0.3")
    if len(r.t):
        ax.set_xlim(r.t[0], max(r.t[-1], r.t[0] + 1e-9))


def _finish(ax: Any, ylabel: str, legend: bool = True) -> None:
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    if legend:
        ax.legend(fontsize=8, loc="lower right")


def _title(r: ScenarioResult) -> str:
    verdict = "success" if r.success else f"failure: {r.reason}"
    return f"{r.scenario}, {verdict} at t = {r.t_end:.1f} s"


def trajectory(result: ScenarioResult, ax: Any = None, snapshots: int = 4) -> Any:
    """The kite top B and the drone in the x_W z_W plane against the planned path (its
    waypoints w1 … w6), with ``snapshots`` tether shapes and the release point."""
    fig, ax = _axes(ax, (6.5, 6.0))
    r = result
    if r.path is not None:
        ax.plot(r.path.polyline[:, 0], r.path.polyline[:, 2], "k--", lw=1.0, label="planned path")
        w = r.path.waypoints
        ax.plot(w[:, 0], w[:, 2], "k.", ms=6)
        # w2, w3 and w4 lie within a few metres of each other: their labels go left, left and up, right.
        offsets = [(6, -3), (-18, -7), (-16, 5), (7, -5), (6, -10)]
        for i, (p, off) in enumerate(zip(w[:5], offsets, strict=True)):
            ax.annotate(f"w{i + 1}", (p[0], p[2]), textcoords="offset points", xytext=off, fontsize=7)
    ax.plot(r.kite_position[:, 0], r.kite_position[:, 2], color="C3", label="kite top B")
    if len(r.t) and np.ptp(r.drone_position, axis=0).max() > 1e-3:
        ax.plot(r.drone_position[:, 0], r.drone_position[:, 2], color="C0", label="drone")
    tether = [i for i, n in enumerate(r.point_names) if n.startswith("tether_") or n == "kcu"]
    for k in np.linspace(0, len(r.t) - 1, max(snapshots, 1) if len(r.t) else 0).astype(int):
        pts = np.vstack([np.zeros(3), r.positions[k, tether, :]])
        ax.plot(pts[:, 0], pts[:, 2], color="0.6", lw=0.7, marker=".", ms=2)
    if r.metrics.get("release_time") is not None:
        k = int(np.searchsorted(r.t, r.metrics["release_time"]))
        k = min(k, len(r.t) - 1)
        ax.plot(r.kite_position[k, 0], r.kite_position[k, 2], "C3o", ms=6, label="release")
    plane_axes(ax)
    ax.legend(fontsize=8)
    ax.set_title(_title(r), fontsize=9)
    return fig


def plane_axes(ax: Any) -> None:
    """The x_W z_W plane: the ground station at the origin, labels, equal scales, a grid."""
    ax.plot([0.0], [0.0], "ks", ms=6, label="ground station")
    ax.set_xlabel("$x_W$ (downwind) [m]")
    ax.set_ylabel("$z_W$ [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)


def altitude(result: ScenarioResult, ax: Any = None) -> Any:
    """Altitude of the kite (and the drone) over time with the phases shaded and named."""
    fig, ax = _axes(ax)
    r = result
    ax.plot(r.t, r.kite_position[:, 2], color="C3", label="kite top B")
    if len(r.t) and np.ptp(r.drone_position, axis=0).max() > 1e-3:
        ax.plot(r.t, r.drone_position[:, 2], color="C0", label="drone")
    _phases(ax, r)
    _finish(ax, "altitude $z_W$ [m]")
    return fig


def drone_velocity(result: ScenarioResult) -> Any:
    """The drone's velocity components against the controller's reference v_r and the path
    follower's command v_c (eq. 31-44), one panel per axis."""
    import matplotlib.pyplot as plt

    r = result
    fig, axes = plt.subplots(3, 1, figsize=(7.0, 6.5), sharex=True, layout="constrained")
    for j, (ax, axis) in enumerate(zip(axes, "xyz")):
        ax.plot(r.t, r.drone_velocity[:, j], color="C0", label="$v_D$")
        ax.plot(r.t, r.drone_velocity_reference[:, j], "--", color="C1", label="reference $v_r$")
        ax.plot(r.t, r.drone_velocity_command[:, j], ":", color="C2", label="command $v_c$")
        _phases(ax, r, labels=j == 0)
        ax.set_ylabel(f"$v_{{{axis}}}$ [m/s]")
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8, loc="lower right")
    axes[-1].set_xlabel("t [s]")
    return fig


def thrust(result: ScenarioResult, ax: Any = None) -> Any:
    """The drone's thrust magnitude against its limits 0 and T_max (eq. 14-15)."""
    fig, ax = _axes(ax)
    r = result
    ax.plot(r.t, r.thrust_magnitude, color="C0", label="|T|")
    ax.axhline(r.max_thrust, color="C3", ls="--", lw=1.0, label=f"$T_{{max}}$ = {r.max_thrust:.0f} N")
    ax.axhline(0.0, color="0.3", lw=0.8)
    _phases(ax, r)
    _finish(ax, "thrust [N]")
    return fig


def heading(result: ScenarioResult, ax: Any = None) -> Any:
    """The kite's tangential heading Ψ_t against its reference Ψ_t,r (eq. 45-60)."""
    fig, ax = _axes(ax)
    r = result
    ax.plot(r.t, np.degrees(r.heading), color="C0", label="heading $Ψ_t$")
    ax.plot(r.t, np.degrees(r.heading_reference), "--", color="C1", label="reference $Ψ_{t,r}$")
    _phases(ax, r)
    _finish(ax, "[deg]")
    return fig


def winch(result: ScenarioResult) -> Any:
    """Reel speed with its set-point, and the tether (and link) force."""
    import matplotlib.pyplot as plt

    r = result
    fig, (a, b) = plt.subplots(2, 1, figsize=(7.0, 5.5), sharex=True, layout="constrained")
    a.plot(r.t, r.reel_speed, color="C0", label="reel speed")
    a.plot(r.t, r.reel_speed_set_point, "--", color="C1", label="set-point")
    _phases(a, r)
    a.set_ylabel("[m/s]")
    a.grid(True, alpha=0.3)
    a.legend(fontsize=8, loc="lower right")
    b.plot(r.t, r.tether_force, color="C0", label="tether force at the winch")
    if np.any(r.link_force > 0):
        b.plot(r.t, r.link_force, color="C2", label="link force")
    _phases(b, r, labels=False)
    _finish(b, "[N]")
    return fig


MARKERS = ("o", "x", "^", "d", "s", "v")
"""The paper's markers for the runs of one figure, in order: circles, crosses, triangles,
diamonds (Fig. 10, 15-21)."""


def verdict(result: ScenarioResult) -> str:
    """How the run ended, briefly: ``success at 131.6 s`` or ``overshoot at 14.9 s``."""
    what = "success" if result.success else result.reason.replace("_", " ")
    return f"{what} at {result.t_end:.1f} s" if len(result.t) else f"{what}, not started"


def _marked(ax: Any, x: Any, y: Any, marker: str, label: str, count: int = 12) -> Any:
    """A line with ``count`` markers spread along it (the paper marks its runs so)."""
    every = max(len(x) // count, 1)
    (line,) = ax.plot(x, y, marker=marker, markevery=every, ms=5, mfc="none", lw=1.1, label=label)
    return line


def compare_paths(runs: dict[str, ScenarioResult], ax: Any = None, point: str = "kite") -> Any:
    """The paths of several runs in the x_W z_W plane, one line per label with the paper's
    markers (:data:`MARKERS`), each label followed by the run's :func:`verdict`; the end of
    a failed run is a red dot, and a run without samples (e.g. a landing with no parking
    equilibrium) is listed in the legend with its reason. ``point``: ``"kite"`` (kite top B)
    or ``"drone"``."""
    fig, ax = _axes(ax, (6.5, 6.0))
    for (label, r), marker in zip(runs.items(), MARKERS, strict=False):
        text = f"{label}: {verdict(r)}"
        if not len(r.t):
            ax.plot([], [], marker=marker, ls="none", mfc="none", color="0.5", label=f"{label}: {verdict(r)}")
            continue
        p = r.kite_position if point == "kite" else r.drone_position
        line = _marked(ax, p[:, 0], p[:, 2], marker, text)
        if not r.success:
            ax.plot(p[-1, 0], p[-1, 2], "o", color="C3", ms=6, mec=line.get_color(), zorder=5)
    plane_axes(ax)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=1, frameon=False)
    return fig


def compare_series(runs: dict[str, ScenarioResult], values: Callable[[ScenarioResult], Any], ylabel: str, ax: Any = None) -> Any:
    """One signal of several runs over time, ``values(result)`` per run (one value per
    sample), with the paper's markers and each run's :func:`verdict` in its label; a run
    without samples is listed with its reason."""
    fig, ax = _axes(ax)
    for (label, r), marker in zip(runs.items(), MARKERS, strict=False):
        if not len(r.t):
            ax.plot([], [], marker=marker, ls="none", mfc="none", color="0.5", label=f"{label}: {verdict(r)}")
            continue
        _marked(ax, r.t, values(r), marker, f"{label}: {verdict(r)}")
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=1, frameon=False)
    return fig


FIGURES: dict[str, Callable[[ScenarioResult], Any]] = {
    "trajectory": trajectory,
    "altitude": altitude,
    "drone_velocity": drone_velocity,
    "thrust": thrust,
    "heading": heading,
    "winch": winch,
}
"""The standard figures of a run by file name (``kitevtol run --out`` writes each)."""


def overview(result: ScenarioResult) -> Any:
    """One figure of six panels: trajectory, altitude, drone speed against its reference,
    thrust, heading, reel speed and tether force."""
    import matplotlib.pyplot as plt

    r = result
    fig, axes = plt.subplots(2, 3, figsize=(15, 8), layout="constrained")
    trajectory(r, axes[0, 0])
    altitude(r, axes[0, 1])
    ax = axes[0, 2]
    for j, axis in enumerate("xz"):
        k = "xyz".index(axis)
        ax.plot(r.t, r.drone_velocity[:, k], color=f"C{j}", label=f"$v_{{D,{axis}}}$")
        ax.plot(r.t, r.drone_velocity_reference[:, k], "--", color=f"C{j}", lw=0.9, label=f"$v_{{r,{axis}}}$")
    _phases(ax, r, labels=False)
    _finish(ax, "drone velocity [m/s]")
    thrust(r, axes[1, 0])
    heading(r, axes[1, 1])
    ax = axes[1, 2]
    ax.plot(r.t, r.reel_speed, color="C0", label="reel speed [m/s]")
    ax.plot(r.t, r.reel_speed_set_point, "--", color="C1", label="set-point [m/s]")
    _finish(ax, "[m/s]")
    ax2 = ax.twinx()
    ax2.plot(r.t, r.tether_force, color="C3", lw=0.8, label="tether force [N]")
    ax2.set_ylabel("tether force [N]")
    ax2.legend(fontsize=8, loc="upper right")
    _phases(ax, r, labels=False)
    fig.suptitle(f"kitevtol.run: {_title(r)} — {r.message}", fontsize=10)
    return fig


def animation(result: ScenarioResult, path: str | os.PathLike[str], frames: int = 60, fps: int = 10, dpi: int = 80) -> pathlib.Path:
    """Writes the launch or landing as a GIF (matplotlib's pillow writer) of ``frames``
    frames in the x_W z_W plane: tether, kite, drone and the planned path. Returns the path."""
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter

    r = result
    target = pathlib.Path(path)
    if len(r.t) == 0:
        raise ValueError(f"no samples to animate: {r.message}")
    tether = [i for i, n in enumerate(r.point_names) if n.startswith("tether_") or n == "kcu"]
    kite = [i for i, n in enumerate(r.point_names) if n in ("nose", "top", "right", "left")]
    drone = r.point_names.index("drone") if "drone" in r.point_names else None
    xz = r.positions[:, :, [0, 2]]
    lo = np.minimum(xz.reshape(-1, 2).min(axis=0), 0.0) - 5.0
    hi = xz.reshape(-1, 2).max(axis=0) + 5.0
    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    fig.subplots_adjust(left=0.14, right=0.97, bottom=0.1, top=0.93)
    if r.path is not None:
        ax.plot(r.path.polyline[:, 0], r.path.polyline[:, 2], "k--", lw=0.8)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel("$x_W$ [m]")
    ax.set_ylabel("$z_W$ [m]")
    ax.grid(True, alpha=0.3)
    (line,) = ax.plot([], [], color="0.4", lw=1.0, marker=".", ms=3)
    (wing,) = ax.plot([], [], color="C3", lw=2.0)
    (trace,) = ax.plot([], [], color="C3", lw=0.6, alpha=0.6)
    (uav,) = ax.plot([], [], "C0s", ms=5)
    label = ax.set_title("")
    indices = np.unique(np.linspace(0, len(r.t) - 1, max(frames, 2)).astype(int))

    def draw(k: int) -> tuple[Any, ...]:
        pts = np.vstack([np.zeros(2), xz[k, tether]])
        line.set_data(pts[:, 0], pts[:, 1])
        w = xz[k, kite]
        wing.set_data(w[:, 0], w[:, 1])
        trace.set_data(r.kite_position[: k + 1, 0], r.kite_position[: k + 1, 2])
        if drone is not None:
            uav.set_data([xz[k, drone, 0]], [xz[k, drone, 1]])
        label.set_text(f"{r.scenario}: t = {r.t[k]:5.1f} s, {r.phases[r.phase[k]][0]}")
        return line, wing, trace, uav, label

    anim = FuncAnimation(fig, draw, frames=indices, blit=False)
    anim.save(target, writer=PillowWriter(fps=fps), dpi=dpi)
    plt.close(fig)
    return target
