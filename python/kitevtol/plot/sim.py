"""Figures of a simulation run (kitevtol.simulate): elevation, pitch, heading and forces over
time, and the kite path with the tether in the x-z plane. matplotlib is imported inside."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..sim import SimulationResult


def simulation(result: SimulationResult, snapshots: int = 5) -> Any:
    """Four panels over time (elevation β and pitch Θ_t, heading Ψ_t with its reference and
    u_s, winch force, tether length and wind speed at the kite) and the path of the kite top
    B in the x_W z_W plane with `snapshots` tether shapes."""
    import matplotlib.pyplot as plt

    r = result
    fig, axes = plt.subplots(2, 3, figsize=(13, 6.5), layout="constrained")
    deg = np.degrees
    ax = axes[0, 0]
    ax.plot(r.t, deg(r.elevation), label="elevation β")
    ax.plot(r.t, deg(r.pitch), label="pitch $Θ_t$")
    ax.set_ylabel("[deg]")
    ax.legend(fontsize=8)
    ax = axes[0, 1]
    ax.plot(r.t, deg(r.heading), label="heading $Ψ_t$")
    ax.plot(r.t, deg(r.heading_reference), "--", label="reference $Ψ_{t,r}$")
    ax.set_ylabel("[deg]")
    ax2 = ax.twinx()
    ax2.plot(r.t, r.steering, color="C2", lw=0.8, label="$u_s$")
    ax2.set_ylabel("steering $u_s$ [-]")
    ax.legend(fontsize=8, loc="upper left")
    ax2.legend(fontsize=8, loc="upper right")
    ax = axes[1, 0]
    ax.plot(r.t, r.winch_force, label="winch force")
    ax.set_ylabel("[N]")
    ax.legend(fontsize=8)
    ax = axes[1, 1]
    ax.plot(r.t, r.tether_length - r.tether_length[0], label="tether length − $l_0$ [m]")
    ax.plot(r.t, r.wind_speed_at_kite, label="wind speed at kite [m/s]")
    ax.plot(r.t, r.apparent_wind_speed, lw=0.8, label="apparent wind [m/s]")
    ax.legend(fontsize=8)
    for a in axes[:, :2].ravel():
        a.set_xlabel("t [s]")
        a.grid(True, alpha=0.3)
    gs = axes[0, 2].get_gridspec()
    for a in axes[:, 2]:
        a.remove()
    ax = fig.add_subplot(gs[:, 2])
    top = r.point("top")
    ax.plot(top[:, 0], top[:, 2], color="C3", label="kite top B")
    tether = [i for i, n in enumerate(r.point_names) if n.startswith("tether_") or n == "kcu"]
    for k in np.linspace(0, len(r.t) - 1, max(snapshots, 1)).astype(int):
        pts = np.vstack([np.zeros(3), r.positions[k, tether, :]])
        ax.plot(pts[:, 0], pts[:, 2], color="0.5", lw=0.8, marker=".", ms=3)
    ax.set_xlabel("$x_W$ (downwind) [m]")
    ax.set_ylabel("$z_W$ [m]")
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.suptitle(f"kitevtol.simulate: {r.case}, {r.t[-1]:g} s, seed {r.metadata.get('seed')}")
    return fig
