"""Square-duct Poiseuille flow (the 3D channel): the start-up series solution itself, then EDAC
against it at three resolutions with an error bound each and an observed order (journal form,
eta = 0.01, quintic h = dx, 3 wall layers, one thread; max |u - u_e| / u_max). The bounds sit
25 % above this code's errors and the minimum orders about a fifth below the observed ones.

As in the plane channel, the steady error is held back by the regulariser eta h^2 of the viscous
term (about 1 % at the nearest neighbours, whatever the resolution). The finer transient runs
and the steady state are tests/unit/test_duct.py::test_slow_* (pytest -m slow).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import edacsph
from edacsph import cases
from edacsph.cases import duct

pytestmark = pytest.mark.usefixtures("one_thread")

FX, NU, L = 1.7e-5, 0.01, 1.0


def test_steady_series_solves_the_poisson_problem():
    """nu (u_yy + u_zz) = -f inside (finite differences), u = 0 on the four walls, symmetric
    in y <-> z, and the centreline speed C f L^2/nu with C = 0.0737 (Shah & London's
    u_max = 0.2947 f a^2/nu for the half-side a)."""
    h = 1e-3
    pts = [(0.3, 0.6), (0.5, 0.5), (0.1, 0.85)]
    for y, z in pts:
        ys = np.array([y + h, y - h, y, y, y])
        zs = np.array([z, z, z + h, z - h, z])
        u = duct.steady(ys, zs, FX, NU, L)
        lap = (u[0] + u[1] + u[2] + u[3] - 4 * u[4]) / h**2
        assert NU * lap == pytest.approx(-FX, rel=2e-3)
    s = np.linspace(0, L, 11)
    for y, z in ((s, 0 * s), (s, 0 * s + L), (0 * s, s), (0 * s + L, s)):
        assert np.abs(duct.steady(y, z, FX, NU, L)).max() < 1e-9 * FX / NU
    assert duct.steady(np.array([0.2]), np.array([0.7]))[0] == pytest.approx(
        duct.steady(np.array([0.7]), np.array([0.2]))[0], rel=1e-10
    )
    assert duct.centre_coefficient() == pytest.approx(0.2947 / 4, rel=1e-3)


def test_start_up_series_limits():
    """u = 0 at t = 0; u = f t at early times away from the walls; the steady profile once
    the slowest mode (decay rate 2 nu (pi/L)^2) has gone: the difference then is that mode."""
    y = np.array([0.5, 0.3, 0.5])
    z = np.array([0.5, 0.5, 0.2])
    assert np.all(duct.exact(y, z, 0.0, FX, NU, L) == 0)
    assert duct.exact(y, z, 0.05, FX, NU, L) == pytest.approx(FX * 0.05, rel=1e-6)
    lam = 2 * NU * (math.pi / L) ** 2
    t = 10 / lam
    diff = duct.steady(y, z, FX, NU, L) - duct.exact(y, z, t, FX, NU, L)
    mode = (
        16
        * FX
        / (math.pi**2 * lam)
        * math.exp(-10)
        * np.cos(math.pi * (y - 0.5))
        * np.cos(math.pi * (z - 0.5))
    )
    np.testing.assert_allclose(diff, mode, rtol=1e-3)
    assert duct.exact(y, z, np.inf, FX, NU, L) == pytest.approx(duct.steady(y, z, FX, NU, L))


def test_the_case_declares_its_parameters_and_steady_end_time():
    c = cases.get("duct")
    scene = c.make(nx=8)
    P = scene.params
    for key in ("fx", "nu", "L", "U", "dx"):
        assert key in P
    assert P["U"] == pytest.approx(P["Re"] * P["nu"] / P["L"])
    assert P["g"] == [P["fx"], 0.0, 0.0]
    assert c.tf == pytest.approx(5 * P["L"] ** 2 / (math.pi**2 * P["nu"]), rel=0.01)
    assert scene.dim == 3 and scene.periodic == [True, False, False]
    assert len(scene.fluid) == 8 * 8 * 8  # nx^2 across, a strip of 2 * 3 layers + 2
    with pytest.raises(ValueError, match="3D only"):
        c.make(nx=8, dim=2)


def run_duct_errors(nx, times):
    c = cases.get("duct")
    scene = c.make(nx=nx)
    sim = edacsph.Simulation(scene, "edac", tf=0.0)
    out = {}
    for t in times:
        sim.tf = t
        sim.run()
        out[t] = c.errors(scene, sim.t)
    return out


def order(e0, e1, ratio):
    return math.log(e0 / e1) / math.log(ratio)


def check(errs, resolutions, bounds, min_order):
    for nx, e, b in zip(resolutions, errs, bounds):
        assert e < b, f"nx={nx}: error {e:.3e} above {b:.3e}"
    assert all(a > b for a, b in zip(errs, errs[1:])), f"errors do not fall: {errs}"
    got = order(errs[0], errs[-1], resolutions[-1] / resolutions[0])
    assert got > min_order, f"observed order {got:.2f} below {min_order}"


def test_transient_error_bound_and_order():
    """Bounds: this code's errors with a 25 % margin; the order about a fifth below."""
    res = (8, 12, 16)
    runs = [run_duct_errors(nx, (2.0,))[2.0] for nx in res]
    check([r["linf"] for r in runs], res, (0.0286, 0.0164, 0.0104), 1.2)
    for r in runs:  # the exact cross-stream velocities are 0; round-off and wall noise only
        assert r["vmax"] < 1e-6 and r["wmax"] < 1e-6


@pytest.mark.slow
def test_slow_transient_and_steady_error_bound_and_order():
    runs = {nx: run_duct_errors(nx, (2.0, 51.0) if nx < 40 else (2.0,)) for nx in (10, 20, 40)}
    check(
        [runs[nx][2.0]["linf"] for nx in (10, 20, 40)], (10, 20, 40), (0.0215, 0.0071, 0.002), 1.4
    )
    check([runs[nx][51.0]["linf"] for nx in (10, 20)], (10, 20), (0.035, 0.0134), 1.1)


def test_3d_restart_is_exact(tmp_path):
    """A 3D run restarted from a mid-run checkpoint reaches the uninterrupted run's bits."""
    c = cases.get("duct")
    a = c.make(nx=6)
    edacsph.Simulation(
        a, "edac", tf=100.0, max_steps=10, pfreq=5, checkpoint_every=1, output_dir=tmp_path
    ).run()
    b = edacsph.Simulation.restart(
        tmp_path / "checkpoints" / "duct_000005.h5", tf=100.0, max_steps=10
    )
    b.run()
    fa, fb = a.fluid, b.scene.fluid
    ia, ib = np.lexsort((fa.x, fa.y, fa.z)), np.lexsort((fb.x, fb.y, fb.z))
    for prop in ("x", "y", "z", "u", "v", "w", "p"):
        np.testing.assert_array_equal(fa[prop][ia], fb[prop][ib], err_msg=prop)
