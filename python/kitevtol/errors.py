"""Exceptions of kitevtol, one class per kind of engine error, all rooted at KitevtolError."""

from __future__ import annotations


class KitevtolError(Exception):
    """Base class of every error kitevtol raises on purpose."""


class ConfigError(KitevtolError, ValueError):
    """An input outside its allowed range or of the wrong form.

    Attributes: ``field`` (dotted path, e.g. ``"kite.area"``), ``value`` (as text) and
    ``allowed`` (the allowed range or form).
    """

    def __init__(self, message: str, field: str = "", value: str = "", allowed: str = "") -> None:
        super().__init__(message)
        self.field = field
        self.value = value
        self.allowed = allowed


class NoSolutionError(KitevtolError):
    """A well-posed problem without a solution (e.g. drone sizing eq. 9 has no fixed point)."""


class SimulationError(KitevtolError):
    """A simulation that diverged or broke an invariant; ``t`` is when [s], ``reason`` why."""

    def __init__(self, message: str, t: float = float("nan"), reason: str = "") -> None:
        super().__init__(message)
        self.t = t
        self.reason = reason
