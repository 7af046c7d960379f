"""Lid-driven cavity post-processing: centreline profiles, time averages, errors against Ghia.

The measured quantities are those of Ghia, Ghia & Shin (1982): u along the vertical centreline
x = L/2 and v along the horizontal centreline y = L/2, as SPH (Shepard) interpolations of the fluid
and wall particles (walls carry their prescribed velocity, so the interpolant meets the no-slip
values near the walls; the reference implementation interpolates the same way).

A profile is a dict with ``y``, ``u`` (u(L/2, y)), ``x``, ``v`` (v(x, L/2)) in physical units,
plus ``L`` and ``U``; averaged profiles also carry ``t`` (the snapshot times used) and
``spread`` (the largest change of either profile across them, relative to U: a steadiness check).
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ..data import ghia1982
from ..io.hdf5 import list_snapshots, read_snapshot, snapshot_params
from .interpolate import interpolate_arrays

__all__ = [
    "average_profiles",
    "centreline_profiles",
    "ghia_errors",
    "mean_profiles",
    "plot_centrelines",
    "sample_coordinates",
]


def sample_coordinates(n: int = 101) -> np.ndarray:
    """n uniform points on [0, 1] together with Ghia's tabulated coordinates (both lines), sorted,
    so that errors at the tabulated points need no interpolation along the line."""
    if not isinstance(n, (int, np.integer)) or n < 2:
        raise ValueError(f"n must be an integer >= 2, got {n!r}")
    t = ghia1982(100)
    return np.unique(np.round(np.concatenate([np.linspace(0.0, 1.0, n), t.y, t.x]), 12))


def centreline_profiles(
    arrays: Mapping[str, Any],
    *,
    h: float,
    kernel: str = "quintic",
    L: float = 1.0,
    U: float = 1.0,
    s: Any = None,
    names: Any = None,
) -> dict[str, Any]:
    """u(L/2, y) and v(x, L/2) from particle arrays (``scene.arrays()`` or a snapshot's
    ``"arrays"``) at the fractions ``s`` of L (default :func:`sample_coordinates`).

    h, kernel: the run's smoothing length and kernel (snapshot params ``h`` and ``kernel``);
    names: which arrays to use (default all: fluid and walls).
    """
    s = sample_coordinates() if s is None else np.asarray(s, dtype=float)
    if s.ndim != 1 or s.size == 0 or not np.isfinite(s).all():
        raise ValueError("s: expected a non-empty 1-D array of finite fractions of L")
    c = s * L
    vert = np.column_stack([np.full_like(c, 0.5 * L), c])
    horz = np.column_stack([c, np.full_like(c, 0.5 * L)])
    pts = np.concatenate([vert, horz])
    res = interpolate_arrays(arrays, pts, ("u", "v"), h=h, kernel=kernel, names=names)
    n = len(c)
    return dict(y=c.copy(), u=res["u"][:n], x=c.copy(), v=res["v"][n:], L=float(L), U=float(U))


def _snapshot_profile(path: os.PathLike, s: Any, names: Any) -> tuple[float, dict[str, Any]]:
    snap = read_snapshot(path)
    P = snapshot_params(snap)
    for key in ("h", "kernel", "L", "U"):
        if key not in P:
            raise ValueError(f"{path}: snapshot params lack {key!r} (not a cavity run?)")
    prof = centreline_profiles(
        snap["arrays"], h=P["h"], kernel=P["kernel"], L=P["L"], U=P["U"], s=s, names=names
    )
    prof["Re"] = P.get("Re")
    return float(snap["t"]), prof


def average_profiles(
    run_dir: str | os.PathLike, last: int = 5, *, s: Any = None, names: Any = None
) -> dict[str, Any]:
    """Mean centreline profiles over the last ``last`` snapshots of a run directory.

    Use it once the flow is steady: ``spread`` in the result (max change of u or v across the
    averaged snapshots, relative to U) says how steady it was. Returns the profile dict with
    ``t`` (times used), ``spread`` and ``Re`` (from the snapshot params).
    """
    if not isinstance(last, (int, np.integer)) or last < 1:
        raise ValueError(f"last must be a positive integer, got {last!r}")
    files = list_snapshots(run_dir)
    if not files:
        raise ValueError(f"{run_dir}: no snapshots found")
    profs = [_snapshot_profile(f, s, names) for f in files[-last:]]
    out = mean_profiles([p for _, p in profs])
    out["t"] = np.array([t for t, _ in profs])
    return out


def mean_profiles(profiles: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """The mean of several centreline profiles (of :func:`centreline_profiles`, at the same
    sample points): the last one's dict with ``u``, ``v`` averaged and ``spread``, the largest
    change of u or v across them relative to U."""
    if not profiles:
        raise ValueError("mean_profiles: no profiles given")
    u = np.array([p["u"] for p in profiles])
    v = np.array([p["v"] for p in profiles])
    out = dict(profiles[-1])
    out.update(
        u=u.mean(axis=0),
        v=v.mean(axis=0),
        spread=float(max(np.ptp(u, axis=0).max(), np.ptp(v, axis=0).max()) / out["U"]),
    )
    return out


def ghia_errors(
    profile: Mapping[str, Any], re: float, *, interior: bool = True, skip_suspect: bool = True
) -> dict[str, Any]:
    """Errors of a centreline profile against Ghia et al. (1982) at Reynolds number ``re``.

    The profile is read at Ghia's tabulated coordinates (linear interpolation along the line;
    exact when it was sampled there, as :func:`sample_coordinates` does). With ``interior`` the
    two boundary rows of each table (the wall and lid values) are left out, with
    ``skip_suspect`` the flagged entries (:data:`edacsph.data.SUSPECT`).

    Returns u_max, u_rms, v_max, v_rms (|computed - Ghia| over the points used, relative to the lid
    speed), max and rms over both lines together, and n_u, n_v (points used).
    """
    ref = ghia1982(re)
    L, U = float(profile.get("L", 1.0)), float(profile.get("U", 1.0))
    out: dict[str, Any] = {}
    diffs = []
    for coord, val, rc, rv, bad, key in (
        ("y", "u", ref.y, ref.u, ref.suspect_u, "u"),
        ("x", "v", ref.x, ref.v, ref.suspect_v, "v"),
    ):
        c = np.asarray(profile[coord], dtype=float) / L
        f = np.asarray(profile[val], dtype=float) / U
        order = np.argsort(c)
        keep = np.ones(len(rc), dtype=bool)
        if interior:
            keep &= (rc > 0.0) & (rc < 1.0)
        if skip_suspect:
            keep &= ~bad
        sim = np.interp(rc[keep], c[order], f[order])
        d = np.abs(sim - rv[keep])
        if not np.isfinite(d).all():
            raise ValueError(f"the {key} profile has no value at some tabulated point")
        out[f"{key}_max"] = float(d.max())
        out[f"{key}_rms"] = float(np.sqrt(np.mean(d * d)))
        out[f"n_{key}"] = int(keep.sum())
        diffs.append(d)
    d = np.concatenate(diffs)
    out["max"] = float(d.max())
    out["rms"] = float(np.sqrt(np.mean(d * d)))
    return out


def plot_centrelines(
    profile: Mapping[str, Any],
    path: str | os.PathLike,
    re: float | None = None,
    *,
    title: str | None = None,
    label: str = "SPH",
    dpi: int = 120,
) -> str:
    """Write a PNG of u(L/2, y) and v(x, L/2) with Ghia's points (when ``re`` is tabulated).

    Uses the Agg canvas directly, so it never touches pyplot's global state or backend.
    Returns the path written.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    L, U = float(profile.get("L", 1.0)), float(profile.get("U", 1.0))
    re = profile.get("Re") if re is None else re
    ref = None
    if re is not None:
        try:
            ref = ghia1982(re)
        except ValueError:
            ref = None
    fig = Figure(figsize=(9.0, 4.2))
    FigureCanvasAgg(fig)
    ax1, ax2 = fig.subplots(1, 2)
    ax1.plot(np.asarray(profile["u"]) / U, np.asarray(profile["y"]) / L, "-", label=label)
    ax2.plot(np.asarray(profile["x"]) / L, np.asarray(profile["v"]) / U, "-", label=label)
    if ref is not None:
        ax1.plot(ref.u, ref.y, "o", mfc="none", label="Ghia et al. (1982)")
        ax2.plot(ref.x, ref.v, "o", mfc="none", label="Ghia et al. (1982)")
    ax1.set_xlabel("u / U at x = L/2")
    ax1.set_ylabel("y / L")
    ax2.set_xlabel("x / L")
    ax2.set_ylabel("v / U at y = L/2")
    for ax in (ax1, ax2):
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize="small")
    if title is None and re is not None:
        title = f"Lid-driven cavity, Re = {float(re):g}"
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    path = os.fspath(path)
    fig.savefig(path, dpi=dpi, format="png")
    return path
