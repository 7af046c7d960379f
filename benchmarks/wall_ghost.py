"""The walls with Adami's ghost velocity and with the linear one (``ghost_velocity``) on the
channels against their series solutions, per scheme: max |u - u_exact| / U at tf (steady by t = 100) per nx,
the observed order over each doubling, and the RMS error and the largest |v| beside it.

    python benchmarks/wall_ghost.py --schemes edac-c edac-tv --nx 10 20 40 --tf 100 --record
"""

from __future__ import annotations

import argparse
import json
import math
import time
from typing import Any

import record  # benchmarks/, beside this script

import edacsph
from edacsph import cases

GHOSTS = ("adami", "linear")


def run(case: str, scheme: str, nx: int, tf: float, ghost: str) -> dict[str, Any]:
    C = cases.get(case)
    scene = C.make(nx=nx, layers=4)
    sim = edacsph.Simulation(scene, scheme, tf=tf, ghost_velocity=ghost)
    t0, c0 = time.perf_counter(), time.process_time()
    sim.run()
    e = C.errors(scene, sim.t)
    return dict(
        case=case,
        scheme=scheme,
        ghost_velocity=ghost,
        nx=nx,
        tf=tf,
        linf=e["linf"],
        l2=e["l2"],
        vmax=e["vmax"],
        wall_s=time.perf_counter() - t0,
        cpu_s=time.process_time() - c0,
    )


def with_orders(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Each row's order over the next coarser nx of the same case, scheme and ghost velocity."""
    last: dict[tuple[str, str, str], dict[str, Any]] = {}
    for r in rows:
        key = (r["case"], r["scheme"], r["ghost_velocity"])
        prev = last.get(key)
        if prev is not None and r["linf"] > 0 and prev["linf"] > 0:
            r["order"] = math.log(prev["linf"] / r["linf"]) / math.log(r["nx"] / prev["nx"])
        last[key] = r
    return rows


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", nargs="+", default=["couette", "poiseuille"])
    ap.add_argument("--schemes", nargs="+", default=["edac-c"], help="schemes with ghost_velocity")
    ap.add_argument("--nx", type=int, nargs="+", default=[10, 20, 40])
    ap.add_argument("--tf", type=float, default=100.0)
    ap.add_argument("--ghosts", nargs="+", choices=GHOSTS, default=list(GHOSTS))
    ap.add_argument("--json", help="write the record here too")
    ap.add_argument("--record", action="store_true", help="file the record in results/")
    args = ap.parse_args(argv)
    rows = []
    for case in args.cases:
        for scheme in args.schemes:
            for ghost in args.ghosts:
                for nx in sorted(args.nx):
                    rows.append(run(case, scheme, nx, args.tf, ghost))
                    print(json.dumps(rows[-1]), flush=True)
    rec = record.header("wall_ghost", __file__, argv)
    rec.update(conditions="1 thread (OMP_NUM_THREADS), shared machine", table=with_orders(rows))
    paths = ([args.json] if args.json else []) + ([None] if args.record else [])
    for path in paths:
        print(f"wrote {record.write(rec, path)}")
    if not paths:
        print(json.dumps(record.strict(rec), indent=1))


if __name__ == "__main__":
    main()
