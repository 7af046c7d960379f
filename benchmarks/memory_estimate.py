"""The run-memory estimate (edacsph._memory) against the measured peak resident memory.

Each size runs in its own process: a case (Taylor-Green by default) with the given scheme and
the case's options for it, a few steps, then the process's peak RSS (ru_maxrss) minus that of
the same process after importing edacsph and making a tiny run of the same case (the
interpreter and libraries), against the estimate for every particle (fluid and walls).

    python benchmarks/memory_estimate.py --nx 200 400 --scheme edac-tv
    python benchmarks/memory_estimate.py --case dam_break_3d --nx 25 --scheme wcsph --record
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import record  # noqa: E402

WORKER = r"""
import json, resource, sys
import edacsph
from edacsph import _memory, cases
name, nx, scheme = sys.argv[1], int(sys.argv[2]), sys.argv[3]
c = cases.get(name)
opts = c.scheme_options(scheme)
def scene(n):
    return c.make(nx=n, scheme=edacsph.schemes.get(scheme, **opts))
tiny = 6 if c.dims == (3,) else 10
edacsph.Simulation(scene(tiny), scheme, tf=1e9, max_steps=2, **opts).run()
base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024.0
sc = scene(nx)
sim = edacsph.Simulation(sc, scheme, tf=1e9, max_steps=10, **opts)
sim.run()
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024.0
n = sum(len(pa) for pa in sc.arrays().values())
est = n * (_memory.bytes_per_particle(sim.scheme, sc.dim) + _memory.lattice_bytes(sc.dim))
print(json.dumps(dict(n=n, measured=peak - base, estimate=est)))
"""


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="taylor_green")
    ap.add_argument("--nx", type=int, nargs="+", default=[200, 400])
    ap.add_argument("--scheme", default="edac-tv")
    ap.add_argument("--record", action="store_true", help="file a record under results/")
    args = ap.parse_args(argv)
    table = []
    for nx in args.nx:
        out = subprocess.run(
            [sys.executable, "-c", WORKER, args.case, str(nx), args.scheme],
            capture_output=True,
            text=True,
            check=True,
        )
        r = json.loads(out.stdout.strip().splitlines()[-1])
        print(
            f"{args.case} {args.scheme} nx = {nx}: {r['n']} particles, measured "
            f"{r['measured'] / 2**20:.1f} MiB ({r['measured'] / r['n']:.0f} B/particle), estimate "
            f"{r['estimate'] / 2**20:.1f} MiB ({r['estimate'] / r['n']:.0f} B/particle), "
            f"estimate/measured {r['estimate'] / r['measured']:.2f}"
        )
        table.append(
            dict(
                case=args.case,
                scheme=args.scheme,
                nx=nx,
                particles=r["n"],
                measured_MiB=round(r["measured"] / 2**20, 1),
                measured_B_per_particle=round(r["measured"] / r["n"]),
                estimate_MiB=round(r["estimate"] / 2**20, 1),
                estimate_B_per_particle=round(r["estimate"] / r["n"]),
                ratio=round(r["estimate"] / r["measured"], 2),
            )
        )
    if args.record:
        rec = record.header("memory_estimate", __file__, sys.argv[1:])
        rec["conditions"] = (
            "peak RSS of the run's process minus its peak after a tiny run of the same case; "
            "loaded 2-core machine"
        )
        rec["table"] = table
        print(record.write(rec))
    return 0


if __name__ == "__main__":
    sys.exit(main())
