"""Reading and writing snapshots (HDF5). See docs/output.md for the layout."""

from .hdf5 import list_checkpoints, list_snapshots, read_snapshot, snapshot_params, write_snapshot
from .xdmf import write_xdmf

__all__ = [
    "list_checkpoints",
    "list_snapshots",
    "read_snapshot",
    "snapshot_params",
    "write_snapshot",
    "write_xdmf",
]
