"""Shepard-normalised SPH interpolation of particle values onto points.

    f(x) = sum_j f_j V_j W(|x - x_j|, h) / sum_j V_j W(|x - x_j|, h),   V_j = m_j / rho_j

Normalising by the kernel sum makes a constant field exact (also where the support is cut off,
e.g. next to a wall) and a linear field exact up to the first-moment imbalance of the particle
arrangement, which vanishes on a symmetric lattice. Neighbours come from the core's cell-list
search (:func:`edacsph.find_pairs`), kernel values from :class:`edacsph.Kernel`.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

from .._validate import as_points, positive
from ..kernels import Kernel
from ..neighbors import find_pairs

__all__ = ["interpolate", "interpolate_arrays"]


def interpolate(
    points: Any,
    sources: Any,
    values: Any,
    *,
    h: float,
    kernel: str = "quintic",
    volumes: Any = None,
    lo: Any = None,
    hi: Any = None,
    periodic: Any = None,
) -> np.ndarray:
    """Interpolate source values onto points.

    Parameters
    ----------
    points : (M, D) query positions
    sources : (N, D) particle positions
    values : (N,) or (N, K) values at the sources
    h : smoothing length; the support is ``kernel`` support factor times h
    volumes : (N,) particle volumes V_j (default 1: plain Shepard average)
    lo, hi, periodic : a box for minimum-image distances on periodic axes (as for
        :func:`edacsph.find_pairs`); without it distances are plain and no axis is periodic

    Returns
    -------
    (M,) or (M, K) array; NaN at points with no source within the support.
    """
    q = as_points(points, "points")
    s = as_points(sources, "sources")
    if q.shape[1] != s.shape[1]:
        raise ValueError(f"points are {q.shape[1]}D but sources are {s.shape[1]}D")
    vals = np.asarray(values, dtype=np.float64)
    if vals.shape[:1] != (len(s),) or vals.ndim not in (1, 2):
        raise ValueError(f"values: expected shape ({len(s)},) or ({len(s)}, K), got {vals.shape}")
    if not np.isfinite(vals).all():
        raise ValueError("values: contains NaN or infinite entries")
    vol = np.ones(len(s)) if volumes is None else np.asarray(volumes, dtype=np.float64)
    if vol.shape != (len(s),) or not np.isfinite(vol).all() or (vol <= 0).any():
        raise ValueError(f"volumes: expected {len(s)} positive finite values")
    h = positive(h, "h")
    k = Kernel(kernel, q.shape[1])
    radius = k.radius(h)

    out_shape = (len(q),) + vals.shape[1:]
    if len(q) == 0 or len(s) == 0:
        return np.full(out_shape, np.nan)
    # One search over sources and queries together; keep the source-query pairs.
    allpts = np.concatenate([s, q])
    i, j = find_pairs(allpts, radius, lo=lo, hi=hi, periodic=periodic)
    ns = len(s)
    cross = (i < ns) != (j < ns)
    i, j = i[cross], j[cross]
    src = np.where(i < ns, i, j)
    dst = np.where(i < ns, j, i) - ns
    d = q[dst] - s[src]
    if periodic is not None and lo is not None:
        per = np.broadcast_to(np.asarray(periodic, dtype=bool), (q.shape[1],))
        length = np.asarray(hi, dtype=float) - np.asarray(lo, dtype=float)
        for a in np.nonzero(per)[0]:
            d[:, a] -= length[a] * np.round(d[:, a] / length[a])
    r = np.sqrt(np.einsum("ij,ij->i", d, d))
    w = k.value(r, h) * vol[src]
    # a query exactly on a source is a pair too (distance 0 < radius): W(0) is counted
    den = np.bincount(dst, weights=w, minlength=len(q))
    vv = vals.reshape(ns, -1)
    num = np.stack(
        [np.bincount(dst, weights=w * vv[src, c], minlength=len(q)) for c in range(vv.shape[1])],
        axis=1,
    )
    with np.errstate(invalid="ignore", divide="ignore"):
        res = np.where(den[:, None] > 0, num / den[:, None], np.nan)
    return res.reshape(out_shape)


def interpolate_arrays(
    arrays: Mapping[str, Any],
    points: Any,
    props: Iterable[str] = ("u", "v"),
    *,
    h: float,
    kernel: str = "quintic",
    names: Iterable[str] | None = None,
    **box: Any,
) -> dict[str, np.ndarray]:
    """Interpolate properties of several particle arrays (together) onto points.

    ``arrays`` maps names to particle arrays: :class:`~edacsph.ParticleArray` objects
    (``scene.arrays()``) or plain dicts of NumPy arrays (``read_snapshot(path)["arrays"]``). Each
    needs the positions, the requested ``props`` and ``m`` and ``rho`` for the volumes m/rho
    (volume 1 if either is missing). ``names`` picks some arrays (default: all). ``box``: ``lo``,
    ``hi``, ``periodic`` as for :func:`interpolate`.

    Returns {prop: (M,) array}.
    """
    props = list(props)
    q = as_points(points, "points")
    dim = q.shape[1]
    axes = ("x", "y", "z")[:dim]
    chosen = list(arrays) if names is None else list(names)
    xs, vs, vols = [], [], []
    for name in chosen:
        if name not in arrays:
            raise ValueError(f"no particle array {name!r}; have {', '.join(arrays)}")
        pa = arrays[name]
        for p in (*axes, *props):
            if p not in pa:
                raise ValueError(f"particle array {name!r} has no property {p!r}")
        n = len(np.asarray(pa[axes[0]]))
        if n == 0:
            continue
        xs.append(np.column_stack([np.asarray(pa[a], dtype=float) for a in axes]))
        vs.append(np.column_stack([np.asarray(pa[p], dtype=float) for p in props]))
        if "m" in pa and "rho" in pa:
            vols.append(np.asarray(pa["m"], dtype=float) / np.asarray(pa["rho"], dtype=float))
        else:
            vols.append(np.ones(n))
    if not xs:
        return {p: np.full(len(q), np.nan) for p in props}
    res = interpolate(
        q,
        np.concatenate(xs),
        np.concatenate(vs),
        h=h,
        kernel=kernel,
        volumes=np.concatenate(vols),
        **box,
    )
    return {p: res[:, c] for c, p in enumerate(props)}


def vorticity(snap: Mapping[str, Any]) -> np.ndarray:
    """SPH vorticity of the fluid in a 2D snapshot (dict from :func:`edacsph.io.read_snapshot`):
    omega_i = sum_j V_j [(v_j - v_i) dW/dx_i - (u_j - u_i) dW/dy_i] over fluid neighbours,
    V_j = m_j/rho_j, minimum image on periodic axes. Near walls and free surfaces the truncated
    support biases it (no correction is applied)."""
    from ..io.hdf5 import snapshot_params
    from ..kernels import Kernel
    from ..neighbors import find_neighbors

    if snap.get("dim", 2) != 2:
        raise ValueError("vorticity: 2D snapshots only")
    f = snap["arrays"]["fluid"]
    missing = [p for p in ("u", "v", "m", "rho") if p not in f]
    if missing:
        raise ValueError(
            f"vorticity: the snapshot holds no {', '.join(missing)} (needs u, v, m, rho)"
        )
    P = snapshot_params(snap)
    k = Kernel(P.get("kernel", "quintic"), 2)
    h = float(P["h"])
    pts = np.column_stack([f["x"], f["y"]])
    lo, hi = np.asarray(snap["lo"], float), np.asarray(snap["hi"], float)
    per = [bool(p) for p in snap["periodic"]]
    nl = find_neighbors(pts, k.radius(h), lo, hi, per, include_self=False)
    i = nl.query_point_indices
    j = nl.indices.astype(np.int64)
    xij = pts[i] - pts[j]
    for a in range(2):
        if per[a]:
            L = hi[a] - lo[a]
            xij[:, a] -= L * np.round(xij[:, a] / L)
    g = k.gradient(xij, h)
    V = f["m"] / f["rho"]
    dv = f["v"][j] - f["v"][i]
    du = f["u"][j] - f["u"][i]
    contrib = V[j] * (dv * g[:, 0] - du * g[:, 1])
    return np.bincount(i, weights=contrib, minlength=len(pts))
