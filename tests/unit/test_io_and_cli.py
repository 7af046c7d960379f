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
from edacsph.io import list_checkpoints, list_snapshots, read_snapshot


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
        # an output snapshot: every field in float32, for viewing, not restartable
        assert f.attrs["kind"] == "output" and f.attrs["restartable"] == 0
        for name in ("x", "y", "u", "v", "p", "m", "rho", "au"):
            assert f["fluid"][name].dtype == np.float32, name
        np.testing.assert_array_equal(f["fluid"]["u"][:], scene.fluid.u.astype(np.float32))
    # the checkpoint at the end: the state and the carried rates in float64 (not rounded by
    # default), recomputed fields float32
    assert [p.name for p in info.checkpoints] == [snaps[-1].name]
    with h5py.File(info.checkpoints[-1], "r") as f:
        assert f.attrs["kind"] == "checkpoint" and f.attrs["restartable"] == 1
        assert f.attrs["step"] == info.steps and "points" not in f["fluid"]
        for name in ("x", "y", "u", "v", "p", "m", "au", "av", "ap"):
            assert f["fluid"][name].dtype == np.float64, name
            np.testing.assert_array_equal(f["fluid"][name][:], scene.fluid[name])
        assert f["fluid"]["rho"].dtype == np.float32  # journal form: a recomputed weight
        assert f["wall"]["p"].dtype == np.float32  # the Adami pressure, recomputed
        assert np.all(f["fluid"]["h"][:] == params["h"])
    # rates rounded on request: float32 in the checkpoint, 16 significant bits (zero low byte)
    rounded = edacsph.Simulation(
        cases.get("couette").make(nx=8, layers=3),
        "edac",
        tf=1.0,
        max_steps=3,
        output_dir=tmp_path / "rounded",
        single_precision_rates=True,
    )
    with h5py.File(rounded.run().checkpoints[-1], "r") as f:
        for name in ("au", "av", "ap"):
            assert f["fluid"][name].dtype == np.float32, name
            np.testing.assert_array_equal(f["fluid"][name][:], rounded.scene.fluid[name])
            assert not np.any(f["fluid"][name][:].view(np.uint32) & 0xFF), name
            assert np.any(f["fluid"][name][:] != 0), name
    # No temporary files left behind (the directory's lock file stays, unlocked).
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == [".edacsph.lock"]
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


# -- files that must not steer the program ---------------------------------------------------
def _real_snapshot(tmp_path, nx=10):
    d = tmp_path / "run"
    edacsph.Simulation(
        cases.get("taylor_green").make(nx=nx), "edac-tv", tf=1e3, max_steps=2, pfreq=2, output_dir=d
    ).run()
    return list_checkpoints(d)[-1]


def _files_outside(root, inside):
    return sorted(
        str(p) for p in root.rglob("*") if p.is_file() and inside not in p.parents and p != inside
    )


def test_case_attribute_never_becomes_a_path(tmp_path, capsys):
    """A snapshot whose case is '../../escaped': restart into D and plot/animate of its folder
    refuse it with one line; nothing is written outside the folders the user named."""
    snap = _real_snapshot(tmp_path)
    with h5py.File(snap, "r+") as f:
        f.attrs["case"] = "../../escaped"
    out = tmp_path / "a" / "b" / "out"
    before = set(tmp_path.rglob("*"))
    with pytest.raises(ValueError, match="cannot name a file"):
        edacsph.Simulation.restart(snap, tf=1.0, output_dir=out)
    view = list_snapshots(snap.parent.parent)[-1]  # and the output snapshot, which plots read
    with h5py.File(view, "r+") as f:
        f.attrs["case"] = "../../escaped"
    for argv in (["plot", str(view.parent)], ["animate", str(view.parent)]):
        assert cli.main(argv) == cli.EXIT_BAD_INPUT
        err = capsys.readouterr().err
        assert "cannot name a file" in err and err.count("\n") == 1
    rc = cli.main(["run", "taylor_green", "--restart-file", str(snap), "-d", str(out), "-q"])
    assert rc == cli.EXIT_BAD_INPUT
    assert "cannot name a file" in capsys.readouterr().err
    new = set(tmp_path.rglob("*")) - before
    assert not [p for p in new if p.is_file() and out not in p.parents], new
    assert not list(tmp_path.parent.glob("escaped*")) and not list(tmp_path.glob("escaped*"))


def test_declared_sizes_checked_before_reading(tmp_path):
    """Datasets declaring 10^9 values in a file of a few kB are refused before any read, in
    well under the time (and memory) reading them would take."""
    snap = _real_snapshot(tmp_path)
    with h5py.File(snap, "r+") as f:
        g = f["fluid"]
        for name in list(g):
            del g[name]
            g.create_dataset(
                name, shape=(10**9,), dtype="f8", chunks=(1 << 16,), compression="gzip"
            )
    assert snap.stat().st_size < 100_000
    import resource

    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    for call in (read_snapshot, lambda p: edacsph.Simulation.restart(p, tf=1.0)):
        with pytest.raises(ValueError, match="declares 8000000000 bytes but stores 0"):
            call(snap)
    # kB: reading one of them would have needed 8 GB
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - peak < 200_000


def test_malformed_files_one_line_exit_2(tmp_path):
    """Every malformed snapshot of the catalogue, through the command line (restart and plot): exit
    2, one line naming the file, no traceback, no HDF5 diagnostics."""
    from error_catalogue import CATALOGUE

    entries = [e for e in CATALOGUE if e.id.startswith("file-")]
    assert len(entries) >= 20
    for k, e in enumerate(entries[:6]):  # subprocesses: the stderr a user sees
        tmp = tmp_path / f"e{k}"
        tmp.mkdir()
        # make the file with the catalogue's edit, then hand it to the CLI
        with pytest.raises(ValueError):
            e.call(tmp)
        chk = tmp / "run" / "checkpoints" / "taylor_green_000002.h5"
        view = tmp / "run" / "taylor_green_000002.h5"  # both edited alike
        for argv, snap in (
            (["run", "taylor_green", "--restart-file", str(chk), "-d", str(tmp / "o")], chk),
            (["plot", str(view.parent)], view),
        ):
            proc = subprocess.run(
                [sys.executable, "-m", "edacsph.cli", *argv], capture_output=True, text=True
            )
            assert proc.returncode == 2, (e.id, argv, proc.stderr)
            assert proc.stderr.count("\n") == 1, (e.id, proc.stderr)
            assert str(snap) in proc.stderr and "Traceback" not in proc.stderr, proc.stderr


def test_bit_flips_never_give_a_traceback(tmp_path):
    """One flipped bit anywhere in a snapshot (150 seeded positions over the whole file): reading
    and restarting either succeed or raise ValueError naming the file."""
    snap = _real_snapshot(tmp_path)
    raw = snap.read_bytes()
    rng = np.random.default_rng(7)
    bad = tmp_path / "flipped.h5"
    refused = 0
    for _ in range(150):
        b = bytearray(raw)
        b[int(rng.integers(len(raw)))] ^= 1 << int(rng.integers(8))
        bad.write_bytes(bytes(b))
        try:
            read_snapshot(bad)
            edacsph.Simulation.restart(bad, tf=1.0)
        except ValueError as exc:
            assert str(bad) in str(exc)
            refused += 1
    assert refused > 50  # most flips land in structure or compressed data


# -- output directories -------------------------------------------------------------------------
def _tg_run(d, steps=2, **kw):
    sim = edacsph.Simulation(
        cases.get("taylor_green").make(nx=10),
        "edac-tv",
        tf=1e3,
        max_steps=steps,
        pfreq=1,
        output_dir=d,
        **kw,
    )
    sim.run()
    return sim


def _indexed(xmf):
    import xml.etree.ElementTree as ET

    root = ET.parse(xmf).getroot()
    return sorted(
        {item.text.split(":")[0] for item in root.iter("DataItem") if item.get("Format") == "HDF"}
    )


def test_folder_of_another_run_refused_unless_overwrite(tmp_path):
    d = tmp_path / "out"
    first = _tg_run(d, steps=3)
    old = {p: p.read_bytes() for p in list_snapshots(d) + list_checkpoints(d)}
    assert len(old) == 5  # steps 0 to 3, and the end's checkpoint
    with pytest.raises(ValueError, match="holds 4 snapshots and 1 checkpoint of another run"):
        _tg_run(d)
    assert {p: p.read_bytes() for p in list_snapshots(d) + list_checkpoints(d)} == old
    # a couette run (another case) asked to overwrite: the old run's files and index go
    sim = edacsph.Simulation(
        cases.get("couette").make(nx=8, layers=3),
        "edac",
        tf=1e3,
        max_steps=2,
        pfreq=1,
        output_dir=d,
        overwrite=True,
    )
    sim.run()
    snaps = list_snapshots(d)
    assert [p.name for p in snaps] == [f"couette_00000{k}.h5" for k in range(3)]
    assert not (d / "taylor_green.xmf").exists()
    assert [p.name for p in list_checkpoints(d)] == ["couette_000002.h5"]
    assert _indexed(d / "couette.xmf") == [p.name for p in snaps]
    for p in snaps:
        with h5py.File(p) as f:
            assert f.attrs["run_id"] == sim.run_id != first.run_id


def test_cli_overwrite_flag(tmp_path, capsys):
    d = tmp_path / "out"
    argv = ["run", "taylor_green", "--nx", "10", "--max-steps", "2", "-d", str(d), "-q"]
    assert cli.main(argv + ["--no-plots"]) == 0
    assert cli.main(argv + ["--no-plots"]) == cli.EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "holds 2 snapshots and 1 checkpoint of another run" in err and "--overwrite" in err
    assert err.count("\n") == 1
    assert cli.main(argv + ["--no-plots", "--overwrite"]) == 0


def test_restart_continues_its_own_run_in_its_folder(tmp_path):
    """A restart from step 2 into the run's own folder is allowed: it rewrites steps 3 and 4
    with the same bits, and the index lists every step once, in order."""
    d = tmp_path / "out"
    _tg_run(d, steps=4, checkpoint_every=1)
    before = {p.name: read_snapshot(p)["arrays"]["fluid"]["u"] for p in list_snapshots(d)}
    start = [p for p in list_checkpoints(d) if p.name.endswith("_000002.h5")][0]
    sim = edacsph.Simulation.restart(start, tf=1e3, max_steps=4, pfreq=1, output_dir=d)
    sim.run()
    names = [p.name for p in list_snapshots(d)]
    assert names == sorted(before)
    for p in list_snapshots(d):
        np.testing.assert_array_equal(read_snapshot(p)["arrays"]["fluid"]["u"], before[p.name])
    import xml.etree.ElementTree as ET

    steps = [g.get("Name") for g in ET.parse(d / "taylor_green.xmf").getroot().find("Domain/Grid")]
    assert steps == [f"step_00000{k}" for k in range(5)]
    # the index the restart kept (two read from the files, three appended) is the full rebuild
    from edacsph.io import write_xdmf

    kept = (d / "taylor_green.xmf").read_bytes()
    assert write_xdmf(d).read_bytes() == kept


def test_stray_files_neither_break_nor_join_the_run(tmp_path):
    """A file named like a snapshot that is not one (notes_000001.h5, garbage) or an HDF5 file of
    another program: the run writes every snapshot, indexes only its own, leaves them alone."""
    d = tmp_path / "out"
    d.mkdir()
    (d / "notes_000001.h5").write_bytes(b"my notes")
    with h5py.File(d / "other_000003.h5", "w") as f:
        f["data"] = [1.0, 2.0]
    sim = _tg_run(d, steps=3)
    assert len(sim.info.snapshots) == 4
    assert _indexed(d / "taylor_green.xmf") == [p.name for p in sim.info.snapshots]
    assert (d / "notes_000001.h5").read_bytes() == b"my notes"
    assert (d / "other_000003.h5").exists()


def test_restart_from_snapshots_without_run_id(tmp_path):
    """Snapshots written before run ids: a restart from one continues in its folder (the case's
    snapshots without an id count as its run), a new run there is refused."""
    d = tmp_path / "out"
    _tg_run(d, steps=3, checkpoint_every=1)
    for p in list_snapshots(d) + list_checkpoints(d):
        with h5py.File(p, "r+") as f:
            del f.attrs["run_id"]
    with pytest.raises(ValueError, match="holds 4 snapshots and 3 checkpoints of another run"):
        _tg_run(d)
    start = [p for p in list_checkpoints(d) if p.name.endswith("_000001.h5")][0]
    edacsph.Simulation.restart(start, tf=1e3, max_steps=3, pfreq=1, output_dir=d).run()
    assert [p.name for p in list_snapshots(d)] == [f"taylor_green_00000{k}.h5" for k in range(4)]
    assert _indexed(d / "taylor_green.xmf") == [p.name for p in list_snapshots(d)]


def test_second_simulation_in_one_process(tmp_path):
    """Two Simulation objects, one folder, one process: the second is refused while the first
    holds the folder (built, not yet run: it may write at any time), with a message saying so;
    after the first's close(), the folder is free (with overwrite for the first's t = 0 file)."""
    d = tmp_path / "out"
    scene = cases.get("taylor_green").make(nx=10)
    first = edacsph.Simulation(scene, "edac-tv", tf=1e3, max_steps=1, output_dir=d)
    first.write()
    with pytest.raises(ValueError, match="another Simulation of this process"):
        _tg_run(d, overwrite=True)
    first.close()
    assert len(_tg_run(d, overwrite=True).info.snapshots) == 3


@pytest.mark.parametrize("case,key", [("hydrostatic_tank", "H"), ("duct", "fx")])
def test_case_numbers_in_a_snapshot_are_checked(tmp_path, case, key):
    """The numbers a case's errors and figures read from a snapshot's params are checked when
    it is read (they were checked only for the first five cases)."""
    scene = edacsph.cases.get(case).make(nx=6)
    sim = edacsph.Simulation(scene, "edac", tf=1.0, output_dir=tmp_path, max_steps=1)
    sim.run()
    path = sim.info.snapshots[-1]
    with h5py.File(path, "r+") as f:
        params = json.loads(f.attrs["params"])
        params[key] = "1.0"
        f.attrs["params"] = json.dumps(params)
    with pytest.raises(ValueError, match=f"params {key} = '1.0' is not a"):
        read_snapshot(path)
