"""A run's thread count: scenes below ``serial_below()`` particles run on one thread (waking the
others for each parallel loop of a step costs more than they give there), larger ones on every
thread set; the thread count set is restored after the run; the results are the same bitwise."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

import edacsph
from edacsph import _core, cases

TG = cases.get("taylor_green")

pytestmark = pytest.mark.skipif(not edacsph.have_openmp(), reason="a build without OpenMP")


@pytest.fixture
def policy():
    """The default threshold for the test, the suite's setting (0) restored after it."""
    before = edacsph.serial_below()
    edacsph.set_serial_below(edacsph._threads.DEFAULT_SERIAL_BELOW)
    edacsph.set_threads(2)
    yield edacsph._threads.DEFAULT_SERIAL_BELOW
    edacsph.set_serial_below(before)


def _run(nx: int, steps: int = 4) -> edacsph.Simulation:
    sim = edacsph.Simulation(TG.make(nx=nx), "edac-tv", tf=1.0, max_steps=steps, quiet=True)
    sim.run()
    return sim


def test_a_small_scene_runs_on_one_thread_and_the_count_comes_back(policy):
    sim = _run(20)  # 400 particles
    assert len(sim.scene.fluid) < policy
    assert sim.info.threads == 1
    assert _core.max_threads() == 2


def test_a_scene_at_the_threshold_runs_on_every_thread(policy):
    sim = _run(71, steps=1)  # 5,041 particles
    assert len(sim.scene.fluid) >= policy
    assert sim.info.threads == 2


def test_zero_turns_the_switch_off_and_the_results_do_not_move(policy):
    serial = _run(20)
    edacsph.set_serial_below(0)
    parallel = _run(20)
    assert serial.info.threads == 1 and parallel.info.threads == 2
    for name in serial.scene.fluid.properties:
        np.testing.assert_array_equal(serial.scene.fluid[name], parallel.scene.fluid[name])


@pytest.mark.parametrize("bad", [-1, 2.5, True, "100"])
def test_a_bad_threshold_is_refused(bad):
    with pytest.raises(ValueError, match="serial_below must be a non-negative integer"):
        edacsph.set_serial_below(bad)


def test_a_bad_threshold_in_the_environment_is_refused_at_import():
    env = dict(os.environ, EDACSPH_SERIAL_BELOW="many")
    r = subprocess.run(
        [sys.executable, "-c", "import edacsph"], env=env, capture_output=True, text=True
    )
    assert r.returncode != 0
    assert "EDACSPH_SERIAL_BELOW must be a non-negative integer" in r.stderr
    assert "'many'" in r.stderr
