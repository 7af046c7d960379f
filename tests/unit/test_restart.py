"""Exact restart: a run restarted from the checkpoint at step k reaches, at step n, the same bits
as the uninterrupted run; output snapshots are for viewing and refuse a restart."""

from __future__ import annotations

import json
from pathlib import Path

import h5py
import numpy as np
import pytest

import edacsph
from edacsph import cases, cli
from edacsph.io import list_checkpoints, list_snapshots, read_snapshot

SETUPS = [
    ("taylor_green", "edac-tv", dict(nx=12), {}),
    ("taylor_green", "edac", dict(nx=12), dict(form="seed")),
    ("couette", "edac", dict(nx=8, layers=3), {}),
    ("dam_break", "edac", dict(nx=6), dict(hdx=1.3, clamp_wall_pressure=True)),
    ("cavity", "tvf", dict(nx=10), {}),
    ("poiseuille", "wcsph", dict(nx=8, layers=3), {}),
    ("poiseuille", "wcsph", dict(nx=8, layers=3), dict(viscosity=False, delta=0.1)),
    ("taylor_green", "wcsph", dict(nx=12), {}),
    ("taylor_green", "tvf", dict(nx=12), dict(pb_factor=0.5)),
    ("taylor_green", "edac-c", dict(nx=12), {}),
    ("couette", "edac-c", dict(nx=8, layers=4), {}),
    ("couette", "edac-c", dict(nx=8, layers=4), dict(ghost_velocity="linear")),
]


@pytest.mark.parametrize(
    "case,scheme,make,opts", SETUPS, ids=[f"{s[0]}-{s[1]}-{len(s[3])}" for s in SETUPS]
)
def test_restart_is_bitwise(tmp_path, case, scheme, make, opts):
    mod = cases.get(case)
    full = tmp_path / "full"
    sim = edacsph.Simulation(
        mod.make(**make),
        scheme,
        tf=1e6,
        max_steps=60,
        output_dir=full,
        pfreq=20,
        checkpoint_every=1,
        **opts,
    )
    sim.run()
    snaps = list_checkpoints(full)
    assert [read_snapshot(p)["step"] for p in snaps] == [20, 40, 60]
    start = snaps[0]
    part = tmp_path / "part"
    sim2 = edacsph.Simulation.restart(start, tf=1e6, max_steps=60, output_dir=part, pfreq=20)
    assert sim2.step_count == 20 and sim2.scheme.name == scheme
    # what was written is restored, each set apart: the scene's parameters exactly as the scene
    # had them (WCSPH's viscosity=False does not zero the scene's nu), the scheme's options and
    # the derived parameters
    assert sim2.scene.params == sim.scene.params
    assert sim2.scheme.options() == sim.scheme.options()
    assert sim2.numerics == sim.numerics
    sim2.run()
    a, b = read_snapshot(snaps[-1]), read_snapshot(list_checkpoints(part)[-1])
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


def test_output_snapshots_refuse_a_restart_naming_the_newest_checkpoint(tmp_path):
    """Output snapshots are float32 views, not restartable: a restart from one is refused in one
    line naming its run's newest checkpoint, or saying there is none."""
    d = tmp_path / "run"
    sim = edacsph.Simulation(
        cases.get("taylor_green").make(nx=10),
        "edac-tv",
        tf=1e3,
        max_steps=6,
        pfreq=2,
        checkpoint_every=2,
        output_dir=d,
    )
    sim.run()
    out = list_snapshots(d)
    assert [p.name for p in out] == [f"taylor_green_{k:06d}.h5" for k in (0, 2, 4, 6)]
    with h5py.File(out[1]) as f:
        assert f.attrs["restartable"] == 0 and f.attrs["kind"] == "output"
        # every field in float32 (h, one constant, compresses to nothing whatever its dtype)
        assert {f["fluid"][k].dtype for k in f["fluid"] if k != "h"} == {np.dtype(np.float32)}
    with h5py.File(list_checkpoints(d)[0]) as f:
        assert f.attrs["restartable"] == 1 and f.attrs["kind"] == "checkpoint"
        assert f["fluid/x"].dtype == f["fluid/u"].dtype == f["fluid/au"].dtype == np.float64
    newest = d / "checkpoints" / "taylor_green_000006.h5"
    with pytest.raises(ValueError) as exc:
        edacsph.Simulation.restart(out[1], tf=1.0)
    msg = str(exc.value)
    assert "output snapshot" in msg and f"newest checkpoint, {newest}" in msg and "\n" not in msg
    for p in list_checkpoints(d):
        p.unlink()
    with pytest.raises(ValueError, match="holds no checkpoint of its run"):
        edacsph.Simulation.restart(out[1], tf=1.0)
    assert cli.main(["run", "taylor_green", "--restart-file", str(out[1])]) == 2


class _StopAt:
    """A writer that sends this process SIGINT after step ``step``, as a user's Ctrl-C would."""

    every = 1

    def __init__(self, step: int) -> None:
        self.step = step

    def attach(self, sim) -> None:
        pass

    def sample(self, sim) -> None:
        if sim.step_count == self.step:
            import os
            import signal

            os.kill(os.getpid(), signal.SIGINT)

    def flush(self, sim) -> None:
        pass


def test_checkpoint_cadence_every_k_outputs_end_and_interrupt(tmp_path):
    """Checkpoints every K output snapshots, at the end of a run and when it is stopped by a
    signal; a restart from the interrupted run's last checkpoint reaches the bits of the run
    never stopped. Only output snapshots are in the XDMF index."""

    def make(d, **kw):
        return edacsph.Simulation(
            cases.get("taylor_green").make(nx=10), "edac", tf=1e3, output_dir=d, pfreq=2, **kw
        )

    steps = lambda paths: [read_snapshot(p)["step"] for p in paths]  # noqa: E731
    full = make(tmp_path / "full", max_steps=11, checkpoint_every=2)
    info = full.run()
    assert steps(list_snapshots(tmp_path / "full")) == [0, 2, 4, 6, 8, 10, 11]
    assert steps(list_checkpoints(tmp_path / "full")) == [4, 8, 11] == steps(info.checkpoints)
    import re

    xmf = (tmp_path / "full" / "taylor_green.xmf").read_text()
    indexed = set(re.findall(r">([^<>]*\.h5):", xmf))
    assert indexed == {p.name for p in list_snapshots(tmp_path / "full")}
    assert steps(make(tmp_path / "end", max_steps=5, checkpoint_every=0).run().checkpoints) == [5]
    stopped = make(tmp_path / "stop", max_steps=11, checkpoint_every=2, writers=[_StopAt(5)])
    with pytest.raises(edacsph.simulation.Interrupted, match="final checkpoint .*000005.h5"):
        stopped.run()
    assert steps(list_checkpoints(tmp_path / "stop")) == [4, 5]
    again = edacsph.Simulation.restart(
        list_checkpoints(tmp_path / "stop")[-1], tf=1e3, max_steps=11, output_dir=tmp_path / "stop"
    )
    again.run()
    for prop in full.scene.fluid.properties:
        np.testing.assert_array_equal(full.scene.fluid[prop], again.scene.fluid[prop], prop)
    with pytest.raises(ValueError, match="checkpoint_every must be a non-negative integer"):
        make(tmp_path / "bad", checkpoint_every=-1)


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
                "--checkpoint-every",
                "1",
                "-d",
                str(d),
                "-q",
            ]
        )
        == 0
    )
    snap = [p for p in list_checkpoints(d) if p.name.endswith("000010.h5")][0]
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
    a = read_snapshot(list_checkpoints(d)[-1])["arrays"]["fluid"]["u"]
    b = read_snapshot(list_checkpoints(d2)[-1])["arrays"]["fluid"]["u"]
    np.testing.assert_array_equal(a, b)
    # a restarted run ends as a started one: its figures in its folder
    assert (d2 / "couette_comparison.png").exists() and (d2 / "couette_p.png").exists()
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


def test_one_scheme_object_serves_two_simulations():
    """The second Simulation must not change the first's scheme (gravity, sound speed, nu)."""
    scheme = edacsph.schemes.WCSPH(av_alpha=0.05)
    before = scheme.options()

    def channel():
        return cases.get("poiseuille").make(nx=8, layers=3)

    first = edacsph.Simulation(channel(), scheme, tf=1e3, max_steps=10)
    other = cases.get("dam_break").make(nx=6)
    second = edacsph.Simulation(other, scheme, tf=1e3, max_steps=10)
    assert first.scheme is not second.scheme and scheme.p == {} and scheme.options() == before
    assert first.scheme.p["g"] != second.scheme.p["g"]
    first.run()
    alone = edacsph.Simulation(
        channel(), edacsph.schemes.WCSPH(av_alpha=0.05), tf=1e3, max_steps=10
    )
    alone.run()
    for prop in first.scene.fluid.properties:
        np.testing.assert_array_equal(first.scene.fluid[prop], alone.scene.fluid[prop], prop)


FORMAT2 = Path(__file__).resolve().parents[1] / "data" / "format2"


@pytest.mark.parametrize(
    "tag,case,make,scheme,opts",
    [
        ("wcsph_noviscosity", "poiseuille", dict(nx=6, layers=3), "wcsph", dict(viscosity=False)),
        (
            "edac_seed",
            "taylor_green",
            dict(nx=8, perturb=0.1),
            "edac",
            # wall_pushes_only: the file carries the old default, None ("as clamp_wall_pressure")
            dict(form="seed", alpha=0.4, wall_pushes_only=None),
        ),
    ],
)
def test_format2_snapshot_restarts(tmp_path, tag, case, make, scheme, opts):
    """Snapshots of format 2 (scene, scheme and derived parameters merged in ``params``, old
    option names and values) written by the version before: tests/data/format2/make_format2.py."""
    start = FORMAT2 / f"{tag}_000010.h5"
    fresh = cases.get(case).make(**make)
    sim = edacsph.Simulation.restart(start, tf=1e3, max_steps=20, output_dir=tmp_path / "a")
    assert sim.step_count == 10
    assert sim.scene.params == fresh.params  # nu is the scene's, no scheme keys leak in
    assert sim.scheme.options() == type(sim.scheme)(**opts).options()
    legacy = read_snapshot(start)["params"]
    assert sim.dt == legacy["dt"] and sim.rate_bits == legacy["rate_bits"]
    sim.run()
    # continued once more through a snapshot of the current format: the same bits
    mid = edacsph.Simulation.restart(start, tf=1e3, max_steps=15, output_dir=tmp_path / "b")
    mid.run()
    again = edacsph.Simulation.restart(
        list_checkpoints(tmp_path / "b")[-1], tf=1e3, max_steps=20, output_dir=tmp_path / "c"
    )
    again.run()
    assert again.scene.params == fresh.params
    for prop in sim.scene.fluid.properties:
        np.testing.assert_array_equal(sim.scene.fluid[prop], again.scene.fluid[prop], prop)
    # where this build reproduces the old run's bits (same arithmetic: same machine and build
    # flags), the restart continues it bitwise
    ref = edacsph.Simulation(
        cases.get(case).make(**make),
        scheme,
        tf=1e3,
        max_steps=10,
        single_precision_rates=legacy["single_precision_rates"],
        rate_bits=legacy["rate_bits"],
        **opts,
    )
    ref.run()
    old10 = read_snapshot(start)["arrays"]["fluid"]
    if not all(np.array_equal(np.sort(old10[k]), np.sort(ref.scene.fluid[k])) for k in ("x", "u")):
        pytest.skip("this build's arithmetic differs from the one that wrote the snapshots")
    old20 = read_snapshot(FORMAT2 / f"{tag}_000020.h5")["arrays"]["fluid"]
    new20 = read_snapshot(list_checkpoints(tmp_path / "a")[-1])["arrays"]["fluid"]
    for prop, values in old20.items():
        np.testing.assert_array_equal(values, new20[prop], err_msg=prop)


def test_restart_refuses_numerics_that_do_not_follow(tmp_path):
    sim = edacsph.Simulation(
        cases.get("taylor_green").make(nx=10), "edac-tv", tf=1e3, max_steps=2, output_dir=tmp_path
    )
    sim.run()
    snap = list_checkpoints(tmp_path)[-1]
    import json

    with h5py.File(snap, "r+") as f:
        numerics = json.loads(f.attrs["numerics"])
        numerics["c0"] *= 2
        f.attrs["numerics"] = json.dumps(numerics)
    with pytest.raises(ValueError, match="used c0 = .* cannot be restarted exactly"):
        edacsph.Simulation.restart(snap, tf=1.0)


def test_cli_restart_accepts_the_same_command_and_refuses_changes(tmp_path, capsys):
    d = tmp_path / "run"
    same = ["run", "couette", "--nx", "8", "--re", "50", "--edac-alpha", "0.4", "--hdx", "1.1"]
    same += ["--no-wall-pushes-only", "--kernel", "quintic"]
    tail = ["--max-steps", "30", "--pfreq", "10", "--checkpoint-every", "1", "-q", "--no-plots"]
    assert cli.main([*same, *tail, "-d", str(d)]) == 0
    snap = str([p for p in list_checkpoints(d) if p.name.endswith("000010.h5")][0])
    # the same command with --restart-file added, old spellings included
    d2 = tmp_path / "again"
    assert cli.main([*same, *tail, "-d", str(d2), "--restart-file", snap]) == 0
    a = read_snapshot(list_checkpoints(d)[-1])["arrays"]["fluid"]
    b = read_snapshot(list_checkpoints(d2)[-1])["arrays"]["fluid"]
    for prop in a:
        np.testing.assert_array_equal(a[prop], b[prop], err_msg=prop)
    old = ["run", "couette", "--alpha", "0.4", "--form", "journal", "--kernel", "QuinticSpline"]
    assert cli.main([*old, *tail, "-d", str(tmp_path / "old"), "--restart-file", snap]) == 0
    capsys.readouterr()
    # a real change: one line naming the flag, the snapshot's value and the given one
    for flags, words in [
        (["--nx", "9"], ["--nx 9 cannot change on restart", "dx = 0.125", "dx = 0.111"]),
        (["--re", "60"], ["--re 60.0 cannot change on restart", "Re = 50.0", "Re = 60.0"]),
        (["--edac-alpha", "0.5"], ["--edac-alpha cannot change", "edac_alpha = 0.4", "0.5"]),
        (["--alpha", "0.5"], ["--edac-alpha cannot change", "edac_alpha = 0.4", "0.5"]),
        (["--form", "seed"], ["--form cannot change", "'journal'", "'preprint'"]),
        (["--wall-pushes-only"], ["--wall-pushes-only cannot change", "False", "True"]),
        (["--dt", "1e-4"], ["--dt cannot change", "0.0001"]),
        (["--pb-factor", "1"], ["scheme 'edac' has no option --pb-factor"]),
    ]:
        rc = cli.main(["run", "couette", "--restart-file", snap, *flags, "-d", str(tmp_path / "x")])
        err = capsys.readouterr().err
        assert rc == cli.EXIT_BAD_INPUT and err.count("\n") == 1, err
        for w in words:
            assert w in err, (w, err)


@pytest.mark.parametrize(
    "case,flags",
    [
        # nx + 1 would make H = 0.5 no whole number of dx: the check must find another probe
        ("hydrostatic_tank", ["--nx", "10"]),
        ("dam_break", ["--nx", "10", "--H", "0.3", "--tank", "2"]),
    ],
)
def test_cli_restart_accepts_the_same_command_where_h_is_a_multiple_of_dx(
    tmp_path, capsys, case, flags
):
    """Cases whose depth must be a whole number of dx accept their own command on restart, and
    still refuse a change of nx, of the depth and of the wall layers."""
    d = tmp_path / "run"
    tail = ["--max-steps", "4", "--pfreq", "2", "--checkpoint-every", "1", "-q", "--no-plots"]
    assert cli.main(["run", case, *flags, *tail, "-d", str(d)]) == 0
    snap = str(d / "checkpoints" / f"{case}_000002.h5")
    capsys.readouterr()
    again = ["run", case, *flags, *tail, "-d", str(tmp_path / "again"), "--restart-file", snap]
    assert cli.main(again) == 0, capsys.readouterr().err
    for change, words in [
        (["--nx", "20"], ["--nx 20 cannot change on restart", "dx = 0.05", "dx = 0.1"]),
        (["--H", "0.4"], ["--H 0.4 cannot change on restart", "H = 0.4 where"]),
        (["--layers", "5"], ["--layers 5 cannot change on restart", "wall particles"]),
    ]:
        rc = cli.main([*again, *change])
        err = capsys.readouterr().err
        assert rc == cli.EXIT_BAD_INPUT and err.count("\n") == 1, err
        for w in words:
            assert w in err, (w, err)


def test_restart_reports_program_errors_as_they_are(tmp_path):
    """A scheme option given to restart is refused as such (the checkpoint fixes the scheme),
    not reported as a scheme-object misuse or a damaged file."""
    scene = cases.get("taylor_green").make(nx=10)
    sim = edacsph.Simulation(scene, "edac-tv", tf=1.0, output_dir=tmp_path, max_steps=2)
    sim.run()
    chk = sim.info.checkpoints[-1]
    with pytest.raises(
        ValueError,
        match="takes the scheme and its options from the checkpoint; edac_alpha cannot be given",
    ) as err:
        edacsph.Simulation.restart(chk, tf=1.0, edac_alpha=0.3)
    assert "cannot restart from this snapshot" not in str(err.value)
    assert edacsph.Simulation.restart(chk, tf=1.0, pfreq=7).pfreq == 7


def test_cli_restart_refuses_a_tf_already_reached(tmp_path, capsys, monkeypatch):
    """A run stopped past the case's default tf, restarted without --tf, would end at once and
    report "done": the restart refuses it in one line (exit 2), as it does a --tf not after the
    checkpoint's time, and leaves the run's files as they were; with a later --tf it continues."""
    d = tmp_path / "run"
    assert cli.main(["run", "taylor_green", "--nx", "10", "--tf", "0.02", "-q", "-d", str(d)]) == 0
    chk = list_checkpoints(d)[-1]
    before = {p: p.stat().st_mtime_ns for p in d.rglob("*") if p.is_file()}
    restart = ["run", "taylor_green", "--restart-file", str(chk), "-q", "-d", str(d)]
    case = cases.get("taylor_green")
    monkeypatch.setattr(case, "tf", 0.01)  # as if the run had gone past the case's default end
    for extra, given in (([], "the case's default tf = 0.01"), (["--tf", "0.02"], "--tf 0.02")):
        assert cli.main([*restart, *extra]) == cli.EXIT_BAD_INPUT
        err = capsys.readouterr().err
        assert f"{given} is not after the checkpoint's time" in err and err.count("\n") == 1, err
    assert {p: p.stat().st_mtime_ns for p in d.rglob("*") if p.is_file()} == before
    assert cli.main([*restart, "--tf", "0.03"]) == 0


def test_a_file_written_before_ghost_velocity_restarts_with_adamis_walls(tmp_path):
    """edac-c's walls became linear by default after files were written without the option:
    such a file ran with Adami's mirror, so its restart must too, and continue it bitwise."""
    mod = cases.get("couette")
    full = tmp_path / "full"
    sim = edacsph.Simulation(
        mod.make(nx=8, layers=4),
        "edac-c",
        tf=1e6,
        max_steps=40,
        output_dir=full,
        pfreq=20,
        checkpoint_every=1,
        ghost_velocity="adami",
    )
    sim.run()
    start, end = list_checkpoints(full)[:2]
    with h5py.File(start, "r+") as f:  # as the files written before the option
        options = json.loads(f.attrs["scheme_options"])
        del options["ghost_velocity"]
        f.attrs["scheme_options"] = json.dumps(options)
    sim2 = edacsph.Simulation.restart(start, tf=1e6, max_steps=40, output_dir=tmp_path / "part")
    assert sim2.scheme.ghost_velocity == "adami"
    sim2.run()
    a, b = read_snapshot(end), read_snapshot(list_checkpoints(tmp_path / "part")[-1])
    for prop, values in a["arrays"]["fluid"].items():
        np.testing.assert_array_equal(values, b["arrays"]["fluid"][prop], err_msg=prop)
