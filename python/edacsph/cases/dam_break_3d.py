"""3D dam break onto a box obstacle: SPHERIC benchmark Test 2 (Kleefsman et al. 2005, J. Comput.
Phys. 206:363; the MARIN experiment), in PySPH's frame.

Tank 3.22 m (x) x 1.0 m (y, -0.5 to 0.5) x 1.0 m (z, up), open at the top; the water column
0 < x < 1.228, |y| < 0.5, 0 < z < H = 0.55 at the x = 0 end, released at t = 0, g = 9.81 down z;
the box obstacle 2.42 < x < 2.58, |y| < 0.2, 0 < z < 0.161 on the floor. Pressure probes on the
obstacle's upstream face (x = 2.42, y = 0): P1 at z = 0.021 m, P3 at z = 0.101 m, sampled into
``probes.csv`` every ``probe_every`` steps (Shepard interpolation over the fluid,
:mod:`edacsph.probes`).

Lattice: dx = H/nx; the column's length, the tank's length, width and height are rounded to
whole numbers of dx (``params`` records the values used: ``column``, ``tank``); the obstacle's
faces and the probes are placed exactly (its particles start at its faces on their own lattice),
so the probes sit on the face they measure.

The experiment's records (``reference``) are p* = p/(rho g H) against T; we read T as
t sqrt(g/H) rather than the t sqrt(2g/H) of the digitiser's docstring: the records' pressure
rise at P1 (T = 1.67) is then t = 0.40 s, while sqrt(2g/H) would put it at t = 0.28 s, barely
later than the 0.256 s in which the frictionless Ritter tip (speed 2 sqrt(gH), an upper bound on
any dam-break front) covers the 1.19 m from the column to the obstacle; fronts accelerate from
rest and run well below that speed. The same scaling is what the digitiser's own comparison
scripts apply.

Defaults as the 2D dam break (h = 1.3 dx, c0 = 10 sqrt(2 g H), wall pressure clamped at zero;
EDAC with walls that only push and artificial viscosity alpha = 0.1, as WCSPH), with the Wendland
C2 kernel (support 2h: 3 wall layers and about 74 neighbours in 3D, where the quintic's 3h would
need 4 layers and 250 neighbours).
"""

from __future__ import annotations

import csv
from importlib import resources
from types import SimpleNamespace

import numpy as np

from ..geometry import lattice, wall_layers
from ..particles import ParticleArray
from ..scene import Scene
from .base import Case, Param, cell_volume

#: the obstacle (lo, hi) in PySPH's frame
OBSTACLE = ((2.42, -0.2, 0.0), (2.58, 0.2, 0.161))
#: probe positions on the obstacle's upstream face (Kleefsman et al. 2005)
PROBES = {"P1": (2.42, 0.0, 0.021), "P3": (2.42, 0.0, 0.101)}


def reference(sensor: str = "P1") -> np.ndarray:
    """Experimental record of ``sensor`` (P1 or P3) as (T, p*) rows, T = t sqrt(g/H),
    p* = p/(rho g H), H = 0.55 m."""
    rows = []
    with (
        resources.files("edacsph.data").joinpath("dambreak_pressure_kleefsman2005.csv").open() as fh
    ):
        for row in csv.DictReader(fh):
            if row["sensor"] == sensor:
                rows.append((float(row["T"]), float(row["p_star"])))
    if not rows:
        raise ValueError(f"no experimental record for sensor {sensor!r}; there are P1 and P3")
    return np.array(rows)


def impact(T: np.ndarray, p: np.ndarray, level: float = 0.5, window: float = 0.5) -> dict:
    """Impact time and peak of a pressure record (non-dimensional T, p*): the first T at which
    p* reaches ``level`` (linear between samples; NaN if never) and the largest p* within
    ``window`` after it."""
    T = np.asarray(T, dtype=float)
    p = np.nan_to_num(np.asarray(p, dtype=float), nan=0.0)
    above = np.nonzero(p >= level)[0]
    if len(above) == 0:
        return dict(T_impact=float("nan"), p_peak=float(np.max(p, initial=0.0)), T_peak=np.nan)
    k = int(above[0])
    if k == 0:
        t_imp = float(T[0])
    else:
        t_imp = float(T[k - 1] + (level - p[k - 1]) * (T[k] - T[k - 1]) / (p[k] - p[k - 1]))
    sel = (T >= T[k - 1] if k else T >= T[0]) & (T <= t_imp + window)
    j = int(np.argmax(np.where(sel, p, -np.inf)))
    return dict(T_impact=t_imp, p_peak=float(p[j]), T_peak=float(T[j]))


def _rounded(length: float, dx: float) -> float:
    return max(int(round(length / dx)), 1) * dx


class DamBreak3D(Case):
    name = "dam_break_3d"
    description = "3D dam break onto a box (SPHERIC Test 2), pressure probes vs experiment"
    params = (
        Param("nx", int, 20, "", "particles across the column height (dx = H/nx)", "[4, inf)"),
        Param("H", float, 0.55, "m", "column height", "(0, inf)"),
        Param("g", float, 9.81, "m/s^2", "gravity", "(0, inf)"),
        Param("rho0", float, 1000.0, "kg/m^3", "density", "(0, inf)"),
        Param("headroom", float, 1.0, "m", "domain height above the tank walls", "(0, inf)"),
    )
    dims = (3,)
    walls = True
    default_scheme = "edac"
    scheme_defaults = {
        # clipping (wall_pushes_only) kept: the impact wall terms are validated in 2D only
        "edac": dict(
            kernel="wendland2",
            hdx=1.3,
            clamp_wall_pressure=True,
            av_alpha=0.1,
            wall_pushes_only=True,
        ),
        "wcsph": dict(kernel="wendland2", hdx=1.3),
    }
    tf = 1.5
    probe_every = 4
    reference_note = "pressure at P1, P3 vs Kleefsman et al. (2005); water front before impact"

    def build(self, p: SimpleNamespace) -> Scene:
        H, g, rho0, layers = p.H, p.g, p.rho0, p.layers
        dx = H / p.nx
        lx, wy, hz = _rounded(3.22, dx), _rounded(1.0, dx), _rounded(1.0, dx)
        cx = _rounded(1.228, dx)
        (ox0, oy0, oz0), (ox1, oy1, oz1) = OBSTACLE
        if cx + dx > ox0 or ox1 + dx > lx or H + dx > hz:
            raise ValueError(
                f"dx = H/nx = {dx:g} is too coarse for the tank: the column, the obstacle and "
                "the walls would touch"
            )
        y0 = -0.5 * wy
        f = lattice([0.0, y0, 0.0], [cx, -y0, H], dx)
        tank = wall_layers([0.0, y0, 0.0], [lx, -y0, hz], dx, layers, sides="lrbtn")
        box = lattice(
            [ox0, -0.5 * _rounded(oy1 - oy0, dx), oz0],
            [ox0 + _rounded(ox1 - ox0, dx), 0.5 * _rounded(oy1 - oy0, dx), _rounded(oz1, dx)],
            dx,
        )
        w = np.concatenate([tank, box])
        m = rho0 * cell_volume(dx, 3)
        fluid = ParticleArray("fluid", dim=3, **dict(zip("xyz", f.T)), m=m, rho=rho0, p=0.0)
        wall = ParticleArray("wall", dim=3, **dict(zip("xyz", w.T)), m=m, rho=rho0)
        t = layers * dx
        params = dict(
            rho0=rho0,
            nu=0.0,
            U=float(np.sqrt(2 * g * H)),
            g=[0.0, 0.0, -g],
            gravity=g,
            H=H,
            dx=dx,
            column=[cx, wy, H],
            tank=[lx, wy, hz],
            obstacle=[list(OBSTACLE[0]), list(OBSTACLE[1])],
            free_surface=True,
        )
        lo = [-t, y0 - t, -t]
        hi = [lx + t, -y0 + t, hz + p.headroom]
        return Scene(self.name, 3, lo, hi, [False] * 3, dx, fluid, wall, params)

    def probes(self, params: dict) -> dict[str, tuple[float, ...]]:
        """The probes this case samples: P1 and P3 on the obstacle's face."""
        return dict(PROBES)

    reference = staticmethod(reference)
    impact = staticmethod(impact)

    def errors(self, scene: Scene, t: float) -> dict[str, float]:
        """The water front (largest x of the fluid on the floor, z < 2 dx, plus dx/2) and T =
        t sqrt(g/H); pressures and their comparison are in the probes (:func:`impact`)."""
        P = scene.params
        f = scene.fluid
        low = f.z < 2 * scene.dx
        front = float(f.x[low].max() + 0.5 * scene.dx) if low.any() else float("nan")
        return dict(T=float(t * np.sqrt(P["gravity"] / P["H"])), front=front)


CASE = DamBreak3D()
errors = CASE.errors
