"""Speed-accuracy charts from a ``benchmarks/suite.py`` record.

Per case: error against run time on log-log axes, one panel per error measure, one line per
scheme through its resolutions (labelled with nx); edacsph solid, its PySPH peer dashed in the
same colour. Writes ``docs/figures/speed_accuracy_<case>.png``; without a file named, draws the
newest suite record in benchmarks/results/ that holds a sweep (its ``summary``).

    python benchmarks/chart.py [results.json] [--out-dir docs/figures] [--time wall|cpu]
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import record  # noqa: E402  (benchmarks/record.py, beside this script)
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
COLOURS = {"edac-tv": "tab:blue", "edac": "tab:orange", "wcsph": "tab:green", "tvf": "tab:red"}
TITLES = {
    "taylor_green": "Taylor-Green vortex, Re = 100",
    "poiseuille": "Poiseuille flow",
    "couette": "Couette flow",
    "cavity": "Lid-driven cavity, Re = 100",
}
LABELS = {
    "l1_speed": "L1 error of |u|",
    "decay": "decay error of max|u|",
    "p_l1": "L1 error of p",
    "linf": "max error of u",
    "l2": "RMS error of u",
    "rms": "RMS error vs Ghia",
    "max": "max error vs Ghia",
}
METRICS = {
    "taylor_green": ["l1_speed", "decay", "p_l1"],
    "poiseuille": ["linf"],
    "couette": ["linf"],
    "cavity": ["rms", "max"],
}


def _ok(v) -> bool:
    return v is not None and isinstance(v, (int, float)) and math.isfinite(v) and v > 0


def chart_case(case: str, rows: list[dict], meta: dict, out: Path, time_key: str) -> Path | None:
    metrics = [
        m
        for m in METRICS.get(case, [rows[0]["metric"]])
        if any(
            m in r.get(code, {}).get("errors", {}) for r in rows for code in ("edacsph", "pysph")
        )
    ]
    if not metrics:
        return None
    fig, axes = plt.subplots(1, len(metrics), figsize=(4.6 * len(metrics), 4.0), squeeze=False)
    schemes = list(dict.fromkeys(r["scheme"] for r in rows))
    for ax, m in zip(axes[0], metrics, strict=True):
        for s in schemes:
            colour = COLOURS.get(s, None)
            for code, style in (("edacsph", "-"), ("pysph", "--")):
                pts = sorted(
                    (
                        (r["nx"], r[code].get(time_key), r[code].get("errors", {}).get(m))
                        for r in rows
                        if r["scheme"] == s and r.get(code, {}).get("ok")
                    ),
                    key=lambda p: p[0],
                )
                pts = [p for p in pts if _ok(p[1]) and _ok(p[2])]
                if not pts:
                    continue
                if code == "edacsph":
                    label = f"edacsph {s}"
                else:
                    peer = next(
                        (
                            r["pysph"].get("peer")
                            for r in rows
                            if r["scheme"] == s and r.get("pysph")
                        ),
                        s,
                    )
                    label = f"PySPH {peer}"
                ax.plot(
                    [p[1] for p in pts],
                    [p[2] for p in pts],
                    style,
                    marker="o",
                    color=colour,
                    label=label,
                    ms=4,
                )
                for nx, t, e in pts:
                    ax.annotate(
                        str(nx),
                        (t, e),
                        textcoords="offset points",
                        xytext=(3, 3),
                        fontsize=7,
                        color=colour,
                    )
        ax.set_xscale("log")
        ax.set_yscale("log")
        for axis in (ax.xaxis, ax.yaxis):  # labels at 1, 2, 5 x 10^k: short ranges stay legible
            axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
            axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
            axis.set_minor_formatter(NullFormatter())
        ax.set_xlabel(("wall" if time_key == "run_wall" else "CPU") + " time of the run (s)")
        ax.set_ylabel(LABELS.get(m, m))
        ax.grid(True, which="both", alpha=0.3)
    axes[0][0].legend(fontsize=7)
    sub = (
        f"threads = {meta.get('threads')}, median of {meta.get('repeat')} runs; "
        f"{meta.get('date', '')}"
    )
    fig.suptitle(f"{TITLES.get(case, case)}: error vs run time (labels: nx)\n{sub}", fontsize=9)
    fig.tight_layout()
    path = out / f"speed_accuracy_{case}.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("json", nargs="?", help="the suite's record (default: the newest filed one)")
    ap.add_argument("--out-dir", default=str(ROOT / "docs" / "figures"))
    ap.add_argument(
        "--time",
        choices=["wall", "cpu"],
        default="wall",
        help="x axis: wall time (default) or CPU time of the run",
    )
    args = ap.parse_args(argv)
    if args.json:
        doc = json.loads(Path(args.json).read_text())
    else:
        sweeps = [r for r in record.load_all() if r["benchmark"] == "speed_accuracy"]
        sweeps = [r for r in sweeps if r.get("summary")]
        if not sweeps:
            ap.error(f"no suite record with a summary in {record.RESULTS}")
        doc = sweeps[-1]
        print(f"drawing {doc['_file']}")
    out = Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rows = doc.get("summary", [])
    # a run's median times live in the code's side of the row
    time_key = "run_wall" if args.time == "wall" else "run_cpu"
    for case in dict.fromkeys(r["case"] for r in rows):
        path = chart_case(
            case, [r for r in rows if r["case"] == case], doc.get("meta", {}), out, time_key
        )
        if path:
            print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
