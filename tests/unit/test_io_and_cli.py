"""Snapshots (layout, atomic write) and the command line (run, cases, errors)."""

from __future__ import annotations

import json
import subprocess
import sys

import h5py
import numpy as np
import pytest

import edacsph
from edacsph import cases, cli
from edacsph.io import list_snapshots, read_snapshot


def test_snapshot_layout_contract(tmp_path):
    scene = cases.get("couette").make(nx=8, layers=3)
    sim = edacsph.Simulation(scene, "edac", tf=1.0, output_dir=tmp_path, pfreq=10)
    info = sim.run()
    snaps = list_snapshots(tmp_path)
    assert snaps == info.snapshots
    assert snaps[0].name == "couette_000000.h5"
    assert len(snaps) == info.steps // 10 + 1 + (info.steps % 10 != 0)
    with h5py.File(snaps[-1], "r") as f:
        for key in ("t", "step", "dim", "scheme", "case", "params", "scheme_options", "numerics"):
            assert key in f.attrs
        assert f.attrs["step"] == info.steps and np.isclose(f.attrs["t"], 1.0)
        assert f.attrs["dim"] == 2 and f.attrs["scheme"] == "edac" and f.attrs["case"] == "couette"
        # the scene's parameters, the scheme's options and the derived numbers, apart
        assert json.loads(f.attrs["params"]) == scene.params
        assert json.loads(f.attrs["scheme_options"]) == sim.scheme.options()
        params = json.loads(f.attrs["numerics"])
        for key in ("nu", "rho0", "c0", "h", "dx", "dt", "nu_edac"):
            assert key in params, key
        assert set(f.keys()) == {"fluid", "wall"}
        for name in ("x", "y", "u", "v", "p", "rho", "m", "h"):
            for arr in ("fluid", "wall"):
                assert f[arr][name].ndim == 1 and f[arr][name].shape == (len(scene.arrays()[arr]),)
        # the state in float64; the carried rates exactly in float32; recomputed fields float32
        for name in ("x", "y", "u", "v", "p", "m"):
            assert f["fluid"][name].dtype == np.float64, name
        for name in ("au", "av", "ap"):
            assert f["fluid"][name].dtype == np.float32, name
            np.testing.assert_array_equal(f["fluid"][name][:], scene.fluid[name])
            # 16 significant bits by default: the low byte of every value is zero
            assert not np.any(f["fluid"][name][:].view(np.uint32) & 0xFF), name
            assert np.any(f["fluid"][name][:] != 0), name
        assert f["fluid"]["rho"].dtype == np.float32  # journal form: a recomputed weight
        assert f["wall"]["p"].dtype == np.float32  # the Adami pressure, recomputed
        assert np.all(f["fluid"]["h"][:] == params["h"])
        np.testing.assert_array_equal(f["fluid"]["u"][:], scene.fluid.u)
    # No temporary files left behind.
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]
    snap = read_snapshot(snaps[-1])
    assert snap["params"]["U"] == scene.params["U"]
    assert set(snap["arrays"]["fluid"]) >= {"x", "y", "u", "v", "p", "rho", "m"}


def test_read_snapshot_rejects_foreign_file(tmp_path):
    bad = tmp_path / "x.h5"
    bad.write_bytes(b"not hdf5 at all")
    with pytest.raises(ValueError, match="not a readable HDF5"):
        read_snapshot(bad)
    other = tmp_path / "y.h5"
    with h5py.File(other, "w") as f:
        f["a"] = [1, 2]
    with pytest.raises(ValueError, match="not an edacsph snapshot"):
        read_snapshot(other)


def test_unwritable_output_directory_fails_before_compute(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    scene = cases.get("taylor_green").make(nx=8)
    with pytest.raises(ValueError, match="not writable"):
        edacsph.Simulation(scene, "edac-tv", tf=1.0, output_dir=blocker / "sub")


def test_cli_run_and_cases(tmp_path, capsys):
    assert cli.main(["cases"]) == 0
    out = capsys.readouterr().out
    for name in cases.names():
        assert name in out
    rc = cli.main(
        [
            "run",
            "taylor_green",
            "--nx",
            "10",
            "--tf",
            "0.01",
            "-d",
            str(tmp_path),
            "-q",
            "--pfreq",
            "5",
            "--threads",
            "1",
        ]
    )
    assert rc == 0
    assert capsys.readouterr().out == ""
    snaps = list_snapshots(tmp_path)
    assert snaps[0].name.endswith("_000000.h5") and len(snaps) >= 2
    assert read_snapshot(snaps[-1])["t"] == pytest.approx(0.01)


@pytest.mark.parametrize(
    "argv,msg",
    [
        (["run", "nocase"], "unknown case 'nocase'"),
        (["run", "taylor_green", "--scheme", "bogus"], "unknown scheme 'bogus'"),
        (["run", "poiseuille", "--perturb", "0.1"], "has no option --perturb"),
        (["run", "taylor_green", "--kernel", "gauss"], "unknown kernel"),
        (["run", "taylor_green", "--form", "seed", "--scheme", "edac-tv"], "has no option --form"),
    ],
)
def test_cli_bad_input_exits_with_message(argv, msg, capsys, tmp_path):
    rc = cli.main(argv + ["-d", str(tmp_path)])
    assert rc == cli.EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert msg in err and "Traceback" not in err and err.count("\n") == 1


@pytest.mark.parametrize(
    "flag,value",
    [
        ("--nx", "0"),
        ("--nx", "ten"),
        ("--tf", "-1"),
        ("--pfreq", "0"),
        ("--threads", "-2"),
        ("--re", "nan"),
    ],
)
def test_cli_flag_values_out_of_range(flag, value):
    proc = subprocess.run(
        [sys.executable, "-m", "edacsph.cli", "run", "taylor_green", flag, value],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    assert "expected" in proc.stderr and "Traceback" not in proc.stderr
