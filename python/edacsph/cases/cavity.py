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

from types import SimpleNamespace
from typing import Any

import numpy as np

from ..data import GHIA_RE, GhiaTable, ghia1982
from ..particles import ParticleArray
from ..scene import Scene, lattice
from .base import Case, Param


class Cavity(Case):
    name = "cavity"
    description = (
        "lid-driven square cavity from rest, steady centreline profiles vs Ghia et al. (1982)"
    )
    params = (
        Param("nx", int, 50, "", "fluid particles along each side (dx = L/nx)", "[4, inf)"),
        Param("re", float, 100.0, "", "Reynolds number U L/nu", "(0, inf)"),
        Param("U", float, 1.0, "m/s", "lid speed", "(0, inf)"),
        Param("L", float, 1.0, "m", "side of the cavity", "(0, inf)"),
        Param("rho0", float, 1.0, "kg/m^3", "density", "(0, inf)"),
    )
    walls = True
    default_scheme = "edac-tv"
    tf = 10.0
    reference_note = "Ghia, Ghia & Shin (1982) centreline profiles (Re 100 to 10000)"

    def build(self, p: SimpleNamespace) -> Scene:
        """Walls continue the lattice beyond all four sides, ``layers`` rows (3 cover the
        quintic kernel at h = dx; the reference implementation uses 5)."""
        re, U, L, rho0, layers = p.re, p.U, p.L, p.rho0, p.layers
        dx = L / p.nx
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
        return Scene(
            self.name, 2, [-ext, -ext], [L + ext, L + ext], [False, False], dx, fluid, wall, params
        )

    @staticmethod
    def reference(re: float = 100.0) -> GhiaTable:
        """Ghia et al. (1982) centreline table for ``re`` (one of the tabulated Reynolds
        numbers)."""
        return ghia1982(re)

    @staticmethod
    def has_reference(re: float) -> bool:
        return float(re) in GHIA_RE

    def errors(
        self, scene: Scene, t: float, h: float | None = None, kernel: str = "quintic"
    ) -> dict[str, Any]:
        """Centreline errors of the current state against Ghia et al. at the scene's Re.

        Instantaneous (no time average; ``t`` is only for the case contract): SPH-interpolates
        u and v of fluid and wall particles onto the centrelines (``h`` defaults to dx, the
        cases' h) and compares over the interior tabulated points, suspect entries left out.
        Keys as :func:`edacsph.analysis.cavity.ghia_errors` (errors relative to the lid speed).
        """
        from ..analysis.cavity import centreline_profiles, ghia_errors

        P = scene.params
        prof = centreline_profiles(
            scene.arrays(), h=scene.dx if h is None else h, kernel=kernel, L=P["L"], U=P["U"]
        )
        return ghia_errors(prof, P["Re"])


CASE = Cavity()
reference = Cavity.reference
has_reference = Cavity.has_reference
errors = CASE.errors
