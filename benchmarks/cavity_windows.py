"""How steady is the cavity's score? Ghia errors over several averaging windows and round-off variants.

The suite scores the lid-driven cavity (Re = 100) on centreline profiles averaged over its last
five outputs, 0.5 apart, at t = 10 (``suite.CAVITY_AVERAGE``). At nx = 25-50 that flow still
moves by several per cent of U over the window, so one window's error is partly the moment's.
This script runs each scheme once to ``--tf`` and scores the same five-output windows ending at
each of ``--ends`` (in any order; windows may overlap), for edacsph with its carried rates
rounded to 16 bits (the default), 24 bits (plain float32) and kept in float64 (``--rates``:
round-off-level variants of the same method), and for PySPH's matching scheme at the same
settings when it is installed. Every run uses one thread and they run ``--jobs`` at a time
(timings are not the point here). A failed or blown-up run is reported as such in the table and
the JSON, and the other runs go on.

    python benchmarks/cavity_windows.py [--nx 25 50] [--schemes edac-tv tvf] [--rates 16 24 f64]
        [--tf 20] [--ends 10 15 20] [--pysph /usr/bin/python3] [--jobs 2] [--timeout S]
        [--json out.json] [--record]

``--json`` writes a benchmark record (``record.py``: date, machine, commit, command, software,
then the runs); ``--record`` files it under benchmarks/results/ as well.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import record  # benchmarks/record.py, beside this script
import suite  # benchmarks/suite.py, beside this script

#: edacsph's options for each --rates variant
RATES = {
    "16": {"single_precision_rates": True, "rate_bits": 16},
    "24": {"single_precision_rates": True, "rate_bits": 24},
    "f64": {"single_precision_rates": False},
}


def window_steps(tend: float, dt: float) -> list[int]:
    """The steps of the five outputs the suite would average in a run to ``tend``."""
    return suite.sample_steps(tend, dt, **suite.CAVITY_AVERAGE)[1]


def score(states: list[dict[str, Any]], spec: dict[str, Any]) -> dict[str, float]:
    e = suite.cavity_average_errors(states, spec)
    bad = [k for k in ("rms", "max", "spread") if not math.isfinite(e[k])]
    if bad:
        raise ValueError(f"non-finite {bad[0]} (a blown-up run?)")
    return {k: e[k] for k in ("rms", "max", "spread")}


def worker(scheme_name: str, nx: int, rates: str, tf: float, ends: list[float]) -> dict[str, Any]:
    """One edacsph run to ``tf`` (one thread): it stops at every output any window needs, in step
    order (windows may overlap and come in any order), keeps a copy of each, then scores them."""
    from edacsph import Simulation, cases, schemes

    spec = suite.edacsph_setup("cavity", scheme_name, nx, native=False)
    scheme = schemes.get(scheme_name, **spec["options"])
    scene = cases.get("cavity").make(**spec["make"])
    sim = Simulation(scene, scheme, tf=tf, dt=spec["dt"], threads=1, **RATES[rates])
    wanted = {tend: window_steps(tend, sim.dt) for tend in ends}
    kept: dict[int, dict[str, Any]] = {}
    for s in sorted(set().union(*wanted.values())):
        sim.max_steps = s
        sim.run()
        if sim.step_count != s:
            raise RuntimeError(f"the run stopped at step {sim.step_count}, short of {s}")
        kept[s] = suite.scene_state(scene)
    return {repr(tend): score([kept[s] for s in steps], spec) for tend, steps in wanted.items()}


def run_edacsph(
    scheme: str, nx: int, rates: str, tf: float, ends: list[float], timeout: float
) -> dict[str, Any]:
    cmd = [sys.executable, __file__, "--worker", scheme, str(nx), rates, repr(tf)]
    cmd += [repr(e) for e in ends]
    res = suite.run_child(cmd, dict(os.environ, OMP_NUM_THREADS="1"), timeout)
    data = suite.json_line(res["stdout"], "WINDOWS_JSON ")
    if data is None:
        why = f"timed out after {timeout:g} s" if res["timed_out"] else suite._tail(res["stderr"])
        return {"status": "failed", "message": why or f"exit {res['rc']}"}
    return {"status": "ok", "windows": data}


def run_pysph(
    python: str, scheme: str, nx: int, tf: float, ends: list[float], timeout: float
) -> dict[str, Any]:
    """PySPH's matching scheme to ``tf`` with outputs 0.5 apart, scored on the same windows. A
    failure of any kind is reported in the record (as the suite does), never raised."""
    spec = suite.edacsph_setup("cavity", scheme, nx, native=False)
    spec.update(case="cavity", scheme=scheme, nx=nx)
    peer = suite.PEERS[("cavity", scheme)]
    try:
        with tempfile.TemporaryDirectory(prefix="pysph-cavwin-") as outdir:
            cmd = suite.pysph_command(python, spec, peer, tf, 1, outdir)
            res = suite.run_child(cmd, dict(os.environ, OMP_NUM_THREADS="1"), timeout)
            if suite.json_line(res["stdout"], "PYSPH_RUN_JSON ") is None:
                why = f"timed out after {timeout:g} s" if res["timed_out"] else ""
                return {"status": "failed", "message": why or suite._tail(res["stderr"])}
            out = {
                repr(tend): score(
                    suite.pysph_states_at(outdir, window_steps(tend, spec["dt"])), spec
                )
                for tend in ends
            }
    except Exception as exc:  # a peer failure (a missing output among them) must not stop the rest
        return {"status": "failed", "message": f"{type(exc).__name__}: {exc}"}
    return {"status": "ok", "windows": out}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--nx", type=int, nargs="+", default=[25, 50])
    ap.add_argument("--schemes", nargs="+", default=["edac-tv", "tvf"], choices=["edac-tv", "tvf"])
    ap.add_argument("--rates", nargs="+", default=list(RATES), choices=list(RATES))
    ap.add_argument("--tf", type=float, default=20.0)
    ap.add_argument("--ends", type=float, nargs="+", default=[10.0, 15.0, 20.0])
    ap.add_argument("--pysph", default="/usr/bin/python3", help="interpreter with PySPH")
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time (one thread each)")
    ap.add_argument("--timeout", type=float, default=4 * 3600.0, help="seconds per run")
    ap.add_argument("--json", help="write the record here")
    ap.add_argument(
        "--record", action="store_true", help="also file the record under benchmarks/results/"
    )
    ap.add_argument("--worker", nargs="+", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.worker:
        scheme, nx, rates, tf, *ends = args.worker
        res = worker(scheme, int(nx), rates, float(tf), [float(e) for e in ends])
        print("WINDOWS_JSON " + json.dumps(res), flush=True)
        return 0
    if any(e > args.tf for e in args.ends):
        ap.error(f"--ends {args.ends} go beyond --tf {args.tf}")
    head = record.header("cavity_windows", __file__, argv)
    have, why = suite.pysph_available(args.pysph)
    if not have:
        print(f"PySPH not run: {why}")
    tasks: list[tuple[str, str, int, str]] = []
    for scheme in args.schemes:
        for nx in args.nx:
            if have:
                tasks.append(("pysph", scheme, nx, ""))
            tasks += [("edacsph", scheme, nx, r) for r in args.rates]
    tasks.sort(key=lambda t: -t[2])  # the long runs first, so the jobs finish together

    def one(task: tuple[str, str, int, str]) -> dict[str, Any]:
        code, scheme, nx, rates = task
        t0 = time.perf_counter()
        if code == "pysph":
            rec = run_pysph(args.pysph, scheme, nx, args.tf, args.ends, args.timeout)
        else:
            rec = run_edacsph(scheme, nx, rates, args.tf, args.ends, args.timeout)
        rec.update(code=code, scheme=scheme, nx=nx, rates=rates, wall=time.perf_counter() - t0)
        print(
            f"  done: {code} {scheme} nx={nx} {rates} ({rec['wall']:.0f} s, {rec['status']})",
            flush=True,
        )
        return rec

    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        runs = list(pool.map(one, tasks))

    print(
        f"\ncavity Re = 100, RMS error against Ghia of five-output means, windows ending at t = {args.ends}"
    )
    for scheme in args.schemes:
        for nx in args.nx:
            rows = [r for r in runs if r["scheme"] == scheme and r["nx"] == nx]
            peer = next((r for r in rows if r["code"] == "pysph" and r["status"] == "ok"), None)
            peer_mean = (
                statistics.mean(w["rms"] for w in peer["windows"].values()) if peer else None
            )
            print(f"{scheme}, nx = {nx}")
            for r in rows:
                name = "PySPH" if r["code"] == "pysph" else f"edacsph, rates {r['rates']}"
                if r["status"] != "ok":
                    print(f"  {name:22s} {r['status']}: {r.get('message', '')}")
                    continue
                rms = [w["rms"] for w in r["windows"].values()]
                mean = statistics.mean(rms)
                ratio = f"   x PySPH {mean / peer_mean:.2f}" if peer_mean and r is not peer else ""
                cells = "  ".join(f"{v:.5f}" for v in rms)
                spread = max(w["spread"] for w in r["windows"].values())
                print(f"  {name:22s} {cells}   mean {mean:.5f}   spread <= {spread:.3f} U{ratio}")
    if args.json or args.record:
        meta = dict(
            tf=args.tf,
            ends=args.ends,
            nx=args.nx,
            schemes=args.schemes,
            rates=args.rates,
            average=suite.CAVITY_AVERAGE,
            git=head["commit"],
            pysph=why if have else None,
        )
        if have:
            head["software"]["pysph"] = why
        head["conditions"] = f"one thread per run, {args.jobs} run(s) at a time"
        doc = suite._jsonable(dict(head, meta=meta, runs=runs))
        for path in ([args.json] if args.json else []) + ([None] if args.record else []):
            print(f"wrote {record.write(doc, path)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
