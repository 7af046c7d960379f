"""Lid-driven cavity: the unit square with its top wall sliding at speed U (Ghia, Ghia & Shin 1982).

Fluid on the cell-centred lattice of [0, L]^2, at rest; ``layers`` rows of wall particles continue
the lattice beyond all four sides (corners included). Every wall particle above the lid (y > L)
moves at u = U, the others are at rest; walls stay in place. nu = U L / Re.

There is no exact solution: the reference is the steady centreline profiles u(L/2, y) and
v(x, L/2) of Ghia et al. (1982), tabulated for Re = 100, 400, 1000, 3200, 5000, 7500 and 10000
(shipped in ``edacsph/data/ghia1982``). The reference implementation runs it to t = 10 with
nx = 50 and averages the last five outputs (every 500 steps); see
:mod:`edacsph.analysis.cavity` for the post-processing.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._validate import layer_count, particle_count, positive_numbers
from ..data import GHIA_RE, GhiaTable, ghia1982
from ..particles import ParticleArray
from ..scene import Scene, lattice

NAME = "cavity"
DESCRIPTION = "lid-driven square cavity from rest, steady centreline profiles vs Ghia et al. (1982)"
DEFAULT_SCHEME = "edac-tv"
DEFAULTS = dict(nx=50, re=100.0, U=1.0, L=1.0, rho0=1.0, tf=10.0)


def make(
    nx: int = 50,
    re: float = 100.0,
    U: float = 1.0,
    L: float = 1.0,
    rho0: float = 1.0,
    layers: int = 3,
) -> Scene:
    """nx: fluid particles along each side (dx = L/nx); layers: wall rows beyond every side
    (3 cover the quintic kernel at h = dx; the reference implementation uses 5)."""
    nx, layers = particle_count(nx), layer_count(layers)
    positive_numbers(("re", re), ("U", U), ("L", L), ("rho0", rho0))
    re, U, L, rho0 = float(re), float(U), float(L), float(rho0)
    dx = L / nx
    ext = layers * dx
    pts = lattice([-ext, -ext], [L + ext, L + ext], dx)
    inside = (pts[:, 0] > 0) & (pts[:, 0] < L) & (pts[:, 1] > 0) & (pts[:, 1] < L)
    fp, wp = pts[inside], pts[~inside]
    m = rho0 * dx * dx
    fluid = ParticleArray("fluid", dim=2, x=fp[:, 0], y=fp[:, 1], m=m, rho=rho0)
    fluid.add_property("p", 0.0)
    wall = ParticleArray("wall", dim=2, x=wp[:, 0], y=wp[:, 1], m=m, rho=rho0)
    wall.u = np.where(wall.y > L, U, 0.0)
    params = dict(
        rho0=rho0,
        nu=U * L / re,
        U=U,
        L=L,
        dx=dx,
        Re=re,
        g=[0.0, 0.0],
        layers=layers,
        free_surface=False,
    )
    return Scene(NAME, 2, [-ext, -ext], [L + ext, L + ext], [False, False], dx, fluid, wall, params)


def reference(re: float = 100.0) -> GhiaTable:
    """Ghia et al. (1982) centreline table for ``re`` (one of the tabulated Reynolds numbers)."""
    return ghia1982(re)


def has_reference(re: float) -> bool:
    return float(re) in GHIA_RE


def errors(
    scene: Scene, t: float, h: float | None = None, kernel: str = "quintic"
) -> dict[str, Any]:
    """Centreline errors of the current state against Ghia et al. at the scene's Re.

    Instantaneous (no time average; ``t`` is only for the case contract): SPH-interpolates u and v
    of fluid and wall particles onto the centrelines (``h`` defaults to dx, the cases' h) and
    compares over the interior tabulated points, suspect entries left out. Keys as
    :func:`edacsph.analysis.cavity.ghia_errors` (errors relative to the lid speed).
    """
    from ..analysis.cavity import centreline_profiles, ghia_errors

    P = scene.params
    prof = centreline_profiles(
        scene.arrays(), h=scene.dx if h is None else h, kernel=kernel, L=P["L"], U=P["U"]
    )
    return ghia_errors(prof, P["Re"])
