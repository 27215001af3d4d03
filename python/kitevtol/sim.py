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
override ``config.wind.w20`` / ``config.wind.seed``. The run releases the GIL and stops on
Ctrl-C within about 20 ms (``KeyboardInterrupt``).

The options of a run are a :class:`SimOptions` (the fields of the engine's ``SimOptions``,
defaults read from it); ``simulate(case, config, options, **overrides)`` takes any of its
fields as keywords too. A physical end of a run (the kite touching the ground, the minimal
tether length, a full drum, an empty drone battery) is not an error: the run stops there
and :attr:`SimulationResult.outcome` says why and when.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import pathlib
import typing
from typing import Any

import numpy as np
import numpy.typing as npt

from . import _core
from ._checks import scalar, seed as check_seed
from ._io import json_clean, load_npz, save_figure, save_npz, write_csv, write_json
from .config import SystemConfig, resolve
from .errors import ConfigError, SimulationError

CASES = ("parked", "reel_out", "steering", "hover")

Array = npt.NDArray[np.float64]

_DEFAULTS: dict[str, Any] = json.loads(_core.default_sim_options_json())
"""The engine's default options (``SimOptions::default()``): the one source of the defaults."""


@dataclasses.dataclass(frozen=True, kw_only=True)
class SimOptions:
    """Options of one run, mirroring the engine's ``SimOptions`` field for field (defaults
    from the engine; checked by it when the options are made). Change with
    ``dataclasses.replace(options, ...)`` or :meth:`replace`.

    ``heading``, ``winch_speed`` and ``integrator`` are dicts of the controller and
    integrator parameters to change (``None``: the defaults), e.g. ``{"c1": 0.2}`` or
    ``{"rtol": 1e-4}``.
    """

    case: str = _DEFAULTS["case"]
    """``"parked"``, ``"reel_out"`` (or ``"reel-out"``), ``"steering"`` or ``"hover"``."""
    duration: float = _DEFAULTS["duration"]
    """Simulated time [s]."""
    warmup: float = _DEFAULTS["warmup"]
    """Flown before the record starts [s] (winch held, controllers on)."""
    control_rate: float = _DEFAULTS["control_rate"]
    """Control rate [Hz]."""
    output_rate: float = _DEFAULTS["output_rate"]
    """Output rate [Hz], a divisor of the control rate."""
    segments: int | None = _DEFAULTS["segments"]
    """Tether segments (``None``: ``config.tether.segments``)."""
    tether_length: float | None = _DEFAULTS["tether_length"]
    """Initial tether length [m] (``None``: 100 m, the hover case its lift-off length)."""
    reel_speed: float = _DEFAULTS["reel_speed"]
    """Reel-out speed set-point of the reel-out case [m/s] (negative: reel-in)."""
    min_tether_length: float = _DEFAULTS["min_tether_length"]
    """A reel-in stops at this tether length [m]."""
    steering: float = _DEFAULTS["steering"]
    """Constant steering input u_s of the steering case [-]."""
    steering_delay: float = _DEFAULTS["steering_delay"]
    """Heading control before the constant u_s in the steering case [s]."""
    hover_height: float = _DEFAULTS["hover_height"]
    """Height of the KCU in the hover case [m]."""
    heading_command: float = _DEFAULTS["heading_command"]
    """Commanded tangential heading Ψ_t,c of the controlled cases [rad] (0 = zenith)."""
    heading: dict[str, float] | None = None
    """Heading controller parameters to change (``c1``, ``kp``, ``ki``, ``tau``, ...)."""
    winch_speed: dict[str, float] | None = None
    """Winch speed controller parameters to change (``bandwidth`` [1/s])."""
    integrator: dict[str, Any] | None = None
    """Integrator options to change (``method``, ``rtol``, ``atol``, ...)."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "case", _case_name(self.case))
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if f.name in ("case", "heading", "winch_speed", "integrator") or value is None:
                continue
            if f.name == "segments":
                if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
                    raise ConfigError(f"invalid segments = {value!r}: must be an integer", "segments", repr(value), "an integer")
                object.__setattr__(self, "segments", int(value))
                continue
            number = scalar(f.name, value)
            if not math.isfinite(number):  # JSON has no NaN: name it here
                raise ConfigError(f"invalid {f.name} = {number}: must be finite", f.name, repr(number), "finite")
            object.__setattr__(self, f.name, number)
        for name in ("heading", "winch_speed", "integrator"):
            value = getattr(self, name)
            if value is not None and not isinstance(value, dict):
                raise ConfigError(f"invalid {name} = {value!r}: must be a dict", name, repr(value), "a dict of parameters")
        _core.validate_sim_options_json(self.to_json())

    def to_dict(self) -> dict[str, Any]:
        """The options as the engine reads them (``None`` sections left out)."""
        out = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        return {k: (dict(v) if isinstance(v, dict) else v) for k, v in out.items() if not (v is None and k in ("heading", "winch_speed", "integrator"))}

    def to_json(self) -> str:
        """The options as JSON text for the engine."""
        return json.dumps(self.to_dict())

    def replace(self, **changes: Any) -> SimOptions:
        """A copy with some fields changed (checked)."""
        unknown = sorted(set(changes) - {f.name for f in dataclasses.fields(self)})
        if unknown:
            raise ConfigError(f"unknown option {unknown[0]!r}", unknown[0], repr(changes[unknown[0]]), "a SimOptions field")
        return dataclasses.replace(self, **changes)


_SERIES = (
    "t", "elevation", "azimuth", "pitch", "roll", "heading", "heading_reference", "winch_force", "link_force",
    "tether_length", "reel_speed", "winch_torque", "thrust", "wind_speed_at_kite", "apparent_wind_speed", "alpha", "steering",
)
"""The scalar signals of a result, in the order of the CSV and DataFrame columns."""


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
    """wall_time, setup_time [s], real_time_factor, seed, w20, segments, options (a dict),
    config (a SystemConfig), events, and the integrator counters rhs_calls, jacobians,
    factorizations, dense_factorizations (those done by the pivoting dense LU instead of the
    3×3-block one), accepted_steps, rejected_steps."""
    outcome: dict[str, Any] = dataclasses.field(default_factory=lambda: {"status": "completed", "t": math.nan, "reason": ""})
    """Why the run ended: ``status`` (``"completed"``, or the physical end:
    ``"kite_touchdown"``, ``"min_tether_length"``, ``"drum_full"``, ``"battery_empty"``),
    ``t`` [s] (record time) and ``reason`` in words."""

    def point(self, name: str) -> Array:
        """Positions of one point over time, shape (n_t, 3) [m]."""
        if name not in self.point_names:
            raise ConfigError(f"unknown point {name!r}", "name", name, f"one of {self.point_names}")
        return self.positions[:, self.point_names.index(name), :]

    def summary(self) -> dict[str, float | str]:
        """Final values (radians, SI), the case name, how the run ended and its speed (wall
        time and real-time factor include the warm-up, ``duration`` is the recorded span)."""
        return {
            "case": self.case,
            "outcome": str(self.outcome["status"]),
            "outcome_time": float(self.outcome["t"]),
            "outcome_reason": str(self.outcome["reason"]),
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

    def columns(self) -> dict[str, Array]:
        """Every signal as a 1-D column: the scalar signals, then each point's position as
        ``<point>.x``, ``.y``, ``.z`` [m] (W frame)."""
        out = {name: getattr(self, name) for name in _SERIES}
        for i, point in enumerate(self.point_names):
            for j, axis in enumerate("xyz"):
                out[f"{point}.{axis}"] = self.positions[:, i, j]
        return out

    def to_pandas(self) -> Any:
        """The signals as a ``pandas.DataFrame`` indexed by ``t`` [s] (:meth:`columns`);
        pandas is optional: ``pip install pandas``."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("SimulationResult.to_pandas needs pandas: pip install pandas (or kitevtol[test])") from None
        cols = self.columns()
        return pd.DataFrame(cols, index=pd.Index(cols["t"], name="t")).drop(columns="t")

    def metadata_json(self) -> dict[str, Any]:
        """The metadata, the case and the outcome as plain JSON values (config and options
        as dicts; NaN as null)."""
        meta = dict(self.metadata)
        cfg = meta.get("config")
        if isinstance(cfg, SystemConfig):
            meta["config"] = cfg.to_dict()
        meta["events"] = [list(e) for e in meta.get("events", [])]
        data = {"case": self.case, "point_names": list(self.point_names), "outcome": dict(self.outcome), "metadata": meta}
        return typing.cast(dict[str, Any], json_clean(data))

    def save(self, path: str | os.PathLike[str]) -> pathlib.Path:
        """Writes the run to one ``.npz`` file (every array, and the metadata as JSON text);
        :meth:`load` reads it back. Returns the path written."""
        arrays = {name: getattr(self, name) for name in (*_SERIES, "positions")}
        return save_npz(path, arrays, self.metadata_json())

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> SimulationResult:
        """Reads a run written by :meth:`save`."""
        info, arrays = load_npz(path, (*_SERIES, "positions"))
        meta = info["metadata"]
        if isinstance(meta.get("config"), dict):
            meta["config"] = SystemConfig.from_dict(meta["config"])
        meta["events"] = [tuple(e) for e in meta.get("events", [])]
        outcome = {k: (math.nan if v is None else v) for k, v in info["outcome"].items()}
        return cls(case=info["case"], point_names=tuple(info["point_names"]), metadata=meta, outcome=outcome, **arrays)

    def write(self, folder: str | os.PathLike[str], figures: bool = True) -> list[pathlib.Path]:
        """Writes the run into ``folder``: ``series.csv`` (:meth:`columns`, one row per
        sample), ``metadata.json``, ``result.npz`` (:meth:`save`) and, with ``figures``,
        ``simulation.png`` (:func:`kitevtol.plot.simulation`). Returns the paths written."""
        out = pathlib.Path(folder)
        out.mkdir(parents=True, exist_ok=True)
        written = [write_csv(out / "series.csv", self.columns()), write_json(out / "metadata.json", self.metadata_json()), self.save(out / "result.npz")]
        if figures:
            import matplotlib

            matplotlib.use("Agg")
            from .plot import simulation

            written.append(save_figure(simulation(self), out / "simulation.png"))
        return written


def _case_name(case: Any) -> str:
    name = str(case).replace("-", "_")
    if name not in CASES:
        raise ConfigError(f"unknown case {case!r}", "case", str(case), f"one of {CASES}")
    return name


_WIND_OVERRIDES = ("w20", "seed", "turbulence")
"""Keywords of :func:`simulate` that change ``config.wind`` rather than the options."""


def simulate(
    case: str | None = None,
    config: SystemConfig | None = None,
    options: SimOptions | None = None,
    **overrides: Any,
) -> SimulationResult:
    """Runs one case (see the module docstring) of ``config`` (default: the paper's system)
    with ``options`` (default: :class:`SimOptions`), ``case`` and any :class:`SimOptions`
    field given as a keyword overriding them; ``w20``, ``seed`` and ``turbulence`` override
    ``config.wind``. Bad inputs raise ``ConfigError`` naming the field; Ctrl-C raises
    ``KeyboardInterrupt``. A physical end (ground contact, minimal tether length) is the
    result's ``outcome``, not an error."""
    cfg = resolve(config)
    if options is None:
        options = SimOptions()
    elif not isinstance(options, SimOptions):
        raise ConfigError(f"options must be a kitevtol.SimOptions or None, not {type(options).__name__}", "options", type(options).__name__, "a SimOptions or None")
    wind_changes: dict[str, Any] = {}
    if overrides.get("w20") is not None:
        wind_changes["w20"] = scalar("w20", overrides["w20"])
    if overrides.get("seed") is not None:
        wind_changes["seed"] = check_seed(overrides["seed"])
    if overrides.get("turbulence") is not None:
        wind_changes["turbulence"] = bool(overrides["turbulence"])
    if wind_changes:
        cfg = cfg.replace(wind=wind_changes)
    changes = {k: v for k, v in overrides.items() if k not in _WIND_OVERRIDES}
    if case is not None:
        changes["case"] = case
    if changes:
        options = options.replace(**changes)
    raw = _run(cfg, options)
    metadata = dict(raw.pop("metadata"))
    outcome = _outcome(metadata, raw)
    metadata.update(seed=cfg.wind.seed, w20=cfg.wind.w20, turbulence=cfg.wind.turbulence, options=options.to_dict(), config=cfg)
    names = tuple(raw.pop("point_names"))
    return SimulationResult(case=options.case, point_names=names, metadata=metadata, outcome=outcome, **raw)


def _run(cfg: SystemConfig, options: SimOptions) -> dict[str, Any]:
    return typing.cast(dict[str, Any], _core.simulate(cfg.to_json(), options.to_json()))


def _outcome(metadata: dict[str, Any], raw: dict[str, Any]) -> dict[str, Any]:
    """How the run ended: the engine's outcome (``status``, ``t`` [s], ``reason``)."""
    found = dict(metadata.pop("outcome"))
    return {"status": str(found["status"]), "t": float(found["t"]), "reason": str(found["reason"])}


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
