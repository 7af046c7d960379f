"""Water at rest in an open tank under gravity (Adami, Hu & Adams 2012): the wall condition must
hold the hydrostatic pressure p = rho0 g (H - y) with no particle crossing a wall.

Fluid of depth H fills a tank of width W (in 3D a W x W square tank, x and z), at rest with
p = 0: it settles to the hydrostatic state through an acoustic transient that the viscosity
damps. Walls left, right and below (in 3D also front and back), ``layers`` rows thick, rising to
1.5 H; the domain reaches ``top`` H, open above the fluid.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from ..geometry import lattice, wall_layers
from ..particles import ParticleArray
from ..scene import Scene
from .base import Case, Param, cell_volume


def exact_pressure(y, H: float = 0.5, g: float = 1.0, rho0: float = 1.0) -> np.ndarray:
    """The hydrostatic pressure rho0 g (H - y) (zero at the free surface y = H)."""
    return rho0 * g * (H - np.asarray(y, dtype=float))


class HydrostaticTank(Case):
    name = "hydrostatic_tank"
    description = "water at rest in an open tank under gravity, exact hydrostatic pressure"
    params = (
        Param("nx", int, 20, "", "particles across the tank width (dx = W/nx)", "[4, inf)"),
        Param("W", float, 1.0, "m", "tank width (x, and z in 3D)", "(0, inf)"),
        Param("H", float, 0.5, "m", "water depth (a whole number of dx, at least 3)", "(0, inf)"),
        Param("g", float, 1.0, "m/s^2", "gravity", "(0, inf)"),
        Param("nu", float, 0.05, "m^2/s", "kinematic viscosity (damps the start-up)", "[0, inf)"),
        Param("rho0", float, 1.0, "kg/m^3", "density", "(0, inf)"),
        Param(
            "top",
            float,
            1.5,
            "H",
            "domain height over the depth (walls rise to 1.5 H)",
            "[1.5, inf)",
        ),
    )
    dims = (2, 3)
    walls = True
    default_scheme = "edac"
    tf = 5.0
    reference_note = "hydrostatic pressure rho0 g (H - y), fluid at rest"

    def build(self, p: SimpleNamespace) -> Scene:
        W, H, dim, layers = p.W, p.H, p.dim, p.layers
        dx = W / p.nx
        if abs(round(H / dx) * dx - H) > 1e-9:
            raise ValueError(f"H = {H} must be a whole multiple of dx = W/nx = {dx}")
        if round(H / dx) < 3:  # errors() compares the pressure below the surface layer
            raise ValueError(
                f"H = {H} is {round(H / dx)} rows of dx = W/nx = {dx}: the tank needs at least 3 "
                "(the pressure is compared below the surface layer, y < H - 2 dx)"
            )
        t = layers * dx
        if dim == 2:
            f = lattice([0, 0], [W, H], dx)
            w = wall_layers([0, 0], [W, 1.5 * H], dx, layers, sides="lrb")
            lo, hi = [-t, -t], [W + t, p.top * H]
        else:
            f = lattice([0, 0, 0], [W, H, W], dx)
            w = wall_layers([0, 0, 0], [W, 1.5 * H, W], dx, layers, sides="lrbnf")
            lo, hi = [-t, -t, -t], [W + t, p.top * H, W + t]
        m = p.rho0 * cell_volume(dx, dim)
        fluid = ParticleArray("fluid", dim=dim, **dict(zip("xyz", f.T)), m=m, rho=p.rho0, p=0.0)
        wall = ParticleArray("wall", dim=dim, **dict(zip("xyz", w.T)), m=m, rho=p.rho0)
        g = [0.0, -p.g] + [0.0] * (dim - 2)
        params = dict(
            rho0=p.rho0,
            nu=p.nu,
            U=float(np.sqrt(2 * p.g * H)),
            g=g,
            H=H,
            W=W,
            gravity=p.g,
            free_surface=True,
        )
        return Scene(self.name, dim, lo, hi, [False] * dim, dx, fluid, wall, params)

    exact_pressure = staticmethod(exact_pressure)

    def errors(self, scene: Scene, t: float) -> dict[str, float]:
        """p_linf: max |p - rho0 g (H - y)| / (rho0 g H) below the surface layer (y < H - 2 dx,
        where the kernel support is full); speed: max |u| / sqrt(2 g H) (0 at rest); escaped:
        fluid particles outside the tank (x or z outside [0, W], y < 0)."""
        P = scene.params
        f = scene.fluid
        H, rho0, g = P["H"], P["rho0"], P["gravity"]
        inner = f.y < H - 2 * scene.dx
        dp = np.abs(f.p - exact_pressure(f.y, H, g, rho0))[inner]
        vel = [f.u, f.v] + ([f.w] if scene.dim == 3 else [])
        speed = np.sqrt(sum(c * c for c in vel))
        out_x = (f.x < 0) | (f.x > P["W"]) | (f.y < 0)
        if scene.dim == 3:
            out_x |= (f.z < 0) | (f.z > P["W"])
        return dict(
            p_linf=float(dp.max() / (rho0 * g * H)),
            speed=float(speed.max() / P["U"]),
            escaped=int(out_x.sum()),
        )


CASE = HydrostaticTank()
errors = CASE.errors
