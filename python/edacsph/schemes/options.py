"""Typed scheme options: each scheme declares its options once (name, type, unit, one-line doc,
valid range or choices, old spellings); the constructor checks its arguments against them, the
command line builds its flags from them and the docs' option tables are checked against them.

The default of an option is the default of the scheme constructor's argument of the same name
(Python users see it in the signature); a scheme class whose constructor has an argument without
an option, or an option without an argument, is refused when the class is defined.
"""

from __future__ import annotations

import argparse
import inspect
import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

_MISSING = inspect.Parameter.empty


@dataclass(frozen=True)
class Option:
    """One scheme option.

    name : the Python keyword (``--name-with-dashes`` on the command line)
    type : bool, int, float or str
    doc : one line, for ``--help`` and the docs
    unit : ``-`` for a number without unit; ``L``, ``T`` are the scene's length and time units
    default : the constructor's default (filled in when the scheme class is defined)
    lo, strict, hi : valid range of a number (``lo`` excluded when ``strict``)
    choices : valid values of a string
    optional : None is a valid value (meaning "derive it", e.g. c0 from c0_factor U)
    aliases : old keyword spellings, still accepted (and as ``--old-spelling`` flags)
    value_aliases : old values, still accepted: ((old, new), ...)
    what : how messages name the option (default: its name)
    convert : canonicalises a string value (or raises ValueError), instead of ``choices``
    """

    name: str
    type: type
    doc: str
    unit: str = "-"
    default: Any = None
    lo: float | None = None
    strict: bool = False
    hi: float | None = None
    choices: tuple[str, ...] | None = None
    optional: bool = False
    aliases: tuple[str, ...] = ()
    value_aliases: tuple[tuple[str, str], ...] = ()
    what: str = ""
    convert: Callable[[str], str] | None = None

    @property
    def flag(self) -> str:
        return "--" + self.name.replace("_", "-")

    @property
    def label(self) -> str:
        return self.what or self.name

    def range_text(self) -> str:
        """The valid values in words (``a positive finite number``, ``one of a, b``)."""
        if self.type is bool:
            return "True or False"
        if self.type is str:
            names = self.choices or ()
            old = ", ".join(f"{a} = {b}" for a, b in self.value_aliases)
            return "one of " + ", ".join(names) + (f" ({old})" if old else "")
        kind = "an integer" if self.type is int else "a finite number"
        if self.lo == 0 and self.hi is None:
            sign = "a positive" if self.strict else "a non-negative"
            text = f"{sign} {'integer' if self.type is int else 'finite number'}"
        elif self.lo is not None and self.hi is not None:
            text = f"{kind} in [{self.lo:g}, {self.hi:g}]"
        elif self.lo is not None:
            text = f"{kind} {'>' if self.strict else '>='} {self.lo:g}"
        else:
            text = kind
        return text + (" (or None)" if self.optional else "")

    def check(self, value: Any, where: str) -> Any:
        """The value in canonical form (type converted, old values mapped), or ValueError naming
        ``where`` (the scheme), the option and the value."""
        if value is None and self.optional:
            return None
        bad = ValueError(f"{where}: {self.label} must be {self.range_text()}, got {value!r}")
        if self.type is bool:
            if isinstance(value, (bool, np.bool_)) or (
                isinstance(value, (int, np.integer)) and value in (0, 1)
            ):
                return bool(value)
            raise bad
        if self.type is str:
            if not isinstance(value, str):
                raise bad
            value = dict(self.value_aliases).get(value, value)
            if self.convert is not None:
                try:
                    return self.convert(value)
                except ValueError as exc:
                    raise ValueError(f"{where}: {exc}") from None
            if self.choices is not None and value not in self.choices:
                raise ValueError(
                    f"{where}: unknown {self.label} {value!r}; choose {self.range_text()}"
                )
            return value
        ok_types = (int, np.integer) if self.type is int else (int, float, np.integer, np.floating)
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, ok_types):
            raise bad
        v = self.type(value)
        if not math.isfinite(v):
            raise bad
        if self.lo is not None and (v <= self.lo if self.strict else v < self.lo):
            raise bad
        if self.hi is not None and v > self.hi:
            raise bad
        return v

    def parse(self, text: str) -> Any:
        """An argparse ``type``: the command-line text as a value of this option."""
        if self.type is str:
            return text
        try:
            value = self.type(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected {self.range_text()}, got {text!r}"
            ) from None
        try:
            return self.check(value, "")
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected {self.range_text()}, got {text!r}"
            ) from None


def bind_defaults(cls: type, options: tuple[Option, ...]) -> dict[str, Option]:
    """The options of a scheme class by name, each with its constructor default; TypeError when
    the constructor and the declared options do not name the same arguments."""
    params = [p for p in inspect.signature(cls.__init__).parameters.values() if p.name != "self"]
    by_name = {o.name: o for o in options}
    if len(by_name) != len(options):
        raise TypeError(f"{cls.__name__}: an option is declared twice")
    for p in params:
        if p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD):
            raise TypeError(f"{cls.__name__}.__init__: *args/**kwargs hide options ({p.name})")
        if p.name not in by_name:
            raise TypeError(
                f"{cls.__name__}.__init__: argument {p.name!r} has no option metadata "
                f"(declare it in {cls.__name__}.OPTIONS)"
            )
        if p.default is _MISSING:
            raise TypeError(f"{cls.__name__}.__init__: argument {p.name!r} needs a default")
    names = [p.name for p in params]
    extra = [n for n in by_name if n not in names]
    if extra:
        raise TypeError(f"{cls.__name__}: option {extra[0]!r} is not a constructor argument")
    out = {}
    for p in params:
        opt = replace(by_name[p.name], default=p.default)
        opt.check(p.default, f"{cls.__name__} default")  # a default must be valid
        out[p.name] = opt
    aliases = [a for o in out.values() for a in o.aliases]
    if len(set(aliases)) != len(aliases) or set(aliases) & set(out):
        raise TypeError(f"{cls.__name__}: an old spelling is ambiguous")
    return out


def _cell(v: Any) -> str:
    return "derived" if v is None else f"`{v}`"


def markdown_table(table: dict[str, Option]) -> str:
    """The options of one scheme as a Markdown table (docs/schemes*.md are generated from it:
    ``python docs/make_options_md.py``)."""
    rows = [
        "| option (flag) | type | default | unit | range | meaning |",
        "|---|---|---|---|---|---|",
    ]
    for o in table.values():
        old = [f"`{a}`" for a in o.aliases] + [f"`{a}` = `{b}`" for a, b in o.value_aliases]
        note = f" (old: {', '.join(old)})" if old else ""
        rng = o.range_text().removeprefix("a ").removeprefix("an ")
        rows.append(
            f"| `{o.name}` (`{o.flag}`) | {o.type.__name__} | {_cell(o.default)} | {o.unit} | "
            f"{rng} | {o.doc}{note} |"
        )
    return "\n".join(rows) + "\n"
