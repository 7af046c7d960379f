"""The plane channel shared by Poiseuille and Couette: plates at y = 0 and y = L, periodic in x
over a strip only a few kernel widths long (the flow is uniform along x)."""

from __future__ import annotations

import numpy as np

from .._validate import layer_count, particle_count
from ..particles import ParticleArray
from ..scene import Scene, lattice


def make_channel(
    case: str,
    nx: int,
    layers: int,
    rho0: float,
    strip: float,
    L: float = 1.0,
    top_speed: float = 0.0,
) -> tuple[Scene, float]:
    """Fluid on a lattice of nx particles across the gap, ``layers`` rows of wall particles beyond
    each plate; the strip is at least ``strip`` long and wide enough for the kernel (4 radii).

    Returns the scene (params to be filled by the case) and dx.
    """
    nx, layers = particle_count(nx), layer_count(layers)
    dx = L / nx
    # The periodic length must hold twice the kernel support (minimum image); a little more is safe.
    ncol = max(int(round(strip / dx)), 2 * layers + 2)
    lx = ncol * dx
    fluid_pts = lattice([0.0, 0.0], [lx, L], dx)
    below = lattice([0.0, -layers * dx], [lx, 0.0], dx)
    above = lattice([0.0, L], [lx, L + layers * dx], dx)
    wall_pts = np.concatenate([below, above])
    m = rho0 * dx * dx
    fluid = ParticleArray("fluid", dim=2, x=fluid_pts[:, 0], y=fluid_pts[:, 1], m=m, rho=rho0)
    wall = ParticleArray("wall", dim=2, x=wall_pts[:, 0], y=wall_pts[:, 1], m=m, rho=rho0)
    wall.u = np.where(wall.y > L, top_speed, 0.0)
    fluid.add_property("p", 0.0)
    scene = Scene(
        case,
        2,
        [0.0, -layers * dx],
        [lx, L + layers * dx],
        [True, False],
        dx,
        fluid,
        wall,
        dict(rho0=rho0, nu=1.0, U=1.0),
    )
    return scene, dx


def fluid_error(scene: Scene, u_exact: np.ndarray, scale: float) -> dict[str, float]:
    """Max and RMS of (u - u_exact) over fluid particles, relative to ``scale``; |v| max too."""
    du = scene.fluid.u - u_exact
    return dict(
        linf=float(np.abs(du).max() / scale),
        l2=float(np.sqrt(np.mean(du * du)) / scale),
        vmax=float(np.abs(scene.fluid.v).max() / scale),
    )
