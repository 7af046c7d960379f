"""Exact restart: a run restarted from the snapshot at step k reaches, at step n, the same bits
as the uninterrupted run."""

from __future__ import annotations

import h5py
import numpy as np
import pytest

import edacsph
from edacsph import cases, cli
from edacsph.io import list_snapshots, read_snapshot

SETUPS = [
    ("taylor_green", "edac-tv", dict(nx=12), {}),
    ("taylor_green", "edac", dict(nx=12), dict(form="seed")),
    ("couette", "edac", dict(nx=8, layers=3), {}),
    ("dam_break", "edac", dict(nx=6), dict(hdx=1.3, clamp_wall_pressure=True)),
    ("cavity", "tvf", dict(nx=10), {}),
    ("poiseuille", "wcsph", dict(nx=8, layers=3), {}),
    ("taylor_green", "wcsph", dict(nx=12), {}),
]


@pytest.mark.parametrize("case,scheme,make,opts", SETUPS, ids=[f"{s[0]}-{s[1]}" for s in SETUPS])
def test_restart_is_bitwise(tmp_path, case, scheme, make, opts):
    mod = cases.get(case)
    full = tmp_path / "full"
    sim = edacsph.Simulation(
        mod.make(**make), scheme, tf=1e3, max_steps=60, output_dir=full, pfreq=20, **opts
    )
    sim.run()
    snaps = list_snapshots(full)
    start = [p for p in snaps if read_snapshot(p)["step"] == 20][0]
    part = tmp_path / "part"
    sim2 = edacsph.Simulation.restart(start, tf=1e3, max_steps=60, output_dir=part, pfreq=20)
    assert sim2.step_count == 20 and sim2.scheme.name == scheme
    sim2.run()
    a, b = read_snapshot(snaps[-1]), read_snapshot(list_snapshots(part)[-1])
    assert a["step"] == b["step"] == 60 and a["t"] == b["t"]
    for name in a["arrays"]:
        for prop, values in a["arrays"][name].items():
            np.testing.assert_array_equal(values, b["arrays"][name][prop], err_msg=f"{name}.{prop}")
    # and the live state of both runs, every property (not only what the files hold)
    for name, pa in sim.scene.arrays().items():
        other = sim2.scene.arrays()[name]
        for prop in pa.properties:
            if prop in other:
                np.testing.assert_array_equal(pa[prop], other[prop], err_msg=f"live {name}.{prop}")


def test_selected_fields_or_float32_are_not_restartable(tmp_path):
    scene = cases.get("taylor_green").make(nx=10)
    edacsph.Simulation(
        scene,
        "edac-tv",
        tf=1e-3,
        output_dir=tmp_path,
        output_fields=["u", "p"],
        output_float32=True,
    ).run()
    snap = list_snapshots(tmp_path)[-1]
    with h5py.File(snap) as f:
        assert (
            set(f["fluid"]) == {"x", "y", "u", "p", "points"} and f["fluid/u"].dtype == np.float32
        )
        assert f.attrs["restartable"] == 0
    with pytest.raises(ValueError, match="cannot be restarted exactly"):
        edacsph.Simulation.restart(snap, tf=1.0)
    with pytest.raises(ValueError, match="no particle property 'vort'"):
        edacsph.Simulation(scene, "edac-tv", tf=1.0, output_dir=tmp_path, output_fields=["vort"])


def test_cli_restart(tmp_path, capsys):
    d = tmp_path / "run"
    assert (
        cli.main(
            [
                "run",
                "couette",
                "--nx",
                "8",
                "--max-steps",
                "30",
                "--pfreq",
                "10",
                "-d",
                str(d),
                "-q",
            ]
        )
        == 0
    )
    snap = [p for p in list_snapshots(d) if p.name.endswith("000010.h5")][0]
    d2 = tmp_path / "again"
    assert (
        cli.main(
            [
                "run",
                "couette",
                "--restart-file",
                str(snap),
                "--max-steps",
                "30",
                "-d",
                str(d2),
                "-q",
            ]
        )
        == 0
    )
    a = read_snapshot(list_snapshots(d)[-1])["arrays"]["fluid"]["u"]
    b = read_snapshot(list_snapshots(d2)[-1])["arrays"]["fluid"]["u"]
    np.testing.assert_array_equal(a, b)
    # Wrong case, changed settings, foreign file: refused with one line.
    assert cli.main(["run", "poiseuille", "--restart-file", str(snap), "-d", str(d2)]) == 2
    assert "snapshot of case 'couette'" in capsys.readouterr().err
    assert cli.main(["run", "couette", "--restart-file", str(snap), "--nx", "9"]) == 2
    assert "cannot change on restart" in capsys.readouterr().err
    foreign = tmp_path / "foreign.h5"
    with h5py.File(foreign, "w") as f:
        f["x"] = [1.0]
    assert cli.main(["run", "couette", "--restart-file", str(foreign)]) == 2
    assert "not an edacsph snapshot" in capsys.readouterr().err
    truncated = tmp_path / "trunc.h5"
    truncated.write_bytes(snap.read_bytes()[:2000])
    assert cli.main(["run", "couette", "--restart-file", str(truncated)]) == 2
    assert "not a readable HDF5" in capsys.readouterr().err
