"""kitevtol: vertical take-off and landing of flexible-wing kite power systems.

A Rust engine (``kitevtol._core``) with a Python layer for configuration, analysis and
plots, implementing Rapp and Schmehl, "Vertical Takeoff and Landing of Flexible Wing Kite
Power Systems", J. Guidance, Control, and Dynamics 41(11), 2018. SI units and radians
throughout the API.
"""

from __future__ import annotations

from . import _core, analysis, model, wind
from .sim import SimOptions, SimulationResult, simulate
from .scenario import PlannedPath, ScenarioResult, run
from .config import (
    DroneConfig,
    EnvironmentConfig,
    KiteConfig,
    LaunchConfig,
    PolarConfig,
    SystemConfig,
    TetherConfig,
    WinchConfig,
    WindConfig,
)
from .errors import ConfigError, IoError, KitevtolError, NoSolutionError, SimulationError

__version__: str = _core.__version__

__all__ = [
    "ConfigError",
    "DroneConfig",
    "EnvironmentConfig",
    "IoError",
    "KiteConfig",
    "KitevtolError",
    "LaunchConfig",
    "NoSolutionError",
    "PlannedPath",
    "PolarConfig",
    "SimOptions",
    "SimulationError",
    "ScenarioResult",
    "SimulationResult",
    "SystemConfig",
    "TetherConfig",
    "WinchConfig",
    "WindConfig",
    "__version__",
    "run",
    "simulate",
]
