"""An XDMF index of a run directory, so that ParaView opens the whole run as a time series.

One temporal collection; each snapshot is a spatial collection with one polyvertex grid per
particle array (``fluid``, ``wall``): positions as points, every stored property as a node
attribute. The heavy data stay in the HDF5 snapshots; the .xmf file only points into them.
"""

from __future__ import annotations

import os
from pathlib import Path
from xml.sax.saxutils import quoteattr

import h5py

from .hdf5 import list_snapshots

_POS = ("x", "y", "z")


def _item(fname: str, path: str, n: int, dtype: str, prec: int) -> str:
    return (
        f'<DataItem Dimensions="{n}" NumberType="{dtype}" Precision="{prec}" Format="HDF">'
        f"{fname}:{path}</DataItem>"
    )


def write_xdmf(run_dir: str | os.PathLike, name: str | None = None) -> Path:
    """(Re)write ``CASE.xmf`` in ``run_dir`` indexing every snapshot there; returns its path.
    Written atomically (temporary file, then rename)."""
    d = Path(run_dir)
    snaps = list_snapshots(d)
    if not snaps:
        raise ValueError(f"{d}: no snapshots to index")
    out = []
    case = None
    for p in snaps:
        with h5py.File(p, "r") as f:
            t = float(f.attrs["t"])
            step = int(f.attrs["step"])
            dim = int(f.attrs["dim"])
            case = str(f.attrs["case"])
            grids = []
            for arr, g in f.items():
                if not isinstance(g, h5py.Group) or "x" not in g:
                    continue
                n = g["x"].shape[0]
                prec = g["x"].dtype.itemsize
                coords = "".join(
                    _item(p.name, f"/{arr}/{a}", n, "Float", g[a].dtype.itemsize)
                    for a in _POS[:dim]
                )
                geom_type = "XY" if dim == 2 else "XYZ"
                join = "JOIN(" + ", ".join(f"${k}" for k in range(dim)) + ")"
                attrs = "".join(
                    f'<Attribute Name={quoteattr(k)} AttributeType="Scalar" Center="Node">'
                    f"{_item(p.name, f'/{arr}/{k}', n, 'Float', ds.dtype.itemsize)}</Attribute>"
                    for k, ds in g.items()
                    if k not in _POS[:dim] and ds.ndim == 1
                )
                grids.append(
                    f'<Grid Name={quoteattr(arr)} GridType="Uniform">'
                    f'<Topology TopologyType="Polyvertex" NumberOfElements="{n}"/>'
                    f'<Geometry GeometryType="{geom_type}">'
                    f'<DataItem ItemType="Function" Function="{join}" Dimensions="{n} {dim}" '
                    f'NumberType="Float" Precision="{prec}">{coords}</DataItem></Geometry>'
                    f"{attrs}</Grid>"
                )
        out.append(
            f'<Grid Name="step_{step:06d}" GridType="Collection" CollectionType="Spatial">'
            f'<Time Value="{t!r}"/>{"".join(grids)}</Grid>'
        )
    xml = (
        '<?xml version="1.0" ?>\n<!DOCTYPE Xdmf SYSTEM "Xdmf.dtd" []>\n'
        '<Xdmf Version="2.0"><Domain>'
        f'<Grid Name={quoteattr(case or "run")} GridType="Collection" CollectionType="Temporal">'
        + "\n".join(out)
        + "</Grid></Domain></Xdmf>\n"
    )
    path = d / f"{name or case}.xmf"
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_text(xml)
    os.replace(tmp, path)
    return path
