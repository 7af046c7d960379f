"""The system's lists built for memory: the fluid-fluid list written in place (slots from the last
build's rows), the wall-wall list not kept (the walls' own kernel sums found once from it)."""

from __future__ import annotations

import numpy as np
import pytest

import edacsph
from edacsph import cases
from edacsph.neighbors import find_neighbors
from edacsph.open_boundary import open_channel

pytestmark = pytest.mark.usefixtures("one_thread")


def _dam_3d(steps: int, **opts) -> edacsph.Simulation:
    c = cases.get("dam_break_3d")
    o = dict(c.scheme_options("wcsph"), **opts)
    sim = edacsph.Simulation(c.make(nx=6), "wcsph", tf=1e3, max_steps=steps, **o)
    sim.run()
    return sim


def _same_as_a_fresh_build(sim: edacsph.Simulation) -> None:
    sc, s = sim.scene, sim.system
    off, idx = s.neighbor_lists()["fluid-fluid"]
    fresh = find_neighbors(sc.fluid.positions(), s.radius, sc.lo, sc.hi, sc.periodic)
    np.testing.assert_array_equal(off, fresh.offsets)
    np.testing.assert_array_equal(idx, fresh.indices)


def test_in_place_list_is_the_staged_build_bitwise():
    """After steps (slots from the last build), re-sorts (slots moved with the particles) and a
    refill, the list is the one the user-facing builder makes from the same positions."""
    sim = _dam_3d(30)  # re-sorted at steps 0 and 25
    _same_as_a_fresh_build(sim)
    s = sim.system
    # a first build counts its rows first (so does a list of rows re-sorted); later builds fit
    # their slots (rows change by a few entries a step)
    before = s.list_refills
    assert before >= 1
    sim.max_steps += 5
    sim.run()  # steps 31-35: no re-sort
    assert s.list_refills == before
    _same_as_a_fresh_build(sim)
    # rows far longer than their slots: the fluid squeezed to a tenth of its spacing
    f = sim.scene.fluid
    for a in "xyz":
        f[a] = f[a].min() + 0.1 * (f[a] - f[a].min())
    s.update_neighbors(False)
    assert s.list_refills > before
    _same_as_a_fresh_build(sim)


def test_in_place_list_after_open_boundary_rows_replaced():
    """Rows created and removed by an open boundary take their old rows' slots: the list is still
    the staged build's."""
    sim = edacsph.Simulation(
        open_channel(nx=8, length=1.0, U=1.0, nu=0.05), "edac-tv", tf=1e9, max_steps=30
    )
    sim.run()
    assert sim.mass_balance()["n_in"] > 0
    sim.system.update_neighbors(False)
    _same_as_a_fresh_build(sim)


def test_walls_own_sums_without_the_wall_wall_list():
    """The wall number density (wall-fluid part plus the walls' own sums, found once and the
    wall-wall list freed) is the kernel sum over the wall-fluid and wall-wall lists, and follows
    walls that move (walls_changed)."""
    c = cases.get("dam_break")
    sim = edacsph.Simulation(c.make(nx=8), "edac", tf=1e3, max_steps=3)
    sim.run()
    s, sc = sim.system, sim.scene
    kern, h = sim.scheme.kernel, float(sim.numerics["h"])

    def expected() -> np.ndarray:
        lists = s.neighbor_lists()
        xw, xf = sc.wall.positions(), sc.fluid.positions()
        out = np.zeros(len(sc.wall))
        for name, src in (("wall-fluid", xf), ("wall-wall", xw)):
            off, idx = lists[name]
            rows = np.repeat(np.arange(len(off) - 1), np.diff(off))
            r = np.linalg.norm(xw[rows] - src[idx], axis=1)
            np.add.at(out, rows, kern.value(r, h))
        return out

    s.number_density(False, True)
    np.testing.assert_allclose(sc.wall["sigma"], expected(), rtol=1e-12)
    sc.wall["y"][:] += 0.25 * sc.dx  # every wall particle moves
    s.walls_changed()
    s.update_neighbors(False)
    s.number_density(False, True)
    np.testing.assert_allclose(sc.wall["sigma"], expected(), rtol=1e-12)
