"""Benchmark result records: one dated JSON file per benchmark run, under ``benchmarks/results/``.

A record says where and how its figures were made, then gives them::

    {
      "benchmark": "speed_accuracy",            # which table of results/README.md it feeds
      "date": "2026-12-13T17:59:55Z",            # when the run started (UTC)
      "commit": "8441157",                      # git describe --always --dirty of the checkout
      "command": "python benchmarks/suite.py ...",
      "machine": {"cpu": "AMD EPYC", "cores": 2, "memory_gb": 23.5, "os": "Linux-6.18-..."},
      "software": {"python": "3.11.7", "edacsph": "0.1.0", "numpy": "2.1.3", "pysph": "1.0b1"},
      "conditions": "2 threads, load average 0.3-2.0",   # optional, free text
      "table": [{"case": "taylor_green", "nx": 25, ...}, ...],   # the figures, one dict a row
      ...                                       # anything else the script keeps (its raw runs)
    }

``benchmarks/render.py`` turns every record into ``benchmarks/results/README.md``, one table per
benchmark. The scripts build their records with :func:`header`; a JSON file written by a script
that does not (``bench_step.py --json``) is turned into a record by this module's command line::

    python benchmarks/record.py bench_step out.json -- python benchmarks/bench_step.py --nx 100 ...

which stores the file's content under ``"data"`` with the header of the machine it runs on
(run it on the machine and checkout that made the file, right after).
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import os
import platform
import shlex
import subprocess
import sys
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"

#: the keys every record has, in the order they are written
HEADER_KEYS = ("benchmark", "date", "commit", "command", "machine", "software")


def utc_now() -> str:
    """The current time, ISO 8601 in UTC to the second (``2026-12-13T17:59:55Z``)."""
    now = _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0)
    return now.isoformat().replace("+00:00", "Z")


def git_commit() -> str | None:
    """The checkout's short commit, with -dirty when the tree has uncommitted changes."""
    try:
        r = subprocess.run(
            ["git", "-C", str(HERE), "describe", "--always", "--dirty"],
            capture_output=True,
            text=True,
            timeout=10,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return r.stdout.strip() or None


def machine() -> dict[str, Any]:
    """CPU model, logical cores, memory and operating system of this machine."""
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    memory_gb = None
    try:
        memory_gb = round(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30, 1)
    except (ValueError, OSError, AttributeError):
        pass
    return dict(cpu=cpu, cores=os.cpu_count(), memory_gb=memory_gb, os=platform.platform())


def software(pysph: str | None = None) -> dict[str, Any]:
    """Versions of Python, edacsph (and how it was built), NumPy and, when it ran, PySPH."""
    out: dict[str, Any] = dict(python=platform.python_version())
    try:
        import edacsph

        out["edacsph"] = getattr(edacsph, "__version__", None)
        out["openmp"] = bool(edacsph.have_openmp()) if hasattr(edacsph, "have_openmp") else None
    except ImportError:
        out["edacsph"] = None
    try:
        import numpy

        out["numpy"] = numpy.__version__
    except ImportError:
        pass
    if pysph:
        out["pysph"] = pysph
    return out


def command(script: str, argv: list[str] | None = None) -> str:
    """The command line that ran ``script`` (``python benchmarks/NAME.py ARGS``), shell-quoted."""
    args = sys.argv[1:] if argv is None else argv
    return " ".join(["python", f"benchmarks/{Path(script).name}", *map(shlex.quote, args)])


def header(
    benchmark: str,
    script: str,
    argv: list[str] | None = None,
    pysph: str | None = None,
    date: str | None = None,
) -> dict[str, Any]:
    """A record's header for a run of ``script`` made now on this machine and checkout."""
    return dict(
        benchmark=benchmark,
        date=date or utc_now(),
        commit=git_commit(),
        command=command(script, argv),
        machine=machine(),
        software=software(pysph),
    )


def strict(v: Any) -> Any:
    """``v`` with NaN and infinities as None (records are strict JSON)."""
    if isinstance(v, dict):
        return {str(k): strict(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [strict(x) for x in v]
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if hasattr(v, "item") and not isinstance(v, (str, bytes)):  # NumPy scalars
        return strict(v.item())
    return v


def default_path(record: dict[str, Any]) -> Path:
    """Where a record belongs in ``benchmarks/results/``: ``BENCHMARK-YYYYMMDDTHHMMSS.json``."""
    stamp = record["date"].replace("-", "").replace(":", "").rstrip("Z")
    return RESULTS / f"{record['benchmark']}-{stamp}.json"


def write(record: dict[str, Any], path: str | Path | None = None) -> Path:
    """Write ``record`` (header keys first) as strict JSON; to :func:`default_path` if no path."""
    missing = [k for k in HEADER_KEYS if k not in record]
    if missing:
        raise ValueError(f"record lacks {', '.join(missing)}")
    ordered = {k: record[k] for k in HEADER_KEYS}
    ordered.update((k, v) for k, v in record.items() if k not in ordered)
    dest = Path(path) if path is not None else default_path(record)
    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp = dest.with_name(f"{dest.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(strict(ordered), indent=1, allow_nan=False) + "\n")
    if path is not None:
        os.replace(tmp, dest)
        return dest
    # two runs started in the same second share a default name: the later one gets a suffix
    # (a hard link fails where the name exists, so neither overwrites the other)
    base, k = dest, 1
    while True:
        try:
            os.link(tmp, dest)
            break
        except FileExistsError:
            k += 1
            dest = base.with_name(f"{base.stem}-{k}{base.suffix}")
    tmp.unlink()
    return dest


def load_all(directory: str | Path = RESULTS) -> list[dict[str, Any]]:
    """Every record in ``directory``, oldest first (by date, then file name)."""
    recs = []
    for p in sorted(Path(directory).glob("*.json")):
        rec = json.loads(p.read_text())
        if not isinstance(rec, dict) or "benchmark" not in rec:
            raise ValueError(f"{p}: not a benchmark record (no 'benchmark' key)")
        rec["_file"] = p.name
        recs.append(rec)
    return sorted(recs, key=lambda r: (r["date"], r["_file"]))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        description="Wrap a script's JSON output into a dated record under benchmarks/results/."
    )
    ap.add_argument("benchmark", help="the table it belongs to (e.g. bench_step)")
    ap.add_argument("json", help="the script's JSON output")
    ap.add_argument("cmd", nargs="+", help="after --: the exact command that wrote it")
    ap.add_argument("--pysph", help="PySPH's version, when the run used it")
    ap.add_argument("--conditions", help="free text: threads, load, anything that qualifies it")
    ap.add_argument("--out", help="record path (default: benchmarks/results/BENCHMARK-DATE.json)")
    args = ap.parse_args(argv)
    data = json.loads(Path(args.json).read_text())
    rec = header(args.benchmark, "record.py", pysph=args.pysph)
    rec["command"] = " ".join(args.cmd)
    if args.conditions:
        rec["conditions"] = args.conditions
    rec["data"] = data
    print(f"wrote {write(rec, args.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
