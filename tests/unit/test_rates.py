"""The C++ stages against a direct NumPy evaluation of the formulas in cpp/core/equations/, pair
by pair from the system's own neighbour lists; and determinism of whole runs.

The stages evaluate each formula in vectorised loops with reciprocals and per-particle factors,
so they agree with this reference to round-off, not bitwise; sums are compared with a tolerance
relative to the sum of the magnitudes of their terms."""

from __future__ import annotations

import numpy as np
import pytest

import edacsph
from edacsph import _core, cases

AX = ("x", "y", "z")
VEL = ("u", "v", "w")


def rows(offsets, indices):
    """(i, j) of every entry of a CSR list."""
    counts = np.diff(offsets)
    return np.repeat(np.arange(len(counts)), counts), indices.astype(np.int64)


def separation(sim, dst, src, i, j):
    sc = sim.scene
    d = np.stack([dst[AX[a]][i] - src[AX[a]][j] for a in range(sc.dim)], axis=1)
    for a in range(sc.dim):
        if sc.periodic[a]:
            L = sc.hi[a] - sc.lo[a]
            d[:, a] = np.where(d[:, a] > 0.5 * L, d[:, a] - L, d[:, a])
            d[:, a] = np.where(d[:, a] < -0.5 * L, d[:, a] + L, d[:, a])
    return d


def pair_geometry(sim, nl, key, src):
    """Every (i, j) entry of list ``key`` (self pairs dropped), with x_ij, r^2, grad_i W and
    F_ij = x_ij . grad_i W."""
    f, h, kern = sim.scene.fluid, sim.params["h"], sim.scheme.kernel
    i, j = rows(*nl[key])
    if key == "fluid-fluid":
        keep = i != j
        i, j = i[keep], j[keep]
    xij = separation(sim, f, src, i, j)
    r = np.linalg.norm(xij, axis=1)
    r2 = np.sum(xij * xij, axis=1)
    Fr = np.where(r < 1e-12 * h, 0.0, kern.dwdr(r, h) / np.where(r > 0, r, 1.0))
    return i, j, xij, r2, Fr[:, None] * xij, Fr * r2


def row_sum(i, terms, n):
    """Per-destination sums of terms (first axis = entries), and of their magnitudes."""
    out = np.zeros((n,) + terms.shape[1:])
    mag = np.zeros_like(out)
    np.add.at(out, i, terms)
    np.add.at(mag, i, np.abs(terms))
    return out, mag


def check(actual, ref, mag, what, rtol=1e-12):
    bad = np.abs(actual - ref) > rtol * mag + 1e-300
    assert not bad.any(), (
        f"{what}: {bad.sum()} values differ, worst {np.max(np.abs(actual - ref) / (mag + 1e-300))}"
    )


def scene(case, **kw):
    if case == "taylor_green":
        return cases.get(case).make(nx=16, perturb=0.2, **kw)
    return cases.get(case).make(nx=10, **kw)


def randomise(sim, seed=7):
    """Arbitrary smooth-ish state so that every term is exercised."""
    rng = np.random.default_rng(seed)
    f = sim.scene.fluid
    n = len(f)
    for name in ("u", "v", "uhat", "vhat", "p", "pavg"):
        if name in f:
            f[name] = f[name] + rng.uniform(-0.5, 0.5, n)
    f["rho"] = f["rho"] * rng.uniform(0.9, 1.1, n)
    f["m"] = f["m"] * rng.uniform(0.9, 1.1, n)
    if sim.scene.wall is not None and len(sim.scene.wall):
        w = sim.scene.wall
        w["p"] = rng.uniform(0.0, 1.0, len(w))
        if "sigma" in w:
            w["sigma"] = w["sigma"] * rng.uniform(0.9, 1.1, len(w))
        for c in ("ug", "vg"):
            w[c] = rng.uniform(-0.2, 0.2, len(w))


@pytest.mark.parametrize(
    "case,kernel", [("taylor_green", "quintic"), ("poiseuille", "cubic"), ("couette", "wendland2")]
)
def test_number_density_and_average_pressure(case, kernel):
    sim = edacsph.Simulation(scene(case), "edac-tv", tf=1.0, kernel=kernel)
    randomise(sim)
    s = sim.system
    s.number_density(True)
    s.average_pressure()
    sc, f = sim.scene, sim.scene.fluid
    h = sim.params["h"]
    kern = sim.scheme.kernel
    nl = s.neighbor_lists()
    n = len(f)
    wall = sc.wall if sc.wall is not None and len(sc.wall) else None
    sig, mag = np.zeros(n), np.zeros(n)
    psum, cnt = np.zeros(n), np.zeros(n)
    for key, src in (("fluid-fluid", f), ("fluid-wall", wall)):
        if src is None:
            continue
        i, j = rows(*nl[key])
        r = np.linalg.norm(separation(sim, f, src, i, j), axis=1)
        a, b = row_sum(i, kern.value(r, h), n)
        sig += a
        mag += b
        np.add.at(psum, i, src["p"][j])
        np.add.at(cnt, i, 1.0)
    check(f["sigma"], sig, mag, "sigma")
    np.testing.assert_array_equal(f["rho"], f["m"] * f["sigma"])
    np.testing.assert_allclose(
        f["pavg"], np.where(cnt > 0, psum / np.maximum(cnt, 1), 0.0), rtol=1e-12, atol=1e-14
    )


def tv_reference(sim):
    """tv_rates by the formulas of equations/*.hpp, pair by pair."""
    P, sc, f = sim.params, sim.scene, sim.scene.fluid
    dim, n = sc.dim, len(sim.scene.fluid)
    c2, nu, nue, eta2, pb = P["c0"] ** 2, P["nu"], P["nu_edac"], P["eta2"], P["pb"]
    nl = sim.system.neighbor_lists()
    wall = sc.wall if sc.wall is not None and len(sc.wall) else None
    acc, accm = np.zeros((n, dim)), np.zeros((n, dim))
    ah, ahm = np.zeros((n, dim)), np.zeros((n, dim))
    dp, dpm = np.zeros(n), np.zeros(n)
    uf = np.stack([f[VEL[a]] for a in range(dim)], 1)
    uhf = np.stack([f[("uhat", "vhat", "what")[a]] for a in range(dim)], 1)
    A = f["rho"][:, None, None] * uf[:, :, None] * (uhf - uf)[:, None, :]
    for key, src in (("fluid-fluid", f), ("fluid-wall", wall)):
        if src is None:
            continue
        i, j, xij, r2, gW, Fij = pair_geometry(sim, nl, key, src)
        mi, rhoi, pi, Vi = f["m"][i], f["rho"][i], f["p"][i], 1.0 / f["sigma"][i]
        mj, rhoj, pj, Vj = src["m"][j], src["rho"][j], src["p"][j], 1.0 / src["sigma"][j]
        pa = f["pavg"][i]
        X = Vi**2 + Vj**2
        ui = uf[i]
        uj = np.stack([src[VEL[a]][j] for a in range(dim)], 1)
        uv = uj if src is f else np.stack([src[("ug", "vg", "wg")[a]][j] for a in range(dim)], 1)
        sp = -X * (rhoj * (pi - pa) + rhoi * (pj - pa)) / (rhoi + rhoj) / mi
        mui, muj = rhoi * nu, rhoj * nu
        sv = X * (2 * mui * muj / (mui + muj)) * Fij / (mi * (r2 + eta2))
        terms_a = [sp[:, None] * gW, sv[:, None] * (ui - uv)]
        if src is f:
            terms_a.append((X / mi * 0.5)[:, None] * np.einsum("kab,kb->ka", A[i] + A[j], gW))
        for t in terms_a:
            a_, b_ = row_sum(i, t, n)
            acc += a_
            accm += b_
        a_, b_ = row_sum(i, (-pb * X / mi)[:, None] * gW, n)
        ah += a_
        ahm += b_
        div = rhoi / rhoj * c2 * mj * np.sum((ui - uj) * gW, axis=1)
        diff = X / mi * (2 * nue * rhoi * rhoj / (rhoi + rhoj)) * (pi - pj) * Fij / (r2 + eta2)
        for t in (div, diff):
            a_, b_ = row_sum(i, t, n)
            dp += a_
            dpm += b_
    acc += np.asarray(P["g"])[None, :]
    return (acc, accm), (ah, ahm), (dp, dpm)


@pytest.mark.parametrize(
    "case,kernel", [("taylor_green", "quintic"), ("poiseuille", "cubic"), ("couette", "wendland2")]
)
def test_number_density_summed_during_the_neighbour_build(case, kernel):
    """update_neighbors(.., fluid_density=True) sums the fluid-fluid kernel weights while building
    the list; the next number_density adds the walls to them. Same sums as the separate pass (to
    round-off: the distances come from the build's own difference), and only once: a second
    number_density call sums over the list again."""
    sim = edacsph.Simulation(scene(case), "edac-tv", tf=1.0, kernel=kernel)
    s, f = sim.system, sim.scene.fluid
    s.update_neighbors(False)
    s.number_density(True)
    separate = f["sigma"].copy()
    s.update_neighbors(False, True)
    f["sigma"] = np.zeros(len(f))
    s.number_density(True)
    np.testing.assert_allclose(f["sigma"], separate, rtol=1e-14, atol=0)
    np.testing.assert_array_equal(f["rho"], f["m"] * f["sigma"])
    # used once: move the fluid (keeping the lists) and the next call sums at the new positions,
    # as does every call after it, bitwise alike
    # along x: periodic in every case
    f["x"] = f["x"] + 1e-3 * sim.scene.dx * np.sin(np.arange(len(f)))
    s.number_density(True)
    moved = f["sigma"].copy()
    assert np.abs(moved - separate).max() > 1e-9 * np.abs(separate).max()
    f["sigma"] = np.zeros(len(f))
    s.number_density(True)
    np.testing.assert_array_equal(moved, f["sigma"])


@pytest.mark.parametrize(
    "case,kernel", [("taylor_green", "quintic"), ("poiseuille", "cubic"), ("couette", "wendland4")]
)
def test_tv_rates(case, kernel):
    sim = edacsph.Simulation(scene(case), "edac-tv", tf=1.0, kernel=kernel)
    s, P = sim.system, sim.params
    s.number_density(True)
    randomise(sim)
    s.wall_bc(P["g"], False)
    s.tv_rates(sim.scheme.rate_params())
    f = sim.scene.fluid
    # tv_rates finds p_avg itself (randomise left noise in pavg): the same bits as the separate
    # average_pressure stage, which is checked against NumPy above
    found = f["pavg"].copy()
    s.average_pressure()
    np.testing.assert_array_equal(found, f["pavg"])
    (acc, accm), (ah, ahm), (dp, dpm) = tv_reference(sim)
    for a in range(sim.scene.dim):
        check(f[("au", "av")[a]], acc[:, a], accm[:, a], f"a{a}")
        check(f[("auhat", "avhat")[a]], ah[:, a], ahm[:, a], f"ahat{a}")
    check(f["ap"], dp, dpm, "ap")


def wall_reference(sim, clamp):
    sc, f, w = sim.scene, sim.scene.fluid, sim.scene.wall
    h, dim, nw = sim.params["h"], sc.dim, len(sim.scene.wall)
    i, j = rows(*sim.system.neighbor_lists()["wall-fluid"])
    xwf = separation(sim, w, f, i, j)
    W = sim.scheme.kernel.value(np.linalg.norm(xwf, axis=1), h)
    sw, _ = row_sum(i, W, nw)
    spw, _ = row_sum(i, f["p"][j] * W, nw)
    rx, _ = row_sum(i, (f["rho"][j] * W)[:, None] * xwf, nw)
    uu, _ = row_sum(i, W[:, None] * np.stack([f[VEL[a]][j] for a in range(dim)], 1), nw)
    g = np.asarray(sim.params["g"])
    full = sw > 1e-14
    p = np.where(full, (spw + rx @ g) / np.where(full, sw, 1.0), 0.0)
    if clamp:
        p = np.maximum(p, 0.0)
    mean = np.where(full[:, None], uu / np.where(full, sw, 1.0)[:, None], 0.0)
    uw = np.stack([w[VEL[a]] for a in range(dim)], 1)
    return p, 2 * uw - mean


@pytest.mark.parametrize("clamp", [False, True])
@pytest.mark.parametrize("case", ["poiseuille", "couette"])
def test_wall_bc(case, clamp):
    sim = edacsph.Simulation(scene(case), "edac", tf=1.0)
    randomise(sim)
    sim.scene.fluid["p"] = sim.scene.fluid["p"] - 0.3  # some negative wall pressures to clamp
    sim.system.wall_bc(sim.params["g"], clamp)
    p, ug = wall_reference(sim, clamp)
    w = sim.scene.wall
    np.testing.assert_allclose(w["p"], p, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(np.stack([w["ug"], w["vg"]], 1), ug, rtol=1e-12, atol=1e-12)


def edac_reference(sim, journal, av_alpha=0.0, pushes_only=False):
    P, sc, f = sim.params, sim.scene, sim.scene.fluid
    dim, n, h = sc.dim, len(f), P["h"]
    c2, nu, nue, eta2 = P["c0"] ** 2, P["nu"], P["nu_edac"], P["eta2"]
    nl = sim.system.neighbor_lists()
    wall = sc.wall if sc.wall is not None and len(sc.wall) else None
    acc, accm = np.zeros((n, dim)), np.zeros((n, dim))
    dp, dpm = np.zeros(n), np.zeros(n)
    uf = np.stack([f[VEL[a]] for a in range(dim)], 1)
    for key, src in (("fluid-fluid", f), ("fluid-wall", wall)):
        if src is None:
            continue
        i, j, xij, r2, gW, Fij = pair_geometry(sim, nl, key, src)
        mi, rhoi, pi = f["m"][i], f["rho"][i], f["p"][i]
        mj, rhoj, pj = src["m"][j], src["rho"][j], src["p"][j]
        # a wall never pulls the fluid: its own negative pressure counts as zero in the gradient
        pgrad = np.maximum(pi, 0.0) if pushes_only and src is not f else pi
        ui = uf[i]
        uj = np.stack([src[VEL[a]][j] for a in range(dim)], 1)
        uv = uj if src is f else np.stack([src[("ug", "vg", "wg")[a]][j] for a in range(dim)], 1)
        if journal:
            Vi, Vj = 1.0 / f["sigma"][i], 1.0 / src["sigma"][j]
            X = Vi**2 + Vj**2
            sp = -X * (rhoj * pgrad + rhoi * pj) / (rhoi + rhoj) / mi
            sv = (
                X * (2 * rhoi * nu * rhoj * nu / (rhoi * nu + rhoj * nu)) * Fij / (mi * (r2 + eta2))
            )
            diff = X / mi * (2 * nue * rhoi * rhoj / (rhoi + rhoj)) * (pi - pj) * Fij / (r2 + eta2)
        else:
            sp = -mj * (pgrad / rhoi**2 + pj / rhoj**2)
            sv = mj * (rhoi * nu + rhoj * nu) / (rhoi * rhoj) * Fij / (r2 + eta2)
            diff = 2 * mj / rhoj * nue * (pi - pj) * Fij / (r2 + eta2)
        # Monaghan artificial viscosity with the prescribed wall velocity, approaching pairs only
        uxij = np.sum((ui - uj) * xij, axis=1)
        mu = h * uxij / (r2 + eta2)
        pi_ij = np.where(uxij < 0, -av_alpha * P["c0"] * mu / (0.5 * (rhoi + rhoj)), 0.0)
        sp = sp - mj * pi_ij
        for t in (sp[:, None] * gW, sv[:, None] * (ui - uv)):
            a_, b_ = row_sum(i, t, n)
            acc += a_
            accm += b_
        div = rhoi / rhoj * c2 * mj * np.sum((ui - uj) * gW, axis=1)
        for t in (div, diff):
            a_, b_ = row_sum(i, t, n)
            dp += a_
            dpm += b_
    acc += np.asarray(P["g"])[None, :]
    return (acc, accm), (dp, dpm)


@pytest.mark.parametrize("form", ["journal", "seed"])
@pytest.mark.parametrize(
    "case,kernel,av_alpha,pushes_only",
    [
        ("taylor_green", "quintic", 0.0, False),
        ("poiseuille", "wendland2", 0.0, False),
        ("taylor_green", "cubic", 0.3, False),
        ("poiseuille", "quintic", 0.2, True),
    ],
)
def test_edac_rates(case, kernel, form, av_alpha, pushes_only):
    sim = edacsph.Simulation(scene(case), "edac", tf=1.0, kernel=kernel, form=form)
    s, P = sim.system, sim.params
    journal = form == "journal"
    if journal:
        s.number_density(True)
    randomise(sim)
    s.wall_bc(P["g"], False)
    if pushes_only:  # negative fluid pressures next to the walls
        sim.scene.fluid["p"] = sim.scene.fluid["p"] - 0.3
    params = sim.scheme.rate_params()
    params.alpha_av, params.wall_pushes_only = av_alpha, pushes_only
    _core.edac_rates(s, params)  # the free-function spelling of s.edac_rates(params)
    (acc, accm), (dp, dpm) = edac_reference(sim, journal, av_alpha, pushes_only)
    f = sim.scene.fluid
    for a in range(sim.scene.dim):
        check(f[("au", "av")[a]], acc[:, a], accm[:, a], f"a{a}")
    check(f["ap"], dp, dpm, "ap")


def run_state(case, scheme, threads, steps=30, **kw):
    edacsph.set_threads(threads)
    try:
        sc = scene(case)
        sim = edacsph.Simulation(sc, scheme, tf=1e9, max_steps=steps, reorder_every=10, **kw)
        sim.run()
        return {f"{a}/{p}": np.array(pa[p]) for a, pa in sc.arrays().items() for p in pa.properties}
    finally:
        edacsph.set_threads(2)


@pytest.mark.parametrize(
    "case,scheme", [("taylor_green", "edac-tv"), ("poiseuille", "edac-tv"), ("couette", "edac")]
)
def test_runs_bitwise_identical_for_any_thread_count(case, scheme):
    one = run_state(case, scheme, 1)
    two = run_state(case, scheme, 2)
    again = run_state(case, scheme, 2)
    assert one.keys() == two.keys()
    for k in one:
        np.testing.assert_array_equal(one[k], two[k], err_msg=k)
        np.testing.assert_array_equal(two[k], again[k], err_msg=k)
