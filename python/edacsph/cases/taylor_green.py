"""Taylor-Green vortex in the periodic unit square (decaying, exact solution).

u = -U e^{bt} cos(2 pi x) sin(2 pi y),  v = U e^{bt} sin(2 pi x) cos(2 pi y),
p = -rho U^2 e^{2bt} (cos 4 pi x + cos 4 pi y)/4,  b = -8 pi^2 nu / L^2  (= -8 pi^2/Re for U = L = 1).
"""

from __future__ import annotations

import numpy as np

from .._validate import particle_count, positive_numbers
from ..particles import ParticleArray
from ..scene import Scene, lattice

NAME = "taylor_green"
DESCRIPTION = "Taylor-Green vortex, periodic unit square, exact decaying solution"
DEFAULT_SCHEME = "edac-tv"
DEFAULTS = dict(nx=50, re=100.0, U=1.0, L=1.0, rho0=1.0, tf=2.0, perturb=0.0, seed=1)
#: a finished run has lost the flow when this error is above this value; this scheme serves the
#: case (a decay error of 0.5: the vortex's amplitude wrong by half)
FLOW_LOST = ("decay", 0.5, "edac-tv")


def make(
    nx: int = 50,
    re: float = 100.0,
    U: float = 1.0,
    L: float = 1.0,
    rho0: float = 1.0,
    perturb: float = 0.0,
    seed: int = 1,
    layers: int = 0,
) -> Scene:
    """Particles on a cell-centred lattice of nx x nx, velocity and pressure from the exact solution.

    perturb: shift each coordinate by perturb * dx * uniform(-1, 1) (seeded), to break the lattice.
    ``layers`` is accepted for a uniform case signature (no walls here).
    """
    nx, re, U, L, rho0 = _check(nx, re, U, L, rho0)
    if not 0.0 <= perturb < 0.5:
        raise ValueError(f"perturb must be in [0, 0.5), got {perturb!r}")
    dx = L / nx
    pts = lattice([0, 0], [L, L], dx)
    if perturb > 0:
        rng = np.random.default_rng(seed)
        pts = np.mod(pts + perturb * dx * rng.uniform(-1.0, 1.0, pts.shape), L)
    nu = U * L / re
    fluid = ParticleArray("fluid", dim=2, x=pts[:, 0], y=pts[:, 1], m=rho0 * dx * dx, rho=rho0)
    u, v, p = exact(pts[:, 0], pts[:, 1], 0.0, U=U, L=L, nu=nu, rho0=rho0)
    fluid.u, fluid.v = u, v
    fluid.add_property("p", p)
    params = dict(rho0=rho0, nu=nu, U=U, L=L, Re=re, g=[0.0, 0.0], perturb=perturb, seed=seed)
    return Scene(NAME, 2, [0.0, 0.0], [L, L], [True, True], dx, fluid, None, params)


def decay_rate(nu: float, L: float = 1.0) -> float:
    return -8.0 * np.pi**2 * nu / L**2


def exact(x, y, t, U=1.0, L=1.0, nu=0.01, rho0=1.0):
    """Exact (u, v, p) at points (x, y) and time t."""
    k = 2 * np.pi / L
    e = np.exp(decay_rate(nu, L) * t)
    u = -U * e * np.cos(k * x) * np.sin(k * y)
    v = U * e * np.sin(k * x) * np.cos(k * y)
    p = -rho0 * U * U * e * e * (np.cos(2 * k * x) + np.cos(2 * k * y)) / 4.0
    return u, v, p


def errors(scene: Scene, t: float) -> dict[str, float]:
    """Errors of the fluid state at time t against the exact solution.

    decay: |max|u| - U e^{bt}| / (U e^{bt});  l1_speed: mean | |u| - |u_e| | / mean |u_e|;
    p_l1: mean |(p - mean p) - (p_e - mean p_e)| / max|p_e| (global means removed: the pressure
    level is arbitrary, a local mean would hide the error).
    """
    P = scene.params
    f = scene.fluid
    ue, ve, pe = exact(f.x, f.y, t, U=P["U"], L=P["L"], nu=P["nu"], rho0=P["rho0"])
    speed = np.hypot(f.u, f.v)
    speed_e = np.hypot(ue, ve)
    umax_e = P["U"] * np.exp(decay_rate(P["nu"], P["L"]) * t)
    out = dict(
        decay=abs(speed.max() - umax_e) / umax_e,
        l1_speed=float(np.mean(np.abs(speed - speed_e)) / np.mean(speed_e)),
        umax=float(speed.max()),
        umax_exact=float(umax_e),
    )
    if "p" in f:
        dp = (f.p - f.p.mean()) - (pe - pe.mean())
        out["p_l1"] = float(np.mean(np.abs(dp)) / np.abs(pe).max())
    return out


def _check(nx, re, U, L, rho0):
    nx = particle_count(nx)
    positive_numbers(("re", re), ("U", U), ("L", L), ("rho0", rho0))
    return nx, float(re), float(U), float(L), float(rho0)
