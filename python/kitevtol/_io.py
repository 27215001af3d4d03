"""Writing and reading runs, shared by :class:`kitevtol.SimulationResult` and
:class:`kitevtol.ScenarioResult`: one ``.npz`` file with every array and the metadata as JSON
text (``metadata``), a CSV of 1-D columns, and JSON without NaN (``null`` instead)."""

from __future__ import annotations

import json
import math
import os
import pathlib
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np
import numpy.typing as npt


def json_clean(value: Any) -> Any:
    """``value`` as plain JSON values: dict keys as text, tuples as lists, numpy scalars as
    Python ones, non-finite floats as ``None`` (JSON has no NaN)."""
    if isinstance(value, dict):
        return {str(k): json_clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_clean(v) for v in value]
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.generic):
        return value.item()
    return value


def npz_path(path: str | os.PathLike[str]) -> pathlib.Path:
    """``path`` with the ``.npz`` suffix (appended when missing)."""
    target = pathlib.Path(path)
    return target if target.suffix == ".npz" else target.with_suffix(target.suffix + ".npz")


def save_npz(path: str | os.PathLike[str], arrays: Mapping[str, npt.ArrayLike], info: dict[str, Any]) -> pathlib.Path:
    """Writes ``arrays`` and ``info`` (as JSON text, array ``metadata``) to one compressed
    ``.npz`` file; returns the path written."""
    target = npz_path(path)
    np.savez_compressed(target, metadata=np.array(json.dumps(json_clean(info))), **arrays)
    return target


def load_npz(path: str | os.PathLike[str], names: Iterable[str] | None = None) -> tuple[dict[str, Any], dict[str, npt.NDArray[Any]]]:
    """Reads a file of :func:`save_npz`: ``(info, arrays)``, the arrays ``names`` (default:
    all but the metadata)."""
    with np.load(path, allow_pickle=False) as data:
        info = json.loads(str(data["metadata"]))
        wanted = [n for n in data.files if n != "metadata"] if names is None else list(names)
        arrays = {name: data[name] for name in wanted}
    return info, arrays


def write_csv(path: pathlib.Path, columns: Mapping[str, npt.ArrayLike]) -> pathlib.Path:
    """Writes 1-D ``columns`` of equal length as CSV with a header row (17 digits, exact)."""
    np.savetxt(path, np.column_stack([np.asarray(c, dtype=np.float64) for c in columns.values()]), delimiter=",", header=",".join(columns), comments="", fmt="%.17g")
    return path


def write_json(path: pathlib.Path, data: Any) -> pathlib.Path:
    """Writes ``data`` as indented JSON (:func:`json_clean` first)."""
    path.write_text(json.dumps(json_clean(data), indent=2) + "\n", encoding="utf-8")
    return path


def save_figure(fig: Any, path: pathlib.Path) -> pathlib.Path:
    """Saves a matplotlib figure as PNG and closes it."""
    import matplotlib.pyplot as plt

    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path
