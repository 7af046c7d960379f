"""Dam-break walls at impacts: penetration, surge front and right-wall pressure, per wall variant.

The 2D dam break (case ``dam_break``, scheme ``edac``) to ``--tf`` at each ``--nx``, for each wall
treatment of ``--variants`` (VARIANTS below: clipping of the fluid's negative pressure in
fluid-wall pairs, the acoustic wall pressure, the mirrored normal velocity in the divergence,
with and without artificial viscosity). Every step it measures

  penetration   the largest distance of a fluid particle centre past a wall surface (x = 0 and
                x = tank below the tank's top, y = 0), over dx; ``through``: how many particles
                ever were beyond the wall layers (or left the tank through a wall) without
                having been above the walls' top (a splash over a wall falls outside it);
and every ``--sample`` seconds
  front         Z/W = (max x + dx/2)/W against T = t sqrt(2 g/W), reported at T = 1, 1.5, 2, 2.5
                beside Koshizuka & Oka (1996) and Martin & Moyce (1952) (edacsph/data);
  p_wall        the Adami pressure of the right wall's surface layer at y = 0.2 H (linear in y
                between the two nearest wall particles), over rho0 g H, against T.

With ``--pysph-dir DIR`` (output folders of ``/usr/bin/python3 -m pysph.examples.dam_break_2d
--scheme edac --dx ... -d DIR``, whose wall surface lies half a spacing inside its first wall
layer) PySPH's front and right-wall pressure at the same points come beside them.

    python benchmarks/dam_break_walls.py [--nx 20 40] [--variants impact impact-noav clip]
        [--tf 2.5] [--adaptive-dt] [--remove-escaped] [--pysph-dir nx20=/tmp/db20 ...] [--json out.json] [--record]

With ``--adaptive-dt`` every run takes steps that follow the flow (``Simulation(adaptive_dt=
True)``, never longer than the fixed step); its variant is named with `` adaptive-dt`` and
``dt_min_ratio`` is its least step over the fixed one. With ``--remove-escaped`` fluid that
leaves the box is removed (``Simulation(escaped="remove")``); its variant is named with
`` remove-escaped`` and ``escaped`` counts the particles removed.

``--json`` writes a benchmark record (``record.py``); ``--record`` files it under
benchmarks/results/ as well. Runs are one thread each, in this process, one after another.
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from typing import Any

import numpy as np
import record  # benchmarks/record.py, beside this script

#: wall variants: the EDAC options over the case's defaults
VARIANTS: dict[str, dict[str, Any]] = {
    "clip": dict(wall_pushes_only=True, wall_impedance=0.0, wall_mirror=0.0, av_alpha=0.1),
    "clip-noav": dict(wall_pushes_only=True, wall_impedance=0.0, wall_mirror=0.0, av_alpha=0.0),
    "none": dict(wall_pushes_only=False, wall_impedance=0.0, wall_mirror=0.0, av_alpha=0.1),
    "none-noav": dict(wall_pushes_only=False, wall_impedance=0.0, wall_mirror=0.0, av_alpha=0.0),
    "impedance": dict(wall_pushes_only=False, wall_impedance=1.0, wall_mirror=0.0, av_alpha=0.1),
    "mirror": dict(wall_pushes_only=False, wall_impedance=0.0, wall_mirror=1.0, av_alpha=0.1),
    "impact": dict(wall_pushes_only=False, wall_impedance=1.0, wall_mirror=1.0, av_alpha=0.1),
    "impact-noav": dict(wall_pushes_only=False, wall_impedance=1.0, wall_mirror=1.0, av_alpha=0.0),
}
#: non-dimensional times at which the front is reported
FRONT_T = (1.0, 1.5, 2.0, 2.5)
PROBE_Y = 0.2  # of H


class WallMonitor:
    """A writer (edacsph.writers) measuring penetration every step and front and right-wall
    pressure every ``every_sample`` steps."""

    def __init__(self, scene: Any, layers: int, every_sample: int) -> None:
        P = scene.params
        self.dx, self.tank, self.W, self.H = scene.dx, P["tank"], P["W"], P["H"]
        self.rho_gH = P["rho0"] * P["gravity"] * P["H"]
        self.factor = math.sqrt(2 * P["gravity"] / self.W)
        self.layers = layers
        self.every = 1
        self.every_sample = every_sample
        self.pen = 0.0
        self.through: set[int] = set()
        self.over: set[int] = set()  # ids that were above the walls' top layer
        self.T: list[float] = []
        self.Z: list[float] = []
        self.p: list[float] = []
        w = scene.wall
        surf = np.abs(w.x - (self.tank + 0.5 * self.dx)) < 1e-9 * self.tank
        idx = np.nonzero(surf & (w.y > 0))[0]
        self.probe_idx = idx[np.argsort(w.y[idx])]
        self.dt_ratio = math.inf  # min over the run of the adaptive step (below) over the fixed one
        self.umax = self.amax = 0.0

    def adaptive_dt(self, sim: Any) -> float:
        """min(0.25 h/(c0 + |u|max), 0.25 sqrt(h/|a|max)): the step a time step following the
        largest speed and acceleration would take now (the fixed one uses U for |u|max and g
        for |a|max)."""
        from edacsph.schemes.base import step_bound

        f, h, c0 = sim.scene.fluid, sim.params["h"], sim.params["c0"]
        u2 = f.u**2 + f.v**2
        a2 = f["au"] ** 2 + f["av"] ** 2
        umax, amax = float(np.sqrt(u2.max())), float(np.sqrt(a2.max()))
        self.umax, self.amax = max(self.umax, umax), max(self.amax, amax)
        return step_bound(h, c0, umax, amax)

    def attach(self, sim: Any) -> None:
        pass

    def flush(self, sim: Any) -> None:
        pass

    def sample(self, sim: Any) -> None:
        f = sim.scene.fluid
        self.dt_ratio = min(self.dt_ratio, self.adaptive_dt(sim) / sim.dt)
        x, y = f.x, f.y
        ids_all = f["id"] if "id" in f.properties else np.arange(len(f))
        self.over.update(int(i) for i in ids_all[y > self.tank - 0.5 * self.dx])
        inside = y < self.tank
        past = np.maximum(np.where(inside, np.maximum(-x, x - self.tank), -np.inf), -y)
        self.pen = max(self.pen, float(past.max()) / self.dx)
        deep = self.layers * self.dx
        out = np.nonzero(past > deep)[0]
        if len(out):
            # particle ids change with re-sorting: count by the original id when there is one
            self.through.update(int(i) for i in ids_all[out] if int(i) not in self.over)
        if sim.step_count % self.every_sample == 0:
            self.T.append(sim.t * self.factor)
            self.Z.append(float((x.max() + 0.5 * self.dx) / self.W))
            self.p.append(self.wall_pressure(sim) / self.rho_gH)

    def wall_pressure(self, sim: Any) -> float:
        w = sim.scene.wall
        ys = w.y[self.probe_idx]
        ps = w["p"][self.probe_idx]
        return float(np.interp(PROBE_Y * self.H, ys, ps))


def fronts_at(T: list[float], Z: list[float], at: tuple[float, ...] = FRONT_T) -> list[float]:
    T_, Z_ = np.asarray(T), np.asarray(Z)
    return [float(np.interp(t, T_, Z_)) if len(T_) and T_[-1] >= t else math.nan for t in at]


def run_edacsph(
    nx: int,
    variant: str,
    tf: float,
    sample: float,
    adaptive_dt: bool = False,
    remove_escaped: bool = False,
) -> dict[str, Any]:
    import edacsph
    from edacsph import cases

    opts = cases.scheme_options("dam_break", "edac")
    opts.update(VARIANTS[variant])
    sch = edacsph.schemes.get("edac", **opts)
    scene = cases.get("dam_break").make(scheme=sch, nx=nx)
    scene.fluid.add_property("id", np.arange(len(scene.fluid), dtype=float))
    mon = WallMonitor(scene, sch.wall_layers(2), 1)
    sim = edacsph.Simulation(
        scene,
        sch,
        tf=tf,
        threads=1,
        checkpoint_every=0,
        writers=[mon],
        adaptive_dt=adaptive_dt,
        escaped="remove" if remove_escaped else "stop",
    )
    mon.every_sample = max(1, int(round(sample / sim.dt)))  # the step is known now
    status = "ok"
    t0 = time.perf_counter()
    try:
        sim.run()
    except edacsph.BlowUpError as exc:
        status = f"blow-up: {str(exc)[:120]}"
    wall = time.perf_counter() - t0
    return dict(
        nx=nx,
        variant=variant
        + (" adaptive-dt" if adaptive_dt else "")
        + (" remove-escaped" if remove_escaped else ""),
        options=VARIANTS[variant],
        status=status,
        t=sim.t,
        steps=sim.step_count,
        dt=sim.dt,
        dt_min=sim.info.dt_min,
        wall_s=round(wall, 1),
        penetration_dx=round(mon.pen, 4),
        through=len(mon.through),
        escaped=(sim.mass_balance() or {}).get("n_escaped", 0),
        front=fronts_at(mon.T, mon.Z),
        dt_adaptive_over_fixed=round(mon.dt_ratio, 4),
        umax=round(mon.umax, 3),
        amax=round(mon.amax, 1),
        series=dict(T=mon.T, Z=mon.Z, p=mon.p),
    )


PYSPH_READER = r"""
import glob, json, sys, numpy as np
from pysph.solver.utils import load
d, W, H, tank, rho0, g = sys.argv[1], 1.0, 2.0, 4.0, 1000.0, 9.81
files = [f for f in glob.glob(d + "/*_*.*") if f.rsplit("_", 1)[1].split(".")[0].isdigit()]
files.sort(key=lambda f: int(f.rsplit("_", 1)[1].split(".")[0]))
T, Z, P, L = [], [], [], []
for fn in files:
    data = load(fn)
    fl, b = data["arrays"]["fluid"], data["arrays"]["boundary"]
    t = data["solver_data"]["t"]
    xb = b.get("x"); yb = b.get("y"); pb = b.get("p")
    dx = float(np.min(np.diff(np.unique(np.round(xb, 9)))))
    # PySPH's frame: first wall layers at x = 0, x = tank, y = 0; surfaces half a spacing inside
    surf = np.abs(xb - tank) < 1e-6
    i = np.argsort(yb[surf])
    T.append(t * np.sqrt(2 * g / W))
    # the front of the fluid inside the tank (PySPH's walls let particles through at this set-up:
    # those past a wall surface by more than the wall layers are counted apart)
    xf, yf = fl.get("x"), fl.get("y")
    s = 0.5 * dx
    past = np.maximum(np.where(yf < tank, np.maximum(s - xf, xf - (tank - s)), -np.inf), s - yf)
    inside = past <= 4 * dx
    L.append(int((~inside).sum()))
    Z.append(float((xf[inside].max() - s + 0.5 * dx) / W))
    P.append(float(np.interp(0.5 * dx + 0.2 * H, yb[surf][i], pb[surf][i])) / (rho0 * g * H))
print(json.dumps(dict(T=T, Z=Z, p=P, dx=dx, through=L)))
"""


def read_pysph(directory: str, python: str) -> dict[str, Any]:
    out = subprocess.run(
        [python, "-c", PYSPH_READER, directory], capture_output=True, text=True, check=True
    )
    s = json.loads(out.stdout.strip().splitlines()[-1])
    s["front"] = fronts_at(s["T"], s["Z"])
    return s


def references() -> dict[str, list[float]]:
    from edacsph.cases import dam_break

    out = {}
    for name in ("koshizuka_oka", "martin_moyce"):
        ref = dam_break.reference(name)
        out[name] = [
            float(np.interp(t, ref[:, 0], ref[:, 1])) if ref[0, 0] <= t <= ref[-1, 0] else math.nan
            for t in FRONT_T
        ]
    return out


def table(runs: list[dict[str, Any]], pysph: dict[str, dict[str, Any]]) -> list[dict[str, Any]]:
    rows = []
    for r in runs:
        row = dict(
            code="edacsph",
            nx=r["nx"],
            variant=r["variant"],
            status=r["status"],
            t=round(r["t"], 4),
            penetration_dx=r["penetration_dx"],
            through=r["through"],
            escaped=r.get("escaped", 0),
            p_peak=round(max(r["series"]["p"]), 3) if r["series"]["p"] else math.nan,
            dt_ratio=r["dt_adaptive_over_fixed"],
            dt_min_ratio=round(r["dt_min"] / r["dt"], 4) if "dt_min" in r else None,
            wall_s=r["wall_s"],
        )
        for t, z in zip(FRONT_T, r["front"], strict=True):
            row[f"Z@T{t:g}"] = round(z, 3)
        rows.append(row)
    for key, s in pysph.items():
        row = dict(code="pysph", nx=key, variant="edac (clamp_p)", status="ok")
        row["t"] = round(s["T"][-1] / math.sqrt(2 * 9.81), 4) if s["T"] else None
        row["p_peak"] = round(max(s["p"]), 3) if s["p"] else math.nan
        row["through"] = max(s["through"]) if s["through"] else 0
        for t, z in zip(FRONT_T, s["front"], strict=True):
            row[f"Z@T{t:g}"] = round(z, 3)
        rows.append(row)
    for name, zs in references().items():
        row = dict(code=name, nx="", variant="experiment", status="")
        for t, z in zip(FRONT_T, zs, strict=True):
            row[f"Z@T{t:g}"] = None if math.isnan(z) else round(z, 3)
        rows.append(row)
    return rows


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--nx", type=int, nargs="*", default=[20, 40], help="none: PySPH only")
    ap.add_argument("--variants", nargs="+", default=["impact", "impact-noav"], choices=VARIANTS)
    ap.add_argument("--tf", type=float, default=2.5)
    ap.add_argument("--sample", type=float, default=0.005, help="seconds between samples")
    ap.add_argument(
        "--adaptive-dt",
        action="store_true",
        help="steps that follow the flow (Simulation(adaptive_dt))",
    )
    ap.add_argument(
        "--remove-escaped",
        action="store_true",
        help="remove fluid that leaves the box (Simulation(escaped='remove'))",
    )
    ap.add_argument("--pysph-dir", nargs="*", default=[], help="LABEL=DIR of PySPH's outputs")
    ap.add_argument("--pysph", default="/usr/bin/python3", help="the Python that has PySPH")
    ap.add_argument("--json", help="write the record here")
    ap.add_argument("--record", action="store_true", help="file it under benchmarks/results/")
    args = ap.parse_args(argv)
    rec = record.header("dam_break_walls", __file__, argv)
    runs = []
    for nx in args.nx:
        for v in args.variants:
            r = run_edacsph(nx, v, args.tf, args.sample, args.adaptive_dt, args.remove_escaped)
            print(
                f"nx={nx} {v}: {r['status']} pen={r['penetration_dx']:.3f} dx "
                f"through={r['through']} escaped={r['escaped']} front={[round(z, 3) for z in r['front']]} "
                f"({r['wall_s']} s)",
                flush=True,
            )
            runs.append(r)
    pysph = {}
    for spec in args.pysph_dir:
        label, _, d = spec.partition("=")
        pysph[label] = read_pysph(d, args.pysph)
    rec["conditions"] = "1 thread per run, runs one after another (timings not the point)"
    rec["table"] = table(runs, pysph)
    rec["runs"] = runs
    rec["pysph"] = pysph
    for row in rec["table"]:
        print(row)
    for path in ([args.json] if args.json else []) + ([None] if args.record else []):
        print(f"wrote {record.write(rec, path)}")


if __name__ == "__main__":
    sys.exit(main())
