"""A run whose state leaves every physically possible bound stops with BlowUpError, finite or
not; a sound speed too small for the flow is refused before the run (docs/schemes.md, "When a run
is stopped")."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import edacsph
from edacsph import cases

pytestmark = pytest.mark.usefixtures("one_thread")


def tg(nx=20, **kw):
    return cases.get("taylor_green").make(nx=nx, **kw)


@pytest.mark.parametrize("scheme", ["edac-tv", "edac", "wcsph", "tvf"])
def test_periodic_blow_up_at_100x_dt_is_stopped(scheme):
    """Taylor-Green (periodic: nothing escapes) at 100x the stable step diverges by many orders
    of magnitude while staying finite, so a check for non-finite values alone would miss it; the
    guard must stop it, naming quantity and particle, long before the values leave float32."""
    scene = tg()
    sim = edacsph.Simulation(scene, scheme, tf=1e9, max_steps=200)
    sim.dt *= 100
    with pytest.raises(
        edacsph.BlowUpError,
        match=r"blow-up at step \d+, t = \S+: (fluid particle \d+ has \w+ = \S+, beyond the "
        r"(speed|pressure) bound|the kinetic energy .* fluid particle \d+)",
    ):
        sim.run()
    f = scene.fluid
    assert sim.step_count < 200
    assert np.abs(f.u).max() < 1e6 and np.abs(f.p).max() < 1e12


def test_energy_growth_without_source_is_stopped():
    """Velocities 1.8x the start everywhere (below the speed bound, 3.2x the kinetic energy) in
    a periodic box with no body force: energy from nowhere."""
    scene = tg()
    sim = edacsph.Simulation(scene, "edac-tv", tf=1.0)
    bounds = sim._bounds()
    assert bounds.energy is not None and np.abs(scene.fluid.u).max() * 1.8 < bounds.speed
    scene.fluid.u *= 1.8
    scene.fluid.v *= 1.8
    with pytest.raises(edacsph.BlowUpError, match="kinetic energy .* grew beyond"):
        sim._check(bounds)


def test_sources_lift_the_energy_limit():
    """A moving wall (Couette) or a body force (Poiseuille) feeds the flow: no energy limit."""
    for case in ("couette", "poiseuille"):
        scene = cases.get(case).make(nx=10, layers=3)
        assert edacsph.Simulation(scene, "edac", tf=1.0)._bounds().energy is None


def test_float32_overflow_of_a_rate_is_stopped():
    scene = tg()
    sim = edacsph.Simulation(scene, "edac-tv", tf=1.0)
    scene.fluid.ap[7] = 1e39
    with pytest.raises(
        edacsph.BlowUpError, match="particle 7 has ap = 1e\\+39, beyond the largest"
    ):
        sim._check(sim._bounds())


def test_valid_runs_pass_the_bounds():
    for scheme in ("edac-tv", "wcsph"):
        scene = tg()
        edacsph.Simulation(scene, scheme, tf=0.3).run()
    db = cases.get("dam_break")
    scene = db.make(nx=8)
    edacsph.Simulation(scene, "edac", tf=0.3, **cases.scheme_options("dam_break", "edac")).run()


def test_kinetic_energy_same_bits_any_thread_count():
    scene = tg(nx=300)  # 90,000 particles: the parallel path
    sim = edacsph.Simulation(scene, "edac-tv", tf=1.0)
    e1 = sim.system.kinetic_energy()
    edacsph.set_threads(2)
    e2 = sim.system.kinetic_energy()
    f = scene.fluid
    assert e1 == e2
    assert e1 == pytest.approx(0.5 * np.sum(f.m * (f.u**2 + f.v**2)), rel=1e-12)


def test_mach_above_limit_refused_or_warned():
    with pytest.raises(ValueError, match=r"Mach = 0.5 > 0.3 .* give c0 >= 3.333"):
        edacsph.Simulation(tg(), "edac-tv", tf=1.0, c0=2.0)
    with pytest.warns(RuntimeWarning, match="Mach = 0.5"):
        edacsph.Simulation(tg(), "edac-tv", tf=1.0, c0=2.0, allow_high_mach=True)
    edacsph.Simulation(tg(), "edac-tv", tf=1.0, c0=3.4)  # Mach 0.29: runs


def test_cli_blow_up_exit_3(tmp_path):
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "edacsph.cli",
            "run",
            "taylor_green",
            "--nx",
            "20",
            "--dt",
            "0.11",
            "--tf",
            "100",
            "--max-steps",
            "300",
            "--no-plots",
            "-q",
            "--threads",
            "1",
            "-d",
            str(tmp_path / "o"),
        ],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 3, proc.stderr
    assert "blow-up at step" in proc.stderr and "beyond" in proc.stderr
    assert proc.stderr.count("\n") == 1


@pytest.mark.parametrize("scheme,lost", [("wcsph", True), ("edac", True), ("edac-tv", False)])
def test_cli_says_when_the_flow_is_lost(tmp_path, scheme, lost):
    """Taylor-Green at nx = 30 to t = 0.5: WCSPH and plain EDAC lose the vortex (most of its
    peak speed, where EDAC-TV's decay error is a few per cent); the last line says so and names
    edac-tv."""
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "edacsph.cli",
            "run",
            "taylor_green",
            "--nx",
            "30",
            "--tf",
            "0.5",
            "--scheme",
            scheme,
            "--threads",
            "1",
            "-d",
            str(tmp_path / "o"),
        ],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr
    last = proc.stdout.strip().splitlines()[-1]
    if lost:
        assert "lost its flow: decay = 0." in last and "use --scheme edac-tv" in last, last
    else:
        assert "lost" not in proc.stdout


def test_bounds_measured_from_the_state_the_run_starts_from():
    """Velocities set after the Simulation was built (still before its first step) are the
    start: the energy limit follows them instead of stopping the run."""
    scene = tg()
    sim = edacsph.Simulation(scene, "edac-tv", tf=1e9, max_steps=5)
    scene.fluid.u *= 1.8
    scene.fluid.v *= 1.8
    sim.run()
    assert sim.step_count == 5
