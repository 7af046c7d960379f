"""A run too large for the machine is refused, with the estimate and what the machine has,
before its particles are allocated; checks that can be made before stepping are made there."""

from __future__ import annotations

import subprocess
import sys
import time

import pytest

import edacsph
from edacsph import _memory, cases, schemes

pytestmark = pytest.mark.usefixtures("one_thread")
TG = cases.get("taylor_green")


def _cli(*argv, cwd):
    return subprocess.run(
        [sys.executable, "-m", "edacsph.cli", *argv], capture_output=True, text=True, cwd=cwd
    )


def test_cli_huge_nx_refused_at_once(tmp_path):
    """--nx 20000 (4e8 particles) was killed by the kernel after allocating for minutes."""
    t0 = time.perf_counter()
    proc = _cli("run", "taylor_green", "--nx", "20000", "-d", str(tmp_path / "o"), cwd=tmp_path)
    assert proc.returncode == 2
    assert "a run of 400,000,000 particles with edac-tv would need about" in proc.stderr
    assert "GiB available (MemAvailable)" in proc.stderr
    assert proc.stderr.count("\n") == 1
    assert time.perf_counter() - t0 < 30
    assert not (tmp_path / "o").exists()


def test_lattice_refused_without_a_run(monkeypatch):
    with pytest.raises(ValueError, match="a lattice of 40,000,000,000 points would need"):
        TG.make(nx=200_000)


def test_budget_counts_the_run_not_only_the_lattice(monkeypatch):
    """With 150 MB available a 600 x 600 lattice fits (about 40 MB) but its EDAC-TV run (about
    140 MB, x 1.25 headroom) does not: refused inside make(), before the particle arrays exist."""
    monkeypatch.setattr(_memory, "available_bytes", lambda: 1.5e8)
    TG.make(nx=600)
    with pytest.raises(ValueError, match="a run of 360,000 particles with edac-tv"):
        with _memory.memory_budget(schemes.get("edac-tv")):
            TG.make(nx=600)


def test_simulation_checks_its_own_scene(monkeypatch):
    scene = TG.make(nx=20)
    monkeypatch.setattr(_memory, "available_bytes", lambda: 1e5)
    with pytest.raises(ValueError, match=r"a run of 400 particles with edac-tv would need about"):
        edacsph.Simulation(scene, "edac-tv", tf=1.0)


def test_estimate_scales_with_the_scheme():
    light = _memory.bytes_per_particle(schemes.get("tvf"), 2)
    heavy = _memory.bytes_per_particle(schemes.get("edac-tv"), 2)
    wide = _memory.bytes_per_particle(schemes.get("edac", hdx=1.3), 2)
    assert light < heavy and _memory.bytes_per_particle(schemes.get("edac"), 2) < wide
    # a 2-byte index per neighbour (the narrow list): the 3D support holds about 113 lattice
    # neighbours, 2D 28; with a skin, 4 bytes
    edac = schemes.get("edac")
    n2, n3 = _memory.neighbours(edac, 2), _memory.neighbours(edac, 3)
    grow = _memory.bytes_per_particle(edac, 3) - _memory.bytes_per_particle(edac, 2)
    assert 2 * (n3 - n2) < grow < 4 * (n3 - n2)
    wide = _memory.bytes_per_particle(edac, 3, skin=1e-9) - _memory.bytes_per_particle(edac, 3)
    assert 2 * n3 < wide


def test_cavity_without_reference_is_told_before_the_run(tmp_path):
    """Ghia et al. tabulate no Re = 150: the comparison used to fail after the whole run (exit
    2); the run now says so up front and goes ahead."""
    proc = _cli(
        "run",
        "cavity",
        "--nx",
        "10",
        "--re",
        "150",
        "--tf",
        "0.01",
        "--no-plots",
        "-d",
        str(tmp_path / "o"),
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    note = next(i for i, line in enumerate(lines) if "no reference at Re = 150" in line)
    done = next(i for i, line in enumerate(lines) if "done:" in line)
    assert note < done
