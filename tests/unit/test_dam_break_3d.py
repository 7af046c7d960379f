"""SPHERIC Test 2 (3D dam break onto a box): geometry in PySPH's frame, probes on the obstacle's
face written by a command-line run, continued by a restart, drawn against the experiment; the
experiment's impact time and peak; a coarse run to the impact (slow).

p* = p/(rho g H) against T = t sqrt(g/H), impact = first p* >= 0.5 at P1; the experiment's
impact is at T 1.673, its peak p* 2.02 at T 1.711 (Kleefsman et al. 2005). At nx = 10 (dx =
0.055 m, ten particles across the column) the front runs late: the artificial viscosity
alpha h c0 / 10 = 0.023 m^2/s holds it back on the floor; the lag shrinks with the resolution.
The coarse runs' impact times and peaks beside PySPH's and the experiment's:
benchmarks/results/README.md, "SPHERIC Test 2 probes against PySPH and the experiment".
"""

from __future__ import annotations

import numpy as np
import pytest

from edacsph import Simulation, cases, cli
from edacsph.cases import dam_break_3d as db
from edacsph.probes import Probes, read_probes

pytestmark = pytest.mark.usefixtures("one_thread")


def test_geometry_in_pysph_frame():
    c = cases.get("dam_break_3d")
    scene = c.make(nx=10)
    dx = scene.dx
    assert dx == pytest.approx(0.055)
    f, w = scene.fluid, scene.wall
    # the column at the x = 0 end, H high, across the tank
    assert f.x.min() == pytest.approx(dx / 2) and f.z.max() == pytest.approx(0.55 - dx / 2)
    assert abs(f.x.max() + dx / 2 - 1.228) <= dx / 2
    assert abs(f.y.max() + dx / 2 - 0.5) <= dx / 2 and f.y.mean() == pytest.approx(0, abs=1e-12)
    # the obstacle: wall particles above the floor inside the tank, upstream face at x = 2.42
    box = w.positions()[(w.z > 0) & (w.x > 0) & (w.x < scene.params["tank"][0])]
    box = box[np.abs(box[:, 1]) < 0.45]
    assert box[:, 0].min() - dx / 2 == pytest.approx(2.42)
    assert abs(box[:, 0].max() + dx / 2 - 2.58) <= dx / 2
    assert abs(box[:, 1].max() + dx / 2 - 0.2) <= dx / 2
    assert abs(box[:, 2].max() + dx / 2 - 0.161) <= dx / 2
    assert c.probes(scene.params) == {"P1": (2.42, 0.0, 0.021), "P3": (2.42, 0.0, 0.101)}
    assert scene.params["g"] == [0.0, 0.0, -9.81]
    # the lattice fits: no fluid inside the walls (Simulation checks it), 3 layers (Wendland C2)
    sim = Simulation(scene, "edac", tf=0.0, **c.scheme_options("edac"))
    assert sim.numerics["kernel"] == "wendland2" and sim.numerics["h"] == pytest.approx(1.3 * dx)
    assert round(-scene.lo[2] / dx) == 3


def test_experiment_records_and_impact():
    p1, p3 = db.reference("P1"), db.reference("P3")
    assert len(p1) == 47 and len(p3) == 49
    imp = db.impact(*p1.T)
    assert imp["T_impact"] == pytest.approx(1.6727, abs=1e-3)
    assert imp["p_peak"] == pytest.approx(2.022) and imp["T_peak"] == pytest.approx(1.711)
    assert np.isnan(db.impact([0, 1, 2], [0.0, 0.1, 0.2])["T_impact"])
    with pytest.raises(ValueError, match="no experimental record for sensor 'P2'"):
        db.reference("P2")


def run_cli(tmp, *extra):
    args = ["run", "dam_break_3d", "--nx", "6", "--pfreq", "3", "--threads", "1", "-q"]
    return cli.main([*args, "-d", str(tmp), *extra])


def test_cli_run_writes_probes_and_a_restart_continues_them(tmp_path):
    whole, parts = tmp_path / "whole", tmp_path / "parts"
    assert run_cli(whole, "--max-steps", "8", "--probe-every", "2") == 0
    table = read_probes(whole)
    assert list(table) == ["t", "P1", "P3"]
    assert len(table["t"]) == 1 + 8 // 2
    assert (whole / "probes.h5").exists() and (whole / "dam_break_3d_probes.png").exists()
    assert (whole / "dam_break_3d_p.png").exists()
    more = ["--max-steps", "7", "--probe-every", "2", "--checkpoint-every", "1", "--no-plots"]
    assert run_cli(parts, *more) == 0
    snap = parts / "checkpoints" / "dam_break_3d_000003.h5"
    rc = run_cli(parts, "--max-steps", "8", "--probe-every", "2", "--restart-file", str(snap))
    assert rc == 0
    assert (parts / "probes.csv").read_text() == (whole / "probes.csv").read_text()


def test_cli_probe_flags(tmp_path, capsys):
    rc = cli.main(
        [
            "run",
            "duct",
            "--nx",
            "6",
            "--max-steps",
            "2",
            "-q",
            "--no-plots",
            "-d",
            str(tmp_path),
            "--probe",
            "C=0.1,0.5,0.5",
            "--probe-fields",
            "u,p",
            "--probe-every",
            "1",
        ]
    )
    assert rc == 0
    t = read_probes(tmp_path)
    assert list(t) == ["t", "C_u", "C_p"] and len(t["t"]) == 3
    assert t["C_u"][-1] > 0  # the force drives the flow along x
    # each refused run in a folder of its own: the first run's folder holds its snapshots
    rc = cli.main(
        ["run", "duct", "--nx", "6", "-q", "-d", str(tmp_path / "a"), "--probe-every", "3"]
    )
    assert rc == 2 and "declares no probes" in capsys.readouterr().err
    rc = cli.main(["run", "duct", "--nx", "6", "-q", "-d", str(tmp_path / "b"), "--probe", "C=1,2"])
    assert rc == 2 and "probe C: 2 coordinates in a 3D scene" in capsys.readouterr().err
    rc = cli.main(
        ["run", "duct", "--nx", "6", "-q", "-d", str(tmp_path / "c"), "--probe", "C:1,2,3"]
    )
    assert rc == 2 and "expected NAME=X,Y or NAME=X,Y,Z" in capsys.readouterr().err


@pytest.mark.slow
@pytest.mark.parametrize("scheme", ["edac", "wcsph"])
def test_slow_coarse_run_reaches_the_obstacle(scheme):
    """nx = 10 to t = 0.6 s: P1 sees the impact within 0.6 of the experiment's T = 1.673 (late
    at this resolution, by most of that margin), with a peak above rho g H."""
    c = cases.get("dam_break_3d")
    scene = c.make(nx=10, scheme=scheme)
    probes = Probes(c.probes(scene.params), every=2)
    Simulation(scene, scheme, tf=0.6, probes=probes, **c.scheme_options(scheme)).run()
    tab = probes.table()
    T = tab["t"] * np.sqrt(9.81 / 0.55)
    imp = db.impact(T, tab["P1"] / (1000 * 9.81 * 0.55))
    assert abs(imp["T_impact"] - 1.673) < 0.6, imp
    assert imp["p_peak"] > 1.0, imp
