"""Throughput of 1 against 2 OpenMP threads for each way of waiting: spinning, sleeping, or both.

A configuration is a wait policy: ``ACTIVE`` (spin), ``PASSIVE`` (sleep at once), ``SPIN=N``
(GNU OpenMP's ``GOMP_SPINCOUNT=N``: spin N rounds, then sleep) or ``default`` (the environment
cleared of both variables, as a user starts: whatever ``import edacsph`` then chooses). Each runs
in its own process (the policy is read when the OpenMP runtime starts): Taylor-Green with EDAC-TV
at each nx, a few warm-up steps, then ``--steps`` timed steps, with the one-thread switch for small
scenes off (``EDACSPH_SERIAL_BELOW=0``) so that the thread count asked for is the one used.
Configurations are interleaved over ``--rounds`` rounds so that a changing machine load hits them
alike. ``--load K`` runs K busy-looping processes meanwhile: a machine shared with other work,
where a spinning thread takes a core from someone else. Prints one line per configuration: median
particle-steps per second over the rounds.

    python benchmarks/wait_policy.py --nx 50 100 --steps 40 --rounds 3 [--load 1] [--record]
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import statistics
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import record as rec  # noqa: E402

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

BUSY = "while True: pass"


def policy_env(policy: str) -> dict[str, str]:
    """The environment of a worker under ``policy`` (see the module docstring)."""
    env = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT")}
    env["EDACSPH_SERIAL_BELOW"] = "0"
    if policy.startswith("SPIN="):
        env["GOMP_SPINCOUNT"] = policy.split("=", 1)[1]
    elif policy != "default":
        env["OMP_WAIT_POLICY"] = policy
    return env


def run_one(nx: int, steps: int, threads: int, policy: str) -> float:
    out = subprocess.run(
        [sys.executable, "-c", WORKER, str(nx), str(steps), str(threads)],
        env=policy_env(policy),
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(out.stdout.strip().splitlines()[-1])["rate"]


@contextlib.contextmanager
def busy_load(k: int) -> Iterator[None]:
    """k processes spinning on a core each, while the block runs."""
    procs = [subprocess.Popen([sys.executable, "-c", BUSY]) for _ in range(k)]
    try:
        yield
    finally:
        for p in procs:
            p.kill()
            p.wait()


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, nargs="+", default=[50, 100])
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--policies", nargs="+", default=["ACTIVE", "PASSIVE", "default"])
    ap.add_argument("--load", type=int, default=0, help="busy-looping processes run meanwhile")
    ap.add_argument("--record", action="store_true", help="file a record under benchmarks/results")
    ap.add_argument("--conditions", default="", help="free text for the record")
    a = ap.parse_args(argv)
    for pol in a.policies:
        if pol not in ("ACTIVE", "PASSIVE", "default") and not (
            pol.startswith("SPIN=") and pol[5:].isdigit()
        ):
            ap.error(f"--policies: {pol!r} is none of ACTIVE, PASSIVE, default, SPIN=N")
    r = rec.header("wait_policy", "benchmarks/wait_policy.py", argv) if a.record else None
    configs = [(nx, th, pol) for nx in a.nx for th in a.threads for pol in a.policies]
    rates: dict[tuple, list[float]] = {c: [] for c in configs}
    with busy_load(a.load):
        for _ in range(a.rounds):
            for c in configs:
                rates[c].append(run_one(c[0], a.steps, c[1], c[2]))
    with open("/proc/loadavg") as fh:
        load = fh.read().split()[0]
    print(f"load average (1 min) at the end: {load}; busy processes meanwhile: {a.load}")
    table = []
    for c in configs:
        v = rates[c]
        table.append(
            dict(
                nx=c[0],
                threads=c[1],
                wait_policy=c[2],
                load=a.load,
                median_Mps=round(statistics.median(v) / 1e6, 3),
                min_Mps=round(min(v) / 1e6, 3),
                max_Mps=round(max(v) / 1e6, 3),
            )
        )
        print(
            f"nx = {c[0]:4d}  threads = {c[1]}  {c[2]:12s}  median {statistics.median(v) / 1e6:7.3f} "
            f"M particle-steps/s  (min {min(v) / 1e6:.3f}, max {max(v) / 1e6:.3f})"
        )
    if r is not None:
        r["conditions"] = f"{a.load} busy processes meanwhile; load average {load} at the end" + (
            f"; {a.conditions}" if a.conditions else ""
        )
        r["table"] = table
        r["rates"] = {f"{c[0]}/{c[1]}/{c[2]}": v for c, v in rates.items()}
        print(rec.write(r))


if __name__ == "__main__":
    main()
