"""Named wall/body arrays, the forces of the fluid on them, prescribed and free motion."""

from __future__ import annotations

import math

import numpy as np
import pytest

from edacsph import ParticleArray, Simulation, cases, lattice, set_threads
from edacsph.bodies import FreeBody, Motion
from edacsph.forces import Forces, read_forces
from edacsph.io.hdf5 import read_snapshot


def tank(nx: int = 10, **kw):
    """The hydrostatic tank (W = 1, H = 0.5, g = 1) with its bottom named ``bottom``."""
    scene = cases.get("hydrostatic_tank").make(nx=nx, **kw)
    scene.name_walls("bottom", lambda x: x[:, 1] < 0)
    return scene


def box_array(lo, hi, dx, rho0=1.0, name="box"):
    pts = lattice(lo, hi, dx)
    return ParticleArray(name, x=pts[:, 0], y=pts[:, 1], m=rho0 * dx * dx, rho=rho0)


def test_named_walls_keep_every_particle_and_get_their_group(tmp_path):
    scene = cases.get("hydrostatic_tank").make(nx=10)
    n = len(scene.wall)
    pos = scene.wall.positions()
    view = scene.name_walls("bottom", lambda x: x[:, 1] < 0)
    assert len(scene.wall) == n and scene.n_static_walls() + len(view) == n
    assert (view.y < 0).all() and (scene.body("wall").y >= 0).all()
    key = lambda p: sorted(map(tuple, np.round(p, 12)))  # noqa: E731
    assert key(scene.wall.positions()) == key(pos)
    sim = Simulation(scene, "edac", tf=0.0, output_dir=tmp_path)
    sim.run()
    snap = read_snapshot(sim.info.snapshots[0])
    assert set(snap["arrays"]) == {"fluid", "wall", "bottom"}
    assert len(snap["arrays"]["bottom"]["x"]) == len(view)
    assert snap["bodies"]["bottom"]["kind"] == "fixed"
    xmf = (tmp_path / "hydrostatic_tank.xmf").read_text()
    assert 'Name="bottom"' in xmf


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda s, a: s.add_body("fluid", a), "reserved"),
        (lambda s, a: s.add_body("2box", a), "must be a word"),
        (lambda s, a: (s.add_body("box", a), s.add_body("box", a)), "already used"),
        (lambda s, a: s.body("nope"), "no body named 'nope'"),
        (lambda s, a: s.add_body("box", a, motion=lambda t: t), "motion must be None"),
        (lambda s, a: s.name_walls("b", np.ones(3, dtype=bool)), "the mask must be"),
    ],
)
def test_body_errors_are_one_line(call, message):
    scene = tank()
    arr = box_array((0.4, 0.7), (0.6, 0.8), 0.1)
    with pytest.raises(ValueError, match=message):
        call(scene, arr)


def test_motion_returning_a_wrong_shape_is_refused():
    scene = tank()
    scene.add_body("box", box_array((0.4, 0.7), (0.6, 0.8), 0.1), motion=Motion(lambda t: 1.0))
    with pytest.raises(ValueError, match=r"translation\(0\) must return 2 finite numbers"):
        Simulation(scene, "edac", tf=0.1)


def test_forces_obey_newtons_third_law():
    """Every evaluation: the forces on all walls are minus the walls' forces on the fluid,
    sum_i m_i (a_i - g) (the fluid-fluid terms of EDAC cancel in pairs)."""
    scene = tank()
    forces = Forces(every=1, bodies=["wall", "bottom"])
    sim = Simulation(scene, "edac", tf=1.0, max_steps=20, writers=[forces])
    sim.run()
    f = scene.fluid
    g = scene.g
    on_fluid = np.array([np.sum(f.m * (f.au - g[0])), np.sum(f.m * (f.av - g[1]))])
    tab = forces.table()
    on_walls = np.array(
        [tab["wall_fx"][-1] + tab["bottom_fx"][-1], tab["wall_fy"][-1] + tab["bottom_fy"][-1]]
    )
    weight = float(np.sum(f.m)) * abs(g[1])
    assert np.abs(on_walls + on_fluid).max() < 1e-10 * weight
    # the parts add up to the total
    for c in ("x", "y"):
        tot = tab[f"bottom_f{c}"]
        assert np.allclose(tab[f"bottom_fp{c}"] + tab[f"bottom_fv{c}"], tot, rtol=0, atol=1e-12)


def test_tank_bottom_carries_the_weight():
    """The hydrostatic tank, nx = 10, t in [1.5, 2]: the mean vertical force on the bottom
    within 3 % of the fluid's weight, the side walls' within 3 % of it (friction only); the side
    walls' thrusts cancel and are within 10 % of rho g H^2 / 2 = 0.125. The bottom's bound is far
    above its error at this resolution; the side thrust falls short of rho g H^2 / 2 by most of
    its 10 % at nx = 10 and by less at nx = 20 (benchmarks/results/README.md, "Forces on walls
    and bodies")."""
    scene = tank()
    scene.name_walls("left", lambda x: x[:, 0] < 0.5)
    forces = Forces(every=5, bodies=["bottom", "left", "wall"])
    sim = Simulation(scene, "edac", tf=2.0, writers=[forces])
    sim.run()
    tab = forces.table()
    late = tab["t"] >= 1.5
    weight = float(np.sum(scene.fluid.m)) * 1.0
    assert abs(np.mean(tab["bottom_fy"][late]) + weight) < 0.03 * weight
    assert abs(np.mean(tab["left_fy"][late] + tab["wall_fy"][late])) < 0.03 * weight
    # the side walls hold the hydrostatic thrust rho g H^2 / 2 = 0.125, in opposite directions
    left, right = np.mean(tab["left_fx"][late]), np.mean(tab["wall_fx"][late])
    assert left < 0 < right
    assert abs(left + right) < 0.05 * abs(left)
    assert abs(right - 0.125) < 0.1 * 0.125


def test_fluid_inside_a_body_is_refused_naming_it():
    scene = tank()
    scene.add_body("box", box_array((0.4, 0.2), (0.6, 0.3), 0.1))
    with pytest.raises(ValueError, match="is inside body box"):
        Simulation(scene, "edac", tf=0.1)


def test_forces_csv_and_coefficients(tmp_path):
    scene = tank()
    scene.remove_fluid(lambda x: (abs(x[:, 0] - 0.5) < 0.1) & (abs(x[:, 1] - 0.25) < 0.05))
    scene.add_body("box", box_array((0.4, 0.2), (0.6, 0.3), 0.1), ref_velocity=2.0, ref_length=0.2)
    sim = Simulation(
        scene, "edac", tf=1.0, max_steps=6, output_dir=tmp_path, writers=[Forces(3, bodies="box")]
    )
    sim.run()
    tab = read_forces(tmp_path)
    assert list(tab)[:4] == ["t", "box_fx", "box_fy", "box_fpx"]
    assert "box_mz" in tab and "box_cd" in tab and "box_cl" in tab
    assert len(tab["t"]) == 3  # t = 0, steps 3 and 6
    assert np.allclose(tab["box_cd"], tab["box_fx"] / (0.5 * 1.0 * 4.0 * 0.2))
    assert (tmp_path / "forces.h5").exists()


def test_forces_are_the_same_for_one_and_two_threads():
    out = []
    for n in (1, 2):
        set_threads(n)
        scene = tank()
        forces = Forces(every=2)
        Simulation(scene, "edac", tf=1.0, max_steps=10, writers=[forces]).run()
        out.append(np.array(forces.rows))
    set_threads(1)
    assert np.array_equal(out[0], out[1])


def test_forces_do_not_change_the_run():
    runs = []
    for writers in ([], [Forces(every=3)]):
        scene = tank()
        Simulation(scene, "edac", tf=1.0, max_steps=10, writers=writers).run()
        runs.append(scene.fluid.positions())
    assert np.array_equal(runs[0], runs[1])


def test_prescribed_motion_puts_the_body_where_the_function_says():
    """A paddle oscillating along x and turning: at every sample it is at
    c + R(theta(t)) (X - c) + d(t), its particles moving with d' + theta' e_z x r."""
    scene = tank()
    paddle = box_array((0.3, 0.55), (0.5, 0.65), 0.05, name="paddle")
    X = paddle.positions()
    c = X.mean(axis=0)
    A, om = 0.05, 2 * math.pi
    motion = Motion(translation=lambda t: (A * math.sin(om * t), 0.0), rotation=lambda t: 0.3 * t)
    scene.add_body("paddle", paddle, motion=motion)
    sim = Simulation(scene, "edac", tf=0.3)
    sim.run()
    t = sim.t
    th = 0.3 * t
    R = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
    want = c + (X - c) @ R.T + np.array([A * math.sin(om * t), 0.0])
    view = scene.body("paddle")
    assert np.abs(view.positions() - want).max() < 1e-12
    r = view.positions() - (c + np.array([A * math.sin(om * t), 0.0]))
    vx = A * om * math.cos(om * t) - 0.3 * r[:, 1]
    vy = 0.3 * r[:, 0]
    assert np.abs(view.u - vx).max() < 1e-6 and np.abs(view.v - vy).max() < 1e-6


def test_free_body_falls_on_the_analytic_path():
    """A box in the air above a shallow pool (nothing touches it): its displacement is
    v0 t - g t^2 / 2 along y, to round-off, and it does not move along x."""
    scene = cases.get("hydrostatic_tank").make(nx=10, H=0.3, top=4.0)
    box = box_array((0.4, 1.0), (0.6, 1.1), 0.1)
    v0 = 0.2
    scene.add_body("box", box, motion=FreeBody(mass=1.0, dofs="y", velocity=(0.0, v0)))
    y0 = scene.body("box").y.copy()
    x0 = scene.body("box").x.copy()
    sim = Simulation(scene, "edac", tf=0.5)
    sim.run()
    t = sim.t
    dy = v0 * t - 0.5 * 1.0 * t * t
    view = scene.body("box")
    assert np.abs(view.y - (y0 + dy)).max() < 1e-12
    assert np.array_equal(view.x, x0)
    assert view.v[0] == pytest.approx(v0 - t, abs=1e-12)
    assert scene.bodies["box"].disp[1] == pytest.approx(dy, abs=1e-13)


def test_restart_continues_free_and_prescribed_bodies_bitwise(tmp_path):
    def build():
        scene = tank()
        scene.remove_fluid(lambda x: x[:, 0] < 0.15)
        scene.add_body("box", box_array((0.4, 0.52), (0.6, 0.62), 0.05), motion=FreeBody(mass=0.02))
        scene.add_body(
            "paddle",
            box_array((0.05, 0.3), (0.1, 0.45), 0.05, name="paddle"),
            motion=Motion(translation=lambda t: (0.02 * math.sin(4 * t), 0.0)),
        )
        return scene

    full = build()
    Simulation(full, "edac", tf=1.0, max_steps=20).run()
    half = build()
    sim = Simulation(half, "edac", tf=1.0, max_steps=10, output_dir=tmp_path)
    sim.run()
    ck = sim.info.checkpoints[-1]
    with pytest.raises(ValueError, match="pass motions="):
        Simulation.restart(ck, tf=1.0)
    motion = Motion(translation=lambda t: (0.02 * math.sin(4 * t), 0.0))
    again = Simulation.restart(ck, tf=1.0, max_steps=20, motions={"paddle": motion})
    again.run()
    assert list(again.scene.bodies) == ["bottom", "box", "paddle"]
    assert np.array_equal(again.scene.wall.positions(), full.wall.positions())
    assert np.array_equal(again.scene.fluid.positions(), full.fluid.positions())


def test_figures_draw_each_body_and_the_forces(tmp_path):
    scene = tank()
    scene.add_body(
        "box",
        box_array((0.4, 0.55), (0.6, 0.65), 0.05),
        motion=Motion(translation=lambda t: (0.0, -0.02 * t)),
    )
    sim = Simulation(
        scene, "edac", tf=1.0, max_steps=4, pfreq=2, output_dir=tmp_path, writers=[Forces(2)]
    )
    sim.run()
    from matplotlib.figure import Figure

    from edacsph.analysis.plots import animate_run, draw_walls, plot_run

    snap = read_snapshot(sim.info.snapshots[-1])
    ax = Figure().add_subplot(111)
    drawn = draw_walls(ax, snap, 4.0)
    assert list(drawn) == ["wall", "bottom", "box"]
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["bottom", "box"]
    box = drawn["box"].get_offsets()
    assert np.allclose(np.asarray(box)[:, 1], scene.body("box").y.astype(np.float32))
    paths = plot_run(tmp_path)
    assert (tmp_path / "hydrostatic_tank_forces.png") in paths
    assert animate_run(tmp_path, "p", tmp_path / "a.gif").exists()


def test_free_body_turns_on_its_own_path():
    """A free body turning at omega0 and falling, with nothing touching it: angle omega0 t,
    particles at x_ref + d(t) + R(omega0 t) (X - x_ref), to round-off."""
    scene = cases.get("hydrostatic_tank").make(nx=10, H=0.3, top=4.0)
    box = box_array((0.4, 0.9), (0.6, 1.0), 0.05)
    X = box.positions()
    c = X.mean(axis=0)
    scene.add_body(
        "box", box, motion=FreeBody(mass=1.0, dofs="y", rotates=True, angular_velocity=2.0)
    )
    sim = Simulation(scene, "edac", tf=0.4)
    sim.run()
    t = sim.t
    th = 2.0 * t
    R = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
    want = c + (X - c) @ R.T + np.array([0.0, -0.5 * t * t])
    assert scene.bodies["box"].angle == pytest.approx(th, abs=1e-12)
    assert np.abs(scene.body("box").positions() - want).max() < 1e-12
    r = scene.body("box").positions() - (c + np.array([0.0, -0.5 * t * t]))
    assert np.abs(scene.body("box").u - (-2.0 * r[:, 1])).max() < 1e-12
    assert np.abs(scene.body("box").v - (-t + 2.0 * r[:, 0])).max() < 1e-12


@pytest.mark.parametrize("scheme", ["edac-tv", "wcsph", "edac-c"])
def test_channel_walls_carry_the_body_force(scheme):
    """Poiseuille flow at nx = 10, steady at t = 100: the walls' shear force (viscous part)
    balances the body force on the fluid, M f, within 0.1 %: at steady state the two balance
    exactly but for what is left of the transient, and the bound is over ten times the imbalance
    either scheme leaves at t = 100."""
    c = cases.get("poiseuille")
    scene = c.make(nx=10)
    scene.name_walls("top", lambda x: x[:, 1] > 0.5)
    forces = Forces(every=50, bodies=["wall", "top"])
    Simulation(
        scene, scheme, tf=100.0, writers=[forces], **cases.scheme_options("poiseuille", scheme)
    ).run()
    tab = forces.table()
    body = float(np.sum(scene.fluid.m)) * scene.g[0]
    walls = tab["wall_fx"][-1] + tab["top_fx"][-1]
    assert abs(walls / body - 1) < 1e-3
    assert abs((tab["wall_fvx"][-1] + tab["top_fvx"][-1]) / body - 1) < 1e-3
    assert abs(tab["wall_fx"][-1] - tab["top_fx"][-1]) < 1e-3 * abs(body)  # symmetric


def test_forces_in_3d_obey_newtons_third_law(tmp_path):
    scene = cases.get("hydrostatic_tank").make(nx=6, dim=3)
    scene.name_walls("bottom", lambda x: x[:, 1] < 0)
    forces = Forces(every=2, bodies=["bottom", "wall"])
    sim = Simulation(scene, "edac", tf=1.0, max_steps=6, output_dir=tmp_path, writers=[forces])
    sim.run()
    tab = read_forces(tmp_path)
    for b in ("bottom", "wall"):
        assert all(f"{b}_{c}" in tab for c in ("fz", "fpz", "fvz", "mx", "my", "mz"))
    f, g = scene.fluid, scene.g
    for k, a in enumerate("xyz"):
        on_fluid = np.sum(f.m * (f["a" + "uvw"[k]] - g[k]))
        on_walls = tab[f"bottom_f{a}"][-1] + tab[f"wall_f{a}"][-1]
        assert abs(on_walls + on_fluid) < 1e-10 * np.sum(f.m)
    snap = read_snapshot(sim.info.snapshots[-1])
    assert set(snap["arrays"]) == {"fluid", "wall", "bottom"}


def test_cli_records_forces_of_scenes_with_bodies():
    import argparse

    from edacsph.cli import _forces

    ns = argparse.Namespace
    assert _forces(ns(forces_every=None), False) == []
    assert _forces(ns(forces_every=0), True) == []
    (w,) = _forces(ns(forces_every=None), True)
    assert isinstance(w, Forces) and w.every == 10
    assert _forces(ns(forces_every=3), True)[0].every == 3


@pytest.mark.slow
def test_floating_box_settles_near_archimedes(tmp_path):
    """examples/floating_box.py at nx = 20, t = 20: the fluid's force carries the box's weight
    within 1 %, it has nearly stopped and its draft is Archimedes' 0.05 within 2 %; the run's
    values are well inside these bounds (benchmarks/results/README.md, "Forces on walls and
    bodies"). The tank's viscosity damps the approach heavily, hence t = 20: well before it the
    box is still sinking, short of its draft."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples"))
    import floating_box

    r = floating_box.run(nx=20, tf=20.0, out=str(tmp_path / "run"))
    assert abs(r["force"] / r["weight"] - 1) < 0.01
    assert abs(r["velocity"]) < 2e-4
    assert abs(r["draft"] / r["archimedes"] - 1) < 0.02


def test_restart_continues_forces_csv(tmp_path):
    def build():
        scene = tank()
        scene.add_body("box", box_array((0.4, 0.52), (0.6, 0.62), 0.05), motion=FreeBody(mass=0.02))
        return scene

    Simulation(
        build(), "edac", tf=1.0, max_steps=12, output_dir=tmp_path / "a", writers=[Forces(3)]
    ).run()
    sim = Simulation(
        build(),
        "edac",
        tf=1.0,
        max_steps=6,
        pfreq=3,
        checkpoint_every=1,
        output_dir=tmp_path / "b",
        writers=[Forces(3)],
    )
    sim.run()
    again = Simulation.restart(
        sim.info.checkpoints[-1],
        tf=1.0,
        max_steps=12,
        output_dir=tmp_path / "b",
        writers=[Forces(3)],
    )
    again.run()
    full, cont = read_forces(tmp_path / "a"), read_forces(tmp_path / "b")
    assert list(full) == list(cont)
    for c in full:
        assert np.array_equal(full[c], cont[c]), c


def closed_box(nx: int = 10, g: float = 1.0):
    """A 1 x 0.5 box full of fluid at rest under gravity g, walled all round (no free surface),
    the pressure hydrostatic from 0 at the lid; the lid named ``lid``, the rest ``wall``."""
    from edacsph import Scene, wall_layers

    dx, W, H, rho0 = 1.0 / nx, 1.0, 0.5, 1.0
    pts = lattice([0.0, 0.0], [W, H], dx)
    p = rho0 * g * (H - pts[:, 1])
    fluid = ParticleArray("fluid", x=pts[:, 0], y=pts[:, 1], m=rho0 * dx * dx, rho=rho0, p=p)
    wx, wy = wall_layers([0.0, 0.0], [W, H], dx, layers=4).T
    wall = ParticleArray("wall", x=wx, y=wy, m=rho0 * dx * dx, rho=rho0)
    lo, hi = [-4 * dx, -4 * dx], [W + 4 * dx, H + 4 * dx]
    params = dict(rho0=rho0, nu=0.05, U=math.sqrt(g * H), g=[0.0, -g])
    scene = Scene("closed_box", 2, lo, hi, [False, False], dx, fluid, wall, params)
    scene.name_walls("lid", lambda x: x[:, 1] > H)
    return scene


@pytest.mark.parametrize("scheme", ["edac", "edac-tv", "edac-c"])
def test_walls_carry_the_weight_of_a_closed_box_under_the_edac_schemes(scheme):
    """Fluid at rest under gravity in a closed box, nx = 10, the first 20 steps: the walls carry
    the fluid's weight through their pressure part. A scheme whose momentum pressure term is no
    pair force (edac-tv's shifted pressure, edac-c's difference form) gets the force on walls from
    a symmetric form, which a hydrostatic field loads as the weight; the shifted or difference
    form itself would put almost nothing on the walls."""
    scene = closed_box()
    forces = Forces(every=5, bodies=["wall", "lid"])
    sim = Simulation(scene, scheme, tf=1.0, max_steps=20, writers=[forces])
    sim.run()
    tab = forces.table()
    weight = float(np.sum(scene.fluid.m)) * 1.0
    down = tab["wall_fpy"] + tab["lid_fpy"]  # the pressure part on every wall
    assert np.abs(down / weight + 1).max() < 0.05
    total = tab["wall_fy"] + tab["lid_fy"]
    assert np.abs(total / weight + 1).max() < 0.05
    # the parts add up to the total
    for c in ("x", "y"):
        assert np.allclose(
            tab[f"wall_fp{c}"] + tab[f"wall_fv{c}"], tab[f"wall_f{c}"], rtol=0, atol=1e-12
        )


def test_the_mach_check_sees_a_prescribed_body_at_its_start(tmp_path):
    """A paddle that moves at 0.5 c0 from t = 0 is refused at the start, as at a restart (the
    walls' speeds are taken once the bodies are placed); allowed, it runs and restarts."""

    def scene():
        s = tank()
        paddle = box_array((0.3, 0.55), (0.5, 0.65), 0.05, name="paddle")
        s.add_body("paddle", paddle, motion=Motion(translation=lambda t: (fast * t, 0.0)))
        return s

    c0 = Simulation(tank(), "edac", tf=0.01).numerics["c0"]
    fast = 0.5 * c0
    with pytest.raises(ValueError, match=r"Mach = 0\.5"):
        Simulation(scene(), "edac", tf=0.01)
    with pytest.warns(RuntimeWarning, match="Mach"):
        sim = Simulation(
            scene(), "edac", tf=0.01, max_steps=2, allow_high_mach=True, output_dir=tmp_path
        )
    sim.run()
    motions = {"paddle": Motion(translation=lambda t: (fast * t, 0.0))}
    with pytest.raises(ValueError, match=r"Mach = 0\.5"):
        Simulation.restart(sim.info.checkpoints[-1], tf=0.01, motions=motions)
