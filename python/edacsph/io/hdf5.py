"""HDF5 snapshots: one file per output time, written atomically.

Layout (see docs/output.md): root attributes ``t``, ``step``, ``dim``, ``scheme``, ``case``,
``params`` (JSON), ``format_version``; one group per particle array (``fluid``, ``wall``) holding a
1-D float64 dataset per property.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path
from typing import Any

import h5py
import numpy as np

FORMAT_VERSION = 1
_SNAP = re.compile(r"^(?P<case>.+)_(?P<step>\d{6,})\.h5$")


def snapshot_name(case: str, step: int) -> str:
    return f"{case}_{step:06d}.h5"


def write_snapshot(
    path: str | os.PathLike,
    *,
    t: float,
    step: int,
    dim: int,
    scheme: str,
    case: str,
    params: dict[str, Any],
    arrays: dict[str, Any],
    extra_attrs: dict[str, Any] | None = None,
    fields: Any = None,
    float32: bool = False,
    restartable: bool | None = None,
) -> Path:
    """Write one snapshot to ``path`` atomically (a temporary file in the same folder, then a
    rename): a reader never sees a partial file under the final name.

    ``fields``: write only these properties (positions always): a list for every array, or a
    dict {array name: list}; ``float32``: single precision. ``restartable`` is recorded as an
    attribute (default: True only for all fields in float64).
    """
    if restartable is None:
        restartable = fields is None and not float32
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        with h5py.File(tmp, "w") as f:
            f.attrs["t"] = float(t)
            f.attrs["step"] = int(step)
            f.attrs["dim"] = int(dim)
            f.attrs["scheme"] = str(scheme)
            f.attrs["case"] = str(case)
            f.attrs["params"] = json.dumps(params, sort_keys=True, default=_jsonable)
            f.attrs["format_version"] = FORMAT_VERSION
            f.attrs["restartable"] = int(bool(restartable) and not float32)
            for k, v in (extra_attrs or {}).items():
                f.attrs[k] = v
            dtype = np.float32 if float32 else np.float64
            for name, pa in arrays.items():
                g = f.create_group(name)
                want = fields.get(name) if isinstance(fields, dict) else fields
                keep = (
                    pa.properties
                    if want is None
                    else [p for p in pa.properties if p in want or p in ("x", "y", "z")]
                )
                for prop in keep:
                    data = np.asarray(pa[prop], dtype=dtype)
                    # Lossless gzip keeps snapshots restartable bit for bit; byte shuffling was
                    # measured to compress SPH fields worse, so it is off.
                    g.create_dataset(
                        prop,
                        data=data,
                        compression="gzip" if len(data) else None,
                        compression_opts=4 if len(data) else None,
                    )
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


def read_snapshot(path: str | os.PathLike) -> dict[str, Any]:
    """Read a snapshot into a dict: attributes, ``params`` decoded, and ``arrays`` as
    {name: {prop: ndarray}}."""
    path = Path(path)
    try:
        f = h5py.File(path, "r")
    except OSError as exc:
        raise ValueError(f"{path}: not a readable HDF5 snapshot ({exc})") from None
    with f:
        out: dict[str, Any] = {k: _plain(v) for k, v in f.attrs.items()}
        if "params" not in out or "t" not in out:
            raise ValueError(f"{path}: not an edacsph snapshot (missing root attributes)")
        out["params"] = json.loads(out["params"])
        out["arrays"] = {
            name: {k: np.asarray(ds) for k, ds in grp.items()} for name, grp in f.items()
        }
    return out


def list_snapshots(directory: str | os.PathLike) -> list[Path]:
    """Snapshot files in a run directory, in step order."""
    d = Path(directory)
    if not d.is_dir():
        raise ValueError(f"{d}: no such run directory")
    found = [(int(m["step"]), p) for p in d.iterdir() if (m := _SNAP.match(p.name))]
    return [p for _, p in sorted(found)]


def _plain(v: Any) -> Any:
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, np.ndarray):
        return v.tolist()
    return v


def _jsonable(v: Any) -> Any:
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, np.ndarray):
        return v.tolist()
    raise TypeError(f"cannot store {type(v).__name__} in params")
