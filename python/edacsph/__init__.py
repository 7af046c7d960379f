"""edacsph: Entropically Damped Artificial Compressibility SPH with a C++ core.

Script a case in a few lines::

    import edacsph
    scene = edacsph.cases.get("taylor_green").make(nx=50)
    sim = edacsph.Simulation(scene, "edac", tf=1.0)
    sim.run()
    print(edacsph.cases.get("taylor_green").errors(scene, sim.t))
"""

from __future__ import annotations

# How waiting OpenMP threads wait (a bounded spin on free cores, else sleep) must be in the
# environment before the core loads the OpenMP runtime, which reads it once: importing _wait
# chooses it, so it comes first.
# isort: off
from . import _wait  # noqa: F401
# isort: on

from . import _core, analysis, cases, data, schemes
from ._threads import serial_below, set_serial_below
from ._wait import wait_policy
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
    "wait_policy",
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
