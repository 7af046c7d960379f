"""The threads a run's time loop uses: every thread the core is set to (``set_threads``), except
in scenes so small that waking the other threads for each of a step's parallel loops costs more
than they give; those run on one thread (the results are bitwise the same on any count).

The threshold is a particle count (fluid and walls), ``EDACSPH_SERIAL_BELOW`` in the
environment at import or :func:`set_serial_below`; 0 always uses every thread. Its default
depends on how waiting threads wait (_wait.py): where they sleep, each loop's wake is dear and the
crossover of one and two threads lies near 5,000 particles; where they spin a while, it lies
below 1,000 (``python benchmarks/wait_policy.py --nx 20 30 40 50 70 100 --policies PASSIVE
SPIN=3000`` on the 2-core machine of the benchmark records).
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager

from . import _core, _wait

#: the default threshold where waiting threads sleep, and where they spin before they sleep
DEFAULT_SERIAL_BELOW = 5000
DEFAULT_SERIAL_BELOW_SPINNING = 500


def _checked(n: object, what: str) -> int:
    if not isinstance(n, int) or isinstance(n, bool) or n < 0:
        raise ValueError(f"{what} must be a non-negative integer (a particle count), got {n!r}")
    return n


def _from_environment() -> int:
    raw = os.environ.get("EDACSPH_SERIAL_BELOW")
    if raw is None:
        return DEFAULT_SERIAL_BELOW_SPINNING if _wait.spinning() else DEFAULT_SERIAL_BELOW
    value: object
    try:
        value = int(raw.strip())
    except ValueError:
        value = raw  # not a number: refused below, quoting the text
    return _checked(value, "EDACSPH_SERIAL_BELOW")


_serial_below = _from_environment()


def set_serial_below(n: int) -> None:
    """Run scenes of fewer than ``n`` particles (fluid and walls) on one thread; 0: never."""
    global _serial_below
    _serial_below = _checked(n, "serial_below")


def serial_below() -> int:
    """The particle count below which a run uses one thread (:func:`set_serial_below`)."""
    return _serial_below


def threads_for(particles: int) -> int:
    """The threads a time loop over ``particles`` particles uses: one below
    :func:`serial_below`, else those set."""
    k = int(_core.max_threads())
    return 1 if particles < _serial_below else k


@contextmanager
def run_threads(particles: int) -> Iterator[int]:
    """While active, the core uses :func:`threads_for` ``particles`` threads; yields that count."""
    k, use = int(_core.max_threads()), threads_for(particles)
    if use == k:
        yield k
        return
    _core.set_threads(use)
    try:
        yield use
    finally:
        _core.set_threads(k)
