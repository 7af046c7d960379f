"""Start-up Poiseuille flow with EDAC; compares the velocity profile with the series solution.

    python examples/poiseuille.py
"""

import os

import numpy as np

import edacsph
from edacsph import cases

small = os.environ.get("EDACSPH_EXAMPLE_SMALL") == "1"
pois = cases.get("poiseuille")
scene = pois.make(nx=10 if small else 20, layers=3)
sim = edacsph.Simulation(scene, "edac", tf=0.0)
for t in (2.0, 10.0) if small else (2.0, 10.0, 100.0):
    sim.tf = t
    sim.run()
    y = np.sort(np.unique(np.round(scene.fluid.y, 9)))
    u = [scene.fluid.u[np.isclose(scene.fluid.y, yy)].mean() for yy in y]
    exact = pois.exact(y, t, scene.params["fx"], scene.params["nu"])
    print(f"t = {t:5g}: max |u - exact| / u_max = {pois.errors(scene, t)['linf']:.3e}; "
          f"centre u = {u[len(u) // 2]:.4e} (exact {exact[len(u) // 2]:.4e})")
