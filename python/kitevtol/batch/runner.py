"""``sweep()``: a sweep run to its end, resumable, its rows streamed to Parquet."""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping, Sequence
from typing import Any

from ..config import SystemConfig
from . import series as series_store
from .backends import run_dask, run_local
from .progress import Progress
from .spec import Run, Sweep, column_type, run_key
from .store import Store, result_column


def _row(run: Run, record: Mapping[str, Any]) -> dict[str, Any]:
    results = {result_column(name, run.params): value for name, value in record.items()}
    return {**run.params, "seed": run.seed, **results}


def sweep(
    scenario: str | Sweep,
    grid: Mapping[str, Any] | None = None,
    seeds: int | Sequence[int] = 1,
    out: str | os.PathLike[str] = "results.parquet",
    workers: int | None = None,
    scheduler: Any = None,
    resume: bool = True,
    *,
    options: Mapping[str, Any] | None = None,
    config: SystemConfig | None = None,
    chunk_size: int | None = None,
    progress: bool | None = None,
    series: bool = False,
) -> Any:
    """Runs every grid point of ``grid`` (field → list of values, or a range; see
    :mod:`kitevtol.batch.spec`) once per seed of ``seeds`` (a count n: seeds 0 … n-1, or a
    list) for ``scenario`` (a name, or a :class:`Sweep` that replaces ``grid``, ``seeds``,
    ``options`` and ``config``), with the fixed ``options`` on the system ``config``, and
    returns the results as a pandas DataFrame, one row per run in the sweep's order: one
    column per grid field, ``seed``, ``turbulence_seed`` (the ``wind.seed`` the run used:
    ``kitevtol.run(scenario, seed=turbulence_seed, **params)`` repeats it), ``success``,
    ``reason`` (``"error"`` for a run the engine refused or that failed to start),
    ``message``, ``t_end`` [s], one column per metric (SI units, radians; missing: did not
    happen; ``<name>_measured`` where a grid field has the metric's name, as
    ``release_altitude``) and ``wall_time`` [s]. The finished ``out`` holds the same rows in
    the same order.

    Runs go to the engine's thread pool (``workers`` threads, default one per core), or to
    a Dask cluster with ``scheduler`` (``"local"`` for a LocalCluster of ``workers``
    processes, an address, a cluster or a Client), ``chunk_size`` runs per task. Finished
    runs are on disk as soon as they are delivered (:mod:`kitevtol.batch.store`); with
    ``resume`` the runs already in ``out`` are not run again (failed and errored ones
    included), without it ``out`` (and its series) is started afresh. ``progress``: the
    progress line on standard error (default: when it is a terminal). Everything is
    validated before the first run (ConfigError naming the field).

    With ``series`` the time series of every run this call computes are kept too, one
    Parquet file per run in ``<out>.series/`` (:mod:`kitevtol.batch.series`; read one back
    with :func:`kitevtol.batch.read_series`); runs already in ``out`` keep what they had."""
    spec = scenario if isinstance(scenario, Sweep) else Sweep.make(scenario, grid or {}, seeds, options, config)
    runs = spec.runs()
    store = Store(out, spec.identity(), {field: column_type(values) for field, values in spec.grid.items()})
    if not resume:
        store.clear()
        series_store.clear(out)
    stored = store.read()
    done: dict[tuple[str, int], bool] = {}
    if stored is not None:
        rows = stored.select([*spec.grid, "seed", "success"]).to_pylist()
        done = {(run_key({f: r[f] for f in spec.grid}), r["seed"]): r["success"] for r in rows}
    wanted = {(r.key, r.seed) for r in runs}
    pending = [r for r in runs if (r.key, r.seed) not in done]
    before = [ok for k, ok in done.items() if k in wanted]
    bar = Progress(len(runs), len(before), sum(not ok for ok in before), sys.stderr.isatty() if progress is None else progress)

    def deliver(pairs: list[tuple[Run, dict[str, Any]]]) -> None:
        # The series first: a stored row always has its series file.
        for run, record in pairs:
            kept = record.pop("series", None)
            if kept is not None:
                series_store.write(out, run, record["turbulence_seed"], kept)
        rows = [_row(run, record) for run, record in pairs]
        store.write_part(rows)
        bar.update(rows)

    if pending:
        bar.draw()
        try:
            if scheduler is None:
                run_local(pending, spec.scenario, workers, deliver, series)
            else:
                run_dask(pending, spec.scenario, scheduler, workers, chunk_size, deliver, series)
        finally:
            bar.draw(final=True)
    table = store.read()
    keys = [f"{run_key({f: r[f] for f in spec.grid})}#{r['seed']}" for r in table.select([*spec.grid, "seed"]).to_pylist()]
    if store.parts.exists():
        # Into the sweep's order; rows of runs this sweep no longer asks for go last.
        position = {f"{r.key}#{r.seed}": i for i, r in enumerate(runs)}
        order = sorted(range(len(keys)), key=lambda i: (position.get(keys[i], len(runs)), i))
        table, keys = table.take(order), [keys[i] for i in order]
        store.finish(table)
    frame = table.to_pandas()
    frame.index = keys
    frame = frame[~frame.index.duplicated()]
    result = frame.loc[[f"{r.key}#{r.seed}" for r in runs]].reset_index(drop=True)
    result.attrs["sweep"] = spec.identity()
    return result
