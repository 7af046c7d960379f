"""Input checks shared by the public API: coerce once, fail early with the field and the value."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

AXES = ("x", "y", "z")


def as_points(points: Any, name: str = "points") -> np.ndarray:
    """Return ``points`` as a C-contiguous float64 array of shape (N, 2) or (N, 3)."""
    arr = np.asarray(points)
    if arr.dtype == object or arr.dtype.kind not in "iuf":
        raise ValueError(f"{name}: expected real numbers, got dtype {arr.dtype}")
    if arr.ndim != 2 or arr.shape[1] not in (2, 3):
        raise ValueError(f"{name}: expected shape (N, 2) or (N, 3), got {arr.shape}")
    arr = np.ascontiguousarray(arr, dtype=np.float64)
    check_finite(arr, name)
    return arr


def check_finite(arr: np.ndarray, name: str) -> None:
    """Raise ValueError naming the first entry of ``arr`` that is NaN or infinite."""
    bad = ~np.isfinite(arr)
    if bad.any():
        idx = np.argwhere(bad)[0]
        where = f"row {idx[0]}, axis {AXES[idx[1]]}" if arr.ndim == 2 else f"index {idx[0]}"
        raise ValueError(f"{name}: value at {where} is not finite ({arr[tuple(idx)]})")


def positive(value: Any, name: str) -> float:
    """A finite float > 0, or ValueError."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not np.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return v


def positive_numbers(*pairs: tuple[str, Any]) -> None:
    """Each (name, value) must be a real number (not a string), finite and > 0 (case parameters)."""
    for name, v in pairs:
        ok = isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool)
        if not (ok and np.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be a positive finite number, got {v!r}")


def particle_count(nx: Any) -> int:
    """A case's resolution: an integer (not a bool) of at least 4."""
    if not isinstance(nx, (int, np.integer)) or isinstance(nx, (bool, np.bool_)) or nx < 4:
        raise ValueError(f"nx must be an integer >= 4, got {nx!r}")
    return int(nx)


def layer_count(layers: Any) -> int:
    """Rows of wall particles: a positive integer (not a bool)."""
    if (
        not isinstance(layers, (int, np.integer))
        or isinstance(layers, (bool, np.bool_))
        or layers < 1
    ):
        raise ValueError(f"wall layers must be a positive integer, got {layers!r}")
    return int(layers)


def periodic_flags(periodic: Any, dim: int) -> list[bool]:
    """Per-axis periodic flags from None, one bool, or a sequence of ``dim`` bools."""
    if periodic is None:
        return [False] * dim
    if isinstance(periodic, (bool, np.bool_)):
        return [bool(periodic)] * dim
    if not isinstance(periodic, (Sequence, np.ndarray)) or isinstance(periodic, str):
        raise ValueError(f"periodic: expected a sequence of {dim} bools, got {periodic!r}")
    flags = list(periodic)
    if len(flags) != dim:
        raise ValueError(f"periodic: expected {dim} entries (one per axis), got {len(flags)}")
    for a, f in enumerate(flags):
        if not isinstance(f, (bool, np.bool_)):
            raise ValueError(f"periodic[{a}] (axis {AXES[a]}): expected a bool, got {f!r}")
    return [bool(f) for f in flags]


def box_bounds(lo: Any, hi: Any, dim: int, name: str = "box") -> tuple[np.ndarray, np.ndarray]:
    """``lo`` and ``hi`` as float arrays of length ``dim`` with lo < hi on every axis."""
    out = []
    for label, v in (("lo", lo), ("hi", hi)):
        arr = np.asarray(v, dtype=np.float64) if v is not None else None
        if arr is None or arr.shape != (dim,):
            got = None if arr is None else arr.shape
            raise ValueError(f"{name}: {label} must have {dim} entries, got shape {got}")
        check_finite(arr, f"{name} {label}")
        out.append(arr)
    for a in range(dim):
        if not out[0][a] < out[1][a]:
            raise ValueError(
                f"{name}: lo must be less than hi along axis {AXES[a]}, got lo={out[0][a]}, "
                f"hi={out[1][a]}"
            )
    return out[0], out[1]


def check_inside(
    points: np.ndarray, lo: np.ndarray, hi: np.ndarray, periodic: list[bool], name: str = "points"
) -> None:
    """Raise ValueError for the first point outside [lo, hi] on a non-periodic axis."""
    for a, per in enumerate(periodic):
        if per or len(points) == 0:
            continue
        out = (points[:, a] < lo[a]) | (points[:, a] > hi[a])
        if out.any():
            i = int(np.argmax(out))
            raise ValueError(
                f"{name}: point {i} lies outside the box along axis {AXES[a]}: "
                f"{points[i, a]} not in [{lo[a]}, {hi[a]}]"
            )


def check_periodic_radius(
    radius: float, lo: np.ndarray, hi: np.ndarray, periodic: list[bool]
) -> None:
    """A search radius must be at most half of every periodic box length (minimum image)."""
    for a, per in enumerate(periodic):
        length = hi[a] - lo[a]
        if per and radius > 0.5 * length:
            raise ValueError(
                f"radius {radius} is too large for the periodic axis {AXES[a]}: it must be at most "
                f"half the box length {length}"
            )
