"""Hashes of short runs of every scheme variant, for checking that a change of the core keeps
results bitwise (or finding which variant it moves).

Each run builds a small scene, steps it a fixed number of steps with every option spelled out,
and hashes every property of every particle array (names, dtypes and bytes, in sorted order).
The same run is made on 1 and 2 threads; the two hashes must agree (determinism), and a change
that keeps arithmetic keeps every hash.

Hashes depend on the build (compiler, -march, -ffp-contract), so compare two builds on the same
machine:

    python benchmarks/hash_runs.py -o before.json          # with the old build installed
    python benchmarks/hash_runs.py -o after.json --compare before.json
    python benchmarks/hash_runs.py --skin 0 --compare before.json   # lists rebuilt every step

``--skin`` sets the runs' neighbour-list skin (a fraction of h; default: the Simulation's). A
skin changes the order of the neighbour sums, hence the hashes, against lists rebuilt every
step; ``--skin 0`` runs the lists of builds that have no skin.

Exit status: 0 when every hash agrees across threads (and with --compare, with the other
file), 1 otherwise.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from typing import Any

import numpy as np

import edacsph
from edacsph import cases

# (id, case, make arguments, scheme, scheme options, steps). Rates are kept in float64 here so
# that the runs do not depend on the carried-rate rounding default.
RUNS: list[tuple[str, str, dict[str, Any], str, dict[str, Any], int]] = [
    ("edac-journal", "taylor_green", dict(nx=20, perturb=0.1), "edac", dict(form="journal"), 40),
    ("edac-seed", "taylor_green", dict(nx=20, perturb=0.1), "edac", dict(form="seed"), 40),
    ("edac-tv", "taylor_green", dict(nx=20, perturb=0.1), "edac-tv", dict(ctvf=False), 40),
    ("tvf", "taylor_green", dict(nx=20, perturb=0.1), "tvf", {}, 40),
    ("wcsph", "taylor_green", dict(nx=20, perturb=0.1), "wcsph", {}, 40),
    ("edac-journal-walls", "poiseuille", dict(nx=10, layers=3), "edac", {}, 40),
    ("edac-seed-walls", "poiseuille", dict(nx=10, layers=3), "edac", dict(form="seed"), 40),
    ("edac-tv-walls", "couette", dict(nx=10, layers=3), "edac-tv", dict(ctvf=False), 40),
    ("edac-tv-ctvf", "taylor_green", dict(nx=20, perturb=0.1), "edac-tv", dict(ctvf=True), 40),
    ("edac-tv-ctvf-walls", "cavity", dict(nx=12, layers=3), "edac-tv", dict(ctvf=True), 40),
    ("tvf-walls", "cavity", dict(nx=12, layers=3), "tvf", {}, 40),
    ("edac-c", "taylor_green", dict(nx=20, perturb=0.1), "edac-c", {}, 40),
    ("edac-c-walls", "cavity", dict(nx=12, layers=4), "edac-c", {}, 40),
    ("edac-c-adami", "cavity", dict(nx=12, layers=4), "edac-c", dict(ghost_velocity="adami"), 40),
    (
        "edac-tv-linear-walls",
        "couette",
        dict(nx=10, layers=3),
        "edac-tv",
        dict(ctvf=False, ghost_velocity="linear"),
        40,
    ),
    (
        "edac-av-dam",
        "dam_break",
        dict(nx=8),
        "edac",
        dict(hdx=1.3, clamp_wall_pressure=True, av_alpha=0.1, wall_pushes_only=True),
        40,
    ),
    (
        "edac-impact-dam",
        "dam_break",
        dict(nx=8),
        "edac",
        dict(hdx=1.3, clamp_wall_pressure=True, av_alpha=0.1, wall_impedance=1.0, wall_mirror=1.0),
        40,
    ),
    (
        "edac-seed-av-dam",
        "dam_break",
        dict(nx=8),
        "edac",
        dict(form="seed", hdx=1.3, clamp_wall_pressure=True, av_alpha=0.1, wall_pushes_only=True),
        40,
    ),
    (
        "edac-seed-impact-dam",
        "dam_break",
        dict(nx=8),
        "edac",
        dict(form="seed", hdx=1.3, clamp_wall_pressure=True, wall_impedance=1.0, wall_mirror=1.0),
        40,
    ),
    (
        "edac-impact-noav-dam",
        "dam_break",
        dict(nx=8),
        "edac",
        dict(hdx=1.3, clamp_wall_pressure=True, wall_impedance=1.0, wall_mirror=1.0),
        40,
    ),
    (
        "edac-seed-impact-av-dam",
        "dam_break",
        dict(nx=8),
        "edac",
        dict(
            form="seed",
            hdx=1.3,
            clamp_wall_pressure=True,
            av_alpha=0.1,
            wall_impedance=1.0,
            wall_mirror=1.0,
        ),
        40,
    ),
    ("wcsph-dam", "dam_break", dict(nx=8), "wcsph", dict(hdx=1.3), 40),
    (
        "wcsph-all-options",
        "dam_break",
        dict(nx=8),
        "wcsph",
        dict(hdx=1.3, tensile_correction=True, delta=0.1, xsph=0.5, beta=0.1),
        40,
    ),
    ("wcsph-walls-visc", "poiseuille", dict(nx=10, layers=3), "wcsph", dict(alpha=0.05), 40),
    ("wcsph-dam-3d", "dam_break_3d", dict(nx=6), "wcsph", dict(kernel="wendland2", hdx=1.3), 20),
    (
        "edac-dam-3d",
        "dam_break_3d",
        dict(nx=6),
        "edac",
        dict(kernel="wendland2", hdx=1.3, clamp_wall_pressure=True, av_alpha=0.1),
        20,
    ),
]


def state_hash(scene: Any) -> str:
    h = hashlib.sha256()
    for name, pa in sorted(scene.arrays().items()):
        for prop in sorted(pa.properties):
            a = np.ascontiguousarray(pa[prop])
            h.update(f"{name}.{prop}:{a.dtype.str}:".encode())
            h.update(a.tobytes())
    return h.hexdigest()[:16]


def one(
    case: str,
    make: dict,
    scheme: str,
    opts: dict,
    steps: int,
    threads: int,
    skin: float | None = None,
) -> str:
    edacsph.set_threads(threads)
    scene = cases.get(case).make(**make)
    kw = {} if skin is None else dict(skin=skin)
    sim = edacsph.Simulation(
        scene, scheme, tf=1e3, max_steps=steps, single_precision_rates=False, **kw, **opts
    )
    sim.run()
    return state_hash(scene)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("-o", "--output", help="write the hashes as JSON here")
    ap.add_argument("--compare", help="a JSON file of this script to compare against")
    ap.add_argument("-k", dest="only", help="run only the ids containing this text")
    ap.add_argument("--skin", type=float, help="the runs' neighbour-list skin (a fraction of h)")
    args = ap.parse_args(argv)
    out: dict[str, str] = {}
    ok = True
    for rid, case, make, scheme, opts, steps in RUNS:
        if args.only and args.only not in rid:
            continue
        h1 = one(case, make, scheme, opts, steps, 1, args.skin)
        h2 = one(case, make, scheme, opts, steps, 2, args.skin)
        same = h1 == h2
        ok &= same
        out[rid] = h1 if same else f"{h1}|{h2}"
        print(f"{rid:22s} {h1} {'' if same else 'THREADS DIFFER ' + h2}", flush=True)
    if args.output:
        with open(args.output, "w") as fh:
            json.dump(out, fh, indent=1)
            fh.write("\n")
    if args.compare:
        with open(args.compare) as fh:
            ref = json.load(fh)
        for rid, h in out.items():
            if rid in ref and ref[rid] != h:
                ok = False
                print(f"{rid}: differs from {args.compare} ({ref[rid]} -> {h})")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
