"""Time steps of Taylor-Green with the edac-tv scheme: particle-steps per second against N and threads.

Each (nx, threads) point builds the case (quintic kernel, h = dx, about 28 neighbours each), takes
a few warm-up steps and then times ``--blocks`` blocks of steps; the median block gives the rate.
The fluid is re-sorted by cell every 25 steps, as the simulation loop does. With ``--stages`` the
stages of one step are also timed one by one (median over the timed steps).

    python benchmarks/bench_step.py [--nx 50 100 200] [--threads 1 2] [--stages] [--json out.json]
    python benchmarks/bench_step.py --scheme edac wcsph [--nx 100] [--threads 1]
    python benchmarks/bench_step.py --baseline OTHER/python [--scheme ...] [--rounds 5]
    python benchmarks/bench_step.py --overhead [--nx 100]
    python benchmarks/bench_step.py --scaling [--nx 100 316 1000] [--rounds 9] [--work 4e6] [--pysph /usr/bin/python3]
    python benchmarks/bench_step.py --versus --pysph /usr/bin/python3 [--nx 50 100 400] [--threads 2] [--rounds 3]

``--scheme`` picks the schemes timed (default edac-tv), each on its case: edac and wcsph on the
dam break (walls and a free surface; its nx scaled so that N is about that of Taylor-Green at
--nx), edac-tv and tvf on Taylor-Green. ``--baseline`` times two builds side by side: per round
and scheme, one process with the package at PYTHONPATH=OTHER and one with this one (order
alternated every round, so that a drift of the machine falls on both), each the median of its
timed blocks; reported per scheme, the median ratio of this build's seconds per step over the
other's and its range over the rounds. Each build must be importable by PYTHONPATH alone (``pip
install --target DIR``, run from a Python without edacsph installed: an editable install's
import hook wins over PYTHONPATH, and a comparison in which both processes import the same core
is refused).

``--scaling`` measures the 2-thread speed-up the way a user meets it, each thread count in a
process of its own (switching the count inside one process can leave the second thread badly
placed for a while): per round, a 1-thread run, a 2-thread run (order swapped every round, so a
drift of the machine falls on both) and two 1-thread runs at the same time. Reported per round:
the step's speed-up; that of ``tv_rates`` alone (a loop with no serial part, equal work per
particle and no shared writes: what the machine gives a perfectly parallel loop in one process);
and the throughput of the two concurrent processes over one (what the host gives two
independent jobs); with ``--pysph``, PySPH's own Taylor-Green EDAC on 1 and 2 threads (its OpenMP
build both times) in the same round. Quartiles over the rounds; then the median ratio of the
runs' CPU time (2 threads over 1, waits included) and, on Linux, the steal each code's 2-thread
runs saw (the hypervisor's share of the machine's CPU time, /proc/stat) with the speed-ups of the
rounds that saw almost none. ``--versus`` times edacsph's edac-tv and PySPH's Taylor-Green EDAC
(``--scheme edac --openmp``, with edacsph's stable step, at most 1e-4) on the same thread count,
alternately in fresh processes, per round: each code's seconds per step of its time loop
(start-up, set-up and code generation excluded),
the throughput of each and their ratio (median and range over the rounds). ``--overhead`` bounds Python's share of a step two ways: an 8 x 8
run over a full one, and run()'s wall time outside the core's calls.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import suite  # benchmarks/suite.py, beside this script: its PySPH helpers

import edacsph
from edacsph import cases

# scheme -> the case it is timed on
SCHEME_CASES = {
    "edac": "dam_break",
    "edac-tv": "taylor_green",
    "tvf": "taylor_green",
    "wcsph": "dam_break",
}


def make_sim(nx: int, scheme: str = "edac-tv") -> edacsph.Simulation:
    """``scheme`` on its case (SCHEME_CASES) with about nx^2 fluid particles (the dam break's
    water column is twice as high as wide)."""
    case = SCHEME_CASES[scheme]
    n = nx if case == "taylor_green" else max(4, round(nx / 2**0.5))
    scene = cases.get(case).make(nx=n)
    return edacsph.Simulation(scene, scheme, tf=1e9)


def steps_for(n: int, target: float) -> int:
    """Steps per block so that a block handles about ``target`` particle-steps."""
    return max(3, int(target / n))


def _particles(sim: edacsph.Simulation) -> int:
    wall = sim.scene.wall
    return len(sim.scene.fluid) + (len(wall) if wall is not None else 0)


def run_threads(sim: edacsph.Simulation) -> contextlib.AbstractContextManager:
    """The threads Simulation.run() would use for ``sim`` (one below ``edacsph.serial_below()``
    particles), as a context that yields the count; in builds without that switch, those set."""
    policy = getattr(getattr(edacsph, "_threads", None), "run_threads", None)
    if policy is None:
        return contextlib.nullcontext(edacsph._core.max_threads())
    return policy(_particles(sim))


def wait_policy() -> str:
    """How this process's waiting threads wait (``edacsph.wait_policy()``; a build from before
    that choice always made them sleep, unless the user chose)."""
    return getattr(edacsph, "wait_policy", lambda: "sleep")()


def threads_used(sim: edacsph.Simulation) -> int:
    """The count run_threads(sim) runs on."""
    policy = getattr(getattr(edacsph, "_threads", None), "threads_for", None)
    return edacsph._core.max_threads() if policy is None else policy(_particles(sim))


def time_steps(sim: edacsph.Simulation, nsteps: int, k0: int) -> float:
    """Seconds of ``nsteps`` steps on the threads Simulation.run() would use (run_threads)."""
    s, scheme, dt = sim.system, sim.scheme, sim.dt
    with run_threads(sim):
        t0 = time.perf_counter()
        for k in range(k0, k0 + nsteps):
            scheme.step(s, dt, k * dt, k % 25 == 0)
        return time.perf_counter() - t0


def tv_rates_call(sim: edacsph.Simulation) -> Callable[[], None]:
    """The edac-tv rates stage of ``sim``, as its scheme's evaluate() calls it."""
    s, params = sim.system, sim.scheme.rate_params()
    return lambda: s.tv_rates(params)


def time_stages(sim: edacsph.Simulation, nsteps: int) -> dict[str, float]:
    """Median seconds per stage of the edac-tv step."""
    s, p, dt = sim.system, sim.scheme.p, sim.dt
    sc = sim.scheme._SCALARS
    stages = {
        "predict": lambda: s.pec_tv_step(dt, sc, True),
        "neighbours+fluid density": lambda: s.update_neighbors(False, True),
        "number_density": lambda: s.number_density(True),
        "wall_bc": lambda: s.wall_bc(p["g"], False),
        "tv_rates": tv_rates_call(sim),
        "correct": lambda: s.pec_tv_step(dt, sc, False),
    }
    times: dict[str, list[float]] = {k: [] for k in stages}
    for _ in range(nsteps):
        for name, fn in stages.items():
            t0 = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - t0)
    return {k: float(np.median(v)) for k, v in times.items()}


def run_seconds_per_step(nx: int, steps: int, repeats: int = 5) -> float:
    """Median seconds per step of Simulation.run() (no output) over ``repeats`` runs."""
    out = []
    for _ in range(repeats):
        scene = cases.get("taylor_green").make(nx=nx)
        sim = edacsph.Simulation(scene, "edac-tv", tf=1e9, max_steps=steps)
        t0 = time.perf_counter()
        sim.run()
        out.append((time.perf_counter() - t0) / steps)
    return float(np.median(out))


class _TimedSystem:
    """The simulation's core system, with the wall time spent inside its calls added up (a
    forwarding proxy: attributes pass through, callables come back wrapped in a timer)."""

    def __init__(self, system: object) -> None:
        self._system = system
        self.inside = 0.0

    def __getattr__(self, name: str) -> object:
        attr = getattr(self._system, name)
        if not callable(attr):
            return attr

        def timed(*args: object, **kwargs: object) -> object:
            t0 = time.perf_counter()
            try:
                return attr(*args, **kwargs)
            finally:
                self.inside += time.perf_counter() - t0

        return timed


def outside_core_share(nx: int, steps: int, repeats: int = 5) -> float:
    """Median share of Simulation.run()'s wall time spent outside the core's calls: Python, the
    bindings' argument handling and the proxy's own timing (so an upper bound of Python's share)."""
    out = []
    for _ in range(repeats):
        scene = cases.get("taylor_green").make(nx=nx)
        sim = edacsph.Simulation(scene, "edac-tv", tf=1e9, max_steps=steps)
        proxy = _TimedSystem(sim.system)
        sim.system = proxy
        t0 = time.perf_counter()
        sim.run()
        total = time.perf_counter() - t0
        out.append(1.0 - proxy.inside / total)
    return float(np.median(out))


def overhead(nxs: list[int], threads: list[int]) -> list[dict]:
    """Python's share of a step at each nx and thread count, two ways (printed and returned)."""
    rows = []
    print(
        f"{'nx':>5} {'threads':>7} {'run ms/step':>11} {'8x8 ms/step':>11} {'Python share <=':>15}"
        f" {'outside core':>12}"
    )
    for t in threads:
        edacsph.set_threads(t)
        tiny = run_seconds_per_step(8, 2000)
        for nx in nxs:
            n = nx * nx
            full = run_seconds_per_step(nx, max(20, int(2e6 / n)))
            outside = outside_core_share(nx, max(20, int(2e6 / n)))
            print(
                f"{nx:>5} {t:>7} {1e3 * full:>11.3f} {1e3 * tiny:>11.4f} {tiny / full:>14.1%}"
                f" {outside:>12.1%}"
            )
            rows.append(
                dict(
                    nx=nx,
                    n=n,
                    threads=t,
                    wait_policy=wait_policy(),
                    seconds_per_step=full,
                    tiny_seconds_per_step=tiny,
                    outside_core=outside,
                    bound=tiny / full,
                )
            )
    return rows


def _tv_rates_seconds(sim: edacsph.Simulation, reps: int) -> float:
    call = tv_rates_call(sim)
    out = []
    for _ in range(reps):
        t0 = time.perf_counter()
        call()
        out.append(time.perf_counter() - t0)
    return float(np.median(out))


def _quartiles(v: list[float]) -> tuple[float, float, float]:
    q1, q2, q3 = np.percentile(v, [25, 50, 75])
    return float(q1), float(q2), float(q3)


def host_steal_seconds() -> float | None:
    """CPU time the hypervisor has taken from this machine's CPUs since boot (the steal column of
    /proc/stat, all CPUs), or None where there is no such count."""
    try:
        with open("/proc/stat") as fh:
            fields = fh.readline().split()
        return int(fields[8]) / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError, ValueError):
        return None


def steal_share(st0: float | None, st1: float | None, wall: float) -> float | None:
    """The share of the machine's CPU time stolen over ``wall`` seconds, from two readings of
    host_steal_seconds() (None if either is missing)."""
    if st0 is None or st1 is None:
        return None
    return (st1 - st0) / (wall * (os.cpu_count() or 1))


def _worker(nx: int, threads: int, work: float) -> dict[str, float | None]:
    """One process at a fixed thread count: median seconds per step and per tv_rates call; the
    process's CPU time per step (every thread, waits included) and the share of the machine's CPU
    time the hypervisor took (steal) while the steps were timed."""
    edacsph.set_threads(threads)
    sim = make_sim(nx)
    n = len(sim.scene.fluid)
    nsteps = steps_for(n, work)
    k = 1
    time_steps(sim, max(2, nsteps // 3), k)  # warm-up
    k += max(2, nsteps // 3)
    blocks = []
    st0, cpu0, wall0 = host_steal_seconds(), time.process_time(), time.perf_counter()
    for _ in range(3):
        blocks.append(time_steps(sim, nsteps, k) / nsteps)
        k += nsteps
    wall, cpu, st1 = time.perf_counter() - wall0, time.process_time() - cpu0, host_steal_seconds()
    return dict(
        step=float(np.median(blocks)),
        threads_used=threads_used(sim),
        wait_policy=wait_policy(),
        cpu_step=cpu / (3 * nsteps),
        steal=steal_share(st0, st1, wall),
        tv_rates=_tv_rates_seconds(sim, max(5, nsteps)),
    )


def _step_worker(scheme: str, nx: int, threads: int, work: float, blocks: int) -> dict[str, float]:
    """One process of --baseline: median seconds per step of ``scheme`` (warm-up first). Uses
    only what every build of the package has (Simulation, Scheme.step)."""
    edacsph.set_threads(threads)
    sim = make_sim(nx, scheme)
    n = len(sim.scene.fluid)
    nsteps = steps_for(n, work)
    time_steps(sim, max(2, nsteps // 3), 1)
    k = 1 + max(2, nsteps // 3)
    out = []
    for _ in range(blocks):
        out.append(time_steps(sim, nsteps, k) / nsteps)
        k += nsteps
    return dict(step=float(np.median(out)), n=n, core=str(Path(edacsph._core.__file__).resolve()))


def compare_builds(
    baseline: str, schemes: list[str], nx: int, threads: int, rounds: int, work: float, blocks: int
) -> list[dict]:
    """Seconds per step of this build over the build at PYTHONPATH=baseline, per scheme: one
    process each per round, in alternating order (A B, B A, ...)."""
    here = os.environ.get("PYTHONPATH", "")
    print(
        f"{'scheme':>8} {'N':>7} {'ratio (median)':>14} {'range':>15}   (this build / baseline, {rounds} rounds)"
    )
    rows = []
    for scheme in schemes:
        ratios, mine, base, n, cores = [], [], [], 0, {}
        for r in range(rounds):
            order = (here, baseline) if r % 2 == 0 else (baseline, here)
            t = {}
            for path in order:
                env = dict(os.environ, PYTHONPATH=path, OMP_NUM_THREADS=str(threads))
                cmd = [
                    sys.executable,
                    __file__,
                    "--step-worker",
                    scheme,
                    str(nx),
                    str(threads),
                    str(work),
                ]
                cmd += [str(blocks)]
                res = subprocess.run(cmd, capture_output=True, text=True, env=env)
                if res.returncode != 0:
                    raise RuntimeError(f"worker failed ({path}): {res.stderr.strip()[-300:]}")
                out = json.loads(res.stdout.strip().splitlines()[-1])
                t[path], n = out["step"], out["n"]
                cores[path] = out["core"]
            if cores[here] == cores[baseline]:
                # an editable install's import hook wins over PYTHONPATH: both would be this build
                raise SystemExit(
                    f"--baseline: both processes imported the same core ({cores[here]}); "
                    "compare two builds installed outside this environment (pip install "
                    "--target DIR), each given by PYTHONPATH, from a Python without edacsph"
                )
            mine.append(t[here])
            base.append(t[baseline])
            ratios.append(t[here] / t[baseline])
        med = float(np.median(ratios))
        print(f"{scheme:>8} {n:>7} {med:>14.3f} {min(ratios):>7.3f}-{max(ratios):.3f}")
        rows.append(
            dict(
                scheme=scheme,
                case=SCHEME_CASES[scheme],
                n=n,
                threads=threads,
                ratio_median=med,
                ratios=ratios,
                seconds_per_step=mine,
                baseline_seconds_per_step=base,
            )
        )
    return rows


def _spawn(nx: int, threads: int, work: float) -> subprocess.Popen:
    cmd = [sys.executable, __file__, "--worker", str(nx), str(threads), str(work)]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True)


def _collect(proc: subprocess.Popen) -> dict[str, float]:
    out, _ = proc.communicate()
    if proc.returncode != 0:
        raise RuntimeError(f"benchmark worker failed (exit {proc.returncode})")
    return json.loads(out.strip().splitlines()[-1])


def _pysph_seconds_per_step(
    python: str, nx: int, threads: int, work: float
) -> tuple[float, float | None]:
    """PySPH's Taylor-Green EDAC (its OpenMP build, OMP_NUM_THREADS=threads): seconds per step of
    its solver loop, set-up and code generation excluded (pysph_run.py times the loop), and the
    share of the machine's CPU time stolen during the whole run (set-up included)."""
    steps = max(50, int(work / (nx * nx)))
    peer = dict(example="taylor_green", scheme="edac")
    # edacsph's stable step at h = dx = 1/nx, c0 = 10 U, U = 1 (capped at 1e-4): a longer one
    # blows PySPH's run up from nx = 400 on, and the scattered particles change its search cost
    dt = min(1e-4, 0.25 / nx / 11.0)
    with tempfile.TemporaryDirectory(prefix="edacsph-pysph-") as d:
        # threads=2 in the command selects PySPH's --openmp build; OMP_NUM_THREADS sets the count
        cmd = suite.pysph_command(python, dict(nx=nx, dt=dt), peer, 1e9, 2, d, max_steps=steps)
        env = suite.peer_env(threads)
        st0, wall0 = host_steal_seconds(), time.perf_counter()
        r = subprocess.run(cmd, capture_output=True, text=True, env=env)
        wall, st1 = time.perf_counter() - wall0, host_steal_seconds()
    out = suite.json_line(r.stdout, "PYSPH_RUN_JSON ")
    if r.returncode != 0 or out is None:
        raise RuntimeError(f"PySPH run failed (exit {r.returncode}): {r.stderr.strip()[-300:]}")
    return out["run_wall"] / out["steps"], steal_share(st0, st1, wall)


def _pysph_python(python: str | None) -> str | None:
    """The interpreter to run PySPH with, or None (said why) when it cannot import PySPH."""
    if python is None:
        return None
    ok, why = suite.pysph_available(python)
    if not ok:
        print(f"{why}: the PySPH column is left out")
        return None
    return python


# A 2-thread run during which the hypervisor took less than this share of the machine's CPU time
# counts as quiet. With one thread busy, the other CPU idles and hides the host's contention (1-thread
# runs here show none); with both busy it shows as steal, and a thread whose CPU is taken for a
# while holds the other up at the next barrier: 2 % of steal was seen to cost a third of the speed-up.
STEAL_QUIET = 0.001


def _print_quiet(code: str, speedup: list[float], steal: list[float | None]) -> None:
    """The steal seen by a code's 2-thread runs, and its speed-up over the quiet rounds alone."""
    if not steal or any(v is None for v in steal):
        return
    quiet = [x for x, v in zip(speedup, steal, strict=True) if v < STEAL_QUIET]
    line = (
        f"{'':>14} {code}: steal during the 2-thread runs median {100 * np.median(steal):.2f} %,"
        f" largest {100 * max(steal):.2f} %; {len(quiet)} of {len(steal)} rounds under"
        f" {100 * STEAL_QUIET:.1f} %"
    )
    if quiet:
        line += f", step x2 over those {' '.join(f'{x:.2f}' for x in sorted(quiet))}"
    print(line)


def scaling(nxs: list[int], rounds: int, work: float, pysph: str | None = None) -> list[dict]:
    """Per round, in fresh processes: 1 thread alone, 2 threads, and two 1-thread runs at once;
    with ``pysph`` (an interpreter that has PySPH), also PySPH's step on 1 and on 2 threads."""
    pysph = _pysph_python(pysph)
    head = f"{'nx':>5} {'N':>8} {'step x2 (q1 med q3)':>21} {'tv_rates x2':>17} {'2 processes':>17}"
    print(head + (f" {'PySPH step x2':>17}" if pysph else ""))
    rows = []
    for nx in nxs:
        step, ctrl, host, peer = [], [], [], []
        cpu_ratio, steal2, peer_steal = [], [], []
        for r in range(rounds):
            # alternate which comes first, so that a drift of the machine falls on both
            if r % 2 == 0:
                one = _collect(_spawn(nx, 1, work))
                two = _collect(_spawn(nx, 2, work))
            else:
                two = _collect(_spawn(nx, 2, work))
                one = _collect(_spawn(nx, 1, work))
            pair = [_spawn(nx, 1, work), _spawn(nx, 1, work)]
            both = [_collect(p) for p in pair]
            step.append(one["step"] / two["step"])
            cpu_ratio.append(two["cpu_step"] / one["cpu_step"])
            steal2.append(two["steal"])
            ctrl.append(one["tv_rates"] / two["tv_rates"])
            host.append(2.0 * one["step"] / (0.5 * (both[0]["step"] + both[1]["step"])))
            if pysph:
                order = (1, 2) if r % 2 == 0 else (2, 1)
                t = {k: _pysph_seconds_per_step(pysph, nx, k, work) for k in order}
                peer.append(t[1][0] / t[2][0])
                peer_steal.append(t[2][1])
        n = nx * nx
        row = dict(
            nx=nx,
            n=n,
            rounds=rounds,
            step_speedup=step,
            tv_rates_speedup=ctrl,
            two_process_throughput=host,
            cpu_time_ratio=cpu_ratio,
            steal_two_threads=steal2,
        )
        series = [step, ctrl, host]
        if pysph:
            row["pysph_step_speedup"] = peer
            row["pysph_steal_two_threads"] = peer_steal
            series.append(peer)
        rows.append(row)
        cells = [_quartiles(v) for v in series]
        print(f"{nx:>5} {n:>8} " + " ".join(f"{a:>7.2f} {b:.2f} {c:.2f}" for a, b, c in cells))
        print(
            f"{'':>14} CPU time of the 2-thread run over the 1-thread one (waits included): "
            f"median {np.median(cpu_ratio):.3f}"
        )
        _print_quiet("edacsph", step, steal2)
        if pysph:
            _print_quiet("PySPH", peer, peer_steal)
    return rows


def versus(nxs: list[int], rounds: int, work: float, pysph: str, threads: int) -> list[dict]:
    """edacsph's edac-tv against PySPH's Taylor-Green EDAC, both on ``threads`` threads, in fresh
        processes alternately (the order swapped every round): million particle-steps per second of
        each and edacsph's over PySPH's, median and range over the rounds. edacsph's steps run on the
    threads Simulation.run() takes (one in a scene below ``edacsph.serial_below()`` particles)."""
    python = _pysph_python(pysph)
    if python is None:
        raise SystemExit("--versus needs --pysph PYTHON with PySPH importable")
    print(f"{'nx':>5} {'N':>8} {'edacsph M/s':>12} {'PySPH M/s':>10} {'ratio (min med max)':>22}")
    rows = []
    for nx in nxs:
        n = nx * nx
        ours, theirs, used, waits = [], [], threads, set()
        for r in range(rounds):
            for which in ("e", "p") if r % 2 == 0 else ("p", "e"):
                if which == "e":
                    res = _collect(_spawn(nx, threads, work))
                    ours.append(res["step"])
                    used = res.get("threads_used", threads)
                    waits.add(res.get("wait_policy", "?"))
                else:
                    theirs.append(_pysph_seconds_per_step(python, nx, threads, work)[0])
        ratio = [b / a for a, b in zip(ours, theirs, strict=True)]
        row = dict(
            nx=nx,
            n=n,
            threads=threads,
            edacsph_threads_used=used,
            edacsph_wait_policy="/".join(sorted(waits)),
            rounds=rounds,
            edacsph_mps=n / float(np.median(ours)) / 1e6,
            pysph_mps=n / float(np.median(theirs)) / 1e6,
            ratio=float(np.median(ratio)),
            ratio_min=min(ratio),
            ratio_max=max(ratio),
            edacsph_seconds_per_step=ours,
            pysph_seconds_per_step=theirs,
        )
        rows.append(row)
        print(
            f"{nx:>5} {n:>8} {row['edacsph_mps']:>12.3f} {row['pysph_mps']:>10.3f}"
            f" {min(ratio):>8.2f} {row['ratio']:.2f} {max(ratio):.2f}"
        )
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--nx", type=int, nargs="+", default=[50, 100, 200])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--blocks", type=int, default=7, help="timed blocks per point (median taken)")
    ap.add_argument("--work", type=float, default=4e5, help="particle-steps per block")
    ap.add_argument("--stages", action="store_true", help="also time each stage of a step")
    ap.add_argument("--json", help="write the results here")
    ap.add_argument("--overhead", action="store_true", help="bound the Python share of a step")
    ap.add_argument(
        "--scaling",
        action="store_true",
        help="2-thread speed-up, in fresh processes, against controls",
    )
    ap.add_argument(
        "--versus", action="store_true", help="throughput against PySPH (needs --pysph)"
    )
    ap.add_argument("--rounds", type=int, default=9, help="rounds of --scaling / --versus")
    ap.add_argument(
        "--pysph",
        metavar="PYTHON",
        help="with --scaling: also PySPH's 2-thread speed-up, run by this interpreter",
    )
    ap.add_argument(
        "--scheme",
        nargs="+",
        default=None,
        choices=sorted(SCHEME_CASES),
        help="schemes to time, each on its case (default: edac-tv; with --baseline: all)",
    )
    ap.add_argument(
        "--baseline",
        metavar="PYTHONPATH",
        help="time this build against the package found at PYTHONPATH, side by side",
    )
    ap.add_argument("--worker", nargs=3, help=argparse.SUPPRESS)  # one --scaling process
    ap.add_argument("--step-worker", nargs=5, help=argparse.SUPPRESS)  # one --baseline process
    args = ap.parse_args()
    if args.step_worker:
        scheme, nx, threads, work, blocks = args.step_worker
        print(json.dumps(_step_worker(scheme, int(nx), int(threads), float(work), int(blocks))))
        return
    if args.baseline:
        schemes = args.scheme or sorted(SCHEME_CASES)
        print(f"edacsph {edacsph.__version__} against {args.baseline}")
        rows = compare_builds(
            args.baseline, schemes, args.nx[0], args.threads[0], args.rounds, args.work, args.blocks
        )
        if args.json:
            with open(args.json, "w") as fh:
                json.dump(dict(baseline=args.baseline, comparison=rows), fh, indent=1)
        return
    if args.worker:
        nx, threads, work = args.worker
        print(json.dumps(_worker(int(nx), int(threads), float(work))))
        return
    if args.overhead:
        rows = overhead(args.nx, args.threads)
        if args.json:
            with open(args.json, "w") as fh:
                json.dump(dict(case="taylor_green", scheme="edac-tv", overhead=rows), fh, indent=1)
        return
    if args.versus:
        print(f"edacsph {edacsph.__version__}: Taylor-Green, edac-tv against PySPH's edac")
        rows = versus(args.nx, args.rounds, args.work, args.pysph, args.threads[0])
        if args.json:
            with open(args.json, "w") as fh:
                json.dump(dict(case="taylor_green", scheme="edac-tv", versus=rows), fh, indent=1)
        return
    if args.scaling:
        print(
            f"edacsph {edacsph.__version__}  openmp={edacsph.have_openmp()}  {platform.machine()}"
        )
        print("Taylor-Green, edac-tv: 2-thread speed-up, each thread count in a process of its own")
        rows = scaling(args.nx, args.rounds, args.work, args.pysph)
        if args.json:
            with open(args.json, "w") as fh:
                json.dump(dict(case="taylor_green", scheme="edac-tv", scaling=rows), fh, indent=1)
        return

    rows = []
    schemes = args.scheme or ["edac-tv"]
    print(f"edacsph {edacsph.__version__}  openmp={edacsph.have_openmp()}  {platform.machine()}")
    for scheme in schemes:
        print(f"{SCHEME_CASES[scheme]}, {scheme}, the case's defaults")
        rows += _table(args, scheme)
    if args.json:
        name = schemes[0] if len(schemes) == 1 else schemes
        with open(args.json, "w") as fh:
            json.dump(dict(case=SCHEME_CASES[schemes[0]], scheme=name, rows=rows), fh, indent=1)


def _table(args: argparse.Namespace, scheme: str) -> list[dict]:
    """The per-(nx, threads) table of one scheme, and its thread scaling."""
    rows = []
    head = f"{'nx':>5} {'N':>8} {'threads':>7} {'steps/blk':>9} {'ms/step':>9} {'ns/p-step':>10} {'Mp-steps/s':>10}"
    print(head)
    for nx in args.nx:
        sim = make_sim(nx, scheme)
        n = len(sim.scene.fluid)
        nsteps = steps_for(n, args.work)
        k = 1
        for threads in args.threads:
            edacsph.set_threads(threads)
            time_steps(sim, max(2, nsteps // 3), k)  # warm-up (threads, caches)
            k += max(2, nsteps // 3)
            blocks = []
            for _ in range(args.blocks):
                blocks.append(time_steps(sim, nsteps, k) / nsteps)
                k += nsteps
            t = float(np.median(blocks))
            row = dict(
                scheme=scheme,
                nx=nx,
                n=n,
                threads=threads,
                steps_per_block=nsteps,
                seconds_per_step=t,
                ns_per_particle_step=1e9 * t / n,
                mparticle_steps_per_s=n / t / 1e6,
                block_seconds_per_step=blocks,
            )
            if args.stages and scheme == "edac-tv":
                row["stages_seconds"] = time_stages(sim, max(5, nsteps))
            rows.append(row)
            print(
                f"{nx:>5} {n:>8} {threads:>7} {nsteps:>9} {1e3 * t:>9.3f} {row['ns_per_particle_step']:>10.1f} "
                f"{row['mparticle_steps_per_s']:>10.3f}"
            )
            if args.stages:
                st = row["stages_seconds"]
                print(
                    "        stages (ms): "
                    + "  ".join(f"{k2} {1e3 * v:.3f}" for k2, v in st.items())
                )
    # Thread scaling at each N.
    print(f"\n{'N':>8} " + " ".join(f"{'x' + str(t) + ' thr':>9}" for t in args.threads))
    for nx in args.nx:
        sel = {r["threads"]: r for r in rows if r["nx"] == nx}
        base = sel[args.threads[0]]["seconds_per_step"]
        print(
            f"{sel[args.threads[0]]['n']:>8} "
            + " ".join(f"{base / sel[t]['seconds_per_step']:>9.2f}" for t in args.threads)
        )
    return rows


if __name__ == "__main__":
    main()
