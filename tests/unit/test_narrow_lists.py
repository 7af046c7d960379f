"""The fluid-fluid list's narrow form (16-bit entries relative to a base per row, modulo the fluid
count; ``System.narrow_lists``): the same rows as the wide form, a run bitwise the same in either,
periodic rows as compact as any, and the wide form where a row spans too many indices."""

from __future__ import annotations

import numpy as np
import pytest

import edacsph
from edacsph import _core, _memory, cases
from edacsph.particles import ParticleArray

RUNS = [
    ("taylor_green", dict(nx=20), "edac-tv"),
    ("dam_break", dict(nx=10), "edac"),
    ("dam_break_3d", dict(nx=6), "wcsph"),
]


def _run(case: str, kw: dict, scheme: str, narrow: bool, steps: int = 6):
    c = cases.get(case)
    opts = c.scheme_options(scheme)
    sim = edacsph.Simulation(
        c.make(scheme=edacsph.schemes.get(scheme, **opts), **kw),
        scheme,
        tf=10.0,
        max_steps=steps,
        quiet=True,
        **opts,
    )
    sim.system.narrow_lists = narrow
    sim.run()
    return sim


@pytest.mark.parametrize("case,kw,scheme", RUNS, ids=[r[0] for r in RUNS])
def test_a_run_is_bitwise_the_same_in_either_form(case, kw, scheme):
    narrow = _run(case, kw, scheme, True)
    wide = _run(case, kw, scheme, False)
    assert narrow.system.narrow_lists and not wide.system.narrow_lists
    for name in narrow.scene.fluid.properties:
        np.testing.assert_array_equal(
            narrow.scene.fluid[name], wide.scene.fluid[name], err_msg=name
        )
    a, b = narrow.system.neighbor_lists(), wide.system.neighbor_lists()
    for k in a:
        np.testing.assert_array_equal(a[k][0], b[k][0], err_msg=k)
        np.testing.assert_array_equal(a[k][1], b[k][1], err_msg=k)


def _system(x: np.ndarray, y: np.ndarray, lo, hi, periodic, dx: float):
    f = ParticleArray("fluid", dim=2, x=x, y=y, m=dx * dx, rho=1.0, p=0.0)
    return _core.System2D(f.core, None, lo, hi, periodic, _core.KernelKind.quintic, dx), f


def _block(nx: int, ny: int, dx: float):
    gx, gy = np.meshgrid((np.arange(nx) + 0.5) * dx, (np.arange(ny) + 0.5) * dx, indexing="ij")
    return gx.ravel(), gy.ravel()


def _pairs(s) -> set[tuple[int, int]]:
    off, idx = s.neighbor_lists()["fluid-fluid"]
    rows = np.repeat(np.arange(len(off) - 1), np.diff(off))
    return set(zip(rows.tolist(), idx.tolist()))


def test_periodic_rows_stay_narrow_beyond_the_16_bit_count():
    """70,000 particles in a doubly periodic square: the rows on the first cells along x reach
    the last ones, 69,000 indices away, and are still 16-bit modulo the count; the entries are
    exactly those of the wide form."""
    dx = 1.0 / 264
    x, y = _block(264, 264, dx)
    s, f = _system(x, y, [0.0, 0.0], [1.0, 1.0], [True, True], dx)
    s.update_neighbors(True)
    assert len(f) > 65_536 and s.narrow_lists
    assert _memory.narrow_expected(len(f), 1.0, s.radius)  # the memory estimate foresaw it
    off, idx = s.neighbor_lists()["fluid-fluid"]
    first = idx[off[0] : off[1]]
    assert first.max() - first.min() > 65_536  # the first row does wrap
    narrow = _pairs(s)
    s.narrow_lists = False
    s.update_neighbors(False)
    assert not s.narrow_lists and _pairs(s) == narrow


def test_a_row_spanning_too_many_indices_gets_the_wide_form():
    """A column 12 spacings wide and 20,000 tall: a few cells across, so every row reaches into
    the neighbouring slabs of cells along x, tens of thousands of particles each side (80,000
    indices in all, more than 16 bits take): the build keeps the wide form, with the rows the
    exact pair search finds, and so does the next build (no failed pass per build)."""
    dx = 1e-3
    x, y = _block(12, 20000, dx)
    s, f = _system(x, y, [0.0, 0.0], [12 * dx, 20.0], [False, False], dx)
    s.update_neighbors(True)
    assert not s.narrow_lists
    assert not _memory.narrow_expected(len(f), float(np.ptp(f["x"])), s.radius)  # foreseen
    n = len(f)
    off, idx = s.neighbor_lists()["fluid-fluid"]
    got = np.sort(np.repeat(np.arange(n), np.diff(off)) * n + idx)
    i, j = edacsph.neighbors.find_pairs(np.column_stack([f["x"], f["y"]]), s.radius)
    expect = np.sort(np.concatenate([i * n + j, j * n + i, np.arange(n) * (n + 1)]))
    np.testing.assert_array_equal(got, expect)
    refills = s.list_refills
    s.update_neighbors(False)
    assert not s.narrow_lists and s.list_refills == refills


def test_the_memory_estimate_counts_the_wide_form_where_it_is_expected():
    scheme = edacsph.schemes.get("edac-tv")
    narrow = _memory.bytes_per_particle(scheme, 2)
    wide = _memory.bytes_per_particle(scheme, 2, narrow=False)
    entries = _memory.neighbours(scheme, 2)
    # 2 bytes more an entry (and its slot margin), no 4-byte base
    assert wide - narrow == pytest.approx(2.0 * (entries * 33 / 32 + 2) - 4.0)
    # a skin keeps the wide form whatever the scene
    assert _memory.bytes_per_particle(scheme, 2, 0.3) == _memory.bytes_per_particle(
        scheme, 2, 0.3, narrow=False
    )
