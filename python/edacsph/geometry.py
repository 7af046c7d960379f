"""Particle placement helpers for building scenes: lattices and wall layers."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from . import _memory

__all__ = ["lattice", "wall_layers"]


def lattice(lo: Any, hi: Any, dx: float) -> np.ndarray:
    """Cell-centred lattice points filling the box [lo, hi] at spacing dx, shape (N, D).

    Each side is rounded to a whole number of cells, so ``hi - lo`` should be a multiple of dx.
    """
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    if lo.shape != hi.shape or lo.ndim != 1 or len(lo) not in (2, 3):
        raise ValueError("lattice: lo and hi must be 2 or 3 coordinates each")
    if not (dx > 0 and np.isfinite(dx)):
        raise ValueError(f"lattice: dx must be a positive number, got {dx!r}")
    counts = []
    for a in range(len(lo)):
        n = int(round((hi[a] - lo[a]) / dx))
        if n < 1:
            raise ValueError(f"lattice: the box is thinner than dx along axis {'xyz'[a]}")
        counts.append(n)
    # refused here, before allocating, when it (or the run it is placed for) cannot fit
    _memory.reserve(math.prod(counts), len(lo))
    axes = [lo[a] + (np.arange(n) + 0.5) * dx for a, n in enumerate(counts)]
    grid = np.meshgrid(*axes, indexing="ij")
    return np.stack([g.ravel() for g in grid], axis=1)


def wall_layers(lo: Any, hi: Any, dx: float, layers: int, sides: str = "lrbt") -> np.ndarray:
    """Wall particles in ``layers`` rows outside the 2D box [lo, hi], on the chosen sides
    (``l``eft, ``r``ight, ``b``ottom, ``t``op), corners filled where two chosen sides meet.

    The particles continue the box's cell-centred lattice, so the wall surface lies half a
    spacing from the first fluid row (where Adami's condition puts it).
    """
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    if lo.shape != (2,) or hi.shape != (2,):
        raise ValueError("wall_layers: a 2D box is needed")
    if not isinstance(layers, (int, np.integer)) or layers < 1:
        raise ValueError(f"wall_layers: layers must be a positive integer, got {layers!r}")
    if set(sides) - set("lrbt"):
        raise ValueError(f"wall_layers: sides must use the letters l, r, b, t, got {sides!r}")
    t = layers * dx
    x0 = lo[0] - (t if "l" in sides else 0.0)
    x1 = hi[0] + (t if "r" in sides else 0.0)
    pts = []
    if "b" in sides:
        pts.append(lattice([x0, lo[1] - t], [x1, lo[1]], dx))
    if "t" in sides:
        pts.append(lattice([x0, hi[1]], [x1, hi[1] + t], dx))
    if "l" in sides:
        pts.append(lattice([lo[0] - t, lo[1]], [lo[0], hi[1]], dx))
    if "r" in sides:
        pts.append(lattice([hi[0], lo[1]], [hi[0] + t, hi[1]], dx))
    return np.concatenate(pts) if pts else np.zeros((0, 2))
