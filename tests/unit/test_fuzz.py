"""Property-based fuzzing of the public API: no crash, no hang, no silent NaN. Every call either
raises a clear ValueError (or the run's BlowUpError) or returns a finite, correct answer."""

from __future__ import annotations

import numpy as np
from conftest import brute_force_pairs
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import edacsph
from edacsph import Kernel, ParticleArray, find_neighbors, find_pairs

FAST = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
floats = st.floats(allow_nan=True, allow_infinity=True, width=64)
finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)


@FAST
@given(
    pts=arrays(
        np.float64, st.tuples(st.integers(0, 40), st.sampled_from([1, 2, 3, 4])), elements=floats
    ),
    radius=floats,
    periodic=st.one_of(st.none(), st.booleans(), st.lists(st.booleans(), max_size=4)),
    box=st.one_of(st.none(), st.tuples(finite, finite)),
)
def test_find_pairs_never_crashes(pts, radius, periodic, box):
    dim = pts.shape[1]
    lo = hi = None
    if box is not None:
        lo, hi = [min(box)] * dim, [max(box)] * dim
    try:
        i, j = find_pairs(pts, radius, lo, hi, periodic)
    except ValueError as exc:
        assert str(exc)
        return
    assert i.dtype == np.int64 and np.all(i < j)
    if len(pts) <= 40 and dim in (2, 3):
        per = (
            periodic
            if isinstance(periodic, list)
            else ([bool(periodic)] * dim if periodic else None)
        )
        if per is None or not any(per):
            assert set(zip(i.tolist(), j.tolist())) == brute_force_pairs(pts, radius)


@FAST
@given(
    pts=arrays(
        np.float64,
        st.tuples(st.integers(1, 60), st.just(2)),
        elements=st.floats(0, 1, allow_nan=False, exclude_max=True),
    ),
    radius=st.floats(0.01, 0.5),
    px=st.booleans(),
    py=st.booleans(),
)
def test_find_pairs_matches_brute_force(pts, radius, px, py):
    i, j = find_pairs(pts, radius, [0, 0], [1, 1], [px, py])
    assert set(zip(i.tolist(), j.tolist())) == brute_force_pairs(
        pts, radius, [0, 0], [1, 1], [px, py]
    )
    nl = find_neighbors(pts, radius, [0, 0], [1, 1], [px, py])
    assert int(nl.offsets[-1]) == 2 * len(i) + len(pts)


@FAST
@given(
    name=st.sampled_from(edacsph.kernel_names()),
    dim=st.sampled_from([2, 3]),
    r=arrays(np.float64, st.integers(0, 20), elements=floats),
    h=floats,
)
def test_kernel_values_finite_or_error(name, dim, r, h):
    k = Kernel(name, dim)
    try:
        w = k.value(r, h)
        g = k.dwdr(r, h)
    except ValueError:
        return
    assert np.isfinite(w).all() and np.isfinite(g).all() and (w >= 0).all()


@FAST
@given(
    n=st.integers(0, 30),
    values=arrays(np.float64, st.integers(0, 35), elements=floats),
    name=st.text(min_size=0, max_size=6),
)
def test_particle_array_set_never_corrupts(n, values, name):
    pa = ParticleArray("f", n=n)
    try:
        pa.add_property(name, values)
    except (ValueError, KeyError):
        assert all(np.isfinite(pa[p]).all() for p in pa.properties)
        return
    assert np.isfinite(pa[name]).all() and len(pa[name]) == n


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    nx=st.integers(4, 12),
    re=st.floats(1e-3, 1e5),
    dtf=st.floats(0.01, 20.0),
    scheme=st.sampled_from(["edac", "edac-tv", "wcsph"]),
    steps=st.integers(1, 15),
)
# found by this test: the evolved fields still finite after the last step, a carried rate (au)
# already infinite; the check now covers the carried rates too
@example(nx=7, re=3.0, dtf=19.0, scheme="wcsph", steps=8)
def test_runs_finish_finite_or_report_blow_up(nx, re, dtf, scheme, steps):
    """Random resolutions, Reynolds numbers and time steps up to 20x the stable one: either the
    run ends with finite fields or it raises BlowUpError naming what went wrong."""
    scene = edacsph.cases.get("taylor_green").make(nx=nx, re=re)
    try:
        sim = edacsph.Simulation(scene, scheme, tf=1e6, max_steps=steps)
    except ValueError:
        return  # e.g. a kernel too wide for the periodic box at tiny nx
    sim.dt *= dtf
    try:
        sim.run()
    except edacsph.BlowUpError as exc:
        assert "blow-up at step" in str(exc)
        return
    for p in scene.fluid.properties:
        assert np.isfinite(scene.fluid[p]).all(), p
