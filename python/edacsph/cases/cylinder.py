"""Flow past a circular cylinder between an inlet and an outlet (2D).

A cylinder of diameter D centred at the origin; uniform inflow U across the plane x = -upstream D
(an :class:`~edacsph.open_boundary.Inlet`), a hybrid non-reflecting
:class:`~edacsph.open_boundary.Outlet` at x = downstream D; nu = U D / Re. The sides are periodic
with period H = D / blockage: for a flow symmetric about the wake axis (steady at Re = 20) this is
the same as slip walls at y = +-H/2 (the mirror images of the cylinder in such walls form that
periodic row), without wall particles. The cylinder is ``layers`` rings of wall particles inside
r = D/2 (no slip: Adami walls, each particle's depth below the surface given for the linear
ghost velocity), the named body ``cylinder`` (its drag and lift coefficients
``cylinder_cd``, ``cylinder_cl`` in ``forces.csv``, with U and D as reference values); the fluid
lattice fills the rest, zones included, moving at U.

Blockage: D/H = ``blockage`` (0.05 by default), the inlet ``upstream`` = 20 D ahead of the centre
by default. The references are for the unconfined cylinder: Re = 20, steady: recirculation length
L_r = 0.93 D behind the cylinder (Coutanceau & Bouard 1977; Dennis & Chang 1970 give 0.94 D), drag
coefficient 2.05 (Dennis & Chang 1970); Re = 100: mean drag 1.33, lift amplitude 0.33, Strouhal
number 0.165 (Williamson 1996). No correction is applied: with slip lateral walls Sen, Mittal &
Biswas (2009, J. Fluid Mech. 620) find the blockage's effect insignificant below D/H = 0.01 and
the bubble length non-monotonic in D/H, and Mishra, Sen & Verma (2021) call it small below about
0.05. At Re = 20 the inlet's distance matters as much: the inlet imposes U across its plane, and
at low Re the cylinder slows the flow far upstream, so an inlet a few diameters ahead forces the
flow past it faster and raises the drag; at 5 D its effect was larger than that of halving the
blockage from 0.1 (benchmarks/results/README.md, "Flow past a cylinder"). The figures are
compared with the unconfined values as they are, the blockage and the inlet's distance stated
beside them (``docs/cases.md``).
"""

from __future__ import annotations

import math
from types import SimpleNamespace
from typing import Any

import numpy as np

from ..bodies import Motion
from ..open_boundary import Inlet, Outlet
from ..particles import ParticleArray
from ..scene import Scene, lattice
from .base import Case, Param

#: unconfined references (docs/cases.md)
LR_RE20 = 0.93  # recirculation length / D (Coutanceau & Bouard 1977)
CD_RE20 = 2.05  # drag coefficient (Dennis & Chang 1970)


def cylinder_particles(radius: float, dx: float, layers: int) -> np.ndarray:
    """Wall particles of a cylinder of ``radius`` at the origin: ``layers`` concentric rings at
    r = radius - (k + 1/2) dx, each with about 2 pi r / dx particles evenly spaced (the surface
    is then round at any resolution, not a staircase of the lattice). Shape (n, 2).

    The geometry of the body alone: a named body array takes it unchanged."""
    pts = []
    for k in range(layers):
        r = radius - (k + 0.5) * dx
        if r <= 0:
            pts.append(np.zeros((1, 2)))
            break
        n = max(int(round(2 * math.pi * r / dx)), 1)
        phi = (np.arange(n) + 0.5 * (k % 2)) * (2 * math.pi / n)
        pts.append(np.column_stack([r * np.cos(phi), r * np.sin(phi)]))
    return np.concatenate(pts)


def kick_motion(duration: float, omega0: float) -> Motion | None:
    """The start-up rotation of ``kick``: angular velocity omega0 sin(pi t / T) for t < T (its
    surface at omega0 D / 2, i.e. U / 2 for omega0 = U / D), at rest after, turned by
    2 omega0 T / pi in all. None for T = 0.

    A symmetric start leaves the shedding to grow from particle noise, which at coarse
    resolution takes many shedding periods; a brief asymmetric push starts it within a few."""
    if duration <= 0.0:
        return None
    T = float(duration)

    def omega(t: float) -> float:
        return omega0 * math.sin(math.pi * t / T) if 0.0 < t < T else 0.0

    def angle(t: float) -> float:
        tt = min(max(t, 0.0), T)
        return omega0 * T / math.pi * (1.0 - math.cos(math.pi * tt / T))

    return Motion(rotation=angle, angular_velocity=omega, center=(0.0, 0.0))


def surface_offsets(pts: np.ndarray, radius: float) -> np.ndarray:
    """x - x_foot for points inside a circle of ``radius`` at the origin, x_foot the nearest point
    of the circle (0 at the centre, where there is no foot)."""
    r = np.hypot(pts[:, 0], pts[:, 1])
    scale = np.where(r > 0, 1.0 - radius / np.where(r > 0, r, 1.0), 0.0)
    return pts * scale[:, None]


class Cylinder(Case):
    name = "cylinder"
    description = "flow past a circular cylinder, inlet and non-reflecting outlet, periodic sides"
    params = (
        Param("nx", int, 10, "", "particles across the diameter (dx = D/nx)", "[4, inf)"),
        Param("re", float, 20.0, "", "Reynolds number U D/nu", "(0, inf)"),
        Param("D", float, 1.0, "m", "cylinder diameter", "(0, inf)"),
        Param("U", float, 1.0, "m/s", "inflow speed", "(0, inf)"),
        Param("rho0", float, 1.0, "kg/m^3", "density", "(0, inf)"),
        Param("blockage", float, 0.05, "", "D/H, H the period across the flow", "(0, 0.5]"),
        Param(
            "upstream", float, 20.0, "D", "inlet plane distance upstream of the centre", "[1, inf)"
        ),
        Param(
            "downstream",
            float,
            10.0,
            "D",
            "outlet plane distance downstream of the centre",
            "[2, inf)",
        ),
        Param(
            "kick",
            float,
            0.0,
            "D/U",
            "duration of a start-up rotation that breaks the wake's symmetry (0: none)",
            "[0, inf)",
        ),
    )
    walls = True
    default_scheme = "edac-tv"
    tf = 40.0
    reference_note = (
        "unconfined cylinder: Re 20 L_r = 0.93 D (Coutanceau & Bouard 1977), C_d = 2.05 "
        "(Dennis & Chang 1970); blockage D/H = 0.05 and the inlet 20 D upstream by default, "
        "uncorrected"
    )

    def build(self, p: SimpleNamespace) -> Scene:
        D, U, rho0, layers = p.D, p.U, p.rho0, p.layers
        dx = D / p.nx
        # the buffers hold twice the kernel support (layers rows cover it once): the number
        # density of every buffer particle the fluid sees is then complete
        nbuf = 2 * layers
        lb = nbuf * dx
        ny = max(int(round(D / p.blockage / dx)), 2 * (2 * layers + 1))
        H = ny * dx
        x_in = -round(p.upstream * D / dx) * dx
        x_out = round(p.downstream * D / dx) * dx
        lo = [x_in - lb, -0.5 * H]
        hi = [x_out + lb + 2 * dx, 0.5 * H]  # room for a particle's last step before removal
        pts = lattice([x_in - lb, -0.5 * H], [x_out + lb, 0.5 * H], dx)
        r = np.hypot(pts[:, 0], pts[:, 1])
        fp = pts[r > 0.5 * D]
        wp = cylinder_particles(0.5 * D, dx, layers)
        m = rho0 * dx * dx
        fluid = ParticleArray("fluid", dim=2, x=fp[:, 0], y=fp[:, 1], m=m, rho=rho0, u=U)
        fluid.add_property("p", 0.0)
        body = ParticleArray("cylinder", dim=2, x=wp[:, 0], y=wp[:, 1], m=m, rho=rho0)
        # each ring particle less its foot on the circle: the linear ghost velocity's offsets,
        # exact here (the cut lattice leaves the fluid at no fixed distance from the surface,
        # from which a scheme would otherwise infer them)
        for name, col in zip(("dwx", "dwy"), surface_offsets(wp, 0.5 * D).T, strict=True):
            body.add_property(name, col)
        params = dict(
            rho0=rho0, nu=U * D / p.re, U=U, D=D, Re=p.re, blockage=D / H, H=H, g=[0.0, 0.0]
        )
        scene = Scene(self.name, 2, lo, hi, [False, True], dx, fluid, None, params)
        # a named body: forces.csv gets cylinder_fx, .., cylinder_cd and cylinder_cl (F / (rho U^2 D / 2))
        scene.add_body(
            "cylinder",
            body,
            kick_motion(p.kick * D / U, U / D),
            ref_point=(0.0, 0.0),
            ref_velocity=U,
            ref_length=D,
        )
        scene.open_boundaries = [
            Inlet(face=x_in, U=U, layers=nbuf),
            Outlet(face=x_out, layers=nbuf),
        ]
        return scene

    def errors(self, scene: Scene, t: float) -> dict[str, Any]:
        """Recirculation length behind the cylinder (in D) and its error against 0.93 D
        (meaningful for the steady flow at Re = 20)."""
        P = scene.params
        lr = recirculation_length(scene)
        out: dict[str, Any] = dict(recirculation=lr)
        if abs(P["Re"] - 20.0) < 1e-9:
            out["recirculation_err"] = (lr - LR_RE20) / LR_RE20
        return out


def recirculation_length(scene: Scene) -> float:
    """Length of the closed wake behind the cylinder, from its rear (x = D/2) to where the
    streamwise velocity on the axis (|y| < dx) turns positive, in units of D: bins of one dx
    along x, their mean u, the first zero crossing after negative values, linearly placed; 0
    when no bin is negative."""
    P, f = scene.params, scene.fluid
    D, dx = P["D"], scene.dx
    sel = (np.abs(f.y) < dx) & (f.x > 0.5 * D)
    if "ob_zone" in f:
        sel &= f["ob_zone"] == 0
    x, u = f.x[sel], f.u[sel]
    edges = np.arange(0.5 * D, x.max() + dx, dx) if len(x) else np.zeros(1)
    k = np.digitize(x, edges) - 1
    cnt = np.bincount(k, minlength=len(edges))
    su = np.bincount(k, weights=u, minlength=len(edges))
    centres = edges + 0.5 * dx
    ok = cnt > 0
    xc, uc = centres[ok], su[ok] / cnt[ok]
    neg = np.nonzero(uc < 0)[0]
    if not len(neg):
        return 0.0
    for i in range(neg[0], len(uc) - 1):
        if uc[i] < 0 <= uc[i + 1]:
            x0 = xc[i] - uc[i] * (xc[i + 1] - xc[i]) / (uc[i + 1] - uc[i])
            return float((x0 - 0.5 * D) / D)
    return float((xc[-1] - 0.5 * D) / D)


CASE = Cylinder()
errors = CASE.errors
