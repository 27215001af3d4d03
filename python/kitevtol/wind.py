"""The wind: MIL-F-8785C shear (paper eq. 24), release altitude (paper IV.A.1, Fig. 9) and
Dryden turbulence, all computed in the Rust engine (docs/wind.md).

Heights are metres above ground, speeds m/s, times s. The W frame has x downwind, z up:
the mean wind is ``(U(z), 0, 0)`` and the gusts are u along the mean wind, v crosswind,
w vertical. :class:`WindField` documents how the turbulence is made spatially consistent and
what "airspeed" the Dryden time scale uses for a parked kite or a hovering drone.
"""

from __future__ import annotations


import numpy as np
import numpy.typing as npt

from . import _core
from ._checks import finite_array, scalar, seed as check_seed
from .config import SystemConfig, resolve
from .errors import ConfigError

FOOT = 0.3048
"""One foot [m]."""

def _z0(config: SystemConfig | None) -> float:
    return resolve(config).wind.roughness_length


def shear_speed(h: npt.ArrayLike, w20: float, config: SystemConfig | None = None) -> npt.NDArray[np.float64]:
    """Mean wind U(h) [m/s] at heights ``h`` [m] for the reference wind ``w20`` [m/s] (eq. 24).

    The roughness length, the near-ground treatment (``"hold"`` the 3 ft value, or
    ``"taper"`` linearly to 0 at the ground) and the profile (``"shear"`` or ``"uniform"``)
    come from ``config.wind`` (default: category C, hold). Above 1000 ft the 1000 ft value
    is held. Element-wise over ``h``.
    """
    return _core.wind_shear_speed(resolve(config).to_json(), scalar("w20", w20), finite_array("h", h))


def release_altitude(
    w20: npt.ArrayLike, v_required: float = 8.0, config: SystemConfig | None = None
) -> npt.NDArray[np.float64]:
    """Release altitude h_r [m] where the log law predicts ``v_required`` [m/s] (paper IV.A.1).

    h_r(W20) = z0·exp(ln(20 ft/z0)·v_required/W20); above 1000 ft (304.8 m) this extrapolates
    the log law, as the paper's Fig. 9 does. z0 from ``config`` (default 0.15 ft).
    W20 = 5 m/s gives 115 m with 8.0 m/s and 126 m (the paper's value) with 8.1 m/s.
    """
    return _core.wind_release_altitude(finite_array("w20", w20), scalar("v_required", v_required), _z0(config))


def min_w20(
    h_max: npt.ArrayLike, v_required: float = 8.0, config: SystemConfig | None = None
) -> npt.NDArray[np.float64]:
    """Smallest W20 [m/s] whose release altitude does not exceed ``h_max`` [m] (the inverse of
    :func:`release_altitude`; the paper's 4.76 m/s for 170 m)."""
    return _core.wind_min_w20(finite_array("h_max", h_max), scalar("v_required", v_required), _z0(config))


def turbulence_series(
    w20: float, height: float, speed: float, dt: float, duration: float, seed: int = 0
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Dryden turbulence (MIL-F-8785C low altitude) seen at a fixed ``height`` [m] while moving
    at ``speed`` [m/s] through the frozen field, sampled every ``dt`` [s] for ``duration`` [s].

    Returns ``(t, u, v, w)``, floor(duration/dt) + 1 samples. The exact discretisation of
    docs/wind.md makes variance, spectrum and autocorrelation right for any ``dt``.
    The same ``seed`` gives the same bits on every run. ``speed = 0`` gives a frozen gust.
    """
    return _core.wind_turbulence_series(
        scalar("w20", w20), scalar("height", height), scalar("speed", speed), scalar("dt", dt), scalar("duration", duration), check_seed(seed)
    )


class WindField:
    """Mean shear plus spatially consistent Dryden turbulence, queried at points and times.

    Built from ``config.wind`` for times ``0 <= t <= duration`` [s]; all turbulence is
    generated at construction (seeded, the same bits for any thread count) and queries are
    pure lookups.

    Design (see docs/wind.md): ``levels`` heights spaced geometrically between
    ``level_min`` and ``level_max`` each carry independent unit-variance Dryden processes for
    u, v, w, stored over the frozen-field coordinate s = t − x/V_k (Taylor's hypothesis: the
    field is advected downwind at V_k). A query blends the two levels around z with the
    variance-preserving weights w_a/sqrt(w_a² + w_b²), w_b/sqrt(w_a² + w_b²) and scales by the
    local σ(z). Two bodies at one place and time see one gust; tether particles a few percent
    of their height apart see strongly correlated gusts.

    The Dryden "airspeed" V of each level is the speed relative to the mean air mass of a
    body at rest, i.e. the mean wind: V_k = max(U(h_k), ``speed_floor``)
    (:meth:`level_speeds`). Outside the generated span (:meth:`covers` is False) the gust at
    the end of the record is held; the mean wind stays exact.
    """

    __slots__ = ("_inner",)

    def __init__(self, config: SystemConfig | None = None, duration: float = 600.0) -> None:
        self._inner = _core.WindField(resolve(config).to_json(), scalar("duration", duration))

    def velocity(self, points: npt.ArrayLike, t: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Wind velocity [m/s] in W at ``points`` (shape (3,) or (N, 3)) [m] and times ``t``
        [s] (a scalar or shape (N,)); returns shape (3,) or (N, 3)."""
        p = finite_array("points", points)
        single = p.ndim == 1
        p2 = np.ascontiguousarray(np.atleast_2d(p))
        if p2.ndim != 2 or p2.shape[1] != 3:
            raise ConfigError(f"points must have shape (3,) or (N, 3), not {p.shape}", "points", str(p.shape), "(3,) or (N, 3)")
        try:
            times = np.ascontiguousarray(np.broadcast_to(finite_array("t", t), (p2.shape[0],)))
        except ValueError:
            shape = np.shape(t)
            raise ConfigError(f"t of shape {shape} does not match {p2.shape[0]} points", "t", str(shape), "a scalar or shape (N,)") from None
        out = self._inner.velocity(p2, times)
        return out[0] if single else out

    def level_heights(self) -> npt.NDArray[np.float64]:
        """Heights of the turbulence levels [m]."""
        return np.asarray(self._inner.level_heights())

    def level_speeds(self) -> npt.NDArray[np.float64]:
        """Dryden speed V_k = max(U(h_k), speed_floor) of each level [m/s]."""
        return np.asarray(self._inner.level_speeds())

    def covers(self, point: npt.ArrayLike, t: float) -> bool:
        """Whether ``point`` [m] at ``t`` [s] lies in the generated span (else gusts are held)."""
        p = finite_array("point", point)
        if p.shape != (3,):
            raise ConfigError(f"point must have shape (3,), not {p.shape}", "point", str(p.shape), "(3,)")
        return bool(self._inner.covers(p.tolist(), scalar("t", t)))


# The launch decision is an analysis (kitevtol.analysis); kept here under its old name.
from .analysis import LaunchDecision, launch_decision  # noqa: E402

__all__ = ["FOOT", "LaunchDecision", "WindField", "launch_decision", "min_w20", "release_altitude", "shear_speed", "turbulence_series"]
