"""Taylor-Green vortex with EDAC + transport velocity; prints the errors against the exact solution.

    python examples/taylor_green.py
"""

import os

import edacsph
from edacsph import cases

small = os.environ.get("EDACSPH_EXAMPLE_SMALL") == "1"
tg = cases.get("taylor_green")
scene = tg.make(nx=16 if small else 50, re=100)
sim = edacsph.Simulation(scene, "edac-tv", tf=0.1 if small else 2.0, output_dir="tg_output", overwrite=True)
info = sim.run()
print(f"{info.steps} steps in {info.wall_time:.1f} s; errors at t = {sim.t:g}:")
for key, value in tg.errors(scene, sim.t).items():
    print(f"  {key:12s} {value:.4g}")
