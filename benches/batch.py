"""Speed and memory of a sweep: `--runs` turbulent runs of one scenario at its default W20,
one per seed, through `kitevtol.batch.sweep` on 1 and on 2 threads (engine pool, GIL
released, rows streamed to Parquet in a temporary folder).

Prints, per thread count: wall time, runs per second, the time 1000 runs would take at that
rate, the CPU time of the process (all threads) and the cores it got on average (CPU time /
wall time: on a machine shared with other work, 2 threads get fewer than 2 cores and the
speed-up shows it), and the resident memory (VmRSS from /proc/self/status, sampled every 50 ms by a thread
during the batch): at the batch's start, its largest value in the first and the second half
of the batch, and at the end; a flat batch has the same largest value in both halves (a
growth per run shows as a larger second half). Then the speed-up of 2 threads over 1.
With `--rounds N` the thread counts alternate N times (1, 2, 1, 2, …) and the speed-up is
the median over the rounds of the ratio within each round: on a VM whose host is shared,
the speed of a core drifts by ±20 % over a minute, more than the speed-up's margin.

    python benches/batch.py                                  # 1000 default assisted launches
    python benches/batch.py --runs 40 --scenario mast-launch --json

The target (the issue's): 1000 default assisted launches within 3 minutes on 2 cores, a
speed-up of at least 1.8 from 1 to 2 threads, memory flat.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import statistics
import sys
import tempfile
import threading
import time

import kitevtol
from kitevtol import batch

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from scenarios import machine  # noqa: E402

SAMPLE = 0.05
"""Memory sampling interval [s]."""


def rss_mib() -> float:
    """Resident set size of this process [MiB]."""
    for line in pathlib.Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def measure(scenario: str, runs: int, threads: int, folder: pathlib.Path) -> dict:
    """One sweep of `runs` seeds on `threads` threads, timed, its memory sampled."""
    w20 = kitevtol.scenario.parameters(scenario)["w20"]
    samples: list[tuple[float, float]] = []
    done = threading.Event()

    def sample() -> None:
        while not done.is_set():
            samples.append((time.monotonic(), rss_mib()))
            time.sleep(SAMPLE)

    sampler = threading.Thread(target=sample, daemon=True)
    start_rss = rss_mib()
    cpu0 = time.process_time()
    t0 = time.monotonic()
    sampler.start()
    df = batch.sweep(scenario, {"w20": [w20]}, runs, folder / f"{scenario}-{threads}.parquet", workers=threads, resume=False, progress=False)
    wall = time.monotonic() - t0
    cpu = time.process_time() - cpu0
    done.set()
    sampler.join()
    half = t0 + wall / 2
    first = max((r for t, r in samples if t < half), default=float("nan"))
    second = max((r for t, r in samples if t >= half), default=float("nan"))
    return {
        "threads": threads,
        "runs": runs,
        "wall_time": wall,
        "runs_per_s": runs / wall,
        "cpu_time": cpu,
        "cores_used": cpu / wall,
        "time_for_1000": 1000 * wall / runs,
        "simulated_s_per_run": float(df["t_end"].mean()),
        "successes": int(df["success"].sum()),
        "rss_start_mib": start_rss,
        "rss_max_first_half_mib": first,
        "rss_max_second_half_mib": second,
        "rss_end_mib": rss_mib(),
        "memory_samples": len(samples),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=1000, help="runs per thread count (seeds 0 … runs-1)")
    parser.add_argument("--scenario", default="assisted-launch", choices=kitevtol.scenario.SCENARIOS)
    parser.add_argument("--threads", default="1,2", help="thread counts, comma-separated")
    parser.add_argument("--rounds", type=int, default=1, help="alternate the thread counts this many times")
    parser.add_argument("--json", action="store_true", help="print JSON instead of text")
    args = parser.parse_args()
    counts = [int(t) for t in args.threads.split(",")]
    with tempfile.TemporaryDirectory() as tmp:
        # One short run first: the engine's lazy set-up is not part of the first batch.
        batch.sweep(args.scenario, {"time_limit": [1.0]}, 1, pathlib.Path(tmp) / "warmup.parquet", workers=1, progress=False)
        rounds = [[measure(args.scenario, args.runs, t, pathlib.Path(tmp)) for t in counts] for _ in range(max(args.rounds, 1))]
    rows = [r for rnd in rounds for r in rnd]
    ratios = [rnd[0]["wall_time"] / rnd[-1]["wall_time"] for rnd in rounds] if len(counts) > 1 else []
    speedup = statistics.median(ratios) if ratios else None
    report = {"machine": machine(), "scenario": args.scenario, "results": rows, "speedup": speedup, "speedup_per_round": ratios}
    if args.json:
        print(json.dumps(report, indent=2))
        return
    m = report["machine"]
    print(f"{args.scenario}, {args.runs} runs per thread count and round; {m['cpu']}, {m['cores']} logical cores, commit {m['commit']}, {m['date']}")
    for r in rows:
        print(
            f"{r['threads']} thread(s): {r['wall_time']:8.1f} s  {r['runs_per_s']:6.2f} runs/s  1000 runs: {r['time_for_1000'] / 60:6.1f} min  "
            f"CPU {r['cpu_time']:.1f} s ({r['cores_used']:.2f} cores)  "
            f"{r['successes']}/{r['runs']} succeeded, {r['simulated_s_per_run']:.0f} s simulated per run  "
            f"RSS [MiB] start {r['rss_start_mib']:.0f}, max 1st half {r['rss_max_first_half_mib']:.0f}, "
            f"max 2nd half {r['rss_max_second_half_mib']:.0f}, end {r['rss_end_mib']:.0f}"
        )
    if speedup is not None:
        each = ", ".join(f"{r:.2f}" for r in ratios)
        print(f"speed-up {counts[0]} -> {counts[-1]} threads: {speedup:.2f}x (median of the rounds: {each})")


if __name__ == "__main__":
    main()
