"""Stability map: every scheme on every case at hard settings, with measured indicators.

    python benchmarks/stability_map.py [--nx 32] [--out RECORD.json] [--figure PNG]

Runs (each in its own process, with a time limit):
  Taylor-Green to t = 5 at Re = 100 and Re = 1000 on a perturbed lattice (perturb = 0.1 dx),
  the lid-driven cavity at Re = 1000 and Re = 10000 (to t = 5), the dam break (to t = 1).
Indicators, all at the end of the run (or the last good step):
  status         stable | blow-up (NaN or escape, with the step) | refused (before the run) | timeout
  p_noise        RMS of p minus its Shepard-smoothed value, over rho0 U^2
  min_dist       minimum distance between two fluid particles, over dx
  void_frac      fraction of fluid particles with fewer than half the neighbours of the lattice
                 (free-surface particles count too: compare with the initial value)
  energy_drift   |KE / KE_expected - 1| for Taylor-Green (exact decay); ke_ratio: KE max/initial
                 (cavity: final KE over that of the fluid moving at the lid speed)
  flags          clumping (min_dist < 0.3), voids (void_frac grew by > 0.1), p noise (> 0.1),
                 flow lost (energy_drift > 0.5)
Writes a benchmark record (``record.py``; by default into benchmarks/results/, where
``render.py`` tables it) and the figure (default docs/figures/stability_map.png).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import record  # benchmarks/record.py, beside this script

# (column label, scheme name, options): plain WCSPH with no artificial viscosity shows the tensile
# instability; the confined-flow schemes are forced onto the free surface to measure their failure
# (by default they refuse it before the run).
SCHEMES = [
    ("edac", "edac", {}),
    ("edac-tv", "edac-tv", {"allow_free_surface": True}),
    ("tvf", "tvf", {"allow_free_surface": True}),
    ("wcsph", "wcsph", {}),
    ("wcsph a=0", "wcsph", {"alpha": 0.0}),
]
RUNS = [
    ("taylor_green", "TG Re=100 perturbed, t=5", dict(re=100.0, perturb=0.1), 5.0),
    ("taylor_green", "TG Re=1000 perturbed, t=5", dict(re=1000.0, perturb=0.1), 5.0),
    ("cavity", "cavity Re=1000, t=5", dict(re=1000.0), 5.0),
    ("cavity", "cavity Re=10000, t=5", dict(re=10000.0), 5.0),
    ("dam_break", "dam break, t=1", dict(), 1.0),
]

WORKER = r"""
import json, sys, numpy as np
import edacsph
from edacsph import cases, find_pairs, find_neighbors
case, scheme, extra, make, tf, nx = json.loads(sys.argv[1])
mod = cases.get(case)
make = dict(make)
make["nx"] = nx if case != "dam_break" else max(nx // 2, 8)
opts = cases.scheme_options(case, scheme); opts.update(extra)
sch = edacsph.schemes.get(scheme, **opts)
scene = mod.make(scheme=sch, **make)  # a case with walls asks sch for its layer count
out = dict(status="stable", detail="")
try:
    sim = edacsph.Simulation(scene, sch, tf=tf)
except ValueError as exc:
    print(json.dumps(dict(status="refused", detail=str(exc)[:160]))); sys.exit(0)
f = scene.fluid
def ke(): return 0.5 * float(np.sum(f.m * (f.u**2 + f.v**2)))
def counts():
    pts = np.column_stack([f.x, f.y])
    nl = find_neighbors(pts, sim.scheme.kernel.radius(sim.params["h"]), scene.lo, scene.hi, scene.periodic)
    return nl.counts
c0 = counts(); full = np.median(c0)
ke0 = ke(); ke_max = ke0
t_out = np.linspace(0, tf, 21)[1:]
try:
    for t in t_out:
        sim.tf = t; sim.run(); ke_max = max(ke_max, ke())
except edacsph.BlowUpError as exc:
    out.update(status="blow-up", detail=str(exc)[:160])
P = scene.params; U = P["U"]; dx = scene.dx
pts = np.column_stack([f.x, f.y])
ok = bool(np.isfinite(pts).all())
for a in range(2):  # escaped particles (a blow-up) leave no geometry to measure
    if not scene.periodic[a]:
        ok = ok and bool(((pts[:, a] >= scene.lo[a]) & (pts[:, a] <= scene.hi[a])).all())
if ok:
    i, j = find_pairs(pts, 2 * dx, scene.lo, scene.hi, scene.periodic)
    d = pts[i] - pts[j]
    for a in range(2):
        if scene.periodic[a]:
            L = scene.hi[a] - scene.lo[a]; d[:, a] -= L * np.round(d[:, a] / L)
    out["min_dist"] = float(np.sqrt((d**2).sum(1)).min() / dx) if len(i) else float("nan")
    cn = counts()
    out["void_frac"] = float(np.mean(cn < 0.5 * full)); out["void_frac0"] = float(np.mean(c0 < 0.5 * full))
    # pressure noise: p minus its Shepard mean over neighbours, RMS, over rho0 U^2
    nl = find_neighbors(pts, sim.scheme.kernel.radius(sim.params["h"]), scene.lo, scene.hi, scene.periodic)
    q = nl.query_point_indices; jj = nl.indices.astype(int)
    pbar = np.bincount(q, weights=f.p[jj], minlength=len(f)) / np.maximum(nl.counts, 1)
    out["p_noise"] = float(np.sqrt(np.mean((f.p - pbar) ** 2)) / (P["rho0"] * U * U))
out["ke_ratio"] = ke_max / ke0 if ke0 > 0 else ke() / (0.5 * float(np.sum(f.m)) * U * U)
if case == "taylor_green" and ok:
    b = -8 * np.pi**2 * P["nu"] / P["L"] ** 2
    out["energy_drift"] = abs(ke() / (ke0 * np.exp(2 * b * sim.t)) - 1)
out["t_end"] = sim.t; out["steps"] = sim.step_count
flags = []
if out.get("min_dist", 1.0) < 0.3: flags.append("clumping")
if out.get("void_frac", 0.0) > out.get("void_frac0", 0.0) + 0.1: flags.append("voids")
if out.get("p_noise", 0.0) > 0.1: flags.append("p noise")
if out.get("energy_drift", 0.0) > 0.5: flags.append("flow lost")
out["flags"] = ", ".join(flags)
print(json.dumps(out))
"""


def run_one(case, scheme, extra, make, tf, nx, timeout):
    t0 = time.time()
    try:
        p = subprocess.run(
            [sys.executable, "-c", WORKER, json.dumps([case, scheme, extra, make, tf, nx])],
            capture_output=True,
            text=True,
            timeout=timeout,
        )
    except subprocess.TimeoutExpired:
        return dict(status="timeout", detail=f"over {timeout} s"), time.time() - t0
    if p.returncode != 0:
        return dict(
            status="crash", detail=p.stderr.strip().splitlines()[-1][:160]
        ), time.time() - t0
    return json.loads(p.stdout.strip().splitlines()[-1]), time.time() - t0


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--nx", type=int, default=32)
    ap.add_argument("--timeout", type=float, default=900)
    ap.add_argument(
        "--schemes",
        nargs="+",
        default=[c[0] for c in SCHEMES],
        help="column labels to run: " + ", ".join(c[0] for c in SCHEMES),
    )
    ap.add_argument("--out", help="record to write (default: benchmarks/results/...)")
    ap.add_argument("--figure", default="docs/figures/stability_map.png", help="PNG to draw")
    ap.add_argument(
        "--replot",
        metavar="RECORD",
        help="only redraw the figure from a record this script wrote",
    )
    ap.add_argument(
        "--update",
        metavar="RUN",
        nargs="+",
        help="re-run only the runs whose label contains one of these strings (for --schemes) and "
        "write a new record: the newest filed one with those rows replaced",
    )
    args = ap.parse_args(argv)
    if args.replot:
        if not Path(args.replot).is_file():
            ap.error(f"--replot: no record {args.replot}")
        rows = json.loads(Path(args.replot).read_text())["rows"]
        _figure(rows, list(dict.fromkeys(r["scheme"] for r in rows)), Path(args.figure))
        return
    old: list[dict] = []
    head = record.header("stability_map", __file__, argv)
    if args.update:
        filed = [r for r in record.load_all() if r["benchmark"] == "stability_map"]
        if not filed:
            ap.error(
                f"--update: no stability_map record in {record.RESULTS} (run a full map first)"
            )
        nx = filed[-1].get("settings", {}).get("nx")
        if nx != args.nx:
            ap.error(f"--update: {filed[-1]['_file']} was made at --nx {nx}, not {args.nx}")
        old = filed[-1]["rows"]
        head["source"] = f"{filed[-1]['_file']} with the --update rows re-run"
    new = {}
    for case, label, make, tf in RUNS:
        if args.update and not any(u in label for u in args.update):
            continue
        for col, scheme, extra in [c for c in SCHEMES if c[0] in args.schemes]:
            res, wall = run_one(case, scheme, extra, make, tf, args.nx, args.timeout)
            row = dict(run=label, scheme=col, wall_s=round(wall, 1), **res)
            new[(label, col)] = row
            print(json.dumps(row), flush=True)
    if args.update:  # the old table, with the re-run rows replaced in place
        rows = [new.get((r["run"], r["scheme"]), r) for r in old]
        args.schemes = list(dict.fromkeys(r["scheme"] for r in rows))
    else:
        rows = list(new.values())
    keys = [
        "run",
        "scheme",
        "status",
        "flags",
        "p_noise",
        "min_dist",
        "void_frac",
        "void_frac0",
        "energy_drift",
        "ke_ratio",
        "t_end",
        "steps",
        "wall_s",
        "detail",
    ]
    rows = [{k: r[k] for k in keys if r.get(k) not in (None, "")} for r in rows]
    doc = dict(head, conditions="one process a run", settings=dict(nx=args.nx), rows=rows)
    print(f"wrote {record.write(doc, args.out)}")
    Path(args.figure).parent.mkdir(parents=True, exist_ok=True)
    _figure(rows, args.schemes, Path(args.figure))


def _figure(rows, schemes, path):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    labels = list(dict.fromkeys(r["run"] for r in rows))
    colour = {
        "stable": "#4caf50",
        "stable, flagged": "#fdd835",  # ran to the end, but an indicator says the answer is poor
        "blow-up": "#e53935",
        "refused": "#9e9e9e",
        "timeout": "#ff9800",
        "crash": "#000000",
    }
    fig = Figure(figsize=(9, 4.5))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(111)
    from matplotlib.patches import Patch, Rectangle

    for r in rows:
        x, y = schemes.index(r["scheme"]), labels.index(r["run"])
        status = r["status"]
        if status == "stable" and r.get("flags"):
            status = "stable, flagged"
        ax.add_patch(Rectangle((x - 0.5, y - 0.5), 1, 1, color=colour.get(status, "white")))
        txt = r["status"] + (f"\n{r['flags']}" if r.get("flags") else "")
        if "p_noise" in r:
            txt += f"\np noise {r['p_noise']:.2g}\nmin d {r.get('min_dist', float('nan')):.2f} dx"
        ax.text(x, y, txt, ha="center", va="center", fontsize=7)
    ax.set_xlim(-0.5, len(schemes) - 0.5)
    ax.set_ylim(-0.5, len(labels) - 0.5)
    ax.set_xticks(range(len(schemes)), schemes)
    ax.set_yticks(range(len(labels)), labels)
    ax.invert_yaxis()
    ax.set_title("Stability map: status and indicators at the end of each run")
    seen = {
        ("stable, flagged" if r["status"] == "stable" and r.get("flags") else r["status"])
        for r in rows
    }
    ax.legend(
        handles=[Patch(color=c, label=k) for k, c in colour.items() if k in seen],
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        fontsize=7,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=120)


if __name__ == "__main__":
    main()
