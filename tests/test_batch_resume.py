"""Interrupted sweeps (docs/batches.md): a sweep killed with SIGKILL in the middle, or stopped
by Ctrl-C on the command line, keeps every run it had stored, leaves no unreadable file, and
resumes to exactly the rows of an uninterrupted sweep.

Runs: 48 landings from 30 m (0.05-0.4 s each), so that the sweep is still running when the
test interrupts it (the test checks that it was)."""

from __future__ import annotations

import pathlib
import signal
import subprocess
import sys
import time

import pyarrow.parquet as pq
import pytest

from kitevtol import batch

GRID = {"w20": [7.0, 8.0, 9.0], "reel_speed": [-0.5, -1.0]}
SEEDS = 8
OPTIONS = {"parking_altitude": 30.0, "min_tether_length": 10.0}
TOTAL = 3 * 2 * SEEDS

SWEEP_TOML = """
scenario = "landing"
seeds = 8
[grid]
w20 = [7.0, 8.0, 9.0]
reel_speed = [-0.5, -1.0]
[options]
parking_altitude = 30.0
min_tether_length = 10.0
"""

CLI = [sys.executable, "-c", "from kitevtol.cli import main; main()"]
"""The command line, in this interpreter."""

SCRIPT = f"""
import sys
from kitevtol import batch
batch.sweep("landing", {GRID!r}, {SEEDS}, sys.argv[1], workers=2, options={OPTIONS!r}, progress=False)
"""


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    return batch.sweep("landing", GRID, SEEDS, tmp_path_factory.mktemp("full") / "r.parquet", workers=2, options=OPTIONS, progress=False)


def _stored_rows(parts: pathlib.Path) -> int:
    """Rows in the part files; every one must read (none half-written)."""
    return sum(pq.read_table(p).num_rows for p in parts.glob("part-*.parquet"))


def _wait_for_parts(proc: subprocess.Popen, parts: pathlib.Path, count: int, timeout: float = 120.0) -> None:
    deadline = time.monotonic() + timeout
    while len(list(parts.glob("part-*.parquet"))) < count:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "the sweep stored no runs in time"
        time.sleep(0.01)


def _same_rows(a, b) -> None:
    cols = [c for c in a.columns if c != "wall_time"]
    assert a[cols].equals(b[cols]), a[cols].compare(b[cols]) if a.shape == b.shape else (a.shape, b.shape)


def test_kill_9_loses_no_stored_run_and_resumes_to_the_same_rows(uninterrupted, tmp_path) -> None:
    out = tmp_path / "r.parquet"
    parts = tmp_path / "r.parquet.parts"
    proc = subprocess.Popen([sys.executable, "-c", SCRIPT, str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    _wait_for_parts(proc, parts, 3)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    assert not out.exists(), "the sweep finished before the kill: the test interrupted nothing"
    stored = _stored_rows(parts)
    assert 3 <= stored < TOTAL
    before = batch.read(out)
    assert len(before) == stored
    # A write cut short by a kill leaves at most a temporary file: it is ignored and removed.
    (parts / ".part-cut-short.parquet.1.tmp").write_bytes(b"PAR1 not a whole file")
    resumed = batch.sweep("landing", GRID, SEEDS, out, workers=2, options=OPTIONS, progress=False)
    _same_rows(resumed, uninterrupted)
    assert out.exists() and not parts.exists()
    # The runs stored before the kill were not run again: their wall times are the stored ones.
    merged = resumed.merge(before, on=["w20", "reel_speed", "seed"], suffixes=("", "_before"))
    assert len(merged) == stored and (merged.wall_time == merged.wall_time_before).all()


def test_ctrl_c_on_the_command_line_stops_promptly_and_resume_finishes(uninterrupted, tmp_path) -> None:
    spec = tmp_path / "sweep.toml"
    spec.write_text(SWEEP_TOML)
    out = tmp_path / "r.parquet"
    parts = tmp_path / "r.parquet.parts"
    args = ["sweep", str(spec), "--out", str(out), "--workers", "2"]
    proc = subprocess.Popen([*CLI, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    _wait_for_parts(proc, parts, 2)
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    proc.communicate(timeout=30)
    # Within one control sample of every run in flight, plus the interpreter's exit.
    assert time.monotonic() - sent < 5.0
    assert proc.returncode == 130
    assert not out.exists() and 2 <= _stored_rows(parts) < TOTAL
    # Without --resume an existing sweep is not touched.
    again = subprocess.run([*CLI, *args], capture_output=True, text=True, timeout=60)
    assert again.returncode == 2 and "--resume" in again.stderr and len(again.stderr.strip().splitlines()) == 1
    done = subprocess.run([*CLI, *args, "--resume", "--json"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    # The finished file holds the rows in the sweep's order, as the uninterrupted sweep's.
    _same_rows(batch.read(out), uninterrupted)


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ('scenario = "landing"\nseeds = 2\n[grid]\nw20 = [7.0]\nreel_sped = [-1.0]\n', "reel_sped"),
        ('scenario = "landing"\nseeds = 2\n[grid]\n', "grid"),
        ('scenario = "landing"\nseeds = 2\n[grid]\nw20 = {start = 9.0, stop = 7.0, step = 1.0}\n', "w20.stop"),
        ('scenario = "landing"\nseed = 2\n[grid]\nw20 = [7.0]\n', "seed"),
    ],
)
def test_a_bad_sweep_file_is_one_line_before_anything_runs(text, field, tmp_path) -> None:
    spec = tmp_path / "sweep.toml"
    spec.write_text(text)
    out = tmp_path / "r.parquet"
    r = subprocess.run([*CLI, "sweep", str(spec), "--out", str(out)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("kitevtol: error:") and field in lines[0], r.stderr
    assert not out.exists() and not (tmp_path / "r.parquet.parts").exists()


def test_an_unreadable_file_and_a_bad_scheduler_are_one_line_errors(tmp_path) -> None:
    junk = tmp_path / "junk.parquet"
    junk.write_bytes(b"not parquet")
    spec = tmp_path / "sweep.toml"
    spec.write_text('scenario = "landing"\nseeds = 1\n[grid]\nw20 = [8.0]\n')
    for args, says in [
        (["envelope", str(junk), "--out", str(tmp_path / "env")], "junk.parquet: not a readable Parquet file"),
        (["sweep", str(spec), "--out", str(junk), "--resume"], "junk.parquet: not a readable Parquet file"),
        (["sweep", str(spec), "--out", str(tmp_path / "b.parquet"), "--scheduler", "bogus"], "scheduler = 'bogus'"),
    ]:
        r = subprocess.run([*CLI, *args], capture_output=True, text=True, timeout=120)
        assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
        last = r.stderr.strip().splitlines()[-1]
        assert last.startswith("kitevtol: error:") and says in last, r.stderr
