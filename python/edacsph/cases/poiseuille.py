"""Plane Poiseuille flow started from rest by a body force (Morris, Fox & Zhu 1997).

Plates at y = 0 and y = L (no slip), force F along x:
u(y, t) = F y (L - y)/(2 nu) - sum_n 4 F L^2/(nu pi^3 (2n+1)^3) sin((2n+1) pi y/L) exp(-(2n+1)^2 pi^2 nu t/L^2)
Defaults as the classic case: L = 1, nu = 0.01, Re = u_max L/nu = 0.0125 (u_max = 1.25e-4,
F = 8 nu u_max/L^2 = 1e-5). Steady after t ~ 5 L^2/(pi^2 nu) ~ 50.
"""

from __future__ import annotations

import numpy as np

from .._validate import positive_numbers
from ..scene import Scene
from ._channel import fluid_error, make_channel

NAME = "poiseuille"
DESCRIPTION = "body-force-driven channel flow from rest, periodic strip, start-up series solution"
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
    scene, dx = make_channel(NAME, nx, layers, rho0, strip, L)
    umax = re * nu / L
    fx = 8.0 * nu * umax / L**2
    scene.params.update(rho0=rho0, nu=nu, U=umax, L=L, Re=re, fx=fx, g=[fx, 0.0], umax=umax)
    return scene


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


def errors(scene: Scene, t: float) -> dict[str, float]:
    """Max and RMS error of u against the series, relative to the steady centreline speed."""
    P = scene.params
    ue = exact(scene.fluid.y, t, P["fx"], P["nu"], P["L"])
    return fluid_error(scene, ue, P["umax"])
