"""A scene that is not a built-in case, through the public API: water at rest in an open tank.

Adami, Hu & Adams (2012): the wall condition must hold p = rho g (H - y) with no particle
crossing the walls.   python examples/hydrostatic_tank.py
"""

import os

import numpy as np

import edacsph
from edacsph import ParticleArray, Scene, lattice, wall_layers

small = os.environ.get("EDACSPH_EXAMPLE_SMALL") == "1"
W, H, g, nx, layers = 1.0, 0.5, 1.0, (10 if small else 40), 3
dx = W / nx
f = lattice([0, 0], [W, H], dx)
w = wall_layers([0, 0], [W, 1.5 * H], dx, layers, sides="lrb")  # open top
fluid = ParticleArray("fluid", x=f[:, 0], y=f[:, 1], m=dx * dx, rho=1.0, p=0.0)
wall = ParticleArray("wall", x=w[:, 0], y=w[:, 1], m=dx * dx, rho=1.0)
scene = Scene("hydrostatic_tank", 2, [-layers * dx] * 2, [W + layers * dx, 1.5 * H],
              [False, False], dx, fluid, wall,
              dict(rho0=1.0, nu=0.05, U=np.sqrt(2 * g * H), g=[0.0, -g], H=H))
sim = edacsph.Simulation(scene, "edac", tf=0.5 if small else 5.0)
sim.run()
inner = fluid.y < H - 2 * dx
err = np.abs(fluid.p - g * (H - fluid.y))[inner].max()
print(f"t = {sim.t:g}: max |p - rho g (H - y)| = {err:.2e} (rho g H = {g * H}); "
      f"lowest particle at y = {fluid.y.min():.4f} (wall at 0)")
