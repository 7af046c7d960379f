"""Three dimensions end to end: placement, the kernel of the scene's dimension, every scheme on a
3D periodic box, and the 3D forms of the cases against their exact solutions and their 2D runs
(each 3D form is held to its 2D run's errors at the same nx and time, within a stated factor).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

import edacsph
from edacsph import Kernel, ParticleArray, Scene, cases, find_pairs, lattice, schemes, wall_layers

pytestmark = pytest.mark.usefixtures("one_thread")

SCHEMES = [
    ("edac", dict(form="journal")),
    ("edac", dict(form="seed")),
    ("tvf", {}),
    ("wcsph", {}),
]


# -- placement ------------------------------------------------------------------------------------
def test_3d_lattice_counts_and_spacing():
    dx = 0.1
    pts = lattice([0, 0, 0], [1.0, 0.5, 0.3], dx)
    assert pts.shape == (10 * 5 * 3, 3)
    for a, n in enumerate((10, 5, 3)):
        vals = np.unique(np.round(pts[:, a], 12))
        assert len(vals) == n
        assert np.allclose(np.diff(vals), dx) and np.isclose(vals[0], dx / 2)
    i, _ = find_pairs(pts, 0.999 * dx)
    assert len(i) == 0  # no two particles closer than dx


@pytest.mark.parametrize(
    "sides,grown_lo,grown_hi",
    [
        ("lrbtnf", (1, 1, 1), (1, 1, 1)),
        ("lrbnf", (1, 1, 1), (1, 0, 1)),
        ("bt", (0, 1, 0), (0, 1, 0)),
    ],
)
def test_3d_wall_layers_counts_spacing_and_no_overlap(sides, grown_lo, grown_hi):
    dx, layers = 0.1, 3
    lo, hi = np.zeros(3), np.array([1.0, 0.5, 0.6])
    w = wall_layers(lo, hi, dx, layers, sides=sides)
    n_in = np.round((hi - lo) / dx).astype(int)
    n_out = n_in + layers * (np.array(grown_lo) + np.array(grown_hi))
    assert len(w) == np.prod(n_out) - np.prod(n_in)
    # no wall particle inside the box, none beyond the chosen sides' layers
    inside = np.all((w > lo) & (w < hi), axis=1)
    assert not inside.any()
    assert (w >= lo - layers * dx * np.array(grown_lo)).all()
    assert (w <= hi + layers * dx * np.array(grown_hi)).all()
    # the walls continue the fluid lattice: together they are one lattice, no pair closer than dx
    fluid = lattice(lo, hi, dx)
    both = np.concatenate([fluid, w])
    i, _ = find_pairs(both, 0.999 * dx)
    assert len(i) == 0
    i, j = find_pairs(both, 1.001 * dx)
    assert len(i) > 0  # nearest neighbours at exactly dx
    for a, c in enumerate("lbn"):
        if c not in sides:
            assert w[:, a].min() > lo[a]
    for a, c in enumerate("rtf"):
        if c not in sides:
            assert w[:, a].max() < hi[a]


def test_2d_wall_layers_refuse_z_sides():
    with pytest.raises(ValueError, match="in 2D"):
        wall_layers([0, 0], [1, 1], 0.1, 3, sides="lrbf")


# -- the scheme follows the scene's dimension -------------------------------------------------------
@pytest.mark.parametrize("name", schemes.names())
def test_configure_sets_dimension_kernel_and_fields(name):
    scene = cases.get("taylor_green").make(nx=8, dim=3)
    sch = schemes.get(name)
    assert sch.kernel.dim == 2  # until configured
    sch.configure(scene)
    assert sch.dim == 3 and sch.kernel.dim == 3
    ev = sch.evolved()
    assert {"x", "y", "z", "u", "v", "w"} <= set(ev)
    assert "aw" in sch.stored_rates(3)
    # the kernel integrates to one in 3D (4 pi int r^2 W dr), as the 2D one does in 2D
    h = 0.1
    integral, _ = quad(
        lambda r: 4 * np.pi * r * r * float(sch.kernel.value(np.array([r]), h)[0]), 0, 3 * h
    )
    assert integral == pytest.approx(1.0, abs=1e-9)
    assert sch.wall_layers(2) == sch.wall_layers(3) == sch.wall_layers()


def test_wall_layers_refuse_a_bad_dimension():
    with pytest.raises(ValueError, match="dim must be 2 or 3"):
        schemes.get("edac").wall_layers(4)


def test_number_density_uses_the_3d_normalisation():
    """The core's 3D number density on the unperturbed periodic lattice equals the Python 3D
    kernel's sum over the same pairs, and sigma dx^3 is close to 1 (with the 2D normalisation
    sigma_2/h^2 it would be off by a factor ~ dx)."""
    scene = cases.get("taylor_green").make(nx=10, dim=3)
    sim = edacsph.Simulation(scene, "edac", tf=0.0)
    f = scene.fluid
    h = sim.params["h"]
    pts = f.positions()
    k = Kernel("quintic", 3)
    i, j = find_pairs(pts, k.radius(h), scene.lo, scene.hi, scene.periodic)
    d = pts[i] - pts[j]
    d -= np.round(d)  # minimum image in the unit cube
    w = k.value(np.linalg.norm(d, axis=1), h)
    sigma = np.full(len(f), float(k.value(np.array([0.0]), h)[0]))
    np.add.at(sigma, i, w)
    np.add.at(sigma, j, w)
    np.testing.assert_allclose(f.sigma, sigma, rtol=1e-12)
    assert np.abs(f.sigma * scene.dx**3 - 1).max() < 2e-3


# -- every scheme conserves momentum in a 3D periodic box -----------------------------------------------
def random_box(seed=5, n=8):
    dx = 1.0 / n
    rng = np.random.default_rng(seed)
    pts = np.mod(lattice([0.0] * 3, [1.0] * 3, dx) + 0.2 * dx * rng.uniform(-1, 1, (n**3, 3)), 1.0)
    vel = 0.1 * rng.standard_normal((n**3, 3))
    f = ParticleArray(
        "fluid",
        dim=3,
        x=pts[:, 0],
        y=pts[:, 1],
        z=pts[:, 2],
        u=vel[:, 0],
        v=vel[:, 1],
        w=vel[:, 2],
        m=dx**3,
        rho=1.0,
        p=0.1 * rng.standard_normal(n**3),
    )
    return Scene(
        "box3d", 3, [0.0] * 3, [1.0] * 3, [True] * 3, dx, f, None, dict(rho0=1.0, nu=0.01, U=1.0)
    )


def momentum(f):
    return np.array([(f.m * f[c]).sum() for c in "uvw"])


@pytest.mark.parametrize("name,opts", SCHEMES, ids=["edac", "edac-seed", "tvf", "wcsph"])
def test_scheme_conserves_momentum_in_3d_box(name, opts):
    scene = random_box()
    f = scene.fluid
    p0 = momentum(f)
    sim = edacsph.Simulation(scene, name, tf=1.0, max_steps=10, **opts)
    sim.run()
    scale = (f.m * np.sqrt(f.u**2 + f.v**2 + f.w**2)).sum()
    assert np.abs(momentum(f) - p0).max() < 1e-13 * scale
    assert np.abs(f.aw).max() > 0  # the z forces are not trivially zero


def test_edac_tv_3d_total_force_is_its_average_pressure_term():
    """EDAC-TV shifts both pressures of a pair by the destination's neighbour average p_avg,i
    (Ramachandran & Puri 2019, the reference implementation), so its pair force is not
    antisymmetric and total momentum is not conserved by design. Everything else is (IPA
    pressure, viscosity, artificial stress): the total force is exactly
    sum_i p_avg,i sum_j (V_i^2 + V_j^2) grad_i W_ij = sum_pairs (V_i^2 + V_j^2)(p_avg,i - p_avg,j)
    grad_i W_ij, checked here in 3D against NumPy."""
    scene = random_box()
    sim = edacsph.Simulation(scene, "edac-tv", tf=0.0, single_precision_rates=False)
    f = scene.fluid
    h = sim.params["h"]
    pts = f.positions()
    k = Kernel("quintic", 3)
    i, j = find_pairs(pts, k.radius(h), scene.lo, scene.hi, scene.periodic)
    d = pts[i] - pts[j]
    d -= np.round(d)
    grad = k.gradient(d, h)
    vol2 = (1.0 / f.sigma) ** 2
    expected = (((vol2[i] + vol2[j]) * (f.pavg[i] - f.pavg[j]))[:, None] * grad).sum(axis=0)
    total = np.array([(f.m * f[a]).sum() for a in ("au", "av", "aw")])
    scale = (f.m * np.sqrt(f.au**2 + f.av**2 + f.aw**2)).sum()
    assert np.abs(expected).max() > 1e-6 * scale  # the term is there ...
    np.testing.assert_allclose(total, expected, rtol=0, atol=1e-12 * scale)  # ... and only it


# -- the 3D cases ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("scheme,factor", [("edac-tv", 1.25), ("edac", 1.5)])
def test_taylor_green_3d_within_2d_error_bounds(scheme, factor):
    """The vortex extruded along a periodic z: decay, L1 of |u| and the pressure error within
    ``factor`` of the 2D run's at the same nx and time; w stays ~ 0 (EDAC: round-off; EDAC-TV:
    its transport velocity lets a round-off seed grow, below 1e-3 U by t = 0.2)."""
    tg = cases.get("taylor_green")
    errs = {}
    for dim in (2, 3):
        scene = tg.make(nx=12, dim=dim)
        sim = edacsph.Simulation(scene, scheme, tf=0.2)
        sim.run()
        errs[dim] = tg.errors(scene, sim.t)
    assert scene.dim == 3 and len(scene.fluid) == 12**3
    for key in ("decay", "l1_speed", "p_l1"):
        assert errs[3][key] <= factor * errs[2][key], key
    assert errs[3]["wmax"] < (1e-3 if scheme == "edac-tv" else 1e-12)


@pytest.mark.parametrize("case", ["poiseuille", "couette"])
def test_channel_3d_reaches_the_profile(case):
    """Plates periodic in x and z, nx = 10: max |u - u_exact|/U at t = 2 and 30 within 10 % of
    the 2D run's (and within the 2D bounds of test_channel_convergence at t = 2); no
    cross-stream velocity."""
    c = cases.get(case)
    out = {}
    for dim in (2, 3):
        scene = c.make(nx=10, dim=dim, layers=3)
        sim = edacsph.Simulation(scene, "edac", tf=0.0)
        out[dim] = []
        for t in (2.0, 30.0):
            sim.tf = t
            sim.run()
            out[dim].append(c.errors(scene, sim.t))
    assert scene.periodic == [True, False, True]
    bound_t2 = {"poiseuille": 0.0123, "couette": 0.033}[case]
    assert out[3][0]["linf"] < bound_t2
    for e2, e3 in zip(out[2], out[3]):
        assert e3["linf"] <= 1.1 * e2["linf"]
        assert e3["vmax"] < 1e-4 and e3["wmax"] < 1e-12


def test_hydrostatic_tank_3d_holds_still():
    """A W x W tank, walls on five sides, nx = 10 (5 rows of water), t = 1 with EDAC: the
    pressure within 5 % of rho g H of hydrostatic below the surface layer (and within 25 % of
    the 2D run's error), nearly at rest, no particle out."""
    c = cases.get("hydrostatic_tank")
    errs = {}
    for dim in (2, 3):
        scene = c.make(nx=10, dim=dim)
        sim = edacsph.Simulation(scene, "edac", tf=1.0)
        sim.run()
        errs[dim] = c.errors(scene, sim.t)
    assert scene.dim == 3 and len(scene.fluid) == 10 * 5 * 10
    e3 = errs[3]
    assert e3["p_linf"] < 0.05 and e3["p_linf"] <= 1.25 * errs[2]["p_linf"]
    assert e3["speed"] < 0.01 and e3["escaped"] == 0


def test_cli_runs_a_3d_case(tmp_path):
    from edacsph import cli
    from edacsph.io import read_snapshot

    argv = ["run", "poiseuille", "--dim", "3", "--nx", "8", "--tf", "1", "--no-plots", "-q"]
    assert cli.main(argv + ["-d", str(tmp_path)]) == 0
    snap = read_snapshot(sorted(tmp_path.glob("*.h5"))[-1])
    assert int(snap["dim"]) == 3 and "z" in snap["arrays"]["fluid"]
