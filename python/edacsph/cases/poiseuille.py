"""Plane Poiseuille flow started from rest by a body force (Morris, Fox & Zhu 1997).

Plates at y = 0 and y = L (no slip), force F along x:
u(y, t) = F y (L - y)/(2 nu) - sum_n 4 F L^2/(nu pi^3 (2n+1)^3) sin((2n+1) pi y/L) exp(-(2n+1)^2 pi^2 nu t/L^2)
Defaults as the classic case: L = 1, nu = 0.01, Re = u_max L/nu = 0.0125 (u_max = 1.25e-4,
F = 8 nu u_max/L^2 = 1e-5). Steady after t ~ 5 L^2/(pi^2 nu) ~ 50. In 3D the plates are
periodic in x and z; the solution is the same.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from ..scene import Scene
from ._channel import CHANNEL_PARAMS, fluid_error, make_channel
from .base import Case


def exact(y, t, fx=1e-5, nu=0.01, L=1.0, terms=200):
    """Start-up series solution u(y, t)."""
    y = np.asarray(y, dtype=float)
    u = fx * y * (L - y) / (2 * nu)
    if t == np.inf:
        return u
    for n in range(terms):
        k = 2 * n + 1
        u = u - 4 * fx * L**2 / (nu * np.pi**3 * k**3) * np.sin(k * np.pi * y / L) * np.exp(
            -(k**2) * np.pi**2 * nu * t / L**2
        )
    return u


class Poiseuille(Case):
    name = "poiseuille"
    description = (
        "body-force-driven channel flow from rest, periodic strip, start-up series solution"
    )
    params = CHANNEL_PARAMS
    dims = (2, 3)
    walls = True
    default_scheme = "edac"
    tf = 100.0
    reference_note = "start-up series solution (Morris, Fox & Zhu 1997)"

    def build(self, p: SimpleNamespace) -> Scene:
        scene, dx = make_channel(self.name, p)
        umax = p.re * p.nu / p.L
        fx = 8.0 * p.nu * umax / p.L**2
        g = [fx] + [0.0] * (p.dim - 1)
        scene.params.update(rho0=p.rho0, nu=p.nu, U=umax, L=p.L, Re=p.re, fx=fx, g=g, umax=umax)
        return scene

    exact = staticmethod(exact)

    def errors(self, scene: Scene, t: float) -> dict[str, float]:
        """Max and RMS error of u against the series, relative to the steady centreline speed."""
        P = scene.params
        ue = exact(scene.fluid.y, t, P["fx"], P["nu"], P["L"])
        return fluid_error(scene, ue, P["umax"])


CASE = Poiseuille()
errors = CASE.errors
