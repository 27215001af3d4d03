"""Where the runs of a sweep execute: on this machine's cores (the engine's rayon pool,
GIL released), or as tasks of a ``dask.distributed`` cluster, one task per chunk of runs.
Both hand each finished group of runs to ``deliver`` as ``(run, record)`` pairs; a run gives
the same record on either, as its turbulence seed derives from its sweep seed and its
parameters only."""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from typing import Any

from .. import _core
from ..errors import ConfigError
from .spec import Run

Deliver = Callable[[list[tuple[Run, dict[str, Any]]]], None]


def run_local(runs: Sequence[Run], scenario: str, workers: int | None, deliver: Deliver, series: bool = False) -> None:
    """Runs on a pool of ``workers`` threads (``None``: one per core); with ``series`` the
    records carry the runs' time series. Ctrl-C stops the runs within one control sample and
    raises KeyboardInterrupt; the groups delivered before are kept."""
    if workers is not None and not 1 <= workers <= 1024:
        raise ConfigError(f"workers = {workers}: must be in [1, 1024]", "workers", str(workers), "an integer in [1, 1024]")
    _core.run_batch([r.job(scenario) for r in runs], lambda records: deliver([(runs[rec.pop("index")], rec) for rec in records]), threads=workers or 0, series=series)


def run_chunk(jobs: list[tuple[str, str, str, int, str]], series: bool = False) -> list[dict[str, Any]]:
    """One Dask task: the chunk's runs one after the other (the cluster's workers are the
    parallelism), their records (with their series, if asked for) in a list."""
    records: list[dict[str, Any]] = []
    _core.run_batch(jobs, records.extend, threads=1, series=series)
    return records


def _client(scheduler: Any, workers: int | None) -> tuple[Any, list[Any]]:
    """A ``distributed.Client`` for ``scheduler`` (``"local"``: a new LocalCluster of
    ``workers`` processes of one thread; an address; a cluster; a Client) and what to close
    after the sweep."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise ImportError("the Dask backend needs dask.distributed: pip install 'kitevtol[dask]'") from None
    if isinstance(scheduler, Client):
        return scheduler, []
    if scheduler == "local":
        cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
        return client, [client, cluster]
    if isinstance(scheduler, str) or hasattr(scheduler, "scheduler_address"):
        try:
            client = Client(scheduler)
        except (ValueError, OSError) as e:  # a malformed address, or no scheduler there
            raise ConfigError(f"scheduler = {scheduler!r}: {e}", "scheduler", repr(scheduler), "'local' or the address of a running Dask scheduler (tcp://host:8786)") from None
        return client, [client]
    raise ConfigError(f"scheduler must be 'local', an address, a Dask cluster or a Client, not {type(scheduler).__name__}", "scheduler", repr(scheduler), "'local', an address, a cluster or a Client")


def run_dask(runs: Sequence[Run], scenario: str, scheduler: Any, workers: int | None, chunk_size: int | None, deliver: Deliver, series: bool = False) -> None:
    """Runs as tasks on a Dask cluster, ``chunk_size`` runs a task (default: about four
    tasks per worker thread, at most 50 runs a task); each finished task is delivered as
    it completes. Ctrl-C cancels the tasks not finished."""
    from distributed import as_completed

    client, owned = _client(scheduler, workers)
    futures: dict[Any, Sequence[Run]] = {}
    try:
        threads = max(1, sum(client.nthreads().values()))
        size = chunk_size or min(50, max(1, math.ceil(len(runs) / (4 * threads))))
        if size < 1:
            raise ConfigError(f"chunk_size = {size}: must be >= 1", "chunk_size", str(size), ">= 1")
        for i in range(0, len(runs), size):
            chunk = runs[i : i + size]
            futures[client.submit(run_chunk, [r.job(scenario) for r in chunk], series, pure=False)] = chunk
        for future in as_completed(list(futures)):
            chunk = futures.pop(future)
            deliver([(chunk[rec.pop("index")], rec) for rec in future.result()])
    finally:
        if futures:
            client.cancel(list(futures))
        for thing in owned:
            thing.close()
