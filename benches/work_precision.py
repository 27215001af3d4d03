"""Work-precision of the stiff integrators: error against cost for methods × tolerances ×
Jacobian reuse, on (a) the parked kite and (b) reel-out at 1 m/s in the default turbulent wind
(6 segments, 100 s, 20 Hz control; the bench fixture `kitevtol_benches::whole_run`) and (c) the
default assisted launch (`run_scenario`, over `--launch-time` seconds).

Each problem is run once per setting by the Rust example `benches/examples/work_precision.rs`
against a tight reference (`--reference`, default Rodas5P at rtol = atol = 1e-8 with a fresh
Jacobian every step). Errors: the largest differences over all samples of the tether force
at the winch [% of the reference's mean] and of any position coordinate of any point [m].
Cost: accepted and rejected steps, RHS calls (those of the Jacobians included), Jacobians,
LUs, wall time (best of `--repeat`), and instructions under callgrind (`valgrind` on PATH;
the count of the set-up alone is subtracted; whole runs only: the launch under callgrind
takes minutes per setting).

    python benches/work_precision.py [--markdown] [--plot docs/img] [--save wp.json | --load wp.json]

`--markdown` prints the machine and the tables for docs/performance.md; `--plot DIR` draws
`work_precision_<case>.png` (force and position error against instructions, or wall time
without callgrind; one line per method and Jacobian age, points from loose to tight
tolerance; the dashed line is the error of the default setting).
"""

from __future__ import annotations

import argparse
import json
import pathlib
import re
import shutil
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "target" / "release" / "examples" / "work_precision"
sys.path.insert(0, str(ROOT / "benches"))
from realtime import machine  # noqa: E402

DEFAULT = ("ros34pw2", 1e-3, 50)
TOLS = (1e-2, 3e-3, 1e-3, 3e-4)
# Method → Jacobian ages: the W-methods reuse W over many steps, Rodas4P and Rodas5P need a
# fresh one for their order.
# `+filter`: the same method accepting on the filtered error estimate (`filter_error`).
SETTINGS = {"ros34pw2": (50, 5), "ros34pw2+filter": (50,), "ros34prw": (50,), "rodas4p": (1,), "rodas5p": (1,)}
CASES = {"parked": "(a) parked", "reel": "(b) reel-out 1 m/s", "launch": "(c) assisted launch"}


def spec(method: str, tol: float, age: int) -> str:
    """The example's SPEC `method,rtol,jacobian_max_age[,filtered]`."""
    base, filtered = method.removesuffix("+filter"), method.endswith("+filter")
    return f"{base},{tol:g},{age}" + (",filtered" if filtered else "")


def specs(tols, settings) -> list[str]:
    return [spec(m, t, age) for m, ages in settings.items() for age in ages for t in tols]


def run_example(case: str, t: float, repeat: int, ref: str, spec: list[str]) -> list[dict]:
    out = subprocess.run([str(EXAMPLE), case, f"{t:g}", str(repeat), ref, *spec], capture_output=True, text=True, check=True)
    return [json.loads(line) for line in out.stdout.splitlines() if line.strip()]


def instructions(case: str, t: float, spec: list[str]) -> int:
    """Instructions (callgrind's `Collected`) of one run of `spec` (or of the set-up alone)."""
    cmd = ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", str(EXAMPLE), case, f"{t:g}", "1", "none", *spec]
    err = subprocess.run(cmd, capture_output=True, text=True, check=True).stderr
    return int(re.search(r"Collected\s*:\s*(\d+)", err).group(1))


def measure(args) -> dict:
    if not args.no_build:
        subprocess.run(["cargo", "build", "--release", "-p", "kitevtol-benches", "--example", "work_precision"], cwd=ROOT, check=True)
    grind = shutil.which("valgrind") is not None and not args.no_callgrind
    header = machine()
    rows = []
    for case in args.cases:
        t = args.launch_time if case == "launch" else args.time
        settings = SETTINGS if case != "launch" else {m: ages[:1] for m, ages in SETTINGS.items()}
        tols = TOLS if case != "launch" else args.launch_tols
        spec = specs(tols, settings)
        res = run_example(case, t, args.repeat, args.reference, spec)
        ref, res = res[0], res[1:]
        print(f"{case}: reference {ref}", file=sys.stderr)
        if grind and case != "launch":
            base = instructions(case, t, [])
            for r, s in zip(res, spec):
                if "error" not in r:
                    r["instructions"] = instructions(case, t, [s]) - base
                print(f"  {s}: {r.get('instructions')} instructions", file=sys.stderr)
        for r in res:
            r["reference_steps"] = ref["steps"]
        rows += res
    return {"machine": header, "reference": args.reference, "time": args.time, "launch_time": args.launch_time, "rows": rows}


def fmt_row(r: dict) -> str:
    samples = r.get("samples", 0)
    if "error" in r:
        return f"| {CASES[r['case']]} | {r['method']} | {r['rtol']:g} | {r['age']} | fails: {r['error'][:60]} | | | | | | | |"
    ins = r.get("instructions")
    per = f"{ins / (samples - 1) / 1e3:.0f}" if ins else "–"
    return (
        f"| {CASES[r['case']]} | {r['method']} | {r['rtol']:g} | {r['age']} | {r['steps'] / (samples - 1):.2f} | {r['rejected']} "
        f"| {r['rhs_calls']} | {r['jacobians']} | {r['lus']} | {per} | {r['wall'] * 1e3:.0f} | {r['force_error']:.3f} | {r['position_error'] * 1e3:.2f} |"
    )


def markdown(data: dict) -> None:
    print(data["machine"])
    print()
    print(
        f"Reference: `{data['reference']}` (method, rtol = atol, `jacobian_max_age`); whole runs over {data['time']:g} s, "
        f"the assisted launch over its first {data['launch_time']:g} s. Steps per control sample (whole runs: 20 Hz; launch: "
        "per 10 Hz output sample), instructions per 20 Hz sample (callgrind, set-up subtracted), wall time of the run (best of the repeats)."
    )
    print()
    print("| case | method | rtol = atol | `jacobian_max_age` | steps per sample | rejected | RHS calls | Jacobians | LUs | k instructions per sample | wall [ms] | force error [%] | position error [mm] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in data["rows"]:
        print(fmt_row(r))


def plot(data: dict, outdir: pathlib.Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    outdir.mkdir(parents=True, exist_ok=True)
    for case in dict.fromkeys(r["case"] for r in data["rows"]):
        rows = [r for r in data["rows"] if r["case"] == case and "error" not in r]
        grind = all("instructions" in r for r in rows)
        cost = (lambda r: r["instructions"] / (r["samples"] - 1) / 1e3) if grind else (lambda r: r["wall"] * 1e3)
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
        default = [r for r in rows if (r["method"], r["rtol"], r["age"]) == DEFAULT]
        for ax, key, scale, label in ((axes[0], "force_error", 1.0, "winch force error [% of mean]"), (axes[1], "position_error", 1e3, "position error [mm]")):
            lines = dict.fromkeys((r["method"], r["age"]) for r in rows)
            for m, age in lines:
                pts = sorted((cost(r), r[key] * scale, r["rtol"]) for r in rows if (r["method"], r["age"]) == (m, age))
                ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label=f"{m}, age {age}")
            for d in default:
                ax.axhline(d[key] * scale, color="k", ls="--", lw=0.8)
                ax.plot(cost(d), d[key] * scale, "k*", ms=12)
            ax.set_xlabel("k instructions per 20 Hz sample (callgrind)" if grind else "wall time [ms]")
            ax.set_ylabel(label)
            ax.grid(True, which="both", alpha=0.3)
        axes[0].legend(fontsize=8)
        fig.suptitle(f"{CASES[case]}: error against cost (rtol = atol from 1e-2 to 3e-4; ★ = default ros34pw2 1e-3, age 50)")
        fig.tight_layout()
        fig.savefig(outdir / f"work_precision_{case}.png", dpi=110)
        plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", nargs="+", default=list(CASES), choices=list(CASES))
    ap.add_argument("--time", type=float, default=100.0, help="simulated seconds of the whole runs")
    ap.add_argument("--launch-time", type=float, default=60.0, help="time limit of the assisted launch [s]")
    ap.add_argument("--launch-tols", type=float, nargs="+", default=[1e-2, 3e-3, 1e-3, 3e-4])
    ap.add_argument("--reference", default="rodas5p,1e-8,1")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--no-build", action="store_true")
    ap.add_argument("--no-callgrind", action="store_true")
    ap.add_argument("--markdown", action="store_true")
    ap.add_argument("--plot", type=pathlib.Path, help="directory for the PNG diagrams")
    ap.add_argument("--save", type=pathlib.Path, help="write the measurements as JSON")
    ap.add_argument("--load", type=pathlib.Path, help="read measurements instead of running")
    args = ap.parse_args()
    data = json.loads(args.load.read_text()) if args.load else measure(args)
    if args.save:
        args.save.write_text(json.dumps(data, indent=1))
    if args.plot:
        plot(data, args.plot)
    if args.markdown:
        markdown(data)
    else:
        for r in data["rows"]:
            print(json.dumps(r))


if __name__ == "__main__":
    main()
