"""The lid-driven cavity case, its Ghia reference data and the analysis package.

The run test uses nx = 20 with edac-tv (as the reference implementation's EDAC cavity), stopped at
t = 4 and averaged over the five snapshots t = 3.0, 3.25, ..., 4.0, against Ghia et al. at
Re = 100 over the interior tabulated points (results do not depend on the thread count). The flow
is not fully steady by t = 4 at this resolution (the u error near the lid dominates); the bounds
(max 0.07, RMS 0.04) sit about 30 % above this run's errors. Finer, longer runs:
benchmarks/results/README.md, "Lid-driven cavity against Ghia et al.".
"""

from __future__ import annotations

import csv

import numpy as np
import pytest

import edacsph
from edacsph import Simulation, cases
from edacsph.analysis import (
    average_profiles,
    centreline_profiles,
    ghia_errors,
    interpolate,
    interpolate_arrays,
    mean_profiles,
    plot_centrelines,
)
from edacsph.analysis.cavity import sample_coordinates
from edacsph.data import GHIA_RE, SUSPECT, ghia1982, reference_file

pytestmark = pytest.mark.usefixtures("one_thread")


# -- the case -----------------------------------------------------------------------------------
def test_registered_and_geometry():
    cav = cases.get("cavity")
    assert "cavity" in cases.names()
    sc = cav.make(nx=10, re=100.0, layers=3)
    dx = 0.1
    assert len(sc.fluid) == 100
    assert len(sc.wall) == 16 * 16 - 100  # lattice continued 3 rows beyond every side, corners too
    P = sc.params
    assert P["U"] == 1.0 and P["L"] == 1.0 and P["Re"] == 100.0 and P["dx"] == dx
    assert P["nu"] == pytest.approx(0.01)
    assert sc.periodic == [False, False]
    f, w = sc.fluid, sc.wall
    assert f.x.min() == pytest.approx(dx / 2) and f.y.max() == pytest.approx(1 - dx / 2)
    assert w.x.min() == pytest.approx(-2.5 * dx) and w.y.max() == pytest.approx(1 + 2.5 * dx)
    lid = w.y > 1.0
    assert lid.sum() == 16 * 3  # the lid rows span the corners
    np.testing.assert_array_equal(w.u[lid], 1.0)
    np.testing.assert_array_equal(w.u[~lid], 0.0)
    np.testing.assert_array_equal(w.v, 0.0)
    np.testing.assert_array_equal(f.u, 0.0)
    # no wall particle inside the fluid square
    assert not ((w.x > 0) & (w.x < 1) & (w.y > 0) & (w.y < 1)).any()
    with pytest.raises(ValueError, match="nx"):
        cav.make(nx=2)
    with pytest.raises(ValueError, match="re"):
        cav.make(nx=10, re=-1.0)


# -- reference data -----------------------------------------------------------------------------
def test_ghia_tables_shipped_and_read():
    for re in GHIA_RE:
        t = ghia1982(re)
        assert len(t.y) == len(t.u) == len(t.x) == len(t.v) == 17
        assert np.all(np.diff(t.y) > 0) and np.all(np.diff(t.x) > 0)
        assert (t.y[0], t.u[0], t.y[-1], t.u[-1]) == (0.0, 0.0, 1.0, 1.0)
        assert (t.v[0], t.v[-1]) == (0.0, 0.0)
    t = ghia1982(100)
    assert t.u[8] == pytest.approx(-0.20581) and t.y[8] == 0.5
    assert t.v[8] == pytest.approx(0.05454)
    assert not t.suspect_u.any() and not t.suspect_v.any()
    assert ghia1982(3200).suspect_u.sum() == 1
    assert ghia1982(7500).u[10] == pytest.approx(0.20591)  # the full digit (pitfall 14 lineage)
    with pytest.raises(ValueError, match="tabulate"):
        ghia1982(200)
    assert cases.get("cavity").reference(400).re == 400


def test_suspect_entries_are_the_flagged_ones():
    with reference_file("ghia1982_flags.csv").open("r", encoding="utf-8") as fh:
        flagged = {
            (int(r["re"]), r["line"][0], round(float(r["coord"]), 4)) for r in csv.DictReader(fh)
        }
    assert SUSPECT <= flagged


def test_data_installed_with_the_package():
    """The CSV files are package data: found beside the imported (installed) module."""
    import importlib.resources as res

    root = res.files("edacsph.data").joinpath("ghia1982")
    names = {p.name for p in root.iterdir()}
    for re in GHIA_RE:
        assert f"ghia_u_Re{re}.csv" in names and f"ghia_v_Re{re}.csv" in names


# -- interpolation ------------------------------------------------------------------------------
def _lattice_field(dx=0.05):
    pts = edacsph.lattice([0, 0], [1, 1], dx)
    return pts, np.full(len(pts), dx * dx)


def test_interpolation_constant_is_exact_everywhere():
    pts, vol = _lattice_field()
    q = np.random.default_rng(1).uniform(-0.06, 1.06, (300, 2))  # also where the support is cut
    r = interpolate(q, pts, np.full(len(pts), 4.2), h=0.05, volumes=vol)
    np.testing.assert_allclose(r, 4.2, rtol=0, atol=1e-13)


def test_interpolation_linear_near_exact_inside():
    """Shepard interpolation of a linear field on a lattice: exact but for the kernel's lattice
    first-moment error (|grad f| = 3.4, dx = 0.05, h = dx; the bound is about five times it)."""
    pts, vol = _lattice_field()
    q = 0.25 + 0.5 * np.random.default_rng(2).random((200, 2))
    f = lambda p: 2.0 + 3.0 * p[:, 0] - 1.5 * p[:, 1]  # noqa: E731
    r = interpolate(q, pts, np.column_stack([f(pts), -f(pts)]), h=0.05, volumes=vol)
    assert r.shape == (200, 2)
    assert np.abs(r[:, 0] - f(q)).max() < 1e-4
    np.testing.assert_allclose(r[:, 1], -r[:, 0], rtol=0, atol=1e-14)


def test_interpolation_periodic_and_empty():
    pts, vol = _lattice_field()
    f = np.cos(2 * np.pi * pts[:, 0])
    box = dict(lo=[0, 0], hi=[1, 1], periodic=[True, False])
    # the lattice is invariant under x -> x + 1/2, which flips the sign of f: a point next to the
    # periodic edge must see exactly what the shifted interior point sees
    q = np.array([[0.005, 0.5], [0.995, 0.3]])
    edge = interpolate(q, pts, f, h=0.05, volumes=vol, **box)
    mid = interpolate(q + np.array([[0.5, 0.0], [-0.5, 0.0]]), pts, f, h=0.05, volumes=vol, **box)
    np.testing.assert_allclose(edge, -mid, rtol=0, atol=1e-12)
    np.testing.assert_allclose(edge, np.cos(2 * np.pi * q[:, 0]), atol=0.03)  # kernel smoothing
    cut = interpolate(q, pts, f, h=0.05, volumes=vol)  # not periodic: one-sided support
    assert np.abs(cut - edge).max() > 1e-3
    far = interpolate(np.array([[5.0, 5.0]]), pts, f, h=0.05)
    assert np.isnan(far).all()
    with pytest.raises(ValueError, match="values"):
        interpolate(q, pts, f[:-1], h=0.05)


def test_interpolate_arrays_uses_volumes_and_both_sorts_of_arrays():
    sc = cases.get("cavity").make(nx=10)
    sc.fluid.u = 0.3
    sc.wall.u = 0.3
    pts = np.array([[0.5, 0.5], [0.02, 0.98]])
    a = interpolate_arrays(sc.arrays(), pts, ("u",), h=0.1)
    plain = {k: {p: np.array(pa[p]) for p in pa.properties} for k, pa in sc.arrays().items()}
    b = interpolate_arrays(plain, pts, ("u",), h=0.1)
    np.testing.assert_allclose(a["u"], 0.3, atol=1e-14)
    np.testing.assert_array_equal(a["u"], b["u"])
    with pytest.raises(ValueError, match="no property"):
        interpolate_arrays(sc.arrays(), pts, ("nope",), h=0.1)


# -- centreline measures and plot ----------------------------------------------------------------
def _ghia_profile(re=100):
    t = ghia1982(re)
    return dict(y=t.y, u=t.u, x=t.x, v=t.v, L=1.0, U=1.0, Re=re)


def test_ghia_errors_of_the_reference_itself_is_zero():
    e = ghia_errors(_ghia_profile(), 100)
    assert e["max"] == 0.0 and e["rms"] == 0.0
    assert e["n_u"] == e["n_v"] == 15  # interior points only
    e = ghia_errors(_ghia_profile(3200), 3200)
    assert e["n_u"] == 14  # the suspect entry is left out
    p = _ghia_profile()
    p["u"] = p["u"] + 0.01
    e = ghia_errors(p, 100)
    assert e["u_max"] == pytest.approx(0.01) and e["v_max"] == 0.0


def test_sample_coordinates_hold_ghia_points():
    s = sample_coordinates(101)
    t = ghia1982(100)
    assert np.isin(np.round(t.y, 12), s).all() and np.isin(np.round(t.x, 12), s).all()


def test_plot_writes_png(tmp_path):
    out = plot_centrelines(_ghia_profile(), tmp_path / "c.png", 100)
    data = (tmp_path / "c.png").read_bytes()
    assert out.endswith("c.png") and data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000
    plot_centrelines(_ghia_profile(), tmp_path / "d.png", re=150)  # no table: curves only
    assert (tmp_path / "d.png").exists()


def test_mean_profiles_averages_and_measures_the_spread():
    y = np.linspace(0.0, 1.0, 5)
    a = dict(y=y, x=y, u=np.zeros(5), v=np.full(5, 0.2), L=1.0, U=2.0)
    b = dict(a, u=np.full(5, 0.4), v=np.full(5, 0.2))
    m = mean_profiles([a, b])
    np.testing.assert_array_equal(m["u"], np.full(5, 0.2))
    np.testing.assert_array_equal(m["v"], np.full(5, 0.2))
    assert m["spread"] == pytest.approx(0.2)  # 0.4 change in u over U = 2
    assert m["U"] == 2.0 and m["y"] is b["y"]
    with pytest.raises(ValueError, match="no profiles"):
        mean_profiles([])


# -- runs ----------------------------------------------------------------------------------------
def test_cavity_re100_against_ghia(tmp_path):
    cav = cases.get("cavity")
    scene = cav.make(nx=20)
    sim = Simulation(scene, "edac-tv", tf=4.0, output_dir=tmp_path, pfreq=220)
    assert sim.dt * 220 == pytest.approx(0.25)
    sim.run()
    avg = average_profiles(tmp_path, last=5)
    np.testing.assert_allclose(avg["t"], [3.0, 3.25, 3.5, 3.75, 4.0])
    assert avg["Re"] == 100.0
    e = ghia_errors(avg, 100)
    assert e["max"] < 0.07
    assert e["rms"] < 0.04
    # the instantaneous error of the case contract is of the same size
    inst = cav.errors(scene, sim.t)
    assert inst["max"] < 0.1
    plot_centrelines(avg, tmp_path / "centrelines.png")
    assert (tmp_path / "centrelines.png").stat().st_size > 0


def test_tvf_runs_the_cavity():
    scene = cases.get("cavity").make(nx=10)
    sim = Simulation(scene, "tvf", tf=1.0, max_steps=50)
    sim.run()
    assert np.isfinite(scene.fluid.u).all() and scene.fluid.u.max() > 0
    prof = centreline_profiles(scene.arrays(), h=scene.dx)
    assert np.isfinite(prof["u"]).all() and np.isfinite(prof["v"]).all()
