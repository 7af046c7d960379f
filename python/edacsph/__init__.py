"""edacsph: Entropically Damped Artificial Compressibility SPH with a C++ core.

The public API: particle arrays, kernels and neighbour search (more comes with the schemes).
"""

from __future__ import annotations

from . import _core
from .kernels import Kernel, kernel_names
from .neighbors import NeighborList, find_neighbors, find_pairs
from .particles import ParticleArray

__version__ = "0.1.0"


def set_threads(n: int) -> None:
    """Use ``n`` OpenMP threads in the core (no effect in a build without OpenMP)."""
    if not isinstance(n, int) or n < 1:
        raise ValueError(f"threads must be a positive integer, got {n!r}")
    _core.set_threads(n)


def have_openmp() -> bool:
    """Whether the compiled core uses OpenMP."""
    return bool(_core.have_openmp())


__all__ = [
    "Kernel",
    "NeighborList",
    "ParticleArray",
    "find_neighbors",
    "find_pairs",
    "have_openmp",
    "kernel_names",
    "set_threads",
    "__version__",
]
