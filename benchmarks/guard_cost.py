"""Cost of the blow-up guard (Simulation._check: bounds scan, kinetic energy, escape check)
against one step, in one process, interleaved over rounds.

    python benchmarks/guard_cost.py --nx 100 --threads 1 2
"""

from __future__ import annotations

import argparse
import time

import edacsph
from edacsph import cases


def best_of(f, calls: int, rounds: int) -> float:
    best = float("inf")
    for _ in range(rounds):
        t0 = time.perf_counter()
        for _ in range(calls):
            f()
        best = min(best, (time.perf_counter() - t0) / calls)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, default=100)
    ap.add_argument("--scheme", default="edac-tv")
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    for th in args.threads:
        edacsph.set_threads(th)
        scene = cases.get("taylor_green").make(nx=args.nx)
        sim = edacsph.Simulation(scene, args.scheme, tf=1e9, max_steps=0)
        bounds = sim._bounds()
        s = sim.system
        check = best_of(lambda: sim._check(bounds), 1000, args.rounds)
        scan = best_of(
            lambda: s.first_beyond(False, bounds.props, bounds.values), 1000, args.rounds
        )
        energy = best_of(s.kinetic_energy, 1000, args.rounds)

        def step() -> None:
            sim.max_steps = sim.step_count + 1
            sim.run()

        per_step = best_of(step, 20, args.rounds)
        print(
            f"{args.scheme}, {len(scene.fluid)} particles, {th} thread(s): check "
            f"{check * 1e6:.1f} us (scan {scan * 1e6:.1f}, kinetic energy {energy * 1e6:.1f}), "
            f"step (a run() of one step) {per_step * 1e3:.2f} ms: {100 * check / per_step:.2f} %"
        )


if __name__ == "__main__":
    main()
