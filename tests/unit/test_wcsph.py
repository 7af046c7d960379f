"""WCSPH: Tait EOS, rates against a NumPy evaluation of the formulas, conservation, and small runs
of Taylor-Green, Poiseuille and a hydrostatic box with error bounds.

The runs use the quintic kernel, h = dx (results do not depend on the thread count); their bounds
sit a stated margin above the errors this code gives, so a regression trips them.
"""

from __future__ import annotations

import numpy as np
import pytest

import edacsph
from edacsph import ParticleArray, Scene, Simulation, cases, lattice, schemes
from edacsph.schemes.wcsph import WCSPH

pytestmark = pytest.mark.usefixtures("one_thread")


def configured(c0=10.0, rho0=1.0, gamma=7.0, **opts):
    s = WCSPH(c0=c0, gamma=gamma, **opts)
    s.p = dict(rho0=rho0, c0=c0)
    return s


# -- equation of state ---------------------------------------------------------------------------
def test_tait_values_and_inverse():
    s = configured(c0=10.0, rho0=1000.0)
    B = 1000.0 * 100.0 / 7.0
    rho = np.array([1000.0, 1010.0, 990.0, 1100.0])
    np.testing.assert_allclose(s.eos(rho), B * ((rho / 1000.0) ** 7 - 1.0), rtol=1e-14, atol=1e-9)
    assert s.eos(np.array([1000.0]))[0] == 0.0
    np.testing.assert_allclose(s.sound_speed(rho), 10.0 * (rho / 1000.0) ** 3, rtol=1e-14)
    # p = 1% of B from 1% compression, to first order: dp/drho = c0^2 at rho0
    assert s.eos(np.array([1000.0 * (1 + 1e-6)]))[0] == pytest.approx(100.0 * 1e-3, rel=1e-5)
    np.testing.assert_allclose(s.eos_inverse(s.eos(rho)), rho, rtol=1e-14)
    p = np.array([-0.5 * B, 0.0, 3.0 * B])
    np.testing.assert_allclose(s.eos(s.eos_inverse(p)), p, rtol=1e-12, atol=1e-9)
    # below the range of the law (p < -B) the density stays positive
    assert (s.eos_inverse(np.array([-2.0 * B])) > 0).all()


def test_gamma_one_is_linear():
    s = configured(c0=2.0, gamma=1.0)
    np.testing.assert_allclose(s.eos(np.array([1.1])), [4.0 * 0.1], rtol=1e-14)
    np.testing.assert_allclose(s.sound_speed(np.array([1.3])), [2.0], rtol=1e-14)


def test_registered_and_options_checked():
    assert "wcsph" in schemes.names()
    s = schemes.get("wcsph", alpha=0.2, xsph=0.5)
    assert isinstance(s, WCSPH) and s.alpha == 0.2 and s.xsph == 0.5
    with pytest.raises(ValueError, match="alpha"):
        WCSPH(alpha=-1.0)
    with pytest.raises(ValueError, match="gamma"):
        WCSPH(gamma=0.5)
    with pytest.raises(ValueError, match="delta"):
        WCSPH(delta=float("nan"))


# -- the rates against the formulas, by brute force ---------------------------------------------
def reference_rates(sc, P, kern, opts):
    """Every WCSPH rate by exhaustive search in NumPy (x periodic, y not)."""
    f, w = sc.fluid, sc.wall
    h, c0, rho0, gamma = P["h"], P["c0"], P["rho0"], opts["gamma"]
    B = rho0 * c0**2 / gamma
    eta2 = 0.01 * h * h
    lx = sc.hi[0] - sc.lo[0]
    g = np.asarray(P["g"])
    xf, xw = f.positions(), w.positions()

    def sep(xa, xb):
        d = xa[:, None, :] - xb[None, :, :]
        d[..., 0] -= lx * np.round(d[..., 0] / lx)
        return d, np.sqrt((d * d).sum(-1))

    radius = kern.radius(h)
    # Tait for the fluid, Adami for the walls, then rho_w from the inverted law
    pf = B * ((f.rho / rho0) ** gamma - 1)
    d, r = sep(xw, xf)
    W = np.where(r < radius, kern.value(r, h), 0.0)
    sw = W.sum(1)
    has = sw > 1e-14
    inv = np.divide(1.0, sw, out=np.zeros_like(sw), where=has)
    pw = (W @ pf + ((W * f.rho[None, :])[..., None] * d).sum(1) @ g) * inv
    uf = np.column_stack([f.u, f.v])
    ug = 2 * np.column_stack([w.u, w.v]) - (W @ uf) * inv[:, None]
    rhow = rho0 * (1 + pw / B) ** (1 / gamma)
    # sources: fluid then walls
    xs = np.concatenate([xf, xw])
    ms = np.concatenate([f.m, w.m])
    rhos = np.concatenate([f.rho, rhow])
    ps = np.concatenate([pf, pw])
    us = np.concatenate([uf, np.column_stack([w.u, w.v])])
    uvisc = np.concatenate([uf, ug])
    is_fluid = np.arange(len(xs)) < len(f)
    cs = c0 * (rhos / rho0) ** ((gamma - 1) / 2)
    d, r = sep(xf, xs)
    near = (r < radius) & (r > 0)
    rs = np.where(near, r, 1.0)
    F = np.where(near, kern.dwdr(rs, h) / rs, 0.0)  # grad W = F x_ij
    Wp = np.where(near, kern.value(rs, h), 0.0)
    gradW = F[..., None] * d
    Fij = F * r * r
    uij = uf[:, None, :] - us[None, :, :]
    rhoi, pi, ci = f.rho[:, None], pf[:, None], cs[: len(f)][:, None]
    rhoj, pj, cj, mj = rhos[None, :], ps[None, :], cs[None, :], ms[None, :]
    arho = (mj * (uij * gradW).sum(-1)).sum(1)
    arho += (opts["delta"] * h * c0 * 2 * (rhoi - rhoj) * Fij / (r * r + eta2) * mj / rhoj).sum(1)
    vx = (uij * d).sum(-1)
    mu = h * vx / (r * r + eta2)
    Pi = np.where(
        vx < 0,
        (-opts["alpha"] * 0.5 * (ci + cj) * mu + opts["beta"] * mu * mu) / (0.5 * (rhoi + rhoj)),
        0.0,
    )

    def R(p, rho):
        return np.where(p > 0, 0.01 * p, 0.2 * np.abs(p)) / rho**2

    fn = Wp / kern.value(np.array([sc.dx]), h)[0]
    tens = (R(pi, rhoi) + R(pj, rhoj)) * fn**4 if opts["tensile_correction"] else 0.0
    s = -mj * (pi / rhoi**2 + pj / rhoj**2 + Pi + tens)
    acc = (s[..., None] * gradW).sum(1)
    nu = P["nu"]
    visc = mj * nu * (rhoi + rhoj) / (rhoi * rhoj) * Fij / (r * r + eta2)
    acc += (visc[..., None] * (uf[:, None, :] - uvisc[None, :, :])).sum(1) + g
    fl = is_fluid[None, :]
    dux = (np.where(fl, -opts["xsph"] * mj * Wp / (0.5 * (rhoi + rhoj)), 0)[..., None] * uij).sum(1)
    return dict(p=pf, pw=pw, rhow=rhow, arho=arho, acc=acc, du=dux)


def messy_channel(seed=3):
    """A Couette channel (moving top wall), perturbed positions, random u and rho, a body force."""
    sc = cases.get("couette").make(nx=8, layers=3)
    rng = np.random.default_rng(seed)
    f = sc.fluid
    f.x = np.mod(f.x + 0.2 * sc.dx * rng.uniform(-1, 1, len(f)), sc.hi[0])
    f.y = f.y + 0.2 * sc.dx * rng.uniform(-1, 1, len(f))
    f.u = 0.3 * rng.standard_normal(len(f))
    f.v = 0.3 * rng.standard_normal(len(f))
    f.rho = 1.0 + 0.01 * rng.uniform(-1, 1, len(f))
    sc.wall.u = np.where(sc.wall.y > 1.0, 0.5, 0.0)
    sc.params.update(nu=0.05, g=[0.3, -1.0])
    return sc


def test_rates_match_numpy_reference_with_walls_and_every_option():
    sc = messy_channel()
    opts = dict(alpha=0.3, beta=0.5, gamma=7.0, tensile_correction=True, delta=0.1, xsph=0.5)
    # evaluates once at t = 0; rates at full precision to compare with the reference
    sim = Simulation(sc, "wcsph", tf=0.0, c0=10.0, single_precision_rates=False, **opts)
    ref = reference_rates(sc, sim.params, sim.scheme.kernel, opts)
    f, w = sc.fluid, sc.wall
    np.testing.assert_allclose(f.p, ref["p"], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(w.p, ref["pw"], rtol=1e-11, atol=1e-11)
    np.testing.assert_allclose(w.rho, ref["rhow"], rtol=1e-13)
    np.testing.assert_allclose(w.rho, sim.scheme.eos_inverse(w.p), rtol=1e-14)  # consistent walls
    scale = np.abs(ref["acc"]).max()
    acc = np.column_stack([f.au, f.av])
    np.testing.assert_allclose(acc, ref["acc"], rtol=0, atol=1e-11 * scale)
    np.testing.assert_allclose(f.arho, ref["arho"], rtol=0, atol=1e-11 * np.abs(ref["arho"]).max())
    du = np.column_stack([f.u_xsph, f.v_xsph])
    np.testing.assert_allclose(du, ref["du"], rtol=0, atol=1e-12 * np.abs(ref["du"]).max())
    assert np.abs(ref["du"]).max() > 0 and np.abs(ref["arho"]).max() > 0


def test_rates_do_not_depend_on_thread_count():
    out = []
    for t in (1, 2):
        edacsph.set_threads(t)
        sc = messy_channel()
        Simulation(sc, "wcsph", tf=0.0, c0=10.0, tensile_correction=True, delta=0.1, xsph=0.5)
        out.append((sc.fluid.au.copy(), sc.fluid.arho.copy(), sc.wall.rho.copy()))
    for a, b in zip(*out, strict=True):
        np.testing.assert_array_equal(a, b)


def test_xsph_moves_particles_with_the_corrected_velocity():
    sc = messy_channel(seed=5)
    sim = Simulation(sc, "wcsph", tf=1.0, c0=10.0, xsph=0.5)
    f = sc.fluid
    dt = sim.dt
    a_prev = np.column_stack([f.au, f.av])
    sim.scheme.step(sim.system, dt, 0.0, False)  # no reordering: indices stay put
    u_mid = np.column_stack([f.u0, f.v0]) + 0.5 * dt * a_prev
    du_mid = np.column_stack([f.u_xsph, f.v_xsph])
    moved = np.column_stack([f.x - f.x0, f.y - f.y0])
    lx = sc.hi[0] - sc.lo[0]
    moved[:, 0] -= lx * np.round(moved[:, 0] / lx)
    np.testing.assert_allclose(moved, dt * (u_mid + du_mid), rtol=0, atol=1e-15)
    assert np.abs(du_mid).max() > 1e-3 * np.abs(u_mid).max()


# -- conservation ------------------------------------------------------------------------------
def periodic_random_box(seed=7, nx=16):
    sc = cases.get("taylor_green").make(nx=nx, perturb=0.2, seed=seed)
    rng = np.random.default_rng(seed)
    f = sc.fluid
    f.u = rng.standard_normal(len(f))
    f.v = rng.standard_normal(len(f))
    f.rho = 1.0 + 0.01 * rng.uniform(-1, 1, len(f))
    return sc


def test_linear_momentum_conserved_in_periodic_box():
    """Every pair term is antisymmetric: sum m u stays put to round-off after 50 steps with every
    option on (1e-13 of sum m |u| leaves room for round-off summed over particles and steps)."""
    sc = periodic_random_box()
    f = sc.fluid
    p0 = np.array([(f.m * f.u).sum(), (f.m * f.v).sum()])
    sim = Simulation(
        sc,
        "wcsph",
        tf=1.0,
        max_steps=50,
        alpha=0.5,
        beta=0.5,
        tensile_correction=True,
        delta=0.1,
        xsph=0.5,
    )
    sim.run()
    assert sim.step_count == 50
    p1 = np.array([(f.m * f.u).sum(), (f.m * f.v).sum()])
    scale = (f.m * np.hypot(f.u, f.v)).sum()
    assert np.abs(p1 - p0).max() < 1e-13 * scale
    assert np.abs(f.au * f.m).max() > 0  # the forces are not trivially zero


def test_linear_momentum_conserved_in_3d():
    """The 3D build of the same stage: a periodic cube of 8^3 perturbed particles, random u."""
    n, dx = 8, 1.0 / 8
    rng = np.random.default_rng(11)
    pts = np.mod(lattice([0.0] * 3, [1.0] * 3, dx) + 0.2 * dx * rng.uniform(-1, 1, (n**3, 3)), 1.0)
    vel = rng.standard_normal((n**3, 3))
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
        rho=1.0 + 0.01 * rng.uniform(-1, 1, n**3),
    )
    sc = Scene(
        "box3d",
        3,
        [0.0] * 3,
        [1.0] * 3,
        [True] * 3,
        dx,
        f,
        None,
        dict(rho0=1.0, nu=0.01, U=1.0, g=[0.0, 0.0, 0.0]),
    )
    mom = [(f.m * f[c]).sum() for c in "uvw"]
    sim = Simulation(
        sc, "wcsph", tf=1.0, max_steps=10, tensile_correction=True, delta=0.1, xsph=0.5
    )
    sim.run()
    scale = (f.m * np.sqrt(f.u**2 + f.v**2 + f.w**2)).sum()
    change = [abs((f.m * f[c]).sum() - m0) for c, m0 in zip("uvw", mom, strict=True)]
    assert max(change) < 1e-13 * scale
    assert np.abs(f.aw).max() > 0 and np.abs(f.arho).max() > 0


def tait_energy(f, P):
    """Kinetic plus internal energy, de/drho = p/rho^2 (e = 0 at rho0)."""
    B, g, r0 = P["B"], P["gamma"], P["rho0"]
    e = B / r0 * (((f.rho / r0) ** (g - 1) - 1) / (g - 1) + r0 / f.rho - 1)
    return 0.5 * (f.m * (f.u**2 + f.v**2)).sum() + (f.m * e).sum()


def test_energy_conserved_without_dissipation():
    """alpha = 0, no viscosity: continuity and Monaghan's momentum form are a consistent pair, so
    kinetic + Tait internal energy is conserved up to the time-step error, which is second order
    in dt; the bound on 100 steps of Taylor-Green nx = 25 is about twice the drift at the stable
    dt."""
    sc = cases.get("taylor_green").make(nx=25)
    sim = Simulation(sc, "wcsph", tf=1.0, max_steps=100, alpha=0.0, viscosity=False)
    e0 = tait_energy(sc.fluid, sim.params)
    sim.run()
    e1 = tait_energy(sc.fluid, sim.params)
    assert abs(e1 - e0) < 1e-4 * e0


# -- small runs against exact solutions --------------------------------------------------------
def test_taylor_green_decay():
    """nx = 25: the decay error is still small at t = 0.1; by t = 0.5 most of the peak speed is
    lost, and the vortex decays too fast rather than blowing up.

    WCSPH starts from p = Tait(rho0) = 0, not the exact pressure (pitfall 5), and the particles
    leave the lattice under the vortex strain; by t ~ 0.15 the disorder raises the density (and p)
    everywhere and turns kinetic energy into compression. EDAC without transport velocity does about
    as badly here; the bounds, a margin above this code's errors, document the method, not a
    target."""
    tg = cases.get("taylor_green")
    sc = tg.make(nx=25)
    sim = Simulation(sc, "wcsph", tf=0.1)
    sim.run()
    assert tg.errors(sc, sim.t)["decay"] < 0.05
    sim.tf = 0.5
    sim.run()
    err = tg.errors(sc, sim.t)
    assert err["decay"] < 0.65
    assert err["umax"] < err["umax_exact"]  # it decays too fast, it does not blow up


def test_poiseuille_steady_state():
    """nx = 10, 3 wall layers, t = 100: the max and RMS errors of u over u_max under bounds
    about 20 % above this code's, |v| at wall noise. EDAC gets the same error: it is the resolution of the
    viscous term and the walls (benchmarks/results/README.md, "Speed and accuracy against
    PySPH")."""
    c = cases.get("poiseuille")
    sc = c.make(nx=10, layers=3)
    sim = Simulation(sc, "wcsph", tf=100.0)
    sim.run()
    err = c.errors(sc, sim.t)
    assert err["linf"] < 0.025 and err["l2"] < 0.022
    assert err["vmax"] < 1e-4


def hydrostatic_box(nx=16, layers=3, H=1.0, g=1.0, rho0=1.0, c0=10.0, gamma=7.0, nu=0.01):
    """A square box of side H filled with fluid, walls on all four sides (corners included), gravity
    along -y. The fluid starts in its compressible hydrostatic state with p = 0 at y = H:
    (rho/rho0)^(gamma-1) = 1 + (gamma-1) g (H - y)/c0^2, i.e. p ~ rho0 g (H - y)."""
    dx = H / nx
    fl = lattice([0.0, 0.0], [H, H], dx)
    allp = lattice([-layers * dx] * 2, [H + layers * dx] * 2, dx)
    inside = (allp > 0).all(1) & (allp < H).all(1)
    wl = allp[~inside]
    rho = rho0 * (1 + (gamma - 1) * g * (H - fl[:, 1]) / c0**2) ** (1 / (gamma - 1))
    m = rho0 * dx * dx
    fluid = ParticleArray("fluid", dim=2, x=fl[:, 0], y=fl[:, 1], m=m, rho=rho)
    wall = ParticleArray("wall", dim=2, x=wl[:, 0], y=wl[:, 1], m=m, rho=rho0)
    return Scene(
        "hydrostatic",
        2,
        [-layers * dx] * 2,
        [H + layers * dx] * 2,
        [False, False],
        dx,
        fluid,
        wall,
        dict(rho0=rho0, nu=nu, U=np.sqrt(g * H), g=[0.0, -g], H=H),
    )


def test_hydrostatic_box_stays_at_rest():
    """nx = 16, t = 2 (20 acoustic crossings H/c0): max |p - rho0 g (H - y)| under 0.02 rho0 g H
    and its RMS under 0.01 (the compressible starting profile alone is nearly half that from the
    linear one), the fluid at rest and the bottom wall's Adami pressure within 2 % of rho0 g (H - y).
    The pressure bounds are 1.5 to 2 times this run's deviations."""
    sc = hydrostatic_box()
    H, g = sc.params["H"], 1.0
    sim = Simulation(sc, "wcsph", tf=2.0)
    sim.run()
    f = sc.fluid
    pe = g * (H - f.y)
    assert np.abs(f.p - pe).max() < 0.02 * g * H
    assert np.sqrt(np.mean((f.p - pe) ** 2)) < 0.01 * g * H
    assert np.hypot(f.u, f.v).max() < 1e-3 * np.sqrt(g * H)
    # the walls hold the Adami pressure and the density that goes with it
    np.testing.assert_allclose(sc.wall.rho, sim.scheme.eos_inverse(sc.wall.p), rtol=1e-14)
    # (bottom rows the kernel reaches; the outermost row is 3 dx = one support from the fluid)
    w = sc.wall
    bottom = (w.y < 0) & (w.y > -2 * sc.dx) & (w.x > 0.3) & (w.x < 0.7)
    np.testing.assert_allclose(w.p[bottom], g * (H - w.y[bottom]), rtol=0.02)


# -- a documented failure of the method: particle clumping without artificial viscosity ----------
def clumping(sc):
    """(min pair distance / dx, number of pairs closer than dx/2)."""
    pts = sc.fluid.positions()
    i, j = edacsph.find_pairs(pts, sc.dx, sc.lo, sc.hi, sc.periodic)
    d = pts[i] - pts[j]
    d -= np.round(d / (sc.hi - sc.lo)) * (sc.hi - sc.lo)
    r = np.sqrt((d * d).sum(1)) / sc.dx
    return float(r.min()), int((r < 0.5).sum())


def test_taylor_green_clumps_without_artificial_viscosity():
    """Taylor-Green nx = 25 at t = 0.3, every pair dx apart at the start: with alpha = 0 the
    particles clump (a pair closer than 0.3 dx, 30 or more pairs closer than dx/2), with the
    tensile correction they do not (no pair closer than 0.4 dx, at most 10 closer than dx/2). The
    bounds lie between the two runs' values with room on either side.

    The clumps form mostly where p > 0 (few of the close pairs sit at p < 0): the lattice is
    squeezed by the vortex strain and, undamped, particles pair up; the negative pressures of the
    vortex cores add to it. Artificial viscosity or Monaghan's artificial pressure prevents it."""
    tg = cases.get("taylor_green")
    found = {}
    for label, opts in (
        ("alpha0", dict(alpha=0.0)),
        ("tensile", dict(alpha=0.0, tensile_correction=True)),
    ):
        sc = tg.make(nx=25)
        Simulation(sc, "wcsph", tf=0.3, **opts).run()
        found[label] = clumping(sc)
    rmin, close = found["alpha0"]
    assert rmin < 0.3 and close >= 30
    rmin_t, close_t = found["tensile"]
    assert rmin_t > 0.4 and close_t <= 10


def test_clamped_wall_pressure_and_its_density():
    """With clamp_wall_pressure, a wall under fluid in tension keeps p_w = 0 and rho_w = rho0."""
    sc = hydrostatic_box(nx=8)
    sc.fluid.rho = 0.999  # fluid in tension: Adami extrapolates p_w < 0 near the top
    w = sc.wall
    Simulation(sc, "wcsph", tf=0.0)  # evaluates once
    assert w.p.min() < -0.1
    Simulation(sc, "wcsph", tf=0.0, clamp_wall_pressure=True)
    assert w.p.min() == 0.0
    np.testing.assert_allclose(w.rho[w.p == 0.0], 1.0, rtol=0, atol=1e-15)
