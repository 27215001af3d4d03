"""Argument conversion shared by the public functions: every bad value becomes a
:class:`kitevtol.ConfigError` naming the argument (ranges are checked by the engine)."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from .errors import ConfigError


def scalar(name: str, value: Any) -> float:
    """``value`` as a float; ConfigError naming ``name`` if it is not a real number."""
    if isinstance(value, bool):
        raise ConfigError(f"{name} must be a real number, not {value!r}", name, repr(value), "a real number")
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be a real number, not {value!r}", name, repr(value), "a real number") from None


def finite_array(name: str, values: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """``values`` as a float array; ConfigError naming ``name`` unless every entry is finite."""
    try:
        arr = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be numbers, not {values!r}", name, repr(values), "finite numbers") from None
    if not np.all(np.isfinite(arr)):
        bad = arr[~np.isfinite(arr)].ravel()[0]
        raise ConfigError(f"{name} must be finite, got {bad}", name, str(bad), "finite numbers")
    return arr


def seed(value: Any) -> int:
    """A turbulence seed: an integer in [0, 2**64) (booleans are not seeds)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 0 <= int(value) < 2**64:
        raise ConfigError(f"invalid seed = {value!r}", "seed", repr(value), "an integer in [0, 2**64)")
    return int(value)
