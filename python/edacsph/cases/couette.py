"""Plane Couette flow started impulsively (Morris, Fox & Zhu 1997).

Lower plate at rest, upper plate (y = L) moving at U from t = 0:
u(y, t) = U y/L + sum_{n>=1} 2U/(n pi) (-1)^n sin(n pi y/L) exp(-nu n^2 pi^2 t/L^2)
Defaults as the classic case: L = 1, nu = 0.01, Re = U L/nu = 0.0125 (U = 1.25e-4).
In 3D the plates are periodic in x and z; the solution is the same.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from ..scene import Scene
from ._channel import CHANNEL_PARAMS, fluid_error, make_channel
from .base import Case


def exact(y, t, U=1.25e-4, nu=0.01, L=1.0, terms=2000):
    """Start-up series solution u(y, t) (many terms: the series converges slowly near y = L)."""
    y = np.asarray(y, dtype=float)
    u = U * y / L
    if t == np.inf:
        return u
    n = np.arange(1, terms + 1)[:, None]
    series = (
        2
        * U
        / (n * np.pi)
        * (-1.0) ** n
        * np.sin(n * np.pi * y[None, :] / L)
        * np.exp(-nu * n**2 * np.pi**2 * t / L**2)
    )
    return u + series.sum(axis=0)


class Couette(Case):
    name = "couette"
    description = (
        "shear flow between a fixed and a moving plate, from rest, start-up series solution"
    )
    params = CHANNEL_PARAMS
    dims = (2, 3)
    walls = True
    default_scheme = "edac"
    tf = 100.0
    reference_note = "start-up series solution (Morris, Fox & Zhu 1997)"

    def build(self, p: SimpleNamespace) -> Scene:
        U = p.re * p.nu / p.L
        scene, dx = make_channel(self.name, p, top_speed=U)
        scene.params.update(rho0=p.rho0, nu=p.nu, U=U, L=p.L, Re=p.re, g=[0.0] * p.dim)
        return scene

    exact = staticmethod(exact)

    def errors(self, scene: Scene, t: float) -> dict[str, float]:
        """Max and RMS error of u against the series, relative to the plate speed."""
        P = scene.params
        ue = exact(scene.fluid.y, t, P["U"], P["nu"], P["L"])
        return fluid_error(scene, ue, P["U"])


CASE = Couette()
errors = CASE.errors
