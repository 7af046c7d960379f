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
    [("poiseuille", {10: 0.018, 20: 0.0049}), ("couette", {10: 0.0073, 20: 0.0018})],
)
def test_channel_with_walls_converges(case, bounds):
    """The channel's start-up flow between Adami walls with the linear ghost velocity (Couette:
    a fixed and a moving one) against the series solution at t = 10: bounds about 20 % above
    this code's errors at nx = 10 and 20, order above 1.5 (steady flow: test_wall_ghost.py)."""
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
