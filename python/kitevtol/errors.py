"""Exceptions of kitevtol, one class per kind of engine error, all rooted at KitevtolError.

They are defined in the compiled engine (``kitevtol._core``) so that Rust raises them
directly; this module re-exports them:

* :class:`KitevtolError`: the base of every error kitevtol raises on purpose;
* :class:`ConfigError` (also a ``ValueError``): an input outside its allowed range or of the
  wrong form, with ``field`` (dotted path, e.g. ``"kite.area"``), ``value`` (as text) and
  ``allowed`` (the allowed range or form);
* :class:`NoSolutionError`: a well-posed problem without a solution (e.g. drone sizing eq. 9
  without a fixed point);
* :class:`SimulationError`: a run that diverged or broke an invariant, with ``t`` [s] and
  ``reason``;
* :class:`IoError`: reading or writing a file or a format failed.

Ctrl-C during a long engine call raises the usual ``KeyboardInterrupt``.
"""

from __future__ import annotations

from ._core import ConfigError, IoError, KitevtolError, NoSolutionError, SimulationError

__all__ = ["ConfigError", "IoError", "KitevtolError", "NoSolutionError", "SimulationError"]
