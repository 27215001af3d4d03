"""The system configuration, as plain dataclasses.

The defaults, the validation and the TOML format live in the Rust engine, so that Rust and
Python users share one definition: ``SystemConfig.default()`` asks the engine for the
paper's system, ``validate()`` sends the whole configuration to the engine, which checks
every field and raises :class:`kitevtol.ConfigError` naming the first bad one. Change fields
by attribute assignment (``cfg.kite.area = 12.0``; unknown names raise ``AttributeError``)
or with ``cfg.replace(...)``. SI units everywhere; fields ending in ``_deg`` are degrees.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math
import os
import typing
from typing import Any

import numpy as np
import numpy.typing as npt

from . import _core
from ._checks import finite_array
from .errors import ConfigError


class _Section:
    """Conversion shared by every section: nested dicts in, nested dicts out."""

    __slots__ = ()

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Any:
        """Builds the section from a complete dict, as the engine returns it."""
        hints = typing.get_type_hints(cls)
        kwargs = {}
        for f in dataclasses.fields(cls):  # type: ignore[arg-type]
            value = data[f.name]
            sub = hints[f.name]
            kwargs[f.name] = sub.from_dict(value) if isinstance(sub, type) and issubclass(sub, _Section) else value
        return cls(**kwargs)

    def to_dict(self) -> dict[str, Any]:
        """The section as a dict of plain Python values."""
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            value = getattr(self, f.name)
            if isinstance(value, _Section):
                out[f.name] = value.to_dict()
            elif isinstance(value, np.ndarray):
                out[f.name] = value.tolist()
            elif isinstance(value, (list, tuple)):
                out[f.name] = [float(v) for v in value]
            elif isinstance(value, np.generic):
                out[f.name] = value.item()
            else:
                out[f.name] = value
        return out

    def replace(self, **changes: Any) -> Any:
        """A copy with some fields changed; a dict value updates a nested section field-wise."""
        new = copy.deepcopy(self)
        for name, value in changes.items():
            if not hasattr(new, name):
                raise ConfigError(f"unknown field {name!r} of {type(self).__name__}", name, repr(value), "a field name")
            current = getattr(new, name)
            if isinstance(current, _Section) and isinstance(value, dict):
                value = current.replace(**value)
            setattr(new, name, value)
        return new


@dataclasses.dataclass(slots=True)
class PolarConfig(_Section):
    """Lift and drag tables of the kite (angles in degrees) and the drag factor."""

    alpha_cl_deg: list[float]
    cl_values: list[float]
    alpha_cd_deg: list[float]
    cd_values: list[float]
    drag_factor: float

    def cl(self, alpha: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Lift coefficient at angles of attack ``alpha`` [rad] (not-a-knot cubic spline;
        outside the table the end cubics are extrapolated)."""
        return self._eval("cl", alpha)

    def cd(self, alpha: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Drag coefficient at angles of attack ``alpha`` [rad], drag factor applied."""
        return self._eval("cd", alpha)

    def _eval(self, kind: str, alpha: npt.ArrayLike) -> npt.NDArray[np.float64]:
        return _core.polar_eval(json.dumps(_checked(self.to_dict(), "kite.polar")), kind, finite_array("alpha", alpha))


@dataclasses.dataclass(slots=True)
class KiteConfig(_Section):
    """The HYDRA kite and its KCU (docs/model.md); masses in kg, lengths in m."""

    area: float
    mass: float
    kcu_mass: float
    height: float
    bridle_height: float
    width: float
    nose_offset: float
    rel_nose_mass: float
    rel_top_mass: float
    side_fraction: float
    alpha_zero_deg: float
    alpha_zero_tip_deg: float
    max_steering_deg: float
    polar: PolarConfig

    @property
    def total_mass(self) -> float:
        """Kite plus KCU mass m [kg] (the paper's m_k)."""
        return self.mass + self.kcu_mass


@dataclasses.dataclass(slots=True)
class TetherConfig(_Section):
    """The tether: diameter [m], density [kg/m³], EA [N], damping per length [N s], c_d, segments."""

    diameter: float
    density: float
    stiffness: float
    damping: float
    drag_coefficient: float
    segments: int


@dataclasses.dataclass(slots=True)
class WinchConfig(_Section):
    """The ground-station winch, motor side as published (drum side: docs/model.md)."""

    drum_radius: float
    gear_ratio: float
    motor_inertia: float
    viscous_friction: float
    max_force: float
    max_speed: float
    max_acceleration: float


@dataclasses.dataclass(slots=True)
class DroneConfig(_Section):
    """Sizing inputs of the multicopter (paper Tables 1-2); flight_time in s."""

    energy_density_wh_per_kg: float
    tether_mass: float
    rotor_area: float
    motor_mass_per_kw: float
    frame_mass: float
    thrust_to_weight: float
    efficiency: float
    flight_time: float


@dataclasses.dataclass(slots=True)
class WindConfig(_Section):
    """The wind (see ``kitevtol.wind``): mean profile and Dryden turbulence.

    W20 [m/s] at 20 ft, direction [deg], roughness z0 [m], shear below 3 ft (``"hold"`` or
    ``"taper"``), profile (``"shear"`` or ``"uniform"``), turbulence on/off, intensity scale,
    seed, height levels (count, lowest and highest [m]), resolution (scale lengths L_w per
    stored sample), speed floor of the Dryden "airspeed" [m/s], up/downwind extent [m].
    """

    w20: float
    direction_deg: float
    roughness_length: float
    near_ground: str
    profile: str
    turbulence: bool
    intensity_scale: float
    seed: int
    levels: int
    level_min: float
    level_max: float
    resolution: float
    speed_floor: float
    upwind_extent: float
    downwind_extent: float


@dataclasses.dataclass(slots=True)
class EnvironmentConfig(_Section):
    """Air density [kg/m³] and gravity [m/s²]."""

    air_density: float
    gravity: float


@dataclasses.dataclass(slots=True)
class LaunchConfig(_Section):
    """Launch/landing decision: thresholds [m/s], altitudes [m], times [s], angles [deg]."""

    w20_mast_min: float
    v_required: float
    release_altitude_min: float
    max_launch_time: float
    launch_speed: float
    path_angle_deg: float
    alpha_min_deg: float
    alpha_max_deg: float


@dataclasses.dataclass(slots=True)
class SystemConfig(_Section):
    """The whole system of the paper: kite, tether, winch, drone, wind, environment, launch."""

    kite: KiteConfig
    tether: TetherConfig
    winch: WinchConfig
    drone: DroneConfig
    wind: WindConfig
    environment: EnvironmentConfig
    launch: LaunchConfig

    @classmethod
    def default(cls) -> SystemConfig:
        """The paper's system (HYDRA kite, TU Delft winch, Tables 1-2 drone)."""
        return cls.from_dict(json.loads(_core.default_config_json()))

    def to_json(self) -> str:
        """The configuration as JSON text (the form the engine reads); a non-finite number
        raises ConfigError naming its field (JSON cannot carry it to the engine's check)."""
        return json.dumps(_checked(self.to_dict(), ""))

    def validate(self) -> SystemConfig:
        """Checks every field in the engine; raises ConfigError naming the first bad one."""
        _core.validate_config_json(self.to_json())
        return self

    @classmethod
    def from_toml(cls, path: str | os.PathLike[str]) -> SystemConfig:
        """Reads and validates a TOML file; missing fields take their defaults."""
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
        return cls.from_dict(json.loads(_core.config_from_toml(text)))

    def to_toml(self, path: str | os.PathLike[str]) -> None:
        """Validates the configuration and writes it as a TOML file."""
        text = _core.config_to_toml(self.to_json())
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(text)


def _checked(data: dict[str, Any], path: str) -> dict[str, Any]:
    """``data`` unchanged if every float in it is finite; else ConfigError naming the field."""
    for key, value in data.items():
        field = f"{path}.{key}" if path else key
        if isinstance(value, dict):
            _checked(value, field)
        values = value if isinstance(value, list) else [value]
        for i, v in enumerate(values):
            if isinstance(v, float) and not math.isfinite(v):
                name = f"{field}[{i}]" if isinstance(value, list) else field
                raise ConfigError(f"invalid {name} = {v}: must be finite", name, str(v), "a finite number")
    return data


def resolve(config: SystemConfig | None) -> SystemConfig:
    """The given configuration, or the default one when ``None``."""
    if config is None:
        return SystemConfig.default()
    if not isinstance(config, SystemConfig):
        raise ConfigError(
            f"config must be a kitevtol.SystemConfig or None, not {type(config).__name__}",
            "config",
            type(config).__name__,
            "a SystemConfig or None",
        )
    return config
