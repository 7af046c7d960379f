"""Long runs (pytest -m slow): walls never leak, pressure stays bounded.

The bounds here are what a correct run must meet."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import open_tank

import edacsph
from edacsph import cases

pytestmark = pytest.mark.slow


def closed_tank(**kw):
    return open_tank(top=2.0, **kw)


def outside(scene, x0=0.0, x1=None, y0=0.0):
    f = scene.fluid
    x1 = scene.params.get("tank", 1.0) if x1 is None else x1
    return int(np.sum((f.x < x0) | (f.x > x1) | (f.y < y0)))


@pytest.mark.parametrize("scheme,p_tol", [("edac", 0.04), ("wcsph", 0.04)])
def test_hydrostatic_tank_1e5_steps(scheme, p_tol):
    """1e5 steps of water at rest: no particle crosses a wall, p stays bounded: within p_tol
    rho g H of hydrostatic below the surface layer, velocities stay small. EDAC's pressure error
    grows slowly with the step count, so the bound is set by the end of the run."""
    scene = closed_tank()
    sim = edacsph.Simulation(scene, scheme, tf=1e9, max_steps=100_000)
    worst = 0.0
    for k in range(1, 11):
        sim.max_steps = 10_000 * k
        sim.run()
        assert outside(scene) == 0, f"leak after {sim.step_count} steps"
        inner = scene.fluid.y < 0.5 - 2 * scene.dx
        worst = max(worst, float(np.abs(scene.fluid.p - (0.5 - scene.fluid.y))[inner].max()))
    assert worst < p_tol * 0.5
    assert np.hypot(scene.fluid.u, scene.fluid.v).max() < 0.01


@pytest.mark.parametrize("scheme", ["edac", "wcsph"])
def test_dam_break_never_leaks(scheme):
    """Dam break to t = 2.5 (the flow hits the far wall and runs back): no fluid particle ever gets
    through the four wall layers (x in [-4 dx, 4 + 4 dx], y >= -4 dx), and for EDAC no particle
    centre gets even half a spacing past the wall surface (the first wall layer's centres are at
    dx/2).

    Without the case's EDAC defaults, artificial viscosity (alpha = 0.1) and walls that only
    push, a particle goes through all four layers of the right wall (nx = 20); with walls that only
    push it gets a fraction of a spacing past the surface, with both hardly any
    (benchmarks/results/README.md, "Dam-break walls at impacts"; docs/schemes.md)."""
    db = cases.get("dam_break")
    scene = db.make(nx=20)
    sim = edacsph.Simulation(scene, scheme, tf=0.0, **cases.scheme_options("dam_break", scheme))
    t4 = 4 * scene.dx
    deepest = -np.inf
    for t in np.arange(0.1, 2.501, 0.1):
        sim.tf = float(t)
        sim.run()
        assert outside(scene, -t4, 4.0 + t4, -t4) == 0, f"leak at t = {sim.t}"
        f = scene.fluid
        depth = max((-f.x).max(), (f.x - 4.0).max(), (-f.y).max()) / scene.dx
        deepest = max(deepest, depth)
        if scheme == "edac":
            assert depth < 0.5, f"a particle {depth:.2f} dx inside the wall at t = {sim.t}"
    print(f"{scheme}: deepest particle centre {deepest:.2f} dx past the wall surface")
