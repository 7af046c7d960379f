"""The Transport Velocity Formulation (scheme ``tvf``): stages, conservation, short validation runs.

The validation runs (quintic kernel, h = dx, c0 = 10 U, p_b = p0, the scheme's stable dt, results
identical for any thread count) are Taylor-Green nx = 25, Re = 100 to t = 0.5 and Poiseuille and
Couette make(nx=10, layers=3) to t = 100. Their bounds sit about 25 % above the errors this code
gives on those runs, so they catch a regression without being fragile.

The Taylor-Green error is large at this resolution: TVF starts from the EOS pressure (not the exact
one), and at the stagnation points the lattice is stretched faster than the background pressure
(a shift of only dt^2/2 a^ per step) regularises it, so the summation density and with it the
pressure become noisy. The error grows as dt shrinks and falls with a stronger shift
(pb_factor = 2); edac-tv on the same run is far more accurate, at this and at finer resolutions.
The test guards the implementation as it is.
"""

from __future__ import annotations

import numpy as np
import pytest

import edacsph
from edacsph import Simulation, cases, schemes
from edacsph.schemes.tvf import TVF

pytestmark = pytest.mark.usefixtures("one_thread")


def test_registered_and_properties():
    s = schemes.get("tvf")
    assert isinstance(s, TVF) and "tvf" in schemes.names()
    props = s.fluid_properties(2)
    assert {"p", "sigma", "au", "av", "uhat", "vhat", "auhat", "avhat"} <= set(props)
    # only what it uses: no EDAC pressure rate, no average pressure, no PEC saved state
    assert not {"ap", "pavg", "x0", "u0", "p0"} & set(props)
    assert set(s.wall_properties(2)) == {"p", "sigma", "ug", "vg"}
    with pytest.raises(ValueError, match="pb_factor"):
        TVF(pb_factor=-1.0)


def test_refuses_free_surface():
    scene = cases.get("taylor_green").make(nx=10)
    scene.params["free_surface"] = True
    with pytest.raises(ValueError, match="free surface"):
        Simulation(scene, "tvf", tf=0.1)
    scene.params["free_surface"] = False
    Simulation(scene, "tvf", tf=0.1)  # an explicit False is fine


def test_eos_and_wall_density():
    """p = p0 (rho/rho0 - 1) on the fluid after summation density; rho_w = rho0 (p_w/p0 + 1)."""
    scene = cases.get("couette").make(nx=10, layers=3)
    sim = Simulation(scene, "tvf", tf=0.0)
    P = sim.params
    f, w = scene.fluid, scene.wall
    assert P["p0"] == pytest.approx(P["rho0"] * P["c0"] ** 2)
    assert P["pb"] == pytest.approx(P["p0"])
    np.testing.assert_allclose(f.rho, f.m * f.sigma, rtol=1e-14)
    np.testing.assert_allclose(f.p, P["p0"] * (f.rho / P["rho0"] - 1.0), rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(w.rho, P["rho0"] * (w.p / P["p0"] + 1.0), rtol=1e-14)
    # wall number density is the lattice value, not recomputed
    np.testing.assert_allclose(w.sigma, 1.0 / scene.dx**2, rtol=1e-14)
    # the bound stages check their constants
    with pytest.raises(ValueError, match="p0"):
        sim.system.linear_eos(1.0, 0.0)


def test_init_state_sets_transport_velocity():
    scene = cases.get("taylor_green").make(nx=10)
    Simulation(scene, "tvf", tf=0.0)
    np.testing.assert_array_equal(scene.fluid.uhat, scene.fluid.u)
    np.testing.assert_array_equal(scene.fluid.vhat, scene.fluid.v)


def test_momentum_conserved_periodic():
    """Every pair term is antisymmetric: sum m u is constant in a periodic box (no walls, g=0)."""
    scene = cases.get("taylor_green").make(nx=16, perturb=0.3, seed=3)
    f = scene.fluid
    rng = np.random.default_rng(0)
    f.u = f.u + 0.3 + 0.2 * rng.standard_normal(len(f))
    f.v = f.v - 0.1 + 0.2 * rng.standard_normal(len(f))
    before = np.array([np.sum(f.m * f.u), np.sum(f.m * f.v)])
    scale = np.sum(f.m * np.hypot(f.u, f.v))
    sim = Simulation(scene, "tvf", tf=1.0, max_steps=100)
    sim.run()
    after = np.array([np.sum(f.m * f.u), np.sum(f.m * f.v)])
    assert np.abs(after - before).max() < 1e-13 * scale
    assert np.hypot(f.u, f.v).max() > 0.1  # the flow did not simply stop


def test_taylor_green_decay():
    tg = cases.get("taylor_green")
    scene = tg.make(nx=25)
    sim = Simulation(scene, "tvf", tf=0.5)
    sim.run()
    e = tg.errors(scene, sim.t)
    assert e["decay"] < 0.30
    assert e["l1_speed"] < 0.40


@pytest.mark.parametrize(
    "case, linf, l2",
    [("poiseuille", 0.025, 0.023), ("couette", 6e-4, 3.2e-4)],
)
def test_channel_flows(case, linf, l2):
    mod = cases.get(case)
    scene = mod.make(nx=10, layers=3)
    sim = Simulation(scene, "tvf", tf=100.0)
    sim.run()
    e = mod.errors(scene, sim.t)
    assert e["linf"] < linf
    assert e["l2"] < l2
    assert e["vmax"] < 1e-5  # the exact v is 0: round-off and wall noise only


def test_thread_count_does_not_change_results():
    def run(threads):
        edacsph.set_threads(threads)
        scene = cases.get("taylor_green").make(nx=12, perturb=0.2)
        Simulation(scene, "tvf", tf=1.0, max_steps=20).run()
        return scene.fluid.positions(), scene.fluid.u.copy()

    before = edacsph._core.max_threads()
    try:
        x1, u1 = run(1)
        x2, u2 = run(2)
    finally:
        edacsph.set_threads(before)
    np.testing.assert_array_equal(x1, x2)
    np.testing.assert_array_equal(u1, u2)
