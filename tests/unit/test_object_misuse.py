"""Objects used in ways the core cannot serve are refused with a clear error, never a crash:
a Simulation run from two threads, arrays resized or replaced after it was built, an empty
fluid. The thread cases run in a child process, so a crash shows as a failed test."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

import edacsph
from edacsph import cases

pytestmark = pytest.mark.usefixtures("one_thread")


def _child(code: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True, timeout=300
    )


RACE = """
import threading
import edacsph
edacsph.set_threads(2)
sc = edacsph.cases.get("taylor_green").make(nx=40)
sims = [edacsph.Simulation(sc, "edac-tv", tf=1e9, max_steps=300)]
sims.append(sims[0] if {same} else edacsph.Simulation(sc, "edac-tv", tf=1e9, max_steps=300))
refused, done = [], []
gate = threading.Barrier(2)
def go(sim):
    gate.wait()
    try:
        sim.run()
        done.append(1)
    except RuntimeError as exc:
        refused.append(str(exc))
ts = [threading.Thread(target=go, args=(s,)) for s in sims]
for t in ts:
    t.start()
for t in ts:
    t.join()
print(len(done), len(refused))
print(refused[0] if refused else "")
"""


@pytest.mark.parametrize(
    "same,msg",
    [
        (True, "already running in another thread"),
        (False, "is being stepped by another running Simulation"),
    ],
)
def test_two_threads_one_is_refused(same, msg):
    """The same Simulation, or two over one scene, run from two threads at once: one runs, the
    other gets RuntimeError at once (the core would otherwise race on shared lists)."""
    proc = _child(RACE.format(same=same))
    assert proc.returncode == 0, proc.stderr[-2000:]
    counts, text = proc.stdout.strip().split("\n", 1)
    assert counts == "1 1"
    assert msg in text


def test_resize_while_running_refused():
    proc = _child(
        """
        import threading, time
        import edacsph
        sc = edacsph.cases.get("taylor_green").make(nx=40)
        sim = edacsph.Simulation(sc, "edac-tv", tf=1e9, max_steps=400)
        t = threading.Thread(target=sim.run)
        t.start()
        while sim.step_count == 0:
            time.sleep(0.001)
        try:
            sc.fluid.resize(10)
            print("resized")
        except RuntimeError as exc:
            print(exc)
        t.join()
        print(sim.step_count)
        """
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    lines = proc.stdout.strip().splitlines()
    assert "being stepped by a running Simulation: cannot resize it" in lines[0]
    assert lines[1] == "400"


@pytest.mark.parametrize("which", ["fluid", "wall"])
def test_resized_after_build_refused(which):
    sc = cases.get("poiseuille").make(nx=10, layers=3)
    sim = edacsph.Simulation(sc, "edac", tf=0.05)
    pa = getattr(sc, which)
    n = len(pa)
    pa.resize(n - 7)
    with pytest.raises(ValueError, match=f"the {which} array was resized from {n} to {n - 7}"):
        sim.run()
    pa.resize(n + 3)
    with pytest.raises(ValueError, match=f"resized from {n} to {n + 3}"):
        sim.run()


def test_replaced_array_or_lost_property_refused():
    sc = cases.get("taylor_green").make(nx=10)
    sim = edacsph.Simulation(sc, "edac-tv", tf=0.01)
    sc.fluid.remove_property("ap")
    with pytest.raises(ValueError, match="lost property 'ap'"):
        sim.run()
    sc.fluid = cases.get("taylor_green").make(nx=10).fluid
    with pytest.raises(ValueError, match="fluid array was replaced"):
        sim.run()


@pytest.mark.parametrize("scheme", ["edac", "edac-tv", "wcsph", "tvf"])
def test_empty_fluid_refused(scheme):
    sc = cases.get("taylor_green").make(nx=10)
    sc.fluid.resize(0)
    with pytest.raises(ValueError, match="fluid array 'fluid' has no particles: nothing to run"):
        edacsph.Simulation(sc, scheme, tf=0.1)


@pytest.mark.parametrize("scheme", ["edac", "edac-tv", "edac-c", "tvf", "wcsph"])
@pytest.mark.parametrize("which", ["fluid", "wall"])
def test_stages_refuse_lists_of_a_resized_array(scheme, which):
    """Stages called straight on the core's System after an array was resized (bypassing
    Simulation.run's own check) refuse in one line instead of indexing past the array; after
    update_neighbors they run again."""
    sc = cases.get("poiseuille").make(nx=10, layers=4)
    sim = edacsph.Simulation(sc, scheme, tf=0.05, **cases.scheme_options("poiseuille", scheme))
    sim.run()
    pa = getattr(sc, which)
    for n in (len(pa) - 7, len(pa) + 5):
        pa.resize(n)
        with pytest.raises(ValueError, match="neighbour lists are stale: built for"):
            sim.scheme.evaluate(sim.system, sim.t)
        with pytest.raises(ValueError, match="neighbour lists are stale"):
            sim.system.wall_bc([0.0, 0.0], False)
        sim.system.walls_changed()
        sim.system.update_neighbors(False)
        sim.system.wall_bc([0.0, 0.0], False)
