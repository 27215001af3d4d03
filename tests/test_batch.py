"""Sweeps (kitevtol.batch, docs/batches.md): validation before anything runs, the derived
seeds, the same rows for any thread count, one row reproduced by ``kitevtol.run``, failed
runs kept and not rerun, the envelope table and its analytic boundaries.

The runs are short landings from 30 m (reel-in to 10 m, 0.05-0.4 s each): at W20 = 4 m/s
the shear gives less than the minimum parking wind at 30 m, so there is no parked start (a
failure at t = 0); at W20 = 8 m/s a reel-in at 3 m/s overshoots (paper Fig. 21).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import kitevtol
from kitevtol import batch
from kitevtol.batch import envelope
from kitevtol.batch.spec import Sweep, run_key

SCENARIO = "landing"
GRID = {"w20": [4.0, 8.0], "reel_speed": [-1.0, -3.0]}
OPTIONS = {"parking_altitude": 30.0, "min_tether_length": 10.0}
SEEDS = 3


def _same_rows(a, b) -> None:
    """Row by row, every column but the wall time (the one thing a rerun changes)."""
    cols = [c for c in a.columns if c != "wall_time"]
    assert list(a.columns) == list(b.columns)
    assert a[cols].equals(b[cols]), (a[cols].compare(b[cols]) if a.shape == b.shape else (a.shape, b.shape))


@pytest.fixture(scope="module")
def one_thread(tmp_path_factory):
    out = tmp_path_factory.mktemp("one") / "r.parquet"
    return batch.sweep(SCENARIO, GRID, SEEDS, out, workers=1, options=OPTIONS, progress=False), out


def test_seed_derivation_matches_an_independent_implementation() -> None:
    """FNV-1a 64 over the key's bytes from the offset basis xor the seed, SplitMix64's
    finaliser, one bit shifted out: written again here in Python, compared bit for bit."""
    mask = (1 << 64) - 1

    def derived(seed: int, key: str) -> int:
        h = 0xCBF29CE484222325 ^ seed
        for b in key.encode():
            h = ((h ^ b) * 0x100000001B3) & mask
        h = ((h ^ (h >> 30)) * 0xBF58476D1CE4E5B9) & mask
        h = ((h ^ (h >> 27)) * 0x94D049BB133111EB) & mask
        return (h ^ (h >> 31)) >> 1

    records: list[dict] = []
    spec = Sweep.make("landing", {"w20": [4.0]}, [0, 5, 2**63 - 1])
    kitevtol._core.run_batch([r.job(spec.scenario) for r in spec.runs()], records.extend, threads=1)
    assert sorted((r["index"], r["turbulence_seed"]) for r in records) == [(i, derived(s, '{"w20": 4.0}')) for i, s in enumerate([0, 5, 2**63 - 1])]


def test_keys_ignore_int_or_float_and_field_order() -> None:
    assert run_key({"w20": 8, "reel_speed": 1}) == run_key({"reel_speed": 1.0, "w20": 8.0}) == '{"reel_speed": 1.0, "w20": 8.0}'
    spec = Sweep.make("landing", {"w20": {"start": 6, "stop": 7, "step": 0.5}}, 2)
    assert spec.grid["w20"] == (6.0, 6.5, 7.0)
    assert [r.seed for r in spec.runs()] == [0, 1] * 3
    assert Sweep.make("landing", {"reel_speed": {"start": -2, "stop": -1, "num": 3}}, [7]).grid["reel_speed"] == (-2.0, -1.5, -1.0)


@pytest.mark.parametrize(
    ("grid", "seeds", "options", "field"),
    [
        ({"w2O": [5.0]}, 1, None, "w2O"),  # unknown field
        ({"kite.areaa": [10.0]}, 1, None, "kite.areaa"),  # unknown configuration field
        ({}, 1, None, "grid"),  # empty grid
        ({"w20": []}, 1, None, "w20"),  # a field without values
        ({"w20": {"start": 8, "stop": 6, "step": 1}}, 1, None, "w20.stop"),  # bad range
        ({"w20": {"start": 6, "stop": 8, "step": 0}}, 1, None, "w20.step"),
        ({"w20": {"start": 6, "stop": 8}}, 1, None, "w20"),
        ({"w20": [7.0, 7]}, 1, None, "w20"),  # a repeated value
        ({"w20": [7.0, 40.0]}, 1, None, "w20"),  # out of the engine's range [0, 30]
        ({"release_altitude": [100.0]}, 1, None, "release_altitude"),  # not a landing parameter
        ({"kite.area": [-1.0]}, 1, None, "kite.area"),
        ({"wind.w20": [7.0]}, 1, None, "wind.w20"),  # replaced by the scenario's w20
        ({"seed": [1, 2]}, 1, None, "seed"),
        ({"w20": [7.0]}, 0, None, "seeds"),
        ({"w20": [7.0]}, [1, 1], None, "seeds"),
        ({"w20": [7.0]}, 1, {"w20": 7.0}, "options.w20"),  # fixed and swept
    ],
)
def test_a_bad_sweep_is_refused_naming_the_field(grid, seeds, options, field, tmp_path) -> None:
    out = tmp_path / "r.parquet"
    with pytest.raises(kitevtol.ConfigError) as err:
        batch.sweep("landing", grid, seeds, out, options=options, progress=False)
    assert err.value.field == field, str(err.value)
    assert "\n" not in str(err.value)
    assert not out.exists() and not (tmp_path / "r.parquet.parts").exists()


def test_same_rows_for_one_and_two_threads(one_thread, tmp_path) -> None:
    df1, _ = one_thread
    df2 = batch.sweep(SCENARIO, GRID, SEEDS, tmp_path / "r.parquet", workers=2, options=OPTIONS, progress=False)
    _same_rows(df1, df2)
    assert list(df1.columns[:3]) == ["w20", "reel_speed", "seed"]
    assert len(df1) == 2 * 2 * SEEDS
    assert df1["seed"].tolist() == [0, 1, 2] * 4
    # W20 = 4 m/s: the shear at 30 m is below the minimum parking wind (Fig. 4), no start.
    assert kitevtol.wind.shear_speed([30.0], 4.0)[0] < kitevtol.analysis.min_wind_speed()[0]
    weak = df1[df1.w20 == 4.0]
    assert (weak.reason == "no_parking_equilibrium").all() and (weak.t_end == 0.0).all()
    # W20 = 8 m/s, reel-in at 3 m/s: the kite overshoots the ground station (Fig. 21).
    fast = df1[(df1.w20 == 8.0) & (df1.reel_speed == -3.0)]
    assert (fast.reason == "overshoot").all() and (fast.max_elevation > math.pi / 2).all()
    # Different seeds fly in different turbulence: the peak tether forces differ.
    flown = df1[df1.w20 == 8.0]
    assert flown.peak_tether_force.nunique() == len(flown)
    assert df1.turbulence_seed.nunique() == len(df1)


def test_the_finished_file_is_in_the_sweeps_order(tmp_path) -> None:
    # Two threads finish the runs in no fixed order; the parts are in that order, the
    # finished file and the DataFrame in the sweep's.
    out = tmp_path / "r.parquet"
    df = batch.sweep(SCENARIO, GRID, SEEDS, out, workers=2, options=OPTIONS, progress=False)
    on_disk = batch.read(out)
    assert list(zip(on_disk.w20, on_disk.reel_speed, on_disk.seed, strict=True)) == list(zip(df.w20, df.reel_speed, df.seed, strict=True))
    assert df[["w20", "reel_speed"]].drop_duplicates().values.tolist() == [[4.0, -1.0], [4.0, -3.0], [8.0, -1.0], [8.0, -3.0]]


def test_kept_series_are_the_series_of_kitevtol_run(one_thread, tmp_path) -> None:
    out = tmp_path / "s.parquet"
    grid = {"w20": [4.0, 8.0], "reel_speed": [-3.0]}
    df = batch.sweep(SCENARIO, grid, 2, out, workers=2, options=OPTIONS, progress=False, series=True)
    files = sorted((tmp_path / "s.parquet.series").glob("run-*.parquet"))
    assert len(files) == len(df) == 4
    row = df[(df.w20 == 8.0) & (df.seed == 1)].iloc[0]
    kept = batch.read_series(out, seed=1, w20=8.0, reel_speed=-3.0)
    assert kept.attrs["run"] == {"params": {"w20": 8.0, "reel_speed": -3.0}, "seed": 1, "turbulence_seed": int(row.turbulence_seed)}
    r = kitevtol.run(SCENARIO, seed=int(row.turbulence_seed), w20=8.0, reel_speed=-3.0, **OPTIONS)
    # The same bits as the run alone: the series are the run's own.
    assert kept["t"].to_numpy().tobytes() == r.t.tobytes() and kept["t"].iloc[-1] == pytest.approx(row.t_end, abs=0.05)
    assert np.array_equal(kept["tether_force"], r.tether_force)
    assert np.array_equal(kept[["kite_position_x", "kite_position_y", "kite_position_z"]], r.kite_position)
    assert np.array_equal(kept["kcu_z"], r.positions[:, r.point_names.index("kcu"), 2])
    # A run without a start (W20 = 4 m/s) keeps its empty series; off by default, no folder.
    assert len(batch.read_series(out, seed=0, w20=4.0, reel_speed=-3.0)) == 0
    assert not (one_thread[1].parent / "r.parquet.series").exists()
    with pytest.raises(kitevtol.IoError, match="no series of the run"):
        batch.read_series(out, seed=5, w20=8.0, reel_speed=-3.0)
    # Started afresh, the sweep drops the old series with its rows.
    batch.sweep(SCENARIO, {"w20": [4.0]}, 1, out, options=OPTIONS, progress=False, resume=False)
    assert not (tmp_path / "s.parquet.series").exists()


def test_an_unreadable_results_file_is_an_io_error_naming_it(tmp_path) -> None:
    junk = tmp_path / "junk.parquet"
    junk.write_bytes(b"not parquet at all")
    with pytest.raises(kitevtol.IoError, match="junk.parquet: not a readable Parquet file"):
        batch.read(junk)
    with pytest.raises(kitevtol.IoError, match="junk.parquet: not a readable Parquet file"):
        batch.sweep(SCENARIO, {"w20": [4.0]}, 1, junk, options=OPTIONS, progress=False)


def test_a_row_is_the_run_of_its_turbulence_seed(one_thread) -> None:
    df, _ = one_thread
    row = df[(df.w20 == 8.0) & (df.reel_speed == -1.0) & (df.seed == 1)].iloc[0]
    r = kitevtol.run(SCENARIO, seed=int(row.turbulence_seed), w20=8.0, reel_speed=-1.0, **OPTIONS)
    assert (r.success, r.reason, r.t_end) == (row.success, row.reason, row.t_end)
    for name, value in r.metrics.items():
        assert (value is None and math.isnan(row[name])) or value == row[name], name


def test_a_finished_sweep_is_read_back_and_not_rerun(one_thread) -> None:
    df, out = one_thread
    assert out.exists() and not out.with_name("r.parquet.parts").exists()
    again = batch.sweep(SCENARIO, GRID, SEEDS, out, workers=2, options=OPTIONS, progress=False)
    # Identical wall times: nothing ran again, the failed runs included.
    assert again.equals(df)
    _same_rows(batch.read(out), df)


def test_a_grown_grid_runs_only_the_new_points(one_thread, tmp_path) -> None:
    df, out = one_thread
    copy = tmp_path / "r.parquet"
    copy.write_bytes(out.read_bytes())
    grown = batch.sweep(SCENARIO, {"w20": [4.0, 8.0], "reel_speed": [-1.0, -3.0, -2.0]}, SEEDS, copy, workers=2, options=OPTIONS, progress=False)
    old = grown[grown.reel_speed != -2.0].reset_index(drop=True)
    assert old.equals(df)  # wall times too: reused, not rerun
    assert len(grown) == 18


def test_another_sweep_in_the_same_file_is_refused(one_thread) -> None:
    _, out = one_thread
    with pytest.raises(kitevtol.ConfigError) as err:
        batch.sweep(SCENARIO, GRID, SEEDS, out, options={"time_limit": 11.0}, progress=False)
    assert err.value.field == "out"


def test_wilson_interval_by_hand() -> None:
    # p = 1/2, n = 10, z = 1.96: centre 1/2, half-width z/(1 + z²/n)·√(1/40 + z²/400).
    lo, hi = envelope.wilson([5, 0, 10], [10, 10, 10])
    z = envelope.Z95
    half = z / (1 + z * z / 10) * math.sqrt(0.025 + z * z / 400)
    np.testing.assert_allclose([lo[0], hi[0]], [0.5 - half, 0.5 + half], rtol=1e-14)
    np.testing.assert_allclose([lo[0], hi[0]], [0.2366, 0.7634], atol=1e-4)
    # No success in 10: [0, z²/(n + z²)] = [0, 0.2775]; all 10: its mirror.
    np.testing.assert_allclose([lo[1], hi[1], lo[2], hi[2]], [0.0, z * z / (10 + z * z), 10 / (10 + z * z), 1.0], atol=1e-12)


def test_envelope_table_counts_every_seed(one_thread) -> None:
    df, _ = one_thread
    cells = envelope.table(df)
    assert len(cells) == 4 and (cells.n == SEEDS).all()
    assert (cells[cells.w20 == 4.0].p == 0.0).all()
    assert (cells.successes == df.groupby(["w20", "reel_speed"]).success.sum().values).all()


def test_boundaries_pass_through_the_papers_numbers(config) -> None:
    # Fig. 9: h_r = 170 m needs W20 >= 4.76 m/s for v_w,req = 8 m/s.
    lines = envelope.boundaries("assisted-launch", config, {}, np.array([4.0, 6.0]), np.array([100.0, 170.0]))
    (w, h), = lines.values()
    assert w[-1] == pytest.approx(4.76, abs=0.01) and h[-1] == 170.0
    # Landing: at the W20 whose shear gives 8 m/s at 100 m, the fastest reel-in with
    # β <= 90° is -1.65 m/s (docs/analysis.md).
    w8 = float(kitevtol.wind.min_w20(100.0, 8.0))
    lines = envelope.boundaries("landing", config, {}, np.array([w8, w8]), np.array([-3.0, -0.5]))
    park, fastest = lines.values()
    assert fastest[1][0] == pytest.approx(-1.65, abs=0.01)
    # The minimum parking wind at 100 m: 6.38 m/s at the kite (Fig. 4).
    v_park = kitevtol.analysis.min_wind_speed()[0]
    assert kitevtol.wind.shear_speed([100.0], park[0][0])[0] == pytest.approx(v_park, rel=1e-9)
    assert v_park == pytest.approx(6.377, abs=1e-3)


def test_envelope_writes_the_table_and_a_map(one_thread, tmp_path) -> None:
    _, out = one_thread
    written = envelope.write(out, tmp_path / "maps")
    assert [p.name for p in written] == ["envelope.csv", "envelope.png"]
    assert all(p.stat().st_size > 0 for p in written)


def test_a_configuration_field_in_the_grid_reaches_the_engine(tmp_path) -> None:
    # At W20 = 4.4 m/s the wind at 30 m is too weak to park the paper's kite (6.21 kg), while
    # one of half its mass finds a parked start (lower weight, lower minimum wind, Fig. 4).
    df = batch.sweep(SCENARIO, {"kite.mass": [6.21, 3.1]}, 1, tmp_path / "r.parquet", options={**OPTIONS, "w20": 4.4}, progress=False)
    assert df["kite.mass"].tolist() == [6.21, 3.1]
    assert df.reason[0] == "no_parking_equilibrium" and df.t_end[0] == 0.0
    assert df.reason[1] != "no_parking_equilibrium" and df.t_end[1] > 1.0


def test_a_grid_field_named_like_a_metric_keeps_both_columns(tmp_path) -> None:
    # release_altitude is the assisted launch's h_r and a metric: the grid value stays under
    # its name, the metric moves to release_altitude_measured (no release within 1 s: NaN).
    df = batch.sweep("assisted-launch", {"release_altitude": [100.0, 130.0]}, 1, tmp_path / "r.parquet", options={"time_limit": 1.0}, progress=False)
    assert df["release_altitude"].tolist() == [100.0, 130.0]
    assert df["release_altitude_measured"].isna().all() and df["peak_link_force"].notna().all()
    assert list(df.columns).count("release_altitude") == 1


def test_the_progress_line_counts_failures_and_is_quiet_off_a_terminal() -> None:
    import io

    from kitevtol.batch.progress import Progress

    shown, quiet = io.StringIO(), io.StringIO()
    bar = Progress(total=10, done_before=2, failed_before=1, enabled=True, stream=shown)
    bar.update([{"success": True}, {"success": False}])
    Progress(10, 0, 0, enabled=False, stream=quiet).update([{"success": False}])
    bar.draw(final=True)
    line = shown.getvalue().split("\r")[-1]
    assert line.startswith("sweep: 4/10 runs, 2 failed, ") and line.endswith(" left\n")
    assert quiet.getvalue() == ""


def test_an_errored_run_is_a_row_and_is_not_rerun(tmp_path) -> None:
    # A 500 kg kite: every field is in its range, but no drone can be sized for it (eq. 9 has
    # no fixed point), so the engine raises NoSolutionError, which a single kitevtol.run
    # propagates; in a sweep it is a row with reason "error".
    out = tmp_path / "r.parquet"
    grid = {"kite.mass": [500.0]}
    df = batch.sweep("assisted-launch", grid, 2, out, options={"time_limit": 1.0}, progress=False)
    assert (df.reason == "error").all() and (~df.success).all()
    assert df.message.str.startswith("no solution: eq. 9 has no fixed point").all()
    assert df[["t_end", "wall_time", "peak_tether_force"]].isna().all().all()
    heavy = kitevtol.SystemConfig.default()
    heavy.kite.mass = 500.0
    with pytest.raises(kitevtol.NoSolutionError):
        kitevtol.run("assisted-launch", config=heavy, seed=int(df.turbulence_seed[0]), time_limit=1.0)
    # Resumed: both runs count as done, nothing runs again.
    written = out.stat().st_mtime_ns
    assert batch.sweep("assisted-launch", grid, 2, out, options={"time_limit": 1.0}, progress=False).equals(df)
    assert out.stat().st_mtime_ns == written
