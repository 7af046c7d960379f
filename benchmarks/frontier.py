"""Where edac-c pays for itself: its error against edac-tv's at equal cost, from suite records.

Reads ``speed_accuracy`` records of ``suite.py`` (runs of both schemes on a case, any
resolutions) and tabulates, per case and run, the cost (CPU seconds of the time loop; on a
shared machine the wall time measures the neighbours' load as much as the run) against the
case's lead error and the kinetic-energy error. For each edac-c run it then asks what edac-tv
would spend for the same error, by a power law (error ~ cost^-s) through edac-tv's two runs
nearest in error (``interpolated`` between them, ``extrapolated`` beyond), and whether edac-c is
cheaper there. Error levels below every edac-tv run's error are the frontier's interesting side:
there edac-tv's cost is extrapolated from its observed (slow) convergence.

    python benchmarks/frontier.py benchmarks/results/speed_accuracy-A.json [B.json ...] --record
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

import record  # benchmarks/record.py, beside this script

SCHEMES = ("edac-tv", "edac-c")
KE = {"taylor_green": "ke"}


def runs_of(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The ok edacsph runs of both schemes in the records, one per (case, scheme, nx) (the
    median-cost repeat when there are several)."""
    by: dict[tuple[str, str, int], list[dict[str, Any]]] = {}
    for rec in records:
        lead = {s["case"]: s["metric"] for s in rec.get("summary", [])}
        for r in rec.get("runs", []):
            if r.get("code") != "edacsph" or r.get("status") != "ok" or r["scheme"] not in SCHEMES:
                continue
            r = dict(r, metric=lead.get(r["case"]), source=rec.get("date"))
            by.setdefault((r["case"], r["scheme"], int(r["nx"])), []).append(r)
    out = []
    for rs in by.values():
        rs.sort(key=lambda r: r["run_cpu"])
        out.append(rs[len(rs) // 2])
    return sorted(out, key=lambda r: (r["case"], r["scheme"], r["nx"]))


def cost_at(points: list[tuple[float, float]], err: float) -> tuple[float | None, str]:
    """edac-tv's cost for error ``err`` from its (cost, error) points: a power law through the
    two nearest in log error; None when it cannot be found (one point, or errors that do not
    fall with cost)."""
    pts = sorted(points)
    if len(pts) < 2:
        return None, "fewer than two edac-tv runs"
    pts.sort(key=lambda p: abs(math.log(p[1] / err)))
    (c1, e1), (c2, e2) = sorted(pts[:2])
    if not (e2 < e1):
        return None, "no convergence"
    s = math.log(e1 / e2) / math.log(c2 / c1)  # error ~ cost^-s
    c = c1 * (e1 / err) ** (1.0 / s)
    kind = "interpolated" if min(e1, e2) <= err <= max(e1, e2) else "extrapolated"
    return c, f"{kind} (error ~ cost^-{s:.2f})"


def table(runs: list[dict[str, Any]]) -> list[dict[str, Any]]:
    rows = []
    for r in runs:
        m = r["metric"]
        ke = KE.get(r["case"])
        row = dict(
            case=r["case"],
            t=r["t"],
            scheme=r["scheme"],
            nx=r["nx"],
            n=r["n_fluid"],
            steps=r["steps"],
            cpu=r["run_cpu"],
            wall=r["run_wall"],
            metric=m,
            error=r["errors"].get(m),
            ke=r["errors"].get(ke) if ke else None,
        )
        if r["scheme"] == "edac-c":
            tv = [
                (q["run_cpu"], q["errors"][m])
                for q in runs
                if q["case"] == r["case"]
                and q["scheme"] == "edac-tv"
                and math.isclose(q["t"], r["t"], rel_tol=1e-9)  # runs stop within 1e-12 of tf
            ]
            c, how = cost_at(tv, row["error"])
            row["tv_cpu_same_error"] = c
            row["how"] = how
            row["edac_c_cheaper"] = None if c is None else bool(r["run_cpu"] < c)
        rows.append(row)
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("records", nargs="+", help="speed_accuracy records of suite.py")
    ap.add_argument("--out", help="write the record here")
    ap.add_argument("--record", action="store_true", help="file it under benchmarks/results/")
    args = ap.parse_args(argv)
    recs = [json.loads(Path(p).read_text()) for p in args.records]
    rows = table(runs_of(recs))
    for r in rows:
        extra = ""
        if r["scheme"] == "edac-c":
            tv = r["tv_cpu_same_error"]
            extra = f"  edac-tv at this error: {'-' if tv is None else f'{tv:.3g} s'} {r['how']}"
        ke = "-" if r["ke"] is None else f"{r['ke']:.3g}"
        print(
            f"{r['case']:13s} {r['scheme']:8s} nx={r['nx']:<4d} cpu {r['cpu']:8.3g} s "
            f"{r['metric']} {r['error']:.3g} ke {ke}{extra}"
        )
    rec = record.header("frontier", "benchmarks/frontier.py", argv)
    rec["sources"] = [r.get("date") for r in recs]
    rec["table"] = rows
    if args.out:
        record.write(rec, args.out)
    if args.record:
        print("filed", record.write(rec))
    return 0


if __name__ == "__main__":
    sys.exit(main())
