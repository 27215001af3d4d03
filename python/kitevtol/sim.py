"""Open-loop and heading-controlled simulation runs of the plant (issue 4).

``simulate(case, ...)`` runs the Rust simulator (``kitevtol._core.simulate``, GIL released)
and returns a :class:`SimulationResult` with named numpy arrays (SI units, radians, W frame:
x downwind, z up) and metadata. Cases:

* ``"parked"``: winch held, the kite heading controller (eq. 45-60) holds Ψ_t = 0;
* ``"reel_out"`` (or ``"reel-out"``): winch speed set-point ``reel_speed``, heading control;
* ``"steering"``: heading control for ``steering_delay`` seconds, then constant ``steering``
  u_s, open loop (to identify c1 of the turn-rate law, :func:`identify_c1`);
* ``"hover"``: the drone holds its position (PID with the starting thrust as feed-forward)
  with the kite on the link below it, the KCU placed at ``hover_height`` and elevation 60°,
  the tether hanging from the held winch: a static start in the mean wind (the plant's mast
  solver for the tether, then the kite at rest on the link; it settles a little lower in calm
  air, and in wind strong enough to fly it flies on its tether beside the drone). Without ``tether_length`` the tether has the lift-off length (36.8 m at 30 m): it
  leaves the winch horizontally and hangs free of the ground, in calm air and in wind. A
  longer tether lies partly on the ground; the start then converges in calm air (50 and
  100 m at 30 m, not 120-200 m) but may fail in wind with a ``NoSolutionError``. A hover that
  needs more thrust than the drone's T_max is a ``ConfigError`` on ``hover_height``.

The other runs start from the parked equilibrium at ``tether_length`` (default 100 m) in the
mean wind. ``warmup`` seconds are flown first (winch held, controllers on, same wind field)
and not recorded: the record's time 0 is the end of the warm-up, so a turbulent run no longer
starts from the mean-wind equilibrium (a frozen gust field in general has no parked
equilibrium; the kite would need steering to stand still). The wind
is the configuration's (shear, Dryden turbulence on by default); ``w20`` and ``seed``
override ``config.wind.w20`` / ``config.wind.seed``. Runs are bounded (duration ≤ 3600 s
simulated); Ctrl-C is seen when a run returns.
"""

from __future__ import annotations

import dataclasses
import json
import math
from typing import Any

import numpy as np
import numpy.typing as npt

from . import _core
from ._checks import scalar, seed as check_seed
from .config import SystemConfig, resolve
from .errors import ConfigError

CASES = ("parked", "reel_out", "steering", "hover")

Array = npt.NDArray[np.float64]


@dataclasses.dataclass(frozen=True)
class SimulationResult:
    """One run: every signal sampled at the output rate (n_t samples)."""

    case: str
    t: Array
    """Time [s]."""
    positions: Array
    """All moving points [m], shape (n_t, n_points, 3), order of ``point_names``."""
    point_names: tuple[str, ...]
    elevation: Array
    """Elevation β of the kite top B [rad]."""
    azimuth: Array
    pitch: Array
    """Pitch Θ_t [rad] (eq. 50)."""
    roll: Array
    heading: Array
    """Tangential heading Ψ_t [rad] (0 = pointing to the zenith)."""
    heading_reference: Array
    winch_force: Array
    """Tether force at the winch [N]."""
    link_force: Array
    tether_length: Array
    reel_speed: Array
    winch_torque: Array
    thrust: Array
    """Magnitude of the drone's propulsion force [N]."""
    wind_speed_at_kite: Array
    apparent_wind_speed: Array
    alpha: Array
    """Angle of attack of the top plate [rad]."""
    steering: Array
    """Steering input u_s held over the sample ending at each time [-]."""
    metadata: dict[str, Any]
    """wall_time, setup_time [s], real_time_factor, seed, w20, segments, options, config, and
    the integrator counters rhs_calls, jacobians, factorizations, dense_factorizations (those
    done by the pivoting dense LU instead of the 3×3-block one), accepted_steps,
    rejected_steps."""

    def point(self, name: str) -> Array:
        """Positions of one point over time, shape (n_t, 3) [m]."""
        if name not in self.point_names:
            raise ConfigError(f"unknown point {name!r}", "name", name, f"one of {self.point_names}")
        return self.positions[:, self.point_names.index(name), :]

    def summary(self) -> dict[str, float | str]:
        """Final values (radians, SI), the case name and the speed of the run (wall time and
        real-time factor include the warm-up, ``duration`` is the recorded span)."""
        return {
            "case": self.case,
            "duration": float(self.t[-1]),
            "elevation": float(self.elevation[-1]),
            "pitch": float(self.pitch[-1]),
            "heading": float(self.heading[-1]),
            "wind_speed_at_kite": float(self.wind_speed_at_kite[-1]),
            "winch_force": float(self.winch_force[-1]),
            "tether_length": float(self.tether_length[-1]),
            "reel_speed": float(self.reel_speed[-1]),
            "wall_time": float(self.metadata["wall_time"]),
            "real_time_factor": float(self.metadata["real_time_factor"]),
            "warmup": float(self.metadata["warmup"]),
        }


def _case_name(case: str) -> str:
    name = str(case).replace("-", "_")
    if name not in CASES:
        raise ConfigError(f"unknown case {case!r}", "case", str(case), f"one of {CASES}")
    return name


def simulate(
    case: str = "parked",
    *,
    duration: float = 60.0,
    warmup: float = 0.0,
    config: SystemConfig | None = None,
    w20: float | None = None,
    seed: int | None = None,
    tether_length: float | None = None,
    reel_speed: float = 1.0,
    min_tether_length: float = 10.0,
    steering: float = 0.0,
    steering_delay: float = 2.0,
    heading_command: float = 0.0,
    hover_height: float = 30.0,
    segments: int | None = None,
    control_rate: float = 20.0,
    output_rate: float = 20.0,
    turbulence: bool | None = None,
    heading: dict[str, float] | None = None,
    integrator: dict[str, Any] | None = None,
) -> SimulationResult:
    """Runs one case (see the module docstring); bad inputs raise ``ConfigError`` naming the
    field. ``heading`` sets controller parameters (``c1``, ``kp``, ``ki``, ``tau``),
    ``integrator`` the integrator options (``method``, ``rtol``, ``atol``, ...)."""
    cfg = resolve(config)
    name = _case_name(case)
    wind_changes: dict[str, Any] = {}
    if w20 is not None:
        wind_changes["w20"] = scalar("w20", w20)
    if seed is not None:
        wind_changes["seed"] = check_seed(seed)
    if turbulence is not None:
        wind_changes["turbulence"] = bool(turbulence)
    if wind_changes:
        cfg = cfg.replace(wind=wind_changes)
    if segments is not None and (isinstance(segments, bool) or not isinstance(segments, (int, np.integer)) or segments < 1):
        raise ConfigError(f"invalid segments = {segments!r}", "segments", repr(segments), "an integer in [1, 64]")
    options: dict[str, Any] = {
        "case": name,
        "duration": scalar("duration", duration),
        "warmup": scalar("warmup", warmup),
        "control_rate": scalar("control_rate", control_rate),
        "output_rate": scalar("output_rate", output_rate),
        "segments": None if segments is None else int(segments),
        "tether_length": None if tether_length is None else scalar("tether_length", tether_length),
        "reel_speed": scalar("reel_speed", reel_speed),
        "min_tether_length": scalar("min_tether_length", min_tether_length),
        "steering": scalar("steering", steering),
        "steering_delay": scalar("steering_delay", steering_delay),
        "heading_command": scalar("heading_command", heading_command),
        "hover_height": scalar("hover_height", hover_height),
    }
    if heading:
        options["heading"] = dict(heading)
    if integrator:
        options["integrator"] = dict(integrator)
    # JSON has no NaN or infinity: name a non-finite argument here.
    for key in ("duration", "warmup", "control_rate", "output_rate", "tether_length", "reel_speed", "min_tether_length", "steering", "steering_delay", "heading_command", "hover_height"):
        if options[key] is not None and not math.isfinite(options[key]):
            raise ConfigError(f"invalid {key} = {options[key]}: must be finite", key, repr(options[key]), "finite")
    text = json.dumps(options)
    raw = _core.simulate(cfg.to_json(), text)
    metadata = dict(raw.pop("metadata"))
    metadata.update(seed=cfg.wind.seed, w20=cfg.wind.w20, turbulence=cfg.wind.turbulence, options=options, config=cfg)
    names = tuple(raw.pop("point_names"))
    return SimulationResult(case=name, point_names=names, metadata=metadata, **raw)


def identify_c1(result: SimulationResult, start: float, end: float) -> float:
    """c1 [rad/m] of the turn-rate law Ψ̇_t cos Θ_t = c1 v_a u_s (paper eq. 56) from a steering
    run: the mean of Ψ̇ cos Θ/(v_a u_s) over samples with ``start ≤ t ≤ end`` (Ψ̇ by central
    differences), using only samples with u_s ≠ 0."""
    t, psi = result.t, np.unwrap(result.heading)
    rate = np.gradient(psi, t)
    mask = (t >= start) & (t <= end) & (result.steering != 0.0)
    if not mask.any():
        raise ConfigError("no steering samples in the window", "start", repr(start), "a window with u_s != 0")
    ratio = rate * np.cos(result.pitch) / (result.apparent_wind_speed * result.steering)
    return float(np.mean(ratio[mask]))
