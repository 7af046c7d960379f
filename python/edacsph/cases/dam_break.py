"""2D dam break: a water column collapsing in an open tank (free surface).

Column W x H (1 x 2) against the left wall of a 4 x 4 tank with no lid, g = 9.81, rho0 = 1000.
Compared quantity: the surge front Z/W = (max x of the fluid + dx/2)/W against
T = t sqrt(2 g / W), with Koshizuka & Oka (1996) and Martin & Moyce (1952) (refdata shipped in
edacsph/data). Defaults as the classic set-up: c0 = 10 sqrt(2 g H), h = 1.3 dx, wall pressure
clamped at zero (a negative wall pressure would glue the fluid to the wall) and, for EDAC, walls
at impacts (the acoustic wall pressure and the mirrored normal velocity in the divergence) and
Monaghan artificial viscosity alpha = 0.1 (as WCSPH here).
"""

from __future__ import annotations

import csv
from importlib import resources
from types import SimpleNamespace

import numpy as np

from ..geometry import lattice, wall_layers
from ..particles import ParticleArray
from ..scene import Scene
from .base import Case, Param


def front(scene: Scene) -> float:
    """Surge front Z/W: the rightmost fluid particle's edge over the column width."""
    return float((scene.fluid.x.max() + 0.5 * scene.dx) / scene.params["W"])


def nondim_time(scene: Scene, t: float) -> float:
    return float(t * np.sqrt(2 * scene.params["gravity"] / scene.params["W"]))


def reference(series: str = "koshizuka_oka") -> np.ndarray:
    """Experimental surge-front data as an array of (T, Z) rows: ``koshizuka_oka`` (Koshizuka &
    Oka 1996) or ``martin_moyce`` (Martin & Moyce 1952, the a = 2.25 in series)."""
    name = {
        "koshizuka_oka": "dambreak_front_koshizuka_oka.csv",
        "martin_moyce": "dambreak_front_martin_moyce.csv",
    }.get(series)
    if name is None:
        raise ValueError(f"unknown series {series!r}; choose koshizuka_oka or martin_moyce")
    rows = []
    with resources.files("edacsph.data").joinpath(name).open() as fh:
        for row in csv.DictReader(fh):
            if series == "koshizuka_oka" and row["series"] != "experiment":
                continue
            if series == "martin_moyce" and row["series"] != "pysph_mm_a2.25in":
                continue
            rows.append((float(row["T"]), float(row["Z"])))
    return np.array(rows)


class DamBreak(Case):
    name = "dam_break"
    description = "collapsing water column in an open tank (free surface), front vs experiments"
    params = (
        Param("nx", int, 30, "", "particles across the column width (dx = W/nx)", "[4, inf)"),
        Param("W", float, 1.0, "m", "column width", "(0, inf)"),
        Param("H", float, 2.0, "m", "column height (a whole number of dx)", "(0, inf)"),
        Param(
            "tank", float, 4.0, "m", "tank width and wall height (a whole number of dx)", "(0, inf)"
        ),
        Param("g", float, 9.81, "m/s^2", "gravity", "(0, inf)"),
        Param("rho0", float, 1000.0, "kg/m^3", "density", "(0, inf)"),
        Param(
            "headroom",
            float,
            12.0,
            "m",
            "domain height above the tank walls (room for the jet up the right wall)",
            "(0, inf)",
        ),
    )
    walls = True
    default_scheme = "edac"
    # EDAC: walls that answer impacts (acoustic wall pressure, mirrored normal velocity in the
    # divergence; docs/schemes.md) instead of clipping the fluid's negative pressure, and
    # alpha = 0.1 artificial viscosity as WCSPH has in this case (the front then follows the
    # experiments more closely)
    scheme_defaults = {
        "edac": dict(
            hdx=1.3, clamp_wall_pressure=True, av_alpha=0.1, wall_impedance=1.0, wall_mirror=1.0
        ),
        "wcsph": dict(hdx=1.3),
    }
    tf = 1.0
    reference_note = "surge front vs Koshizuka & Oka (1996) and Martin & Moyce (1952)"

    def build(self, p: SimpleNamespace) -> Scene:
        """The domain extends ``headroom`` above the tank so that splashes stay inside it: the
        jet running up the right wall after the impact sheds tips, the finer the faster, that
        rise v^2/2g above it (the dam_break_walls benchmark records the largest speed)."""
        W, H, tank, g, rho0, layers = p.W, p.H, p.tank, p.g, p.rho0, p.layers
        if W >= tank:
            raise ValueError(f"the column (W = {W}) must be narrower than the tank ({tank})")
        dx = W / p.nx
        if abs(round(H / dx) * dx - H) > 1e-9 or abs(round(tank / dx) * dx - tank) > 1e-9:
            raise ValueError(
                f"H = {H} and tank = {tank} must be whole multiples of dx = W/nx = {dx}"
            )
        f = lattice([0.0, 0.0], [W, H], dx)
        w = wall_layers([0.0, 0.0], [tank, tank], dx, layers, sides="lrb")
        m = rho0 * dx * dx
        fluid = ParticleArray("fluid", x=f[:, 0], y=f[:, 1], m=m, rho=rho0)
        fluid.add_property("p", 0.0)
        wall = ParticleArray("wall", x=w[:, 0], y=w[:, 1], m=m, rho=rho0)
        U = float(np.sqrt(2 * g * H))
        t = layers * dx
        params = dict(
            rho0=rho0, nu=0.0, U=U, g=[0.0, -g], W=W, H=H, tank=tank, gravity=g, free_surface=True
        )
        return Scene(
            self.name,
            2,
            [-t, -t],
            [tank + t, tank + p.headroom],
            [False, False],
            dx,
            fluid,
            wall,
            params,
        )

    front = staticmethod(front)
    nondim_time = staticmethod(nondim_time)
    reference = staticmethod(reference)

    def errors(self, scene: Scene, t: float) -> dict[str, float]:
        """The front against Koshizuka & Oka, interpolated at the run's non-dimensional time
        (only within the data's time range)."""
        ref = reference()
        T = nondim_time(scene, t)
        out = dict(T=T, front=front(scene))
        if ref[0, 0] <= T <= ref[-1, 0]:
            zref = float(np.interp(T, ref[:, 0], ref[:, 1]))
            out["front_ref"] = zref
            out["front_error"] = abs(out["front"] - zref) / zref
        return out


CASE = DamBreak()
errors = CASE.errors
