"""Steady-state analysis of the paper's section II: equilibria, maps, minimum wind, drone sizing.

The kite is a point mass on a straight tether at elevation β, moving radially at the reel
speed ``v_ro`` (negative: reel-in) in a horizontal wind ``v_w``; its pitch Θ_t relative to the
tangential plane fixes the angle of attack α = π/2 − λ_a − β + Θ_t with the *signed*
apparent-wind angle λ_a (our reading of eq. 8, docs/analysis.md). Equilibria are the elevations where the aerodynamic force
and the weight have no moment about the ground station (eq. 1-8) with 0 ≤ α ≤ 30° (config
``launch.alpha_min_deg``/``alpha_max_deg``) and a pulling tether. SI units and radians.

All functions take an optional :class:`kitevtol.SystemConfig` (default: the paper's system)
and raise :class:`kitevtol.ConfigError` naming the argument for NaN, infinite or out-of-range
inputs (wind speeds in (0, 60] m/s, reel speeds in [−30, 30] m/s, pitch in [−π/2, π/2]).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import numpy.typing as npt

from . import _core
from ._checks import scalar
from .config import SystemConfig, resolve
from .errors import ConfigError

__all__ = [
    "DroneSizing",
    "EquilibriumMap",
    "LaunchDecision",
    "equilibrium_elevations",
    "landing_reel_speed",
    "launch_decision",
    "min_wind_speed",
    "parking_elevations",
    "parking_map",
    "reel_map",
    "size_drone",
]


def _axis(name: str, values: npt.ArrayLike) -> npt.NDArray[np.float64]:
    try:
        arr = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be a 1-D array of numbers", name, repr(values), "a 1-D array") from None
    if arr.ndim != 1:
        raise ConfigError(f"{name} must be 1-D, got shape {arr.shape}", name, str(arr.shape), "a 1-D array")
    return np.ascontiguousarray(arr)


@dataclasses.dataclass(frozen=True)
class EquilibriumMap:
    """An equilibrium map over (wind speed × other axis).

    ``elevation[i, j]`` is the highest feasible equilibrium elevation β [rad] at wind
    ``v_w[i]`` and ``x[j]`` (pitch Θ_t [rad] for :func:`parking_map`, reel speed v_ro [m/s]
    for :func:`reel_map`), NaN where there is none; ``root_count[i, j]`` the number of
    feasible equilibria there (0, 1 or 2). Shape ``(len(v_w), len(x))``: rows are wind speeds,
    so ``plt.contour(x, v_w, elevation)`` draws the paper's figures. Where there are two
    roots the higher one is the statically stable one (for the paper's kite).
    """

    v_w: npt.NDArray[np.float64]
    x: npt.NDArray[np.float64]
    elevation: npt.NDArray[np.float64]
    root_count: npt.NDArray[np.uint8]


@dataclasses.dataclass(frozen=True)
class DroneSizing:
    """Drone sizing of eq. 9-10 (docs/analysis.md), eq. 9 solved exactly as printed."""

    power: float
    """Required electrical power P [W]."""
    battery_mass: float
    """Battery mass m_B = P t_L / γ_E [kg]."""
    motor_mass: float
    """Motor mass m_M = P λ_M [kg]."""
    drone_mass: float
    """Drone mass m_0 + m_B + m_M [kg]."""
    max_thrust: float
    """Largest total thrust λ (m_drone + m_k + m_t) g [N]."""


def equilibrium_elevations(
    v_w: float, v_ro: float, pitch: float = 0.0, config: SystemConfig | None = None
) -> npt.NDArray[np.float64]:
    """Every feasible equilibrium elevation β [rad] at wind ``v_w`` and reel speed ``v_ro``
    [m/s] and pitch Θ_t [rad] (eq. 5-8), sorted ascending; empty when there is none."""
    cfg = resolve(config)
    return _core.equilibrium_elevations(
        cfg.to_json(), scalar("v_w", v_w), scalar("v_ro", v_ro), scalar("pitch", pitch)
    )


def parking_elevations(v_w: float, pitch: float, config: SystemConfig | None = None) -> npt.NDArray[np.float64]:
    """Every parking equilibrium elevation β [rad] (eq. 1-4: ``v_ro = 0``), sorted ascending."""
    return equilibrium_elevations(v_w, 0.0, pitch, config)


def parking_map(
    v_w: npt.ArrayLike, pitch: npt.ArrayLike, config: SystemConfig | None = None
) -> EquilibriumMap:
    """The parking map of figure 4 over the 1-D axes ``v_w`` [m/s] and ``pitch`` [rad];
    arrays of shape ``(len(v_w), len(pitch))``."""
    cfg = resolve(config)
    winds, pitches = _axis("v_w", v_w), _axis("pitch", pitch)
    elevation, count = _core.parking_map(cfg.to_json(), winds, pitches)
    return EquilibriumMap(winds, pitches, elevation, count)


def reel_map(
    v_w: npt.ArrayLike, v_ro: npt.ArrayLike, pitch: float = 0.0, config: SystemConfig | None = None
) -> EquilibriumMap:
    """The reel-speed map of figures 5 (Θ_t = 0) and 6 (Θ_t = −7.5°) over the 1-D axes
    ``v_w`` and ``v_ro`` [m/s] at ``pitch`` [rad]; arrays of shape ``(len(v_w), len(v_ro))``."""
    cfg = resolve(config)
    winds, reels = _axis("v_w", v_w), _axis("v_ro", v_ro)
    elevation, count = _core.reel_map(cfg.to_json(), winds, reels, scalar("pitch", pitch))
    return EquilibriumMap(winds, reels, elevation, count)


def min_wind_speed(
    pitch: float = 0.0, v_ro: float = 0.0, config: SystemConfig | None = None
) -> tuple[float, float]:
    """The lowest wind speed with a feasible equilibrium, to 1e-6 m/s, and its elevation:
    ``(v_w [m/s], β [rad])``. Raises :class:`kitevtol.NoSolutionError` if none up to 60 m/s."""
    cfg = resolve(config)
    v, beta = _core.min_wind_speed(cfg.to_json(), scalar("pitch", pitch), scalar("v_ro", v_ro))
    return v, beta


def size_drone(config: SystemConfig | None = None) -> DroneSizing:
    """Drone sizing, eq. 9-10 as printed. Raises :class:`kitevtol.NoSolutionError` when eq. 9
    has no fixed point (the mass grows faster with power than the thrust it buys)."""
    cfg = resolve(config)
    power, battery, motor, drone, thrust = _core.size_drone(cfg.to_json())
    return DroneSizing(power, battery, motor, drone, thrust)


def landing_reel_speed(v_w: float, pitch: float = 0.0, config: SystemConfig | None = None) -> float:
    """Fastest reel-in speed v_ro < 0 [m/s] at wind ``v_w`` [m/s] and pitch [rad] that keeps a
    feasible equilibrium with β ≤ 90°: the landing speed read off the reel-in map (Figs. 5-6).

    Scans v_ro from 0 down to the winch's speed limit in 0.05 m/s steps and bisects the edge to
    1e-6 m/s. Raises NoSolutionError when not even the parked kite has such an equilibrium.
    """
    return _core.landing_reel_speed(resolve(config).to_json(), scalar("v_w", v_w), scalar("pitch", pitch))


@dataclasses.dataclass(frozen=True, slots=True)
class LaunchDecision:
    """The launch/landing decision for one measured W20 (paper section VI).

    ``mode`` is ``"mast"`` (force-controlled winch, no drone), ``"drone"`` (assisted launch,
    released at ``release_altitude``) or ``"none"``; ``release_altitude`` [m] and
    ``wind_at_release`` [m/s] (NaN for ``"none"``); ``parking_elevation`` β* [rad] there;
    ``path_angle`` γ_l [rad], never above β*; ``reel_out_speed`` the nominal launch reel speed
    [m/s]; ``landing_reel_speed`` [m/s] (< 0; NaN where a landing is not predictable, W20 below
    the mast threshold); ``reason`` in words.
    """

    mode: str
    release_altitude: float
    wind_at_release: float
    parking_elevation: float
    path_angle: float
    reel_out_speed: float
    landing_reel_speed: float
    reason: str


def launch_decision(w20: float, config: SystemConfig | None = None, pitch: float = 0.0) -> LaunchDecision:
    """How to launch and land in a measured reference wind ``w20`` [m/s] (paper section VI; docs/analysis.md).

    1. W20 ≥ ``config.launch.w20_mast_min`` (8 m/s): launch from the mast; the kite parks at
       h_r,min = ``launch.release_altitude_min`` (100 m).
    2. Otherwise the drone releases at h_r = max(h_r(W20), h_r,min) (:func:`kitevtol.wind.release_altitude`
       with ``launch.v_required``), which must not exceed h_r,max = t_max·v_d·sin γ_l (171 m).
    3. The shear-model wind at that altitude must allow a parking equilibrium at ``pitch`` [rad].
    4. Landing reels in at :func:`landing_reel_speed` at that altitude.
    """
    return LaunchDecision(*_core.launch_decision(resolve(config).to_json(), scalar("w20", w20), scalar("pitch", pitch)))
