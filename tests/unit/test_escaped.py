"""Fluid that leaves the box (``Simulation(escaped=...)``, CLI ``--remove-escaped``): the run
stops by default; in a free-surface scene it may be removed and counted instead."""

from __future__ import annotations

import numpy as np
import pytest

import edacsph
from edacsph import cases
from edacsph.cli import main
from edacsph.simulation import BlowUpError

DAM = cases.get("dam_break")


def _splash():
    """The coarse dam break with a box 0.1 m above its walls and the column's top row lifted
    1.5 m and thrown upwards (8-9 m/s, each particle its own speed): they leave through the top
    one after another from about step 150 on."""
    scene = DAM.make(nx=10, headroom=0.1)
    f = scene.fluid
    top = f["y"] > f["y"].max() - 0.5 * scene.dx
    f["y"][top] += 1.5
    f["v"][top] = 8.0 + np.linspace(0.0, 1.0, int(top.sum()))
    return scene


def _sim(scene, **kw):
    return edacsph.Simulation(scene, "edac", tf=0.3, **DAM.scheme_options("edac"), **kw)


def test_by_default_fluid_that_leaves_stops_the_run_with_the_remedy():
    with pytest.raises(BlowUpError, match=r"through the top.*escaped='remove'"):
        _sim(_splash(), max_steps=250).run()


def test_removed_fluid_is_counted_exactly_and_the_rest_stays_in_the_box():
    scene = _splash()
    n0, m0 = len(scene.fluid), float(np.sum(scene.fluid["m"]))
    sim = _sim(scene, escaped="remove", max_steps=250)
    info = sim.run()
    f = scene.fluid
    mb = info.mass_balance
    assert 0 < mb["n_escaped"] < 10 and mb["n_held"] == len(f) == n0 - mb["n_escaped"]
    assert mb["mass_escaped"] == m0 - float(np.sum(f["m"])) and mb["imbalance"] == 0.0
    for a, ax in enumerate("xy"):
        assert (f[ax] >= scene.lo[a]).all() and (f[ax] <= scene.hi[a]).all()
    # the thrown row alone left: the column below never came near the top
    assert f["y"].min() < 0.1 and mb["n_escaped"] <= 10


def test_removal_is_bitwise_alike_on_either_thread_count_and_across_a_restart(tmp_path):
    """250 steps on 1 thread against 160 on 2 threads (before any removal), 90 more from the
    checkpoint on 1, and a run that stopped on the default and restarts removing: the same bits
    and balance each time."""
    full = _sim(_splash(), escaped="remove", max_steps=250, threads=1)
    full.run()
    for first, again_kw in (("remove", {}), ("stop", {"escaped": "remove"})):
        out = tmp_path / first
        half = _sim(_splash(), escaped=first, max_steps=160, threads=2, output_dir=out)
        half.run()
        again = edacsph.Simulation.restart(
            half.info.checkpoints[-1], tf=0.3, max_steps=250, threads=1, **again_kw
        )
        assert again.escaped == "remove"
        again.run()
        assert again.mass_balance() == full.mass_balance(), first
        for k in ("x", "y", "u", "v", "p"):
            assert np.array_equal(again.scene.fluid[k], full.scene.fluid[k]), (first, k)
    # a checkpoint written after removals carries the balance
    mid = _sim(_splash(), escaped="remove", max_steps=200, output_dir=tmp_path / "mid")
    mid.run()
    assert mid.mass_balance()["n_escaped"] > 0
    again = edacsph.Simulation.restart(mid.info.checkpoints[-1], tf=0.3, max_steps=250)
    again.run()
    assert again.mass_balance() == full.mass_balance()
    assert np.array_equal(again.scene.fluid["y"], full.scene.fluid["y"])


def test_a_removing_run_that_nothing_leaves_is_bitwise_the_default():
    out = []
    for escaped in ("stop", "remove"):
        scene = DAM.make(nx=10)
        _sim(scene, escaped=escaped, max_steps=60).run()
        out.append(scene.fluid.positions().copy())
    assert np.array_equal(out[0], out[1])


def test_bad_escaped_settings_are_refused_in_one_line():
    with pytest.raises(ValueError, match="escaped must be one of stop, remove"):
        _sim(DAM.make(nx=10), escaped="drop")
    cavity = cases.get("cavity")
    with pytest.raises(ValueError, match="has no free surface"):
        edacsph.Simulation(cavity.make(nx=10), "edac-tv", tf=0.1, escaped="remove")


def test_the_core_removal_checks_its_mask():
    sim = _sim(DAM.make(nx=10))
    n = len(sim.scene.fluid)
    with pytest.raises(ValueError, match="one entry per fluid particle"):
        sim.system.remove_fluid(np.zeros(n + 1, dtype=bool))
    with pytest.raises(ValueError, match="removes every fluid particle"):
        sim.system.remove_fluid(np.ones(n, dtype=bool))
    assert sim.system.remove_fluid(np.zeros(n, dtype=bool)) == 0 and len(sim.scene.fluid) == n
    one = np.zeros(n, dtype=bool)
    one[3] = True
    assert sim.system.remove_fluid(one) == 1 and len(sim.scene.fluid) == n - 1
    # the lists hold the old numbering: an evaluation before they are rebuilt is refused
    with pytest.raises(ValueError, match="update_neighbors first"):
        sim.scheme.evaluate(sim.system, 0.0)
    sim.system.update_neighbors(False)
    sim.scheme.evaluate(sim.system, 0.0)


def test_cli_remove_escaped_is_kept_and_reported(tmp_path, capsys):
    """--remove-escaped reaches the run: the summary and mass_balance.csv count what escaped,
    the checkpoint keeps the setting, and a run that had the default may turn it on at a
    restart."""
    from edacsph.io.hdf5 import read_snapshot

    base = ["run", "dam_break", "--nx", "8", "--no-plots"]
    d = tmp_path / "run"
    assert main(base + ["-d", str(d), "--tf", "0.05", "--remove-escaped"]) == 0
    assert "escaped 0 (0)" in capsys.readouterr().out
    cols = (d / "mass_balance.csv").read_text().splitlines()[0].split(",")
    assert "n_escaped" in cols and "mass_escaped" in cols
    ck = sorted((d / "checkpoints").glob("*.h5"))[-1]
    assert read_snapshot(ck)["numerics"]["escaped"] == "remove"
    d2 = tmp_path / "default"
    assert main(base + ["-d", str(d2), "--tf", "0.05"]) == 0
    assert not (d2 / "mass_balance.csv").exists()
    ck = sorted((d2 / "checkpoints").glob("*.h5"))[-1]
    capsys.readouterr()
    again = ["-d", str(d2), "--tf", "0.1", "--restart-file", str(ck), "--remove-escaped"]
    assert main(base + again) == 0
    assert "escaped 0 (0)" in capsys.readouterr().out
