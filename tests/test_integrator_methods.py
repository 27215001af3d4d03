"""The stiff integration methods through ``kitevtol.simulate(..., integrator={"method": ...})``."""

from __future__ import annotations

import numpy as np
import pytest

import kitevtol
from kitevtol import ConfigError

# Rodas4P and Rodas5P are not W-methods: a fresh Jacobian every step (docs/integrators.md);
# ros34pw2+filter is the default method accepting on its filtered error estimate.
SETTINGS = {
    "ros34prw": {"method": "ros34prw"},
    "rodas4p": {"method": "rodas4p", "jacobian_max_age": 1},
    "rodas5p": {"method": "rodas5p", "jacobian_max_age": 1},
    "ros34pw2+filter": {"filter_error": True},
}


@pytest.fixture(scope="module")
def reference() -> kitevtol.SimulationResult:
    """The parked kite in the default turbulent wind over 5 s, ROS34PW2 at rtol = atol = 1e-6."""
    return kitevtol.simulate(case="parked", duration=5.0, integrator={"rtol": 1e-6, "atol": 1e-6})


@pytest.mark.parametrize("setting", list(SETTINGS))
def test_each_rosenbrock_method_agrees_with_a_tight_reference(setting: str, reference: kitevtol.SimulationResult) -> None:
    """At the default tolerance 1e-3 every point stays within 5 mm of the tight reference over
    5 s (the default method's difference over 100 s is 1.1 mm, docs/performance.md)."""
    r = kitevtol.simulate(case="parked", duration=5.0, integrator=SETTINGS[setting])
    assert r.positions.shape == reference.positions.shape
    assert np.max(np.abs(r.positions - reference.positions)) < 5e-3


def test_unknown_method_is_a_config_error_naming_the_field() -> None:
    with pytest.raises(ConfigError, match="method"):
        kitevtol.simulate(case="parked", duration=1.0, integrator={"method": "rodas"})


def test_filter_error_reaches_the_integrator() -> None:
    """The filtered estimate reaches the integrator: over 20 s parked in turbulence it takes
    fewer steps (measured 1 003 against 1 142; 4-14 % fewer on the 100 s runs of
    docs/performance.md). A value that is not a boolean is a ConfigError naming the field."""
    plain = kitevtol.simulate(case="parked", duration=20.0)
    filtered = kitevtol.simulate(case="parked", duration=20.0, integrator={"filter_error": True})
    assert filtered.metadata["accepted_steps"] < plain.metadata["accepted_steps"]
    with pytest.raises(ConfigError, match="filter_error"):
        kitevtol.simulate(case="parked", duration=1.0, integrator={"filter_error": "yes"})
