"""The run-memory estimate (edacsph._memory) against the measured peak resident memory.

Each size runs in its own process: Taylor-Green with the given scheme, a few steps, then the
process's peak RSS (ru_maxrss) minus that of the same process after importing edacsph and
building a 10 x 10 run (the interpreter and libraries), against the estimate.

    python benchmarks/memory_estimate.py --nx 200 400 --scheme edac-tv
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

WORKER = r"""
import json, resource, sys
import edacsph
from edacsph import _memory, cases
nx, scheme = int(sys.argv[1]), sys.argv[2]
tg = cases.get("taylor_green")
edacsph.Simulation(tg.make(nx=10), scheme, tf=1e9, max_steps=2).run()
base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024.0
scene = tg.make(nx=nx)
sim = edacsph.Simulation(scene, scheme, tf=1e9, max_steps=10)
sim.run()
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024.0
n = len(scene.fluid)
est = n * (_memory.bytes_per_particle(sim.scheme, 2) + _memory.lattice_bytes(2))
print(json.dumps(dict(n=n, measured=peak - base, estimate=est)))
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, nargs="+", default=[200, 400])
    ap.add_argument("--scheme", default="edac-tv")
    args = ap.parse_args()
    for nx in args.nx:
        out = subprocess.run(
            [sys.executable, "-c", WORKER, str(nx), args.scheme],
            capture_output=True,
            text=True,
            check=True,
        )
        r = json.loads(out.stdout.strip().splitlines()[-1])
        print(
            f"{args.scheme} nx = {nx}: {r['n']} particles, measured {r['measured'] / 2**20:.1f} MiB "
            f"({r['measured'] / r['n']:.0f} B/particle), estimate {r['estimate'] / 2**20:.1f} MiB "
            f"({r['estimate'] / r['n']:.0f} B/particle), estimate/measured "
            f"{r['estimate'] / r['measured']:.2f}"
        )


if __name__ == "__main__":
    main()
