"""Run one PySPH example as a peer for ``benchmarks/suite.py`` and time only its solver loop.

Runs under the interpreter that has PySPH (``/usr/bin/python3`` here), never imports edacsph.
It drives PySPH's own example applications (``pysph.examples.taylor_green``, ``cavity``,
``poiseuille``, ``couette``) with their command-line options, and changes only what the
comparison needs:

* the channel examples fix their spacing in module globals (dx = 1/60 and 1/20); ``--nx`` resets
  those globals (dx, h0, ghost layer extent) before the application is built, and ``--lx`` sets
  the periodic strip length (so that both codes hold the same particles);
* the channel examples offer TVF only; ``--scheme edac|wcsph`` swaps in PySPH's own
  ``EDACScheme``/``WCSPHScheme`` on the example's particles (walls named ``channel``) with the
  physical parameters given on this command line;
* post-processing (which needs matplotlib) is not run.

The solver loop (``Solver.solve``) is timed around the call, wall and CPU time, set-up and code
generation excluded. The result is printed as one line ``PYSPH_RUN_JSON {...}``; the snapshots
(the first and the last, unless --pfreq asks for more) are in the output directory.

    /usr/bin/python3 benchmarks/pysph_run.py --example taylor_green --scheme edac --nx 25 \
        --tf 0.5 --dt 9.0909e-4 -d /tmp/out [--threads 2] [--pb-factor 0]
"""

from __future__ import annotations

import argparse
import importlib
import inspect
import json
import os
import resource
import sys
import time

CHANNELS = ("poiseuille", "couette")
EXAMPLES = ("taylor_green", "cavity") + CHANNELS


def parse() -> tuple[argparse.Namespace, list[str]]:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--example", required=True, choices=EXAMPLES)
    ap.add_argument("--scheme", required=True, help="PySPH scheme name (edac, tvf, wcsph)")
    ap.add_argument("--nx", type=int, required=True, help="particles across the unit length")
    ap.add_argument("--tf", type=float, required=True)
    ap.add_argument("--dt", type=float, required=True)
    ap.add_argument("-d", "--directory", required=True)
    ap.add_argument("--threads", type=int, default=1, help="1: serial build; >1: --openmp")
    ap.add_argument("--pfreq", type=int, default=10**9)
    ap.add_argument("--max-steps", type=int, default=None)
    # physical parameters for the channel schemes that the examples do not provide
    ap.add_argument("--c0", type=float)
    ap.add_argument("--nu", type=float)
    ap.add_argument("--rho0", type=float, default=1.0)
    ap.add_argument("--gx", type=float, default=0.0)
    ap.add_argument("--pb", type=float, default=0.0, help="EDAC background pressure (channels)")
    ap.add_argument("--alpha", type=float, default=None, help="WCSPH artificial viscosity")
    ap.add_argument(
        "--lx", type=float, default=None, help="channel strip length (default: the example's 0.4)"
    )
    return ap.parse_known_args()


def app_class(mod):
    from pysph.solver.application import Application

    found = [
        c
        for _, c in inspect.getmembers(mod, inspect.isclass)
        if issubclass(c, Application) and c is not Application and c.__module__ == mod.__name__
    ]
    if len(found) != 1:
        raise SystemExit(f"pysph_run: cannot find the application class in {mod.__name__}")
    return found[0]


def channel_app(mod, base, args):
    """The channel example with its spacing set from --nx and, unless TVF, another scheme."""
    dx = 1.0 / args.nx  # both channel examples span Ly = 1
    mod.dx = dx
    mod.h0 = mod.hdx * dx
    mod.ghost_extent = 5 * dx
    if hasattr(mod, "dt"):  # couette computes dt at import; --timestep overrides it anyway
        mod.dt = args.dt
    if args.lx is not None:
        if hasattr(mod, "Lx"):  # couette: a module global; poiseuille: set in initialize()
            mod.Lx = args.lx

    class Strip(base):
        def initialize(self):
            super().initialize()
            if args.lx is not None and hasattr(self, "Lx"):
                self.Lx = args.lx

    if args.scheme == "tvf":
        return Strip
    if args.c0 is None or args.nu is None:
        raise SystemExit(
            f"pysph_run: --c0 and --nu are required for a channel with --scheme {args.scheme}"
        )

    class Channel(Strip):
        def create_scheme(self):
            h = mod.hdx * dx
            if args.scheme == "edac":
                from pysph.sph.wc.edac import EDACScheme

                s = EDACScheme(
                    ["fluid"],
                    ["channel"],
                    dim=2,
                    c0=args.c0,
                    nu=args.nu,
                    rho0=args.rho0,
                    pb=args.pb,
                    gx=args.gx,
                    h=h,
                )
            elif args.scheme == "wcsph":
                from pysph.sph.scheme import WCSPHScheme

                s = WCSPHScheme(
                    ["fluid"],
                    ["channel"],
                    dim=2,
                    rho0=args.rho0,
                    c0=args.c0,
                    h0=h,
                    hdx=mod.hdx,
                    nu=args.nu,
                    gx=args.gx,
                    alpha=0.1 if args.alpha is None else args.alpha,
                    beta=0.0,
                )
            else:
                raise SystemExit(f"pysph_run: no channel set-up for scheme {args.scheme!r}")
            setup = s.setup_properties

            def setup_properties(particles, clean=True):
                setup(particles, clean)
                for pa in particles:  # the example sets V (TVF's number density) on both arrays
                    if "V" not in pa.properties:
                        pa.add_property("V")

            s.setup_properties = setup_properties
            return s

        def configure_scheme(self):
            self.scheme.configure_solver(tf=args.tf, dt=args.dt, pfreq=args.pfreq)

    return Channel


def main() -> None:
    args, extra = parse()
    mod = importlib.import_module(f"pysph.examples.{args.example}")
    cls = app_class(mod)
    if args.example in CHANNELS:
        cls = channel_app(mod, cls, args)
    argv = [
        "--tf",
        repr(args.tf),
        "--timestep",
        repr(args.dt),
        "-d",
        args.directory,
        "--pfreq",
        str(args.pfreq),
        "-q",
    ]
    if args.example not in CHANNELS:
        argv += ["--scheme", args.scheme, "--nx", str(args.nx)]
    if args.threads > 1:
        argv.append("--openmp")
    if args.max_steps is not None:
        argv += ["--max-steps", str(args.max_steps)]
    argv += extra
    app = cls()
    t0 = time.perf_counter()
    app.setup(argv)
    setup_wall = time.perf_counter() - t0
    solver = app.solver
    rss_setup = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    w0, c0 = time.perf_counter(), time.process_time()
    solver.solve(False)
    run_wall, run_cpu = time.perf_counter() - w0, time.process_time() - c0
    fluid = [pa for pa in app.particles if pa.name == "fluid"][0]
    walls = [pa for pa in app.particles if pa.name != "fluid"]
    out = dict(
        run_wall=run_wall,
        run_cpu=run_cpu,
        setup_wall=setup_wall,
        steps=int(solver.count),
        t=float(solver.t),
        dt=float(args.dt),
        n_fluid=int(fluid.get_number_of_particles(real=True)),
        n_wall=sum(pa.get_number_of_particles(real=True) for pa in walls),
        rss_setup_kb=rss_setup,
        argv=argv,
        omp_threads=os.environ.get("OMP_NUM_THREADS"),
        example=args.example,
        scheme=args.scheme,
    )
    print("PYSPH_RUN_JSON " + json.dumps(out), flush=True)


if __name__ == "__main__":
    sys.exit(main())
