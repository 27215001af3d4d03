"""The paper's launch and landing scenarios (section V, docs/scenarios.md), run to a verdict.

``run(scenario, config=None, seed=None, **overrides)`` runs one scenario in the Rust engine
(``kitevtol._core.run_scenario``, GIL released, Ctrl-C stops it within about 20 ms) and
returns a :class:`ScenarioResult`: named numpy series (SI units, radians, W frame: x
downwind, z up), the phases, the verdict (``success``, ``reason``, ``message``, ``t_end``)
and the metrics. The scenarios:

* ``"assisted-launch"``: the drone lifts off with the kite on its link, tows it along the
  planned path (eq. 25-38) while the winch pays out under length control (eq. 61-63),
  releases it at w5; the kite parks under heading control (eq. 45-60), the drone lands;
* ``"mast-launch"``: the kite on its mast at β_0 is let go when its lift carries its weight
  and climbs on a force-controlled reel-out (eq. 64) to the target altitude, then parks;
* ``"landing"``: the parked kite is reeled in under force control (eq. 64) to the minimal
  tether length.

``-`` and ``_`` are the same in the names. The overrides are the fields of the engine's
``ScenarioOptions`` (:data:`OPTION_NAMES`): ``w20``, ``seed``, ``time_limit``,
``release_altitude``, ``path_angle`` [rad], ``drone_speed``, ``reel_speed``,
``mast_elevation`` [rad], ..., and the controller sections ``heading``, ``winch_speed``,
``winch_force``, ``drone_velocity``, ``path_follower``, ``integrator`` as dicts of the
parameters to change. A name that is no field, a bad value, or a parameter that the scenario
does not use (e.g. ``reel_speed`` for the assisted launch) raises ``ConfigError`` naming the
field before the run starts. A launch that fails physically (a mast launch at W20 = 4 m/s)
is a completed run with a failure verdict, not an exception.

Scenario parameters can also come from TOML (:func:`load_toml`): a ``[scenario]`` table
beside the system configuration's sections (or alone in its own file), with optional
sub-tables per scenario (``[scenario.landing]``) that apply to that scenario only. They are
checked by the same engine validation as the keywords.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import pathlib
import tomllib
import typing
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
import numpy.typing as npt

from . import _core
from ._io import json_clean, load_npz, save_figure, save_npz, write_csv, write_json
from .config import SystemConfig, _checked, resolve
from .errors import ConfigError

Array = npt.NDArray[np.float64]

SCENARIOS: tuple[str, ...] = tuple(_core.scenario_names())
"""The scenario names (``assisted-launch``, ``mast-launch``, ``landing``)."""

DEFAULT_OPTIONS: dict[str, Any] = json.loads(_core.default_scenario_options_json())
"""The engine's default ``ScenarioOptions`` (``None``: the scenario's default)."""

OPTION_NAMES: tuple[str, ...] = tuple(DEFAULT_OPTIONS)
"""Every option a run takes by name (the fields of the engine's ``ScenarioOptions``)."""

SCALARS = (
    "t", "phase", "tether_force", "link_force", "tether_length", "reel_speed", "reel_speed_set_point", "elevation",
    "azimuth", "pitch", "roll", "heading", "heading_reference", "steering", "apparent_wind_speed",
)
"""The 1-D series of a result, in the order of the CSV and DataFrame columns."""

VECTORS = ("kite_position", "drone_position", "drone_velocity", "drone_velocity_reference", "drone_velocity_command", "thrust")
"""The (n_t, 3) series of a result (W frame)."""

_PATH_ARRAYS = ("waypoints", "centers", "radii", "polyline", "origin")


def scenario_name(name: Any) -> str:
    """The canonical name of a scenario (``-`` or ``_``); ConfigError (field ``scenario``)
    for anything else."""
    key = name.replace("_", "-") if isinstance(name, str) else None
    if key not in SCENARIOS:
        raise ConfigError(f"unknown scenario {name!r}: one of {', '.join(SCENARIOS)}", "scenario", repr(name), f"one of {', '.join(SCENARIOS)}")
    return typing.cast(str, key)


@dataclasses.dataclass(frozen=True, eq=False)
class PlannedPath:
    """The planned launch path (eq. 25-30) in the W frame [m]."""

    waypoints: Array
    """w1 … w6, shape (6, 3)."""
    centers: Array
    """Circle centres c1 … c3, shape (3, 3)."""
    radii: Array
    """Radii r1 … r3, shape (3,)."""
    polyline: Array
    """Points equally spaced in arc length from w1 round to w1, shape (n, 3), for plots."""
    origin: Array
    """Where w1 lies (the drone's start), shape (3,)."""
    length: float
    """Total length [m]."""


@dataclasses.dataclass(frozen=True, eq=False)
class ScenarioResult:
    """One scenario run: every signal sampled at the output rate (n_t samples, SI units,
    radians, W frame), the verdict, the phases and the metrics."""

    scenario: str
    t: Array
    """Time [s]."""
    phase: npt.NDArray[np.int64]
    """Index into :attr:`phases` of the phase at each sample."""
    positions: Array
    """All moving points [m], shape (n_t, n_points, 3), order of ``point_names`` (tether
    nodes, KCU, the kite's four points, the drone)."""
    point_names: tuple[str, ...]
    kite_position: Array
    """Kite top B [m], (n_t, 3)."""
    drone_position: Array
    """Drone [m], (n_t, 3)."""
    drone_velocity: Array
    """Drone velocity [m/s], (n_t, 3)."""
    drone_velocity_reference: Array
    """Drone velocity reference v_r of the velocity controller (eq. 39-44) [m/s], (n_t, 3)."""
    drone_velocity_command: Array
    """Path follower's commanded velocity v_c (eq. 31-38) [m/s], (n_t, 3)."""
    thrust: Array
    """Applied thrust vector [N], (n_t, 3)."""
    tether_force: Array
    """Tether force at the winch [N]."""
    link_force: Array
    """Kite-drone link force [N]."""
    tether_length: Array
    reel_speed: Array
    """Reel speed [m/s] (positive: reel-out)."""
    reel_speed_set_point: Array
    """Reel-speed set-point of the winch [m/s]."""
    elevation: Array
    """Elevation β of B [rad]."""
    azimuth: Array
    pitch: Array
    """Pitch Θ_t [rad] (eq. 50)."""
    roll: Array
    heading: Array
    """Tangential heading Ψ_t [rad] (0 = zenith)."""
    heading_reference: Array
    """Heading reference Ψ_t,r [rad]."""
    steering: Array
    """Steering input u_s [-]."""
    apparent_wind_speed: Array
    phases: tuple[tuple[str, float], ...]
    """The phases in order with their start times [s]."""
    success: bool
    """Whether the scenario reached its goal."""
    reason: str
    """``"success"`` or why it failed (``kite_hit_ground``, ``overshoot``, ``time_limit``, ...)."""
    message: str
    """What happened, in words."""
    t_end: float
    """When the run ended [s]."""
    metrics: dict[str, float | None]
    """``release_time``, ``release_altitude``, ``peak_tether_force``, ``peak_link_force``,
    ``max_elevation``, ``saturation_time``, ``drone_energy``, ``battery_energy``,
    ``duration``, ``min_clearance``, ``final_altitude``, ``final_tether_length`` (SI,
    radians; ``None``: did not happen)."""
    parameters: dict[str, float | None]
    """The scenario's parameters with its defaults filled in (``None``: not used)."""
    path: PlannedPath | None
    """The planned path (assisted launch), else ``None``."""
    max_thrust: float
    """The drone's largest total thrust T_max [N] (thrust ∈ [0, T_max], eq. 14-15)."""
    wall_time: float
    """Wall time of the run [s] (set-up excluded)."""
    real_time_factor: float
    """Simulated time / wall time."""
    metadata: dict[str, Any]
    """segments, the integrator counters, options (the complete ``ScenarioOptions`` as a
    dict), config (a SystemConfig), seed."""

    @property
    def altitude(self) -> Array:
        """Altitude of the kite top B [m]."""
        return self.kite_position[:, 2]

    @property
    def thrust_magnitude(self) -> Array:
        """Thrust magnitude [N]."""
        return typing.cast(Array, np.linalg.norm(self.thrust, axis=1))

    @property
    def phase_name(self) -> tuple[str, ...]:
        """The phase name at each sample."""
        return tuple(self.phases[i][0] for i in self.phase)

    def point(self, name: str) -> Array:
        """Positions of one point over time, shape (n_t, 3) [m]."""
        if name not in self.point_names:
            raise ConfigError(f"unknown point {name!r}", "name", name, f"one of {self.point_names}")
        return self.positions[:, self.point_names.index(name), :]

    def summary(self) -> dict[str, Any]:
        """The verdict and the metrics as the command line prints them (JSON values)."""
        return typing.cast(
            dict[str, Any],
            json_clean(
                {
                    "scenario": self.scenario,
                    "success": self.success,
                    "reason": self.reason,
                    "metrics": self.metrics,
                    "phases": [{"name": n, "t": t} for n, t in self.phases],
                    "wall_time": self.wall_time,
                    "real_time_factor": self.real_time_factor,
                }
            ),
        )

    def columns(self) -> dict[str, Array]:
        """Every signal as a 1-D column: the scalar series, each 3-vector as ``<name>.x``,
        ``.y``, ``.z``, and each point's position as ``<point>.x``, ``.y``, ``.z`` [m]."""
        out: dict[str, Array] = {name: getattr(self, name) for name in SCALARS}
        for name in VECTORS:
            for j, axis in enumerate("xyz"):
                out[f"{name}.{axis}"] = getattr(self, name)[:, j]
        for i, point in enumerate(self.point_names):
            for j, axis in enumerate("xyz"):
                out[f"{point}.{axis}"] = self.positions[:, i, j]
        return out

    def to_pandas(self) -> Any:
        """The signals as a ``pandas.DataFrame`` indexed by ``t`` [s] (:meth:`columns`, and
        ``phase_name``); pandas is optional: ``pip install pandas``."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("ScenarioResult.to_pandas needs pandas: pip install pandas (or kitevtol[test])") from None
        cols: dict[str, Any] = dict(self.columns())
        cols["phase_name"] = pd.Categorical(self.phase_name, categories=list(dict.fromkeys(n for n, _ in self.phases)))
        return pd.DataFrame(cols, index=pd.Index(self.t, name="t")).drop(columns="t")

    def metadata_json(self) -> dict[str, Any]:
        """Everything but the arrays as plain JSON values (NaN as null)."""
        meta = dict(self.metadata)
        if isinstance(meta.get("config"), SystemConfig):
            meta["config"] = meta["config"].to_dict()
        data = {
            "scenario": self.scenario,
            "point_names": list(self.point_names),
            "phases": [list(p) for p in self.phases],
            "success": self.success,
            "reason": self.reason,
            "message": self.message,
            "t_end": self.t_end,
            "metrics": self.metrics,
            "parameters": self.parameters,
            "path_length": None if self.path is None else self.path.length,
            "max_thrust": self.max_thrust,
            "wall_time": self.wall_time,
            "real_time_factor": self.real_time_factor,
            "metadata": meta,
        }
        return typing.cast(dict[str, Any], json_clean(data))

    def save(self, path: str | os.PathLike[str]) -> pathlib.Path:
        """Writes the run to one ``.npz`` file (every array, and the rest as JSON text in
        ``metadata``); :meth:`load` reads it back. Returns the path written."""
        arrays: dict[str, Any] = {name: getattr(self, name) for name in (*SCALARS, *VECTORS, "positions")}
        if self.path is not None:
            arrays.update({f"path_{name}": getattr(self.path, name) for name in _PATH_ARRAYS})
        return save_npz(path, arrays, self.metadata_json())

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> ScenarioResult:
        """Reads a run written by :meth:`save`."""
        info, arrays = load_npz(path)
        meta = info["metadata"]
        if isinstance(meta.get("config"), dict):
            meta["config"] = SystemConfig.from_dict(meta["config"])
        planned = None
        if info["path_length"] is not None:
            planned = PlannedPath(length=float(info["path_length"]), **{name: arrays[f"path_{name}"] for name in _PATH_ARRAYS})
        return cls(
            scenario=info["scenario"],
            point_names=tuple(info["point_names"]),
            phases=tuple((str(n), float(t)) for n, t in info["phases"]),
            success=bool(info["success"]),
            reason=info["reason"],
            message=info["message"],
            t_end=float(info["t_end"]),
            metrics=dict(info["metrics"]),
            parameters=dict(info["parameters"]),
            path=planned,
            max_thrust=float(info["max_thrust"]),
            wall_time=float(info["wall_time"]),
            real_time_factor=float(info["real_time_factor"]),
            metadata=meta,
            **{name: arrays[name] for name in (*SCALARS, *VECTORS, "positions")},
        )

    def write(self, folder: str | os.PathLike[str], figures: bool = True, animation: bool = False) -> list[pathlib.Path]:
        """Writes the run into ``folder``: ``series.csv`` (:meth:`columns`, one row per
        sample), ``metadata.json``, ``result.npz`` (:meth:`save`); with ``figures`` the
        standard plots (:data:`kitevtol.plot.scenario.FIGURES`, one PNG each, and
        ``overview.png``); with ``animation`` also ``animation.gif``. Returns the paths."""
        out = pathlib.Path(folder)
        out.mkdir(parents=True, exist_ok=True)
        written = [write_csv(out / "series.csv", self.columns()), write_json(out / "metadata.json", self.metadata_json()), self.save(out / "result.npz")]
        if figures or animation:
            import matplotlib

            matplotlib.use("Agg")
            from .plot import scenario as plots

            if figures:
                for name, draw in plots.FIGURES.items():
                    written.append(save_figure(draw(self), out / f"{name}.png"))
                written.append(save_figure(plots.overview(self), out / "overview.png"))
            if animation:
                written.append(plots.animation(self, out / "animation.gif"))
        return written


def load_toml(path: str | os.PathLike[str], scenario: str | None = None) -> tuple[SystemConfig, dict[str, Any]]:
    """A TOML file as ``(config, options)``: the system configuration's sections (missing
    ones default) and the ``[scenario]`` table's options; with ``scenario``, the sub-table
    of that scenario (``[scenario.landing]`` or ``[scenario.mast_launch]``) is merged over
    the common options and the other scenarios' sub-tables are dropped. A syntax error is a
    ConfigError (field ``"toml"``); the values are checked when the run starts."""
    try:
        with open(path, "rb") as fh:
            data = tomllib.load(fh)
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{path}: invalid TOML: {e}", "toml", str(e), "valid TOML") from None
    table = data.pop("scenario", {})
    if not isinstance(table, dict):
        raise ConfigError(
            f"{path}: scenario = {table!r}: [scenario] is a table of scenario options (w20 = 8.0, …); the scenario itself is chosen by name (kitevtol run NAME, kitevtol.run(name, …))",
            "scenario", repr(table), "a table of scenario options",
        )
    config = SystemConfig.default().replace(**data) if data else SystemConfig.default()
    aliases = {name: {name, name.replace("-", "_")} for name in SCENARIOS}
    common = {k: v for k, v in table.items() if not any(k in a for a in aliases.values())}
    if scenario is not None:
        for key in aliases[scenario_name(scenario)]:
            specific = table.get(key, {})
            if not isinstance(specific, dict):
                raise ConfigError(f"{path}: [scenario.{key}] must be a table", f"scenario.{key}", repr(specific), "a table of scenario options")
            common = _merge(common, specific)
    return config, common


def _merge(base: Mapping[str, Any], changes: Mapping[str, Any]) -> dict[str, Any]:
    """``base`` with ``changes`` over it, nested dicts merged key by key."""
    out = dict(base)
    for key, value in changes.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = _merge(out[key], value)
        else:
            out[key] = value
    return out


def _plain(name: str, value: Any) -> Any:
    """An option value as JSON for the engine: numpy scalars and arrays as Python values,
    non-finite numbers a ConfigError naming the field (JSON cannot carry them)."""
    if isinstance(value, Mapping):
        return {str(k): _plain(f"{name}.{k}", v) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return [_plain(f"{name}[{i}]", v) for i, v in enumerate(value)]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        raise ConfigError(f"invalid {name} = {value}: must be finite", name, repr(value), "a finite number")
    if value is not None and not isinstance(value, (bool, int, float, str)):
        raise ConfigError(f"invalid {name} = {value!r}: not a number", name, repr(value), "a number, or a dict of parameters for a section")
    return value


def options_json(scenario: str, options: Mapping[str, Any]) -> tuple[str, dict[str, Any], dict[str, float | None]]:
    """Checks ``options`` (names and values) for ``scenario`` in the engine; returns them as
    JSON text, complete as a dict, and the scenario's resolved parameters. ConfigError
    naming the first bad field."""
    name = scenario_name(scenario)
    for key in options:
        if key not in OPTION_NAMES:
            raise ConfigError(f"unknown scenario option {key!r}", str(key), repr(options[key]), f"one of {', '.join(OPTION_NAMES)}")
    text = json.dumps(_checked({str(k): _plain(str(k), v) for k, v in options.items()}, ""))
    complete, parameters = _core.validate_scenario_options(name, text)
    return text, json.loads(complete), parameters


def parameters(scenario: str, **overrides: Any) -> dict[str, float | None]:
    """The parameters a run of ``scenario`` with ``overrides`` would use, defaults filled in
    (``None``: the scenario does not use it), checked as :func:`run` checks them."""
    return options_json(scenario, {k: v for k, v in overrides.items() if v is not None})[2]


def run(
    scenario: str,
    config: SystemConfig | str | os.PathLike[str] | None = None,
    seed: int | None = None,
    *,
    options: Mapping[str, Any] | str | os.PathLike[str] | None = None,
    progress: Callable[[float, float], object] | None = None,
    **overrides: Any,
) -> ScenarioResult:
    """Runs ``scenario`` (see the module docstring) on ``config`` (a SystemConfig, a TOML
    file with the system's sections and a ``[scenario]`` table, or ``None``: the paper's
    system) with the turbulence ``seed`` (default: the configuration's).

    Options come from the TOML file's ``[scenario]`` table, then ``options`` (a dict or a
    TOML file), then ``overrides`` by name (:data:`OPTION_NAMES`; ``None`` leaves one
    unset), each over the ones before. ``progress(t, time_limit)`` is called with the
    simulated time about every 20 ms of wall time; an exception it raises stops the run.
    Bad input raises ConfigError naming the field before the run starts."""
    name = scenario_name(scenario)
    merged: dict[str, Any] = {}
    if isinstance(config, (str, os.PathLike)):
        config, merged = load_toml(config, name)
    cfg = resolve(config)
    if isinstance(options, (str, os.PathLike)):
        merged = _merge(merged, load_toml(options, name)[1])
    elif options is not None:
        if not isinstance(options, Mapping):
            raise ConfigError(f"options must be a dict, a TOML path or None, not {type(options).__name__}", "options", type(options).__name__, "a dict, a path or None")
        merged = _merge(merged, options)
    if seed is not None:
        overrides["seed"] = seed
    merged = _merge(merged, {k: v for k, v in overrides.items() if v is not None})
    text, complete, params = options_json(name, merged)
    time_limit = typing.cast(float, params["time_limit"])
    callback = None if progress is None else (lambda t: progress(t, time_limit))
    raw = _core.run_scenario(cfg.to_json(), name, text, callback)
    meta = dict(raw["metadata"])
    verdict = raw["verdict"]
    planned = None
    if raw["path"] is not None:
        p = raw["path"]
        planned = PlannedPath(length=float(p["length"]), **{k: p[k] for k in _PATH_ARRAYS})
    meta.pop("scenario", None)
    wall_time, rtf = float(meta.pop("wall_time")), float(meta.pop("real_time_factor"))
    max_thrust = float(meta.pop("max_thrust"))
    meta.update(options=complete, config=cfg, seed=cfg.wind.seed if complete.get("seed") is None else complete["seed"])
    return ScenarioResult(
        scenario=name,
        point_names=tuple(raw["point_names"]),
        phases=tuple((str(n), float(t)) for n, t in raw["phases"]),
        success=bool(verdict["success"]),
        reason=str(verdict["reason"]),
        message=str(verdict["message"]),
        t_end=float(verdict["t"]),
        metrics=dict(raw["metrics"]),
        parameters=dict(raw["parameters"]),
        path=planned,
        max_thrust=max_thrust,
        wall_time=wall_time,
        real_time_factor=rtf,
        metadata=meta,
        **{k: raw[k] for k in (*SCALARS, *VECTORS, "positions")},
    )
