"""The benchmark scripts still run: the suite and its chart end to end (tiny cases, no timing
asserted), the suite without PySPH, the step timer, the cavity-window scorer, and every other
script's command line. Timings live in benchmarks/, never in tests: nothing here checks a time."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[2] / "benchmarks"
NO_PYSPH = "/nonexistent/python3"  # an interpreter that is not there: PySPH unavailable

if not BENCH.is_dir():
    pytest.skip(
        "benchmarks/ is not beside the tests (installed package only)", allow_module_level=True
    )


def run(script: str, *args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    res = subprocess.run(
        [sys.executable, str(BENCH / script), *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=600,
        env={**os.environ, "OMP_NUM_THREADS": "1"},
    )
    assert res.returncode == 0, f"{script} {' '.join(args)} failed:\n{res.stdout}\n{res.stderr}"
    return res


def test_suite_and_chart_end_to_end(tmp_path: Path) -> None:
    out = tmp_path / "r.json"
    run(
        "suite.py",
        *("--cases", "taylor_green", "cavity", "--schemes", "edac-tv", "--nx", "10"),
        *("--tf", "taylor_green=0.05", "cavity=1.0", "--repeat", "1", "--no-pysph"),
        *("--out", str(out)),
        cwd=tmp_path,
    )
    data = json.loads(out.read_text())
    runs = data["runs"]
    assert {(r["case"], r["code"], r["status"]) for r in runs} == {
        ("taylor_green", "edacsph", "ok"),
        ("cavity", "edacsph", "ok"),
    }
    for r in runs:
        assert r["particle_steps"] > 0 and r["run_wall"] > 0
        lead = {"taylor_green": "l1_speed", "cavity": "rms"}[r["case"]]
        assert math.isfinite(r["errors"][lead]) and r["errors"][lead] > 0
    cav = next(r for r in runs if r["case"] == "cavity")
    assert cav["errors"]["n_avg"] == 2.0  # outputs at t = 0.5 and 1.0 averaged
    figs = tmp_path / "figs"
    run("chart.py", str(out), "--out-dir", str(figs), cwd=tmp_path)
    for case in ("taylor_green", "cavity"):
        png = figs / f"speed_accuracy_{case}.png"
        assert png.stat().st_size > 1000 and png.read_bytes()[:4] == b"\x89PNG"
    assert json.loads((figs / "speed_accuracy.json").read_text()) == data


def test_suite_says_when_pysph_is_missing(tmp_path: Path) -> None:
    out = tmp_path / "r.json"
    res = run(
        "suite.py",
        *("--cases", "taylor_green", "--schemes", "edac-tv", "--nx", "10"),
        *("--tf", "taylor_green=0.05", "--repeat", "1", "--pysph-python", NO_PYSPH),
        *("--out", str(out)),
        cwd=tmp_path,
    )
    data = json.loads(out.read_text())
    assert any("running edacsph only" in n for n in data["notes"])
    assert "running edacsph only" in res.stdout + res.stderr
    assert [(r["code"], r["status"]) for r in data["runs"]] == [("edacsph", "ok")]


def test_bench_step_writes_its_table(tmp_path: Path) -> None:
    out = tmp_path / "bs.json"
    run(
        "bench_step.py",
        *("--nx", "10", "--threads", "1", "--blocks", "1", "--work", "2e3"),
        "--json",
        str(out),
        cwd=tmp_path,
    )
    data = json.loads(out.read_text())
    assert data["scheme"] == "edac-tv" and data["rows"]


def test_cavity_windows_without_pysph(tmp_path: Path) -> None:
    out = tmp_path / "cw.json"
    res = run(
        "cavity_windows.py",
        *("--nx", "10", "--schemes", "edac-tv", "--rates", "16", "f64", "--tf", "1.0"),
        *("--ends", "0.5", "1.0", "--pysph", NO_PYSPH, "--json", str(out)),
        cwd=tmp_path,
    )
    assert "PySPH not run" in res.stdout
    runs = json.loads(out.read_text())["runs"]
    assert sorted(r["rates"] for r in runs) == ["16", "f64"]
    for r in runs:
        assert r["status"] == "ok" and sorted(r["windows"]) == ["0.5", "1.0"]
        assert all(math.isfinite(w["rms"]) and w["rms"] > 0 for w in r["windows"].values())


@pytest.mark.parametrize(
    "script",
    [
        "bench_neighbors.py",
        "omp_timeline.py",
        "pysph_run.py",
        "rate_bits.py",
        "snapshot_size.py",
        "stability_map.py",
    ],
)
def test_other_scripts_parse_their_command_line(script: str, tmp_path: Path) -> None:
    res = run(script, "--help", cwd=tmp_path)
    assert res.stdout.startswith("usage:")
