"""An independent reference of the steady-state equilibria (paper eq. 1-8) in numpy + SciPy.

Written from the vector form of the equations, parametrised by the elevation β (the engine
parametrises by α with a closed-form β(α)): v_a = (v_w, 0, 0) − v_ro (cos β, 0, sin β),
λ_a = atan2(−v_a,z, v_a,x) (signed), α = π/2 − λ_a − β + Θ_t, D ∥ v_a, L = v_a turned +90°
towards z, F = L + D + (0, 0, −m g), moment balance F_x sin β − F_z cos β = 0 with the tether
pulling (F·e_r > 0), α within the configured range and v_a blowing downwind. Roots: sign
changes on a uniform β grid, refined by :func:`scipy.optimize.brentq`. Used by the tests and
by ``benches/reel_map_scipy.py``.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

import kitevtol
from helpers import polar_splines


class Reference:
    """The point kite of a :class:`kitevtol.SystemConfig`, solved with numpy and SciPy."""

    def __init__(self, config: kitevtol.SystemConfig | None = None, n_beta: int = 721) -> None:
        cfg = config or kitevtol.SystemConfig.default()
        self.cl, self.cd, self.drag_factor = polar_splines(cfg)
        self.mass = cfg.kite.mass + cfg.kite.kcu_mass
        self.area = cfg.kite.area
        self.rho = cfg.environment.air_density
        self.g = cfg.environment.gravity
        self.alpha_min = math.radians(cfg.launch.alpha_min_deg)
        self.alpha_max = math.radians(cfg.launch.alpha_max_deg)
        self.beta = np.linspace(0.0, math.pi, n_beta)

    def balance(self, beta, v_w: float, v_ro: float, pitch: float):
        """(R / F_ref, α, T, v_a,x) at elevations ``beta`` (array or scalar)."""
        beta = np.asarray(beta, dtype=float)
        vax = v_w - v_ro * np.cos(beta)
        vaz = -v_ro * np.sin(beta)
        va = np.hypot(vax, vaz)
        alpha = math.pi / 2 - np.arctan2(-vaz, vax) - beta + pitch
        q = 0.5 * self.rho * self.area * va**2
        cl, cd = self.cl(alpha), self.drag_factor * self.cd(alpha)
        ex, ez = vax / va, vaz / va
        fx = q * (cl * -ez + cd * ex)
        fz = q * (cl * ex + cd * ez) - self.mass * self.g
        f_ref = 0.5 * self.rho * self.area * (v_w + abs(v_ro)) ** 2 + self.mass * self.g
        return (fx * np.sin(beta) - fz * np.cos(beta)) / f_ref, alpha, fx * np.cos(beta) + fz * np.sin(beta), vax

    def roots(self, v_w: float, v_ro: float = 0.0, pitch: float = 0.0) -> np.ndarray:
        """All equilibrium elevations found on the β grid, sorted."""
        r, alpha, t, vax = self.balance(self.beta, v_w, v_ro, pitch)
        ok = (alpha >= self.alpha_min) & (alpha <= self.alpha_max) & (t > 0) & (vax > 0)
        idx = np.nonzero(ok[:-1] & ok[1:] & (r[:-1] * r[1:] < 0))[0]
        out = [
            brentq(lambda b: float(self.balance(b, v_w, v_ro, pitch)[0]), self.beta[i], self.beta[i + 1], xtol=1e-14)
            for i in idx
        ]
        return np.array(sorted(out))

    def min_wind_speed(self, pitch: float = 0.0, v_ro: float = 0.0, lo: float = 1.0, hi: float = 20.0) -> float:
        """Lowest feasible wind by bisection on ``roots`` (grid-limited near the tangency)."""
        assert self.roots(hi, v_ro, pitch).size and not self.roots(lo, v_ro, pitch).size
        while hi - lo > 1e-7:
            mid = 0.5 * (lo + hi)
            if self.roots(mid, v_ro, pitch).size:
                hi = mid
            else:
                lo = mid
        return hi
