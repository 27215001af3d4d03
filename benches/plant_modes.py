"""Eigenmodes of the parked plant: why a turbulent run needs ~3 steps per 20 Hz sample.

Linearises the Rust right-hand side (central differences) at the parked state of a 100 m
tether, 6 segments, in a uniform 10 m/s wind (not the benches' shear and gusts), and prints
every mode (one of each complex pair; the three rigid-body zeros left out, the growing heading
mode included): eigenvalue λ [1/s] (damped frequency Im λ/2π, natural |λ|/2π), |λ|, damping
ratio ζ = −Re λ/|λ|, and the three points with the largest velocity share. Points: 0-4 tether particles, 5 KCU, 6-9 kite A-D, 10 drone.

Run: python benches/plant_modes.py
"""

import numpy as np

import kitevtol
from kitevtol.model import Plant

POINTS = ["p1", "p2", "p3", "p4", "p5", "KCU", "A", "B", "C", "D", "drone"]


def jacobian(plant, x):
    """Central differences of the RHS, step 1e-6·max(|x_j|, 1)."""
    n = len(x)
    jac = np.zeros((n, n))
    for j in range(n):
        h = 1e-6 * max(1.0, abs(x[j]))
        xp, xm = x.copy(), x.copy()
        xp[j] += h
        xm[j] -= h
        jac[:, j] = (plant.rhs(0.0, xp) - plant.rhs(0.0, xm)) / (2 * h)
    return jac


def main():
    plant = Plant(kitevtol.SystemConfig.default(), segments=6, wind=(10.0, 0.0, 0.0))
    x = np.asarray(plant.parked_state(100.0).state, float)
    n_pos = 3 * len(POINTS)
    eig, vec = np.linalg.eig(jacobian(plant, x))
    print(f"{'Re λ':>10} {'Im λ':>10} {'|λ|':>9} {'ζ':>6}  largest velocity share")
    for k in np.argsort(np.abs(eig)):
        lam = eig[k]
        if lam.imag < 0 or abs(lam) < 1e-6:
            continue
        v = np.abs(vec[n_pos : 2 * n_pos, k]).reshape(-1, 3)
        share = np.linalg.norm(v, axis=1)
        top = ", ".join(POINTS[i] for i in np.argsort(-share)[:3])
        print(f"{lam.real:10.2f} {lam.imag:10.2f} {abs(lam):9.2f} {-lam.real / abs(lam):6.3f}  {top}")


if __name__ == "__main__":
    main()
