"""Bitwise determinism: the same run gives identical fields with 1 and 2 threads and when repeated.

Every neighbour sum is gathered per particle in an order fixed by its row (no atomics, no
reduction across threads), and the neighbour lists are built in fixed blocks joined in block order, so the
thread count cannot change any floating-point sum."""

from __future__ import annotations

import numpy as np
import pytest

import edacsph
from edacsph import cases

RUNS = [
    ("taylor_green", "edac-tv", dict(nx=20, perturb=0.1), {}),
    ("taylor_green", "wcsph", dict(nx=16), {}),
    ("poiseuille", "edac", dict(nx=10, layers=3), {}),
    ("dam_break", "edac", dict(nx=8), dict(hdx=1.3, clamp_wall_pressure=True)),
    ("taylor_green", "edac-c", dict(nx=16, perturb=0.1), {}),
    ("poiseuille", "edac-c", dict(nx=10, layers=4), {}),
    ("couette", "edac-c", dict(nx=10, layers=4), dict(ghost_velocity="linear")),
]


def run(case, scheme, make, opts, threads):
    edacsph.set_threads(threads)
    try:
        scene = cases.get(case).make(**make)
        edacsph.Simulation(scene, scheme, tf=1e3, max_steps=60, **opts).run()
        return {
            name: {p: pa[p].copy() for p in pa.properties} for name, pa in scene.arrays().items()
        }
    finally:
        edacsph.set_threads(2)


@pytest.mark.parametrize("case,scheme,make,opts", RUNS, ids=[f"{r[0]}-{r[1]}" for r in RUNS])
def test_bitwise_identical_across_threads_and_repeats(case, scheme, make, opts):
    a = run(case, scheme, make, opts, 1)
    b = run(case, scheme, make, opts, 2)
    c = run(case, scheme, make, opts, 2)
    for other in (b, c):
        for name in a:
            for prop in a[name]:
                np.testing.assert_array_equal(
                    a[name][prop], other[name][prop], err_msg=f"{case} {scheme} {name}.{prop}"
                )
