"""The ``edacsph`` command line: ``edacsph run CASE ...``, ``edacsph cases``, ``edacsph demo``.

Flags follow PySPH's names where they exist (--nx, --re, --tf, -d, --pfreq, --max-steps, -q).
A failed run exits non-zero with a one-line message on stderr.
"""

from __future__ import annotations

import argparse
import sys
import time
from typing import Any

from ._scheme_flags import (
    add_scheme_flags,
    check_restart_flags,
    help_scheme,
    scheme_flag_options,
    with_case_options,
)

EXIT_BAD_INPUT = 2
EXIT_BLOWUP = 3
EXIT_OUTPUT = 4
EXIT_INTERRUPTED = 130


def _number(kind: type, ok: Any, bad_text: str, bad_value: str) -> Any:
    """An argparse type: parse with ``kind``, accept when ``ok(value)``, else a one-line error."""

    def parse(text: str) -> Any:
        try:
            v = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {bad_text}, got {text!r}") from None
        if not ok(v):
            raise argparse.ArgumentTypeError(f"expected {bad_value}, got {text!r}")
        return v

    return parse


_INF = float("inf")
_positive_int = _number(int, lambda v: v >= 1, "a positive integer", "a positive integer")
_nonneg_int = _number(int, lambda v: v >= 0, "a non-negative integer", "a non-negative integer")
_rate_bits = _number(int, lambda v: 2 <= v <= 24, "an integer", "an integer in [2, 24]")
_positive_float = _number(
    float, lambda v: 0 < v < _INF, "a positive number", "a positive finite number"
)
_nonneg_float = _number(float, lambda v: 0 <= v < _INF, "a number >= 0", "a finite number >= 0")


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line (no usage block), exit code 2."""

    def error(self, message: str):  # type: ignore[override]
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message} (see {self.prog} -h)\n")


def build_parser(help_scheme: str | None = None) -> argparse.ArgumentParser:
    """The parser; ``help_scheme``: list only this scheme's options in ``run --help``."""
    ap = _Parser(prog="edacsph", description="EDAC-SPH solver with a C++ core.")
    sub = ap.add_subparsers(dest="command", required=True, parser_class=_Parser)

    run = sub.add_parser(
        "run",
        help="run a built-in case",
        description="Run a built-in case. Each scheme option is a flag; "
        "'edacsph run CASE --scheme S --help' lists the options of scheme S alone. "
        "A case may set its own defaults for a scheme (see 'edacsph cases').",
    )
    run.add_argument("case", help="case name (see 'edacsph cases')")
    run.add_argument("--scheme", help="scheme name (default: the case's own)")
    run.add_argument("--tf", type=_nonneg_float, help="final time")
    run.add_argument("--dt", type=_positive_float, help="fixed time step (default: stable step)")
    run.add_argument(
        "--adaptive-dt",
        dest="adaptive_dt",
        action="store_true",
        help="shorten each step to follow the fluid's largest speed and acceleration (never "
        "longer than --dt or the stable step)",
    )
    run.add_argument(
        "--remove-escaped",
        dest="escaped",
        action="store_const",
        const="remove",
        help="remove fluid that leaves the box of a free-surface case (a splash out of the "
        "tank) instead of stopping, and count it in mass_balance.csv; may be given at a restart",
    )
    run.add_argument(
        "--skin",
        type=_nonneg_float,
        help="keep the neighbour lists over steps with this skin, a fraction of h (default 0: "
        "rebuilt every step; about 0.3 shortens a slow flow's step)",
    )
    run.add_argument(
        "-d", "--directory", dest="directory", help="output directory (default: CASE_output)"
    )
    run.add_argument("--pfreq", type=_positive_int, default=100, help="snapshot every N steps")
    run.add_argument("--max-steps", dest="max_steps", type=_nonneg_int, help="stop after N steps")
    run.add_argument(
        "--threads",
        type=_positive_int,
        help="OpenMP threads (a scene below serial_below() particles runs on one; see docs/cli.md)",
    )
    run.add_argument(
        "--fields",
        help="comma-separated properties the output snapshots hold (positions always)",
    )
    run.add_argument(
        "--float32",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="output snapshots in single precision (default; --no-float32: float64 fields)",
    )
    run.add_argument(
        "--checkpoint-every",
        dest="checkpoint_every",
        type=_nonneg_int,
        default=10,
        help="write a checkpoint (full state, restartable) every K output snapshots, and at the "
        "end or when stopped; 0: only then (default 10)",
    )
    run.add_argument(
        "--rate-bits",
        dest="rate_bits",
        type=_rate_bits,
        help="round the carried rates to float32 of N significant bits (2-24) every step: "
        "smaller checkpoints, another trajectory (default: float64, no rounding)",
    )
    run.add_argument(
        "--restart-file",
        dest="restart_file",
        help="continue from this checkpoint (same case; scheme and settings from it)",
    )
    run.add_argument(
        "--overwrite",
        action="store_true",
        help="replace another run's snapshots in the output directory (else it is refused)",
    )
    run.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    _probe_arguments(run)
    _force_arguments(run)
    _case_arguments(run)
    run.add_argument(
        "--allow-high-mach",
        dest="allow_high_mach",
        action="store_true",
        help="run (with a warning) although the Mach number U/c0 is above 0.3",
    )
    run.set_defaults(func=_run)

    run.add_argument(
        "--no-plots",
        dest="plots",
        action="store_false",
        help="do not write the figures at the end of the run",
    )
    add_scheme_flags(run, help_scheme)

    plot = sub.add_parser("plot", help="write the figures of a run directory")
    plot.add_argument("directory")
    plot.add_argument(
        "--quantity",
        action="append",
        dest="quantities",
        help="colour fields by p, speed, vorticity or a property (repeatable)",
    )
    plot.set_defaults(func=_plot)

    anim = sub.add_parser(
        "animate", help="write an animation of a run (mp4, or gif without ffmpeg)"
    )
    anim.add_argument("directory")
    anim.add_argument("--quantity", default="p")
    anim.add_argument("--fps", type=_positive_int, default=10)
    anim.add_argument("-o", "--output")
    anim.set_defaults(func=_animate)

    cases = sub.add_parser("cases", help="list the cases with their defaults")
    cases.set_defaults(func=_cases)

    demo = sub.add_parser("demo", help="time a neighbour search on random points")
    demo.add_argument("-n", type=_positive_int, default=100_000, help="number of points")
    demo.add_argument("--seed", type=int, default=0)
    demo.add_argument("--threads", type=_positive_int, default=2)
    demo.set_defaults(func=_demo)
    return ap


def _run(args: argparse.Namespace) -> int:
    from . import cases, schemes
    from ._memory import memory_budget
    from .simulation import Simulation

    case = cases.get(args.case)
    if args.restart_file:
        return _restart(args, case)
    scheme_name = args.scheme or case.DEFAULT_SCHEME
    if scheme_name not in schemes.SCHEMES:
        raise ValueError(
            f"unknown scheme {scheme_name!r}; choose one of {', '.join(schemes.SCHEMES)}"
        )
    cls = schemes.SCHEMES[scheme_name]
    flags = scheme_flag_options(args, cls)
    scheme = cls(**with_case_options(cases.scheme_options(case, scheme_name), flags, cls))
    with memory_budget(scheme):  # refuses a scene too large before its particles exist
        scene = case.make(scheme=scheme, **_case_values(args, case))
    tf = args.tf if args.tf is not None else case.tf
    outdir = args.directory or f"{case.name}_output"
    compare = _reference_available(case, scene, args.quiet)
    sim = Simulation(
        scene,
        scheme,
        tf=tf,
        dt=args.dt,
        adaptive_dt=args.adaptive_dt,
        escaped=args.escaped or "stop",
        skin=args.skin,
        output_dir=outdir,
        pfreq=args.pfreq,
        max_steps=args.max_steps,
        threads=args.threads,
        quiet=args.quiet,
        output_fields=args.fields,
        output_float32=args.float32,
        checkpoint_every=args.checkpoint_every,
        single_precision_rates=args.rate_bits is not None,
        rate_bits=16 if args.rate_bits is None else args.rate_bits,
        overwrite=args.overwrite,
        allow_high_mach=args.allow_high_mach,
        probes=_probes(args, case, scene.params),
        writers=_forces(args, bool(scene.bodies)),
    )
    if not args.quiet:
        le = "<" if sim.adaptive_dt else ""  # adaptive steps are at most the fixed one
        print(
            f"edacsph: {case.name} ({scene.dim}D) with {scheme.name}: {len(scene.fluid)} fluid particles, "
            f"{0 if scene.wall is None else len(scene.wall)} wall particles, dt {le}= {sim.dt:.4g}, "
            f"tf = {tf:g}, output in {outdir}/"
        )
    info = sim.run()
    if not args.quiet:
        print(
            f"edacsph: done: {info.steps} steps to t = {info.t:.6g} in {info.wall_time:.2f} s "
            f"({info.particle_steps_per_second / 1e6:.3g} M particle-steps/s), "
            f"{len(info.snapshots)} snapshots"
            + (f", least step {info.dt_min:.4g}" if sim.adaptive_dt and info.steps else "")
        )
        _say_mass_balance(info)
    return _finish(args, case, sim, outdir, compare)


def _finish(args: argparse.Namespace, case: Any, sim: Any, outdir: str, compare: bool) -> int:
    """What every finished run reports, started or restarted: the errors against the case's
    reference, the figures, a lost flow."""
    errs = case.errors(sim.scene, sim.t) if compare else {}
    if not args.quiet and errs:
        print(
            "edacsph: errors against the reference: "
            + ", ".join(f"{k} = {v:.4g}" for k, v in errs.items() if isinstance(v, (int, float)))
        )
    if args.plots:
        from .analysis.plots import plot_run

        paths = plot_run(outdir)
        if not args.quiet:
            print(f"edacsph: figures: {', '.join(str(p) for p in paths)}")
    lost = flow_lost(case, sim.scheme.name, errs)
    if lost:
        print(f"edacsph: {lost}", file=sys.stderr if args.quiet else sys.stdout)
    return 0


def _reference_available(case: Any, scene: Any, quiet: bool) -> bool:
    """Whether the case can compare this run with its reference, found before the run (a
    cavity at a Reynolds number Ghia et al. did not tabulate has none)."""
    has = getattr(case, "has_reference", None)
    re = scene.params.get("Re")
    if has is not None and re is not None and not has(re):
        if not quiet:
            print(
                f"edacsph: note: case {case.name!r} has no reference at Re = {re:g}: the run "
                "goes ahead without its errors against the reference"
            )
        return False
    return True


def flow_lost(case: Any, scheme: str, errs: dict[str, Any]) -> str | None:
    """A message when the case says the finished run lost its flow (``Case.flow_lost``: the
    error, the value above which the flow is lost, the scheme that serves the case), else None."""
    spec = case.flow_lost
    if not spec or spec[0] not in errs:
        return None
    key, limit, serves = spec
    value = errs[key]
    if not (isinstance(value, (int, float)) and value > limit):
        return None
    advice = (
        f"use --scheme {serves}, which serves this case"
        if scheme != serves
        else "refine --nx or shorten --dt"
    )
    return (
        f"warning: the run finished but lost its flow: {key} = {value:.3g} > {limit:g} with "
        f"{scheme}; {advice}"
    )


def _plot(args: argparse.Namespace) -> int:
    from .analysis.plots import plot_run

    qs = tuple(args.quantities) if args.quantities else None  # p and speed, where written
    for p in plot_run(args.directory, qs):
        print(p)
    return 0


def _animate(args: argparse.Namespace) -> int:
    from .analysis.plots import animate_run

    print(animate_run(args.directory, args.quantity, args.output, args.fps))
    return 0


def _restart(args: argparse.Namespace, case: Any) -> int:
    from .io.hdf5 import read_snapshot
    from .simulation import Simulation

    snap = read_snapshot(args.restart_file)
    if snap.get("case") != case.name:
        raise ValueError(
            f"{args.restart_file} is a snapshot of case {snap.get('case')!r}, not {case.name!r}"
        )
    if args.scheme and args.scheme != snap.get("scheme"):
        raise ValueError(
            f"{args.restart_file} was written by scheme {snap.get('scheme')!r}, not {args.scheme!r}"
        )
    check_restart_flags(args, case, snap, _case_values(args, case))
    numerics = snap.get("numerics") or snap["params"]
    if args.rate_bits is not None and (
        not numerics.get("single_precision_rates") or numerics.get("rate_bits") != args.rate_bits
    ):
        kept = (
            f"{numerics.get('rate_bits')}-bit rates"
            if numerics.get("single_precision_rates")
            else "float64 rates"
        )
        raise ValueError(
            f"--rate-bits cannot change on restart: the snapshot's run carried {kept} "
            "(drop --rate-bits or give the snapshot's value)"
        )
    if args.adaptive_dt and not numerics.get("adaptive_dt"):
        raise ValueError(
            "--adaptive-dt cannot be turned on at a restart: the snapshot's run took fixed "
            "steps (drop --adaptive-dt)"
        )
    if args.skin is not None and args.skin != float(numerics.get("skin", 0.0)):
        raise ValueError(
            f"--skin cannot change on restart: the snapshot's run had skin "
            f"{float(numerics.get('skin', 0.0)):g} (drop --skin or give that value)"
        )
    tf = args.tf if args.tf is not None else case.tf
    t0 = float(snap["t"])
    if not tf > t0:
        # without --tf the case's default applies, not the stopped run's end time
        given = f"--tf {tf:g}" if args.tf is not None else f"the case's default tf = {tf:g}"
        raise ValueError(
            f"{given} is not after the checkpoint's time t = {t0:.6g}: "
            "give the run's --tf to continue it"
        )
    outdir = args.directory or f"{case.name}_output"
    sim = Simulation.restart(
        args.restart_file,
        tf=tf,
        output_dir=outdir,
        **({"escaped": args.escaped} if args.escaped else {}),
        pfreq=args.pfreq,
        max_steps=args.max_steps,
        threads=args.threads,
        quiet=args.quiet,
        output_fields=args.fields,
        output_float32=args.float32,
        checkpoint_every=args.checkpoint_every,
        overwrite=args.overwrite,
        probes=_probes(args, case, snap["params"]),
        writers=_forces(args, bool(snap.get("bodies"))),
    )
    compare = _reference_available(case, sim.scene, args.quiet)
    info = sim.run()
    if not args.quiet:
        print(
            f"edacsph: restarted at step {snap['step']}; done: {info.steps} steps to "
            f"t = {info.t:.6g}, {len(info.snapshots)} snapshots"
        )
        _say_mass_balance(info)
    return _finish(args, case, sim, outdir, compare)


def _say_mass_balance(info: Any) -> None:
    """The log line of a run with inlets and outlets, or escaped fluid removed: mass in, out
    (escaped) and held."""
    mb = info.mass_balance
    if mb:
        esc = f", escaped {mb['mass_escaped']:.6g} ({mb['n_escaped']})" if "n_escaped" in mb else ""
        print(
            f"edacsph: mass balance: in {mb['mass_in']:.6g} ({mb['n_in']} particles), out "
            f"{mb['mass_out']:.6g} ({mb['n_out']}){esc}, held {mb['mass_held']:.6g} (start "
            f"{mb['mass_held0']:.6g}), imbalance {mb['imbalance']:g} (mass_balance.csv)"
        )


def _cases(args: argparse.Namespace) -> int:
    """Each case with its declared parameters: flag, default and unit, doc, valid range."""
    from . import cases

    for name in cases.names():
        c = cases.get(name)
        dims = " or ".join(f"{d}D" for d in c.dims)
        print(f"{name}: {c.description}")
        print(f"  default scheme {c.default_scheme}, tf = {c.tf:g}, {dims}; {c.reference_note}")
        for scheme, opts in c.scheme_defaults.items():
            shown = ", ".join(f"{k}={v}" for k, v in opts.items())
            print(f"  with {scheme}: {shown}")
        for p in c.parameters().values():
            print(f"    {p.describe()}")
    return 0


# -- probes -------------------------------------------------------------------------------------
def _probe_arguments(run: argparse.ArgumentParser) -> None:
    group = run.add_argument_group(
        "probes", "fields sampled at points into probes.csv (a case may declare its own)"
    )
    group.add_argument(
        "--probe",
        action="append",
        dest="probe",
        metavar="NAME=X,Y[,Z]",
        help="a probe point (repeatable; a case's probe of the same name is replaced)",
    )
    group.add_argument(
        "--probe-every",
        dest="probe_every",
        type=_positive_int,
        help="sample the probes every K steps (default: the case's, else 10)",
    )
    group.add_argument(
        "--probe-fields",
        dest="probe_fields",
        help="comma-separated fluid properties to sample (default p)",
    )


def _force_arguments(run: argparse.ArgumentParser) -> None:
    group = run.add_argument_group(
        "forces", "forces and moments on the scene's named bodies into forces.csv"
    )
    group.add_argument(
        "--forces-every",
        dest="forces_every",
        type=_nonnegative_int,
        help="sample the forces every K steps (default 10 when the scene has named bodies; 0: none)",
    )


def _nonnegative_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        v = -1
    if v < 0:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {text!r}")
    return v


def _forces(args: argparse.Namespace, has_bodies: bool) -> list[Any]:
    """A Forces writer for a scene with named bodies (``--forces-every``, default 10)."""
    from .forces import Forces

    every = getattr(args, "forces_every", None)
    if every is not None and every > 0 and not has_bodies:
        raise ValueError("--forces-every: the case's scene has no named bodies to take forces on")
    if not has_bodies or every == 0:
        return []
    return [Forces(every=10 if every is None else every)]


def _probes(args: argparse.Namespace, case: Any, params: dict[str, Any]) -> Any:
    """The probes of a run: the case's own (``Case.probes``) and ``--probe`` points, or None."""
    from .probes import Probes

    points: dict[str, Any] = dict(case.probes(params))
    for text in args.probe or ():
        name, sep, coords = text.partition("=")
        try:
            xyz = tuple(float(v) for v in coords.split(","))
        except ValueError:
            xyz = ()
        if not sep or not name.strip() or len(xyz) not in (2, 3):
            raise ValueError(f"--probe {text!r}: expected NAME=X,Y or NAME=X,Y,Z")
        points[name.strip()] = xyz
    if not points:
        if args.probe_every is not None or args.probe_fields is not None:
            raise ValueError(
                f"case {case.name!r} declares no probes: give them with --probe NAME=X,Y[,Z]"
            )
        return None
    every = args.probe_every if args.probe_every is not None else case.probe_every
    return Probes(points, every=every, fields=args.probe_fields or ("p",))


# -- case flags: built from the cases' declared parameters ------------------------------------
_CASE_DEST = "case_"


def _case_params() -> dict[str, list[Any]]:
    """Every case parameter name with its declarations (one per case that has it)."""
    from . import cases

    out: dict[str, list[Any]] = {}
    for name in cases.names():
        for p in cases.get(name).parameters().values():
            out.setdefault(p.name, []).append((name, p))
    return out


def _case_arguments(run: argparse.ArgumentParser) -> None:
    """One flag per declared case parameter (the union over the cases: a case refuses the
    flags it does not declare). A value is parsed and checked at once when every case that
    declares the parameter agrees on what is valid, else by the case when it builds."""
    group = run.add_argument_group(
        "case parameters", "the case's own (defaults and units: edacsph cases)"
    )
    for name, decls in _case_params().items():
        first = decls[0][1]
        same = all(
            p.type is first.type and p.requirement() == first.requirement() for _, p in decls
        )
        check = first if same else None

        def parse(text: str, p: Any = first, check: Any = check) -> Any:
            try:
                return check.parse(text) if check else p.type(text)
            except ValueError as exc:
                msg = str(exc) if check else f"expected {_TYPE_WORDS[p.type]}, got {text!r}"
                raise argparse.ArgumentTypeError(msg) from None

        owners = ", ".join(c for c, _ in decls)
        unit = f" [{first.unit}]" if first.unit else ""
        group.add_argument(
            first.flag,
            dest=_CASE_DEST + name,
            type=parse,
            metavar=name.upper(),
            help=f"{first.doc}{unit} ({owners})",
        )


_TYPE_WORDS = {int: "an integer", float: "a number", str: "a string", bool: "a bool"}


def _case_values(args: argparse.Namespace, case: Any) -> dict[str, Any]:
    """The case parameters given as flags, by name; a flag the case does not declare is
    refused."""
    declared = case.parameters()
    values = {}
    for k, v in vars(args).items():
        if not k.startswith(_CASE_DEST) or v is None:
            continue
        name = k[len(_CASE_DEST) :]
        if name not in declared:
            raise ValueError(f"case {case.name!r} has no option --{name.replace('_', '-')}")
        values[name] = v
    return values


def _demo(args: argparse.Namespace) -> int:
    import numpy as np

    from . import find_pairs, set_threads

    set_threads(args.threads)
    rng = np.random.default_rng(args.seed)
    pts = rng.random((args.n, 2))
    radius = 3.0 / np.sqrt(args.n)  # about 28 neighbours per point
    t0 = time.perf_counter()
    i, _ = find_pairs(pts, radius, lo=[0, 0], hi=[1, 1], periodic=[True, True])
    dt = time.perf_counter() - t0
    print(
        f"{args.n} random points in a periodic unit square, radius {radius:.4g}: "
        f"{len(i)} pairs ({2 * len(i) / args.n:.1f} neighbours per point) in {dt * 1e3:.1f} ms"
    )
    return 0


def main(argv: list[str] | None = None) -> int:
    from .simulation import BlowUpError, Interrupted, OutputError

    args = build_parser(help_scheme(sys.argv[1:] if argv is None else argv)).parse_args(argv)
    try:
        return args.func(args)
    except BlowUpError as exc:
        print(f"edacsph: run failed: {exc}", file=sys.stderr)
        return EXIT_BLOWUP
    except OutputError as exc:
        print(f"edacsph: output failed: {exc}", file=sys.stderr)
        return EXIT_OUTPUT
    except ValueError as exc:
        print(f"edacsph: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Interrupted as exc:
        print(f"edacsph: {exc}", file=sys.stderr)
        return EXIT_INTERRUPTED
    except KeyboardInterrupt:
        print("edacsph: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
