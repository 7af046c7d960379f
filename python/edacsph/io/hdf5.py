"""HDF5 snapshots: one file per output time, written atomically.

Layout (see docs/output.md): root attributes ``t``, ``step``, ``dim``, ``scheme``, ``case``,
``params`` (JSON: the scene's parameters), ``scheme_options`` (JSON: the scheme's options),
``numerics`` (JSON: the parameters the scheme and run derive: h, c0, dt, ...),
``format_version``; one group per particle array (``fluid``, ``wall``) holding a 1-D dataset per
property.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from . import validate

# 2: stored rates and recomputed fields in float32, the journal-form EDAC density left out
# 3: ``params`` holds the scene's parameters only; ``scheme_options`` and ``numerics`` beside it
#    (format 2 merged all three into ``params``)
FORMAT_VERSION = 3
#: the format versions a restart reads
RESTARTABLE_FORMATS = (2, 3)
_SNAP = re.compile(r"^(?P<case>.+)_(?P<step>\d{6,})\.h5$")
#: the subfolder of a run directory that holds its checkpoints (the full state a restart reads);
#: the run directory itself holds the output snapshots, for viewing
CHECKPOINT_DIR = "checkpoints"
#: the ``kind`` attribute of the two sorts of file
OUTPUT, CHECKPOINT = "output", "checkpoint"


def snapshot_name(case: str, step: int) -> str:
    """``CASE_STEP.h5``; ValueError if ``case`` could not be a plain file name."""
    return f"{validate.check_name(case, 'case name')}_{step:06d}.h5"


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
    constants: dict[str, float] | None = None,
    scheme_options: dict[str, Any] | None = None,
    numerics: dict[str, Any] | None = None,
    layout: dict[str, dict[str, int]] | None = None,
    points: bool = True,
    kind: str | None = None,
) -> Path:
    """Write one snapshot to ``path`` atomically (a temporary file in the same folder, then a
    rename): a reader never sees a partial file under the final name.

    ``fields``: write only these properties (positions always): a list for every array, or a
    dict {array name: list}, or a dict {array name: {property: kind}} (a scheme's
    ``snapshot_layout``: ``state`` in float64, ``rate`` in float32 when every value is exactly a
    float32 (else float64), ``view`` in float32); ``float32``: single precision throughout.
    ``restartable`` is recorded as an attribute (default: True only for all fields in float64).
    ``constants``: values shared by every particle (the smoothing length ``h``), written as
    datasets of their own in every group (they compress to almost nothing) unless the array
    has the property itself. ``params`` are the scene's parameters, ``scheme_options`` the
    scheme's options and ``numerics`` the derived parameters (h, c0, dt, ...): each its own JSON
    attribute (docs/output.md).

    ``points``: each group also holds ``points``, the positions as one (n, dim) float32 dataset:
    the XDMF index's geometry (ParaView's Xdmf3 readers take only interleaved coordinates);
    readers and restarts use ``x``, ``y`` (``z``). ``layout``: a dict filled with {array:
    {dataset: bytes per value}} of what was written, so that an index can describe the file
    without opening it. ``kind``: recorded as the ``kind`` attribute (``"output"``, a snapshot for
    viewing; ``"checkpoint"``, the full state for a restart).
    """
    if restartable is None:
        restartable = fields is None and not float32
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        # the HDF5 1.10 file format: smaller object headers and chunk indexes (which count in the
        # bytes per particle of small snapshots); ParaView 5.6 and later read it
        with h5py.File(tmp, "w", libver=("v110", "latest")) as f:
            f.attrs["t"] = float(t)
            f.attrs["step"] = int(step)
            f.attrs["dim"] = int(dim)
            f.attrs["scheme"] = str(scheme)
            f.attrs["case"] = str(case)
            _write_json_attrs(f, params=params, scheme_options=scheme_options, numerics=numerics)
            f.attrs["format_version"] = FORMAT_VERSION
            f.attrs["restartable"] = int(bool(restartable) and not float32)
            if kind is not None:
                f.attrs["kind"] = str(kind)
            for k, v in (extra_attrs or {}).items():
                f.attrs[k] = v
            for name, pa in arrays.items():
                g = f.create_group(name)
                sizes: dict[str, int] = {}  # what went into the group: bytes per value
                want = fields.get(name) if isinstance(fields, dict) else fields
                keep = (
                    pa.properties
                    if want is None
                    else [p for p in pa.properties if p in want or p in ("x", "y", "z")]
                )
                for prop in keep:
                    kind = want.get(prop, "state") if isinstance(want, dict) else "state"
                    data = np.asarray(pa[prop], dtype=np.float64)
                    if float32 or kind == "view":
                        data = data.astype(np.float32)
                    elif kind == "rate":
                        single = data.astype(np.float32)
                        if np.array_equal(single, data):  # exact: the run rounded its rates
                            data = single
                    sizes[prop] = _dataset(g, prop, data)
                for prop, value in (constants or {}).items():
                    if prop not in sizes:
                        sizes[prop] = _dataset(g, prop, np.full(len(pa), float(value)))
                if points:
                    pos = [np.asarray(pa[a], dtype=np.float32) for a in ("x", "y", "z")[:dim]]
                    sizes[validate.POINTS] = _dataset(g, validate.POINTS, np.column_stack(pos))
                if layout is not None:
                    layout[name] = sizes
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


def _dataset(g: h5py.Group, name: str, data: np.ndarray) -> int:
    """Lossless gzip with byte shuffling (both standard HDF5 filters, so ParaView reads them):
    grouping the bytes of each significance together puts the slowly varying high bytes of
    smooth fields side by side, where gzip finds their repeats. One chunk per array up to 64 Ki
    values keeps the chunk index small. Returns the bytes per value written."""
    n = len(data)
    if n == 0:
        g.create_dataset(name, data=data, track_times=False)
        return data.dtype.itemsize
    g.create_dataset(
        name,
        data=data,
        chunks=(min(n, 1 << 16), *data.shape[1:]),
        compression="gzip",
        compression_opts=4,
        shuffle=True,
        track_times=False,
    )
    return data.dtype.itemsize


def read_snapshot(path: str | os.PathLike) -> dict[str, Any]:
    """Read a snapshot into a dict: attributes, ``params``, ``scheme_options`` and ``numerics``
    decoded (the last two empty dicts for format 2, whose ``params`` held all three), and
    ``arrays`` as {name: {prop: ndarray}}.

    Every structure, attribute and size is checked before data is read (``io/validate.py``); a
    file that is not a well-formed snapshot raises ValueError naming it and what is wrong."""
    path = Path(path)
    f = validate.open_snapshot(path)
    try:
        with f:
            out = validate.read_attributes(path, f)
            checked = validate.check_arrays(path, f, int(out["dim"]), tuple(out["bodies"]))
            out["arrays"] = {
                name: {k: validate.read_dataset(path, name, k, ds) for k, ds in group.items()}
                for name, group in checked.items()
            }
    except (OSError, RuntimeError, KeyError, TypeError) as exc:
        # HDF5 reports damage where it meets it (a flipped bit in a header, a chunk that does not
        # inflate): one line naming the file
        raise ValueError(f"{path}: damaged snapshot ({type(exc).__name__}: {exc})") from None
    return out


def _write_json_attrs(f: h5py.File, **attrs: dict[str, Any] | None) -> None:
    for name, value in attrs.items():
        if value is not None:
            f.attrs[name] = json.dumps(value, sort_keys=True, default=_jsonable)


def snapshot_params(snap: dict[str, Any]) -> dict[str, Any]:
    """Every parameter of a snapshot read by :func:`read_snapshot`, by name: the derived ones
    (``numerics``: h, dx, c0, kernel, dt, ...) and the scene's (``params``), the scene's value
    where a name is in both (WCSPH's ``nu`` is 0 in ``numerics`` when its viscosity is off)."""
    return {**snap.get("numerics", {}), **snap["params"]}


def list_snapshots(directory: str | os.PathLike, *, only_snapshots: bool = False) -> list[Path]:
    """Snapshot files in a run directory, in step order. By name; with ``only_snapshots``, files
    that are not edacsph snapshots (unreadable, or without its root attributes: another
    program's ``notes_000001.h5``) are left out, at the cost of opening each file once."""
    d = Path(directory)
    if not d.is_dir():
        raise ValueError(f"{d}: no such run directory")
    found = [(int(m["step"]), p) for p in d.iterdir() if (m := _SNAP.match(p.name))]
    files = [p for _, p in sorted(found)]
    return [p for p in files if _is_snapshot(p)] if only_snapshots else files


def checkpoint_dir(directory: str | os.PathLike) -> Path:
    """Where a run writing into ``directory`` keeps its checkpoints: ``directory/checkpoints``."""
    return Path(directory) / CHECKPOINT_DIR


def list_checkpoints(directory: str | os.PathLike) -> list[Path]:
    """The checkpoints of the run directory ``directory`` (in ``directory/checkpoints``), in step
    order; empty when there are none."""
    d = checkpoint_dir(directory)
    return list_snapshots(d) if d.is_dir() else []


def newest_checkpoint(directory: str | os.PathLike, run_id: Any) -> Path | None:
    """The checkpoint of run ``run_id`` with the highest step in run directory ``directory``, or
    None. Unreadable files and other runs' checkpoints are passed over."""
    for p in reversed(list_checkpoints(directory)):
        try:
            with validate.open_snapshot(p) as f:
                rid = f.attrs.get("run_id")
                rid = rid.decode() if isinstance(rid, bytes) else rid
                if run_id is None or rid == run_id:
                    return p
        except (ValueError, OSError, RuntimeError):
            continue
    return None


def _is_snapshot(path: Path) -> bool:
    try:
        with h5py.File(path, "r") as f:
            return all(k in f.attrs for k in ("format_version", "case", "step", "t"))
    except (OSError, RuntimeError, ValueError):
        return False


def _jsonable(v: Any) -> Any:
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, np.ndarray):
        return v.tolist()
    raise TypeError(f"cannot store {type(v).__name__} in params")
