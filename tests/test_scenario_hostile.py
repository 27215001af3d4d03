"""Hostile scenario inputs (issue 12, Evidence): thousands of Hypothesis draws over scenario
names and option values, most invalid or extreme, with a short time limit so that each valid
run is quick. Every draw must end in a ConfigError or a verdict: no panic (it would surface
as ``pyo3_runtime.PanicException``), no other exception, no hang (each run within a wall-time
bound), and no NaN or infinity in any result array or metric."""

from __future__ import annotations

import math
import time
from typing import Any

import hypothesis.strategies as st
import numpy as np
from hypothesis import HealthCheck, given, settings
from helpers import must_reach, reached

import kitevtol
from kitevtol import scenario as sc

_EDGES = [0.0, -0.0, -1.0, 1e-300, 5e-324, 1e308, -1e308, 0.05, 2.0, 3.0, 10.0, 20.0, 30.0, 50.0, 85.0, 100.0, 300.0, 500.0, 7200.0]
"""Range edges of the engine's checks and beyond."""

_NUMBER = st.one_of(
    st.sampled_from(_EDGES),
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-600.0, 600.0),
    st.integers(-(2**70), 2**70),
)
_JUNK = st.one_of(st.text(max_size=4), st.booleans(), st.lists(st.integers(0, 3), max_size=2), st.dictionaries(st.text(max_size=2), st.integers(), max_size=1))
_VALUE = st.one_of(_NUMBER, _NUMBER, _NUMBER, _JUNK)

_PLAUSIBLE = {
    "w20": (0.0, 30.0), "release_altitude": (20.0, 500.0), "path_angle": (0.5, 1.5), "drone_speed": (0.0, 10.0),
    "initial_height": (2.0, 50.0), "return_speed": (0.0, 10.0), "reel_speed": (-5.0, 5.0), "parking_altitude": (20.0, 500.0),
    # From 1.5 m: the assisted launch's start fails below (test_scenarios.py, known).
    "min_tether_length": (2.0, 250.0), "mast_elevation": (0.35, 1.5), "mast_tether_length": (1.5, 50.0),
    "tether_force_limit": (1.0, 1e6), "link_force_limit": (1.0, 1e6),
}
"""Each scenario parameter's range about where the engine's checks accept it (its edges
included); a value is drawn from it or from anything (:data:`_VALUE`)."""

_PARAMS = tuple(_PLAUSIBLE)

_VALID_NAMES = st.sampled_from([*sc.SCENARIOS, *(s.replace("-", "_") for s in sc.SCENARIOS)])
_BAD_NAMES = st.one_of(st.sampled_from(["", "Landing", "mast", "assisted-launch ", "take-off"]), st.text(max_size=6), st.integers())

# A valid time limit is at most 0.12 s of simulated time (quick even for the slow tow);
# the invalid ones are refused before any run.
_SHORT = st.floats(0.01, 0.12)
_BAD_TIME_LIMIT = st.one_of(st.sampled_from([0.0, -1.0, math.nan, math.inf, 7200.5, 1e9]), _JUNK)

# Rates: the valid ones from 1 Hz up (a control period longer than the time limit runs past
# it, see test_scenarios.py), the invalid ones anything.
_GOOD_RATE = st.sampled_from([1.0, 2.0, 5.0, 10.0, 20.0])
_RATE = st.one_of(st.sampled_from([1.0, 2.0, 5.0, 10.0, 20.0, 40.0, 100.0]), st.sampled_from([0.0, -20.0, math.nan, math.inf, 3.0, 7.0, 2000.0]), _JUNK)

# Segment counts whose start is known to work, and invalid ones (others: test_scenarios.py).
_SEGMENTS = st.one_of(st.integers(3, 10), st.sampled_from([0, -1, 65, 1000, 2**64]), st.floats(allow_nan=True), _JUNK)

_SECTIONS: dict[str, st.SearchStrategy[Any]] = {
    "heading": st.fixed_dictionaries({}, optional={"c1": _VALUE, "kp": _VALUE, "ki": _VALUE, "tau": _VALUE, "min_apparent_speed": _VALUE, "bogus": _VALUE}),
    "winch_speed": st.fixed_dictionaries({}, optional={"bandwidth": _VALUE}),
    "winch_force": st.fixed_dictionaries({}, optional={"min_lower": _VALUE, "min_upper": _VALUE, "max_lower": _VALUE, "max_upper": _VALUE, "gain": _VALUE, "nominal_speed": _VALUE}),
    "drone_velocity": st.fixed_dictionaries({}, optional={"tau": _VALUE, "kv": st.one_of(st.lists(_NUMBER, max_size=4), _VALUE), "ki": st.lists(_NUMBER, min_size=3, max_size=3), "hedging": st.one_of(st.booleans(), _VALUE)}),
    "path_follower": st.fixed_dictionaries({}, optional={"look_ahead": _VALUE, "switch_distance": _VALUE}),
    # Only integrator settings that cannot make a valid run slow: the default tolerance or
    # looser, few steps (the integrator then fails: a verdict), or invalid ones.
    "integrator": st.fixed_dictionaries(
        {},
        optional={
            "rtol": st.sampled_from([1e-3, 1e-2, 0.0, -1.0, math.nan, 2.0]),
            "method": st.sampled_from(["ros34pw2", "ode45", "", "x"]),
            "max_steps": st.sampled_from([1, 5, 0, -1]),
            "h_min": st.sampled_from([0.0, -1.0, math.nan, 1e-3]),
        },
    ),
}


@st.composite
def _draws(draw: st.DrawFn) -> tuple[Any, dict[str, Any]]:
    # Weighted by hand (one_of draws its branches about evenly): mostly valid names and
    # short time limits, so that a fair share of the draws runs.
    name = draw(_VALID_NAMES if draw(st.integers(0, 9)) < 8 else _BAD_NAMES)
    options: dict[str, Any] = {"time_limit": draw(_SHORT if draw(st.integers(0, 9)) < 8 else _BAD_TIME_LIMIT)}
    for key in _PARAMS:
        if draw(st.integers(0, 99)) < 8:
            lo, hi = _PLAUSIBLE[key]
            options[key] = draw(st.one_of(st.floats(lo, hi), st.sampled_from([lo, hi])) if draw(st.integers(0, 9)) < 7 else _VALUE)
    if draw(st.booleans()):
        options["seed"] = draw(st.integers(0, 2**64 - 1) if draw(st.integers(0, 9)) < 8 else st.one_of(st.integers(-3, 2**65), _JUNK))
    for key, valid, strategy in (("control_rate", _GOOD_RATE, _RATE), ("output_rate", _GOOD_RATE, _RATE), ("segments", st.integers(3, 10), _SEGMENTS)):
        if draw(st.integers(0, 4)) == 0:
            options[key] = draw(valid if draw(st.integers(0, 9)) < 8 else strategy)
    for key, strategy in _SECTIONS.items():
        if draw(st.integers(0, 19)) == 0:
            options[key] = draw(st.one_of(strategy, _JUNK))
    if draw(st.integers(0, 19)) == 0:
        options[draw(st.sampled_from(["bogus", "wind", "duration", "reel-speed"]))] = draw(_VALUE)
    return name, options


_WALL = 60.0
"""Longest wall time of one run [s]: a run past it is a hang (they take < 3 s)."""


@must_reach("config_error", "verdict", "failure_verdict")
@settings(max_examples=2000, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much], database=None, derandomize=True)
@given(_draws())
def test_hostile_scenario_inputs_end_in_a_config_error_or_a_verdict(draw: tuple[Any, dict[str, Any]]) -> None:
    name, options = draw
    start = time.perf_counter()
    try:
        r = kitevtol.run(name, **options)
    except kitevtol.ConfigError as e:
        assert e.field, e  # names what is wrong
        reached("config_error")
        return
    assert time.perf_counter() - start < _WALL
    reached("verdict")
    if not r.success:
        reached("failure_verdict")
    assert r.reason == "success" if r.success else r.reason != "success"
    assert 0.0 <= r.t_end and r.message
    if len(r.t) == 0:  # a run that could not start (no parking equilibrium, ...)
        assert not r.success and r.t_end == 0.0 and "cannot start" in r.message
    for key in (*sc.SCALARS, *sc.VECTORS, "positions"):
        value = getattr(r, key)
        assert len(value) == len(r.t), key
        assert np.all(np.isfinite(value)), key
    for key, value in r.metrics.items():
        assert value is None or math.isfinite(value), key
    assert math.isfinite(r.wall_time) and math.isfinite(r.real_time_factor)
