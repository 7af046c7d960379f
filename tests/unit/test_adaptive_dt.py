"""Adaptive time steps (``Simulation(adaptive_dt=True)``, CLI ``--adaptive-dt``): each step the
least of the fixed step and the steps that follow the fluid's largest speed and acceleration."""

from __future__ import annotations

import math

import numpy as np
import pytest

import edacsph
from edacsph import cases
from edacsph.cli import main

DAM = cases.get("dam_break")


def _dam(**kw):
    """The coarse dam break with its own options; dt = 1 leaves the step to the flow alone."""
    return edacsph.Simulation(
        DAM.make(nx=10),
        "edac",
        tf=2.5,
        dt=1.0,
        adaptive_dt=True,
        **DAM.scheme_options("edac"),
        **kw,
    )


def _follow(sim) -> float:
    """0.25 h/(c0 + |u|max) and 0.25 sqrt(h/|a|max) from the fluid's arrays, in NumPy."""
    f, h, c0 = sim.scene.fluid, sim.numerics["h"], sim.numerics["c0"]
    umax = np.hypot(f["u"], f["v"]).max()
    amax = np.hypot(f["au"], f["av"]).max()
    return min(0.25 * h / (c0 + umax), 0.25 * math.sqrt(h / amax))


def test_each_step_follows_the_largest_speed_and_acceleration():
    """Stepped one step at a time in the collapsing column: every step is the least of the two
    bounds computed from the state before it (the fixed step of 1 never binds); the bounds move
    with the flow, so the steps are not all alike."""
    sim = _dam(max_steps=200)
    sim.run()
    steps = []
    for _ in range(5):
        want, t0 = _follow(sim), sim.t
        sim.max_steps += 1
        sim.run()
        steps.append(sim.t - t0)
        assert sim.t - t0 == pytest.approx(want, rel=1e-12)
    assert sim.info.dt_min <= min(steps) < max(steps) < 1.0


def test_where_the_flow_is_slow_the_fixed_step_is_kept_bitwise():
    """Taylor-Green at its stable step: the speed stays below U and the acceleration is small,
    so the adaptive run takes the fixed step every time and is bitwise the fixed run."""
    out = []
    for adaptive in (False, True):
        scene = cases.get("taylor_green").make(nx=16)
        sim = edacsph.Simulation(scene, "edac-tv", tf=0.05, adaptive_dt=adaptive)
        info = sim.run()
        assert info.dt_min == sim.dt
        out.append((info.steps, scene.fluid.positions().copy(), np.array(scene.fluid["p"])))
    assert out[0][0] == out[1][0]
    assert np.array_equal(out[0][1], out[1][1]) and np.array_equal(out[0][2], out[1][2])


def test_an_adaptive_run_restarts_bitwise_on_either_thread_count(tmp_path):
    """40 steps on 1 thread against 20 on 2 threads and 20 more from the checkpoint on 1: the
    steps come from the restored state and rates, so both runs take the same ones."""
    full = _dam(max_steps=40, threads=1)
    full.run()
    half = _dam(max_steps=20, threads=2, output_dir=tmp_path)
    half.run()
    again = edacsph.Simulation.restart(half.info.checkpoints[-1], tf=2.5, max_steps=40, threads=1)
    assert again.adaptive_dt
    again.run()
    assert again.t == full.t and full.info.dt_min < 1.0
    for k in ("x", "y", "u", "v", "p"):
        assert np.array_equal(again.scene.fluid[k], full.scene.fluid[k]), k


def test_adaptive_dt_must_be_a_bool():
    with pytest.raises(ValueError, match="adaptive_dt must be True or False"):
        edacsph.Simulation(DAM.make(nx=10), "edac", tf=0.1, adaptive_dt="yes")


def test_cli_adaptive_dt_and_skin_are_kept_at_a_restart(tmp_path, capsys):
    """--adaptive-dt and --skin run; a restart continues with the run's own and refuses a
    change of either in one line."""
    d = str(tmp_path / "run")
    base = ["run", "dam_break", "--nx", "8", "-d", d, "--no-plots"]
    assert main(base + ["--tf", "0.05", "--adaptive-dt", "--skin", "0.2"]) == 0
    assert "least step" in capsys.readouterr().out
    ck = sorted((tmp_path / "run" / "checkpoints").glob("*.h5"))[-1]
    again = base + ["--tf", "0.1", "--restart-file", str(ck)]
    assert main(again + ["--skin", "0.3"]) == 2
    assert "--skin cannot change on restart" in capsys.readouterr().err
    assert main(again) == 0
    d2 = str(tmp_path / "fixed")
    fixed = ["run", "dam_break", "--nx", "8", "-d", d2, "--no-plots"]
    assert main(fixed + ["--tf", "0.05"]) == 0
    ck = sorted((tmp_path / "fixed" / "checkpoints").glob("*.h5"))[-1]
    capsys.readouterr()
    assert main(fixed + ["--tf", "0.1", "--restart-file", str(ck), "--adaptive-dt"]) == 2
    assert "--adaptive-dt cannot be turned on at a restart" in capsys.readouterr().err
