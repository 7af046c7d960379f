"""Throughput of 1 against 2 OpenMP threads with spinning (ACTIVE) or sleeping (PASSIVE) waits.

Each configuration runs (``default``: OMP_WAIT_POLICY unset, as a user starts) in its own process (the wait policy is read when the OpenMP runtime
starts): Taylor-Green with EDAC-TV at each nx, a few warm-up steps, then ``--steps`` timed steps.
Configurations are interleaved over ``--rounds`` rounds so that a changing machine load hits them
alike. Prints one line per configuration: median particle-steps per second over the rounds.

    python benchmarks/wait_policy.py --nx 50 100 --steps 40 --rounds 3
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys

WORKER = r"""
import json, sys, time
import edacsph
nx, steps, threads = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
edacsph.set_threads(threads)
scene = edacsph.cases.get("taylor_green").make(nx=nx)
sim = edacsph.Simulation(scene, "edac-tv", tf=1e9, max_steps=5)
sim.run()
sim.max_steps = 5 + steps
t0 = time.perf_counter()
sim.run()
dt = time.perf_counter() - t0
print(json.dumps(dict(rate=steps * len(scene.fluid) / dt)))
"""


def run_one(nx: int, steps: int, threads: int, policy: str) -> float:
    env = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT")}
    if policy != "default":  # default: what importing edacsph chooses
        env["OMP_WAIT_POLICY"] = policy
    out = subprocess.run(
        [sys.executable, "-c", WORKER, str(nx), str(steps), str(threads)],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(out.stdout.strip().splitlines()[-1])["rate"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, nargs="+", default=[50, 100])
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--policies", nargs="+", default=["ACTIVE", "PASSIVE", "default"])
    args = ap.parse_args()
    configs = [(nx, th, pol) for nx in args.nx for th in (1, 2) for pol in args.policies]
    rates: dict[tuple, list[float]] = {c: [] for c in configs}
    for _ in range(args.rounds):
        for c in configs:
            rates[c].append(run_one(c[0], args.steps, c[1], c[2]))
    with open("/proc/loadavg") as fh:
        load = fh.read().split()[0]
    print(f"load average (1 min) at the end: {load}")
    for c in configs:
        r = rates[c]
        print(
            f"nx = {c[0]:4d}  threads = {c[1]}  {c[2]:8s}  median {statistics.median(r) / 1e6:7.3f} "
            f"M particle-steps/s  (min {min(r) / 1e6:.3f}, max {max(r) / 1e6:.3f})"
        )


if __name__ == "__main__":
    main()
