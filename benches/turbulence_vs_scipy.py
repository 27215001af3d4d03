"""Time to generate 10⁶ Dryden samples (u, v, w) with kitevtol against a NumPy/SciPy
implementation of the same exact discrete filters (scipy.signal.lfilter), and the ratio.

Run: python benches/turbulence_vs_scipy.py   (after `pip install .` or `maturin develop --release`)
"""

from __future__ import annotations

import time

import numpy as np
from scipy import signal

from kitevtol.wind import turbulence_series

W20, H_FT, V, DT, N = 7.717, 100.0, 50.0, 0.01, 1_000_000
FOOT = 0.3048


def scipy_series(seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The exact recursion of docs/wind.md written as transfer functions for lfilter."""
    base = 0.177 + 0.000823 * H_FT
    sigma_w = 0.1 * W20
    sigma_u = sigma_w * base**-0.4
    l_u, l_w = H_FT * base**-1.2 * FOOT, H_FT * FOOT
    rng = np.random.default_rng(seed)
    eta = rng.standard_normal((5, N))
    x = V * DT / l_u
    u = signal.lfilter([sigma_u * np.sqrt(-np.expm1(-2 * x))], [1.0, -np.exp(-x)], eta[0])

    def transverse(length: float, sigma: float, e1: np.ndarray, e2: np.ndarray) -> np.ndarray:
        x = V * DT / length
        f = np.exp(-x) * np.array([[1.0, 0.0], [np.sqrt(2) * x, 1.0]])
        em = np.exp(-2 * x)
        q = np.array([[1 - em, (1 - em * (1 + 2 * x)) / np.sqrt(2)], [0.0, 1 - em * (1 + 2 * x + 2 * x * x)]])
        q[1, 0] = q[0, 1]
        chol = np.linalg.cholesky(q)
        c = sigma * np.array([[np.sqrt(1.5), (1 - np.sqrt(3)) / 2]])
        out = np.zeros(N)
        for i, e in enumerate((e1, e2)):
            num, den = signal.ss2tf(f, chol[:, [i]], c, [[0.0]])
            out += signal.lfilter(num[0], den, e)
        return out

    v = transverse(l_u, sigma_u, eta[1], eta[2])
    w = transverse(l_w, sigma_w, eta[3], eta[4])
    return u, v, w


def best_of(fn, repeats: int = 5) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    duration = (N - 1) * DT
    ours = best_of(lambda: turbulence_series(W20, H_FT * FOOT, V, DT, duration, seed=1))
    theirs = best_of(lambda: scipy_series(1))
    _, u, _, w = turbulence_series(W20, H_FT * FOOT, V, DT, duration, seed=1)
    su, _, sw = scipy_series(1)
    print(f"10^6 samples of (u, v, w), dt = {DT} s, h = {H_FT:g} ft, V = {V:g} m/s")
    print(f"kitevtol turbulence_series : {ours * 1e3:8.1f} ms")
    print(f"numpy + scipy lfilter      : {theirs * 1e3:8.1f} ms")
    print(f"ratio (scipy / kitevtol)   : {theirs / ours:8.2f}")
    print(f"std u: {u.std():.3f} vs {su.std():.3f} m/s; std w: {w.std():.3f} vs {sw.std():.3f} m/s (same filters)")


if __name__ == "__main__":
    main()
