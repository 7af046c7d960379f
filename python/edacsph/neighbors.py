"""Neighbour search: unordered pairs and CSR neighbour lists from a cell-linked list in C++.

Periodic axes use minimum-image distances, so no ghost copies are made. Work is split into fixed
blocks whose results are joined in block order, so every result is identical for any thread count.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _core
from ._validate import (
    as_points,
    box_bounds,
    check_inside,
    check_periodic_radius,
    periodic_flags,
    positive,
)

__all__ = ["find_pairs", "find_neighbors", "NeighborList"]


def _prepare(points: Any, radius: Any, lo: Any, hi: Any, periodic: Any):
    pts = as_points(points)
    n, dim = pts.shape
    r = positive(radius, "radius")
    per = periodic_flags(periodic, dim)
    if lo is None and hi is None:
        if any(per):
            raise ValueError("periodic axes need the box: give lo and hi")
        # No box given: the points' own bounding box (the grid only needs to hold the points).
        lo_a = pts.min(axis=0) if n else np.zeros(dim)
        hi_a = pts.max(axis=0) if n else np.ones(dim)
        hi_a = np.where(hi_a > lo_a, hi_a, lo_a + 1.0)
    elif lo is None or hi is None:
        raise ValueError("give both lo and hi, or neither")
    else:
        lo_a, hi_a = box_bounds(lo, hi, dim)
    check_inside(pts, lo_a, hi_a, per)
    check_periodic_radius(r, lo_a, hi_a, per)
    return pts, dim, r, list(map(float, lo_a)), list(map(float, hi_a)), per


def find_pairs(
    points: Any,
    radius: float,
    lo: Any = None,
    hi: Any = None,
    periodic: Any = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Every unordered pair of points closer than ``radius``, each exactly once.

    Parameters
    ----------
    points : array of shape (N, 2) or (N, 3)
    radius : float > 0; pairs with distance strictly less than it are returned.
    lo, hi : the box corners, length D each (default: the points' bounding box).
    periodic : per-axis bools (or one bool for all axes); periodic axes need ``lo``/``hi`` and
        use minimum-image distances. Points outside a periodic box are wrapped into it.

    Returns
    -------
    (i, j) : int64 arrays of equal length with ``i < j``. Their order is deterministic but
        otherwise unspecified.
    """
    pts, dim, r, lo_l, hi_l, per = _prepare(points, radius, lo, hi, periodic)
    fn = _core.find_pairs_2d if dim == 2 else _core.find_pairs_3d
    return fn(pts, r, lo_l, hi_l, per)


class NeighborList:
    """Compressed-sparse-row neighbour list: the neighbours of point i are
    ``indices[offsets[i]:offsets[i+1]]`` (int32, in cell-stencil order).

    ``offsets`` (int64, length N + 1) and ``indices`` are read-only views of C++ memory.
    """

    def __init__(self, core: Any) -> None:
        self._core = core
        self.offsets: np.ndarray = core.offsets
        self.indices: np.ndarray = core.indices

    @property
    def num_points(self) -> int:
        return int(self._core.num_points)

    @property
    def counts(self) -> np.ndarray:
        """Number of neighbours of each point, shape (N,)."""
        return np.diff(self.offsets)

    @property
    def query_point_indices(self) -> np.ndarray:
        """Row index of every entry (int64), so that (query_point_indices, indices) are the pairs."""
        return np.repeat(np.arange(self.num_points, dtype=np.int64), self.counts)

    def __len__(self) -> int:
        return self.num_points

    def __getitem__(self, i: int) -> np.ndarray:
        if not -self.num_points <= i < self.num_points:
            raise IndexError(f"point index {i} out of range for {self.num_points} points")
        i %= self.num_points
        return self.indices[self.offsets[i] : self.offsets[i + 1]]


def find_neighbors(
    points: Any,
    radius: float,
    lo: Any = None,
    hi: Any = None,
    periodic: Any = None,
    include_self: bool = True,
) -> NeighborList:
    """For every point, all points closer than ``radius`` (itself too when ``include_self``).

    Arguments as for :func:`find_pairs`. Returns a :class:`NeighborList` in CSR form.
    """
    pts, dim, r, lo_l, hi_l, per = _prepare(points, radius, lo, hi, periodic)
    fn = _core.neighbor_list_2d if dim == 2 else _core.neighbor_list_3d
    return NeighborList(fn(pts, r, lo_l, hi_l, per, bool(include_self)))
