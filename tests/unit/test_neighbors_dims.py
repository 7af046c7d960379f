"""A neighbour search in 3D after one in 2D in the same process: the per-thread candidate buffer
is shared by both dimensions and must hold three coordinate rows after a 2D search grew it for
two (the heap was corrupted otherwise: glibc aborted the process)."""

from __future__ import annotations

import os
import subprocess
import sys

SCRIPT = """
import numpy as np, edacsph
edacsph.set_threads(1)
rng = np.random.default_rng(0)
# many candidates per stencil in 2D grow the buffer ...
edacsph.find_neighbors(rng.random((20000, 2)), 0.05, [0, 0], [1, 1], [True, True])
# ... then 3D searches with fewer candidates per stencil than its capacity
for n in (400, 600, 800, 1000, 2000):
    edacsph.find_neighbors(rng.random((n, 3)), 0.3, [0, 0, 0], [1, 1, 1], [True] * 3)
print("ok")
"""


def test_3d_search_after_2d_search_keeps_the_heap_intact():
    env = dict(os.environ, MALLOC_CHECK_="3", OMP_NUM_THREADS="1")
    r = subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.strip() == "ok", r.stderr[-2000:]
