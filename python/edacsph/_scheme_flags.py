"""The scheme half of ``edacsph run``: flags built from the schemes' option metadata, their values
for the chosen scheme, and the check that a restart's flags agree with its snapshot.

Every option of every scheme is a flag (``--name-with-dashes``; booleans also ``--no-name``); an
option two schemes share is one flag. Old spellings (``--alpha``, ``--beta``) are flags too and
mean what the chosen scheme's old keyword meant. A flag the chosen scheme does not have is refused
naming the scheme.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from typing import Any

from . import schemes
from .schemes.options import Option

_DEST = "scheme_option_"


def _flag(name: str) -> str:
    return "--" + name.replace("_", "-")


def _declared() -> tuple[dict[str, list[tuple[str, Option]]], dict[str, list[tuple[str, str]]]]:
    """{option name: [(scheme, option)]} and {old spelling: [(scheme, option name)]}."""
    options: dict[str, list[tuple[str, Option]]] = {}
    aliases: dict[str, list[tuple[str, str]]] = {}
    for sname, cls in schemes.SCHEMES.items():
        for name, opt in cls.option_table().items():
            options.setdefault(name, []).append((sname, opt))
            for a in opt.aliases:
                aliases.setdefault(a, []).append((sname, name))
    return options, aliases


def _default_text(v: Any) -> str:
    return "derived" if v is None else repr(v) if isinstance(v, str) else f"{v}"


def _cell(v: Any) -> str:
    return "derived" if v is None else f"`{v}`"


def _help(opt: Option, owners: list[tuple[str, Option]], one: bool) -> str:
    defaults = {s: o.default for s, o in owners}
    if one or len(set(map(repr, defaults.values()))) == 1:
        default = _default_text(opt.default)
    else:
        default = ", ".join(f"{s} {_default_text(v)}" for s, v in defaults.items())
    unit = "" if opt.unit == "-" else f"unit {opt.unit}"
    # an option whose default is derived says how in its doc
    extra = "; ".join(
        t for t in (f"default {default}" if opt.default is not None else "", unit) if t
    )
    return (f"{opt.doc} ({extra})" if extra else opt.doc).replace("%", "%%")


def _add(group: Any, opt: Option, help_text: str) -> None:
    dest = _DEST + opt.name
    if opt.type is bool:
        group.add_argument(
            _flag(opt.name), dest=dest, action=argparse.BooleanOptionalAction, help=help_text
        )
        return
    choices, metavar = None, opt.name.upper()
    if opt.type is str and opt.choices is not None:
        if opt.convert is None:
            choices, metavar = list(opt.choices) + [a for a, _ in opt.value_aliases], None
        else:  # checked by the scheme, which also accepts other spellings (kernel aliases)
            metavar = "{" + ",".join(opt.choices) + "}"
    group.add_argument(
        _flag(opt.name), dest=dest, type=opt.parse, choices=choices, metavar=metavar, help=help_text
    )


def add_scheme_flags(run: argparse.ArgumentParser, help_scheme: str | None = None) -> None:
    """Add every scheme option as a flag of ``run``. ``--help`` lists them grouped per scheme;
    with ``help_scheme`` (``edacsph run CASE --scheme S --help``) only that scheme's."""
    options, aliases = _declared()
    one = help_scheme if help_scheme in schemes.SCHEMES else None
    placed: set[str] = set()
    for sname, cls in schemes.SCHEMES.items():
        table = cls.option_table()
        if one is not None and sname != one:
            continue
        new = [n for n in table if n not in placed]
        shared = [n for n in table if n in placed]
        desc = f"also {', '.join(_flag(n) for n in shared)} (above)" if shared else None
        group = run.add_argument_group(f"options of scheme {sname!r}", desc)
        for name in new:
            owners = options[name]
            text = _help(table[name], owners, one is not None)
            if one is None and len(owners) < len(schemes.SCHEMES):
                text = f"[{', '.join(s for s, _ in owners)}] {text}"
            _add(group, table[name], text)
            placed.add(name)
    for name, owners in options.items():  # the other schemes' flags: parsed, not listed
        if name not in placed:
            _add(run, owners[0][1], argparse.SUPPRESS)
    group = run.add_argument_group("old spellings (still accepted)")
    for alias, owners in aliases.items():
        by_name: dict[str, list[str]] = {}
        for s, n in owners:
            if one in (None, s):
                by_name.setdefault(n, []).append(s)
        means = ", ".join(f"{_flag(n)} ({', '.join(ss)})" for n, ss in by_name.items())
        opt = next(o for s, o in options[owners[0][1]] if s == owners[0][0])
        group.add_argument(
            _flag(alias),
            dest=_DEST + alias,
            type=opt.parse,
            metavar=alias.upper(),
            help=f"= {means}" if means else argparse.SUPPRESS,
        )


def help_scheme(argv: Sequence[str] | None) -> str | None:
    """The scheme named by ``--scheme S`` (or ``--scheme=S``) in argv, for ``--help``."""
    argv = list(argv or [])
    for i, a in enumerate(argv):
        if a == "--scheme" and i + 1 < len(argv):
            return argv[i + 1].strip().lower()
        if a.startswith("--scheme="):
            return a.split("=", 1)[1].strip().lower()
    return None


def given_flags(args: argparse.Namespace) -> dict[str, Any]:
    """The scheme flags given on the command line, by the name they were given under."""
    return {
        k[len(_DEST) :]: v for k, v in vars(args).items() if k.startswith(_DEST) and v is not None
    }


def scheme_flag_options(args: argparse.Namespace, scheme_cls: Any) -> dict[str, Any]:
    """The given scheme flags as options of ``scheme_cls`` (current names); ValueError naming the
    scheme for a flag it does not have."""
    table = scheme_cls.option_table()
    alias = {a: o.name for o in table.values() for a in o.aliases}
    out: dict[str, Any] = {}
    spelt: dict[str, str] = {}
    for given, value in given_flags(args).items():
        name = given if given in table else alias.get(given)
        if name is None:
            raise ValueError(
                f"scheme {scheme_cls.name!r} has no option {_flag(given)} "
                f"(its options: edacsph run CASE --scheme {scheme_cls.name} --help)"
            )
        if name in out:
            raise ValueError(
                f"{_flag(spelt[name])} and {_flag(given)} both set option {name} of scheme "
                f"{scheme_cls.name!r}: give one"
            )
        out[name], spelt[name] = value, given
    return out


def with_case_options(case_options: dict[str, Any], flags: dict[str, Any], cls: Any) -> dict:
    """A case's options for a scheme overridden by the flags (both in current names)."""
    out = cls.rename_options(case_options)
    out.update(flags)
    return out


def check_restart_scheme_flags(
    args: argparse.Namespace, scheme_cls: Any, snapshot_options: dict[str, Any]
) -> None:
    """Scheme flags given with ``--restart-file`` must equal the snapshot's options (so the
    command that started the run can be repeated with ``--restart-file`` added); a real change
    is refused naming the option, the snapshot's value and the given one."""
    given = scheme_flag_options(args, scheme_cls)
    recorded = scheme_cls.resolve_options(**snapshot_options)
    table = scheme_cls.option_table()
    where = f"scheme {scheme_cls.name!r}"
    for name, value in given.items():
        wanted = table[name].check(value, where)
        if wanted != recorded[name]:
            raise ValueError(
                f"{_flag(name)} cannot change on restart: the snapshot's run has "
                f"{name} = {recorded[name]!r}, the command line gives {wanted!r} "
                f"(drop {_flag(name)} or give the snapshot's value)"
            )


def check_restart_case_flags(
    case: Any, given: dict[str, Any], scheme: Any, recorded: dict[str, Any], dim: int
) -> None:
    """Case flags given with ``--restart-file`` (``given``: declared case parameters) must make
    the snapshot's scene. ``--dim`` is compared with the snapshot's dimension; for the others,
    what a flag fixes is found by building the scene (for ``scheme``, which sets the wall
    layers) with it and with another value: each quantity that moves (dx, the particle counts
    or a scene parameter) must equal the snapshot's (``recorded``: its scene parameters, ``dx``
    and the particle counts ``fluid particles``, ``wall particles``)."""
    if "dim" in given and given["dim"] != dim:
        raise ValueError(
            f"--dim {given['dim']} cannot change on restart: the snapshot is {dim}D "
            "(drop --dim or give the snapshot's value)"
        )
    given = {k: v for k, v in given.items() if k != "dim"}
    args = {"dim": dim, **given}
    a = _fixed(case.make(scheme=scheme, **args))
    decl = case.parameters()
    moved: dict[str, dict[str, Any]] = {}
    for flag in given:
        b = _other_scene(case, scheme, args, flag, decl[flag])
        if b is not None:  # None: no other valid value, the flag cannot differ from the run's
            moved[flag] = {k: v for k, v in a.items() if b.get(k) != v}
    # which flag a mismatch is blamed on: first the parameter named like the flag (--re: Re,
    # --H: H), then quantities one flag alone fixes (dx: --nx), then the flags with the fewest
    # quantities that do match the snapshot (a wrong wall count with --nx, --tank and --layers
    # given is --layers' when --nx gives the snapshot's dx and --tank its tank)
    owners = {k: sum(k in m for m in moved.values()) for m in moved.values() for k in m}
    matching = {f: sum(recorded.get(k) == v for k, v in m.items()) for f, m in moved.items()}
    pairs = [(f, k) for f in moved for k in moved[f]]
    pairs.sort(key=lambda fk: (fk[1].lower() != fk[0].lower(), owners[fk[1]], matching[fk[0]]))
    for flag, key in pairs:
        v = moved[flag][key]
        if recorded.get(key) != v:
            f = "--" + flag.replace("_", "-")
            raise ValueError(
                f"{f} {given[flag]} cannot change on restart: it gives {key} = {v!r} where the "
                f"snapshot has {key} = {recorded.get(key)!r} (drop {f} or give the snapshot's "
                "value)"
            )


def _fixed(scene: Any) -> dict[str, Any]:
    """What a scene built from case flags fixes that a snapshot records: its parameters, dx and
    the particle counts."""
    out = dict(scene.params)
    out["dx"] = scene.dx
    out["fluid particles"] = len(scene.fluid)
    out["wall particles"] = 0 if scene.wall is None else len(scene.wall)
    return out


def _other_scene(case: Any, scheme: Any, args: dict[str, Any], flag: str, decl: Any) -> Any:
    """What the scene fixes with ``flag`` at another value than ``args[flag]``: the first of a
    few other values that is valid and builds (a dam break's H must stay a whole number of dx,
    so nx + 1 may not build where 2 nx does); None when none does."""
    v = args[flag]
    if isinstance(v, bool):
        candidates: list[Any] = [not v]
    elif isinstance(v, int):
        candidates = [v + 1, 2 * v, v + 2]
    elif isinstance(v, float):
        candidates = [2 * v, 0.5 * v, 3 * v] if v else [0.25, 1.0]
    else:
        candidates = [c for c in (decl.choices or ()) if c != v]
    for c in candidates:
        try:
            return _fixed(case.make(scheme=scheme, **{**args, flag: decl.check(c)}))
        except ValueError:
            continue
    return None


def check_restart_flags(
    args: argparse.Namespace, case: Any, snap: dict[str, Any], case_args: dict[str, Any]
) -> None:
    """Every flag that a snapshot fixes (scheme options, --dt, the case's --nx, --re, ...) may be
    given with ``--restart-file`` if it equals the snapshot's value; a change is refused."""
    from .io.hdf5 import snapshot_params
    from .simulation import snap_scheme_options

    cls = schemes.scheme_class(str(snap.get("scheme")))
    options = snap_scheme_options(snap)
    check_restart_scheme_flags(args, cls, options)
    recorded = snapshot_params(snap)
    if not snap.get("numerics") and "nu_scene" in recorded:  # format 2: WCSPH's nu replaced
        recorded["nu"] = recorded["nu_scene"]
    if args.dt is not None and args.dt != recorded.get("dt"):
        raise ValueError(
            f"--dt cannot change on restart: the snapshot's run has dt = {recorded.get('dt')!r}, "
            f"the command line gives {args.dt!r} (drop --dt or give the snapshot's value)"
        )
    if case_args:
        for name, props in snap["arrays"].items():
            recorded[f"{name} particles"] = len(next(iter(props.values())))
        recorded.setdefault("wall particles", 0)
        check_restart_case_flags(case, case_args, cls(**options), recorded, int(snap["dim"]))


def flags_table() -> str:
    """Every scheme flag as a Markdown table (docs/cli.md): flag, schemes, default, meaning."""
    options, aliases = _declared()
    rows = ["| flag | schemes | default | meaning |", "|---|---|---|---|"]
    for name, owners in options.items():
        opt = owners[0][1]
        flag = (
            f"`{_flag(name)}`, `--no-{_flag(name)[2:]}`" if opt.type is bool else f"`{_flag(name)}`"
        )
        defaults = {s: o.default for s, o in owners}
        if len(set(map(repr, defaults.values()))) == 1:
            default = _cell(opt.default)
        else:
            default = ", ".join(f"{s}: {_cell(v)}" for s, v in defaults.items())
        schemes_text = ", ".join(s for s, _ in owners)
        rows.append(f"| {flag} | {schemes_text} | {default} | {opt.doc} |")
    for alias, owners in aliases.items():
        by_name: dict[str, list[str]] = {}
        for s, n in owners:
            by_name.setdefault(n, []).append(s)
        means = "; ".join(f"`{_flag(n)}` ({', '.join(ss)})" for n, ss in by_name.items())
        schemes_text = ", ".join(s for s, _ in owners)
        rows.append(f"| `{_flag(alias)}` | {schemes_text} | | old spelling of {means} |")
    return "\n".join(rows) + "\n"
