"""Particle arrays: C++-owned columns shared with NumPy without copies."""

from __future__ import annotations

import gc

import numpy as np
import pytest

from edacsph import ParticleArray


def test_builtin_properties_per_dimension():
    assert ParticleArray("f", dim=2, n=3).properties == ["x", "y", "u", "v"]
    assert ParticleArray("f", dim=3, n=3).properties == ["x", "y", "z", "u", "v", "w"]


def test_python_write_seen_by_cpp():
    pa = ParticleArray("fluid", n=5)
    pa.add_property("p")
    view = pa.p
    view[:] = np.arange(5.0)
    assert pa.core.sum("p") == 10.0  # computed in C++ from its own storage
    pa.p[2] = 100.0
    assert pa.core.sum("p") == 108.0


def test_cpp_write_seen_by_python_view():
    pa = ParticleArray("fluid", x=np.arange(4.0), y=np.zeros(4))
    view = pa.x
    pa.core.scale("x", 2.0)  # writes in C++
    np.testing.assert_array_equal(view, [0.0, 2.0, 4.0, 6.0])


def test_views_are_the_storage_not_copies():
    pa = ParticleArray("fluid", n=1000, m=1.0)
    a, b = pa.m, pa["m"]
    assert np.shares_memory(a, b)
    assert a.flags.c_contiguous and a.dtype == np.float64 and a.flags.writeable
    assert a.__array_interface__["data"][0] == b.__array_interface__["data"][0]


def test_attribute_assignment_writes_in_place():
    pa = ParticleArray("fluid", n=3, rho=1.0)
    view = pa.rho
    pa.rho = [1.0, 2.0, 3.0]
    np.testing.assert_array_equal(view, [1.0, 2.0, 3.0])
    pa.rho = 5.0
    np.testing.assert_array_equal(view, 5.0)


def test_add_property_by_name_and_keep_existing():
    pa = ParticleArray("wall", n=4)
    pa.add_property("p", 2.0)
    np.testing.assert_array_equal(pa.p, 2.0)
    pa.p[0] = 7.0
    pa.add_property("p")  # no-op: keeps data
    assert pa.p[0] == 7.0
    assert "p" in pa and "q" not in pa
    pa.remove_property("p")
    assert "p" not in pa
    with pytest.raises(ValueError, match="built-in"):
        pa.remove_property("x")


def test_view_outlives_array_and_resize():
    pa = ParticleArray("fluid", n=3, p=[1.0, 2.0, 3.0])
    view = pa.p
    pa.resize(6)
    np.testing.assert_array_equal(pa.p, [1, 2, 3, 0, 0, 0])
    np.testing.assert_array_equal(view, [1, 2, 3])  # the old buffer is still alive
    del pa
    gc.collect()
    np.testing.assert_array_equal(view, [1, 2, 3])


def test_permute_and_sort_by_cell():
    rng = np.random.default_rng(0)
    n = 500
    x, y = rng.random(n), rng.random(n)
    pa = ParticleArray("fluid", x=x, y=y, tag=np.arange(n, dtype=float))
    view = pa.x
    perm = pa.sort_by_cell(0.1, [0, 0], [1, 1], periodic=True)  # grid = the box: 10 x 10 cells
    np.testing.assert_array_equal(np.sort(perm), np.arange(n))
    np.testing.assert_array_equal(pa.tag, perm)
    np.testing.assert_array_equal(view, x[perm])  # old view sees the permuted data in place
    cell = np.floor(pa.x / 0.1).astype(int) * 10 + np.floor(pa.y / 0.1).astype(int)
    assert np.all(np.diff(cell) >= 0)
    with pytest.raises(ValueError, match="not a permutation"):
        pa.permute(np.zeros(n, dtype=np.int64))


def test_bad_input():
    with pytest.raises(ValueError, match="dim must be 2 or 3"):
        ParticleArray("f", dim=4)
    with pytest.raises(ValueError, match="non-empty string"):
        ParticleArray("")
    with pytest.raises(ValueError, match="property 'm' has 2 values, expected 3"):
        ParticleArray("f", x=[0, 1, 2], m=[1, 2])
    pa = ParticleArray("f", n=3)
    with pytest.raises(ValueError, match="expected 3 values"):
        pa.u = [1.0, 2.0]
    with pytest.raises(ValueError, match="finite"):
        pa.u = [1.0, np.nan, 0.0]
    with pytest.raises(KeyError, match="no property 'q'"):
        pa["q"]
    with pytest.raises(AttributeError):
        _ = pa.q
    with pytest.raises(ValueError, match="identifier"):
        pa.add_property("1bad")
    with pytest.raises(ValueError, match="non-negative integer"):
        pa.resize(-1)
