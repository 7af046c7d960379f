"""EDAC on Taylor-Green (decay, L1 and pressure errors falling with resolution), momentum
conservation in a periodic box, and walls holding a fluid at rest under gravity."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import open_tank

import edacsph
from edacsph import cases

TG = cases.get("taylor_green")

# edac-tv (quintic, h = dx, c0 = 10 U), Re = 100, errors averaged over t in [1.5, 2] (every 0.05)
# on a lattice jiggled by 1e-9 dx. Both choices make the test measure the scheme, not round-off:
# at nx = 50 the flow amplifies any round-off difference, and on the exact lattice the moment its
# symmetric arrangement breaks up is decided by the last bits (the carried rates' precision alone
# changes the errors at t = 2 several-fold). A 1e-9 dx jiggle sets that moment instead: jiggled
# runs agree to a few per cent whatever the seed and rate precision (benchmarks/results/README.md,
# "Carried-rate precision"). nx = 25 does not amplify round-off.
# The bounds sit 20-30 % above this code's errors with seed 1 and default options, the minimum L1
# order about a quarter below the observed one. The max-based decay error hardly falls over this
# range and the pressure error does not fall at this Mach number (c0 = 10 U is fixed): both are
# bounded, L1 must converge.
TG_BOUNDS = {
    25: dict(decay=0.02, l1_speed=0.027, p_l1=0.5),
    50: dict(decay=0.02, l1_speed=0.015, p_l1=0.5),
}


@pytest.fixture(scope="module")
def tg_errors():
    out = {}
    for nx in (25, 50):
        scene = TG.make(nx=nx, perturb=1e-9, seed=1)
        sim = edacsph.Simulation(scene, "edac-tv", tf=0.0)
        samples = []
        for t in np.linspace(1.5, 2.0, 11):
            sim.tf = float(t)
            sim.run()
            samples.append(TG.errors(scene, sim.t))
        out[nx] = {
            k: float(np.mean([e[k] for e in samples])) for k in ("decay", "l1_speed", "p_l1")
        }
    return out


def test_taylor_green_errors_bounded_and_converging(tg_errors):
    for nx, bounds in TG_BOUNDS.items():
        for key, bound in bounds.items():
            assert tg_errors[nx][key] < bound, (nx, key, tg_errors[nx][key])
    order = np.log2(tg_errors[25]["l1_speed"] / tg_errors[50]["l1_speed"])
    assert order > 0.7, (order, tg_errors)


def test_plain_edac_on_taylor_green_breaks_down():
    """Plain EDAC (no transport velocity) on Taylor-Green loses the pressure field by t ~ 0.1: a
    property of the method, not of this code (the reference implementation does the same), the
    reason edac-tv exists. At t = 0.05 it is still accurate."""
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
    particle has crossed a wall. The bound is at least twice the error of either form."""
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
