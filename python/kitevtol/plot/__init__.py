"""Figures of the paper, drawn with matplotlib (imported lazily, inside each function).

Every function takes an optional ``ax`` (or creates a figure) and returns the matplotlib
Figure, so scripts and the ``kitevtol`` command can save it.
"""

from __future__ import annotations

from .wind import release_altitude_map, shear_profiles, turbulence_spectra
from .analysis import figure4, figure5, figure6, parking_map_figure, reel_map_figure
from .sim import simulation
