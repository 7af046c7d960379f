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
    """Wall particles in ``layers`` rows outside the box [lo, hi], on the chosen sides, corners
    (and in 3D edges) filled where chosen sides meet.

    Sides: ``l``eft and ``r``ight (x = lo, hi), ``b``ottom and ``t``op (y), and in 3D ``n``ear
    and ``f``ar (z = lo, hi: front and back). The default ``"lrbt"`` walls a 2D box all round;
    ``"lrbtnf"`` a 3D one, ``"lrbnf"`` a 3D tank open at the top, ``"bt"`` two plates.

    The particles continue the box's cell-centred lattice, so the wall surface lies half a
    spacing from the first fluid row (where Adami's condition puts it).
    """
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    if lo.ndim != 1 or lo.shape != hi.shape or len(lo) not in (2, 3):
        raise ValueError("wall_layers: lo and hi must be 2 or 3 coordinates each")
    if not isinstance(layers, (int, np.integer)) or isinstance(layers, bool) or layers < 1:
        raise ValueError(f"wall_layers: layers must be a positive integer, got {layers!r}")
    letters = "lrbt" if len(lo) == 2 else "lrbtnf"
    if not isinstance(sides, str) or set(sides) - set(letters):
        raise ValueError(
            f"wall_layers: sides must use the letters {', '.join(letters)} in {len(lo)}D, "
            f"got {sides!r}"
        )
    t = layers * dx
    if len(lo) == 3:
        return _wall_layers_nd(lo, hi, dx, t, sides)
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


def _wall_layers_nd(lo: np.ndarray, hi: np.ndarray, dx: float, t: float, sides: str) -> np.ndarray:
    """The lattice of the box grown by t on the chosen sides, less the points inside the box:
    slabs on the chosen sides with their shared edges and corners, in lattice order."""
    dim = len(lo)
    grow_lo = np.array([t if c in sides else 0.0 for c in "lbn"[:dim]])
    grow_hi = np.array([t if c in sides else 0.0 for c in "rtf"[:dim]])
    if not (grow_lo.any() or grow_hi.any()):
        return np.zeros((0, dim))
    pts = lattice(lo - grow_lo, hi + grow_hi, dx)
    inside = np.all((pts > lo) & (pts < hi), axis=1)
    return pts[~inside]
