"""Shared test helpers."""

from __future__ import annotations

import os

# Tests that compare one thread with two must run two even in their small scenes: the run-time
# switch to one thread below a particle count (edacsph._threads) is off for the suite and the
# processes it starts; test_thread_policy.py tests the switch itself.
os.environ.setdefault("EDACSPH_SERIAL_BELOW", "0")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

import edacsph  # noqa: E402


def brute_force_pairs(points, radius, lo=None, hi=None, periodic=None):
    """All pairs i < j closer than radius, by exhaustive search with the same arithmetic as the
    core: d = x_j - x_i, minimum image on periodic axes, r^2 = sum d^2 < radius^2."""
    pts = np.asarray(points, dtype=float)
    n, dim = pts.shape
    per = [False] * dim if periodic is None else list(periodic)
    out_i, out_j = [], []
    with np.errstate(over="ignore", invalid="ignore"):  # huge coordinates: r^2 = inf, no pair
        return _brute(pts, n, dim, per, radius, lo, hi, out_i, out_j)


def _brute(pts, n, dim, per, radius, lo, hi, out_i, out_j):
    for i in range(n - 1):
        d = pts[i + 1 :] - pts[i]
        for a in range(dim):
            if per[a]:
                length = hi[a] - lo[a]
                da = d[:, a]
                da = np.where(da > 0.5 * length, da - length, da)
                da = np.where(da < -0.5 * length, da + length, da)
                d[:, a] = da
        r2 = d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]
        if dim == 3:
            r2 = r2 + d[:, 2] * d[:, 2]
        js = np.nonzero(r2 < radius * radius)[0] + i + 1
        out_i.append(np.full(len(js), i))
        out_j.append(js)
    if not out_i:
        return set()
    return set(zip(np.concatenate(out_i).tolist(), np.concatenate(out_j).tolist()))


def run_channel_errors(case, nx, times=(2.0, 100.0), scheme="edac", **scheme_options):
    """Run a channel case (3 wall layers) and return {t: max |u - u_exact| / U} at each time."""
    import edacsph
    from edacsph import cases

    mod = cases.get(case)
    scene = mod.make(nx=nx, layers=3)
    sim = edacsph.Simulation(scene, scheme, tf=0.0, **scheme_options)
    out = {}
    for t in times:
        sim.tf = t
        sim.run()
        out[t] = mod.errors(scene, sim.t)["linf"]
    return out


def open_tank(nx=20, H=0.5, W=1.0, g=1.0, nu=0.05, layers=3, top=1.5):
    """Water of depth H at rest (p = 0) in an open tank of width W (walls left, right, bottom up to
    1.5 H); the domain reaches ``top`` * H. Gravity g downwards: the built-in hydrostatic_tank."""
    from edacsph import cases

    return cases.get("hydrostatic_tank").make(nx=nx, H=H, W=W, g=g, nu=nu, layers=layers, top=top)


@pytest.fixture
def one_thread():
    """Run on one thread (small runs are as fast, and not slowed by a busy shared machine), then
    restore the thread count. Modules opt in with ``pytestmark = pytest.mark.usefixtures(...)``."""
    before = edacsph._core.max_threads()
    edacsph.set_threads(1)
    yield
    edacsph.set_threads(max(int(before), 1))
