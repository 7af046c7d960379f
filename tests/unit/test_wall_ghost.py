"""The walls' linear ghost velocity (``ghost_velocity="linear"``, edacsph.schemes.walls) against
NumPy on an exact linear profile, what it does to steady Couette flow, and bodies that turn.
(Exact restart: test_restart.py; 1 vs 2 threads: test_determinism.py.)"""

from __future__ import annotations

import numpy as np
import pytest

import edacsph
from edacsph import ParticleArray, cases, lattice, schemes
from edacsph.bodies import Motion

SCHEMES = ("edac", "edac-tv", "tvf", "edac-c")


def _couette_walls(scheme: str, ghost_velocity: str, nx: int = 10):
    """A Couette scene with the exact steady profile u = U y / L set on the fluid, evaluated once;
    the simulation and the scene's U and L."""
    scene = cases.get("couette").make(nx=nx, layers=4)
    P = scene.params
    scene.fluid["u"][:] = P["U"] * scene.fluid["y"] / P["L"]
    sim = edacsph.Simulation(scene, schemes.get(scheme, ghost_velocity=ghost_velocity), tf=0.0)
    sim.scheme.evaluate(sim.system, 0.0)
    return sim, P["U"], P["L"]


def _linear_ghost_reference(sim) -> np.ndarray:
    """u_g = u_w - (d_w / max(d_f, dx/2)) (u~ - u_w) in NumPy over all wall-fluid pairs (periodic
    in x), d_f = (x_w - x~) . n - d_w; Adami's 2 u_w - u~ where the offset is 0."""
    scene, kern, h = sim.scene, sim.scheme.kernel, sim.scheme.p["h"]
    f, w = scene.fluid, scene.wall
    xw = np.stack([w["x"], w["y"]], 1)
    xf = np.stack([f["x"], f["y"]], 1)
    d = xw[:, None, :] - xf[None, :, :]
    period = scene.hi[0] - scene.lo[0]
    d[..., 0] -= period * np.round(d[..., 0] / period)
    W = kern.value(np.linalg.norm(d, axis=2), h)
    sw = W.sum(1)
    seen = sw > 1e-14  # the core's "no fluid near": Adami's 2 u_w with a zero mean
    sw = np.where(seen, sw, 1.0)
    mean_u = np.where(seen, (W @ np.asarray(f["u"])) / sw, 0.0)
    xbar = np.einsum("wf,wfa->wa", W, d) / sw[:, None]
    off = np.stack([w["dwx"], w["dwy"]], 1)
    dw = np.linalg.norm(off, axis=1)
    n = off / np.where(dw > 0, dw, 1.0)[:, None]
    df = np.maximum(0.5 * scene.dx, np.einsum("wa,wa->w", xbar, n) - dw)
    uw = np.asarray(w["u"])
    return np.where(seen & (dw > 0), uw - dw / df * (mean_u - uw), 2 * uw - mean_u)


@pytest.mark.parametrize("scheme", SCHEMES)
def test_linear_ghost_velocity_continues_a_linear_profile(scheme):
    """The ghost velocity of every wall particle whose support reaches well into the fluid is the
    fluid's linear profile continued to it (the fixed wall at y = 0 and the moving one at y = L
    alike), to round-off; the offsets are each particle's depth below its surface along the
    normal; the NumPy formula of the linear ghost, floor included, holds at every wall particle.
    Adami's mirror (the default) misses the profile at every layer below the first."""
    sim, U, L = _couette_walls(scheme, "linear")
    w, dx = sim.scene.wall, sim.scene.dx
    y = np.asarray(w["y"])
    depth = np.where(y < 0.5 * L, -y, y - L)
    found = np.asarray(w["dwy"]) != 0.0  # a fluid particle within the list radius
    assert found[depth < 3 * dx].all()
    np.testing.assert_allclose(np.abs(w["dwy"])[found], depth[found], rtol=1e-12, atol=1e-14 * L)
    np.testing.assert_allclose(w["dwx"], 0.0, atol=1e-14 * L)
    seen = depth < min(2.5 * dx, sim.scheme.kernel.radius(sim.scheme.p["h"]) - 1.5 * dx)
    assert seen.sum() >= (depth < dx).sum() > 0  # the first layer of both walls at least
    np.testing.assert_allclose(np.asarray(w["ug"])[seen], U * y[seen] / L, rtol=0, atol=1e-12 * U)
    np.testing.assert_allclose(w["vg"], 0.0, atol=1e-14 * U)
    np.testing.assert_allclose(w["ug"], _linear_ghost_reference(sim), rtol=1e-10, atol=1e-13 * U)
    adami, *_ = _couette_walls(scheme, "adami")
    miss = np.abs(np.asarray(adami.scene.wall["ug"]) - U * y / L)[seen & (depth > dx)]
    assert miss.min() > 0.2 * U * dx / L, miss.min()


def test_linear_ghost_velocity_makes_the_steady_couette_flow_second_order():
    """Steady Couette flow (t = 100, the start-up modes decayed) under edac-c, whose operators
    are second order: with the linear ghost velocity the error falls at second order, where
    Adami's mirror leaves a first-order error at the first fluid rows. Bounds about 25 % above
    this code's errors at nx = 10 and 20 and an order above 1.7; Adami's error at nx = 10, at
    least ten times the linear one's, shows what the option removes (wall_ghost records)."""
    C = cases.get("couette")
    err = {}
    for ghost, nxs in (("linear", (10, 20)), ("adami", (10,))):
        for nx in nxs:
            scene = C.make(nx=nx, layers=4)
            sim = edacsph.Simulation(scene, "edac-c", tf=100.0, ghost_velocity=ghost)
            sim.run()
            err[ghost, nx] = C.errors(scene, sim.t)["linf"]
    assert err["linear", 10] < 7.6e-6 and err["linear", 20] < 1.75e-6, err
    assert np.log2(err["linear", 10] / err["linear", 20]) > 1.7, err
    assert err["adami", 10] > 10 * err["linear", 10], err


def _channel_with_plate(motion):
    """A Couette channel with a square plate in the middle, moved by ``motion``."""
    scene = cases.get("couette").make(nx=8, layers=4)
    pts = lattice([0.4, 0.4], [0.6, 0.6], scene.dx)
    rho0 = scene.params["rho0"]
    body = ParticleArray("plate", x=pts[:, 0], y=pts[:, 1], m=rho0 * scene.dx**2, rho=rho0)
    scene.remove_fluid(lambda x: np.all((x > 0.3) & (x < 0.7), axis=1))
    scene.add_body("plate", body, motion)
    return scene


def _turning():
    """Turned by half a radian at the start, then slowly (at the channel's speeds)."""
    return Motion(rotation=lambda t: 0.5 + 2e-3 * t)


@pytest.mark.parametrize("scheme", ("edac", "edac-c"))
def test_a_turning_body_turns_its_offsets(scheme):
    """A body that turns carries its offsets with it: those found on the start lattice are
    kept turned back to the body's frame, and at every evaluation they are turned by the body's
    angle, to round-off, while the fixed walls' stay as found; a body that only translates
    keeps its own."""
    scene = _channel_with_plate(_turning())
    sim = edacsph.Simulation(scene, scheme, tf=20.0, max_steps=40, ghost_velocity="linear")
    sim.scheme.evaluate(sim.system, 0.0)
    w, sl = scene.wall, slice(scene.bodies["plate"].start, scene.bodies["plate"].stop)
    start = np.stack([np.array(w["dwx"]), np.array(w["dwy"])], 1)
    assert np.hypot(*start[sl].T).min() > 0  # the plate's particles all see fluid
    R = lambda th: np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])  # noqa: E731
    own = np.stack([w["dwx0"], w["dwy0"]], 1)[sl]
    np.testing.assert_allclose(own, start[sl] @ R(-0.5).T, rtol=0, atol=1e-15)
    sim.run()
    sim.scheme.evaluate(sim.system, sim.t)  # at the body's last angle
    th = scene.bodies["plate"].angle
    assert th > 0.51, th  # it turned
    now = np.stack([np.asarray(w["dwx"]), np.asarray(w["dwy"])], 1)
    np.testing.assert_allclose(now[sl], own @ R(th).T, rtol=0, atol=1e-15)
    assert np.abs(now[sl] - start[sl]).max() > 1e-4
    fixed = np.ones(len(w), bool)
    fixed[sl] = False
    np.testing.assert_array_equal(now[fixed], start[fixed])
    scene = _channel_with_plate(Motion(translation=lambda t: [1e-4 * t, 0.0]))
    edacsph.Simulation(scene, scheme, tf=0.0, ghost_velocity="linear")
    assert "dwx0" not in scene.wall


def test_a_turning_body_restarts_bitwise_with_the_linear_ghost(tmp_path):
    """The body-frame offsets are in the body's snapshot group: 10 + 10 steps are bitwise 20."""
    full = _channel_with_plate(_turning())
    run = edacsph.Simulation(full, "edac-c", tf=20.0, max_steps=20)
    run.run()
    full_t = run.t
    half = _channel_with_plate(_turning())
    sim = edacsph.Simulation(half, "edac-c", tf=20.0, max_steps=10, output_dir=tmp_path)
    sim.run()
    again = edacsph.Simulation.restart(
        sim.info.checkpoints[-1], tf=20.0, max_steps=20, motions={"plate": _turning()}
    )
    again.run()
    assert again.t == full_t > again.dt * 19
    for k in ("x", "y", "u", "v", "p"):
        assert np.array_equal(again.scene.fluid[k], full.fluid[k]), k
    for k in ("dwx", "dwy", "dwx0", "dwy0", "ug", "vg"):
        assert np.array_equal(again.scene.wall[k], full.wall[k]), k


def test_a_scene_that_knows_its_surface_keeps_its_offsets():
    """The cylinder case gives each ring particle its exact offset (depth R - r, radially inwards);
    the linear ghost velocity keeps those instead of inferring them from the cut lattice, whose
    fluid lies at no fixed distance from the circle."""
    scene = cases.get("cylinder").make(re=20, nx=6)
    w = scene.wall
    x, y = np.asarray(w["x"]), np.asarray(w["y"])
    r, R = np.hypot(x, y), 0.5 * scene.params["D"]
    given = np.stack([np.asarray(w["dwx"]), np.asarray(w["dwy"])], 1).copy()
    inside = r > 0
    np.testing.assert_allclose(np.hypot(*given[inside].T), (R - r)[inside], rtol=1e-12)
    np.testing.assert_allclose(
        given[inside] * (r / (r - R))[inside, None], np.stack([x, y], 1)[inside]
    )
    sim = edacsph.Simulation(scene, "edac-tv", tf=0.0, ghost_velocity="linear")
    sim.scheme.evaluate(sim.system, 0.0)
    np.testing.assert_array_equal(np.stack([w["dwx"], w["dwy"]], 1), given)


def test_the_core_stages_refuse_walls_without_offsets_and_a_bad_spacing():
    """Called straight on the system: the linear wall state on walls that have no offset columns
    (a scheme with Adami's walls allocated none), and offsets from a spacing that is not
    positive, are refused in one line each; nothing is read past the arrays."""
    scene = cases.get("couette").make(nx=8, layers=4)
    sim = edacsph.Simulation(scene, "edac", tf=0.0)
    g = sim.scheme.p["g"]
    with pytest.raises(ValueError, match="wall_bc: the wall has no property 'dwx'"):
        sim.system.wall_bc(g, False, 0.5 * scene.dx)
    with pytest.raises(ValueError, match="wall_surface_offsets: the wall has no property 'dwx'"):
        sim.system.wall_surface_offsets(0.5 * scene.dx)
    lin = edacsph.Simulation(cases.get("couette").make(nx=8, layers=4), "edac-c", tf=0.0)
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="half_dx must be > 0"):
            lin.system.wall_surface_offsets(bad)
