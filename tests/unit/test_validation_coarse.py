"""Coarse versions of the long validation runs (tests/validation/test_long_runs.py, `-m slow`),
in the default suite: the same assertions at a smaller size or fewer steps, each under about
10 s on one thread. The full runs: ``pytest -m slow tests/validation``."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import open_tank

import edacsph
from edacsph import cases

pytestmark = pytest.mark.usefixtures("one_thread")
DB = cases.get("dam_break")


@pytest.mark.parametrize("scheme", ["edac", "wcsph"])
def test_dam_break_to_t_2_5_walls_hold_and_front_follows(scheme):
    """nx = 10 (200 fluid particles) to t = 2.5: the surge hits the far wall and runs back.
    No fluid particle ever gets through the four wall layers (EDAC: no particle centre half a
    spacing past the wall surface), and while the front is inside the experiment's range
    (T <= 3.1) it is within 10 % of Koshizuka & Oka's at every 0.1 s, nearly twice either
    scheme's largest front error at this resolution. Only EDAC is held to half a spacing: WCSPH's
    deepest centre gets further past the surface, though not through the layers."""
    scene = DB.make(nx=10)
    sim = edacsph.Simulation(scene, scheme, tf=0.0, **cases.scheme_options("dam_break", scheme))
    t4 = 4 * scene.dx
    compared, reached = 0, 0.0
    for t in np.arange(0.1, 2.501, 0.1):
        sim.tf = float(t)
        sim.run()
        f = scene.fluid
        leaked = int(np.sum((f.x < -t4) | (f.x > 4.0 + t4) | (f.y < -t4)))
        assert leaked == 0, f"{leaked} particles through the wall at t = {sim.t:.3g}"
        depth = max((-f.x).max(), (f.x - 4.0).max(), (-f.y).max()) / scene.dx
        if scheme == "edac":
            assert depth < 0.5, f"a particle {depth:.2f} dx inside the wall at t = {sim.t:.3g}"
        err = DB.errors(scene, sim.t)
        if "front_error" in err:
            compared += 1
            assert err["front_error"] < 0.10, (sim.t, err)
        reached = max(reached, DB.front(scene))
    assert compared >= 5
    assert reached > 3.9  # the surge reached the far wall (Z = 4)


@pytest.mark.parametrize("scheme", ["edac", "wcsph"])
def test_hydrostatic_tank_2e4_steps(scheme):
    """The closed tank of the 1e5-step run (nx = 20), 2e4 steps, checked every 5,000: no
    particle crosses a wall, p within 4 % of rho g (H - y) below the surface layer, speeds
    under 0.01, and no drift: the fluid's mean height stays within 0.1 dx of its start. The
    pressure bound is the 1e5-step run's (EDAC's error grows slowly with the step count), nearly
    twice EDAC's error at 2e4 steps; the drift bound is several times either scheme's drift."""
    scene = open_tank(top=2.0)
    sim = edacsph.Simulation(scene, scheme, tf=1e9, max_steps=0)
    y0 = float(scene.fluid.y.mean())
    H = scene.params["H"]
    for k in range(1, 5):
        sim.max_steps = 5000 * k
        sim.run()
        f = scene.fluid
        assert int(np.sum((f.x < 0) | (f.x > 1.0) | (f.y < 0))) == 0, f"leak at {sim.step_count}"
        inner = f.y < H - 2 * scene.dx
        p_err = float(np.abs(f.p - (H - f.y))[inner].max()) / H  # rho = g = 1
        assert p_err < 0.04, (sim.step_count, p_err)
        assert np.hypot(f.u, f.v).max() < 0.01
        assert abs(float(f.y.mean()) - y0) < 0.1 * scene.dx, sim.step_count
