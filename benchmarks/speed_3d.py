"""3D step throughput and memory, edacsph against PySPH, on the SPHERIC Test 2 dam break.

Both run WCSPH with the Wendland C2 kernel (PySPH's WendlandQuintic) at h = 1.3 dx, artificial
viscosity alpha = 0.25 (PySPH's example's value), one thread, no output, at the same dx, each in
its own process: edacsph's ``dam_break_3d`` case (nx = 0.55/dx) and PySPH's
``pysph.examples.dam_break_3d --dx DX``. The time of a step is the difference of a long and a
short run's wall time over the difference of their step counts, so that start-up (and PySPH's
compilation check) cancels; runs alternate between the codes so both see the same load. Memory
per particle: the difference of the peak resident sizes of the long run and of a tiny run of the
same code, over the difference of their particle counts (each code's first, warm-up run is not
measured: PySPH compiles its kernels there, inside its process).

The long run is ``--long`` steps from rest, or with ``--tf`` the run to that time (the column
collapsing and the front running: the flow a user waits for, where a neighbour list with a skin
lasts fewer steps than at rest); PySPH's step count then comes from its ``profile_info.csv``
(its time step adapts). ``--skin S [S ...]`` runs edacsph once per skin (a fraction of h; 0:
lists rebuilt every step), each against the same PySPH runs.

    python benchmarks/speed_3d.py --dx 0.022 --short 5 --long 25 --record
    python benchmarks/speed_3d.py --dx 0.03 --tf 0.4 --skin 0 0.3 --record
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
nx, steps, tf, skin = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
opts = dict(c.scheme_options("wcsph"), av_alpha=0.25)
sc = c.make(nx=nx, scheme=edacsph.schemes.get("wcsph", **opts))
sim = edacsph.Simulation(sc, "wcsph", tf=tf, max_steps=steps, skin=skin, quiet=True, **opts)
sim.run()
print(json.dumps(dict(particles=len(sc.fluid) + len(sc.wall), fluid=len(sc.fluid),
                      steps=sim.step_count, builds=sim.system.builds,
                      narrow=sim.system.narrow_lists)))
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


def run_edacsph(
    nx: int, steps: int, env: dict[str, str], tf: float = 100.0, skin: float = 0.0
) -> dict:
    cmd = [sys.executable, "-c", WORKER, str(nx), str(steps), repr(tf), repr(skin)]
    wall, rss, out = _timed(cmd, env)
    info = json.loads(out.strip().splitlines()[-1])
    return dict(wall=wall, rss=rss, **info)


def run_pysph(
    dx: float, steps: int, env: dict[str, str], tmp: Path, tf: float | None = None
) -> dict:
    cmd = [PYSPH, "-m", "pysph.examples.dam_break_3d", "--dx", str(dx)]
    cmd += ["--tf", str(tf)] if tf is not None else ["--max-steps", str(steps)]
    cmd += ["--disable-output", "--no-openmp", "--alpha", "0.25", "-d", str(tmp)]
    wall, rss, out = _timed(cmd, env)
    m = re.search(r"(\d+) fluid, (\d+) boundary, (\d+) obstacle", out)
    counts = [int(v) for v in m.groups()] if m else [0, 0, 0]
    return dict(wall=wall, rss=rss, particles=sum(counts), fluid=counts[0], steps=_pysph_steps(tmp))


def _pysph_steps(out_dir: Path) -> int | None:
    """The steps of PySPH's last run in out_dir: the calls of its integrator's first stage."""
    prof = out_dir / "profile_info.csv"
    if not prof.exists():
        return None
    for line in prof.read_text().splitlines():
        f = line.split(",")
        if len(f) >= 5 and f[2] == "Integrator.stage1":
            return int(f[3])
    return None


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.022)
    ap.add_argument("--short", type=int, default=5)
    ap.add_argument("--long", type=int, default=25)
    ap.add_argument(
        "--tf", type=float, help="the long run goes to this time instead of --long steps"
    )
    ap.add_argument(
        "--skin", type=float, nargs="+", default=[0.0], help="edacsph's list skins, in h"
    )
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
    long = "tf" if args.tf is not None else args.long
    tf = 100.0 if args.tf is None else args.tf
    coders = {
        f"edacsph skin {s:g}" if len(args.skin) > 1 else "edacsph": (
            "edacsph",
            lambda n, s=s: run_edacsph(6, 1, env, skin=s),
            lambda k, s=s: run_edacsph(nx, 10**9 if k == "tf" else k, env, tf, s),
        )
        for s in args.skin
    }
    coders["pysph"] = (
        "pysph",
        lambda n: run_pysph(0.09, 1, env, tmp),
        lambda k: (
            run_pysph(args.dx, 0, env, tmp, args.tf)
            if k == "tf"
            else run_pysph(args.dx, k, env, tmp)
        ),
    )
    runs = {}
    for label, (code, tiny, _) in coders.items():
        if code in args.codes:
            tiny(0)  # warm-up: PySPH compiles its kernels in its first run, inside the process
            runs[label] = dict(tiny=tiny(0))
    for steps in (args.short, long):  # alternate the codes
        for label, (_, _, fn) in coders.items():
            if label not in runs:
                continue
            runs[label][steps] = r = fn(steps)
            print(label, steps, r, flush=True)
    table = []
    for label, r in runs.items():
        a, b, t = r[args.short], r[long], r["tiny"]
        nb = b["steps"] if long == "tf" else args.long
        if nb is None:
            raise RuntimeError(f"{label}: the step count of the run to tf was not found")
        step = (b["wall"] - a["wall"]) / (nb - args.short)
        row = dict(code=label, dx=args.dx, particles=b["particles"], fluid=b["fluid"], steps=nb)
        if "builds" in b:
            row["list_builds"] = b["builds"]
        if "narrow" in b:
            row["narrow_list"] = b["narrow"]
        table.append(
            dict(
                row,
                s_per_step=step,
                ns_per_particle_step=1e9 * step / b["particles"],
                ns_per_fluid_step=1e9 * step / b["fluid"],
                bytes_per_particle=(b["rss"] - t["rss"]) / (b["particles"] - t["particles"])
                if b["particles"] > t["particles"]
                else None,
            )
        )
    for row in table:
        print(row)
    if len(table) < 2:
        return 0
    p = table[-1]
    ratios = {e["code"]: p["s_per_step"] / e["s_per_step"] for e in table[:-1]}
    for code, ratio in ratios.items():
        print(f"PySPH step / {code} step = {ratio:.3g}")
    if args.record:
        rec = record.header("speed_3d", __file__, sys.argv[1:], pysph="1.0b1")
        rec["conditions"] = "1 thread each, shared 2-core host"
        rec["table"] = table
        if len(ratios) == 1:
            rec["pysph_over_edacsph_step"] = next(iter(ratios.values()))
        else:
            rec["pysph_over_edacsph_step"] = ratios
        rec["runs"] = {k: {str(s): v for s, v in r.items()} for k, r in runs.items()}
        print(record.write(rec))
    return 0


if __name__ == "__main__":
    sys.exit(main())
