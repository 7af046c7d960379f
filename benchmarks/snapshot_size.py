"""Bytes per particle, per scheme and case: in memory (the particle columns a run allocates) and
on disk, mid-run: a checkpoint (the full float64 state a restart reads), the default output
snapshot (float32 fields, for viewing) and a compact view (u, v, p in float32).

    python benchmarks/snapshot_size.py                 # the default table (markdown on stdout)
    python benchmarks/snapshot_size.py --json out.json   # and a benchmark record (record.py)
    python benchmarks/snapshot_size.py --record          # the record into benchmarks/results/

A snapshot's size depends on how noisy the fields are, so each run goes well past its start
(lattice fields at t = 0 compress far better than any later snapshot).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import h5py
import record  # benchmarks/record.py, beside this script

import edacsph
from edacsph import cases
from edacsph.io.hdf5 import list_checkpoints, list_snapshots

# (case, nx, tf, schemes)
RUNS = [
    ("taylor_green", 100, 0.5, ["edac", "edac-tv", "tvf", "wcsph"]),
    ("cavity", 100, 0.5, ["edac-tv", "tvf"]),
    ("poiseuille", 40, 0.5, ["edac", "edac-tv", "tvf", "wcsph"]),
    ("dam_break", 40, 0.3, ["edac", "wcsph"]),
]


def measure(case: str, nx: int, tf: float, scheme: str) -> dict:
    c = cases.get(case)
    scene = c.make(nx=nx)
    opts = cases.scheme_options(case, scheme)
    out: dict = dict(case=case, nx=nx, t=tf, scheme=scheme)
    with tempfile.TemporaryDirectory() as d:
        full, view = Path(d, "full"), Path(d, "view")
        sim = edacsph.Simulation(scene, scheme, tf=tf, output_dir=full, pfreq=10**9, **opts)
        sim.run()
        n = sum(len(pa) for pa in scene.arrays().values())
        out["particles"] = n
        # memory: every float64 column of every array
        out["memory_B_per_particle"] = (
            sum(8 * len(pa.properties) * len(pa) for pa in scene.arrays().values()) / n
        )
        out["fluid_properties"] = len(scene.fluid.properties)
        if scene.wall is not None:
            out["wall_properties"] = len(scene.wall.properties)
        chk, last = list_checkpoints(full)[-1], list_snapshots(full)[-1]
        out["checkpoint_B_per_particle"] = chk.stat().st_size / n
        out["output_B_per_particle"] = last.stat().st_size / n
        for key, path in (("checkpoint_fields", chk), ("output_fields", last)):
            with h5py.File(path) as f:
                out[key] = {
                    f"{g}/{k}": round(ds.id.get_storage_size() / len(ds), 2) if len(ds) else 0.0
                    for g in f
                    for k, ds in f[g].items()
                }
        # the same state written as a compact view: u, v, p in float32
        sim.output_dir, sim.output_fields, sim.output_float32 = view, ["u", "v", "p"], True
        view.mkdir()
        sim.write()
        out["view_B_per_particle"] = list_snapshots(view)[-1].stat().st_size / n
    return out


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", type=Path, help="also write the results here, as a record")
    ap.add_argument(
        "--record", action="store_true", help="also file the record under benchmarks/results/"
    )
    args = ap.parse_args(argv)
    head = record.header("snapshot_size", __file__, argv)
    rows = [measure(*r[:3], s) for r in RUNS for s in r[3]]
    print(
        "| case | nx | scheme | particles | memory B/p | checkpoint B/p | output B/p "
        "| u,v,p float32 B/p |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {r['case']} | {r['nx']} | {r['scheme']} | {r['particles']} | "
            f"{r['memory_B_per_particle']:.0f} | {r['checkpoint_B_per_particle']:.1f} | "
            f"{r['output_B_per_particle']:.1f} | {r['view_B_per_particle']:.1f} |"
        )
    doc = dict(head, data=rows)
    for path in ([args.json] if args.json else []) + ([None] if args.record else []):
        print(f"wrote {record.write(doc, path)}")


if __name__ == "__main__":
    main()
