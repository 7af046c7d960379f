"""The case protocol: a built-in flow set-up declares its parameters once.

A case is a subclass of :class:`Case` with one instance registered in ``edacsph.cases``. It
declares

* ``params``: one :class:`Param` per scene parameter (name, type, default, unit, one-line doc,
  valid range); :meth:`Case.make` validates every value against it and the command line builds
  its case flags (``--nx``, ``--re``, ...) from it;
* ``dims``: the dimensions it can be built in (``dim`` is then a parameter, 2 by default);
* ``walls``: whether it has wall particles (``layers`` is then a parameter, by default as many
  as the scheme's kernel support needs: :meth:`Case.wall_layers`);
* ``default_scheme``, ``scheme_defaults`` (per-scheme default options, which a user's options
  override) and ``tf`` (the default end time);
* ``reference_note``: one line naming what :meth:`Case.errors` compares with (the data itself
  comes from the case's ``exact(...)`` or ``reference(...)``);

and implements :meth:`Case.build` (the scene from validated values, ``p.nx`` ...) and
:meth:`Case.errors` (error metrics of a state at time t).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any, ClassVar

import numpy as np

from ..scene import Scene

__all__ = ["Case", "Param", "cell_volume"]

_RANGE = re.compile(r"^\s*([\[(])\s*([^,]+?)\s*,\s*([^\])]+?)\s*([\])])\s*$")
_TYPE_NAMES = {int: "an integer", float: "a number", str: "a string", bool: "a bool"}


@dataclass(frozen=True)
class Param:
    """One declared case parameter.

    ``range`` is an interval such as ``"[4, inf)"`` or ``"(0, inf)"`` (numbers only);
    ``choices`` a tuple of the allowed values. A ``default`` of None means "derived" (``doc`` says
    from what).
    """

    name: str
    type: type
    default: Any
    unit: str = ""
    doc: str = ""
    range: str | None = None
    choices: tuple[Any, ...] | None = None

    def __post_init__(self) -> None:
        if self.type not in _TYPE_NAMES:
            raise TypeError(f"Param {self.name!r}: type must be int, float, str or bool")
        if self.range is not None:
            self.bounds()  # a malformed declaration fails at import
        if self.default is not None:
            self.check(self.default)

    @property
    def flag(self) -> str:
        """The command-line flag: ``--`` and the name (``_`` as ``-``)."""
        return "--" + self.name.replace("_", "-")

    def bounds(self) -> tuple[float, bool, float, bool]:
        """(low, low inclusive, high, high inclusive) of ``range``."""
        m = _RANGE.match(self.range or "")
        if m is None:
            raise ValueError(f"Param {self.name!r}: malformed range {self.range!r}")
        lo, hi = float(m.group(2)), float(m.group(3))
        return lo, m.group(1) == "[", hi, m.group(4) == "]"

    def requirement(self) -> str:
        """What a valid value is, in words ("an integer >= 4", "a positive finite number")."""
        if self.choices is not None:
            return "one of " + ", ".join(str(c) for c in self.choices)
        kind = _TYPE_NAMES[self.type]
        if self.range is None:
            return "a finite number" if self.type is float else kind
        lo, lo_in, hi, hi_in = self.bounds()
        if math.isinf(hi):
            if self.type is float and lo == 0 and not lo_in:
                return "a positive finite number"
            if self.type is float:
                return f"a finite number {'>=' if lo_in else '>'} {lo:g}"
            return f"{kind} {'>=' if lo_in else '>'} {lo:g}"
        return f"{kind} in {self.range.strip()}"

    def check(self, value: Any) -> Any:
        """``value`` converted to the declared type, or ValueError naming the parameter."""
        v = self._coerce(value)
        if v is None or not self._allowed(v):
            raise ValueError(f"{self.name} must be {self.requirement()}, got {value!r}")
        return v

    def parse(self, text: str) -> Any:
        """A command-line value (a string) converted and checked; ValueError "expected ..."."""
        try:
            value: Any = {bool: _parse_bool, int: int, float: float, str: str}[self.type](text)
        except ValueError:
            value = None
        v = None if value is None else self._coerce(value)
        if v is None or not self._allowed(v):
            raise ValueError(f"expected {self.requirement()}, got {text!r}")
        return v

    def _coerce(self, value: Any) -> Any:
        if self.type is bool:
            return bool(value) if isinstance(value, (bool, np.bool_)) else None
        if isinstance(value, (bool, np.bool_)):
            return None
        if self.type is int:
            return int(value) if isinstance(value, (int, np.integer)) else None
        if self.type is float:
            ok = isinstance(value, (int, float, np.integer, np.floating))
            return float(value) if ok and math.isfinite(value) else None
        return value if isinstance(value, str) else None

    def _allowed(self, v: Any) -> bool:
        if self.choices is not None and v not in self.choices:
            return False
        if self.range is None:
            return True
        lo, lo_in, hi, hi_in = self.bounds()
        return (v >= lo if lo_in else v > lo) and (v <= hi if hi_in else v < hi)

    def describe(self) -> str:
        """The declaration in one line: flag, default and unit, doc and what is valid."""
        if self.default is None:
            default = "(derived)"
        elif isinstance(self.default, float):
            default = f"{self.default:g}"
        else:
            default = str(self.default)
        if self.unit:
            default += f" {self.unit}"
        if self.range is not None:
            valid = self.range
        elif self.choices is not None:
            valid = "{" + ", ".join(str(c) for c in self.choices) + "}"
        else:
            valid = ""
        return f"{self.flag:11s} {default:16s} {self.doc}" + (f"; {valid}" if valid else "")


def cell_volume(dx: float, dim: int) -> float:
    """dx^dim as a product (the same bits as the 2D cases have always used, dx * dx)."""
    return dx * dx if dim == 2 else dx * dx * dx


def _parse_bool(text: str) -> bool:
    t = text.strip().lower()
    if t in ("1", "true", "yes", "on"):
        return True
    if t in ("0", "false", "no", "off"):
        return False
    raise ValueError(text)


class Case:
    """A built-in case: declared parameters, a scene builder and its error metrics.

    >>> tg = cases.get("taylor_green")
    >>> scene = tg.make(nx=32)               # every other parameter at its declared default
    >>> scene3 = tg.make(nx=16, dim=3)       # the vortex extruded along a periodic z
    >>> tg.errors(scene, 0.0)
    """

    name: ClassVar[str] = ""
    description: ClassVar[str] = ""
    params: ClassVar[tuple[Param, ...]] = ()
    dims: ClassVar[tuple[int, ...]] = (2,)
    walls: ClassVar[bool] = False
    default_scheme: ClassVar[str] = "edac"
    scheme_defaults: ClassVar[dict[str, dict[str, Any]]] = {}
    tf: ClassVar[float] = 1.0
    reference_note: ClassVar[str] = ""
    #: (error name, limit, scheme): a finished run whose ``errors()[name]`` exceeds ``limit`` has
    #: lost its flow, and the CLI says so in its last line, naming the scheme that serves the case
    flow_lost: ClassVar[tuple[str, float, str] | None] = None
    #: steps between probe samples of the case's own probes (``--probe-every`` overrides)
    probe_every: ClassVar[int] = 10

    # -- the declaration ------------------------------------------------------------------------
    def parameters(self) -> dict[str, Param]:
        """Every parameter of the case by name: the declared ones, ``dim`` and (with walls)
        ``layers``."""
        out = {p.name: p for p in self.params}
        out["dim"] = Param(
            "dim",
            int,
            self.dims[0],
            doc="spatial dimension" + (f" ({self.dims[0]}D only)" if len(self.dims) == 1 else ""),
            choices=tuple(self.dims),
        )
        if self.walls:
            out["layers"] = Param(
                "layers",
                int,
                None,
                doc="wall rows beyond each wall (default: as many as the scheme's kernel needs)",
                range="[1, inf)",
            )
        return out

    def defaults(self) -> dict[str, Any]:
        """Declared defaults (derived ones left out) and the default end time ``tf``."""
        out = {n: p.default for n, p in self.parameters().items() if p.default is not None}
        out["tf"] = self.tf
        return out

    def scheme_options(self, scheme: str) -> dict[str, Any]:
        """The options this case gives ``scheme`` unless the user says otherwise."""
        return dict(self.scheme_defaults.get(str(scheme), {}))

    # -- building a scene ----------------------------------------------------------------------
    def values(self, *, scheme: Any = None, **params: Any) -> SimpleNamespace:
        """Every parameter, validated against the declaration, defaults filled in; ``layers``
        (walls) from :meth:`wall_layers` unless given."""
        decl = self.parameters()
        unknown = [k for k in params if k not in decl]
        if unknown:
            raise ValueError(
                f"case {self.name!r} has no parameter {unknown[0]!r}; it has: {', '.join(decl)}"
            )
        if "dim" in params and len(self.dims) == 1 and params["dim"] != self.dims[0]:
            raise ValueError(
                f"case {self.name!r} is {self.dims[0]}D only: dim must be {self.dims[0]}, "
                f"got {params['dim']!r}"
            )
        out = {}
        for name, p in decl.items():
            v = params.get(name, p.default)
            out[name] = None if v is None else p.check(v)
        if scheme is not None and not isinstance(scheme, str):
            from ..schemes import Scheme

            if not isinstance(scheme, Scheme):
                raise ValueError(f"scheme must be a scheme name or a Scheme, got {scheme!r}")
        if isinstance(scheme, str):
            from .. import schemes

            schemes.get(scheme, **self.scheme_options(scheme))  # an unknown name fails here
        if self.walls and out["layers"] is None:
            out["layers"] = self.wall_layers(scheme, out["dim"])
        return SimpleNamespace(**out)

    def make(self, *, scheme: Any = None, **params: Any) -> Scene:
        """The scene for these parameters (declared defaults for the rest).

        ``scheme`` (a name or a :class:`~edacsph.schemes.Scheme`) is the scheme the scene is
        for: a case with walls asks it how many wall rows its kernel support needs (when
        ``layers`` is not given; without a scheme, the case's default scheme is asked).
        """
        return self.build(self.values(scheme=scheme, **params))

    def wall_layers(self, scheme: Any = None, dim: int = 2) -> int:
        """The wall rows ``scheme`` needs (default: the case's own scheme with its options)."""
        from .. import schemes

        if scheme is None or isinstance(scheme, str):
            name = self.default_scheme if scheme is None else scheme
            scheme = schemes.get(name, **self.scheme_options(name))
        return int(scheme.wall_layers(dim))

    def probes(self, params: dict[str, Any]) -> dict[str, tuple[float, ...]]:
        """Points (name -> position) that a command-line run samples into ``probes.csv``, for a
        scene with these ``params`` (``scene.params``); none unless the case declares some."""
        return {}

    # -- implemented by each case --------------------------------------------------------------
    def build(self, p: SimpleNamespace) -> Scene:
        """The scene from validated parameter values ``p`` (``p.nx``, ``p.dim``, ...)."""
        raise NotImplementedError

    def errors(self, scene: Scene, t: float) -> dict[str, Any]:
        """Error metrics of the scene's state at time ``t`` against the case's reference."""
        raise NotImplementedError

    # -- older spellings, kept for scripts ---------------------------------------------------------
    @property
    def NAME(self) -> str:  # noqa: N802
        return self.name

    @property
    def DESCRIPTION(self) -> str:  # noqa: N802
        return self.description

    @property
    def DEFAULT_SCHEME(self) -> str:  # noqa: N802
        return self.default_scheme

    @property
    def DEFAULTS(self) -> dict[str, Any]:  # noqa: N802
        return self.defaults()

    @property
    def SCHEME_OPTIONS(self) -> dict[str, dict[str, Any]]:  # noqa: N802
        return {k: dict(v) for k, v in self.scheme_defaults.items()}

    def __repr__(self) -> str:
        return f"<case {self.name!r}: {self.description}>"
