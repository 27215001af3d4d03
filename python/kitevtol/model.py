"""The coupled plant (kite + KCU + tether + winch + drone + link + ground + mast) of the
paper's section III: its state layout, right-hand side, parked and mast initial states and
sensed outputs. The physics lives in the Rust engine (``crates/kitevtol-core/src/model``);
this is a thin, typed layer over it. SI units, radians, W frame (x downwind, z up).

Example::

    import kitevtol
    from kitevtol.model import Plant
    plant = Plant(kitevtol.SystemConfig.default(), segments=6, wind=(10.0, 0.0, 0.0))
    x0 = plant.parked_state(100.0).state
    dx = plant.rhs(0.0, x0)              # ≈ 0: a static equilibrium
    plant.outputs(0.0, x0)["elevation"]  # rad
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from . import _core
from .config import SystemConfig, resolve

__all__ = ["Plant", "StaticState"]


@dataclasses.dataclass(frozen=True, slots=True)
class StaticState:
    """A solved static state: the state vector and how it was found."""

    state: npt.NDArray[np.float64]
    """State vector (layout: ``Plant.names``), velocities zero."""
    holding_torque: float
    """Drum torque M_c that holds the tether [N m]."""
    residual: float
    """Largest force residual over the free points [N]."""
    iterations: int
    """Solver iterations used."""


class Plant:
    """The plant for ``segments`` tether segments in a uniform ``wind`` [m/s].

    State: positions of all P = n + 5 points, then their velocities, then the drum angle
    θ_w and speed ω_w (dimension 6 P + 2). Points: tether particles 1 … n−1, KCU, nose A,
    top B, right tip C, left tip D, drone. ``names`` lists every component.
    """

    def __init__(
        self,
        config: SystemConfig | None = None,
        segments: int = 6,
        wind: Sequence[float] = (0.0, 0.0, 0.0),
        *,
        aerodynamics: bool = True,
    ) -> None:
        self.config = resolve(config)
        self._plant = _core.Plant(self.config.to_json(), segments, [float(v) for v in wind], aerodynamics)
        self.segments = segments

    @property
    def dim(self) -> int:
        """State dimension."""
        return int(self._plant.dim)

    @property
    def names(self) -> list[str]:
        """Names of the state components in order."""
        return list(self._plant.names)

    def index(self, name: str) -> int:
        """Index of the state component ``name`` (e.g. ``"kcu.z"``, ``"omega_w"``)."""
        return self.names.index(name)

    def set_inputs(self, **inputs: Any) -> None:
        """Sets the inputs (others reset to defaults): ``winch_torque`` [N m] or
        ``winch_speed`` [m/s], ``steering`` u_s ∈ [−1, 1], ``depower`` [rad], ``thrust`` and
        ``disturbance`` [N] (W), ``link_attached``, ``mast_attached``."""
        self._plant.set_inputs(**inputs)

    def rhs(self, t: float, x: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """ẋ = f(t, x) with the current inputs."""
        return self._plant.rhs(float(t), np.ascontiguousarray(x, dtype=np.float64))

    def parked_state(self, tether_length: float) -> StaticState:
        """The kite parked at ``tether_length`` [m] in the wind (full-stiffness equilibrium)."""
        return StaticState(**self._plant.parked_state(float(tether_length)))

    def mast_state(self, tether_length: float, kcu: Sequence[float]) -> StaticState:
        """The kite on a mast with its KCU at ``kcu`` [m] and the tether hanging; the plant
        keeps the mast, which holds the kite while ``mast_attached`` is set."""
        return StaticState(**self._plant.mast_state(float(tether_length), [float(v) for v in kcu]))

    def outputs(self, t: float, x: npt.ArrayLike) -> dict[str, Any]:
        """Sensed outputs: positions, tether and link forces, elevation, azimuth, roll, pitch
        Θ_t and heading Ψ_t (eq. 45-50), apparent wind at B, angles of attack."""
        return dict(self._plant.outputs(float(t), np.ascontiguousarray(x, dtype=np.float64)))

    def mechanical_energy(self, x: npt.ArrayLike) -> float:
        """Kinetic + gravitational + elastic energy [J] (ground, mast and link excluded)."""
        return float(self._plant.mechanical_energy(np.ascontiguousarray(x, dtype=np.float64)))

    def derived(self) -> dict[str, Any]:
        """Derived parameters not in the configuration (drone mass, thrust limit, options)."""
        return dict(self._plant.derived())
