"""Where a step's wall time goes between threads: each OpenMP region of the core, timed per thread.

Linux only, as root, with ``perf`` and tracefs: a uprobe is set on the entry and on the return of
every function the compiler outlined for a parallel region of the core (``*._omp_fn.*`` in
``_core*.so``), a Taylor-Green edac-tv run is recorded, and per step it reports the time inside
regions (fork to the last thread's return), how long the main thread waited for the other at a
region's end and the other way round, and the time between regions, when only the main thread
runs (Python, the bindings, serial C++), with the largest of those gaps. Each probe hit costs a
few microseconds, which fall mostly into the gaps: read them as upper bounds, and the spans of
small regions too (a region with a barrier inside, such as the PEC correction's, can read
several times what perf samples put it at). ``--threads 1`` gives the spans to set against the
two-thread ones.

    sudo python benchmarks/omp_timeline.py [--nx 100] [--steps 600] [--threads 2|1]
        [--symbols build/_core*.so]
"""

from __future__ import annotations

import argparse
import collections
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

import edacsph
from edacsph import _core

TRACEFS = Path("/sys/kernel/tracing")
GROUP = "edacsph_omp"


def outlined_functions(so: str) -> list[tuple[str, str]]:
    """(address, mangled name) of every outlined parallel-region body in the module, 2D only."""
    out = subprocess.run(["nm", so], capture_output=True, text=True, check=True).stdout
    rows = []
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3 and "._omp_fn." in parts[2] and "ILi3E" not in parts[2]:
            rows.append((parts[0], parts[2]))
    return rows


def short_name(mangled: str) -> str:
    """The demangled function without its return type and arguments, with the region's number."""
    dem = subprocess.run(["c++filt", mangled], capture_output=True, text=True).stdout.strip()
    dem = re.sub(r"edacsph::Kernel<edacsph::(\w+), \d> ?", r"\1", dem).replace("edacsph::", "")
    depth, cut, start = 0, len(dem), 0
    for k, ch in enumerate(dem):  # the name ends at the first '(' and starts after the last
        if ch == "<":  # space outside template brackets before it (after the return type)
            depth += 1
        elif ch == ">":
            depth -= 1
        elif depth == 0 and ch == " ":
            start = k + 1
        elif depth == 0 and ch == "(":
            cut = k
            break
    region = mangled.rsplit("._omp_fn.", 1)[-1]
    name = dem[start:cut]
    if name.startswith("bind::"):  # a lambda of the bindings (e.g. round_rates)
        lam = re.findall(r"\{lambda\(.*?\)#(\d+)\}", dem)
        name = f"a binding's lambda #{lam[-1]}" if lam else "a binding"
    return f"{name[:52]} [{region}]"


def _probe_lines(lines: list[str]) -> None:
    # tracefs takes one probe definition per write
    fd = os.open(TRACEFS / "uprobe_events", os.O_WRONLY | os.O_APPEND)
    try:
        for line in lines:
            os.write(fd, line.encode())
    finally:
        os.close(fd)


def set_probes(so: str, funcs: list[tuple[str, str]]) -> None:
    if not (TRACEFS / "uprobe_events").exists():
        subprocess.run(["mount", "-t", "tracefs", "nodev", str(TRACEFS)], check=False)
    lines = []
    for k, (addr, _) in enumerate(funcs):
        # the module's load segments start at offset 0, so a symbol's address is its file offset
        lines += [f"p:{GROUP}/f{k} {so}:0x{addr}", f"r:{GROUP}/r{k} {so}:0x{addr}"]
    _probe_lines(lines)


def clear_probes(nfuncs: int) -> None:
    _probe_lines([f"-:{GROUP}/{kind}{k}" for k in range(nfuncs) for kind in "fr"])


def record(nx: int, steps: int, threads: int, data: str) -> None:
    run = (
        "import edacsph; from edacsph import cases; "
        f"s = cases.get('taylor_green').make(nx={nx}); "
        f"edacsph.Simulation(s, 'edac-tv', tf=1e9, max_steps={steps}, threads={threads}, "
        "quiet=True).run()"
    )
    cmd = ["perf", "record", "-q", "-e", f"{GROUP}:*", "-o", data, sys.executable, "-c", run]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def events(data: str) -> dict[tuple[int, str, int], list[float]]:
    """(thread id, 'f' or 'r', function number) -> times in seconds."""
    out = subprocess.run(
        ["perf", "script", "--ns", "-i", data, "-F", "tid,time,event"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    ev: dict[tuple[int, str, int], list[float]] = collections.defaultdict(list)
    for line in out.splitlines():
        p = line.split()
        if len(p) < 3:
            continue
        name = p[2].rstrip(":").split(":")[1]
        ev[(int(p[0]), name[0], int(name[1:]))].append(float(p[1].rstrip(":")))
    return ev


def pair_instances(
    ev: dict, main: int, other: int, fn: int
) -> list[tuple[float, float, float, float]]:
    """(main entry, main return, other entry, other return) of each run of region ``fn``, the
    n-th run of each thread paired. A region that its ``if`` clause kept serial in every run
    (the other thread never entered it) counts as the other entering and returning with the
    main one. The outlined function returns before the region's closing barrier, so an entry
    or a return alone does not say which run a thread's event belongs to: a region serial in
    some runs and parallel in others is refused."""
    mf, mr = ev[(main, "f", fn)], ev[(main, "r", fn)]
    of, orr = ev.get((other, "f", fn), []), ev.get((other, "r", fn), [])  # main's if one thread
    if len(mf) != len(mr) or len(of) != len(orr):
        raise ValueError("unpaired entries and returns: lost samples? record fewer steps")
    if not of:
        of, orr = mf, mr
    if len(of) != len(mf):
        raise ValueError(
            f"run {len(mf)} times by the main thread and {len(of)} by the other: lost samples, "
            "or serial in some runs only (record fewer steps, or a size that keeps it one way)"
        )
    return list(zip(mf, mr, of, orr, strict=True))


def analyse(ev: dict, names: list[str]) -> None:
    tids = sorted({k[0] for k in ev})
    if len(tids) not in (1, 2):
        raise SystemExit(f"expected 1 or 2 threads in the trace, found {len(tids)}")
    main, other = tids[0], tids[-1]  # one thread: it is both, and nobody waits
    inst = []  # (main entry, main return, other entry, other return, function)
    for (tid, kind, fn), _ in list(ev.items()):
        if tid != main or kind != "f":
            continue
        try:
            inst += [(*t, fn) for t in pair_instances(ev, main, other, fn)]
        except ValueError as exc:
            raise SystemExit(f"{names[fn]}: {exc}") from None
    inst.sort()
    inst = inst[len(inst) // 3 :]  # steady state
    # a step runs each of the integrator's regions once: the most frequent of them counts steps
    counts = collections.Counter(x[4] for x in inst if names[x[4]].startswith("pec_"))
    nsteps = max(counts.values(), default=0)
    if nsteps == 0:
        raise SystemExit("no integrator (pec_*) region in the trace")
    per: dict[int, np.ndarray] = collections.defaultdict(lambda: np.zeros(4))
    gaps: dict[tuple[int, int], list[float]] = collections.defaultdict(list)
    total = dict(regions=0.0, main_waits=0.0, other_waits=0.0, between=0.0)
    for k, (mf, mr, _wf, wr, fn) in enumerate(inst):
        end = max(mr, wr)
        per[fn] += [1, end - mf, max(0.0, wr - mr), max(0.0, mr - wr)]
        total["regions"] += end - mf
        total["main_waits"] += max(0.0, wr - mr)
        total["other_waits"] += max(0.0, mr - wr)
        if k + 1 < len(inst):
            gap = inst[k + 1][0] - end
            total["between"] += gap
            gaps[(fn, inst[k + 1][4])].append(gap)
    us = 1e6 / nsteps
    span = inst[-1][1] - inst[0][0]
    print(f"{nsteps} steps, {span * us:.0f} us a step (with the probes' own cost)")
    print(f"  inside regions (fork to the last return)   {total['regions'] * us:8.1f} us")
    print(f"    main thread waiting for the other        {total['main_waits'] * us:8.1f} us")
    print(f"    other thread waiting for the main one    {total['other_waits'] * us:8.1f} us")
    print(f"  between regions (main thread alone)        {total['between'] * us:8.1f} us")
    print(f"\n{'region':60s} {'per step':>8} {'span us':>8} {'M waits':>8} {'O waits':>8}")
    for fn, a in sorted(per.items(), key=lambda kv: -kv[1][1]):
        print(f"{names[fn]:60s} {a[0] / nsteps:8.2f} " + " ".join(f"{x * us:8.1f}" for x in a[1:]))
    print("\nlargest gaps between regions (us a step; median and largest single gap):")
    for (a, b), v in sorted(gaps.items(), key=lambda kv: -sum(kv[1]))[:8]:
        g = np.array(v) * 1e6
        print(
            f"  {sum(v) * us:7.1f}  med {np.median(g):6.1f}  max {g.max():8.1f}  "
            f"{names[a][:34]} -> {names[b][:34]}"
        )


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--nx", type=int, default=100)
    ap.add_argument("--steps", type=int, default=600)
    ap.add_argument("--threads", type=int, default=2, choices=[1, 2])
    ap.add_argument(
        "--symbols",
        help="an unstripped copy of the installed core of the same build (e.g. in the build "
        "directory), to read the regions' addresses from; the probes go on the installed one",
    )
    args = ap.parse_args()
    if os.geteuid() != 0:
        raise SystemExit("omp_timeline.py sets uprobes: run it as root")
    so = _core.__file__
    symbols = args.symbols or so
    funcs = outlined_functions(symbols)
    if not funcs:
        raise SystemExit(
            f"{symbols}: no outlined OpenMP functions (stripped, or built without OpenMP): "
            "give the unstripped module of the same build with --symbols"
        )
    names = [short_name(m) for _, m in funcs]
    print(f"edacsph {edacsph.__version__}: {len(funcs)} parallel regions probed in {so}")
    set_probes(so, funcs)
    try:
        with tempfile.TemporaryDirectory() as d:
            data = os.path.join(d, "perf.data")
            record(args.nx, args.steps, args.threads, data)
            analyse(events(data), names)
    finally:
        clear_probes(len(funcs))


if __name__ == "__main__":
    main()
