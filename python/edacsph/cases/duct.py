"""Poiseuille flow in a square duct started from rest by a body force (the 3D channel).

Duct of side L (0 < y, z < L; with a = L/2 and the centred coordinates Y = y - a, Z = z - a in
(-a, a)), no slip on its four walls, periodic along x, force f per unit mass along x, kinematic
viscosity nu. The velocity u(Y, Z, t) along x solves u_t = nu (u_YY + u_ZZ) + f with u = 0 on
the walls and u = 0 at t = 0. With the eigenfunctions phi_mn = cos(m pi Y/2a) cos(n pi Z/2a)
(m, n odd), eigenvalues lambda_mn = nu (pi/2a)^2 (m^2 + n^2), and the expansion of the constant
1 = sum_mn 16 (-1)^((m-1)/2 + (n-1)/2) / (pi^2 m n) phi_mn:

    u(Y, Z, t) = u_s(Y, Z) - sum_mn (16 f (-1)^((m+n)/2 - 1) / (pi^2 m n lambda_mn))
                             exp(-lambda_mn t) phi_mn(Y, Z)

and the steady profile in the single series that converges fast (summed over n in Y, exact in
Z):

    u_s(Y, Z) = 16 f a^2 / (nu pi^3) sum_{n odd} (-1)^((n-1)/2)
                [1 - cosh(n pi Z/2a)/cosh(n pi/2)] cos(n pi Y/2a) / n^3.

The slowest mode (1, 1) decays as exp(-2 nu (pi/L)^2 t): the default end time 5 L^2/(pi^2 nu)
leaves exp(-10) of it. Defaults as the plane channel's: L = 1, nu = 0.01, Re = u_max L/nu =
0.0125; the force follows from u_max = C f L^2/nu, C = u_s(0, 0) nu/(f L^2) = 0.0737.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from ..geometry import lattice, wall_layers
from ..particles import ParticleArray
from ..scene import Scene
from ._channel import fluid_error
from .base import Case, Param, cell_volume

#: terms of the single steady series (its error falls as n^-3: 1e-9 of u_max at 400)
STEADY_TERMS = 400
#: largest odd index per axis in the transient double series; modes with lambda t > 40 are
#: left out (exp(-40) ~ 4e-18)
TRANSIENT_INDEX = 799


def _cosh_ratio(n: np.ndarray, z: np.ndarray) -> np.ndarray:
    """cosh(n pi z/2) / cosh(n pi/2) for |z| <= 1, without overflow."""
    k = 0.5 * np.pi * n
    az = np.abs(z)
    return np.exp(k * (az - 1.0)) * (1.0 + np.exp(-2.0 * k * az)) / (1.0 + np.exp(-2.0 * k))


def steady(y, z, fx=1.697e-5, nu=0.01, L=1.0, terms=STEADY_TERMS) -> np.ndarray:
    """The steady profile u_s(y, z) (0 < y, z < L), single series."""
    a = 0.5 * L
    Y = (np.asarray(y, dtype=float) - a) / a
    Z = (np.asarray(z, dtype=float) - a) / a
    n = 2.0 * np.arange(terms)[:, None] + 1.0
    sign = np.where(np.arange(terms) % 2 == 0, 1.0, -1.0)[:, None]
    term = sign * (1.0 - _cosh_ratio(n, Z.ravel()[None, :])) * np.cos(0.5 * np.pi * n * Y.ravel())
    s = (term / n**3).sum(axis=0)
    return (16.0 * fx * a * a / (nu * np.pi**3) * s).reshape(Y.shape)


def exact(y, z, t, fx=1.697e-5, nu=0.01, L=1.0) -> np.ndarray:
    """The start-up solution u(y, z, t) (0 < y, z < L); t = inf gives the steady profile."""
    us = steady(y, z, fx, nu, L)
    if t == np.inf:
        return us
    if t <= 0:
        return np.zeros_like(us)
    a = 0.5 * L
    k2 = nu * (0.5 * np.pi / a) ** 2  # lambda_mn = k2 (m^2 + n^2)
    # the modes that still matter: lambda_mn t < 40
    top = min(TRANSIENT_INDEX, int(np.sqrt(40.0 / (k2 * t))) | 1)
    m = np.arange(1, top + 1, 2, dtype=float)
    sgn = np.where(((m - 1) / 2) % 2 == 0, 1.0, -1.0)
    lam = k2 * (m[:, None] ** 2 + m[None, :] ** 2)
    amp = 16.0 * fx * np.outer(sgn / m, sgn / m) / (np.pi**2 * lam) * np.exp(-lam * t)
    Y = np.asarray(y, dtype=float).ravel() - a
    Z = np.asarray(z, dtype=float).ravel() - a
    cy = np.cos(0.5 * np.pi * np.outer(Y, m) / a)
    cz = np.cos(0.5 * np.pi * np.outer(Z, m) / a)
    transient = ((cy @ amp) * cz).sum(axis=1)
    return us - transient.reshape(us.shape)


def centre_coefficient() -> float:
    """C in u_max = C f L^2 / nu: the steady centreline speed for f = nu = L = 1."""
    return float(steady(np.array([0.5]), np.array([0.5]), 1.0, 1.0, 1.0)[0])


class Duct(Case):
    name = "duct"
    description = "body-force-driven flow in a square duct from rest, start-up series solution"
    params = (
        Param("nx", int, 20, "", "particles across the side (dx = L/nx)", "[4, inf)"),
        Param("re", float, 0.0125, "", "Reynolds number u_max L/nu (centreline speed)", "(0, inf)"),
        Param("nu", float, 0.01, "m^2/s", "kinematic viscosity", "(0, inf)"),
        Param("L", float, 1.0, "m", "side of the square cross-section", "(0, inf)"),
        Param("rho0", float, 1.0, "kg/m^3", "density", "(0, inf)"),
        Param(
            "strip",
            float,
            0.0,
            "m",
            "least periodic length along x (at least what the kernel needs)",
            "[0, inf)",
        ),
    )
    dims = (3,)
    walls = True
    default_scheme = "edac"
    # 5 L^2/(pi^2 nu) at the defaults: the slowest mode decayed by exp(-10)
    tf = 51.0
    reference_note = "start-up double series and steady series of square-duct Poiseuille flow"

    def build(self, p: SimpleNamespace) -> Scene:
        """Fluid on a lattice of nx x nx across the duct, a periodic strip along x just long
        enough for the kernel (2 layers + 2 spacings, or ``strip``), ``p.layers`` rows of walls
        beyond each of the four sides (edges filled)."""
        L, layers = p.L, p.layers
        dx = L / p.nx
        ncol = max(int(round(p.strip / dx)), 2 * layers + 2)
        lx = ncol * dx
        t = layers * dx
        f = lattice([0.0, 0.0, 0.0], [lx, L, L], dx)
        w = wall_layers([0.0, 0.0, 0.0], [lx, L, L], dx, layers, sides="btnf")
        m = p.rho0 * cell_volume(dx, 3)
        fluid = ParticleArray("fluid", dim=3, **dict(zip("xyz", f.T)), m=m, rho=p.rho0, p=0.0)
        wall = ParticleArray("wall", dim=3, **dict(zip("xyz", w.T)), m=m, rho=p.rho0)
        umax = p.re * p.nu / L
        fx = umax * p.nu / (centre_coefficient() * L * L)
        params = dict(
            rho0=p.rho0,
            nu=p.nu,
            U=umax,
            umax=umax,
            g=[fx, 0.0, 0.0],
            fx=fx,
            L=L,
            Re=p.re,
            dx=dx,
            t_steady=5.0 * L * L / (np.pi**2 * p.nu),
        )
        lo, hi = [0.0, -t, -t], [lx, L + t, L + t]
        return Scene(self.name, 3, lo, hi, [True, False, False], dx, fluid, wall, params)

    exact = staticmethod(exact)
    steady = staticmethod(steady)

    def errors(self, scene: Scene, t: float) -> dict[str, float]:
        """Max and RMS of u - u_exact over the fluid, and max |v|, |w|, relative to the steady
        centreline speed."""
        P = scene.params
        ue = exact(scene.fluid.y, scene.fluid.z, t, P["fx"], P["nu"], P["L"])
        return fluid_error(scene, ue, P["umax"])


CASE = Duct()
errors = CASE.errors
