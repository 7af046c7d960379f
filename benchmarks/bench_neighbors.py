"""Neighbour build + pair query: edacsph.find_pairs against scipy.spatial.cKDTree.query_pairs.

Same points, same run, fixed density (about 30 neighbours each) in a 2D unit-density square.
Prints the time ratio at each N and the exponent of cost versus N for both codes.

    python benchmarks/bench_neighbors.py [--threads 2] [--sizes 1e4 1e5 1e6] [--repeat 3]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
from scipy.spatial import cKDTree

import edacsph


def median_time(fn, repeat):
    """Median wall time of ``repeat`` calls after one warm-up call."""
    out = fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), out


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--sizes", type=float, nargs="+", default=[1e4, 1e5, 1e6])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--neighbours", type=float, default=30.0)
    ap.add_argument("--json", help="write the results here")
    args = ap.parse_args()
    edacsph.set_threads(args.threads)
    rng = np.random.default_rng(0)
    rows = []
    print(f"threads={args.threads}  neighbours/point~{args.neighbours:g}")
    print(f"{'N':>9} {'pairs':>10} {'edacsph s':>10} {'cKDTree s':>10} {'ratio':>7}")
    for n in map(int, args.sizes):
        side = np.sqrt(n)  # unit number density
        pts = rng.random((n, 2)) * side
        radius = np.sqrt(args.neighbours / np.pi)
        lo, hi = [0.0, 0.0], [side, side]
        t_e, (i, _) = median_time(lambda: edacsph.find_pairs(pts, radius, lo, hi), args.repeat)
        t_k, kp = median_time(
            lambda: cKDTree(pts).query_pairs(radius, output_type="ndarray"), args.repeat
        )
        assert len(i) == len(kp), "the two codes disagree on the pair count"
        rows.append(dict(n=n, pairs=len(i), edacsph_s=t_e, ckdtree_s=t_k, ratio=t_k / t_e))
        print(f"{n:>9} {len(i):>10} {t_e:>10.4f} {t_k:>10.4f} {t_k / t_e:>7.2f}")
    if len(rows) > 1:
        logn = np.log([r["n"] for r in rows])
        for key in ("edacsph_s", "ckdtree_s"):
            slope = np.polyfit(logn, np.log([r[key] for r in rows]), 1)[0]
            print(f"cost exponent ({key[:-2]}): {slope:.3f}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(dict(threads=args.threads, rows=rows), f, indent=2)


if __name__ == "__main__":
    main()
