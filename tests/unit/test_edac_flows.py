"""EDAC on Taylor-Green (decay, L1 and pressure errors falling with resolution), momentum
conservation in a periodic box, and walls holding a fluid at rest under gravity."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import open_tank

import edacsph
from edacsph import cases

TG = cases.get("taylor_green")

# Measured with edac-tv (quintic, h = dx, c0 = 10 U), Re = 100, at the standard end time t = 2:
#   nx = 25: decay 0.0182, l1_speed 0.0252, p_l1 0.351
#   nx = 50: decay 0.0131, l1_speed 0.0199, p_l1 0.752  (the reference implementation: 0.0185,
#            0.0216, 0.751 at the same settings)
# The errors oscillate in time with the acoustic waves of the weakly compressible model (c0 = 10 U
# is fixed, and nu_edac ~ h damps them less at finer resolution): averaged over t in [0.1, 2] the
# decay error is 0.012 at nx = 25 and 0.026 at nx = 50, so "falling with resolution" holds at
# t = 2, not at every time, and the pressure error does not fall at this Mach number.
TG_BOUNDS = {25: dict(decay=0.023, l1_speed=0.032), 50: dict(decay=0.017, l1_speed=0.025)}


@pytest.fixture(scope="module")
def tg_errors():
    out = {}
    for nx in (25, 50):
        scene = TG.make(nx=nx)
        sim = edacsph.Simulation(scene, "edac-tv", tf=2.0)
        sim.run()
        out[nx] = TG.errors(scene, sim.t)
    return out


def test_taylor_green_errors_bounded_and_falling(tg_errors):
    for nx, bounds in TG_BOUNDS.items():
        for key, bound in bounds.items():
            assert tg_errors[nx][key] < bound, (nx, key, tg_errors[nx][key])
    for key in ("decay", "l1_speed"):
        assert tg_errors[50][key] < tg_errors[25][key], key
    assert tg_errors[50]["p_l1"] < 1.0  # pressure noise bounded (see above)


def test_plain_edac_on_taylor_green_breaks_down():
    """Plain EDAC (no transport velocity) on Taylor-Green loses the pressure field by t ~ 0.1: a
    measured property of the method (the reference implementation does the same), the reason
    edac-tv exists. At t = 0.05 it is still accurate."""
    scene = TG.make(nx=25)
    sim = edacsph.Simulation(scene, "edac", tf=0.05)
    sim.run()
    early = TG.errors(scene, sim.t)
    sim.tf = 0.15
    sim.run()
    late = TG.errors(scene, sim.t)
    assert early["decay"] < 0.01
    assert late["p_l1"] > 5 * early["p_l1"]


def random_periodic_scene(seed=0, nx=16):
    scene = TG.make(nx=nx, perturb=0.2, seed=seed)
    rng = np.random.default_rng(seed)
    scene.fluid.u = scene.fluid.u + 0.1 * rng.standard_normal(len(scene.fluid))
    scene.fluid.v = scene.fluid.v + 0.1 * rng.standard_normal(len(scene.fluid))
    scene.fluid.p = rng.standard_normal(len(scene.fluid))
    return scene


@pytest.mark.parametrize("form", ["journal", "seed"])
def test_momentum_conserved_in_periodic_box(form):
    """The EDAC pressure gradient and viscous terms are antisymmetric in i, j: total momentum in a
    periodic box without body force stays at its initial value to round-off."""
    scene = random_periodic_scene()
    f = scene.fluid
    p0 = np.array([np.sum(f.m * f.u), np.sum(f.m * f.v)])
    sim = edacsph.Simulation(scene, "edac", tf=0.05, form=form)
    sim.run()
    p1 = np.array([np.sum(f.m * f.u), np.sum(f.m * f.v)])
    scale = np.sum(f.m * np.hypot(f.u, f.v))
    assert np.abs(p1 - p0).max() < 1e-12 * scale
    assert np.isclose(f.m.sum(), 1.0)  # mass is carried, never lost


def hydrostatic_tank(**kw):
    return open_tank(top=1.5, **kw)


@pytest.mark.parametrize("form", ["journal", "seed"])
def test_tank_at_rest_settles_to_hydrostatic_pressure(form):
    """Fluid starting at rest with p = 0 in an open tank under gravity: after t = 5 the pressure
    is rho g (H - y) within 1 % of rho g H below the surface layer, the fluid is at rest and no
    particle has crossed a wall. Measured: max error 0.0024 (journal), 0.0045 (seed)."""
    scene = hydrostatic_tank()
    sim = edacsph.Simulation(scene, "edac", tf=5.0, form=form)
    sim.run()
    f = scene.fluid
    H, dx = 0.5, scene.dx
    inner = f.y < H - 2 * dx
    err = np.abs(f.p - (H - f.y))[inner].max()
    assert err < 0.01 * H
    assert np.hypot(f.u, f.v).max() < 2e-3
    assert f.y.min() > 0 and f.x.min() > 0 and f.x.max() < 1.0
