"""The run loop refuses bad set-ups before computing and stops blow-ups with a clear message."""

from __future__ import annotations

import numpy as np
import pytest

import edacsph
from edacsph import cases
from edacsph.io import list_snapshots


def tg(nx=10):
    return cases.get("taylor_green").make(nx=nx)


@pytest.mark.parametrize(
    "kw,msg",
    [
        (dict(tf=-1.0), "tf must be"),
        (dict(tf=float("nan")), "tf must be"),
        (dict(tf=1.0, dt=0.0), "dt must be"),
        (dict(tf=1.0, dt=-1e-3), "dt must be"),
        (dict(tf=1.0, pfreq=0), "pfreq"),
        (dict(tf=1.0, max_steps=-1), "max_steps"),
        (dict(tf=1.0, threads=0), "threads"),
    ],
)
def test_bad_run_settings(kw, msg):
    with pytest.raises(ValueError, match=msg):
        edacsph.Simulation(tg(), "edac-tv", **kw)


def test_unknown_scheme_and_options():
    with pytest.raises(ValueError, match="unknown scheme 'sph'"):
        edacsph.Simulation(tg(), "sph", tf=1.0)
    with pytest.raises(ValueError, match="unknown EDAC form"):
        edacsph.Simulation(tg(), "edac", tf=1.0, form="paper")
    with pytest.raises(ValueError, match="alpha"):
        edacsph.Simulation(tg(), "edac", tf=1.0, alpha=-1.0)


def test_kernel_support_too_large_for_periodic_box():
    with pytest.raises(ValueError, match="too large for the periodic axis x"):
        edacsph.Simulation(tg(nx=4), "edac", tf=1.0, hdx=1.0)


def test_nan_and_outside_particles_refused():
    sc = tg()
    sc.fluid.u[3] = np.nan
    with pytest.raises(ValueError, match="fluid particle 3: property 'u' is nan"):
        edacsph.Simulation(sc, "edac-tv", tf=1.0)
    ch = cases.get("poiseuille").make(nx=10, layers=3)
    ch.fluid.y[5] = 5.0
    with pytest.raises(ValueError, match="fluid particle 5 lies outside the domain along y"):
        edacsph.Simulation(ch, "edac", tf=1.0)
    ch = cases.get("poiseuille").make(nx=10, layers=3)
    ch.fluid.m[2] = 0.0
    with pytest.raises(ValueError, match="m must be positive"):
        edacsph.Simulation(ch, "edac", tf=1.0)


def test_blow_up_stops_with_message_and_keeps_last_snapshot(tmp_path):
    """A time step 50x the stable one: the run must stop with a message naming step, time and
    quantity, and the snapshots and checkpoints written before remain readable."""
    sc = cases.get("poiseuille").make(nx=10, layers=3)
    sim = edacsph.Simulation(sc, "edac", tf=1e4, output_dir=tmp_path, pfreq=2, checkpoint_every=1)
    sim.dt *= 50
    with pytest.raises(
        edacsph.BlowUpError,
        match=r"blow-up at step \d+, t = .*(non-finite|escaped|outside the box|not finite|beyond)",
    ) as exc:
        sim.run()
    snaps = list_snapshots(tmp_path)
    assert snaps
    from edacsph.io import list_checkpoints, read_snapshot

    last = read_snapshot(snaps[-1])
    for arr in last["arrays"]["fluid"].values():
        assert np.isfinite(arr).all()
    # a checkpoint at every output step before the blow-up, none after: the last good state
    bad = int(str(exc.value).split("step ")[1].split(",")[0])
    chk = list_checkpoints(tmp_path)
    assert [read_snapshot(p)["step"] for p in chk] == list(range(2, bad, 2))
    for p in chk:
        for arr in read_snapshot(p)["arrays"]["fluid"].values():
            assert np.isfinite(arr).all()


def test_a_failed_run_releases_its_output_folder(tmp_path):
    """A blow-up used to leave the folder locked by the dead Simulation, so a second run into it
    in the same process was refused even with overwrite=True."""
    scene = edacsph.cases.get("taylor_green").make(nx=10)
    sim = edacsph.Simulation(scene, "edac-tv", tf=1.0, output_dir=tmp_path, max_steps=5)
    scene.fluid.u[3] = np.nan
    with pytest.raises(edacsph.BlowUpError):
        sim.run()
    again = edacsph.Simulation(
        edacsph.cases.get("taylor_green").make(nx=10),
        "edac-tv",
        tf=1.0,
        output_dir=tmp_path,
        max_steps=2,
        overwrite=True,
    )
    assert again.run().steps == 2
