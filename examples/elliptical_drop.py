"""Monaghan's elliptical drop, scripted through the public API (not a built-in case): a circular
patch of inviscid fluid with u = -A0 x, v = A0 y stretches into an ellipse whose semi-axes follow
an ODE (shared/refdata/analytic.md). EDAC handles the free surface.  python examples/elliptical_drop.py
"""

import os

import numpy as np

import edacsph
from edacsph import ParticleArray, Scene, lattice


def run(small: bool = False) -> dict:
    A0, c0, nx = 100.0, 1400.0, (20 if small else 40)
    tf = 0.0038 if small else 0.0076
    dx = 1.0 / nx
    pts = lattice([-1.05, -1.05], [1.05, 1.05], dx)
    pts = pts[np.hypot(pts[:, 0], pts[:, 1]) < 1.0]
    drop = ParticleArray("fluid", x=pts[:, 0], y=pts[:, 1], u=-A0 * pts[:, 0], v=A0 * pts[:, 1],
                         m=dx * dx, rho=1.0, p=0.0)
    scene = Scene("elliptical_drop", 2, [-3, -3], [3, 3], [False, False], dx, drop, None,
                  dict(rho0=1.0, nu=0.0, U=A0, g=[0.0, 0.0]))
    sim = edacsph.Simulation(scene, "edac", tf=tf, hdx=1.3, c0=c0)
    sim.run()
    # Semi-axes from the ODE dA/dt = A^2 (a^4 - 1)/(a^4 + 1), da/dt = -a A, A(0) = A0, a(0) = 1.
    f = lambda y: np.array([y[0] ** 2 * (y[1] ** 4 - 1) / (y[1] ** 4 + 1), -y[1] * y[0]])  # noqa: E731
    y, h = np.array([A0, 1.0]), sim.t / 2000
    for _ in range(2000):  # classical RK4
        k1 = f(y); k2 = f(y + h / 2 * k1); k3 = f(y + h / 2 * k2); k4 = f(y + h * k3)  # noqa: E702
        y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    b_exact = 1.0 / y[1]
    b = drop.y.max() + 0.5 * dx  # the drop's edge along y
    return dict(t=sim.t, b=b, b_exact=b_exact, error=abs(b - b_exact) / b_exact)


if __name__ == "__main__":
    r = run(os.environ.get("EDACSPH_EXAMPLE_SMALL") == "1")
    print(f"t = {r['t']:.4g}: semi-major axis {r['b']:.4f}, exact {r['b_exact']:.4f} "
          f"({100 * r['error']:.2f} % off)")
