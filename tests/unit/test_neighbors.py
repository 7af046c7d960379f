"""Neighbour search against brute force, over many seeds and awkward configurations."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import brute_force_pairs

import edacsph
from edacsph import find_neighbors, find_pairs


def as_set(i, j):
    assert i.dtype == np.int64 and j.dtype == np.int64
    assert np.all(i < j)
    s = set(zip(i.tolist(), j.tolist()))
    assert len(s) == len(i), "a pair was returned twice"
    return s


def check(points, radius, lo=None, hi=None, periodic=None):
    i, j = find_pairs(points, radius, lo, hi, periodic)
    assert as_set(i, j) == brute_force_pairs(points, radius, lo, hi, periodic)
    return len(i)


PERIODIC_CASES_2D = [None, [True, False], [False, True], [True, True]]


@pytest.mark.parametrize("periodic", PERIODIC_CASES_2D)
@pytest.mark.parametrize("seed", range(12))
def test_uniform_2d(seed, periodic):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(50, 700))
    lo, hi = np.array([-0.3, 0.2]), np.array([1.1, 0.9])
    pts = lo + rng.random((n, 2)) * (hi - lo)
    radius = float(rng.uniform(0.02, 0.3))
    check(pts, radius, lo, hi, periodic)


@pytest.mark.parametrize("periodic", [None, [True, True, True], [True, False, True]])
@pytest.mark.parametrize("seed", range(8))
def test_uniform_3d(seed, periodic):
    rng = np.random.default_rng(100 + seed)
    n = int(rng.integers(50, 600))
    lo, hi = np.zeros(3), np.array([1.0, 0.7, 1.3])
    pts = rng.random((n, 3)) * (hi - lo)
    check(pts, float(rng.uniform(0.05, 0.3)), lo, hi, periodic)


@pytest.mark.parametrize("periodic", PERIODIC_CASES_2D)
def test_lattice_points_at_the_cutoff(periodic):
    """On a lattice of spacing dx with radius = dx exactly, the nearest neighbours sit at the cutoff;
    the result must agree with brute force evaluated by the same arithmetic."""
    dx = 0.1
    x = (np.arange(10) + 0.5) * dx
    pts = np.stack(np.meshgrid(x, x, indexing="ij"), -1).reshape(-1, 2)
    for radius in (dx, 2 * dx, np.sqrt(2) * dx, 3 * dx):
        check(pts, radius, [0, 0], [1, 1], periodic)


def test_lattice_exact_integers():
    """Integer lattice: distances are exact, so the count is known: pairs at distance < 1.5 are the
    4-neighbour and diagonal links."""
    x = np.arange(20.0)
    pts = np.stack(np.meshgrid(x, x, indexing="ij"), -1).reshape(-1, 2)
    i, _ = find_pairs(pts, 1.0)
    assert len(i) == 0  # distance 1 is not closer than 1
    i, _ = find_pairs(pts, 1.5, [0, 0], [20, 20], [True, True])
    assert len(i) == 400 * 4  # each point: 8 links, each shared by two points
    i, _ = find_pairs(pts, 1.0 + 1e-9)
    assert len(i) == 2 * 20 * 19


@pytest.mark.parametrize("seed", range(6))
def test_clustered(seed):
    rng = np.random.default_rng(200 + seed)
    centres = rng.random((4, 2)) * 10
    pts = np.concatenate([c + 0.01 * rng.standard_normal((150, 2)) for c in centres])
    pts = np.clip(pts, 0, 10)
    check(pts, 0.02, [0, 0], [10, 10])
    check(pts, 0.02, [0, 0], [10, 10], [True, True])


def test_all_in_one_cell():
    rng = np.random.default_rng(7)
    pts = 0.5 + 0.01 * rng.random((300, 2))
    assert check(pts, 1.0, [0, 0], [1, 1]) == 300 * 299 // 2


@pytest.mark.parametrize("n", [0, 1])
def test_tiny(n):
    pts = np.full((n, 2), 0.5)
    i, j = find_pairs(pts, 0.1)
    assert len(i) == len(j) == 0 and i.dtype == np.int64
    i, j = find_pairs(pts, 0.1, [0, 0], [1, 1], [True, True])
    assert len(i) == 0
    nl = find_neighbors(pts, 0.1)
    assert nl.num_points == n and len(nl.indices) == n


def test_duplicate_points():
    pts = np.zeros((5, 3))
    assert check(pts, 0.1) == 10


def test_points_on_box_faces():
    rng = np.random.default_rng(11)
    pts = rng.random((400, 2))
    pts[:50, 0] = 0.0
    pts[50:100, 0] = 1.0
    pts[100:150, 1] = 1.0
    pts[150:160] = [[0.0, 0.0], [1.0, 1.0], [0.0, 1.0], [1.0, 0.0]] * 2 + [[1.0, 1.0], [0.0, 0.0]]
    check(pts, 0.08, [0, 0], [1, 1])
    # Periodic: x = 1 is the same as x = 0, so those points are neighbours at distance ~0.
    pts_p = pts.copy()
    pts_p[pts_p == 1.0] = 0.0
    check(pts_p, 0.08, [0, 0], [1, 1], [True, True])
    i, j = find_pairs(pts, 0.08, [0, 0], [1, 1], [True, True])
    assert as_set(i, j) == brute_force_pairs(pts_p, 0.08, [0, 0], [1, 1], [True, True])


@pytest.mark.parametrize("width", [2.0, 2.5, 3.0, 4.5])
@pytest.mark.parametrize("seed", range(4))
def test_narrow_periodic_strip(width, seed):
    """A periodic axis only a few radii wide: fewer than three cells, the stencil must not repeat."""
    rng = np.random.default_rng(300 + seed)
    radius = 0.1
    hi = np.array([width * radius, 2.0])
    pts = rng.random((500, 2)) * hi
    check(pts, radius, [0, 0], hi, [True, False])
    check(pts, radius, [0, 0], hi, [True, True])


def test_points_outside_periodic_box_are_wrapped():
    rng = np.random.default_rng(5)
    pts = rng.random((300, 2))
    shifted = pts + rng.integers(-3, 4, size=pts.shape)
    i, j = find_pairs(shifted, 0.1, [0, 0], [1, 1], [True, True])
    assert as_set(i, j) == brute_force_pairs(pts, 0.1, [0, 0], [1, 1], [True, True])


def test_sparse_points_in_huge_box():
    """Few points in a box of 1e12 cells: the grid must not allocate per cell of the box."""
    rng = np.random.default_rng(9)
    pts = rng.random((200, 2)) * 1e6
    pts[:100] = pts[0] + rng.random((100, 2)) * 1e-3
    check(pts, 1e-3, [0, 0], [1e6, 1e6], [True, True])


@pytest.mark.parametrize("periodic", [None, [True, False]])
def test_neighbor_list_matches_pairs(periodic):
    rng = np.random.default_rng(21)
    pts = rng.random((800, 2))
    lo, hi = [0, 0], [1, 1]
    nl = find_neighbors(pts, 0.07, lo, hi, periodic)
    assert nl.offsets.dtype == np.int64 and nl.offsets[0] == 0 and nl.offsets[-1] == len(nl.indices)
    rows = nl.query_point_indices
    full = set(zip(rows.tolist(), nl.indices.tolist()))
    assert len(full) == len(nl.indices)
    ref = brute_force_pairs(pts, 0.07, lo, hi, periodic)
    expected = ref | {(j, i) for i, j in ref} | {(i, i) for i in range(len(pts))}
    assert full == expected
    no_self = find_neighbors(pts, 0.07, lo, hi, periodic, include_self=False)
    assert len(no_self.indices) == len(nl.indices) - len(pts)
    assert set(nl[5].tolist()) == {j for i, j in full if i == 5}
    with pytest.raises(ValueError):
        nl.offsets[0] = 1  # read-only view of C++ memory


def test_deterministic_across_threads():
    rng = np.random.default_rng(1)
    pts = rng.random((20000, 2))
    results = []
    for t in (1, 2, 1):
        edacsph.set_threads(t)
        i, j = find_pairs(pts, 0.02, [0, 0], [1, 1], [True, True])
        nl = find_neighbors(pts, 0.02, [0, 0], [1, 1], [True, True])
        results.append((i.copy(), j.copy(), nl.indices.copy()))
    edacsph.set_threads(2)
    for r in results[1:]:
        for a, b in zip(results[0], r):
            np.testing.assert_array_equal(a, b)


def test_accepts_integer_points_and_lists():
    i, j = find_pairs([[0, 0], [0, 1], [5, 5]], 1.5)
    assert as_set(i, j) == {(0, 1)}


# --------------------------------------------------------------------------- bad input
BAD = [
    (dict(points=np.zeros((3, 4))), "shape"),
    (dict(points=np.zeros(5)), "shape"),
    (dict(points=np.zeros((3, 2), dtype=complex)), "dtype"),
    (dict(points=np.array([["a", "b"]])), "dtype"),
    (dict(points=np.array([[0.0, np.nan]])), r"row 0, axis y .*not finite"),
    (dict(points=np.array([[0.0, 0.0], [np.inf, 0.0]])), r"row 1, axis x"),
    (dict(radius=0.0), "radius must be a positive"),
    (dict(radius=-1.0), "radius must be a positive"),
    (dict(radius=float("nan")), "radius must be a positive"),
    (dict(radius="big"), "radius must be a number"),
    (
        dict(lo=[0, 0], hi=[1, 1], points=np.array([[0.5, 1.5]])),
        r"point 0 lies outside the box along axis y",
    ),
    (dict(lo=[0, 0], hi=[1, 1], points=np.array([[-0.1, 0.5]])), r"outside the box along axis x"),
    (dict(lo=[0, 1], hi=[1, 1]), r"lo must be less than hi along axis y"),
    (dict(lo=[0, 0, 0], hi=[1, 1]), "lo must have 2 entries"),
    (dict(lo=[0, 0]), "both lo and hi"),
    (dict(periodic=[True, True]), "periodic axes need the box"),
    (dict(lo=[0, 0], hi=[1, 1], periodic=[True]), "expected 2 entries"),
    (dict(lo=[0, 0], hi=[1, 1], periodic=[1, 0]), r"periodic\[0\] \(axis x\): expected a bool"),
    (
        dict(lo=[0, 0], hi=[1, 0.5], periodic=[False, True], radius=0.3),
        "too large for the periodic axis y",
    ),
    (
        dict(lo=[0, 0], hi=[0.5, 1], periodic=[True, False], radius=0.3),
        "too large for the periodic axis x",
    ),
    (dict(lo=[0, np.nan], hi=[1, 1]), "not finite"),
]


@pytest.mark.parametrize("kw,msg", BAD)
@pytest.mark.parametrize("fn", [find_pairs, find_neighbors])
def test_bad_input(fn, kw, msg):
    args = dict(points=np.array([[0.2, 0.2], [0.4, 0.4]]), radius=0.1)
    args.update(kw)
    with pytest.raises(ValueError, match=msg):
        fn(**args)


def test_system_update_wraps_the_fluid_in_the_binning_pass():
    """update_neighbors wraps fluid positions on periodic axes in the same pass that bins them: the
    columns end up exactly as a separate wrap leaves them (lo + fmod, as Box::wrap), closed axes
    are untouched, and the list is that of the pre-wrapped positions."""
    from edacsph import cases

    sim = edacsph.Simulation(cases.get("poiseuille").make(nx=10), "edac", tf=1.0)
    s, f, sc = sim.system, sim.scene.fluid, sim.scene
    assert sc.periodic[0] and not sc.periodic[1]
    L = sc.hi[0] - sc.lo[0]
    x0, y0 = f["x"].copy(), f["y"].copy()
    shifted = x0 + np.random.default_rng(3).integers(-3, 4, size=len(f)) * L
    lo = sc.lo[0]
    expect = lo + np.fmod(shifted - lo, L)
    expect = np.where(expect < lo, expect + L, expect)
    expect = np.where((shifted >= lo) & (shifted < sc.hi[0]), shifted, expect)
    f["x"] = expect
    s.update_neighbors(False)
    np.testing.assert_array_equal(f["x"], expect)  # already in the box: unchanged
    pre_wrapped = s.neighbor_lists()["fluid-fluid"]
    f["x"] = shifted
    s.update_neighbors(False)
    np.testing.assert_array_equal(f["x"], expect)
    np.testing.assert_array_equal(f["y"], y0)
    lists = s.neighbor_lists()["fluid-fluid"]
    np.testing.assert_array_equal(lists[0], pre_wrapped[0])
    np.testing.assert_array_equal(lists[1], pre_wrapped[1])
    assert np.any(shifted != expect)
