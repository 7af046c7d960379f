"""Benchmark records: every filed record is complete, strict JSON, and benchmarks/results/README.md
is what benchmarks/render.py makes of them (regenerate it with ``python benchmarks/render.py``)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

BENCH = Path(__file__).resolve().parents[2] / "benchmarks"

if not BENCH.is_dir():
    pytest.skip(
        "benchmarks/ is not beside the tests (installed package only)", allow_module_level=True
    )


def bench_module(name: str) -> Any:
    """benchmarks/NAME.py as a module."""
    sys.path.insert(0, str(BENCH))
    try:
        return __import__(name)
    finally:
        sys.path.remove(str(BENCH))


def test_every_record_is_complete_and_strict() -> None:
    record = bench_module("record")
    files = sorted((BENCH / "results").glob("*.json"))
    assert files, "no records in benchmarks/results/"
    for p in files:
        rec = json.loads(p.read_text(), parse_constant=lambda c: pytest.fail(f"{p.name}: {c}"))
        assert list(rec)[: len(record.HEADER_KEYS)] == list(record.HEADER_KEYS), p.name
        assert set(rec["machine"]) >= {"cpu", "cores", "memory_gb", "os"}, p.name
        assert rec["date"].endswith("Z") and rec["command"], p.name
        assert p.name.startswith(rec["benchmark"] + "-"), p.name


def test_results_readme_is_up_to_date() -> None:
    render, record = bench_module("render"), bench_module("record")
    expected = render.render(record.load_all())
    assert (BENCH / "results" / "README.md").read_text() == expected, (
        "benchmarks/results/README.md is out of date: run python benchmarks/render.py"
    )


def test_a_wrapped_bench_step_output_renders(tmp_path: Path) -> None:
    """record.py files a script's own JSON (bench_step --json) with this machine's header, and
    render.py tables it: one row per thread count, the 2-thread row with its speed-up."""
    render, record = bench_module("render"), bench_module("record")
    rows = [
        dict(nx=10, n=100, threads=t, seconds_per_step=s, ns_per_particle_step=1e7 * s,
             mparticle_steps_per_s=1e-4 / s)
        for t, s in ((1, 2e-3), (2, 1e-3))
    ]  # fmt: skip
    src = tmp_path / "bs.json"
    src.write_text(json.dumps(dict(case="taylor_green", scheme="edac-tv", rows=rows)))
    out = tmp_path / "results" / "bench_step-x.json"
    cmd = ["python", "benchmarks/bench_step.py", "--nx", "10"]
    res = subprocess.run(
        [sys.executable, str(BENCH / "record.py"), "bench_step", str(src), "--out", str(out)]
        + ["--", *cmd],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert res.returncode == 0, res.stderr
    rec = json.loads(out.read_text())
    assert rec["command"] == " ".join(cmd) and rec["data"]["rows"] == rows
    assert rec["machine"]["cores"] >= 1
    text = render.render(record.load_all(tmp_path / "results"))
    table = [line for line in text.splitlines() if line.startswith("| 1 |")]
    assert len(table) == 2 and table[1].endswith("| 2 | 10,000 | 0.1 | 2 |")


def test_render_refuses_an_unknown_benchmark(tmp_path: Path) -> None:
    render, record = bench_module("render"), bench_module("record")
    rec = record.header("no_such_benchmark", "x.py", [])
    record.write(dict(rec, table=[{"a": 1}]), tmp_path / "no_such_benchmark-1.json")
    with pytest.raises(ValueError, match="no_such_benchmark"):
        render.render(record.load_all(tmp_path))


def test_records_started_in_the_same_second_keep_both(tmp_path: Path, monkeypatch) -> None:
    record = bench_module("record")
    monkeypatch.setattr(record, "RESULTS", tmp_path)
    rec = {k: "x" for k in record.HEADER_KEYS}
    rec.update(benchmark="demo", date="2026-01-01T00:00:00Z")
    first = record.write(dict(rec, table=[{"a": 1}]))
    second = record.write(dict(rec, table=[{"a": 2}]))
    assert first != second and first.name == "demo-20260101T000000.json"
    assert json.loads(first.read_text())["table"] == [{"a": 1}]
    assert json.loads(second.read_text())["table"] == [{"a": 2}]
    assert {p.name for p in tmp_path.iterdir()} == {first.name, second.name}
