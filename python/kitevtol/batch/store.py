"""The results of a sweep on disk (Parquet, pyarrow), safe against a kill at any moment.

A sweep writing ``results.parquet`` keeps its finished runs in the folder
``results.parquet.parts/`` while it runs: each group of finished runs becomes one small
Parquet file, written under a temporary name, flushed to the disk (``fsync``) and only then
renamed to ``part-*.parquet`` (a rename is atomic), so a part file is complete or absent. A
killed write leaves at most a ``*.tmp`` file, which the next read deletes. When every run of
the sweep is done, all rows are written to ``results.parquet`` the same way and the parts
folder is removed. Reading takes the file and the parts together; every file carries the
sweep's identity (scenario, grid fields, fixed options, system) in its schema metadata, and
a file of another sweep is refused rather than mixed in.
"""

from __future__ import annotations

import itertools
import json
import os
import pathlib
import shutil
import time
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from .. import _core
from ..errors import ConfigError, IoError

META_KEY = b"kitevtol.sweep"
"""Schema metadata key of the sweep's identity (JSON)."""

READ_GROUP = 50
"""Files read before their rows are combined (:meth:`Store.read`)."""

RESULT_COLUMNS = ("seed", "turbulence_seed", "success", "reason", "message", "t_end")
"""The columns after the grid fields; the metrics and ``wall_time`` follow."""

METRICS: tuple[str, ...] = tuple(_core.batch_metric_names())
"""The metrics, in the engine's order (docs/scenarios.md)."""


def result_column(name: str, grid: Iterable[str]) -> str:
    """The column of the run's result ``name``: the name itself, or ``<name>_measured`` where
    a grid field has that name (``release_altitude`` is the assisted launch's set h_r and also
    the metric of the altitude the kite is released at)."""
    return f"{name}_measured" if name in grid else name


def _pyarrow() -> Any:
    try:
        import pyarrow as pa  # type: ignore[import-untyped]
        import pyarrow.parquet as pq  # type: ignore[import-untyped]
    except ImportError:
        raise ImportError("kitevtol.batch needs pyarrow and pandas: pip install 'kitevtol[batch]'") from None
    return pa, pq


def parts_folder(out: pathlib.Path) -> pathlib.Path:
    """The folder of the part files of ``out``."""
    return out.with_name(out.name + ".parts")


def _fsync_dir(folder: pathlib.Path) -> None:
    fd = os.open(folder, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


class Store:
    """The Parquet file ``out`` and its parts, for the sweep with ``identity`` and the grid
    columns ``fields`` (each with its pyarrow type name: ``float64``, ``int64``, ``bool``,
    ``string``)."""

    def __init__(self, out: str | os.PathLike[str], identity: Mapping[str, Any], fields: Mapping[str, str]) -> None:
        pa, _ = _pyarrow()
        self.out = pathlib.Path(out)
        self.parts = parts_folder(self.out)
        self.identity = json.loads(json.dumps(identity))
        columns = [(name, getattr(pa, kind)()) for name, kind in fields.items()]
        columns += [("seed", pa.int64()), ("turbulence_seed", pa.int64()), ("success", pa.bool_()), ("reason", pa.string()), ("message", pa.string()), ("t_end", pa.float64())]
        columns += [(result_column(name, fields), pa.float64()) for name in (*METRICS, "wall_time")]
        self.schema = pa.schema(columns, metadata={META_KEY: json.dumps(self.identity, sort_keys=True).encode()})
        self._counter = itertools.count()

    def clear(self) -> None:
        """Deletes ``out`` and its parts."""
        self.out.unlink(missing_ok=True)
        shutil.rmtree(self.parts, ignore_errors=True)

    def read(self) -> Any:
        """Every row stored so far (``out`` and the parts) as one pyarrow Table, or ``None``
        when there is none; ConfigError (field ``out``) for a file of another sweep.

        The parts are read :data:`READ_GROUP` at a time and each group combined into one chunk
        per column: a table of thousands of one-row chunks costs far more memory than its
        rows (reading 3 000 one-row parts raises the resident size by 59 MiB all at once, by
        11 MiB in groups of 50)."""
        pa, _ = _pyarrow()
        groups = []
        files = _files(self.out)
        for start in range(0, len(files), READ_GROUP):
            tables = [self._read_file(path) for path in files[start : start + READ_GROUP]]
            groups.append(pa.concat_tables(tables).combine_chunks())
        return pa.concat_tables(groups).combine_chunks() if groups else None

    def _read_file(self, path: pathlib.Path) -> Any:
        table = read_table(path)
        found = json.loads((table.schema.metadata or {}).get(META_KEY, b"null"))
        if found != self.identity:
            raise ConfigError(
                f"{path} holds results of another sweep (scenario, grid fields, fixed options or system differ): "
                "write to another file, or start afresh (resume=False, or without --resume)",
                "out", str(path), "a file of this sweep",
            )
        return table.cast(self.schema)

    def write_part(self, rows: Sequence[Mapping[str, Any]]) -> None:
        """Stores ``rows`` as one part file (written, flushed, then renamed into place)."""
        if not rows:
            return
        self.parts.mkdir(parents=True, exist_ok=True)
        name = f"part-{time.time_ns():020d}-{os.getpid()}-{next(self._counter):06d}.parquet"
        write_atomic(self._table(rows), self.parts / name)

    def finish(self, table: Any) -> None:
        """Writes ``table`` (every row of the sweep) to ``out`` and removes the parts."""
        write_atomic(table.cast(self.schema), self.out)
        shutil.rmtree(self.parts, ignore_errors=True)

    def _table(self, rows: Sequence[Mapping[str, Any]]) -> Any:
        pa, _ = _pyarrow()
        return pa.Table.from_pylist([{name: row.get(name) for name in self.schema.names} for row in rows], schema=self.schema)


def write_atomic(table: Any, path: pathlib.Path) -> None:
    """Writes ``table`` to ``path`` as Parquet under a temporary name, flushed to the disk,
    then renamed into place: ``path`` is complete or absent, whenever the process dies."""
    _, pq = _pyarrow()
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with open(tmp, "wb") as fh:
            pq.write_table(table, fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    _fsync_dir(path.parent)


def read_table(path: pathlib.Path) -> Any:
    """The Parquet file ``path`` as a pyarrow Table; an ``IoError`` naming it when it is not
    a readable Parquet file (truncated, or something else)."""
    pa, pq = _pyarrow()
    try:
        return pq.read_table(path)
    except (pa.ArrowException, OSError) as e:
        raise IoError(f"{path}: not a readable Parquet file ({e})") from None


def _files(out: pathlib.Path) -> list[pathlib.Path]:
    """``out`` if it exists and its part files; deletes the ``*.tmp`` left by a killed write."""
    parts = parts_folder(out)
    files = [out] if out.exists() else []
    if parts.is_dir():
        for stale in parts.glob("*.tmp"):
            stale.unlink(missing_ok=True)
        files += sorted(parts.glob("part-*.parquet"))
    return files


def read(out: str | os.PathLike[str]) -> Any:
    """The rows stored in ``out`` and its parts (a finished sweep, or one interrupted) as a
    pandas DataFrame; ``df.attrs["sweep"]`` is the sweep's identity (scenario, grid
    ``fields``, fixed ``options``, ``config`` as a dict). A missing file is an ``IoError``."""
    pa, _ = _pyarrow()
    path = pathlib.Path(out)
    files = _files(path)
    if not files:
        raise IoError(f"{path}: no sweep results there (neither the file nor {parts_folder(path).name}/)")
    tables = [read_table(f) for f in files]
    identities = {(t.schema.metadata or {}).get(META_KEY) for t in tables}
    identity = identities.pop()
    if identities or identity is None:
        raise IoError(f"{path}: the files are not of one kitevtol sweep")
    df = pa.concat_tables(tables, promote_options="permissive").to_pandas()
    df.attrs["sweep"] = json.loads(identity)
    return df
