"""Errors and centreline figures of lid-driven cavity runs against Ghia, Ghia & Shin (1982).

For each run directory (written by ``edacsph run cavity ...``): the centreline profiles averaged
over the last ``--last`` snapshots, their errors at Ghia's interior points (flagged entries left
out), the spread of u and v over those snapshots, and a PNG of the final snapshot's centrelines.
Prints one Markdown table row per run; ``--record`` also writes them as a benchmark record
(``benchmarks/record.py``, benchmark ``cavity_ghia``) into benchmarks/results/, for
``benchmarks/render.py``.

    python docs/make_cavity_figures.py RUN_DIR [RUN_DIR ...] [--last 5] [--figures docs/figures]
        [--record] [--command "the edacsph run command that made the runs"]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from edacsph import schemes
from edacsph.analysis.cavity import average_profiles, ghia_errors, plot_centrelines
from edacsph.io.hdf5 import list_snapshots, read_snapshot, snapshot_params


def non_default_options(snap: dict) -> str:
    """The run's scheme options that differ from the scheme's defaults, as k=v, ... ("" if none)."""
    defaults = schemes.get(snap["scheme"]).options()
    given = snap.get("scheme_options", {})
    return ", ".join(f"{k}={v}" for k, v in given.items() if k in defaults and defaults[k] != v)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", help="run directories")
    ap.add_argument("--last", type=int, default=5, help="snapshots averaged (default 5)")
    ap.add_argument("--figures", default=None, help="write cavity_re<Re>_nx<nx>_<scheme>.png here")
    ap.add_argument("--record", action="store_true", help="file the rows under benchmarks/results/")
    ap.add_argument("--command", default="", help="with --record: how the runs were made")
    args = ap.parse_args()
    rows = []
    if args.figures:
        Path(args.figures).mkdir(parents=True, exist_ok=True)
    print("| scheme | u max | u RMS | v max | v RMS | max | RMS | spread | t averaged |")
    print("|---|---|---|---|---|---|---|---|---|")
    for run in args.runs:
        files = list_snapshots(run)
        if not files:
            raise SystemExit(f"{run}: no snapshots")
        snap = read_snapshot(files[-1])
        params = snapshot_params(snap)
        re, nx = params["Re"], int(round(params["L"] / params["dx"]))
        prof = average_profiles(run, args.last)
        err = ghia_errors(prof, re)
        times = prof["t"]
        print(
            f"| {snap['scheme']} | {err['u_max']:.4f} | {err['u_rms']:.4f} | {err['v_max']:.4f} | "
            f"{err['v_rms']:.4f} | {err['max']:.4f} | {err['rms']:.4f} | {prof['spread']:.3f} | "
            f"{times[0]:.1f} ... {times[-1]:.1f} |"
        )
        rows.append(dict(re=re, nx=nx, tf=round(float(snap["t"]), 6), scheme=snap["scheme"]))
        if changed := non_default_options(snap):
            rows[-1]["options"] = changed
        rows[-1].update({k: round(err[k], 4) for k in ("u_max", "u_rms", "v_max", "v_rms")})
        rows[-1].update(max=round(err["max"], 4), rms=round(err["rms"], 4))
        rows[-1]["spread"] = round(prof["spread"], 3)
        if args.figures:
            final = average_profiles(run, 1)
            name = f"cavity_re{re:g}_nx{nx}_{snap['scheme']}.png"
            title = f"cavity Re = {re:g}, nx = {nx}, {snap['scheme']}, t = {float(snap['t']):.3g}"
            plot_centrelines(final, Path(args.figures) / name, re, title=title)
    if args.record:
        sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
        import record

        head = record.header("cavity_ghia", "make_cavity_figures.py")
        head["command"] = " && ".join(
            c for c in (args.command, "python docs/" + head["command"].split("/", 1)[1]) if c
        )
        print(f"wrote {record.write(dict(head, table=rows))}")


if __name__ == "__main__":
    main()
