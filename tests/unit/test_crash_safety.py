"""Crash safety with real processes: SIGKILL leaves every finished snapshot readable and no partial
file under a snapshot name; SIGINT and SIGTERM write a final snapshot and checkpoint and exit
cleanly."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

import h5py
import pytest

from edacsph.io import list_checkpoints, list_snapshots, read_snapshot

RUN = [
    sys.executable,
    "-m",
    "edacsph.cli",
    "run",
    "taylor_green",
    "--nx",
    "24",
    "--tf",
    "1000",
    "--pfreq",
    "2",
    "--checkpoint-every",
    "1",
    "--threads",
    "1",
    "-q",
]


def start(tmp_path):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    return subprocess.Popen(
        RUN + ["-d", str(tmp_path)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )


def wait_for_snapshots(tmp_path, count, timeout=120, listing=list_snapshots):
    t0 = time.time()
    while time.time() - t0 < timeout:
        if tmp_path.exists() and len(listing(tmp_path)) >= count:
            return
        time.sleep(0.05)
    raise AssertionError("the run wrote no snapshots in time")


@pytest.mark.parametrize("delay", [0.0, 0.013, 0.031])
def test_sigkill_leaves_only_complete_snapshots(tmp_path, delay):
    proc = start(tmp_path)
    wait_for_snapshots(tmp_path, 3)
    time.sleep(delay)  # land at different points of the write cycle
    proc.kill()
    proc.communicate(timeout=30)
    snaps = list_snapshots(tmp_path)
    assert len(snaps) >= 3
    for p in snaps:
        with h5py.File(p, "r") as f:  # every file with a snapshot name opens and is complete
            assert f["fluid/x"].shape == f["fluid/u"].shape
        read_snapshot(p)
    for p in list_checkpoints(tmp_path):  # checkpoints are written the same way
        read_snapshot(p)
    others = [p for p in tmp_path.iterdir() if p not in snaps and p.name != "checkpoints"]
    # Besides the snapshots: the XDMF index (also written atomically, so it parses) and hidden
    # temporaries; nothing that looks like a snapshot.
    for p in others:
        if p.suffix == ".xmf":
            ET.parse(p)
        else:
            assert p.name.startswith("."), p


@pytest.mark.parametrize("sig,name", [(signal.SIGINT, "SIGINT"), (signal.SIGTERM, "SIGTERM")])
def test_sigint_sigterm_write_final_snapshot(tmp_path, sig, name):
    proc = start(tmp_path)
    wait_for_snapshots(tmp_path, 2)
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert f"stopped by {name}" in err and "final checkpoint" in err and "Traceback" not in err
    last = read_snapshot(list_snapshots(tmp_path)[-1])
    assert last["step"] > 0
    assert read_snapshot(list_checkpoints(tmp_path)[-1])["step"] == last["step"]


def test_second_process_locked_out_until_the_first_dies(tmp_path):
    """Two processes, one folder: while the first runs, a second run (even with --overwrite) is
    refused naming the first's process id; after the first is killed (SIGKILL, no clean-up) the
    lock is gone: a restart continuing the killed run in its folder goes on, and a new run
    without --overwrite is refused because the folder holds another run."""
    proc = start(tmp_path)
    try:
        wait_for_snapshots(tmp_path, 1, listing=list_checkpoints)
        second = subprocess.run(
            RUN + ["-d", str(tmp_path), "--overwrite", "--max-steps", "4"],
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert second.returncode == 2, second.stderr
        assert f"is in use by another run (process {proc.pid})" in second.stderr
        assert second.stderr.count("\n") == 1
    finally:
        proc.kill()
        proc.communicate(timeout=30)
    last = list_checkpoints(tmp_path)[-1]
    step = read_snapshot(last)["step"]
    cont = subprocess.run(
        [*RUN[:5], "--restart-file", str(last), "--tf", "1000", "--max-steps", str(step + 2)]
        + ["-d", str(tmp_path), "--threads", "1", "-q", "--no-plots"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert cont.returncode == 0, cont.stderr
    assert read_snapshot(list_snapshots(tmp_path)[-1])["step"] == step + 2
    new = subprocess.run(
        RUN + ["-d", str(tmp_path), "--max-steps", "2"], capture_output=True, text=True, timeout=120
    )
    assert new.returncode == 2 and "checkpoints of another run" in new.stderr, new.stderr
