"""The Python/C++ boundary: arrays the core would write into, or read with a fixed layout, are
never silently converted; the public wrappers make any needed copy explicitly."""

from __future__ import annotations

import numpy as np
import pytest

from edacsph import ParticleArray, _core, find_pairs


def test_core_rejects_wrong_dtype_and_strides():
    pts = np.random.default_rng(0).random((10, 2))
    args = (0.3, [0.0, 0.0], [1.0, 1.0], [False, False])
    with pytest.raises(TypeError):
        _core.find_pairs_2d(pts.astype(np.float32), *args)
    with pytest.raises(TypeError):
        _core.find_pairs_2d(np.asfortranarray(np.random.default_rng(4).random((10, 2))), *args)
    big = np.random.default_rng(1).random((20, 2))
    with pytest.raises(TypeError):
        _core.find_pairs_2d(big[::2], *args)  # strided view
    with pytest.raises(TypeError):
        _core.ParticleArray2D("f", 3).permute(np.array([2, 1, 0], dtype=np.int32))


def test_wrappers_copy_explicitly_and_agree():
    rng = np.random.default_rng(2)
    base = rng.random((400, 2))
    ref = set(zip(*[a.tolist() for a in find_pairs(np.ascontiguousarray(base[::2]), 0.1)]))
    for variant in (
        base[::2],
        np.asfortranarray(base[::2]),
        base[::2].astype(np.float32).astype(np.float64),
    ):
        got = set(zip(*[a.tolist() for a in find_pairs(variant, 0.1)]))
        assert got == ref
    pa = ParticleArray("f", n=4)
    pa.u = np.arange(4, dtype=np.float32)  # converted on the Python side, written into C++
    assert pa.core.sum("u") == 6.0
    pa.permute(np.array([3, 2, 1, 0], dtype=np.int32))  # wrapper converts the index dtype
    np.testing.assert_array_equal(pa.u, [3, 2, 1, 0])


def test_core_keeps_no_pointer_into_inputs():
    """Results stay valid after the input array is gone (the core copies what it keeps)."""
    pts = np.random.default_rng(3).random((500, 2))
    i, j = find_pairs(pts, 0.05)
    snapshot = (i.copy(), j.copy())
    pts[:] = np.nan
    del pts
    np.testing.assert_array_equal(i, snapshot[0])
    np.testing.assert_array_equal(j, snapshot[1])
