"""Shared fixtures and helpers of the Python tests.

* matplotlib draws with the Agg backend (no display), set before any test imports pyplot;
* :func:`polar_splines`: the SciPy not-a-knot splines through a configuration's polar
  tables, the one copy used by the independent references (``reference_equilibrium.py``,
  ``numpy_plant.py``) and the polar test;
* the ``config`` fixture: a fresh default configuration per test (tests may change it);
* ``steady``: the default system in uniform wind without turbulence (analytic comparisons).
"""

from __future__ import annotations

import os

import matplotlib

matplotlib.use("Agg")
os.environ.setdefault("MPLBACKEND", "Agg")  # for the command-line tests' subprocesses

import pytest  # noqa: E402

import kitevtol  # noqa: E402
from helpers import polar_splines, steady  # noqa: E402,F401


@pytest.fixture
def config() -> kitevtol.SystemConfig:
    """The paper's system, a fresh copy per test."""
    return kitevtol.SystemConfig.default()
