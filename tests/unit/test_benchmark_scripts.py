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
from typing import Any

import pytest

BENCH = Path(__file__).resolve().parents[2] / "benchmarks"
NO_PYSPH = "/nonexistent/python3"  # an interpreter that is not there: PySPH unavailable

if not BENCH.is_dir():
    pytest.skip(
        "benchmarks/ is not beside the tests (installed package only)", allow_module_level=True
    )


def import_suite() -> Any:
    """benchmarks/suite.py as a module (its helpers are what the scripts share)."""
    sys.path.insert(0, str(BENCH))
    try:
        import suite
    finally:
        sys.path.remove(str(BENCH))
    return suite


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


@pytest.fixture(scope="module")
def suite_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    """The suite on Taylor-Green (to t = 0.05) and the cavity (to t = 1), edac-tv, nx = 10."""
    tmp = tmp_path_factory.mktemp("suite")
    out = tmp / "r.json"
    run(
        "suite.py",
        *("--cases", "taylor_green", "cavity", "--schemes", "edac-tv", "--nx", "10"),
        *("--tf", "taylor_green=0.05", "cavity=1.0", "--repeat", "1", "--no-pysph"),
        *("--out", str(out)),
        cwd=tmp,
    )
    return out, json.loads(out.read_text())


def test_suite_and_chart_end_to_end(suite_run: tuple[Path, dict], tmp_path: Path) -> None:
    suite = import_suite()
    out, data = suite_run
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
    _, steps = suite.sample_steps(1.0, cav["dt"], **suite.CAVITY_AVERAGE)
    assert cav["errors"]["n_avg"] == len(steps) and cav["averaged_steps"] == steps
    figs = tmp_path / "figs"
    run("chart.py", str(out), "--out-dir", str(figs), cwd=tmp_path)
    for case in ("taylor_green", "cavity"):
        png = figs / f"speed_accuracy_{case}.png"
        assert png.stat().st_size > 1000 and png.read_bytes()[:4] == b"\x89PNG"
    assert data["benchmark"] == "speed_accuracy" and data["command"].startswith("python bench")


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


def test_cavity_windows_score_the_suites_window(
    suite_run: tuple[Path, dict], tmp_path: Path
) -> None:
    """Overlapping windows given out of order; the one ending at the suite's tf is the suite's."""
    out = tmp_path / "cw.json"
    res = run(
        "cavity_windows.py",
        *("--nx", "10", "--schemes", "edac-tv", "--rates", "16", "f64", "--tf", "1.0"),
        *("--ends", "1.0", "0.5", "--pysph", NO_PYSPH, "--json", str(out)),
        cwd=tmp_path,
    )
    assert "PySPH not run" in res.stdout
    doc = json.loads(out.read_text())
    runs = doc["runs"]
    assert sorted(r["rates"] for r in runs) == ["16", "f64"]
    for r in runs:
        assert r["status"] == "ok" and sorted(r["windows"]) == ["0.5", "1.0"]
        assert all(math.isfinite(w["rms"]) and w["rms"] > 0 for w in r["windows"].values())
    cav = next(r for r in suite_run[1]["runs"] if r["case"] == "cavity")
    # the suite runs with the default float64 rates: bitwise the same run, same steps
    f64 = next(r for r in runs if r["rates"] == "f64")
    assert f64["windows"]["1.0"]["rms"] == cav["errors"]["rms"]
    assert f64["windows"]["0.5"]["rms"] != cav["errors"]["rms"]
    assert doc["meta"]["pysph"] is None and doc["meta"]["nx"] == [10]


def test_pysph_states_at_names_the_missing_outputs(tmp_path: Path) -> None:
    """The PySPH side of both cavity scorers: an output the window needs but PySPH did not write
    fails with the steps named (checked before any file is read)."""
    suite = import_suite()
    for k in (0, 550, 1100):
        (tmp_path / f"cavity_{k}.hdf5").write_bytes(b"")
    with pytest.raises(FileNotFoundError, match=r"no output at steps \[1650, 2200\]"):
        suite.pysph_states_at(str(tmp_path), [550, 1100, 1650, 2200])
    with pytest.raises(FileNotFoundError, match="no PySPH snapshot"):
        suite.pysph_states_at(str(tmp_path / "empty"), [550])


@pytest.mark.parametrize(
    "script",
    [
        "bench_neighbors.py",
        "frontier.py",
        "omp_timeline.py",
        "pysph_run.py",
        "rate_bits.py",
        "snapshot_size.py",
        "stability_map.py",
        "wall_ghost.py",
    ],
)
def test_other_scripts_parse_their_command_line(script: str, tmp_path: Path) -> None:
    res = run(script, "--help", cwd=tmp_path)
    assert res.stdout.startswith("usage:")


def test_frontier_finds_edac_tv_cost_at_edac_c_error(tmp_path: Path) -> None:
    """frontier.py on a hand-made suite record: edac-tv's cost at edac-c's error by the power
    law through its two runs (here beyond them: extrapolated)."""

    def r(scheme: str, nx: int, cpu: float, err: float) -> dict[str, Any]:
        return dict(
            code="edacsph", status="ok", case="taylor_green", scheme=scheme, nx=nx, t=2.0,
            n_fluid=nx * nx, steps=10 * nx, run_cpu=cpu, run_wall=2 * cpu,
            errors=dict(l1_speed=err, ke=2 * err),
        )  # fmt: skip

    rec = dict(
        date="2026-01-01T00:00:00Z",
        summary=[dict(case="taylor_green", metric="l1_speed")],
        runs=[
            r("edac-tv", 25, 1.0, 0.02),
            r("edac-tv", 50, 4.0, 0.016),
            r("edac-c", 25, 2.0, 0.01),
        ],
    )
    src, out = tmp_path / "in.json", tmp_path / "out.json"
    src.write_text(json.dumps(rec))
    run("frontier.py", str(src), "--out", str(out), cwd=tmp_path)
    rows = {(q["scheme"], q["nx"]): q for q in json.loads(out.read_text())["table"]}
    c = rows[("edac-c", 25)]
    s = math.log(0.02 / 0.016) / math.log(4.0)
    assert math.isclose(c["tv_cpu_same_error"], (0.02 / 0.01) ** (1 / s), rel_tol=1e-12)
    assert c["how"].startswith("extrapolated") and c["edac_c_cheaper"] is True
    assert rows[("edac-tv", 50)]["ke"] == 0.032


def test_dam_break_walls_writes_its_record(tmp_path: Path) -> None:
    """A short coarse run per variant: the record's table has the measured columns render.py
    shows, a row per run and the experiments' rows; the monitor sampled the run (its speeds,
    time-step ratio and front are measured, not left at their starting values)."""
    out = tmp_path / "walls.json"
    res = run(
        "dam_break_walls.py",
        "--nx", "8", "--tf", "0.05", "--variants", "impact", "clip", "--json", str(out),
        cwd=tmp_path,
    )  # fmt: skip
    assert res.returncode == 0, res.stderr
    rec = json.loads(out.read_text())
    assert rec["benchmark"] == "dam_break_walls"
    rows = [r for r in rec["table"] if r["code"] == "edacsph"]
    assert [r["variant"] for r in rows] == ["impact", "clip"]
    for r in rows:
        assert r["status"] == "ok" and r["t"] == pytest.approx(0.05)
        assert r["penetration_dx"] < 0.5 and r["through"] == 0
    for r in rec["runs"]:
        assert r["umax"] > 0 and r["amax"] > 0 and 0 < r["dt_adaptive_over_fixed"] < 10, r
        assert len(r["series"]["T"]) > 1 and r["series"]["T"][-1] > 0, r["series"]
    assert {r["code"] for r in rec["table"]} >= {"koshizuka_oka", "martin_moyce"}


def test_edac_c_convergence_writes_its_record(tmp_path: Path) -> None:
    """Two short coarse runs and a budget: a row per variant and output time, and the budget's
    parts add up to its total (the split is exact: the PEC step's velocity change is dt a)."""
    out = tmp_path / "conv.json"
    res = run(
        "edac_c_convergence.py",
        "--nx", "8", "--times", "0.02", "0.04", "--variants", "default", "dt/2",
        "--budget", "--budget-t0", "0.01", "--budget-steps", "3", "--json", str(out),
        cwd=tmp_path,
    )  # fmt: skip
    assert res.returncode == 0, res.stderr
    rec = json.loads(out.read_text())
    assert rec["benchmark"] == "edac_c_convergence"
    runs = [r for r in rec["table"] if r["kind"] == "run"]
    assert [(r["variant"], r["t"]) for r in runs] == [
        ("default", 0.02), ("default", 0.04), ("dt/2", 0.02), ("dt/2", 0.04)
    ]  # fmt: skip
    assert runs[2]["dt"] == pytest.approx(0.5 * runs[0]["dt"])
    for r in runs:
        assert r["status"] == "ok" and 0.0 < r["l1"] < 0.1 and abs(r["amp"]) < 0.1
    (b,) = [r for r in rec["table"] if r["kind"] == "budget"]
    parts = b["viscous"] + b["pressure"] + b["kinematic"] + b["shift"]
    assert parts == pytest.approx(b["total"], rel=1e-6, abs=1e-6)
    assert -150.0 < b["viscous"] < -50.0  # the exact mode decays at -100 % of |b|


def test_edac_c_convergence_runs_at_another_reynolds_number(tmp_path: Path) -> None:
    """``--re`` sets the Reynolds number of the runs and of the budget alike."""
    out = tmp_path / "conv.json"
    res = run(
        "edac_c_convergence.py",
        "--nx", "8", "--times", "0.02", "--re", "1000",
        "--budget", "--budget-t0", "0.01", "--budget-steps", "3", "--json", str(out),
        cwd=tmp_path,
    )  # fmt: skip
    assert res.returncode == 0, res.stderr
    rows = json.loads(out.read_text())["table"]
    assert [(r["kind"], r["re"]) for r in rows] == [("run", 1000.0), ("budget", 1000.0)]
    assert rows[0]["status"] == "ok" and 0.0 < rows[0]["l1"] < 0.1
    assert -150.0 < rows[1]["viscous"] < -50.0  # against the decay rate at Re = 1000


def test_impact_speed_writes_its_record(tmp_path: Path) -> None:
    """One short round per form: four rows (impact and viscosity, each with the other off and
    on) per case and form, with the columns render.py shows."""
    out = tmp_path / "impact.json"
    res = run(
        "impact_speed.py",
        "--nx", "8", "--rounds", "1", "--calls", "1", "--warm", "2", "--steps", "2",
        "--label", "test", "--json", str(out),
        cwd=tmp_path,
    )  # fmt: skip
    assert res.returncode == 0, res.stderr
    rec = json.loads(out.read_text())
    assert rec["benchmark"] == "impact_speed"
    rows = rec["table"]
    assert len(rows) == 2 * (2 + 1) * 4  # forms x (two cases' rates + the dam break's steps)
    assert {r["term"] for r in rows} == {"impact", "viscosity"}
    for r in rows:
        assert r["build"] == "test" and r["off_us"] > 0 and r["on_us"] > 0
        assert r["ratio"] == pytest.approx(r["on_us"] / r["off_us"])


def import_script(name: str) -> Any:
    """benchmarks/<name>.py as a module."""
    sys.path.insert(0, str(BENCH))
    try:
        return __import__(name)
    finally:
        sys.path.remove(str(BENCH))


def test_cylinder_lift_fit_leaves_the_noise_out() -> None:
    """The fitted lift amplitude is the shedding's, where sqrt(2) x RMS counts the noise too;
    below the shedding onset there is no frequency to fit at."""
    import numpy as np

    cyl = import_script("cylinder")
    t = np.linspace(0.0, 100.0, 4001)
    noise = 0.2 * np.random.default_rng(7).standard_normal(len(t))
    cl = 0.33 * np.sin(2 * np.pi * 0.165 * t + 0.4) + noise
    fs = cyl.force_summary(t, 1.4 + 0 * t, cl, 1.0, 1.0, 100.0)
    assert fs["strouhal"] == pytest.approx(0.165, rel=0.01)
    assert fs["cl_amp_fit"] == pytest.approx(0.33, rel=0.03)
    assert fs["cl_amp_rms"] > 0.4  # the RMS-based figure is inflated by the noise
    assert fs["cd_mean"] == pytest.approx(1.4)
    assert cyl.force_summary(t, 1.4 + 0 * t, cl, 1.0, 1.0, 20.0)["cl_amp_fit"] is None
    assert cyl.second_half(t).sum() == 2001


def test_omp_timeline_pairs_serial_regions_and_refuses_mixed_ones() -> None:
    otl = import_script("omp_timeline")
    main, other = 1, 2
    ev = {(main, "f", 0): [0.0, 1.0], (main, "r", 0): [0.5, 1.5]}  # never on the other thread
    assert otl.pair_instances(ev, main, other, 0) == [(0.0, 0.5, 0.0, 0.5), (1.0, 1.5, 1.0, 1.5)]
    ev[(other, "f", 0)], ev[(other, "r", 0)] = [0.01, 0.99], [0.4, 1.4]  # the other's 2nd run
    assert otl.pair_instances(ev, main, other, 0) == [(0.0, 0.5, 0.01, 0.4), (1.0, 1.5, 0.99, 1.4)]
    ev[(other, "f", 0)], ev[(other, "r", 0)] = [0.01], [0.4]  # serial in one run only
    with pytest.raises(ValueError, match="serial in some runs only"):
        otl.pair_instances(ev, main, other, 0)
    ev[(other, "r", 0)] = [0.4, 1.4]  # an entry lost
    with pytest.raises(ValueError, match="unpaired entries and returns"):
        otl.pair_instances(ev, main, other, 0)
    one = {(main, "f", 0): [0.0], (main, "r", 0): [0.5]}  # a one-thread trace
    assert otl.pair_instances(one, main, main, 0) == [(0.0, 0.5, 0.0, 0.5)]
