"""An independent NumPy implementation of the plant's right-hand side, written from the model
equations (paper section III, docs/model.md and the documented choices of kitevtol.model).
Used by tests/test_plant_numpy.py (checked against the Rust engine) and benches/realtime.py
(the SciPy comparison)."""

from __future__ import annotations

import math

import numpy as np

import kitevtol
from helpers import polar_splines


class NumpyPlant:
    """ẋ = f(t, x) of the coupled plant in a uniform wind, in plain NumPy."""

    def __init__(self, cfg: kitevtol.SystemConfig, n: int, wind: np.ndarray, derived: dict, aero: bool = True):
        k, t, w, env = cfg.kite, cfg.tether, cfg.winch, cfg.environment
        self.n, self.wind, self.aero = n, np.asarray(wind, float), aero
        self.g, self.rho = env.gravity, env.air_density
        self.ea, self.damp, self.toe = t.stiffness, t.damping, t.toe_strain
        self.mu = t.density * math.pi * t.diameter**2 / 4.0
        self.d_t, self.cd_t = t.diameter, t.drag_coefficient
        self.l_min = 0.1 * n
        # Four-point kite (docs/model.md), body axes: x to the nose, y to C, z towards the KCU.
        hk, hb, wd = k.height, k.bridle_height, k.width
        self.offsets = np.array(
            [[0, 0, 0], [k.nose_offset * wd, 0, -hb], [0, 0, -(hk + hb)], [0, wd / 2, -hb], [0, -wd / 2, -hb]], float
        )
        m, rn, rt = k.mass, k.rel_nose_mass, k.rel_top_mass
        self.kite_masses = [rn * m, rt * (1 - rn) * m, (1 - rt) * (1 - rn) * m / 2, (1 - rt) * (1 - rn) * m / 2]
        self.kcu_mass = k.kcu_mass
        pairs = [(0, 1), (3, 1), (3, 4), (2, 3), (4, 0), (3, 0), (2, 4), (4, 1), (1, 2)]
        self.springs = []
        for a, b in pairs:
            l0 = float(np.linalg.norm(self.offsets[a] - self.offsets[b]))
            self.springs.append((a, b, l0, derived["bridle_stiffness"] / l0, self.damp / l0))
        self.area, self.r_side = k.area, k.side_fraction
        self.a0, self.a0_tip = math.radians(k.alpha_zero_deg), math.radians(k.alpha_zero_tip_deg)
        self.k_s = math.radians(k.max_steering_deg)
        self.cl, self.cd, self.drag_factor = polar_splines(cfg)
        # Winch at the drum (eq. 22): J = I n², ν = c_vf r², limits.
        self.r = w.drum_radius
        self.J = w.motor_inertia * w.gear_ratio**2
        self.nu = w.viscous_friction * w.drum_radius**2
        self.m_max = w.drum_radius * w.max_force
        self.w_max, self.a_max = w.max_speed / w.drum_radius, w.max_acceleration / w.drum_radius
        self.k_w = derived["winch_speed_gain"]
        self.m_drone, self.t_max = derived["drone_mass"], derived["max_thrust"]
        self.cda_drone, self.cda_kcu = derived["drone_drag_area"], derived["kcu_drag_area"]
        self.link = derived["link"]
        self.ground = derived["ground"]

    def rhs(self, x: np.ndarray, inp: dict) -> np.ndarray:
        n = self.n
        P = n + 5
        pos = x[: 3 * P].reshape(P, 3)
        vel = x[3 * P : 6 * P].reshape(P, 3)
        theta, omega = x[6 * P], x[6 * P + 1]
        L = max(self.r * theta, self.l_min) / n
        masses = np.array([self.mu * L] * (n - 1) + [self.kcu_mass + self.mu * L / 2] + self.kite_masses + [self.m_drone])
        F = masses[:, None] * np.array([0.0, 0.0, -self.g])
        # Tether: segment j from point j−1 (origin for j = 0) to j; a rope with a toe of
        # width δ = w L (docs/model.md): k ε²/(2δ) + c ε̇ s(ε/δ) inside with s(r) = r²(3 − 2r),
        # k (ε − δ/2) + c ε̇ beyond.
        k_t, c_t, delta = self.ea / L, self.damp / L, self.toe * L
        winch_tension = 0.0
        for j in range(n):
            pa = pos[j - 1] if j > 0 else np.zeros(3)
            va = vel[j - 1] if j > 0 else np.zeros(3)
            d = pos[j] - pa
            length = np.linalg.norm(d)
            u = d / length
            eps, rate = length - L, u @ (vel[j] - va)
            if eps <= 0:
                T = 0.0
            elif eps < delta:
                r = eps / delta
                T = max(0.5 * k_t * eps * r + c_t * rate * r * r * (3.0 - 2.0 * r), 0.0)
            else:
                T = max(k_t * (eps - 0.5 * delta) + c_t * rate, 0.0)
            half = np.zeros(3)
            if self.aero:
                v_app = self.wind - 0.5 * (va + vel[j])
                vp = v_app - (v_app @ u) * u
                half = 0.25 * self.rho * self.cd_t * self.d_t * length * np.linalg.norm(vp) * vp
            F[j] += half - T * u
            if j > 0:
                F[j - 1] += half + T * u
            else:
                winch_tension = T
        # Kite springs (two-sided); local 0 = KCU … 4 = D.
        k0 = n - 1
        for a, b, l0, ks, cs in self.springs:
            d = pos[k0 + b] - pos[k0 + a]
            length = np.linalg.norm(d)
            u = d / length
            T = ks * (length - l0) + cs * (u @ (vel[k0 + b] - vel[k0 + a]))
            F[k0 + a] += T * u
            F[k0 + b] -= T * u
        B, C, D = pos[k0 + 2], pos[k0 + 3], pos[k0 + 4]
        if self.aero:
            ez = 0.5 * (C + D) - B
            ez /= np.linalg.norm(ez)
            ey = (C - D) / np.linalg.norm(C - D)
            ex = np.cross(ey, ez)
            ex /= np.linalg.norm(ex)
            q, K = 0.5 * self.rho, 1.0 - self.r_side
            us = min(max(inp["steering"], -1.0), 1.0) * self.k_s

            def wrap(a: float) -> float:
                return a - 2 * math.pi if a > math.pi else (a + 2 * math.pi if a <= -math.pi else a)

            def unit(v: np.ndarray) -> np.ndarray:
                nv = np.linalg.norm(v)
                return v / nv if nv > 1e-12 else np.zeros(3)

            va = self.wind - vel[k0 + 2]
            alpha = wrap(math.atan2(-(va @ ez), -(va @ ex)) + self.a0 - inp["depower"])
            vxz2 = (va @ ex) ** 2 + (va @ ez) ** 2
            F[k0 + 2] += unit(np.cross(va, ey)) * q * vxz2 * self.area * float(self.cl(alpha))
            F[k0 + 2] += va * q * K * np.linalg.norm(va) * self.area * self.drag_factor * float(self.cd(alpha))
            for idx, sign in ((3, 1.0), (4, -1.0)):
                va = self.wind - vel[k0 + idx]
                alpha = wrap(math.atan2(sign * (va @ ey), -(va @ ex)) + self.a0_tip + sign * us)
                vxy2 = (va @ ex) ** 2 + (va @ ey) ** 2
                a_side = self.r_side * self.area
                F[k0 + idx] += sign * unit(np.cross(va, ez)) * q * vxy2 * a_side * float(self.cl(alpha))
                F[k0 + idx] += va * q * K * np.linalg.norm(va) * a_side * self.drag_factor * float(self.cd(alpha))
            va = self.wind - vel[k0]
            F[k0] += 0.5 * self.rho * self.cda_kcu * np.linalg.norm(va) * va
        # Drone (eq. 11-15) and link (eq. 16-19, our reading of μ).
        d_i = n + 4
        thrust = np.asarray(inp["thrust"], float)
        tn = np.linalg.norm(thrust)
        if tn > self.t_max:
            thrust = thrust * self.t_max / tn
        F[d_i] += thrust + np.asarray(inp["disturbance"], float)
        if self.aero:
            va = self.wind - vel[d_i]
            F[d_i] += 0.5 * self.rho * self.cda_drone * np.linalg.norm(va) * va
        if inp["link_attached"]:
            ls, kl, dl, delta = self.link
            dvec = pos[d_i] - B
            e = np.linalg.norm(dvec)
            if e > ls:
                tkd = dvec / e
                mu = min((e - ls) / delta, 1.0)
                f = max(mu * (kl * (e - ls) + dl * (tkd @ (vel[d_i] - vel[k0 + 2]))), 0.0)
                F[k0 + 2] += f * tkd
                F[d_i] -= f * tkd
        # Ground, per unit mass.
        kg, cg, mug, veps = self.ground
        for i in range(P):
            if pos[i, 2] < 0:
                N = masses[i] * max(-kg * pos[i, 2] - cg * vel[i, 2], 0.0)
                vh = vel[i, :2]
                F[i, :2] += -mug * N * vh / math.sqrt(vh @ vh + veps**2)
                F[i, 2] += N
        acc = F / masses[:, None]
        # Winch.
        if inp.get("winch_torque") is not None:
            Mc = inp["winch_torque"]
        else:
            target = min(max(inp["winch_speed"] / self.r, -self.w_max), self.w_max)
            acc_cmd = min(max(self.k_w * (target - omega), -self.a_max), self.a_max)
            Mc = self.J * acc_cmd + self.nu * omega - self.r * winch_tension
        Mc = min(max(Mc, -self.m_max), self.m_max)
        domega = (self.r * winch_tension - self.nu * omega + Mc) / self.J
        return np.concatenate([vel.ravel(), acc.ravel(), [omega, domega]])
