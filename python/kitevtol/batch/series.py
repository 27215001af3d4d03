"""The time series of a sweep's runs, kept on request (``sweep(..., series=True)``, off by
default): one Parquet file per run in the folder ``<out>.series/`` beside the results file.

A run's file is named by a hash of its grid values and its sweep seed, so a resumed sweep or
another backend writes the same run to the same name; it is written under a temporary name,
flushed and renamed into place before the run's row is stored, so a row in the results
always has its series, and a killed sweep leaves no half-written file. The columns are the
recorded signals of :func:`kitevtol.run` at the output rate (SI units, radians, W frame):
``t``, ``phase`` (the phase's index in ``kitevtol.scenario``), the scalar signals, each
3-vector as ``<name>_x``, ``<name>_y``, ``<name>_z`` and every point's position as
``<point>_x`` … (``tether_1_x``, ``kcu_z``, ``drone_y``, …). The schema metadata holds the
run's grid values, sweep seed and turbulence seed.
"""

from __future__ import annotations

import hashlib
import json
import os
import pathlib
import shutil
from collections.abc import Mapping
from typing import Any

import numpy as np

from ..errors import IoError
from .spec import Run, run_key
from .store import _pyarrow, read_table, write_atomic

META_KEY = b"kitevtol.run"
"""Schema metadata key of the run's identity (JSON: ``params``, ``seed``, ``turbulence_seed``)."""


def series_folder(out: str | os.PathLike[str]) -> pathlib.Path:
    """The folder of the series files of the results file ``out``."""
    path = pathlib.Path(out)
    return path.with_name(path.name + ".series")


def clear(out: str | os.PathLike[str]) -> None:
    """Deletes the series files of ``out`` (a sweep started afresh)."""
    shutil.rmtree(series_folder(out), ignore_errors=True)


def file_name(key: str, seed: int) -> str:
    """The file of the run with canonical grid values ``key`` and sweep seed ``seed``."""
    digest = hashlib.sha256(f"{key}#{seed}".encode()).hexdigest()[:24]
    return f"run-{digest}.parquet"


def _columns(series: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """The recorded columns of one run as flat 1-D arrays, in their recorded order."""
    out: dict[str, np.ndarray] = {}
    for name, value in series.items():
        if name == "point_names":
            continue
        a = np.asarray(value)
        if name == "positions":
            for i, point in enumerate(series["point_names"]):
                for j, axis in enumerate("xyz"):
                    out[f"{point}_{axis}"] = a[:, i, j]
        elif a.ndim == 2:
            for j, axis in enumerate("xyz"):
                out[f"{name}_{axis}"] = a[:, j]
        else:
            out[name] = a
    return out


def write(out: str | os.PathLike[str], run: Run, turbulence_seed: int, series: Mapping[str, Any]) -> None:
    """Stores the recorded ``series`` of ``run`` (as ``kitevtol._core.run_batch`` hands it
    over) in its file under :func:`series_folder` of ``out``."""
    pa, _ = _pyarrow()
    folder = series_folder(out)
    folder.mkdir(parents=True, exist_ok=True)
    identity = {"params": run.params, "seed": run.seed, "turbulence_seed": turbulence_seed}
    table = pa.table(_columns(series))
    table = table.replace_schema_metadata({META_KEY: json.dumps(identity, sort_keys=True).encode()})
    write_atomic(table, folder / file_name(run.key, run.seed))


def read_series(out: str | os.PathLike[str], seed: int, **params: Any) -> Any:
    """The time series of one run of the sweep in ``out`` (kept with ``series=True``), the
    run given by its sweep ``seed`` and its grid values by field, as a pandas DataFrame
    (columns as in this module's description; ``df.attrs["run"]`` the run's grid values,
    seeds). An ``IoError`` names the file when there is none for that run."""
    path = series_folder(out) / file_name(run_key(params), seed)
    if not path.exists():
        raise IoError(f"{path}: no series of the run {run_key(params)} with seed {seed} (kept only with series=True)")
    table = read_table(path)
    frame = table.to_pandas()
    frame.attrs["run"] = json.loads((table.schema.metadata or {}).get(META_KEY, b"null"))
    return frame
