"""3D step throughput and memory, edacsph against PySPH, on the SPHERIC Test 2 dam break.

Both run WCSPH with the Wendland C2 kernel (PySPH's WendlandQuintic) at h = 1.3 dx, artificial
viscosity alpha = 0.25 (PySPH's example's value), one thread, no output, at the same dx, each in
its own process: edacsph's ``dam_break_3d`` case (nx = 0.55/dx) and PySPH's
``pysph.examples.dam_break_3d --dx DX``. The time of a step is the difference of a long and a
short run's wall time over the difference of their step counts, so that start-up (and PySPH's
compilation check) cancels; runs alternate between the codes so both see the same load. Memory
per particle: the difference of the peak resident sizes of the long run and of a tiny run of the
same code, over the difference of their particle counts.

    python benchmarks/speed_3d.py --dx 0.022 --short 5 --long 25 --record
    python benchmarks/speed_3d.py --codes edacsph        # edacsph alone (no ratio, no record)
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import record  # noqa: E402

PYSPH = "/usr/bin/python3"

WORKER = """
import json, sys, edacsph
from edacsph import cases
edacsph.set_threads(1)
c = cases.get("dam_break_3d")
nx, steps = int(sys.argv[1]), int(sys.argv[2])
opts = dict(c.scheme_options("wcsph"), av_alpha=0.25)
sc = c.make(nx=nx, scheme=edacsph.schemes.get("wcsph", **opts))
sim = edacsph.Simulation(sc, "wcsph", tf=100.0, max_steps=steps, **opts)
sim.run()
print(json.dumps(dict(particles=len(sc.fluid) + len(sc.wall), fluid=len(sc.fluid))))
"""


def _timed(cmd: list[str], env: dict[str, str]) -> tuple[float, int, str]:
    """Wall time, peak resident size (bytes) and stdout of one process."""
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    out = p.stdout.read()
    _, status, usage = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    if status != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{out[-2000:]}")
    return wall, usage.ru_maxrss * 1024, out


def run_edacsph(nx: int, steps: int, env: dict[str, str]) -> dict:
    wall, rss, out = _timed([sys.executable, "-c", WORKER, str(nx), str(steps)], env)
    info = json.loads(out.strip().splitlines()[-1])
    return dict(wall=wall, rss=rss, **info)


def run_pysph(dx: float, steps: int, env: dict[str, str], tmp: Path) -> dict:
    cmd = [PYSPH, "-m", "pysph.examples.dam_break_3d", "--dx", str(dx), "--max-steps", str(steps)]
    cmd += ["--disable-output", "--no-openmp", "--alpha", "0.25", "-d", str(tmp)]
    wall, rss, out = _timed(cmd, env)
    m = re.search(r"(\d+) fluid, (\d+) boundary, (\d+) obstacle", out)
    counts = [int(v) for v in m.groups()] if m else [0, 0, 0]
    return dict(wall=wall, rss=rss, particles=sum(counts), fluid=counts[0])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.022)
    ap.add_argument("--short", type=int, default=5)
    ap.add_argument("--long", type=int, default=25)
    ap.add_argument("--record", action="store_true", help="file a record under results/")
    ap.add_argument(
        "--codes",
        nargs="+",
        choices=("edacsph", "pysph"),
        default=["edacsph", "pysph"],
        help="the codes run (both for the ratio and a record)",
    )
    args = ap.parse_args(argv)
    if args.record and len(args.codes) < 2:
        ap.error("--record needs both codes (the record holds their ratio)")
    env = dict(os.environ, OMP_NUM_THREADS="1")
    tmp = Path("/tmp") / f"speed3d-{os.getpid()}"
    nx = round(0.55 / args.dx)
    runs = {}
    for code, tiny in (
        ("edacsph", lambda: run_edacsph(6, 1, env)),
        ("pysph", lambda: run_pysph(0.09, 1, env, tmp)),
    ):
        if code in args.codes:
            runs[code] = dict(tiny=tiny())
    for steps in (args.short, args.long):  # alternate the codes
        for code, fn in (
            ("edacsph", lambda s: run_edacsph(nx, s, env)),
            ("pysph", lambda s: run_pysph(args.dx, s, env, tmp)),
        ):
            if code not in runs:
                continue
            runs[code][steps] = fn(steps)
            print(code, steps, runs[code][steps], flush=True)
    table = []
    for code, r in runs.items():
        a, b, t = r[args.short], r[args.long], r["tiny"]
        step = (b["wall"] - a["wall"]) / (args.long - args.short)
        table.append(
            dict(
                code=code,
                dx=args.dx,
                particles=b["particles"],
                fluid=b["fluid"],
                s_per_step=step,
                ns_per_particle_step=1e9 * step / b["particles"],
                ns_per_fluid_step=1e9 * step / b["fluid"],
                bytes_per_particle=(b["rss"] - t["rss"]) / (b["particles"] - t["particles"]),
            )
        )
    for row in table:
        print(row)
    if len(table) < 2:
        return 0
    e, p = table
    ratio = p["s_per_step"] / e["s_per_step"]
    print(f"PySPH step / edacsph step = {ratio:.3g}")
    if args.record:
        rec = record.header("speed_3d", __file__, sys.argv[1:], pysph="1.0b1")
        rec["conditions"] = "1 thread each, shared 2-core host"
        rec["table"] = table
        rec["pysph_over_edacsph_step"] = ratio
        rec["runs"] = {k: {str(s): v for s, v in r.items()} for k, r in runs.items()}
        print(record.write(rec))
    return 0


if __name__ == "__main__":
    sys.exit(main())
