"""Test helpers shared by the tests and the benches (one copy each): the polar splines of
the independent references and the steady-wind configuration."""

from __future__ import annotations

import collections
import functools
from collections.abc import Callable
from typing import Any

import hypothesis
import numpy as np
from scipy.interpolate import CubicSpline

import kitevtol


def polar_splines(config: kitevtol.SystemConfig | None = None) -> tuple[CubicSpline, CubicSpline, float]:
    """``(C_L(α), C_D(α), drag_factor)`` of the configuration's polar: SciPy not-a-knot cubic
    splines through the tables (angles converted to radians; C_D without the drag factor)."""
    p = (config or kitevtol.SystemConfig.default()).kite.polar
    cl = CubicSpline(np.radians(p.alpha_cl_deg), p.cl_values, bc_type="not-a-knot")
    cd = CubicSpline(np.radians(p.alpha_cd_deg), p.cd_values, bc_type="not-a-knot")
    return cl, cd, p.drag_factor


def steady(v_w: float) -> kitevtol.SystemConfig:
    """The default system in a uniform wind ``v_w`` [m/s] without turbulence."""
    return kitevtol.SystemConfig.default().replace(wind={"w20": v_w, "profile": "uniform", "turbulence": False})


_REACHED: collections.Counter[str] = collections.Counter()


def reached(label: str) -> None:
    """Marks that a Hypothesis draw reached the check ``label`` (see :func:`must_reach`)."""
    _REACHED[label] += 1
    hypothesis.event(label)


def must_reach(*labels: str) -> Callable[[Callable[..., None]], Callable[..., None]]:
    """Wraps a ``@given`` test so that it fails unless some draw reached each ``labels``
    check (:func:`reached`): a property test whose every draw was turned away (an error
    accepted, an empty result) asserted nothing and must not pass."""

    def decorate(test: Callable[..., None]) -> Callable[..., None]:
        @functools.wraps(test)
        def run(*args: Any, **kwargs: Any) -> None:
            _REACHED.clear()
            test(*args, **kwargs)
            missing = [label for label in labels if _REACHED[label] == 0]
            assert not missing, f"no draw reached {missing}: the test checked nothing"

        return run

    return decorate
