"""Memory a run will need, estimated from its particle count and scheme before anything large is
allocated, against what the machine has: a run too large is refused with both figures instead of
being killed by the kernel part-way.

Per particle (docs/schemes.md, "Memory"): every property the scheme allocates (8 bytes each), its
neighbour lists (the full fluid-fluid list holds every neighbour once per row, without a skin as a
2-byte index relative to a 4-byte base per row (the narrow form), with one, or where the scene's
rows span too many indices for 16 bits (:func:`narrow_expected`), as a 4-byte index; it
is built in place, in slots of the last build's row length plus 1/32 and two entries, and keeps
each row's length, 4 bytes, beside its 8-byte row offset; walls keep no list among themselves),
the cell list (order, cell key and the sorted coordinates), the stages' per-particle work arrays
and the set-up's temporaries (the one calibrated term). The neighbour count is that of a lattice
at spacing dx inside the kernel support. A lattice being built also holds its meshgrid and the
stacked coordinates.
"""

from __future__ import annotations

import contextvars
import math
import os
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

GIB = 2.0**30
#: the estimate times this must fit in the available memory (the interpreter, libraries, output
#: buffers and the allocator's slack come on top of the particles)
HEADROOM = 1.25
_BASE_PROPS = 7  # x, y [, z], u, v [, w], m, rho, p of a 2D scene: 2 dim + 3
_WORK_ARRAYS = 4  # per-particle work arrays of the rate stages (System::work)
# float64 temporaries per particle while a scene is set up and checked (a case's exact solution,
# the set-up checks' masks and copies): the one calibrated term, set so that the estimate stays
# above the peak resident memory of Taylor-Green and 3D dam-break runs
# (benchmarks/memory_estimate.py; the lists are built in place, so the peak is the run's own
# arrays)
_SETUP_ARRAYS = 4

_budget: contextvars.ContextVar[dict | None] = contextvars.ContextVar(
    "edacsph_memory", default=None
)


def available_bytes() -> float:
    """MemAvailable from /proc/meminfo (free memory the kernel can hand out without swapping);
    elsewhere the free physical pages; inf when neither is known."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024.0
    except OSError:
        pass
    try:
        return float(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return math.inf


def neighbours(scheme: Any, dim: int) -> float:
    """Lattice points inside the kernel support: pi (s h/dx)^2 in 2D, 4/3 pi (s h/dx)^3 in 3D."""
    r = scheme.kernel.support_factor * scheme.hdx
    return math.pi * r * r if dim == 2 else 4.0 / 3.0 * math.pi * r**3


#: the widest index span of a row that the narrow form holds (NeighborList, neighbors.hpp)
NARROW_SPAN = 65535


def narrow_expected(n_fluid: int, length_x: float, radius: float) -> bool:
    """Whether the fluid-fluid list should take the narrow form: the fluid is sorted by cell with x
    the slowest axis, so a row spans about the particles of the three columns of cells around
    its own, n_fluid * 3 / (cells along x), cells at least ``radius`` wide over ``length_x`` (the
    box on a periodic x, else the fluid's extent)."""
    if n_fluid <= NARROW_SPAN + 1:
        return True  # no row spans more indices than there are
    cells = max(1, math.floor(length_x / radius)) if radius > 0 else 1
    return n_fluid * min(1.0, 3.0 / cells) <= NARROW_SPAN


def bytes_per_particle(scheme: Any, dim: int, skin: float = 0.0, narrow: bool = True) -> float:
    """Estimated bytes per fluid particle of a run with ``scheme`` (a wall particle costs less:
    fewer properties and no list of its own); with a neighbour-list skin (a fraction of h), also
    the kept list with the skin (in place, as above), its pruning's staging (4 bytes an entry)
    and the positions of the last build. ``narrow``: whether the fluid-fluid list can take the
    narrow form (:func:`narrow_expected`); it never does with a skin."""
    props = _BASE_PROPS + dim - 2 + len(scheme.fluid_properties(dim))
    narrow = narrow and skin == 0
    lists = _in_place_list(neighbours(scheme, dim), 2.0 if narrow else 4.0)
    if narrow:
        lists += 4.0  # the narrow form's base per row
    cells = 4 + 8 + 8 * dim
    extra = 0.0
    if skin > 0:
        r = (scheme.kernel.support_factor + skin) * scheme.hdx
        kept = math.pi * r * r if dim == 2 else 4.0 / 3.0 * math.pi * r**3
        extra = _in_place_list(kept) + 4.0 * kept + 8.0 * dim
    return 8.0 * (props + _WORK_ARRAYS + _SETUP_ARRAYS) + lists + cells + extra


def _in_place_list(entries: float, entry_bytes: float = 4.0) -> float:
    """Bytes per row of a list built in place: entries in slots of 33/32 of the row and two
    entries more, the 8-byte row offset and the 4-byte row length."""
    return entry_bytes * (entries * 33.0 / 32.0 + 2.0) + 8.0 + 4.0


def lattice_bytes(dim: int) -> float:
    """Bytes per point while a lattice is built (meshgrid, raveled and stacked coordinates)."""
    return 3.0 * 8.0 * dim


def _refuse(n: int, need: float, what: str) -> None:
    have = available_bytes()
    if need * HEADROOM > have:
        raise ValueError(
            f"{what.format(n=f'{n:,}')} would need about {need / GIB:.3g} GiB "
            f"(x {HEADROOM} headroom), and the machine has {have / GIB:.3g} GiB available "
            "(MemAvailable); reduce --nx (the particle count grows as nx^dim)"
        )


def check_run(n: int, scheme: Any, dim: int, skin: float = 0.0, narrow: bool = True) -> None:
    """Refuse a run of ``n`` particles that cannot fit in the available memory (``narrow``: see
    :func:`bytes_per_particle`)."""
    _refuse(
        n,
        n * bytes_per_particle(scheme, dim, skin, narrow),
        "a run of {n} particles with " + scheme.name,
    )


@contextmanager
def memory_budget(scheme: Any) -> Iterator[None]:
    """While active, every lattice or wall layer placed (geometry.lattice, wall_layers) counts
    its particles and refuses, before allocating them, a scene whose run with ``scheme`` would
    not fit (the case's make() needs no change: its particle count comes from its own
    placement calls)."""
    token = _budget.set(dict(scheme=scheme, n=0))
    try:
        yield
    finally:
        _budget.reset(token)


def reserve(n: int, dim: int) -> None:
    """Called by the placement helpers before they allocate ``n`` points in ``dim`` dimensions."""
    b = _budget.get()
    if b is None:  # no run announced: the lattice itself must fit
        _refuse(
            n, n * (lattice_bytes(dim) + 8.0 * (_BASE_PROPS + dim - 2)), "a lattice of {n} points"
        )
        return
    b["n"] += n
    scheme = b["scheme"]
    per = bytes_per_particle(scheme, dim) + lattice_bytes(dim)
    _refuse(b["n"], b["n"] * per, "a run of {n} particles with " + scheme.name)
