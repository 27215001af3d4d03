"""Long batches of turbulent scenario runs (docs/batches.md): sweeps over a grid of parameters
and seeds, run in parallel in the engine or on a Dask cluster, streamed to Parquet, resumable
after any interruption, and the launch and landing envelopes drawn from them.

```python
from kitevtol import batch
df = batch.sweep("landing", {"w20": [6, 7, 8], "reel_speed": [-0.5, -1.0, -2.0]}, seeds=10,
                 out="landing.parquet", workers=2)
df.groupby(["w20", "reel_speed"]).success.mean()
batch.envelope.write("landing.parquet", "maps/")
```

* :func:`sweep` runs a sweep and returns its DataFrame; :class:`Sweep` is a validated sweep
  (:meth:`Sweep.from_toml` reads a sweep file);
* :func:`read` reads a results file (also of an interrupted sweep), :func:`read_series` the
  time series of one run of a sweep that kept them (``series=True``);
* :mod:`kitevtol.batch.envelope`: success probabilities with Wilson intervals and the maps.

Needs pyarrow and pandas (``pip install 'kitevtol[batch]'``); the Dask backend also
dask.distributed (``pip install 'kitevtol[dask]'``).
"""

from __future__ import annotations

from . import envelope
from .runner import sweep
from .series import read_series
from .spec import Run, Sweep
from .store import read

__all__ = ["Run", "Sweep", "envelope", "read", "read_series", "sweep"]
