"""Integrator steps against the resolution of the frozen turbulence field.

The parked kite and the reel-out at 1 m/s of `benches/realtime.py` (default system and wind,
W20 = 8 m/s, 6 segments, 100 s, 20 Hz control, one thread), with `wind.resolution` (field
samples per Dryden scale length, docs/wind.md) set to each value given; the default is 0.02.
A finer field resolves more of the Dryden spectrum's high frequencies, a coarser one cuts
them off: the count of steps the error control asks for follows what the kite is shaken by.
This changes the wind model, not the integrator, so it is not a point of the work-precision
diagrams (their reference would change with it).

    python benches/wind_resolution.py [--resolution 0.005 0.01 0.02 0.04 0.08] [--markdown]

Prints, per case and resolution: steps per 20 Hz sample, RHS calls, Jacobians, LUs, the
wall time of the loop (best of `--repeat`) and the real-time factor. Each resolution draws
its own realisation of the field (the same seed, other samples), so the counts also carry
the run-to-run spread of one 100 s realisation.
"""

from __future__ import annotations

import argparse
import dataclasses
import os

os.environ.setdefault("RAYON_NUM_THREADS", "1")

import kitevtol  # noqa: E402
from kitevtol import SystemConfig  # noqa: E402

CASES = ("parked", "reel_out")
DURATION = 100.0
CONTROL_HZ = 20.0


def run(case: str, resolution: float, repeat: int) -> kitevtol.SimulationResult:
    cfg = SystemConfig.default()
    cfg = dataclasses.replace(cfg, wind=dataclasses.replace(cfg.wind, resolution=resolution))
    runs = [kitevtol.simulate(case, config=cfg, duration=DURATION) for _ in range(repeat)]
    return min(runs, key=lambda r: r.metadata["wall_time"])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolution", type=float, nargs="+", default=[0.005, 0.01, 0.02, 0.04, 0.08])
    ap.add_argument("--repeat", type=int, default=3, help="runs per setting (best wall time)")
    ap.add_argument("--markdown", action="store_true", help="print a Markdown table")
    a = ap.parse_args()
    if a.markdown:
        print("| case | `wind.resolution` | steps per sample | RHS calls | Jacobians | LUs "
              "| wall [ms] | real-time factor |")
        print("|---|---|---|---|---|---|---|---|")
    for case in CASES:
        for res in a.resolution:
            r = run(case, res, a.repeat)
            m = r.metadata
            samples = DURATION * CONTROL_HZ
            cells = (
                case, f"{res:g}", f"{m['accepted_steps'] / samples:.2f}", m["rhs_calls"],
                m["jacobians"], m["factorizations"], f"{m['wall_time'] * 1e3:.0f}",
                f"{m['real_time_factor']:.0f}",
            )
            if a.markdown:
                print("| " + " | ".join(str(c) for c in cells) + " |")
            else:
                print("  ".join(f"{c!s:>9}" for c in cells))


if __name__ == "__main__":
    main()
