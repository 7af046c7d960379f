"""Write the format-2 snapshots these tests restart from. Run it with an edacsph that writes
format 2 (the one before scene parameters, scheme options and derived parameters were written
apart), from this directory:

    PYTHONPATH=/path/to/old/edacsph/python OMP_NUM_THREADS=1 python make_format2.py

It keeps the snapshots at steps 10 and 20 of each run: a restart from step 10 continues to 20.
"""

import shutil
import tempfile
from pathlib import Path

import edacsph
from edacsph import cases

RUNS = {
    "wcsph_noviscosity": ("poiseuille", dict(nx=6, layers=3), "wcsph", dict(viscosity=False)),
    "edac_seed": ("taylor_green", dict(nx=8, perturb=0.1), "edac", dict(form="seed", alpha=0.4)),
}

for tag, (case, make, scheme, opts) in RUNS.items():
    with tempfile.TemporaryDirectory() as d:
        scene = cases.get(case).make(**make)
        edacsph.Simulation(
            scene, scheme, tf=1e3, max_steps=20, pfreq=10, output_dir=d, xdmf=False, **opts
        ).run()
        for step in (10, 20):
            shutil.copy(Path(d) / f"{case}_{step:06d}.h5", f"{tag}_{step:06d}.h5")
