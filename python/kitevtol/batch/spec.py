"""A sweep: one scenario, a grid of parameter values, turbulence seeds, fixed options and a
system (docs/batches.md), validated in full before anything runs.

A grid field is a scenario option (``w20``, ``release_altitude``, ``reel_speed``, a
controller parameter as ``heading.kp``, ...; :data:`kitevtol.scenario.OPTION_NAMES`) or a
configuration field as ``section.field`` (``kite.area``, ``drone.thrust_to_weight``, ...).
Its values are a list, or a range: ``{start, stop, step}`` (``stop`` included when it lies on
the step) or ``{start, stop, num}`` (``num`` values evenly spaced, both ends included).
Every grid point goes through the engine's validation (the scenario's options, the
configuration's fields) before the first run, so an unknown field, an empty list, a bad
range or a value out of its allowed range is one :class:`~kitevtol.ConfigError` naming the
field. The sweep sets the turbulence seed itself (``seed`` and ``wind.seed`` are no grid
fields), and the scenario's W20 replaces ``wind.w20`` (a grid over W20 is over ``w20``).
"""

from __future__ import annotations

import dataclasses
import itertools
import json
import math
import os
import tomllib
import typing
from collections.abc import Mapping, Sequence
from typing import Any

from .. import scenario as _scenario
from ..config import SystemConfig, resolve
from ..errors import ConfigError

Value = bool | int | float | str
"""A grid value."""

MAX_SEED = 2**63 - 1
"""Largest seed (TOML's largest integer)."""

_CONFIG_SECTIONS = tuple(f.name for f in dataclasses.fields(SystemConfig))
_RESERVED = {
    "seed": "the sweep sets the turbulence seed of each run (give seeds instead)",
    "wind.seed": "the sweep sets the turbulence seed of each run (give seeds instead)",
    "wind.w20": "the scenario's W20 replaces wind.w20: sweep over w20",
}
_TOML_KEYS = ("scenario", "seeds", "grid", "options", "config")


@dataclasses.dataclass(frozen=True)
class Run:
    """One run of a sweep."""

    params: dict[str, Value]
    """Its grid values, by field, in the grid's order."""
    seed: int
    """Its sweep seed (the turbulence seed derives from it and :attr:`key`)."""
    key: str
    """Its grid values as canonical JSON text (numbers as floats, fields sorted)."""
    config_json: str
    """The system of the run, as the engine reads it."""
    options_json: str
    """The scenario options of the run, as the engine reads them."""

    def job(self, scenario: str) -> tuple[str, str, str, int, str]:
        """The run as ``kitevtol._core.run_batch`` takes it."""
        return (self.config_json, scenario, self.options_json, self.seed, self.key)


def run_key(params: Mapping[str, Any]) -> str:
    """The canonical text of grid values: the same for ``8`` and ``8.0``, whatever the order
    of the fields."""
    plain = {k: float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else v for k, v in params.items()}
    return json.dumps(plain, sort_keys=True)


@dataclasses.dataclass(frozen=True)
class Sweep:
    """A validated sweep (build it with :meth:`make` or :meth:`from_toml`)."""

    scenario: str
    """Canonical scenario name."""
    grid: dict[str, tuple[Value, ...]]
    """Field → its values, in order."""
    seeds: tuple[int, ...]
    """The sweep seeds, each run once per grid point."""
    options: dict[str, Any]
    """Options fixed for every run."""
    config: SystemConfig
    """The system before the grid's configuration fields."""

    @classmethod
    def make(
        cls,
        scenario: str,
        grid: Mapping[str, Any],
        seeds: int | Sequence[int],
        options: Mapping[str, Any] | None = None,
        config: SystemConfig | None = None,
    ) -> Sweep:
        """Checks everything (see the module docstring); ConfigError naming the first bad field."""
        name = _scenario.scenario_name(scenario)
        if not isinstance(grid, Mapping) or not grid:
            raise ConfigError("grid: empty: give at least one field with its values", "grid", repr(grid), "a table of field = values")
        values = {str(field): _values(str(field), spec) for field, spec in grid.items()}
        for field in values:
            _check_field(field)
        if options is not None and not isinstance(options, Mapping):
            raise ConfigError(f"options must be a table of scenario options, not {type(options).__name__}", "options", repr(options), "a table")
        fixed = dict(options or {})
        if "seed" in fixed:
            raise ConfigError(f"options.seed: {_RESERVED['seed']}", "options.seed", repr(fixed["seed"]), "unset")
        for field in values:
            if _has(fixed, field.split(".")):
                raise ConfigError(f"{field} is both a fixed option and a grid field", f"options.{field}", "set twice", "one of the two")
        sweep = cls(name, {k: tuple(v) for k, v in values.items()}, _seeds(seeds), fixed, resolve(config))
        sweep.runs()  # every grid point through the engine's validation
        return sweep

    @classmethod
    def from_toml(cls, path: str | os.PathLike[str]) -> Sweep:
        """A sweep file (docs/batches.md): ``scenario``, ``seeds``, a ``[grid]`` table, and
        optional ``[options]`` and ``[config]`` tables (the configuration's sections, as in
        a system TOML file)."""
        try:
            with open(path, "rb") as fh:
                data = tomllib.load(fh)
        except tomllib.TOMLDecodeError as e:
            raise ConfigError(f"{path}: invalid TOML: {e}", "toml", str(e), "valid TOML") from None
        unknown = sorted(set(data) - set(_TOML_KEYS))
        if unknown:
            raise ConfigError(f"{path}: unknown key {unknown[0]!r}", unknown[0], repr(data[unknown[0]]), f"one of {', '.join(_TOML_KEYS)}")
        for key in ("scenario", "seeds", "grid"):
            if key not in data:
                raise ConfigError(f"{path}: missing {key!r}", key, "missing", "required")
        config = data.get("config", {})
        if not isinstance(config, dict):
            raise ConfigError(f"{path}: [config] must be a table", "config", repr(config), "a table of configuration sections")
        try:
            return cls.make(data["scenario"], data["grid"], data["seeds"], data.get("options"), SystemConfig.default().replace(**config))
        except ConfigError as e:
            raise ConfigError(f"{path}: {e}", e.field, e.value, e.allowed) from None

    def identity(self) -> dict[str, Any]:
        """What makes two sweeps the same sweep (a file of one resumes only the same): the
        scenario, the grid's fields, the fixed options and the system."""
        return {"scenario": self.scenario, "fields": list(self.grid), "options": self.options, "config": self.config.to_dict()}

    def runs(self) -> list[Run]:
        """Every run, grid points in the order of the grid's fields and values (the last
        field fastest), the seeds innermost; each checked by the engine."""
        out: list[Run] = []
        configs: dict[str, str] = {}
        fields = list(self.grid)
        for combo in itertools.product(*self.grid.values()):
            params = dict(zip(fields, combo, strict=True))
            config_changes: dict[str, Any] = {}
            options = json.loads(json.dumps(self.options))
            for field, value in params.items():
                target = config_changes if field.split(".")[0] in _CONFIG_SECTIONS else options
                _nest(target, field.split("."), value)
            key = run_key(params)
            config_key = json.dumps(config_changes, sort_keys=True)
            if config_key not in configs:
                configs[config_key] = self.config.replace(**config_changes).to_json() if config_changes else self.config.to_json()
            options_text = _scenario.options_json(self.scenario, options)[0]
            out.extend(Run(params, seed, key, configs[config_key], options_text) for seed in self.seeds)
        return out


def _has(tree: Mapping[str, Any], path: list[str]) -> bool:
    for part in path:
        if not isinstance(tree, Mapping) or part not in tree:
            return False
        tree = tree[part]
    return True


def _nest(target: dict[str, Any], path: list[str], value: Any) -> None:
    for part in path[:-1]:
        target = target.setdefault(part, {})
    target[path[-1]] = value


def _check_field(field: str) -> None:
    if field in _RESERVED:
        raise ConfigError(f"grid.{field}: {_RESERVED[field]}", field, "in the grid", "another field")
    head = field.split(".")[0]
    if head in _CONFIG_SECTIONS:
        if "." not in field:
            raise ConfigError(f"grid.{field}: a configuration section, not a field (e.g. {head}.<field>)", field, "a section", "section.field")
        return
    if head not in _scenario.OPTION_NAMES:
        options = [name for name in _scenario.OPTION_NAMES if name not in _RESERVED]
        allowed = f"a scenario option ({', '.join(options)}) or section.field of {', '.join(_CONFIG_SECTIONS)}"
        raise ConfigError(f"grid: unknown field {field!r}: {allowed}", field, "unknown", allowed)


def _values(field: str, spec: Any) -> list[Value]:
    """The values of a grid field: a list, or a range table."""
    if isinstance(spec, Mapping):
        values = _range(field, spec)
    elif isinstance(spec, (list, tuple)):
        values = list(spec)
    else:
        raise ConfigError(f"grid.{field}: {spec!r} is neither a list nor a range", field, repr(spec), "a list of values or {start, stop, step|num}")
    if not values:
        raise ConfigError(f"grid.{field}: no values", field, "[]", "at least one value")
    for v in values:
        if not isinstance(v, (bool, int, float, str)) or (isinstance(v, float) and not math.isfinite(v)):
            raise ConfigError(f"grid.{field}: {v!r} is not a finite number, a bool or a string", field, repr(v), "finite numbers, bools or strings")
    if len({run_key({"v": v}) for v in values}) != len(values):
        raise ConfigError(f"grid.{field}: a value is repeated", field, repr(values), "distinct values")
    numbers = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)
    if not numbers and len({type(v) for v in values}) > 1:
        raise ConfigError(f"grid.{field}: values of different kinds {values!r}", field, repr(values), "all numbers, all bools or all strings")
    if numbers and any(isinstance(v, float) for v in values):
        values = [float(v) for v in values]
    return typing.cast(list[Value], values)


def column_type(values: Sequence[Value]) -> str:
    """The pyarrow type (its constructor's name) of a grid field's column."""
    kind = type(values[0])
    return {bool: "bool_", int: "int64", float: "float64"}.get(kind, "string")


def _range(field: str, spec: Mapping[str, Any]) -> list[Value]:
    """``{start, stop, step}`` or ``{start, stop, num}`` as a list of floats."""
    keys = set(spec)
    if keys not in ({"start", "stop", "step"}, {"start", "stop", "num"}):
        raise ConfigError(f"grid.{field}: a range has start, stop and step or num, not {', '.join(sorted(keys))}", field, repr(dict(spec)), "{start, stop, step} or {start, stop, num}")
    bounds = {}
    for k in keys:
        v = spec[k]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ConfigError(f"grid.{field}.{k} = {v!r}: not a finite number", f"{field}.{k}", repr(v), "a finite number")
        bounds[k] = float(v)
    start, stop = bounds["start"], bounds["stop"]
    if stop < start:
        raise ConfigError(f"grid.{field}.stop = {stop:g}: must be >= start ({start:g})", f"{field}.stop", f"{stop:g}", f">= start ({start:g})")
    if "num" in spec:
        num = spec["num"]
        if isinstance(num, bool) or not isinstance(num, int) or not 1 <= num <= 10_000 or (num == 1 and stop != start):
            raise ConfigError(f"grid.{field}.num = {num!r}: must be an integer in [2, 10000] (1 when start = stop)", f"{field}.num", repr(num), "an integer in [2, 10000]")
        return [start + (stop - start) * i / (num - 1) for i in range(num)] if num > 1 else [start]
    step = bounds["step"]
    count = (stop - start) / step if step > 0 else math.inf
    if not count < 10_000:
        raise ConfigError(f"grid.{field}.step = {step:g}: must be > 0 and give at most 10000 values", f"{field}.step", f"{step:g}", "> 0, at most 10000 values")
    n = math.floor(count + 1e-9)
    return [round(start + i * step, 12) for i in range(n + 1)]


def _seeds(seeds: Any) -> tuple[int, ...]:
    """A count (seeds 0 … n-1) or a list of distinct seeds in [0, 2^63 - 1]."""
    if isinstance(seeds, bool):
        raise ConfigError(f"seeds = {seeds!r}: not a count or a list", "seeds", repr(seeds), "a count >= 1 or a list of seeds")
    if isinstance(seeds, int):
        if not 1 <= seeds <= 1_000_000:
            raise ConfigError(f"seeds = {seeds}: the count must be in [1, 1000000]", "seeds", str(seeds), "a count in [1, 1000000]")
        return tuple(range(seeds))
    if not isinstance(seeds, (list, tuple)) or not seeds:
        raise ConfigError(f"seeds = {seeds!r}: not a count or a non-empty list", "seeds", repr(seeds), "a count >= 1 or a list of seeds")
    for s in seeds:
        if isinstance(s, bool) or not isinstance(s, int) or not 0 <= s <= MAX_SEED:
            raise ConfigError(f"seeds: {s!r} is not an integer in [0, 2^63 - 1]", "seeds", repr(s), "integers in [0, 2^63 - 1]")
    if len(set(seeds)) != len(seeds):
        raise ConfigError("seeds: a seed is repeated", "seeds", repr(list(seeds)), "distinct seeds")
    return tuple(int(s) for s in seeds)
