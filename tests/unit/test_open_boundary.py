"""Inlets and outlets: particle creation and removal, the mass balance, the inflow profile,
arrays resized under user-held views, exact restarts with changed particle counts."""

from __future__ import annotations

import gc
import math

import numpy as np
import pytest

from edacsph import Forces, ParticleArray, Simulation, cases
from edacsph.open_boundary import Inlet, Outlet, exact_sum, open_channel


def _run(scene, steps, scheme="edac-tv", **kw):
    sim = Simulation(scene, scheme, tf=1e9, max_steps=steps, **kw)
    sim.run()
    return sim


def test_mass_balance_exact_and_particles_exchanged():
    scene = open_channel(nx=8, length=1.0, U=1.0, nu=0.05)
    n0 = len(scene.fluid)
    m0 = exact_sum(scene.fluid.m)
    sim = _run(scene, 60)
    mb = sim.mass_balance()
    assert mb["n_in"] > 0 and mb["n_out"] > 0
    # created - removed = change held, exactly: counts, and masses in exact arithmetic
    assert mb["n_held"] - n0 == mb["n_in"] - mb["n_out"]
    bal = sim._balance
    assert exact_sum(scene.fluid.m) - m0 == bal.created - bal.removed
    assert mb["imbalance"] == 0.0
    assert sim.info.mass_balance == mb


def test_uniform_inflow_reproduced_in_plain_channel():
    scene = open_channel(nx=8, length=1.0, U=1.0, nu=0.05)
    _run(scene, 80)
    f = scene.fluid
    z = f["ob_zone"]
    # inlet particles carry the profile exactly; the fluid keeps the uniform stream
    assert np.all(f.u[z == 1] == 1.0) and np.all(f.v[z == 1] == 0.0)
    fluid = z == 0
    assert np.abs(f.u[fluid] - 1.0).max() < 0.03
    assert np.abs(f.v[fluid]).max() < 0.03


@pytest.mark.parametrize("scheme", ["edac", "edac-c"])
def test_parabolic_inflow_reproduced_between_plates(scheme):
    # plane Poiseuille at the inlet: the profile is a steady solution, and the fluid keeps it;
    # the inlet's particles keep it exactly (edac-c's shift leaves them alone)
    scene = open_channel(nx=10, length=1.0, U=1.0, nu=0.1, profile="parabolic", walls=True)
    _run(scene, 150, scheme=scheme)
    f = scene.fluid
    near = (f["ob_zone"] == 0) & (f.x < 0.3)
    ue = 1.0 - (2 * f.y[near] - 1.0) ** 2
    assert near.sum() > 20
    assert np.abs(f.u[near] - ue).max() < 0.05
    inl = f["ob_zone"] == 1
    assert np.allclose(f.u[inl], 1.0 - (2 * f.y[inl] - 1.0) ** 2, rtol=0, atol=1e-14)


def test_views_held_by_user_survive_resizing():
    scene = open_channel(nx=8, length=1.0, U=1.0, nu=0.05)
    x_view = scene.fluid.x
    n0 = len(x_view)
    sim = _run(scene, 60)
    assert sim.mass_balance()["n_in"] > 0
    # the old view still holds the old buffer (never freed): readable, its old length, finite
    # (the positions of the particles when the first exchange replaced the columns)
    gc.collect()
    assert len(x_view) == n0 and np.isfinite(x_view).all()
    assert (x_view >= scene.lo[0]).all() and (x_view <= scene.hi[0]).all()
    # and no longer aliases the array: writing into it changes nothing the run holds
    now = scene.fluid.x.copy()
    x_view[:] = 1e9
    assert np.array_equal(scene.fluid.x, now)
    assert len(scene.fluid.x) == len(scene.fluid)
    # and ParticleArray.take itself: keep, drop, repeat; old views stay valid
    pa = ParticleArray("a", x=[0.0, 1.0, 2.0], y=[0.0, 0.0, 0.0], m=1.0)
    old = pa.x
    pa.take([2, 0, 0])
    assert list(pa.x) == [2.0, 0.0, 0.0] and list(old) == [0.0, 1.0, 2.0]
    with pytest.raises(ValueError, match="row 3 is out of range for 3 particles"):
        pa.take([3])
    with pytest.raises(ValueError, match="out of range"):  # the core checks too
        pa.core.take(np.array([-1], dtype=np.int64))


def test_full_rebuild_after_exchange():
    scene = open_channel(nx=8, length=1.0, U=1.0, nu=0.05)
    sim = _run(scene, 1)
    while not sim.system.fluid_changed:  # run until an exchange leaves the lists void
        sim.max_steps += 1
        sim.run()
    sim.system.update_neighbors(False)
    assert not sim.system.fluid_changed
    off, _ = sim.system.neighbor_lists()["fluid-fluid"]
    assert len(off) == len(scene.fluid) + 1


@pytest.mark.parametrize("scheme", ["edac-tv", "edac", "edac-c"])
def test_restart_exact_with_changed_counts(tmp_path, scheme):
    def scene():
        return open_channel(nx=8, length=1.0, U=1.0, nu=0.1, profile="parabolic", walls=True)

    # the first step at which the particle count differs from the start's
    probe = scene()
    n0 = len(probe.fluid)
    sim = Simulation(probe, scheme, tf=1e9, max_steps=0)
    k = 0
    while len(probe.fluid) == n0:
        k += 1
        assert k < 300
        sim.max_steps = k
        sim.run()
    full = scene()
    ref = Simulation(full, scheme, tf=1e9, max_steps=k + 40)
    ref.run()
    a = scene()
    s1 = Simulation(a, scheme, tf=1e9, max_steps=k, output_dir=tmp_path, pfreq=1000)
    s1.run()
    assert len(a.fluid) != n0  # the checkpoint holds a changed count
    s2 = Simulation.restart(s1.info.checkpoints[-1], tf=1e9, max_steps=k + 40)
    s2.run()
    mid, end = s1.mass_balance(), s2.mass_balance()
    assert end["n_in"] > mid["n_in"]  # particles entered after the restart
    b = s2.scene.fluid
    assert len(b) == len(full.fluid)
    for prop in ("x", "y", "u", "v", "p", "ob_zone"):
        assert np.array_equal(b[prop], full.fluid[prop]), prop
    assert end == ref.mass_balance()
    assert (tmp_path / "mass_balance.csv").exists()


def test_cylinder_case_builds_and_runs():
    case = cases.get("cylinder")
    scene = case.make(nx=6, re=20.0, upstream=2.0, downstream=3.0, blockage=0.25)
    for k in ("D", "U", "nu"):
        assert k in scene.params
    assert scene.params["nu"] == pytest.approx(scene.params["U"] * scene.params["D"] / 20.0)
    assert scene.params["blockage"] == pytest.approx(0.25)
    assert case.default_scheme == "edac-tv"
    sim = Simulation(scene, case.default_scheme, tf=1e9, max_steps=5)
    sim.run()
    errs = case.errors(scene, sim.t)
    assert "recirculation" in errs
    # no fluid particle inside the cylinder
    assert (np.hypot(scene.fluid.x, scene.fluid.y) > 0.5 * scene.params["D"]).all()


def test_cylinder_kick_turns_the_cylinder_and_stops():
    """``kick`` T: angular velocity (U/D) sin(pi t/T) for t < T, then rest; 2T/pi turned in all
    (D = U = 1), the ring still on its circle; no kick, no motion."""
    case = cases.get("cylinder")
    assert case.make(nx=4, re=20.0, upstream=3.0, downstream=4.0).bodies["cylinder"].kind == (
        "fixed"
    )
    T = 0.04
    scene = case.make(nx=4, re=100.0, upstream=3.0, downstream=4.0, kick=T)
    body = scene.body("cylinder")
    r0 = np.hypot(body.x, body.y).copy()
    sim = Simulation(scene, "edac-tv", tf=0.5 * T, quiet=True)
    sim.run()
    w = math.sin(math.pi * sim.t / T)  # omega at the time reached, U/D = 1
    speed = np.hypot(body.u, body.v)
    assert speed == pytest.approx(w * r0, rel=1e-9)
    assert np.allclose(body.x * body.v - body.y * body.u, w * r0**2)  # counter-clockwise
    sim.tf = 2 * T
    sim.run()
    b = scene.bodies["cylinder"]
    assert b.angle == pytest.approx(2 * T / math.pi, rel=1e-12)
    assert np.all(body.u == 0.0) and np.all(body.v == 0.0)
    assert np.hypot(body.x, body.y) == pytest.approx(r0, rel=1e-12)
    with pytest.raises(ValueError, match="kick"):
        case.make(nx=4, kick=-1.0)


def test_forces_on_steps_that_exchange_particles_are_that_steps():
    """A force sample belongs to the step it is taken at, also when the inlet or the outlet
    created or removed particles in it (the step's captured forces are reduced before that
    change voids the lists they were captured on): no sample repeats the one before it."""
    case = cases.get("cylinder")
    scene = case.make(nx=4, re=20.0, upstream=3.0, downstream=4.0)
    forces = Forces(every=1, bodies="cylinder")
    sim = Simulation(
        scene, "edac-tv", tf=1e9, max_steps=200, writers=[forces], quiet=True,
        **case.scheme_options("edac-tv"),
    )  # fmt: skip
    sim.run()
    assert sim.mass_balance()["n_out"] > 50  # the outlet removed particles on many steps
    cd = np.asarray(forces.table()["cylinder_cd"])[1:]
    assert len(cd) == 200 and np.all(np.isfinite(cd))
    assert int((np.diff(cd) == 0).sum()) == 0


def test_forces_that_cannot_be_reduced_stop_the_run():
    """A step whose captured forces the core cannot reduce (their lists voided first) is an
    error, not a sample of an earlier step's forces."""

    class Refusing:  # the run's system, except that no capture can be reduced
        def __init__(self, system):
            self._system = system

        def __getattr__(self, name):
            return getattr(self._system, name)

        def reduce_wall_forces(self):
            return False

    case = cases.get("cylinder")
    scene = case.make(nx=4, re=20.0, upstream=3.0, downstream=4.0)
    forces = Forces(every=2, bodies="cylinder")
    sim = Simulation(scene, "edac-tv", tf=1e9, max_steps=4, writers=[forces], quiet=True)
    sim.system = Refusing(sim.system)
    with pytest.raises(
        RuntimeError, match="step 2: the wall forces captured in the step could not"
    ):
        sim.run()


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: Inlet(face=float("nan"), U=1.0), "inlet: face must be a finite number"),
        (lambda: Inlet(face=0.0, U=1.0, profile="cubic"), "profile must be one of"),
        (lambda: Inlet(face=0.0, U=1.0, layers=0), "layers must be a positive integer"),
        (lambda: Inlet(face=0.0, U=-1.0), "U must be >= 0"),
        (lambda: Outlet(face=0.0, treatment="absorbing"), "treatment must be one of"),
        (lambda: Outlet(face=0.0, direction=2), "direction must be"),
    ],
)
def test_bad_zone_settings(make, match):
    with pytest.raises(ValueError, match=match):
        make()


def test_bad_zone_against_scene():
    scene = open_channel(nx=8, length=1.0)
    scene.open_boundaries = [Inlet(face=0.0, U=1.0, layers=1)]
    with pytest.raises(ValueError, match="thinner than the kernel support"):
        Simulation(scene, "edac-tv", tf=0.1)
    scene = open_channel(nx=8, length=1.0)
    scene.open_boundaries = [Outlet(face=1.5, layers=6)]
    with pytest.raises(ValueError, match="is not inside the box"):
        Simulation(scene, "edac-tv", tf=0.1)
    scene = open_channel(nx=8, length=1.0)
    with pytest.raises(ValueError, match="cannot run inlets and outlets"):
        Simulation(scene, "wcsph", tf=0.1)


def test_api_snippet_runs(capsys):
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "docs" / "api.md").read_text()
    section = text.split("## Inlets and outlets", 1)[1]
    code = section.split("```python\n", 1)[1].split("```", 1)[0]
    exec(compile(code, "docs/api.md", "exec"), {})
    out = capsys.readouterr().out.split()
    assert out[-1] == "0.0"  # the imbalance the snippet prints


def test_same_bits_on_one_and_two_threads():
    import edacsph

    out = []
    for threads in (1, 2):
        edacsph.set_threads(threads)
        try:
            scene = open_channel(nx=8, length=1.0, U=1.0, nu=0.1, profile="parabolic", walls=True)
            _run(scene, 60)
            out.append({k: scene.fluid[k].copy() for k in ("x", "y", "u", "v", "p", "ob_zone")})
        finally:
            edacsph.set_threads(2)  # as tests/unit/test_determinism.py leaves it
    for k in out[0]:
        assert np.array_equal(out[0][k], out[1][k]), k


def test_hybrid_outlet_reflects_less_than_frozen():
    # benchmarks/outlet_reflection.py at a coarse spacing: a pulse leaves through each outlet
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "benchmarks" / "outlet_reflection.py"
    spec = importlib.util.spec_from_file_location("outlet_reflection", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    ratio = {}
    for treatment in ("frozen", "hybrid"):
        t, p1, mb = mod.probe_series(treatment, True, 0.04, 8, 2.0, "edac-tv", 10.0)
        _, p0, _ = mod.probe_series(treatment, False, 0.04, 8, 2.0, "edac-tv", 10.0)
        inc, refl = mod.peaks(t, p1 - p0, 2.0, 10.0)
        ratio[treatment] = refl / inc
        assert mb["imbalance"] == 0.0
    assert ratio["hybrid"] < 0.1 * ratio["frozen"]
    assert ratio["hybrid"] < 0.05
