"""Plane Couette flow started impulsively (Morris, Fox & Zhu 1997).

Lower plate at rest, upper plate (y = L) moving at U from t = 0:
u(y, t) = U y/L + sum_{n>=1} 2U/(n pi) (-1)^n sin(n pi y/L) exp(-nu n^2 pi^2 t/L^2)
Defaults as the classic case: L = 1, nu = 0.01, Re = U L/nu = 0.0125 (U = 1.25e-4).
"""

from __future__ import annotations

import numpy as np

from .._validate import positive_numbers
from ..scene import Scene
from ._channel import fluid_error, make_channel

NAME = "couette"
DESCRIPTION = "shear flow between a fixed and a moving plate, from rest, start-up series solution"
DEFAULT_SCHEME = "edac"
DEFAULTS = dict(nx=20, re=0.0125, nu=0.01, L=1.0, rho0=1.0, tf=100.0, strip=0.4)


def make(
    nx: int = 20,
    re: float = 0.0125,
    nu: float = 0.01,
    L: float = 1.0,
    rho0: float = 1.0,
    strip: float = 0.4,
    layers: int = 3,
) -> Scene:
    """nx: particles across the plate spacing; layers: wall rows (enough for the kernel support)."""
    positive_numbers(("re", re), ("nu", nu), ("L", L), ("rho0", rho0), ("strip", strip))
    U = re * nu / L
    scene, dx = make_channel(NAME, nx, layers, rho0, strip, L, top_speed=U)
    scene.params.update(rho0=rho0, nu=nu, U=U, L=L, Re=re, g=[0.0, 0.0])
    return scene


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


def errors(scene: Scene, t: float) -> dict[str, float]:
    """Max and RMS error of u against the series, relative to the plate speed."""
    P = scene.params
    ue = exact(scene.fluid.y, t, P["U"], P["nu"], P["L"])
    return fluid_error(scene, ue, P["U"])
