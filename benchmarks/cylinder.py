"""Flow past a cylinder (the ``cylinder`` case): recirculation length against time, and at the end.

    python benchmarks/cylinder.py --re 20 --nx 10 --tf 40 [--blockage 0.05] [--upstream 20] [--record]

Samples ``Cylinder.errors`` every ``--every`` steps (the wake's length in D), prints the series
and the mass balance at the end; with ``--record`` files them under benchmarks/results
(table ``cylinder``).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np  # noqa: E402
import record as rec  # noqa: E402

import edacsph  # noqa: E402
from edacsph import Forces, Interrupted, Simulation, cases  # noqa: E402

#: unconfined references: Re 20 (Dennis & Chang 1970), Re 100 (Williamson 1996 and others)
CD_REF = {20.0: 2.05, 100.0: 1.33}
CL_AMP_REF = {100.0: 0.33}
ST_REF = {100.0: 0.165}


#: vortex shedding sets in near Re = 47 (Williamson 1996): below it the wake is steady and the
#: lift's zero crossings are noise, so no Strouhal number is reported
RE_SHEDDING = 47.0


def second_half(t: np.ndarray) -> np.ndarray:
    """The samples of the run's second half (the flow settled), as a mask."""
    return t >= t[0] + 0.5 * (t[-1] - t[0])


def force_summary(
    t: np.ndarray, cd: np.ndarray, cl: np.ndarray, D: float, U: float, re: float
) -> dict:
    """Over the last half of the series (the flow settled): mean drag; the lift's amplitude as
    half its range and as sqrt(2) times its RMS about the mean (a sinusoid's amplitude, which
    single spikes of particle noise do not move); above the shedding onset, the Strouhal number
    f D / U from the peak of the lift's spectrum (Hann window; zero crossings count the noise's
    too) and the amplitude of the sinusoid at that frequency fitted to the lift (least squares:
    the noise's share of the RMS left out)."""
    keep = second_half(t)
    t, cd, cl = t[keep], cd[keep], cl[keep]
    st = amp_fit = None
    dev = cl - cl.mean()
    if re > RE_SHEDDING and len(t) >= 16:
        spec = np.abs(np.fft.rfft(dev * np.hanning(len(dev))))
        freq = np.fft.rfftfreq(len(dev), float(np.mean(np.diff(t))))
        k = 1 + int(np.argmax(spec[1:]))  # not the mean
        # the peak's frequency refined by a parabola through its neighbours (bins are 1/T wide)
        if 1 <= k < len(spec) - 1:
            a, b, c = np.log(spec[k - 1 : k + 2] + 1e-300)
            k_f = k + 0.5 * (a - c) / (a - 2 * b + c) if a - 2 * b + c != 0 else k
        else:
            k_f = k
        f_peak = k_f * (freq[1] - freq[0])
        st = float(f_peak * D / U)
        # the shedding's own amplitude: a least-squares sinusoid at the peak frequency (the
        # broadband particle noise, which inflates the RMS, is nearly orthogonal to it)
        w = 2.0 * np.pi * f_peak * (t - t[0])
        basis = np.column_stack([np.cos(w), np.sin(w)])
        coef = np.linalg.lstsq(basis, dev, rcond=None)[0]
        amp_fit = float(np.hypot(*coef))
    return dict(
        cd_mean=float(cd.mean()),
        cl_amp=float(0.5 * (cl.max() - cl.min())),
        cl_amp_rms=float(np.sqrt(2.0) * dev.std()),
        cl_amp_fit=amp_fit,
        strouhal=st,
    )


class _Wake:
    """A writer: the case's errors every ``every`` steps."""

    def __init__(self, every: int) -> None:
        self.every = every
        self.rows: list[dict] = []

    def attach(self, sim: Simulation) -> None:
        pass

    def sample(self, sim: Simulation) -> None:
        e = cases.get("cylinder").errors(sim.scene, sim.t)
        self.rows.append(dict(t=sim.t, **e, n=len(sim.scene.fluid)))
        print(f"t = {sim.t:8.3f}  L_r/D = {e['recirculation']:.4f}  N = {len(sim.scene.fluid)}")

    def flush(self, sim: Simulation) -> None:
        pass


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--re", type=float, default=20.0)
    ap.add_argument("--nx", type=int, default=10)
    ap.add_argument("--tf", type=float, default=40.0)
    ap.add_argument("--blockage", type=float, default=0.05)
    ap.add_argument("--upstream", type=float, default=20.0)
    ap.add_argument("--downstream", type=float, default=10.0)
    ap.add_argument("--scheme", default="edac-tv")
    ap.add_argument("--kick", type=float, default=0.0, help="start-up rotation, in D/U")
    ap.add_argument("--every", type=int, default=500)
    ap.add_argument("--threads", type=int, default=0, help="OpenMP threads (0: every core)")
    ap.add_argument("--record", action="store_true")
    a = ap.parse_args(argv)
    if a.threads:
        edacsph.set_threads(a.threads)
    case = cases.get("cylinder")
    scene = case.make(
        scheme=a.scheme,
        nx=a.nx,
        re=a.re,
        blockage=a.blockage,
        upstream=a.upstream,
        downstream=a.downstream,
        kick=a.kick,
    )
    wake = _Wake(a.every)
    forces = Forces(every=max(1, a.every // 10), bodies="cylinder")
    sim = Simulation(
        scene, a.scheme, tf=a.tf, writers=[wake, forces], **case.scheme_options(a.scheme)
    )
    # the header names the commit and machine the run started on
    r = rec.header("cylinder", "benchmarks/cylinder.py", argv) if a.record else None
    t0 = time.perf_counter()
    stopped = None
    try:
        sim.run()
    except Interrupted as exc:  # SIGTERM / SIGINT: record what was reached, saying so
        stopped = str(exc)
    wall = time.perf_counter() - t0
    e = case.errors(scene, sim.t)
    mb = sim.mass_balance()
    tab = forces.table()
    P = scene.params
    fs = force_summary(
        np.asarray(tab["t"]), np.asarray(tab["cylinder_cd"]), np.asarray(tab["cylinder_cl"]),
        P["D"], P["U"], a.re,
    )  # fmt: skip
    # the drag's pressure and viscous parts, over the same second half as the mean drag
    half = second_half(np.asarray(tab["t"]))
    q = 0.5 * P["rho0"] * P["U"] ** 2 * P["D"]
    fs["cd_p"] = float(np.mean(np.asarray(tab["cylinder_fpx"])[half]) / q)
    fs["cd_v"] = float(np.mean(np.asarray(tab["cylinder_fvx"])[half]) / q)
    print(f"end t = {sim.t:.3f}: {e}; {fs}; mass balance {mb}; {wall:.0f} s")
    if r is not None:
        r["conditions"] = (
            f"{sim.info.threads} thread(s), nice {os.nice(0)}, waiters: {edacsph.wait_policy()}"
            + (f"; {stopped}" if stopped else "")
        )
        last = wake.rows[-5:]
        r["table"] = [
            dict(
                scheme=a.scheme,
                re=a.re,
                nx=a.nx,
                blockage=scene.params["blockage"],
                upstream=a.upstream,
                downstream=a.downstream,
                kick=a.kick,
                t=sim.t,
                recirculation=e["recirculation"],
                recirculation_err=e.get("recirculation_err"),
                recirculation_spread=max(x["recirculation"] for x in last)
                - min(x["recirculation"] for x in last),
                # the wake's length from one snapshot is noisy (about two particles per bin of
                # the axis): the mean of the last five samples
                recirculation_mean=sum(x["recirculation"] for x in last) / len(last),
                reference=0.93 if a.re == 20 else None,
                **fs,
                cd_ref=CD_REF.get(a.re),
                cl_amp_ref=CL_AMP_REF.get(a.re),
                strouhal_ref=ST_REF.get(a.re),
                imbalance=mb["imbalance"],
                n_in=mb["n_in"],
                n_out=mb["n_out"],
                wall_s=wall,
            )
        ]
        r["series"] = wake.rows
        r["forces"] = {k: [float(v) for v in col] for k, col in tab.items()}
        print(rec.write(r))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
