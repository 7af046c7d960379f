"""Water at rest in an open tank (the built-in ``hydrostatic_tank`` case, 2D or 3D).

Adami, Hu & Adams (2012): the wall condition must hold p = rho g (H - y) with no particle
crossing the walls.   python examples/hydrostatic_tank.py [3]
"""

import os
import sys

import edacsph
from edacsph import cases

small = os.environ.get("EDACSPH_EXAMPLE_SMALL") == "1"
dim = int(sys.argv[1]) if len(sys.argv) > 1 else 2
tank = cases.get("hydrostatic_tank")
scene = tank.make(nx=10 if small or dim == 3 else 40, dim=dim)
sim = edacsph.Simulation(scene, "edac", tf=0.5 if small else 5.0)
sim.run()
err = tank.errors(scene, sim.t)
print(
    f"{dim}D, t = {sim.t:g}: max |p - rho g (H - y)| = {err['p_linf']:.2e} rho g H below the "
    f"surface layer; max speed {err['speed']:.2e} sqrt(2 g H); {err['escaped']} particles out"
)
