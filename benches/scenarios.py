#!/usr/bin/env python3
"""The paper's section V results against ours (docs/scenarios.md, docs/validation.md).

Runs the release-build example `scenario_once` for every result of the paper's section V
(assisted launch Fig. 10-14, mast launch Fig. 15-17, landing Fig. 18-21) and the real-time
factor of each default scenario, and prints for each result the paper's claim, our numbers
and `pass` or `differ` by the criteria written next to each row (CRITERIA below).

    python3 benches/scenarios.py              # everything (~10 s on 2 cores, build apart)
    python3 benches/scenarios.py --quick      # without the assisted-launch sweeps
    python3 benches/scenarios.py --markdown   # Markdown tables with the machine

Every run has RAYON_NUM_THREADS=1. The sweeps run `--jobs` processes at a time (default 2);
the real-time-factor runs run one at a time afterwards, `--rtf-rounds` rounds of the
default scenarios in turn (default 5), `--rtf-interval` seconds apart (default 0), reported
as median (min–max). `--save FILE` keeps the raw JSON
lines, `--load FILE` prints the tables from them without running anything.
"""

from __future__ import annotations

import argparse
import csv
import datetime
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BINARY = ROOT / "target" / "release" / "examples" / "scenario_once"
DEG = math.pi / 180.0

# The paper's numbers and our pass criteria (stated in docs/validation.md).
RELEASE_TIME_130 = 142.0  # paper section V-A: release at t = 142 s for h_r = 130 m
RELEASE_TIME_TOL = 10.0  # s: |ours - 142| within it passes
RELEASE_ALTITUDE_TOL = 10.0  # m: kite top B at release within h_r +- it passes
HEADING_MEAN_TOL = 5.0  # deg: |mean heading| after release within it ...
HEADING_STD_TOL = 10.0  # deg: ... and its standard deviation below it passes
PITCH_TOL = 1.5  # deg: mean pitch over the reel-in within the paper's +- it passes
STEADY_REEL_STD = 0.2  # m/s: std of the reel speed over the reel-in below it is quasi-steady
NEAR_VERTICAL = 3.0  # deg: a largest x_W z_W-plane elevation within 90 +- it is "beta ~ 90 deg"
SATURATION_ALTITUDE = 30.0  # m: thrust at its limit with the drone above it is "at altitude"
RTF_TARGET = 1000.0  # real-time factor on one core (the target)


def build() -> None:
    subprocess.run(
        ["cargo", "build", "--release", "-q", "-p", "kitevtol-benches", "--example", "scenario_once"],
        cwd=ROOT,
        check=True,
    )


def run_one(name: str, options: dict, series: bool = False) -> dict:
    """One scenario run; with `series` the result also holds the recorded samples."""
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    with tempfile.TemporaryDirectory() as tmp:
        args = [str(BINARY), name, json.dumps(options)]
        if series:
            args.append(str(Path(tmp) / "series.csv"))
        out = subprocess.run(args, env=env, capture_output=True, text=True, check=False)
        if out.returncode != 0:
            return {"scenario": name, "options": options, "error": out.stderr.strip()}
        try:
            result = json.loads(out.stdout)
        except json.JSONDecodeError as e:
            return {"scenario": name, "options": options, "error": f"unreadable output ({e}): {out.stdout[:200]}"}
        if series:
            result["summary"] = summarize_series(result, Path(tmp) / "series.csv")
    return result


def summarize_series(result: dict, path: Path) -> dict:
    """What the assisted-launch rows need from the samples: the altitudes at the first
    saturated thrust, the heading after the release."""
    with path.open() as f:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    names = [p for p, _ in result["phases"]]
    t_max = result["max_thrust"]
    first = next((r for r in rows if r["thrust"] >= 0.999 * t_max), None)
    released = [names.index(p) for p in ("released", "drone_landed") if p in names]
    heading = [r["heading"] for r in rows if int(r["phase"]) in released]
    dt = rows[1]["t"] - rows[0]["t"] if len(rows) > 1 else 0.0
    aloft = sum(dt for r in rows if r["thrust"] >= 0.999 * t_max and r["drone_z"] > SATURATION_ALTITUDE)
    return {
        "saturation_aloft": aloft,
        "saturation_start": None
        if first is None
        else {"t": first["t"], "drone_z": first["drone_z"], "kite_z": first["kite_z"]},
        "heading_after_release": None
        if not heading
        else [statistics.fmean(heading), statistics.pstdev(heading)],
    }


def plan(seeds: int, quick: bool) -> list[tuple[str, str, dict, bool]]:
    """(group, scenario, options, with series) of every sweep run."""
    runs = []
    s = range(seeds)
    if not quick:
        for h in (130, 150):
            runs += [("assisted", "assisted-launch", {"w20": 5, "release_altitude": h, "seed": k}, True) for k in s]
    runs += [("mast8", "mast-launch", {"w20": 8, "reel_speed": 1, "seed": k}, False) for k in s]
    for w in (7, 10):
        for v in (0.5, 1, 2):
            runs += [("mast_sweep", "mast-launch", {"w20": w, "reel_speed": v, "seed": k}, False) for k in s]
    runs += [("mast4", "mast-launch", {"w20": 4, "seed": k}, False) for k in s]
    for w in (4, 7, 10):
        runs += [("landing_wind", "landing", {"w20": w, "reel_speed": -1, "seed": k}, False) for k in s]
    for v in (-0.5, -1, -2, -3):
        runs += [("landing8", "landing", {"w20": 8, "reel_speed": v, "seed": k}, False) for k in s]
    return runs


def run_all(seeds: int, quick: bool, jobs: int, where: dict, rtf_rounds: int, rtf_interval: float) -> dict:
    runs = plan(seeds, quick)
    # The long runs first so that the short ones fill the other process.
    order = sorted(range(len(runs)), key=lambda i: runs[i][1] != "assisted-launch")
    results: list[dict | None] = [None] * len(runs)

    def go(i: int) -> None:
        group, name, options, series = runs[i]
        results[i] = dict(run_one(name, options, series), group=group)
        print(f"  {name} {json.dumps(options)}: {results[i].get('reason', results[i].get('error'))}",
              file=sys.stderr, flush=True)

    with ThreadPoolExecutor(max_workers=jobs) as pool:
        list(pool.map(go, order))
    # The real-time factor: each default scenario alone, the scenarios alternated round by
    # round so that a slow spell of a shared host falls on all of them alike.
    names = ["mast-launch", "landing"] if quick else ["assisted-launch", "mast-launch", "landing"]
    rtf = []
    for k in range(rtf_rounds):
        if k > 0:
            time.sleep(rtf_interval)
        for name in names:
            rtf.append(dict(run_one(name, {}), group="rtf", round=k))
            print(f"  {name} (default, alone, round {k + 1}): rtf {rtf[-1].get('real_time_factor')}",
                  file=sys.stderr, flush=True)
    return {"machine": where, "quick": quick, "seeds": seeds, "rtf_rounds": rtf_rounds,
            "rtf_interval": rtf_interval, "runs": results + rtf}


def machine() -> dict:
    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass

    def git(*args: str) -> str:
        out = subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, check=False)
        return out.stdout

    dirty = git("status", "--porcelain", "--untracked-files=no")
    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
        "commit": git("rev-parse", "--short", "HEAD").strip(),
        "dirty": sorted({line[3:] for line in dirty.splitlines()}),
        "python": platform.python_version(),
    }


# ---------------------------------------------------------------------------------- tables


def fmt(x: float | None, digits: int = 1) -> str:
    return "–" if x is None else f"{x:.{digits}f}"


def spread(values: list[float], digits: int = 1, scale: float = 1.0) -> str:
    """mean (min–max) of the values, or the one value."""
    v = [x * scale for x in values if x is not None]
    if not v:
        return "–"
    if len(v) == 1 or max(v) - min(v) < 0.5 * 10**-digits:
        return fmt(statistics.fmean(v), digits)
    return f"{statistics.fmean(v):.{digits}f} ({min(v):.{digits}f}–{max(v):.{digits}f})"


def median_range(values: list[float], digits: int) -> str:
    """median (min–max) of the values, or the one value."""
    if len(values) == 1:
        return fmt(values[0], digits)
    return f"{statistics.median(values):.{digits}f} ({min(values):.{digits}f}–{max(values):.{digits}f})"


def verdicts(rs: list[dict]) -> str:
    counts: dict[str, int] = {}
    for r in rs:
        key = r.get("reason", "error")
        counts[key] = counts.get(key, 0) + 1
    return ", ".join(f"{k} {n}/{len(rs)}" for k, n in sorted(counts.items(), key=lambda kv: -kv[1]))


def metric(rs: list[dict], key: str) -> list[float]:
    return [r["metrics"][key] for r in rs if "metrics" in r]


def stat(rs: list[dict], key: str, which: int = 0) -> list[float]:
    return [r["stats"][key][which] for r in rs if r.get("stats", {}).get(key) is not None]


def stat_value(rs: list[dict], key: str) -> list[float]:
    return [r["stats"][key] for r in rs if r.get("stats", {}).get(key) is not None]


def select(runs: list[dict], group: str, **match) -> list[dict]:
    return [r for r in runs if r["group"] == group and all(r["options"].get(k) == v for k, v in match.items())]


def ok(flag: bool) -> str:
    return "pass" if flag else "differ"


def claims(data: dict) -> list[tuple[str, str, str, str]]:
    """(result, paper, ours, pass/differ) of every claim of section V."""
    runs = data["runs"]
    rows = []
    if not data["quick"]:
        for h in (130, 150):
            rs = select(runs, "assisted", release_altitude=h)
            succ = all(r.get("success") for r in rs)
            rows.append((f"assisted launch, W20 = 5, h_r = {h} m: outcome", "succeeds (Fig. 10)",
                         verdicts(rs), ok(succ)))
            t = metric(rs, "release_time")
            if h == 130:
                good = bool(t) and abs(statistics.fmean(t) - RELEASE_TIME_130) <= RELEASE_TIME_TOL
                rows.append((f"  release time [s], h_r = {h} m", f"≈ {RELEASE_TIME_130:.0f}", spread(t), ok(good)))
            else:
                rows.append((f"  release time [s], h_r = {h} m", "not given (Fig. 10 only)", spread(t), "reported"))
            z = metric(rs, "release_altitude")
            good = bool(z) and all(abs(x - h) <= RELEASE_ALTITUDE_TOL for x in z)
            rows.append((f"  kite top altitude at release [m], h_r = {h} m", f"{h}", spread(z), ok(good)))
            sat = metric(rs, "saturation_time")
            starts = [r["summary"]["saturation_start"] for r in rs if r.get("summary")]
            alt = [s["drone_z"] for s in starts if s]
            aloft = [r["summary"].get("saturation_aloft") for r in rs if r.get("summary")]
            aloft = [x for x in aloft if x is not None]
            rows.append((f"  thrust at its limit, h_r = {h} m: in all [s]; with the drone above "
                         f"{SATURATION_ALTITUDE:.0f} m [s]; first at drone altitude [m]",
                         "saturates at altitude (Fig. 13)",
                         f"{spread(sat)}; {spread(aloft)}; {spread(alt)}",
                         ok(bool(aloft) and all(x > 0 for x in aloft))))
            rows.append((f"  peak link force [N], h_r = {h} m", "not given", spread(metric(rs, "peak_link_force"), 0),
                         "reported"))
            e = metric(rs, "drone_energy")
            b = metric(rs, "battery_energy")
            share = [x / y for x, y in zip(e, b)]
            rows.append((f"  drone energy [kJ] (share of the battery), h_r = {h} m", "within the battery (eq. 9-10)",
                         f"{spread(e, 0, 1e-3)} ({spread(share, 1, 100)} %)", ok(bool(share) and max(share) < 1)))
            hd = [r["summary"]["heading_after_release"] for r in rs if r.get("summary")]
            hd = [x for x in hd if x]
            good = bool(hd) and all(abs(m) / DEG <= HEADING_MEAN_TOL and s / DEG <= HEADING_STD_TOL for m, s in hd)
            rows.append((f"  heading Ψ_t after the release [°], mean; std, h_r = {h} m", "held ≈ 0 (Fig. 14)",
                         f"{spread([m for m, _ in hd], 1, 1 / DEG)}; {spread([s for _, s in hd], 1, 1 / DEG)}",
                         ok(good)))
    rs = select(runs, "mast8")
    rows.append(("mast launch, W20 = 8, v̄_ro = 1: outcome", "succeeds like the assisted launch (Fig. 15)",
                 verdicts(rs), ok(all(r.get("success") for r in rs))))
    rows.append(("  duration [s]; max elevation [°]", "not given",
                 f"{spread(metric(rs, 'duration'))}; {spread(metric(rs, 'max_elevation'), 1, 1 / DEG)}", "reported"))
    for w in (7, 10):
        n = [sum(bool(r.get("success")) for r in select(runs, "mast_sweep", w20=w, reel_speed=v)) for v in (0.5, 1, 2)]
        rows.append((f"mast launch, W20 = {w}: successes at v̄_ro = 0.5, 1, 2",
                     "faster reel-out is worse (Fig. 16-17)", ", ".join(f"{k}/{data['seeds']}" for k in n),
                     ok(n[0] >= n[1] >= n[2])))
        e = [stat(select(runs, "mast_sweep", w20=w, reel_speed=v), "elevation") for v in (0.5, 1, 2)]
        e = [statistics.fmean(x) / DEG if x else float("nan") for x in e]
        rows.append((f"  mean elevation over the reel-out [°] at v̄_ro = 0.5, 1, 2, W20 = {w}",
                     "lower with faster reel-out (Fig. 16-17, Fig. 5)", ", ".join(f"{x:.1f}" for x in e),
                     ok(e[0] > e[1] > e[2])))
    drops = {}
    for w in (7, 10):
        e = [stat(select(runs, "mast_sweep", w20=w, reel_speed=v), "elevation") for v in (0.5, 2)]
        drops[w] = (statistics.fmean(e[0]) - statistics.fmean(e[1])) / DEG if all(e) else float("nan")
    rows.append(("mast launch: elevation lost from v̄_ro = 0.5 to 2 [°], W20 = 7; 10",
                 "more at low wind (Fig. 16 vs 17)", f"{drops[7]:.1f}; {drops[10]:.1f}", ok(drops[7] > drops[10])))
    rs = select(runs, "mast4")
    rows.append(("mast launch, W20 = 4", "hopeless (below W20,min = 8 and Fig. 16)", verdicts(rs),
                 ok(bool(rs) and not any(r.get("success") for r in rs))))
    paper_pitch = {7: -5.0, 10: -3.0}
    steady = {}
    for w in (4, 7, 10):
        rs = select(runs, "landing_wind", w20=w)
        std = stat(rs, "reel_speed", 1)
        steady[w] = bool(std) and all(r.get("success") for r in rs) and max(std) < STEADY_REEL_STD
        if w == 4:
            rows.append(("landing, W20 = 4, v̄_ro = −1: outcome; reel-speed std [m/s]",
                         "erratic (Fig. 18-20)", f"{verdicts(rs)}; {spread(std, 2)}",
                         ok(not all(r.get("success") for r in rs) or not steady[4])))
            continue
        rows.append((f"landing, W20 = {w}, v̄_ro = −1: outcome; reel speed mean, std [m/s]",
                     "quasi-steady at −1 m/s (Fig. 19)",
                     f"{verdicts(rs)}; {spread(stat(rs, 'reel_speed'), 2)}, {spread(std, 2)}", ok(steady[w])))
        p = stat(rs, "pitch")
        good = bool(p) and abs(statistics.fmean(p) / DEG - paper_pitch[w]) <= PITCH_TOL
        rows.append((f"  pitch over the reel-in [°], mean; std, W20 = {w}", f"≈ {paper_pitch[w]:.0f} (Fig. 20)",
                     f"{spread(p, 1, 1 / DEG)}; {spread(stat(rs, 'pitch', 1), 1, 1 / DEG)}", ok(good)))
        rows.append((f"  duration [s]; max elevation [°]; peak tether force [N], W20 = {w}", "not given",
                     f"{spread(metric(rs, 'duration'))}; {spread(metric(rs, 'max_elevation'), 1, 1 / DEG)}; "
                     f"{spread(metric(rs, 'peak_tether_force'), 0)}", "reported"))
    for v in (-0.5, -1, -2, -3):
        rs = select(runs, "landing8", reel_speed=v)
        beta = [r["stats"]["max_plane_elevation"] / DEG for r in rs if r.get("stats", {}).get("max_plane_elevation") is not None]
        if v == -3:
            paper, good = "β > 90°, an overshoot (Fig. 21)", bool(beta) and min(beta) > 90
        elif v == -2:
            paper, good = "β ≈ 90° (Fig. 21)", bool(beta) and all(abs(b - 90) <= NEAR_VERTICAL for b in beta)
        else:
            paper, good = "β below 90° (Fig. 21)", bool(beta) and max(beta) < 90
        rows.append((f"landing, W20 = 8, v̄_ro = {v}: max elevation in the x_W z_W plane [°]; outcome", paper,
                     f"{spread(beta)}; {verdicts(rs)}", ok(good)))
    return rows


def sweep_rows(data: dict) -> tuple[list[str], list[list[str]]]:
    """Every configuration of the sweeps with its numbers (means over the seeds, ranges)."""
    head = ["scenario", "W20 [m/s]", "option", "verdicts", "duration [s]", "max β [°]", "max β in x_W z_W [°]", "min clearance [m]",
            "peak tether force [N]", "mean β (force phase) [°]", "reel speed mean; std [m/s]", "pitch mean [°]"]
    body = []
    seen = []
    for r in data["runs"]:
        if r["group"] == "rtf":
            continue
        o = {k: v for k, v in r["options"].items() if k != "seed"}
        key = (r["scenario"], json.dumps(o, sort_keys=True))
        if key not in seen:
            seen.append(key)
    for name, o in seen:
        o = json.loads(o)
        rs = [r for r in data["runs"] if r["group"] != "rtf" and r["scenario"] == name
              and {k: v for k, v in r["options"].items() if k != "seed"} == o]
        option = ", ".join(f"{k} = {v}" for k, v in o.items() if k != "w20")
        body.append([name, str(o.get("w20")), option or "–", verdicts(rs), spread(metric(rs, "duration")),
                     spread(metric(rs, "max_elevation"), 1, 1 / DEG),
                     spread(stat_value(rs, "max_plane_elevation"), 1, 1 / DEG),
                     spread(metric(rs, "min_clearance"), 2),
                     spread(metric(rs, "peak_tether_force"), 0), spread(stat(rs, "elevation"), 1, 1 / DEG),
                     f"{spread(stat(rs, 'reel_speed'), 2)}; {spread(stat(rs, 'reel_speed', 1), 2)}",
                     spread(stat(rs, "pitch"), 1, 1 / DEG)])
    return head, body


def rtf_rows(data: dict) -> tuple[list[str], list[list[str]]]:
    """One row per default scenario: the median of its rounds (min–max in brackets); the
    verdict is on the median. The counters are the same in every round (same bits)."""
    head = ["scenario (defaults)", "rounds", "simulated [s]", "wall [s]", "real-time factor", "steps", "rhs calls",
            "factorizations", f"median ≥ {RTF_TARGET:.0f}×"]
    body = []
    runs = [r for r in data["runs"] if r["group"] == "rtf" and "error" not in r]
    for name in dict.fromkeys(r["scenario"] for r in runs):
        rs = [r for r in runs if r["scenario"] == name]
        factor = [r["real_time_factor"] for r in rs]
        r = rs[0]
        body.append([name, str(len(rs)), fmt(r["t"]), median_range([x["wall_time"] for x in rs], 2),
                     median_range(factor, 0), str(r["steps"]), str(r["rhs_calls"]), str(r["factorizations"]),
                     ok(statistics.median(factor) >= RTF_TARGET)])
    return head, body


def table(head: list[str], body: list[list[str]], markdown: bool) -> str:
    if markdown:
        lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        lines += ["| " + " | ".join(c.replace("|", "\\|") for c in row) + " |" for row in body]
        return "\n".join(lines)
    widths = [max(len(str(row[i])) for row in [head, *body]) for i in range(len(head))]
    lines = ["  ".join(str(c).ljust(w) for c, w in zip(row, widths)) for row in [head, *body]]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def report(data: dict, markdown: bool) -> str:
    m = data["machine"]
    dirty = f" (uncommitted changes in {', '.join(m['dirty'])})" if m["dirty"] else ""
    out = []
    cmd = "python3 benches/scenarios.py" + (" --quick" if data["quick"] else "") + f" --seeds {data['seeds']}"
    if "rtf_rounds" in data:
        cmd += f" --rtf-rounds {data['rtf_rounds']} --rtf-interval {data.get('rtf_interval', 0.0):g}"
    out.append(f"Machine: {m['cpu']}, {m['cores']} cores; {m['date']}; commit {m['commit']}{dirty}; "
               f"seeds 0-{data['seeds'] - 1}; RAYON_NUM_THREADS=1; `{cmd}`.")
    errors = [r for r in data["runs"] if "error" in r]
    for r in errors:
        out.append(f"ERROR {r['scenario']} {json.dumps(r['options'])}: {r['error']}")
    sections = [
        ("The paper's section V against ours", (["result", "paper", "ours", "verdict"],
                                               [list(r) for r in claims(data)])),
        ("Every configuration (means over the seeds, min–max in brackets)", sweep_rows(data)),
        ("Real-time factor of the default scenarios (one process alone, RAYON_NUM_THREADS=1)", rtf_rows(data)),
    ]
    for title, (head, body) in sections:
        out.append(("\n### " if markdown else "\n") + title + ("" if markdown else ":") + "\n")
        out.append(table(head, body, markdown))
    return "\n".join(out) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--markdown", action="store_true", help="Markdown tables with the machine")
    ap.add_argument("--quick", action="store_true", help="skip the assisted-launch sweeps")
    ap.add_argument("--seeds", type=int, default=3, help="turbulence seeds 0..N-1 per configuration (default 3)")
    ap.add_argument("--jobs", type=int, default=2, help="processes at a time for the sweeps (default 2)")
    ap.add_argument("--rtf-rounds", type=int, default=5,
                    help="rounds of the default scenarios for the real-time factor (default 5)")
    ap.add_argument("--rtf-interval", type=float, default=0.0,
                    help="seconds between those rounds, to spread them over the host's spells (default 0)")
    ap.add_argument("--no-build", action="store_true", help="use the built example as it is")
    ap.add_argument("--save", type=Path, help="write the raw results (JSON) here")
    ap.add_argument("--load", type=Path, help="print the tables of saved results; run nothing")
    args = ap.parse_args()
    if args.load:
        data = json.loads(args.load.read_text())
    else:
        where = machine()  # the tree that is built and run
        if not args.no_build:
            build()
        data = run_all(args.seeds, args.quick, max(1, args.jobs), where, max(1, args.rtf_rounds),
                       max(0.0, args.rtf_interval))
        if args.save:
            args.save.write_text(json.dumps(data, indent=1) + "\n")
    print(report(data, args.markdown), end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
