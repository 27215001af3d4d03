"""The Dask backend (docs/batches.md): the same sweep on a LocalCluster of two worker
processes, one task per chunk of runs, gives the rows of the engine's own thread pool."""

from __future__ import annotations

import pytest

from kitevtol import batch
from kitevtol import errors as batch_errors

distributed = pytest.importorskip("distributed")

GRID = {"w20": [4.0, 8.0], "reel_speed": [-1.0, -3.0]}
OPTIONS = {"parking_altitude": 30.0, "min_tether_length": 10.0}


def test_a_local_cluster_of_two_processes_gives_the_local_rows(tmp_path) -> None:
    local = batch.sweep("landing", GRID, 3, tmp_path / "local.parquet", workers=2, options=OPTIONS, progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        on_dask = batch.sweep("landing", GRID, 3, tmp_path / "dask.parquet", scheduler=cluster, chunk_size=5, options=OPTIONS, progress=False)
        # Chunks of 5 from 12 runs: 3 tasks, spread over both worker processes.
        assert len(cluster.workers) == 2
    cols = [c for c in local.columns if c != "wall_time"]
    assert local[cols].equals(on_dask[cols])
    assert len(on_dask) == 12 and (on_dask[on_dask.w20 == 4.0].reason == "no_parking_equilibrium").all()
    # The files too, row by row, in the sweep's order.
    assert batch.read(tmp_path / "local.parquet")[cols].equals(batch.read(tmp_path / "dask.parquet")[cols])


def test_series_through_dask_are_the_local_ones(tmp_path) -> None:
    grid = {"w20": [8.0], "reel_speed": [-3.0]}
    batch.sweep("landing", grid, 2, tmp_path / "local.parquet", workers=1, options=OPTIONS, progress=False, series=True)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        batch.sweep("landing", grid, 2, tmp_path / "dask.parquet", scheduler=cluster, chunk_size=1, options=OPTIONS, progress=False, series=True)
    for seed in (0, 1):
        local = batch.read_series(tmp_path / "local.parquet", seed=seed, w20=8.0, reel_speed=-3.0)
        on_dask = batch.read_series(tmp_path / "dask.parquet", seed=seed, w20=8.0, reel_speed=-3.0)
        assert len(local) > 50 and local.equals(on_dask)  # seconds of flight at 10 Hz


def test_a_bad_scheduler_address_is_a_config_error(tmp_path) -> None:
    with pytest.raises(batch_errors.ConfigError, match="scheduler") as info:
        batch.sweep("landing", {"w20": [8.0]}, 1, tmp_path / "r.parquet", scheduler="bogus", options=OPTIONS, progress=False)
    assert info.value.field == "scheduler"
