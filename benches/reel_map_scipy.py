"""reel_map on the 200 × 200 grid of figures 5/6: kitevtol vs a plain SciPy implementation.

The SciPy side is tests/reference_equilibrium.py: per cell, the balance written from the
equations in numpy on a β grid (0.25° steps, vectorised), every sign change refined by
scipy.optimize.brentq. Both solve v_w ∈ [5, 15] m/s × v_ro ∈ [−3, 3] m/s at Θ_t = −7.5°.
Prints wall and CPU (process) time of both, their ratio, and how well the maps agree.
Run: python benches/reel_map_scipy.py [--n 200] [--scipy-rows 200]
(CPU time is the honest number on a shared machine; set RAYON_NUM_THREADS=1 for one core.)
"""

from __future__ import annotations

import argparse
import math
import os
import pathlib
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))
from reference_equilibrium import Reference  # noqa: E402

from kitevtol import analysis  # noqa: E402


def _timed(fn):
    w0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - w0, time.process_time() - c0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=200, help="grid points per axis")
    parser.add_argument("--scipy-rows", type=int, default=200, help="wind rows solved by SciPy (time scaled to all)")
    parser.add_argument("--repeat", type=int, default=20, help="kitevtol repetitions (best kept)")
    args = parser.parse_args()
    winds = np.linspace(5.0, 15.0, args.n)
    reels = np.linspace(-3.0, 3.0, args.n)
    pitch = math.radians(-7.5)

    analysis.reel_map(winds, reels, pitch)  # warm-up
    best = min((_timed(lambda: analysis.reel_map(winds, reels, pitch)) for _ in range(args.repeat)), key=lambda t: t[2])
    emap, k_wall, k_cpu = best

    ref = Reference()
    rows = np.linspace(0, args.n - 1, min(args.scipy_rows, args.n)).round().astype(int)

    def scipy_map():
        beta = np.full((rows.size, args.n), np.nan)
        for i, row in enumerate(rows):
            for j, v_ro in enumerate(reels):
                r = ref.roots(winds[row], v_ro, pitch)
                if r.size:
                    beta[i, j] = r[-1]
        return beta

    s_beta, s_wall, s_cpu = _timed(scipy_map)
    scale = args.n / rows.size
    s_wall, s_cpu = s_wall * scale, s_cpu * scale

    ours = emap.elevation[rows]
    both = ~np.isnan(ours) & ~np.isnan(s_beta)
    mismatch = int(np.sum(np.isnan(ours) != np.isnan(s_beta)))
    print(f"grid {args.n} x {args.n}, RAYON_NUM_THREADS={os.environ.get('RAYON_NUM_THREADS', 'unset')}")
    print(f"kitevtol.analysis.reel_map: wall {k_wall * 1e3:8.2f} ms  cpu {k_cpu * 1e3:8.2f} ms (best of {args.repeat})")
    print(
        f"SciPy brentq per cell     : wall {s_wall * 1e3:8.0f} ms  cpu {s_cpu * 1e3:8.0f} ms"
        + (f" (scaled from {rows.size} rows)" if rows.size < args.n else "")
    )
    print(f"ratio (SciPy / kitevtol)  : wall {s_wall / k_wall:8.0f} x  cpu {s_cpu / k_cpu:8.0f} x")
    print(
        f"agreement: max |Δβ| = {np.max(np.abs(ours[both] - s_beta[both])):.2e} rad over {int(both.sum())} cells, "
        f"{mismatch} cells feasible in only one"
    )


if __name__ == "__main__":
    main()
