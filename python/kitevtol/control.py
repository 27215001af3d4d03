"""The controllers' design tools (paper section IV, docs/control.md), computed in the Rust
engine: the drone's launch path (eq. 25-30) and the LQR gain of the winch's tether-length
controller (eq. 61-62).

Positions are metres in the W frame (x downwind, z up, y = 0 on the path), angles radians.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from . import _core
from ._checks import finite_array, scalar
from .errors import ConfigError

__all__ = ["LaunchPath", "launch_path", "lqr"]


class LaunchPath:
    """The launch path of eq. 25-30: vertical climb w1 → w2, circle 1 (vertical to
    horizontal), circle 2 (up onto the ray at the path angle through the ground station), the
    line w4 → w5 on that ray (the kite is released at w5), circle 3 over the top back to w6
    above the ground station, and the descent w6 → w1.

    ``waypoints`` (6, 3): w1 … w6; ``centers`` (3, 3): c1 … c3; ``radii`` (3,): r1 … r3;
    ``length``: total length [m]; :meth:`sample` points along it for plots.
    """

    __slots__ = ("_inner",)

    def __init__(self, inner: _core.LaunchPath) -> None:
        self._inner = inner

    @property
    def waypoints(self) -> npt.NDArray[np.float64]:
        """Waypoints w1 … w6, shape (6, 3) [m]."""
        return self._inner.waypoints

    @property
    def centers(self) -> npt.NDArray[np.float64]:
        """Circle centres c1 … c3, shape (3, 3) [m]."""
        return self._inner.centers

    @property
    def radii(self) -> npt.NDArray[np.float64]:
        """Circle radii r1 … r3, shape (3,) [m]."""
        return self._inner.radii

    @property
    def length(self) -> float:
        """Total length of the path [m]."""
        return self._inner.length

    def sample(self, n: int = 500) -> npt.NDArray[np.float64]:
        """``n`` ≥ 2 points, shape (n, 3) [m], equally spaced in arc length from w1 round to w1."""
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 2:
            raise ConfigError(f"invalid n = {n!r}: must be an integer >= 2", "n", repr(n), "an integer >= 2")
        return self._inner.sample(int(n))


def launch_path(initial_height: float, path_angle: float, release_altitude: float) -> LaunchPath:
    """The launch path for the initial vertical height h_i ``initial_height`` [m] (> 0), the
    path angle γ_l ``path_angle`` [rad] (in (0, π/2)) and the release altitude h_r
    ``release_altitude`` [m] (above w4, where the turn onto the path angle ends)."""
    inner = _core.LaunchPath(
        scalar("initial_height", initial_height), scalar("path_angle", path_angle), scalar("release_altitude", release_altitude)
    )
    return LaunchPath(inner)


def _matrix(name: str, value: npt.ArrayLike) -> npt.NDArray[np.float64]:
    arr = finite_array(name, value)
    if arr.ndim != 2:
        raise ConfigError(f"{name} must be a 2-D matrix, not of shape {arr.shape}", name, str(arr.shape), "a 2-D array")
    return np.ascontiguousarray(arr)


def lqr(A: npt.ArrayLike, B: npt.ArrayLike, Q: npt.ArrayLike, R: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """The LQR gain K, shape (m, n), of u = −K x minimising ∫ xᵀQx + uᵀRu dt for ẋ = Ax + Bu.

    ``A`` (n, n), ``B`` (n, m), ``Q`` (n, n) symmetric positive semi-definite, ``R`` (m, m)
    symmetric positive definite, n ≤ 20. K = R⁻¹BᵀX with X the stabilising solution of the
    continuous-time algebraic Riccati equation AᵀX + XA − XBR⁻¹BᵀX + Q = 0, solved in the
    engine (Hamiltonian matrix sign function, refined by Newton–Kleinman steps).
    Bad shapes or matrices raise :class:`~kitevtol.ConfigError` (field ``lqr.a`` … ``lqr.r``,
    or the argument's name for a non-2-D input); a system that is not stabilisable, or with a
    mode on the imaginary axis that Q does not see, raises :class:`~kitevtol.NoSolutionError`.
    """
    return _core.lqr(_matrix("A", A), _matrix("B", B), _matrix("Q", Q), _matrix("R", R))
