"""Real-time factors of kitevtol.simulate and the ratio against SciPy.

(a) the parked kite (heading control) and (b) reel-out at 1 m/s, both in the default wind
(shear + Dryden turbulence, W20 = 8 m/s), 6 segments, 100 s simulated, 20 Hz output, one
thread; at the default control rate (20 Hz) and at 100 Hz. Best of `--repeat` runs (wall
time of the integration loop, the wind field and the initial state excluded and shown apart).

SciPy: `solve_ivp(method="BDF")` on the independent NumPy right-hand side
(tests/numpy_plant.py, uniform wind only) from the same parked state in uniform 10 m/s wind,
reel-out at 1 m/s, u_s = 0, rtol = atol = 1e-3 (our default tolerances), over a shorter span
(`--scipy-span`, default 2 s) extrapolated per simulated second, once as one call and once
as a 20 Hz zero-order-hold loop; compared with kitevtol's reel-out run in the same uniform
wind (no turbulence: the NumPy RHS has only uniform wind) at 20 Hz control.

    RAYON_NUM_THREADS=1 python benches/realtime.py [--work-precision] [--markdown]

`--markdown` prints the same measurements as Markdown tables, headed by the machine they ran
on (CPU model from /proc/cpuinfo, logical cores, load average, date, git commit), for
docs/performance.md.
"""

from __future__ import annotations

import argparse
import datetime
import os
import pathlib
import platform
import subprocess
import sys
import time

os.environ.setdefault("RAYON_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

import kitevtol  # noqa: E402
from kitevtol.model import Plant  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))
from numpy_plant import NumpyPlant  # noqa: E402


def best(repeat: int, **kwargs) -> kitevtol.SimulationResult:
    runs = [kitevtol.simulate(**kwargs) for _ in range(repeat)]
    return min(runs, key=lambda r: r.metadata["wall_time"])


def line(label: str, r: kitevtol.SimulationResult) -> str:
    m = r.metadata
    return (
        f"{label:<44} wall {m['wall_time'] * 1e3:8.1f} ms  setup {m['setup_time'] * 1e3:6.1f} ms  "
        f"RTF {m['real_time_factor']:7.0f}x  steps {m['accepted_steps']:6d}  rhs {m['rhs_calls']:7d}"
    )


def machine() -> str:
    """One Markdown paragraph naming the machine, the date and the commit of this run."""
    cpu = platform.processor() or "unknown CPU"
    try:
        for text in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if text.startswith("model name"):
                cpu = text.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    root = pathlib.Path(__file__).resolve().parents[1]

    def git(*args: str) -> str:
        try:
            return subprocess.run(["git", *args], cwd=root, capture_output=True, text=True, check=True).stdout.strip()
        except (OSError, subprocess.CalledProcessError):
            return ""

    commit = git("rev-parse", "--short", "HEAD") or "unknown"
    if git("status", "--porcelain", "--untracked-files=no"):
        commit += " (with uncommitted changes in the working tree)"
    load = ", ".join(f"{v:.2f}" for v in os.getloadavg())
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    return (
        f"Machine: {cpu}, {os.cpu_count()} logical cores, load average {load} at the start; "
        f"{date}; commit {commit}; kitevtol {kitevtol.__version__}, Python {platform.python_version()}, "
        f"`RAYON_NUM_THREADS={os.environ['RAYON_NUM_THREADS']}`."
    )


def md_row(label: str, r: kitevtol.SimulationResult) -> str:
    m = r.metadata
    return (
        f"| {label} | {m['wall_time'] * 1e3:.1f} | {m['setup_time'] * 1e3:.1f} | {m['real_time_factor']:.0f}× "
        f"| {m['accepted_steps']} | {m['rhs_calls']} |"
    )


def work_precision(repeat: int, common: dict, markdown: bool = False) -> None:
    """Real-time factor against accuracy: runs (a) and (b) at 20 Hz control for several
    rtol = atol, each compared with a reference at 1e-8 (same case, seed and control loop):
    the largest differences over the 100 s of elevation, tangential heading and pitch [°],
    winch force [% of its mean] and any particle position [m]."""
    if markdown:
        print("Work-precision, 20 Hz control; errors are the largest differences over the 100 s from a run at rtol = atol = 1e-8:")
        print()
        print("| case | rtol = atol | × real time | steps | elevation [°] | heading [°] | pitch [°] | winch force [% of mean] | position [m] |")
        print("|---|---|---|---|---|---|---|---|---|")
    else:
        print("work-precision (20 Hz control; errors: max over the run against rtol = atol = 1e-8)")
    for label, case in (("(a) parked", dict(case="parked")), ("(b) reel-out", dict(case="reel_out", reel_speed=1.0))):
        ref = kitevtol.simulate(control_rate=20.0, integrator=dict(rtol=1e-8, atol=1e-8), **case, **common)
        for tol in (3e-4, 1e-3, 3e-3, 1e-2):
            r = best(repeat, control_rate=20.0, integrator=dict(rtol=tol, atol=tol), **case, **common)
            deg = {k: np.degrees(np.max(np.abs(getattr(r, k) - getattr(ref, k)))) for k in ("elevation", "heading", "pitch")}
            force = 100.0 * np.max(np.abs(r.winch_force - ref.winch_force)) / np.mean(ref.winch_force)
            pos = np.max(np.abs(r.positions - ref.positions))
            if markdown:
                print(
                    f"| {label} | {tol:.0e} | {r.metadata['real_time_factor']:.0f}× | {r.metadata['accepted_steps']} "
                    f"| {deg['elevation']:.1e} | {deg['heading']:.1e} | {deg['pitch']:.1e} | {force:.2f} | {pos:.1e} |"
                )
                continue
            print(
                f"{label:<13} tol {tol:6.0e}  RTF {r.metadata['real_time_factor']:6.0f}x  steps {r.metadata['accepted_steps']:5d}  "
                f"elevation {deg['elevation']:.1e}°  heading {deg['heading']:.1e}°  pitch {deg['pitch']:.1e}°  "
                f"force {force:.2f} %  position {pos:.1e} m"
            )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--scipy-span", type=float, default=2.0)
    ap.add_argument("--work-precision", action="store_true", help="also print real-time factor against accuracy for four tolerances")
    ap.add_argument("--markdown", action="store_true", help="print Markdown tables headed by the machine, date and commit")
    args = ap.parse_args()
    common = dict(duration=100.0, segments=6, output_rate=20.0)
    md = args.markdown
    if md:
        print(machine())
        print()
        print(f"6 segments, 100 s simulated, 20 Hz output, best of {args.repeat} runs by wall time; wall time of the")
        print("integration loop, set-up (wind field and initial state) apart. Default wind: shear + Dryden turbulence, W20 = 8 m/s.")
        print()
        print("| run | wall [ms] | set-up [ms] | × real time | steps | RHS calls |")
        print("|---|---|---|---|---|---|")
    else:
        print(f"RAYON_NUM_THREADS={os.environ['RAYON_NUM_THREADS']}, 6 segments, 100 s, 20 Hz output, wind: default (shear + turbulence, W20 = 8 m/s)")
    show = md_row if md else line
    for rate in (20.0, 100.0):
        print(show(f"(a) parked, control {rate:g} Hz", best(args.repeat, case="parked", control_rate=rate, **common)))
        print(show(f"(b) reel-out 1 m/s, control {rate:g} Hz", best(args.repeat, case="reel_out", reel_speed=1.0, control_rate=rate, **common)))

    v_w = 10.0
    cfg = kitevtol.SystemConfig.default().replace(wind={"w20": v_w, "profile": "uniform", "turbulence": False})
    ours = best(args.repeat, case="reel_out", reel_speed=1.0, config=cfg, control_rate=20.0, **common)
    print(show(f"reel-out 1 m/s, uniform {v_w:g} m/s, control 20 Hz", ours))
    plant = Plant(cfg, segments=6, wind=(v_w, 0.0, 0.0))
    x0 = plant.parked_state(100.0).state
    ref = NumpyPlant(cfg, 6, np.array([v_w, 0.0, 0.0]), plant.derived())
    inp = dict(steering=0.0, depower=0.0, thrust=[0.0, 0.0, 0.0], disturbance=[0.0, 0.0, 0.0], link_attached=False, winch_speed=1.0, winch_torque=None)
    calls = [0]

    def f(_t: float, x: np.ndarray) -> np.ndarray:
        calls[0] += 1
        return ref.rhs(x, inp)

    span, dt = args.scipy_span, 1.0 / 20.0
    per_s_ours = ours.metadata["wall_time"] / 100.0
    # One call over the span (no control loop; u_s = 0 is safe for a few seconds).
    start = time.perf_counter()
    sol = solve_ivp(f, (0.0, span), x0, method="BDF", rtol=1e-3, atol=1e-3, t_eval=np.arange(0.0, span + 1e-9, dt))
    wall = time.perf_counter() - start
    scipy_one = (wall, calls[0], sol.njev)
    if not md:
        print(
            f"SciPy BDF, one call over {span:g} s: wall {wall:.2f} s = {wall / span:.3f} s per simulated s "
            f"(RTF {span / wall:.1f}x), {calls[0]} RHS calls, {sol.njev} Jacobians; ratio SciPy / kitevtol {wall / span / per_s_ours:.0f}x"
        )
    # A 20 Hz zero-order-hold loop as a controlled simulation needs: one call per sample.
    calls[0] = 0
    x, start = x0.copy(), time.perf_counter()
    for k in range(int(round(span / dt))):
        x = solve_ivp(f, (k * dt, (k + 1) * dt), x, method="BDF", rtol=1e-3, atol=1e-3).y[:, -1]
    wall_loop = time.perf_counter() - start
    if not md:
        print(
            f"SciPy BDF, 20 Hz ZOH loop over {span:g} s: wall {wall_loop:.2f} s = {wall_loop / span:.3f} s per simulated s, "
            f"{calls[0]} RHS calls; ratio SciPy / kitevtol {wall_loop / span / per_s_ours:.0f}x"
        )
    grown = (x[-2] - x0[-2]) * ref.r
    ours_grown = ours.tether_length[int(span * 20)] - 100.0
    if md:
        wall, n_rhs, n_jac = scipy_one
        print()
        print(f"SciPy `solve_ivp(method=\"BDF\")` on the NumPy right-hand side, uniform {v_w:g} m/s, reel-out 1 m/s, rtol = atol = 1e-3,")
        print(f"over {span:g} s, against kitevtol's uniform-wind run above (per simulated second):")
        print()
        print("| SciPy run | wall per simulated s [s] | RHS calls | × slower than kitevtol |")
        print("|---|---|---|---|")
        print(f"| one call | {wall / span:.3f} | {n_rhs} ({n_jac} Jacobians) | {wall / span / per_s_ours:.0f}× |")
        print(f"| 20 Hz zero-order-hold loop | {wall_loop / span:.3f} | {calls[0]} | {wall_loop / span / per_s_ours:.0f}× |")
        print()
        print(f"Check: tether length grown after {span:g} s, SciPy {grown:.3f} m, kitevtol {ours_grown:.3f} m.")
        if args.work_precision:
            print()
    else:
        print(f"check: SciPy final reel speed {x[-1] * ref.r:.4f} m/s, length grown {grown:.3f} m; kitevtol after {span:g} s: {ours_grown:.3f} m")
    if args.work_precision:
        work_precision(args.repeat, common, md)


if __name__ == "__main__":
    main()
