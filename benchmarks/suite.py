"""Speed and accuracy of edacsph against PySPH, side by side, on the validation cases.

For each case, resolution nx and scheme: wall and CPU time of the time loop, particle-steps per
second, peak memory (max RSS of the process that ran it, one subprocess per run) and the error
against the exact or reference solution (the case's own ``errors(scene, t)``). With PySPH
available, the matching PySPH scheme runs on the same case at the same settings (quintic kernel,
h = dx, c0 = 10 U, the same dt, tf and nx), alternating with edacsph run by run, and its final
snapshot is scored with the same ``errors()`` function. The cavity is scored on both codes'
centreline profiles averaged over their last five outputs, 0.5 apart (``CAVITY_AVERAGE``; the
same steps for both), since one snapshot of that still-moving flow scores the moment as much as
the scheme; the one-snapshot errors are kept as ``rms_last``/``max_last``.

    python benchmarks/suite.py                                  # quick default sweep
    python benchmarks/suite.py --cases taylor_green --schemes edac-tv wcsph --nx 25 50 \\
        --tf taylor_green=0.5 --repeat 3 --out results.json
    python benchmarks/suite.py --nx 25 50 100 200 --repeat 1    # the full sweep (hours)

--schemes, --nx and --tf take bare values (for every case) and CASE=V1,V2 tokens (for one case).
Cases or schemes missing from this edacsph (``cavity``, ``tvf`` on older versions) are skipped
with a note. The JSON written (``--out``) is a benchmark record (``record.py``: date, machine,
commit, command, software, then the runs); ``--record`` also files it under benchmarks/results/.
See benchmarks/README.md.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import glob
import json
import math
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import record  # benchmarks/record.py, beside this script

HERE = Path(__file__).resolve().parent
PYSPH_DRIVER = HERE / "pysph_run.py"

# -- what runs -----------------------------------------------------------------------------------
#: edacsph schemes that serve each case, in the order they are run
SERVES = {
    "taylor_green": ["edac-tv", "edac", "wcsph", "tvf", "edac-c"],
    "poiseuille": ["edac", "edac-tv", "tvf", "wcsph", "edac-c"],
    "couette": ["edac", "edac-tv", "tvf", "wcsph", "edac-c"],
    "cavity": ["edac-tv", "tvf", "edac", "wcsph", "edac-c"],
}
#: error measures reported per case (the first is the one the summary ratio and chart lead with)
METRICS = {
    "taylor_green": ["l1_speed", "decay", "ke", "p_l1"],
    "poiseuille": ["linf", "l2"],
    "couette": ["linf", "l2"],
    "cavity": ["rms", "max"],
}
#: default resolutions and final times when --nx / --tf do not name the case
DEFAULT_NX = {
    "taylor_green": [25, 50],
    "poiseuille": [10, 20],
    "couette": [10, 20],
    "cavity": [25, 50],
}
#: final time: Taylor-Green t = 2 (shorter with --tf), channels to steady state, cavity t = 10
DEFAULT_TF = {"taylor_green": 2.0, "poiseuille": 100.0, "couette": 100.0, "cavity": 10.0}
#: Reynolds numbers (the cases' defaults; Taylor-Green and cavity at Re = 100)
RE = {"taylor_green": 100.0, "cavity": 100.0}

#: the PySPH run that matches (case, edacsph scheme): example module, PySPH scheme, extra flags
#: (edac-tv is PySPH's EDAC with a background pressure p_b = rho0 c0^2, plain edac is p_b = 0)
PEERS: dict[tuple[str, str], dict[str, Any]] = {
    ("taylor_green", "edac-tv"): dict(
        example="taylor_green", scheme="edac", label="edac (p_b = p0)"
    ),
    ("taylor_green", "edac"): dict(
        example="taylor_green", scheme="edac", extra=["--pb-factor", "0"], label="edac (p_b = 0)"
    ),
    ("taylor_green", "wcsph"): dict(example="taylor_green", scheme="wcsph", label="wcsph"),
    ("taylor_green", "tvf"): dict(example="taylor_green", scheme="tvf", label="tvf"),
    # edac-c's peer: PySPH's EDAC with its Bonet-Lok gradient correction, at edac-c's h/dx
    ("taylor_green", "edac-c"): dict(
        example="taylor_green",
        scheme="edac",
        extra=["--kernel-correction", "gradient", "--hdx", "1.2"],
        label="edac, gradient-corrected (h = 1.2 dx)",
    ),
    ("cavity", "edac-tv"): dict(example="cavity", scheme="edac", label="edac (p_b = p0)"),
    ("cavity", "tvf"): dict(example="cavity", scheme="tvf", label="tvf"),
}
for _c in ("poiseuille", "couette"):
    PEERS[(_c, "tvf")] = dict(example=_c, scheme="tvf", label="tvf")
    PEERS[(_c, "edac")] = dict(example=_c, scheme="edac", pb="zero", label="edac (p_b = 0)")
    PEERS[(_c, "edac-tv")] = dict(example=_c, scheme="edac", pb="scheme", label="edac (p_b = p0)")
    PEERS[(_c, "wcsph")] = dict(example=_c, scheme="wcsph", alpha=0.1, label="wcsph")

#: edacsph options that make a scheme the same method as its PySPH peer (beyond the common
#: kernel = quintic, h = dx, c0 = 10 U): PySPH's WCSPH always moves particles with XSPH
#: (eps = 0.5), and its Taylor-Green example turns the artificial viscosity off.
MATCH: dict[tuple[str, str], dict[str, Any]] = {
    ("taylor_green", "wcsph"): dict(alpha=0.0, beta=0.0, xsph=0.5),
    ("poiseuille", "wcsph"): dict(alpha=0.1, beta=0.0, xsph=0.5),
    ("couette", "wcsph"): dict(alpha=0.1, beta=0.0, xsph=0.5),
    # edac-c runs at its own h/dx (its corrected operators need the larger support)
    ("taylor_green", "edac-c"): dict(hdx=1.2),
    ("cavity", "edac-c"): dict(hdx=1.2),
}
COMMON = dict(kernel="quintic", hdx=1.0, c0_factor=10.0)


# -- small helpers -------------------------------------------------------------------------------
#: The cavity is scored on its centreline profiles averaged over the last ``last`` outputs,
#: ``every`` apart in simulated time, for both codes: at t = 10 the Re = 100 flow still moves, and
#: one snapshot scores the moment as much as the scheme (a change as small as the number of wall
#: layers moves a one-snapshot error by a factor of two at nx = 25).
CAVITY_AVERAGE = dict(last=5, every=0.5)


def sample_steps(tf: float, dt: float, every: float, last: int) -> tuple[int, list[int]]:
    """Output frequency in steps for outputs ``every`` apart, and the step counts of the last
    ``last`` outputs a run to ``tf`` makes (multiples of it, and the final step), as PySPH's
    solver writes them and as edacsph's loop counts its steps."""
    pfreq = max(1, round(every / dt))
    t, n = 0.0, 0
    while t < tf * (1 - 1e-12):  # edacsph's loop: the last step lands on tf
        t += min(dt, tf - t)
        n += 1
    steps = [k for k in range(pfreq, n, pfreq)] + [n]
    return pfreq, steps[-last:]


#: the fields the cavity's centreline profiles read, per particle array
STATE_FIELDS = ("x", "y", "u", "v", "m", "rho")


def scene_state(scene: Any) -> dict[str, dict[str, Any]]:
    """A copy of an edacsph scene's ``STATE_FIELDS``, {array: {prop: values}}, for later scoring."""
    return {n: {k: pa[k].copy() for k in STATE_FIELDS} for n, pa in scene.arrays().items()}


def cavity_average_errors(states: list[dict[str, Any]], spec: dict[str, Any]) -> dict[str, float]:
    """Ghia errors of the mean centreline profiles over several states ({array: {prop: values}}),
    read with h = dx and the quintic kernel as the case's errors() does; ``spread`` is the largest
    change of u or v across them (relative to U), ``n_avg`` how many were averaged."""
    from edacsph import cases
    from edacsph.analysis.cavity import centreline_profiles, ghia_errors, mean_profiles

    ref = cases.get("cavity").make(**spec["make"])
    P = ref.params
    profs = [
        centreline_profiles(st, h=ref.dx, kernel="quintic", L=P["L"], U=P["U"]) for st in states
    ]
    mean = mean_profiles(profs)
    out = {k: float(val) for k, val in ghia_errors(mean, P["Re"]).items()}
    out["spread"] = mean["spread"]
    out["n_avg"] = float(len(states))
    last = ghia_errors(profs[-1], P["Re"])
    out["rms_last"], out["max_last"] = float(last["rms"]), float(last["max"])
    return out


def _per_case(
    tokens: list[str] | None, cast, defaults: dict[str, Any], cases: list[str], flag: str
) -> dict[str, list]:
    """Bare values apply to every case, CASE=V1,V2 to one; cases not named get ``defaults``."""
    out = {
        c: (list(defaults[c]) if isinstance(defaults[c], list) else [defaults[c]]) for c in cases
    }
    if not tokens:
        return out
    bare = [t for t in tokens if "=" not in t]
    if bare:
        vals = [cast(t) for t in bare]
        out = {c: list(vals) for c in cases}
    for t in tokens:
        if "=" in t:
            c, _, v = t.partition("=")
            c = c.strip().replace("-", "_")
            if c not in out:
                if c in SERVES:
                    continue  # a case not selected by --cases
                raise SystemExit(f"{flag}: unknown case {c!r}")
            out[c] = [cast(x) for x in v.split(",") if x]
    return out


def _median(xs: list[float]) -> float:
    xs = [x for x in xs if x is not None and math.isfinite(x)]
    return float(statistics.median(xs)) if xs else float("nan")


def _finite_or_none(v: Any) -> Any:
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def _jsonable(d: Any) -> Any:
    if isinstance(d, dict):
        return {str(k): _jsonable(v) for k, v in d.items()}
    if isinstance(d, (list, tuple)):
        return [_jsonable(v) for v in d]
    if hasattr(d, "item") and callable(d.item):  # numpy scalar
        d = d.item()
    if isinstance(d, float):
        return _finite_or_none(d)
    return d


def peer_env(threads: int) -> dict[str, str]:
    """The environment of a PySPH run on ``threads`` threads: without the wait policy edacsph set
    in this process at import (PySPH waits as its own default says)."""
    from edacsph._wait import without_choice

    return dict(without_choice(os.environ), OMP_NUM_THREADS=str(threads))


def run_child(cmd: list[str], env: dict[str, str] | None, timeout: float) -> dict[str, Any]:
    """Run ``cmd`` in its own process; returns rc, stdout, stderr, wall time and the child's own
    peak RSS (kB) and CPU times from wait4."""
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        t0 = time.perf_counter()
        p = subprocess.Popen(cmd, stdout=out, stderr=err, env=env)
        status, ru, timed_out = None, None, False
        while True:
            pid, status, ru = os.wait4(p.pid, os.WNOHANG)
            if pid == p.pid:
                break
            if time.perf_counter() - t0 > timeout:
                p.kill()
                _, status, ru = os.wait4(p.pid, 0)
                timed_out = True
                break
            time.sleep(0.02)
        p.returncode = os.waitstatus_to_exitcode(status)
        elapsed = time.perf_counter() - t0
        out.seek(0)
        err.seek(0)
        return dict(
            rc=p.returncode,
            stdout=out.read(),
            stderr=err.read(),
            elapsed=elapsed,
            maxrss_kb=int(ru.ru_maxrss),
            utime=ru.ru_utime,
            stime=ru.ru_stime,
            timed_out=timed_out,
        )


def json_line(text: str, prefix: str) -> dict[str, Any] | None:
    for line in reversed(text.splitlines()):
        if line.startswith(prefix):
            return json.loads(line[len(prefix) :])
    return None


# -- edacsph side --------------------------------------------------------------------------------
def edacsph_setup(case_name: str, scheme_name: str, nx: int, native: bool) -> dict[str, Any]:
    """Build the scene and scheme as the CLI does (in the parent, cheaply) to get dt and the
    parameters PySPH needs; returns the run spec for the worker."""
    from edacsph import cases, schemes

    case = cases.get(case_name)
    if hasattr(cases, "scheme_options"):
        options = cases.scheme_options(case, scheme_name)
    else:  # older edacsph: the case's table directly
        options = dict(getattr(case, "SCHEME_OPTIONS", {}).get(scheme_name, {}))
    if not native:
        import inspect

        cls = schemes.SCHEMES[scheme_name]
        accepted = set(inspect.signature(cls.__init__).parameters)
        if hasattr(cls, "option_table"):  # and the old spellings (alpha, beta) of its options
            accepted |= {a for o in cls.option_table().values() for a in o.aliases}
        for k, v in {**COMMON, **MATCH.get((case_name, scheme_name), {})}.items():
            if k in accepted:
                options.setdefault(k, v)
    scheme = schemes.get(scheme_name, **options)
    make_args = make_kwargs(case, nx, scheme)
    scene = case.make(**make_args)
    scheme.check_scene(scene)
    params = scheme.configure(scene)
    dt = float(scheme.stable_dt(scene))
    return dict(
        case=case_name,
        scheme=scheme_name,
        nx=nx,
        options=options,
        make=make_args,
        dt=dt,
        c0=float(params["c0"]),
        nu=float(params["nu"]),
        rho0=float(params["rho0"]),
        g=list(params["g"]),
        pb=float(params.get("pb", 0.0)),
        h=float(params["h"]),
        lx=float(scene.hi[0] - scene.lo[0]),
        n_fluid=len(scene.fluid),
        n_wall=0 if scene.wall is None else len(scene.wall),
        average=case_name == "cavity",
    )


def make_kwargs(case: Any, nx: int, scheme: Any) -> dict[str, Any]:
    kw: dict[str, Any] = {"nx": int(nx)}
    if hasattr(case, "parameters"):  # a declared case (edacsph.cases.base.Case)
        declared = case.parameters()
        if case.name in RE and "re" in declared:
            kw["re"] = RE[case.name]
        if "layers" in declared:
            kw["layers"] = case.wall_layers(scheme)
        return kw
    import inspect  # older edacsph: case modules with make() signatures

    accepted = inspect.signature(case.make).parameters
    if case.NAME in RE and "re" in accepted:
        kw["re"] = RE[case.NAME]
    if "layers" in accepted:
        kw["layers"] = scheme.wall_layers()
    return kw


def worker(spec: dict[str, Any]) -> None:
    """One edacsph run (in its own process): prints ``EDACSPH_RUN_JSON {...}``."""
    import resource

    from edacsph import Simulation, cases, schemes
    from edacsph.simulation import BlowUpError

    case = cases.get(spec["case"])
    scheme = schemes.get(spec["scheme"], **spec["options"])
    scene = case.make(**spec["make"])
    sim = Simulation(scene, scheme, tf=spec["tf"], dt=spec["dt"], threads=spec["threads"])
    core_nbytes = sum(pa[p].nbytes for pa in scene.arrays().values() for p in pa.properties)
    rss_setup = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    out: dict[str, Any] = dict(
        n_fluid=len(scene.fluid),
        n_wall=0 if scene.wall is None else len(scene.wall),
        dt=sim.dt,
        core_nbytes=int(core_nbytes),
        rss_setup_kb=rss_setup,
    )
    samples: list[int] = []
    states: list[dict[str, Any]] = []
    if spec.get("average"):
        _, samples = sample_steps(spec["tf"], sim.dt, **CAVITY_AVERAGE)
    c0 = time.process_time()
    try:
        # the cavity: stop at each averaged output and copy the fields (inside the timed span:
        # a few copies of the particle columns, far under 1 % of the run)
        for s in samples:
            sim.max_steps = s
            sim.run()
            states.append(scene_state(scene))
        sim.max_steps = None
        info = sim.run()
        out["status"] = "ok"
    except BlowUpError as exc:
        info = sim.info
        out.update(status="blowup", message=str(exc))
    out.update(
        run_cpu=time.process_time() - c0,
        run_wall=info.wall_time,
        steps=info.steps,
        t=sim.t,
        particle_steps=info.particle_steps,
    )
    if out["status"] == "ok":
        out["errors"] = {
            k: float(v)
            for k, v in case.errors(scene, sim.t).items()
            if isinstance(v, (int, float)) or hasattr(v, "item")
        }
        if states:
            out["errors"] = cavity_average_errors(states, spec)
            out["averaged_steps"] = samples
    print("EDACSPH_RUN_JSON " + json.dumps(_jsonable(out)), flush=True)


def run_edacsph(spec: dict[str, Any], tf: float, threads: int, timeout: float) -> dict[str, Any]:
    job = dict(spec, tf=tf, threads=threads)
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    res = run_child(
        [sys.executable, str(Path(__file__).resolve()), "--_worker", json.dumps(job)], env, timeout
    )
    rec: dict[str, Any] = dict(
        code="edacsph",
        case=spec["case"],
        scheme=spec["scheme"],
        nx=spec["nx"],
        tf=tf,
        threads=threads,
        peak_rss_kb=res["maxrss_kb"],
        process_wall=res["elapsed"],
    )
    data = json_line(res["stdout"], "EDACSPH_RUN_JSON ")
    if data is None:
        rec.update(status="failed", message=_tail(res["stderr"]) or f"exit {res['rc']}")
        if res["timed_out"]:
            rec["message"] = f"timed out after {timeout:g} s"
        return rec
    rec.update(data)
    rec["particle_steps_per_second"] = _rate(rec.get("particle_steps"), rec.get("run_wall"))
    rec["particle_steps_per_cpu_second"] = _rate(rec.get("particle_steps"), rec.get("run_cpu"))
    return rec


def _rate(n: Any, t: Any) -> float | None:
    if not n or not t or t <= 0:
        return None
    return float(n) / float(t)


def _tail(text: str, n: int = 3) -> str:
    lines = [ln for ln in text.strip().splitlines() if ln.strip()]
    return " | ".join(lines[-n:])


# -- PySPH side ----------------------------------------------------------------------------------
def pysph_available(python: str) -> tuple[bool, str]:
    try:
        r = subprocess.run(
            [
                python,
                "-c",
                "import pysph, pysph.examples.taylor_green, sys; print(pysph.__version__)",
            ],
            capture_output=True,
            text=True,
            timeout=120,
        )
    except (OSError, subprocess.TimeoutExpired) as exc:
        return False, f"cannot run {python}: {exc}"
    if r.returncode != 0:
        return False, f"PySPH is not importable by {python}: {_tail(r.stderr, 1)}"
    return True, r.stdout.strip()


def pysph_command(
    python: str,
    spec: dict[str, Any],
    peer: dict[str, Any],
    tf: float,
    threads: int,
    outdir: str,
    max_steps: int | None = None,
) -> list[str]:
    cmd = [
        python,
        str(PYSPH_DRIVER),
        "--example",
        peer["example"],
        "--scheme",
        peer["scheme"],
        "--nx",
        str(spec["nx"]),
        "--tf",
        repr(float(tf)),
        "--dt",
        repr(spec["dt"]),
        "-d",
        outdir,
        "--threads",
        str(threads),
    ]
    if peer["example"] in ("poiseuille", "couette"):
        cmd += [
            "--lx",
            repr(spec["lx"]),
            "--c0",
            repr(spec["c0"]),
            "--nu",
            repr(spec["nu"]),
            "--rho0",
            repr(spec["rho0"]),
            "--gx",
            repr(spec["g"][0]),
        ]
        if peer.get("pb") == "scheme":
            cmd += ["--pb", repr(spec["rho0"] * spec["c0"] ** 2)]
        if "alpha" in peer:
            cmd += ["--alpha", repr(peer["alpha"])]
    if max_steps is not None:
        cmd += ["--max-steps", str(max_steps)]
    if spec.get("average") and max_steps is None:
        pfreq, _ = sample_steps(tf, spec["dt"], **CAVITY_AVERAGE)
        cmd += ["--pfreq", str(pfreq)]
    return cmd + list(peer.get("extra", []))


def pysph_snapshots(outdir: str) -> list[str]:
    """PySPH's snapshot files in ``outdir``, in step order."""
    files = glob.glob(os.path.join(outdir, "*.hdf5"))
    if not files:
        raise FileNotFoundError(f"no PySPH snapshot in {outdir}")
    return sorted(files, key=lambda f: int(Path(f).stem.rsplit("_", 1)[-1]))


def read_pysph_snapshot(
    outdir: str, path: str | None = None
) -> tuple[dict[str, dict[str, Any]], dict[str, float]]:
    """Arrays and solver data of the last snapshot PySPH wrote in ``outdir`` (or of ``path``)."""
    import h5py
    import numpy as np

    last = path or pysph_snapshots(outdir)[-1]
    with h5py.File(last, "r") as f:
        arrays = {
            name: {k: np.array(v) for k, v in f["particles"][name]["arrays"].items()}
            for name in f["particles"]
        }
        solver = {k: float(v) for k, v in f["solver_data"].attrs.items()}
    return arrays, solver


def pysph_state(arrays: dict[str, Any]) -> dict[str, dict[str, Any]]:
    """PySPH's arrays as edacsph's {fluid, wall} fields (its wall arrays joined)."""
    import numpy as np

    out = {"fluid": {k: arrays["fluid"][k] for k in STATE_FIELDS}}
    solids = [n for n in arrays if n != "fluid"]
    if solids:
        out["wall"] = {k: np.concatenate([arrays[n][k] for n in solids]) for k in STATE_FIELDS}
    return out


def pysph_states_at(outdir: str, steps: list[int]) -> list[dict[str, dict[str, Any]]]:
    """PySPH's states (as pysph_state gives them) at the given steps of the run in ``outdir``."""
    by_step = {int(Path(f).stem.rsplit("_", 1)[-1]): f for f in pysph_snapshots(outdir)}
    missing = [k for k in steps if k not in by_step]
    if missing:
        raise FileNotFoundError(f"PySPH wrote no output at steps {missing}")
    return [pysph_state(read_pysph_snapshot(outdir, by_step[k])[0]) for k in steps]


def pysph_errors(spec: dict[str, Any], arrays: dict[str, Any], t: float) -> dict[str, float]:
    """The case's own errors() on a scene holding PySPH's final particles (params from edacsph's
    scene at the same nx, so that the reference solution is the same)."""
    import numpy as np

    from edacsph import cases
    from edacsph.particles import ParticleArray
    from edacsph.scene import Scene

    case = cases.get(spec["case"])
    ref = case.make(**spec["make"])

    def to_pa(name: str, data: dict[str, Any]) -> ParticleArray:
        keep = {k: data[k] for k in ("x", "y", "u", "v", "m", "rho") if k in data}
        pa = ParticleArray(name, dim=2, **keep)
        if "p" in data:
            pa.add_property("p", data["p"])
        return pa

    fluid = to_pa("fluid", arrays["fluid"])
    solids = [n for n in arrays if n != "fluid"]  # PySPH's wall arrays: "channel", "solid"
    wall = None
    if solids:
        props = [
            k for k in ("x", "y", "u", "v", "m", "rho", "p") if all(k in arrays[n] for n in solids)
        ]
        wall = to_pa("wall", {k: np.concatenate([arrays[n][k] for n in solids]) for k in props})
    scene = Scene(
        ref.case, ref.dim, ref.lo, ref.hi, ref.periodic, ref.dx, fluid, wall, dict(ref.params)
    )
    return {
        k: float(v)
        for k, v in case.errors(scene, t).items()
        if isinstance(v, (int, float)) or hasattr(v, "item")
    }


def run_pysph(
    python: str,
    spec: dict[str, Any],
    peer: dict[str, Any],
    tf: float,
    threads: int,
    timeout: float,
    keep: str | None,
) -> dict[str, Any]:
    outdir = tempfile.mkdtemp(prefix="pysph-bench-")
    rec: dict[str, Any] = dict(
        code="pysph",
        case=spec["case"],
        scheme=spec["scheme"],
        peer_scheme=peer["scheme"],
        peer_label=peer["label"],
        nx=spec["nx"],
        tf=tf,
        threads=threads,
    )
    try:
        cmd = pysph_command(python, spec, peer, tf, threads, outdir)
        rec["command"] = " ".join(cmd[1:])
        res = run_child(cmd, peer_env(threads), timeout)
        rec.update(peak_rss_kb=res["maxrss_kb"], process_wall=res["elapsed"])
        data = json_line(res["stdout"], "PYSPH_RUN_JSON ")
        if data is None:
            rec.update(
                status="failed",
                message=(
                    f"timed out after {timeout:g} s"
                    if res["timed_out"]
                    else _tail(res["stderr"]) or f"exit {res['rc']}"
                ),
            )
            return rec
        for k in (
            "run_wall",
            "run_cpu",
            "setup_wall",
            "steps",
            "t",
            "dt",
            "n_fluid",
            "rss_setup_kb",
            "n_wall",
        ):
            if k in data:
                rec[k] = data[k]
        rec["particle_steps"] = int(data["steps"]) * int(data["n_fluid"])
        rec["particle_steps_per_second"] = _rate(rec["particle_steps"], rec["run_wall"])
        rec["particle_steps_per_cpu_second"] = _rate(rec["particle_steps"], rec["run_cpu"])
        arrays, solver = read_pysph_snapshot(outdir)
        t = solver.get("t", data["t"])
        rec["t"] = t
        import numpy as np

        bad = [k for k in ("x", "y", "u", "v") if not np.isfinite(arrays["fluid"][k]).all()]
        if bad:
            rec.update(status="blowup", message=f"non-finite {bad[0]} in PySPH's final state")
            return rec
        rec["errors"] = pysph_errors(spec, arrays, t)
        if spec.get("average"):
            # exactly the steps edacsph averages (PySPH also wrote step 0 and earlier outputs)
            _, want = sample_steps(tf, spec["dt"], **CAVITY_AVERAGE)
            states = pysph_states_at(outdir, want)
            rec["errors"] = cavity_average_errors(states, spec)
            rec["averaged_steps"] = want
        rec["status"] = "ok"
        return rec
    except Exception as exc:  # a peer failure must not stop the suite
        rec.update(status="failed", message=f"{type(exc).__name__}: {exc}")
        return rec
    finally:
        if keep:
            stamp = int(time.time() * 1e3)
            dest = Path(keep) / f"{spec['case']}_{spec['scheme']}_nx{spec['nx']}_{stamp}"
            shutil.copytree(outdir, dest, dirs_exist_ok=True)
        shutil.rmtree(outdir, ignore_errors=True)


def warm_pysph(
    python: str, spec: dict[str, Any], peer: dict[str, Any], threads: int, timeout: float
) -> str:
    """One untimed short run so that PySPH generates and compiles its code before timing."""
    outdir = tempfile.mkdtemp(prefix="pysph-warm-")
    try:
        cmd = pysph_command(python, spec, peer, 10 * spec["dt"], threads, outdir, max_steps=2)
        res = run_child(cmd, peer_env(threads), timeout)
        if res["rc"] != 0:
            return f"warm-up failed: {_tail(res['stderr'])}"
        return f"warm-up {res['elapsed']:.1f} s"
    finally:
        shutil.rmtree(outdir, ignore_errors=True)


# -- summary -------------------------------------------------------------------------------------
def summarise(runs: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Medians per (case, scheme, nx, code) and the edacsph/PySPH ratios.

    Throughput ratios are medians of the ratios of runs made next to each other (repeat i of
    edacsph against repeat i of PySPH), which cancels most of the drift in the machine's load.
    """
    keys = []
    for r in runs:
        k = (r["case"], r["scheme"], r["nx"])
        if k not in keys:
            keys.append(k)
    rows = []
    for case, scheme, nx in keys:
        row: dict[str, Any] = dict(case=case, scheme=scheme, nx=nx, metric=METRICS[case][0])
        sides = {}
        for code in ("edacsph", "pysph"):
            rs = [
                r
                for r in runs
                if (r["case"], r["scheme"], r["nx"], r["code"]) == (case, scheme, nx, code)
            ]
            if not rs:
                continue
            ok = [r for r in rs if r.get("status") == "ok"]
            side: dict[str, Any] = dict(
                runs=len(rs),
                ok=len(ok),
                status="ok" if ok else rs[-1].get("status", "failed"),
                message=None if ok else rs[-1].get("message"),
                n_fluid=rs[-1].get("n_fluid"),
                steps=rs[-1].get("steps"),
                run_wall=_median([r.get("run_wall") for r in ok]),
                run_cpu=_median([r.get("run_cpu") for r in ok]),
                particle_steps_per_second=_median([r.get("particle_steps_per_second") for r in ok]),
                particle_steps_per_cpu_second=_median(
                    [r.get("particle_steps_per_cpu_second") for r in ok]
                ),
                peak_rss_mb=_median([r.get("peak_rss_kb", float("nan")) / 1024 for r in ok]),
                errors=ok[-1].get("errors", {}) if ok else {},
            )
            if code == "pysph":
                side["peer"] = rs[-1].get("peer_label")
            sides[code] = side
        row.update(sides)
        if (
            "edacsph" in sides
            and "pysph" in sides
            and sides["edacsph"]["ok"]
            and sides["pysph"]["ok"]
        ):
            e = [
                r
                for r in runs
                if (r["case"], r["scheme"], r["nx"], r["code"]) == (case, scheme, nx, "edacsph")
            ]
            p = [
                r
                for r in runs
                if (r["case"], r["scheme"], r["nx"], r["code"]) == (case, scheme, nx, "pysph")
            ]
            by_rep = {b.get("rep"): b for b in p}
            pairs = [
                (a, by_rep[a.get("rep")])
                for a in e
                if a.get("rep") in by_rep
                and a.get("status") == by_rep[a.get("rep")].get("status") == "ok"
            ]
            for what, key in (
                ("throughput_ratio", "particle_steps_per_second"),
                ("throughput_ratio_cpu", "particle_steps_per_cpu_second"),
            ):
                row[what] = _median(
                    [a[key] / b[key] for a, b in pairs if a.get(key) and b.get(key)]
                )
            row["error_ratio"] = {}
            ee, pe = sides["edacsph"]["errors"], sides["pysph"]["errors"]
            for m in METRICS[case]:
                if m in ee and m in pe and pe[m]:
                    row["error_ratio"][m] = ee[m] / pe[m]
        rows.append(row)
    return rows


def _fmt(v: Any, spec: str = ".3g") -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return format(v, spec)


def table(rows: list[dict[str, Any]]) -> str:
    head = (
        f"{'case':13s} {'scheme':8s} {'nx':>4s} {'N':>6s} {'edacsph Mps/s':>13s} "
        f"{'PySPH Mps/s':>11s} {'thr ratio':>9s} {'(cpu)':>6s} {'metric':8s} "
        f"{'edacsph err':>11s} {'PySPH err':>10s} {'err ratio':>9s}  PySPH scheme"
    )
    lines = [head, "-" * len(head)]
    for r in rows:
        e, p = r.get("edacsph", {}), r.get("pysph", {})
        m = r["metric"]
        ee = e.get("errors", {}).get(m) if e.get("ok") else None
        pe = p.get("errors", {}).get(m) if p.get("ok") else None
        ps = p.get("particle_steps_per_second") if p.get("ok") else None
        es = e.get("particle_steps_per_second") if e.get("ok") else None
        peer = p.get("peer") or "-"
        if p and not p.get("ok"):
            peer += f" [{p.get('status')}]"
        if e and not e.get("ok"):
            peer += f" [edacsph {e.get('status')}]"
        lines.append(
            f"{r['case']:13s} {r['scheme']:8s} {r['nx']:4d} {_fmt(e.get('n_fluid'), 'd'):>6s} "
            f"{_fmt(es and es / 1e6):>13s} {_fmt(ps and ps / 1e6):>11s} "
            f"{_fmt(r.get('throughput_ratio'), '.2f'):>9s} "
            f"{_fmt(r.get('throughput_ratio_cpu'), '.2f'):>6s} {m:8s} {_fmt(ee):>11s} "
            f"{_fmt(pe):>10s} {_fmt(r.get('error_ratio', {}).get(m), '.2f'):>9s}  {peer}"
        )
    return "\n".join(lines)


# -- main ----------------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--cases", nargs="+", default=list(SERVES), help="cases to run")
    ap.add_argument(
        "--schemes",
        nargs="+",
        default=None,
        metavar="S|CASE=S1,S2",
        help="edacsph schemes (default: every scheme that serves each case)",
    )
    ap.add_argument(
        "--nx",
        nargs="+",
        default=None,
        metavar="N|CASE=N1,N2",
        help="resolutions (default: TG and cavity 25 50, channels 10 20)",
    )
    ap.add_argument(
        "--tf",
        nargs="+",
        default=None,
        metavar="T|CASE=T",
        help="final times (default: TG 2, channels 100 (steady), cavity 10)",
    )
    ap.add_argument(
        "--threads",
        type=int,
        default=1,
        help="threads for both codes (1: PySPH's serial build; >1: its --openmp)",
    )
    ap.add_argument(
        "--repeat",
        type=int,
        default=3,
        help="runs per configuration and code (medians are reported)",
    )
    ap.add_argument(
        "--repeat-large", type=int, default=1, help="runs per configuration at or above --large-nx"
    )
    ap.add_argument("--large-nx", type=int, default=100)
    ap.add_argument(
        "--pysph",
        dest="pysph",
        action="store_true",
        default=True,
        help="run the PySPH peers too (default)",
    )
    ap.add_argument("--no-pysph", dest="pysph", action="store_false")
    ap.add_argument(
        "--pysph-python", default="/usr/bin/python3", help="interpreter with PySPH installed"
    )
    ap.add_argument(
        "--native",
        action="store_true",
        help="run edacsph schemes with their own defaults instead of the options "
        "matched to PySPH (the WCSPH artificial viscosity and XSPH)",
    )
    ap.add_argument("--timeout", type=float, default=1800.0, help="seconds per run")
    ap.add_argument("--keep-pysph-output", metavar="DIR", help="copy PySPH's snapshots here")
    ap.add_argument("--out", default="results.json", help="JSON file to write")
    ap.add_argument(
        "--record",
        action="store_true",
        help="also write the record into benchmarks/results/ (for render.py)",
    )
    ap.add_argument("--_worker", help=argparse.SUPPRESS)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args._worker:
        worker(json.loads(args._worker))
        return 0

    import edacsph
    from edacsph import cases as ecases
    from edacsph import schemes as eschemes

    notes: list[str] = []

    def note(msg: str) -> None:
        print(f"note: {msg}", flush=True)
        notes.append(msg)

    have_cases = set(ecases.names())
    have_schemes = set(eschemes.names())
    selected = []
    for c in args.cases:
        c = c.replace("-", "_")
        if c not in SERVES:
            raise SystemExit(f"--cases: {c!r} is not a benchmark case ({', '.join(SERVES)})")
        if c not in have_cases:
            note(f"case {c!r} is not in this edacsph ({edacsph.__file__}); skipped")
            continue
        selected.append(c)
    nxs = _per_case(args.nx, int, DEFAULT_NX, selected, "--nx")
    tfs = _per_case(args.tf, float, DEFAULT_TF, selected, "--tf")
    # --schemes: bare names for every case, CASE=s1,s2 for one (None: every serving scheme)
    wanted: dict[str, list[str] | None] = {c: None for c in selected}
    if args.schemes:
        bare = [t for t in args.schemes if "=" not in t]
        if bare:
            wanted = {c: list(bare) for c in selected}
        for t in args.schemes:
            if "=" in t:
                c, _, v = t.partition("=")
                c = c.strip().replace("-", "_")
                if c not in SERVES:
                    raise SystemExit(f"--schemes: unknown case {c!r}")
                if c in wanted:
                    wanted[c] = [x for x in v.split(",") if x]
        for s in sorted({x for v in wanted.values() if v for x in v}):
            if s not in have_schemes:
                note(f"scheme {s!r} is not in this edacsph; skipped")

    use_pysph, pysph_version = args.pysph, None
    if use_pysph:
        ok, msg = pysph_available(args.pysph_python)
        if ok:
            pysph_version = msg
            print(f"PySPH {msg} ({args.pysph_python})", flush=True)
        else:
            note(f"{msg}; running edacsph only")
            use_pysph = False

    plan = []
    for c in selected:
        for s in wanted[c] or []:
            if s not in SERVES[c]:
                note(f"scheme {s!r} does not serve the benchmark case {c!r}; skipped")
        for s in SERVES[c]:
            if wanted[c] is not None and s not in wanted[c]:
                continue
            if s not in have_schemes:
                if wanted[c] is None:
                    note(f"scheme {s!r} (for {c}) is not in this edacsph; skipped")
                continue
            for nx in nxs[c]:
                plan.append((c, s, nx, tfs[c][0]))

    head = record.header("speed_accuracy", __file__, argv, pysph=pysph_version)
    meta = dict(
        date=_dt.datetime.now().isoformat(timespec="seconds"),
        command=head["command"],
        host=platform.node(),
        machine=platform.machine(),
        cpu_count=os.cpu_count(),
        python=sys.version.split()[0],
        edacsph=getattr(edacsph, "__version__", "?"),
        edacsph_git=head["commit"],
        pysph=pysph_version,
        threads=args.threads,
        repeat=args.repeat,
        native=args.native,
        loadavg_start=list(os.getloadavg()),
        settings="quintic kernel, h = dx, c0 = 10 U, dt = edacsph's stable step for both codes",
    )
    runs: list[dict[str, Any]] = []
    warmed: set = set()
    t_start = time.perf_counter()
    for c, s, nx, tf in plan:
        try:
            spec = edacsph_setup(c, s, nx, args.native)
        except ValueError as exc:
            note(f"{c} with {s}: {exc}; skipped")
            continue
        peer = PEERS.get((c, s)) if use_pysph else None
        if use_pysph and peer is None:
            note(f"{c} with {s}: PySPH has no matching scheme; edacsph only")
        if peer is not None:
            wkey = (
                tuple(sorted((k, str(v)) for k, v in peer.items() if k != "label")),
                args.threads,
            )
            if wkey not in warmed:
                msg = warm_pysph(args.pysph_python, spec, peer, args.threads, args.timeout)
                print(f"[pysph] {c} {peer['label']}: {msg}", flush=True)
                warmed.add(wkey)
        reps = args.repeat_large if nx >= args.large_nx else args.repeat
        for rep in range(reps):
            load = os.getloadavg()[0]
            r = run_edacsph(spec, tf, args.threads, args.timeout)
            r.update(rep=rep, loadavg=load)
            runs.append(r)
            _progress(r)
            if peer is not None:
                load = os.getloadavg()[0]
                r = run_pysph(
                    args.pysph_python,
                    spec,
                    peer,
                    tf,
                    args.threads,
                    args.timeout,
                    args.keep_pysph_output,
                )
                r.update(rep=rep, loadavg=load)
                runs.append(r)
                _progress(r)
            _write(args.out, head, meta, runs, notes, partial=True)
    meta["loadavg_end"] = list(os.getloadavg())
    meta["suite_wall"] = time.perf_counter() - t_start
    head["conditions"] = (
        f"{args.threads} thread(s) each, load average {meta['loadavg_start'][0]:.1f} at the start, "
        f"{meta['loadavg_end'][0]:.1f} at the end"
    )
    rows = _write(args.out, head, meta, runs, notes, partial=False)
    if args.record:
        print(f"recorded {record.write(json.loads(Path(args.out).read_text()))}")
    print()
    print(table(rows))
    print(f"\nwrote {args.out} ({len(runs)} runs in {meta['suite_wall']:.0f} s)")
    return 0


def _write(path: str, head: dict, meta: dict, runs: list, notes: list, partial: bool) -> list:
    """The record so far (``partial``: the sweep is still running) written to ``path``."""
    rows = summarise(runs)
    doc = dict(head, meta=dict(meta, partial=partial), notes=notes, summary=rows, runs=runs)
    record.write(_jsonable(doc), path)
    return rows


def _progress(r: dict[str, Any]) -> None:
    err = r.get("errors", {}).get(METRICS[r["case"]][0])
    pss = r.get("particle_steps_per_second")
    print(
        f"[{r['code']:7s}] {r['case']} {r['scheme']}"
        f"{' (PySPH ' + r['peer_label'] + ')' if r['code'] == 'pysph' else ''} nx={r['nx']} "
        f"rep {r['rep']}: {r.get('status')}, {r.get('steps', '?')} steps, "
        f"run {_fmt(r.get('run_wall'))} s (cpu {_fmt(r.get('run_cpu'))} s), "
        f"{_fmt(pss and pss / 1e6)} M particle-steps/s, peak RSS "
        f"{_fmt(r.get('peak_rss_kb', float('nan')) / 1024, '.0f')} MB, "
        f"{METRICS[r['case']][0]} = {_fmt(err)}, load {r['loadavg']:.1f}"
        + (f"  [{r.get('message')}]" if r.get("status") != "ok" else ""),
        flush=True,
    )


def _git_rev() -> str | None:
    """The checkout's short commit, with -dirty when the tree has uncommitted changes."""
    return record.git_commit()


if __name__ == "__main__":
    sys.exit(main())
