"""SPHERIC Test 2 (3D dam break onto a box): impact time and peak pressure at the probes P1 and
P3, and the water front before impact, edacsph beside PySPH's ``dam_break_3d`` and the
experiment (Kleefsman et al. 2005).

Both codes run at the same dx (edacsph's ``dam_break_3d`` case at nx = H/dx, H = 0.55 m; PySPH's
``pysph.examples.dam_break_3d --dx DX``), one thread each, each in its own process. edacsph runs
each scheme asked for with the case's options (``--schemes edac wcsph``; WCSPH with PySPH's
artificial viscosity alpha = 0.25); PySPH runs its example as it is (WCSPH, Wendland C2 at
h = 1.3 dx, adaptive time step). Pressures are p* = p / (rho g H) against T = t sqrt(g/H); the
impact is the first T at which p* reaches 0.5 and the peak the largest p* within 0.5 after it
(``edacsph.cases.dam_break_3d.impact``, applied alike to both codes and to the experiment).
edacsph's probes interpolate the fluid (Shepard-normalised SPH sum); PySPH's post-processing
interpolates fluid, obstacle and boundary particles alike (its ``Interpolator``, Shepard). The
front is the largest x of the fluid within 2 dx of the floor, plus dx/2, at the output times.

    python benchmarks/dam_break_3d.py --nx 10 --tf 0.9 --record
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import record  # noqa: E402

PYSPH = "/usr/bin/python3"
#: times (s) at which the front is read, all before the water reaches the box (x = 2.42 m)
FRONT_TIMES = (0.1, 0.2, 0.3, 0.4)

WORKER = """
import json, sys, numpy as np, edacsph
from edacsph import cases
from edacsph.probes import Probes
edacsph.set_threads(1)
c = cases.get("dam_break_3d")
nx, scheme, tf, times = int(sys.argv[1]), sys.argv[2], float(sys.argv[3]), json.loads(sys.argv[4])
opts = dict(c.scheme_options(scheme))
if scheme == "wcsph":
    opts["av_alpha"] = 0.25  # PySPH's example's value
sc = c.make(nx=nx, scheme=edacsph.schemes.get(scheme, **opts))
pr = Probes(c.probes(sc.params), every=c.probe_every, fields=("p",))
sim = edacsph.Simulation(sc, scheme, tf=tf, probes=pr, **opts)
fronts = []
for t in [*(u for u in times if u < tf), tf]:
    sim.tf = t
    sim.run()
    e = c.errors(sc, sim.t)
    fronts.append([sim.t, e["front"]])
tab = pr.table()
print(json.dumps(dict(
    particles=len(sc.fluid) + len(sc.wall), fluid=len(sc.fluid), steps=sim.step_count,
    dt=sim.dt, t=list(map(float, tab["t"])), P1=list(map(float, tab["P1"])),
    P3=list(map(float, tab["P3"])), fronts=fronts[:-1])))
"""

# Run under PySPH's interpreter: the front at each output file, from the fluid's positions.
PYSPH_FRONTS = """
import json, sys, numpy as np
from pysph.solver.utils import get_files, load
dx = float(sys.argv[2])
out = []
for f in get_files(sys.argv[1]):
    d = load(f)
    fl = d["arrays"]["fluid"]
    low = fl.z < 2 * dx
    out.append([float(d["solver_data"]["t"]), float(fl.x[low].max() + 0.5 * dx) if low.any() else None])
print(json.dumps(out))
"""


def _run(cmd: list[str], env: dict[str, str]) -> tuple[float, str]:
    t0 = time.perf_counter()
    p = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd[:4])} ... failed:\n{(p.stdout + p.stderr)[-2000:]}")
    return time.perf_counter() - t0, p.stdout


def run_edacsph(nx: int, scheme: str, tf: float, env: dict[str, str]) -> dict:
    cmd = [sys.executable, "-c", WORKER, str(nx), scheme, str(tf), json.dumps(FRONT_TIMES)]
    wall, out = _run(cmd, env)
    r = json.loads(out.strip().splitlines()[-1])
    r["wall"] = wall
    return r


def run_pysph(dx: float, tf: float, env: dict[str, str], out_dir: Path) -> dict:
    # outputs every ~0.01 s at the example's initial dt (0.25 h / (1.1 c0))
    c0 = 10.0 * np.sqrt(2 * 9.81 * 0.55)
    pfreq = max(1, int(round(0.01 / (0.25 * 1.3 * dx / (1.1 * c0)))))
    cmd = [PYSPH, "-m", "pysph.examples.dam_break_3d", "--dx", str(dx), "--tf", str(tf)]
    cmd += ["--no-openmp", "--pfreq", str(pfreq), "-d", str(out_dir)]
    wall, out = _run(cmd, env)
    if not (out_dir / "results.npz").exists():  # its post-processing did not run
        tail = " ".join(out.strip().splitlines()[-2:])
        raise RuntimeError(f"PySPH wrote no probe pressures (results.npz) in {out_dir}: {tail}")
    res = np.load(out_dir / "results.npz")
    T, p = np.asarray(res["t"]), np.asarray(res["p0"])
    _, fr = _run([PYSPH, "-c", PYSPH_FRONTS, str(out_dir), str(dx)], env)
    fronts = json.loads(fr.strip().splitlines()[-1])
    return dict(wall=wall, T=T.tolist(), P1=p[:, 0].tolist(), P3=p[:, 1].tolist(), fronts=fronts)


def _front_at(fronts: list[list[float]], t: float) -> float | None:
    """The front at the output time nearest ``t`` (None when no output is within 0.02 s)."""
    if not fronts:
        return None
    k = int(np.argmin([abs(f[0] - t) for f in fronts]))
    return fronts[k][1] if abs(fronts[k][0] - t) <= 0.02 else None


def summary(
    name: str, T: np.ndarray, p1: np.ndarray, p3: np.ndarray, T3: np.ndarray | None = None
) -> dict:
    """Impact time and peak at P1 and P3 (``T3``: P3's own times where they differ)."""
    from edacsph.cases import dam_break_3d as db

    a, b = db.impact(T, p1), db.impact(T if T3 is None else T3, p3)
    return dict(
        code=name,
        P1_T_impact=a["T_impact"],
        P1_peak=a["p_peak"],
        P3_T_impact=b["T_impact"],
        P3_peak=b["p_peak"],
    )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, nargs="+", default=[10], help="particles across H")
    ap.add_argument("--schemes", nargs="+", default=["edac", "wcsph"])
    ap.add_argument("--tf", type=float, default=0.9, help="end time, s (impact near 0.45 s)")
    ap.add_argument("--no-pysph", action="store_true")
    ap.add_argument("--record", action="store_true", help="file a record under results/")
    args = ap.parse_args(argv)
    from edacsph.cases import dam_break_3d as db

    # the header now: the commit and command that ran, even if the tree changes during the run
    rec = record.header(
        "dam_break_3d", __file__, argv if argv is not None else sys.argv[1:], pysph="1.0b1"
    )
    env = dict(os.environ, OMP_NUM_THREADS="1")
    H, g, rho0 = 0.55, 9.81, 1000.0
    scale_T, scale_p = np.sqrt(g / H), 1.0 / (rho0 * g * H)
    P1, P3 = db.reference("P1"), db.reference("P3")
    table = [summary("experiment (Kleefsman et al. 2005)", P1[:, 0], P1[:, 1], P3[:, 1], P3[:, 0])]
    runs = {}
    for nx in args.nx:
        dx = H / nx
        for scheme in args.schemes:
            r = run_edacsph(nx, scheme, args.tf, env)
            T = np.asarray(r["t"]) * scale_T
            row = summary(
                f"edacsph {scheme}", T, np.asarray(r["P1"]) * scale_p, np.asarray(r["P3"]) * scale_p
            )
            row.update(nx=nx, dx=dx, particles=r["particles"], wall_s=r["wall"])
            row.update({f"front_t{t:g}": _front_at(r["fronts"], t) for t in FRONT_TIMES})
            table.append(row)
            runs[f"edacsph-{scheme}-{nx}"] = r
            print(row, flush=True)
        if not args.no_pysph:
            out = Path("/tmp") / f"db3d-pysph-{os.getpid()}-{nx}"
            r = run_pysph(dx, args.tf, env, out)
            row = summary(
                "PySPH wcsph", np.asarray(r["T"]), np.asarray(r["P1"]), np.asarray(r["P3"])
            )
            row.update(nx=nx, dx=dx, wall_s=r["wall"])
            row.update({f"front_t{t:g}": _front_at(r["fronts"], t) for t in FRONT_TIMES})
            table.append(row)
            runs[f"pysph-{nx}"] = r
            print(row, flush=True)
    if args.record:
        rec["conditions"] = "1 thread each, shared 2-core host; T = t sqrt(g/H), p* = p/(rho g H)"
        rec["table"] = table
        rec["series"] = runs
        print(record.write(record.strict(rec)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
