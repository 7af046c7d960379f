"""edacsph: Entropically Damped Artificial Compressibility SPH with a C++ core.

Script a case in a few lines::

    import edacsph
    scene = edacsph.cases.get("taylor_green").make(nx=50)
    sim = edacsph.Simulation(scene, "edac", tf=1.0)
    sim.run()
    print(edacsph.cases.get("taylor_green").errors(scene, sim.t))
"""

from __future__ import annotations

import os as _os

# OpenMP threads that wait at a barrier spin by default (libgomp: ACTIVE for a while). On a machine
# whose cores are busy with other work, a spinning waiter takes the core from the thread it waits
# for, and 2 threads run many times slower than 1. Sleeping waiters cost little on a quiet machine
# (benchmarks/results/README.md, "Waiting threads"). The runtime reads this once, when the core loads it below; a user's
# own setting is kept.
if "OMP_WAIT_POLICY" not in _os.environ and "GOMP_SPINCOUNT" not in _os.environ:
    _os.environ["OMP_WAIT_POLICY"] = "PASSIVE"

from . import _core, analysis, cases, data, schemes
from ._threads import serial_below, set_serial_below
from .bodies import FreeBody, Motion
from .forces import Forces
from .geometry import lattice, wall_layers
from .kernels import Kernel, kernel_names
from .neighbors import NeighborList, find_neighbors, find_pairs
from .particles import ParticleArray
from .scene import Scene
from .simulation import BlowUpError, Interrupted, OutputError, Simulation

__version__ = "0.1.0"


def set_threads(n: int) -> None:
    """Use ``n`` OpenMP threads in the core (no effect in a build without OpenMP). A run of a
    scene below ``serial_below()`` particles uses one (:func:`set_serial_below`)."""
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        raise ValueError(f"threads must be a positive integer, got {n!r}")
    _core.set_threads(n)


def have_openmp() -> bool:
    """Whether the compiled core uses OpenMP."""
    return bool(_core.have_openmp())


__all__ = [
    "BlowUpError",
    "Forces",
    "FreeBody",
    "Motion",
    "Interrupted",
    "OutputError",
    "Kernel",
    "NeighborList",
    "ParticleArray",
    "Scene",
    "Simulation",
    "analysis",
    "cases",
    "data",
    "find_neighbors",
    "find_pairs",
    "have_openmp",
    "kernel_names",
    "lattice",
    "wall_layers",
    "schemes",
    "serial_below",
    "set_serial_below",
    "set_threads",
    "__version__",
]
