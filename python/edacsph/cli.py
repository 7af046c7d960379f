"""The ``edacsph`` command line."""

from __future__ import annotations

import argparse
import sys
import time


def _demo(args: argparse.Namespace) -> int:
    import numpy as np

    from . import find_pairs, set_threads

    set_threads(args.threads)
    rng = np.random.default_rng(args.seed)
    pts = rng.random((args.n, 2))
    radius = 3.0 / np.sqrt(args.n)  # about 28 neighbours per point
    t0 = time.perf_counter()
    i, _ = find_pairs(pts, radius, lo=[0, 0], hi=[1, 1], periodic=[True, True])
    dt = time.perf_counter() - t0
    print(f"{args.n} random points in a periodic unit square, radius {radius:.4g}: "
          f"{len(i)} pairs ({2 * len(i) / args.n:.1f} neighbours per point) in {dt * 1e3:.1f} ms")
    return 0


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="edacsph", description="EDAC-SPH solver with a C++ core.")
    sub = ap.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", help="time a neighbour search on random points")
    demo.add_argument("-n", type=int, default=100_000, help="number of points")
    demo.add_argument("--seed", type=int, default=0)
    demo.add_argument("--threads", type=int, default=2)
    demo.set_defaults(func=_demo)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except ValueError as exc:
        print(f"edacsph: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
