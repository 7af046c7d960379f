"""Impulsively started Couette flow with EDAC against the start-up series.

    python examples/couette.py
"""

import os

import edacsph
from edacsph import cases

small = os.environ.get("EDACSPH_EXAMPLE_SMALL") == "1"
couette = cases.get("couette")
scene = couette.make(nx=10 if small else 20, layers=3)
sim = edacsph.Simulation(scene, "edac", tf=0.0)
for t in (1.0, 5.0) if small else (1.0, 10.0, 100.0):
    sim.tf = t
    sim.run()
    e = couette.errors(scene, t)
    print(f"t = {t:5g}: max error {e['linf']:.3e}, rms {e['l2']:.3e} (relative to the plate speed)")
