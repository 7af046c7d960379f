"""edac-c (EDAC with corrected operators and shifting): second-order convergence on a small
Taylor-Green, the refusal of free surfaces, channels between walls, what it allocates and the
Poisson-consistent pressure diffusion.
(Each term against NumPy: test_terms.py; 1 vs 2 threads: test_determinism.py.)"""

from __future__ import annotations

import numpy as np
import pytest

import edacsph
from edacsph import cases
from edacsph.schemes import EDACC

TG = cases.get("taylor_green")


@pytest.fixture(scope="module")
def tg_errors():
    out = {}
    for nx in (12, 16, 24):
        scene = TG.make(nx=nx)
        edacsph.Simulation(scene, "edac-c", tf=0.5).run()
        out[nx] = TG.errors(scene, 0.5)
    return out


def test_taylor_green_converges_at_second_order(tg_errors):
    """Re = 100 to t = 0.5 on the lattice, default options, nx = 12, 16, 24: the L1 speed error
    under bounds about 20 % above this code's and falling at better than order 1.7 (the corrected
    operators are second order; the bound sits about a tenth below the observed order), the
    kinetic-energy error too (the edac_c_convergence records hold the finer resolutions)."""
    e = {nx: tg_errors[nx]["l1_speed"] for nx in tg_errors}
    assert e[12] < 0.03 and e[16] < 0.018 and e[24] < 0.008, e
    order = np.log2(e[12] / e[24])
    assert order > 1.7, (order, e)
    ke_order = np.log2(tg_errors[12]["ke"] / tg_errors[24]["ke"])
    assert ke_order > 1.6, (ke_order, tg_errors)


def test_refuses_free_surface():
    scene = TG.make(nx=10)
    scene.params["free_surface"] = True
    with pytest.raises(ValueError, match="edac-c.*free surface.*correction matrix"):
        edacsph.Simulation(scene, "edac-c", tf=0.1)
    edacsph.Simulation(scene, "edac-c", tf=0.1, allow_free_surface=True)  # to study the failure
    scene.params["free_surface"] = False
    edacsph.Simulation(scene, "edac-c", tf=0.1)


def test_refuses_the_dam_break():
    scene = cases.get("dam_break").make(nx=8)
    with pytest.raises(ValueError, match="cannot run case 'dam_break'"):
        edacsph.Simulation(scene, "edac-c", tf=0.1)


def test_allocates_its_columns_only():
    s = EDACC()
    props = s.fluid_properties(2)
    assert {"L00", "L01", "L11", "dudx", "dudy", "dvdx", "dvdy", "dpdx", "dpdy"} <= set(props)
    assert not {"L02", "uhat", "pavg", "dwdx"} & set(props)
    assert {"L22", "dwdz", "dpdz"} <= set(s.fluid_properties(3))
    with pytest.raises(ValueError, match="shift_limit"):
        EDACC(shift_limit=0.0)
    with pytest.raises(ValueError, match="shift"):
        EDACC(shift=-1.0)


@pytest.mark.parametrize(
    "case,bounds",
    [("poiseuille", {10: 0.022, 20: 0.0065}), ("couette", {10: 0.0073, 20: 0.0018})],
)
def test_channel_with_walls_converges(case, bounds):
    """The channel's start-up flow between Adami walls (Couette: a fixed and a moving one)
    against the series solution at t = 10: bounds about 20 % above this code's errors at
    nx = 10 and 20, order above 1.5."""
    C = cases.get(case)
    err = {}
    for nx in (10, 20):
        scene = C.make(nx=nx, layers=4)
        sim = edacsph.Simulation(scene, "edac-c", tf=10.0)
        sim.run()
        err[nx] = C.errors(scene, sim.t)["linf"]
    assert err[10] < bounds[10] and err[20] < bounds[20], err
    assert np.log2(err[10] / err[20]) > 1.5, err


def test_poisson_diffusion_spares_the_incompressible_pressure():
    """Taylor-Green's exact velocity and pressure on the lattice (nx = 16, 32): nu_edac lap p
    changes ap although this pressure is the flow's own, not noise, by an amount that falls as
    nu_edac, i.e. as h (first order). With ``poisson_diffusion`` the diffusion acts on
    lap p + rho tr(grad u grad u), which vanishes for incompressible flow: what is left is
    nu_edac times the operators' error, under 4 % of the plain change at nx = 32 and falling at
    better than order 2.3 (h times the operators' second-order error would fall at order 3)."""

    def change(nx, **opts):
        def ap(**o):
            sim = edacsph.Simulation(TG.make(nx=nx), EDACC(**o), tf=0.0)
            sim.scheme.evaluate(sim.system, 0.0)
            return sim.scene.fluid["ap"].copy()

        return float(np.abs(ap(**opts) - ap(edac_alpha=0.0)).max())

    plain = {nx: change(nx) for nx in (16, 32)}
    poisson = {nx: change(nx, poisson_diffusion=True) for nx in (16, 32)}
    assert 1.5 < plain[16] / plain[32] < 2.5, plain
    assert poisson[32] < 0.04 * plain[32], (poisson, plain)
    assert np.log2(poisson[16] / poisson[32]) > 2.3, poisson


def _couette_walls(ghost_velocity: str, nx: int = 10):
    """A Couette scene with the exact steady profile u = U y / L set on the fluid, evaluated once:
    the walls' ghost velocities, positions and offsets, and the scene's U, L and dx."""
    scene = cases.get("couette").make(nx=nx, layers=4)
    P = scene.params
    U, L = P["U"], P["L"]
    scene.fluid["u"][:] = U * scene.fluid["y"] / L
    sim = edacsph.Simulation(scene, EDACC(ghost_velocity=ghost_velocity), tf=0.0)
    sim.scheme.evaluate(sim.system, 0.0)
    return sim, U, L, scene.dx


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


def test_linear_ghost_velocity_continues_a_linear_profile():
    """With ``ghost_velocity='linear'`` the ghost velocity of every wall particle that sees the
    fluid is the fluid's linear profile continued to it (the fixed wall at y = 0 and the moving
    one at y = L alike), to round-off; the offsets are each particle's depth below its surface,
    (y - 0) or (y - L), along the normal. Adami's mirror (the default) misses the profile at
    every layer below the first; the NumPy formula of the linear ghost, floor included, holds at
    every wall particle."""
    sim, U, L, dx = _couette_walls("linear")
    w = sim.scene.wall
    y = np.asarray(w["y"])
    depth = np.where(y < 0.5 * L, -y, y - L)
    found = np.asarray(w["dwy"]) != 0.0  # a fluid particle within the list radius
    assert found[depth < 3 * dx].all()
    np.testing.assert_allclose(np.abs(w["dwy"])[found], depth[found], rtol=1e-12, atol=1e-14 * L)
    np.testing.assert_allclose(w["dwx"], 0.0, atol=1e-14 * L)
    seen = depth < 2.5 * dx  # layers whose support reaches well into the fluid
    np.testing.assert_allclose(np.asarray(w["ug"])[seen], U * y[seen] / L, rtol=0, atol=1e-12 * U)
    np.testing.assert_allclose(w["vg"], 0.0, atol=1e-14 * U)
    np.testing.assert_allclose(w["ug"], _linear_ghost_reference(sim), rtol=1e-10, atol=1e-13 * U)
    adami_sim, *_ = _couette_walls("adami")
    miss = np.abs(np.asarray(adami_sim.scene.wall["ug"]) - U * y / L)[seen & (depth > dx)]
    assert miss.min() > 0.2 * U * dx / L, miss.min()


def test_linear_ghost_velocity_makes_the_steady_couette_flow_second_order():
    """Steady Couette flow (t = 100, the start-up modes decayed) with the linear ghost velocity:
    the operators' second order shows, where Adami's mirror leaves a first-order error at the
    first fluid rows. Bounds about 25 % above this code's errors at nx = 10 and 20 and an order
    above 1.7; Adami's error at nx = 10, at least ten times the linear one's, shows what the
    option removes."""
    C = cases.get("couette")
    err = {}
    for ghost, nxs in (("linear", (10, 20)), ("adami", (10,))):
        for nx in nxs:
            scene = C.make(nx=nx, layers=4)
            sim = edacsph.Simulation(scene, EDACC(ghost_velocity=ghost), tf=100.0)
            sim.run()
            err[ghost, nx] = C.errors(scene, sim.t)["linf"]
    assert err["linear", 10] < 7.6e-6 and err["linear", 20] < 1.75e-6, err
    assert np.log2(err["linear", 10] / err["linear", 20]) > 1.7, err
    assert err["adami", 10] > 10 * err["linear", 10], err


def test_linear_ghost_velocity_refuses_rotating_bodies():
    """The offsets are found once: a body that turns would carry stale ones, so it is refused
    in one line; a body that only translates is accepted."""
    from edacsph import ParticleArray, lattice
    from edacsph.bodies import Motion

    def scene_with(motion):
        scene = cases.get("couette").make(nx=8, layers=4)
        pts = lattice([0.4, 0.4], [0.6, 0.6], scene.dx)
        rho0 = scene.params["rho0"]
        body = ParticleArray("plate", x=pts[:, 0], y=pts[:, 1], m=rho0 * scene.dx**2, rho=rho0)
        scene.remove_fluid(lambda x: np.all((x > 0.3) & (x < 0.7), axis=1))
        scene.add_body("plate", body, motion)
        return scene

    turning = Motion(rotation=lambda t: 0.1 * t)
    with pytest.raises(ValueError, match="body 'plate' rotates"):
        edacsph.Simulation(scene_with(turning), EDACC(ghost_velocity="linear"), tf=0.1)
    sliding = Motion(translation=lambda t: [0.01 * t, 0.0])
    edacsph.Simulation(scene_with(sliding), EDACC(ghost_velocity="linear"), tf=0.0)
    edacsph.Simulation(scene_with(turning), EDACC(), tf=0.0)
