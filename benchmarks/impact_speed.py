"""Cost of the impact wall terms (wall_impedance, wall_mirror) in the EDAC rate stage, with and
without artificial viscosity, in one process, interleaved over rounds.

One dam break (edac, journal or seed form, h = 1.3 dx) is stepped a little with every option on,
then its rate stage (``System.edac_rates``) is called on that one state with the four parameter
sets impact on/off x artificial viscosity on/off, in an order rotated every round: all four read
the same rows. The same is done on Taylor-Green (periodic, no walls: fluid-fluid rows only, where
the impact terms add nothing). Per round, each variant's median seconds per call; reported per
case and form, the ratio impact on / off with and without viscosity (median and range over the
rounds) and the seconds per call; the same for the viscosity on/off with the impact terms off
and on. ``--steps`` also times whole steps of four simulations of the dam break, alternated by
blocks.

    python benchmarks/impact_speed.py [--nx 30] [--rounds 7] [--calls 40] [--json out.json]
    python benchmarks/impact_speed.py --record [--label after]   # a dated record in results/

``--label`` names the build in the rows (run the script once per build to compare two: each
ratio is measured within its own process, the builds' ratios side by side in the table).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from typing import Any

import record

import edacsph
from edacsph import _core, cases

#: (impact, artificial viscosity) -> label
VARIANTS = {
    (False, False): "plain",
    (True, False): "impact",
    (False, True): "av",
    (True, True): "impact+av",
}
AV_ALPHA, IMPEDANCE, MIRROR = 0.1, 1.0, 1.0


def options(form: str, impact: bool, av: bool) -> dict[str, Any]:
    """The dam break's edac options for one variant."""
    return dict(
        form=form,
        hdx=1.3,
        clamp_wall_pressure=True,
        av_alpha=AV_ALPHA if av else 0.0,
        wall_impedance=IMPEDANCE if impact else 0.0,
        wall_mirror=MIRROR if impact else 0.0,
    )


def params(sim: edacsph.Simulation, impact: bool, av: bool) -> Any:
    """``sim``'s EdacParams with the variant's impact and viscosity coefficients."""
    p = sim.scheme.rate_params()
    p.alpha_av = AV_ALPHA if av else 0.0
    p.wall_impedance = IMPEDANCE if impact else 0.0
    p.wall_mirror = MIRROR if impact else 0.0
    return p


def make(case: str, nx: int, form: str, warm: int) -> edacsph.Simulation:
    """``case`` with every option it takes on, stepped ``warm`` steps (its rates then evaluated once)."""
    scene = cases.get(case).make(nx=nx)
    walls = scene.wall is not None and len(scene.wall) > 0
    opts = options(form, walls, True)  # the impact options need walls (the core's terms do not)
    sim = edacsph.Simulation(scene, "edac", tf=1e9, max_steps=warm, **opts)
    sim.run()
    return sim


def time_rates(sim: edacsph.Simulation, rounds: int, calls: int) -> dict[str, list[float]]:
    """Per variant, its median seconds per edac_rates call in each round."""
    s = sim.system
    ps = {lab: params(sim, *key) for key, lab in VARIANTS.items()}
    labels = list(ps)
    out: dict[str, list[float]] = {lab: [] for lab in labels}
    for lab in labels:  # warm-up
        s.edac_rates(ps[lab])
    for k in range(rounds):
        order = labels[k % 4 :] + labels[: k % 4]
        for lab in order:
            ts = []
            for _ in range(calls):
                t0 = time.perf_counter()
                s.edac_rates(ps[lab])
                ts.append(time.perf_counter() - t0)
            out[lab].append(statistics.median(ts))
    return out


def time_steps(nx: int, form: str, rounds: int, steps: int) -> dict[str, list[float]]:
    """Per variant, seconds per step of its own dam break in each round (blocks alternated)."""
    sims = {}
    for key, lab in VARIANTS.items():
        sim = edacsph.Simulation(
            cases.get("dam_break").make(nx=nx), "edac", tf=1e9, max_steps=0, **options(form, *key)
        )
        sims[lab] = sim
    labels = list(sims)
    out: dict[str, list[float]] = {lab: [] for lab in labels}
    for k in range(rounds):
        order = labels[k % 4 :] + labels[: k % 4]
        for lab in order:
            sim = sims[lab]
            sim.max_steps = sim.step_count + steps
            t0 = time.perf_counter()
            sim.run()
            out[lab].append((time.perf_counter() - t0) / steps)
    return out


def ratios(t: dict[str, list[float]], num: str, den: str) -> dict[str, float]:
    r = [a / b for a, b in zip(t[num], t[den])]
    return dict(median=statistics.median(r), min=min(r), max=max(r))


def rows_of(what: str, case: str, form: str, n: int, t: dict[str, list[float]]) -> list[dict]:
    """Table rows: the impact terms on/off with the viscosity off and on, then the viscosity
    on/off with the impact terms off and on."""
    rows = []
    for term, other, base, on in (
        ("impact", "viscosity off", "plain", "impact"),
        ("impact", "viscosity on", "av", "impact+av"),
        ("viscosity", "impact off", "plain", "av"),
        ("viscosity", "impact on", "impact", "impact+av"),
    ):
        r = ratios(t, on, base)
        rows.append(
            dict(
                stage=what,
                case=case,
                form=form,
                particles=n,
                term=term,
                other=other,
                off_us=1e6 * statistics.median(t[base]),
                on_us=1e6 * statistics.median(t[on]),
                ratio=r["median"],
                ratio_min=r["min"],
                ratio_max=r["max"],
            )
        )
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--nx", type=int, default=30)
    ap.add_argument("--forms", nargs="+", default=["journal", "seed"])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--calls", type=int, default=40, help="rate calls per variant and round")
    ap.add_argument("--warm", type=int, default=100, help="steps before the rate calls")
    ap.add_argument("--steps", type=int, default=0, help="also time blocks of this many steps")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--json", help="write the figures here")
    ap.add_argument("--record", action="store_true", help="write a record to benchmarks/results/")
    ap.add_argument("--conditions", help="free text for the record")
    ap.add_argument("--label", help="a name for the build timed, in every row (e.g. before, after)")
    args = ap.parse_args(argv)
    edacsph.set_threads(args.threads)
    assert hasattr(_core, "EdacParams")
    rec = record.header("impact_speed", __file__, argv)
    table: list[dict] = []
    raw: dict[str, Any] = {}
    for form in args.forms:
        for case in ("dam_break", "taylor_green"):
            sim = make(case, args.nx, form, args.warm)
            t = time_rates(sim, args.rounds, args.calls)
            raw[f"rates/{case}/{form}"] = t
            table += rows_of("edac_rates", case, form, len(sim.scene.fluid), t)
        if args.steps:
            t = time_steps(args.nx, form, args.rounds, args.steps)
            raw[f"steps/dam_break/{form}"] = t
            n = len(cases.get("dam_break").make(nx=args.nx).fluid)
            table += rows_of("step", "dam_break", form, n, t)
    for r in table:
        if args.label:
            r["build"] = args.label
        print(
            f"{r['stage']:10s} {r['case']:12s} {r['form']:7s} N={r['particles']:5d} "
            f"{r['term']:9s} ({r['other']:13s}) off {r['off_us']:8.1f} us  on {r['on_us']:8.1f} us  "
            f"on/off {r['ratio']:.3f} ({r['ratio_min']:.3f}-{r['ratio_max']:.3f})"
        )
    rec["conditions"] = args.conditions or (
        f"{args.threads} thread(s), OMP_WAIT_POLICY={os.environ.get('OMP_WAIT_POLICY', '')}, "
        f"load average {os.getloadavg()[0]:.1f}"
    )
    rec["table"] = table
    rec["raw"] = raw
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(record.strict(rec), fh, indent=1)
    if args.record:
        print(f"wrote {record.write(rec)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
