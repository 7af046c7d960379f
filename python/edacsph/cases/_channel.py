"""The plane channel shared by Poiseuille and Couette: plates at y = 0 and y = L, periodic in x
(and z in 3D) over a strip only a few kernel widths long (the flow is uniform along x and z)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from ..geometry import lattice
from ..particles import ParticleArray
from ..scene import Scene
from .base import Param, cell_volume

#: the parameters both channels declare
CHANNEL_PARAMS = (
    Param("nx", int, 20, "", "particles across the plate spacing (dx = L/nx)", "[4, inf)"),
    Param("re", float, 0.0125, "", "Reynolds number U L/nu", "(0, inf)"),
    Param("nu", float, 0.01, "m^2/s", "kinematic viscosity", "(0, inf)"),
    Param("L", float, 1.0, "m", "plate spacing", "(0, inf)"),
    Param("rho0", float, 1.0, "kg/m^3", "density", "(0, inf)"),
    Param("strip", float, 0.4, "m", "least periodic length along x (and z)", "(0, inf)"),
)


def make_channel(case: str, p: SimpleNamespace, top_speed: float = 0.0) -> tuple[Scene, float]:
    """Fluid on a lattice of nx particles across the gap, ``p.layers`` rows of wall particles
    beyond each plate; the strip is at least ``p.strip`` long (along x, and z in 3D) and wide
    enough for the kernel (4 radii).

    Returns the scene (params to be filled by the case) and dx.
    """
    dim, layers, L = p.dim, p.layers, p.L
    dx = L / p.nx
    # The periodic length must hold twice the kernel support (minimum image); a little more is safe.
    ncol = max(int(round(p.strip / dx)), 2 * layers + 2)
    lx = ncol * dx
    t = layers * dx
    if dim == 2:
        fluid_pts = lattice([0.0, 0.0], [lx, L], dx)
        below = lattice([0.0, -t], [lx, 0.0], dx)
        above = lattice([0.0, L], [lx, L + t], dx)
    else:
        fluid_pts = lattice([0.0, 0.0, 0.0], [lx, L, lx], dx)
        below = lattice([0.0, -t, 0.0], [lx, 0.0, lx], dx)
        above = lattice([0.0, L, 0.0], [lx, L + t, lx], dx)
    wall_pts = np.concatenate([below, above])
    m = p.rho0 * cell_volume(dx, dim)
    fluid = ParticleArray("fluid", dim=dim, **dict(zip("xyz", fluid_pts.T)), m=m, rho=p.rho0)
    wall = ParticleArray("wall", dim=dim, **dict(zip("xyz", wall_pts.T)), m=m, rho=p.rho0)
    wall.u = np.where(wall.y > L, top_speed, 0.0)
    fluid.add_property("p", 0.0)
    lo = [0.0, -t] + [0.0] * (dim - 2)
    hi = [lx, L + t] + [lx] * (dim - 2)
    periodic = [True, False] + [True] * (dim - 2)
    scene = Scene(case, dim, lo, hi, periodic, dx, fluid, wall, dict(rho0=p.rho0, nu=1.0, U=1.0))
    return scene, dx


def fluid_error(scene: Scene, u_exact: np.ndarray, scale: float) -> dict[str, float]:
    """Max and RMS of (u - u_exact) over fluid particles, relative to ``scale``; |v| max too
    (and |w| max in 3D): the exact cross-stream velocities are 0."""
    du = scene.fluid.u - u_exact
    out = dict(
        linf=float(np.abs(du).max() / scale),
        l2=float(np.sqrt(np.mean(du * du)) / scale),
        vmax=float(np.abs(scene.fluid.v).max() / scale),
    )
    if scene.dim == 3:
        out["wmax"] = float(np.abs(scene.fluid.w).max() / scale)
    return out
