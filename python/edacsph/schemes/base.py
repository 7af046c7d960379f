"""What every scheme provides: its properties, parameters, time step and its stages."""

from __future__ import annotations

import copy
import math
from abc import ABCMeta, abstractmethod
from typing import Any, ClassVar

from ..kernels import Kernel, canonical_name, kernel_names, usual_hdx
from .options import Option, bind_defaults

#: options every scheme has (a scheme lists those it takes in its OPTIONS)
KERNEL = Option(
    "kernel",
    str,
    "smoothing kernel",
    choices=tuple(kernel_names()),
    convert=canonical_name,
)
HDX = Option(
    "hdx",
    float,
    "smoothing length over particle spacing (default: the kernel's usual h/dx: "
    + ", ".join(f"{name} {hdx}" for name, hdx in usual_hdx().items())
    + ")",
    lo=0.0,
    strict=True,
    optional=True,
    what="hdx (h/dx)",
)
C0 = Option(
    "c0",
    float,
    "artificial sound speed (default: c0_factor U)",
    unit="L/T",
    lo=0.0,
    strict=True,
    optional=True,
)
C0_FACTOR = Option("c0_factor", float, "c0 = c0_factor U when c0 is not given", lo=0.0, strict=True)
ETA = Option(
    "eta",
    float,
    "regulariser of 1/r^2 terms over h^2 (eta2 = eta h^2)",
    lo=0.0,
    strict=True,
    what="eta (r^2 regulariser / h^2)",
)
COMMON = (KERNEL, HDX, C0, C0_FACTOR, ETA)


def step_bound(h: float, c0: float, speed: float, accel: float, nu: float = 0.0) -> float:
    """min(0.25 h/(c0 + speed), 0.125 h^2/nu, 0.25 sqrt(h/accel)): the CFL, viscous and
    body-force bounds of a time step (the last two where nu, accel > 0). The stable step takes
    the case's U and |g| for speed and accel; an adaptive one the fluid's largest now."""
    dt = 0.25 * h / (c0 + speed)
    if nu > 0:
        dt = min(dt, 0.125 * h * h / nu)
    if accel > 0:
        dt = min(dt, 0.25 * math.sqrt(h / accel))
    return dt


class _SchemeMeta(ABCMeta):
    """Builds a scheme from its checked options: old spellings mapped to the current names, every
    value checked against the option's metadata (one ValueError naming scheme, option and value),
    defaults filled in and recorded (``Scheme.options()``)."""

    def __call__(cls, *args: Any, **kwargs: Any) -> Any:
        options = cls.resolve_options(*args, **kwargs)
        obj = super().__call__(**options)
        obj._options = options
        return obj


class Scheme(metaclass=_SchemeMeta):
    """A scheme turns a scene into stages run on the C++ system.

    Subclasses set ``name``, declare their constructor's options in ``OPTIONS`` (see
    :mod:`edacsph.schemes.options`), declare the particle properties they use (only those are
    allocated), and implement :meth:`configure` (derive parameters from the scene),
    :meth:`evaluate` (the rate stages) and :meth:`step` (one time step).

    A scheme object holds its options only; :meth:`configured` returns a copy bound to one scene
    (its derived parameters in ``p``), which is what a :class:`~edacsph.Simulation` runs, so one
    scheme object can serve any number of simulations.
    """

    name: str = ""
    #: can the scheme run inlets and outlets (edacsph.open_boundary)? Schemes that evolve density
    #: with an equation of state cannot: the buffers set pressure, which their EOS would undo
    open_boundaries: ClassVar[bool] = False
    #: called with the system at the end of every evaluation by schemes that run open boundaries
    #: (a Simulation sets it on its own copy: the buffers' rates are zeroed there)
    after_rates: Any = None
    #: the constructor's options (metadata); their defaults are the constructor's
    OPTIONS: ClassVar[tuple[Option, ...]] = COMMON
    _option_table: ClassVar[dict[str, Option]] = {}

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        cls._option_table = bind_defaults(cls, cls.OPTIONS)

    @classmethod
    def option_table(cls) -> dict[str, Option]:
        """The options of this scheme by name, with their defaults."""
        return dict(cls._option_table)

    @classmethod
    def resolve_options(cls, *args: Any, **kwargs: Any) -> dict[str, Any]:
        """Constructor arguments as checked options in canonical form (current names and values,
        defaults filled in), or ValueError naming the scheme, the option and the value."""
        table = cls._option_table
        where = f"scheme {cls.name!r}"
        kw = cls.rename_options(kwargs)
        names = list(table)
        if len(args) > len(names):
            raise ValueError(f"{where}: takes at most {len(names)} options, got {len(args)}")
        for name, value in zip(names, args, strict=False):
            if name in kw:
                raise ValueError(f"{where}: option {name!r} given twice")
            kw[name] = value
        unknown = [k for k in kw if k not in table]
        if unknown:
            raise ValueError(
                f"{where}: unexpected keyword argument {unknown[0]!r} "
                f"(its options: {', '.join(names)})"
            )
        out = {n: o.check(kw.get(n, o.default), where) for n, o in table.items()}
        if "hdx" in out and out["hdx"] is None:
            # resolved here, so that options() (and every snapshot) records the value used
            out["hdx"] = cls.default_hdx(out["kernel"])
        return out

    @classmethod
    def default_hdx(cls, kernel: str) -> float:
        """h/dx when none is given: the kernel's usual one (a scheme may widen it)."""
        return usual_hdx()[canonical_name(kernel)]

    @classmethod
    def rename_options(cls, kwargs: dict[str, Any]) -> dict[str, Any]:
        """``kwargs`` with old spellings of option names replaced by the current ones (values
        unchecked); ValueError when an option is given under two spellings."""
        alias = {a: o.name for o in cls._option_table.values() for a in o.aliases}
        kw: dict[str, Any] = {}
        spelt: dict[str, str] = {}
        for key, value in kwargs.items():
            name = alias.get(key, key)
            if name in kw:
                raise ValueError(
                    f"scheme {cls.name!r}: option {name!r} given twice "
                    f"(as {spelt[name]!r} and {key!r})"
                )
            kw[name], spelt[name] = value, key
        return kw

    def options(self) -> dict[str, Any]:
        """The options this scheme was built with, current names, defaults included."""
        return dict(self._options)

    def __init__(
        self,
        kernel: str = "quintic",
        hdx: float | None = None,
        c0: float | None = None,
        c0_factor: float = 10.0,
        eta: float = 0.01,
    ) -> None:
        # the values are checked (resolve_options) before __init__ runs; 2D until
        # configure(scene) sets the scene's dimension (and the kernel's normalisation)
        self.dim = 2
        self.kernel = Kernel(kernel, self.dim)
        self.eta = float(eta)
        self.hdx = float(type(self).default_hdx(self.kernel.name) if hdx is None else hdx)
        self.c0_user = c0
        self.c0_factor = float(c0_factor)
        self.p: dict[str, Any] = {}

    def configured(self, scene: Any) -> Scheme:
        """A copy of this scheme configured for ``scene`` (``p`` holds its derived parameters);
        this object is left as it is."""
        bound = copy.copy(self)
        bound.p = {}
        bound.configure(scene)
        return bound

    # -- declared by subclasses ---------------------------------------------------------------
    @abstractmethod
    def fluid_properties(self, dim: int) -> dict[str, float]:
        """Properties (name -> initial value) the fluid needs beyond x, u and those a scene sets."""

    @abstractmethod
    def wall_properties(self, dim: int) -> dict[str, float]:
        """Properties the walls need."""

    def wall_layers(self, dim: int | None = None) -> int:
        """Wall rows needed to cover the kernel support at spacing dx in a ``dim``-dimensional
        scene (default: the configured one). The support radius, support_factor * h, is the
        same in 2D and 3D, so is the count; ``dim`` is checked for a clear error."""
        if dim is not None and dim not in (2, 3):
            raise ValueError(f"wall_layers: dim must be 2 or 3, got {dim!r}")
        return int(math.ceil(self.kernel.support_factor * self.hdx - 1e-9))

    def configure(self, scene: Any) -> dict[str, Any]:
        """Derive numerical parameters from the scene; returns them (stored in ``self.p``).

        Sets the dimension (``self.dim``) and the kernel of that dimension (its normalisation
        sigma_D), which :meth:`evolved` and the stages follow. This binds the object to the
        scene: :meth:`configured` does it on a copy."""
        self.dim = int(scene.dim)
        if self.kernel.dim != self.dim:
            self.kernel = Kernel(self.kernel.name, self.dim)
        P = scene.params
        h = self.hdx * scene.dx
        c0 = self.c0_user if self.c0_user is not None else self.c0_factor * P["U"]
        self.p = dict(
            h=h,
            dx=scene.dx,
            c0=c0,
            rho0=P["rho0"],
            nu=P["nu"],
            g=list(P["g"]),
            kernel=self.kernel.name,
            hdx=self.hdx,
            eta=self.eta,
            eta2=self.eta * h * h,
        )
        return self.p

    def stable_dt(self, scene: Any) -> float:
        """:func:`step_bound` with the case's U and |g| (CFL, viscous, body force)."""
        gmag = math.sqrt(sum(v * v for v in self.p["g"]))
        return step_bound(self.p["h"], self.p["c0"], scene.params["U"], gmag, self.p["nu"])

    def init_state(self, scene: Any) -> None:
        """Set scheme state that a fresh run starts from (e.g. transport velocity = velocity)."""

    def check_scene(self, scene: Any) -> None:
        """Raise ValueError if this scheme cannot serve the scene (default: anything goes)."""

    def refuse_free_surface(
        self,
        scene: Any,
        allow: bool,
        reason: str = "summation density and the background pressure act on a truncated kernel "
        "support and push particles apart",
    ) -> None:
        """For confined-flow schemes: refuse a scene flagged ``free_surface`` unless ``allow``
        (set it to study the failure, as the stability map does); ``reason`` says what goes wrong
        there."""
        if scene.params.get("free_surface", False) and not allow:
            raise ValueError(
                f"scheme {self.name!r} cannot run case {scene.case!r}: it has a free surface "
                f"(params free_surface=True), where {reason}; use a scheme for "
                "free-surface flows (e.g. 'edac'), or pass allow_free_surface=True to study the "
                "failure"
            )

    @abstractmethod
    def evaluate(self, system: Any, t: float) -> None:
        """Compute every rate at the current state (neighbour lists are up to date)."""

    @abstractmethod
    def step(self, system: Any, dt: float, t: float, reorder: bool) -> None:
        """Advance the fluid by dt from time t."""

    #: where in a step its rate evaluation falls, as a fraction of dt (the PEC midpoint); a
    #: prescribed body is placed where it is at that time (Simulation)
    rates_at: float = 0.5

    #: fluid / wall properties beyond positions, velocities, m, rho, p and the accelerations that
    #: a restart needs (the integrator's stored rates, frozen values); set by subclasses
    restart_fluid: tuple[str, ...] = ()
    restart_wall: tuple[str, ...] = ()
    #: properties that every evaluation recomputes before it uses them: snapshots hold them in
    #: single precision, for viewing only (a restart recomputes them)
    derived_fluid: tuple[str, ...] = ()
    derived_wall: tuple[str, ...] = ("p",)  # the Adami wall pressure, from the fluid

    def stored_rates(self, dim: int) -> list[str]:
        """Fluid rates that the integrator carries from one step to the next (the predictor or
        the first kick uses them). They are rounded to single precision after every evaluation
        that produced them, so a snapshot holds them exactly in float32; the step that computed
        them uses them at full precision (see :meth:`rounded_rates`)."""
        return list(("au", "av", "aw")[:dim]) + _expand(self.restart_fluid, dim)

    def rounded_rates(self, dim: int) -> list[str]:
        """The stored rates a run keeps in single precision: those the next step uses only in a
        predictor (PEC: the midpoint state) or to move particles, never to change momentum
        directly (a kick with rounded accelerations would break momentum conservation)."""
        return self.stored_rates(dim)

    def snapshot_layout(self, dim: int) -> dict[str, dict[str, str]]:
        """Per particle array, each property a default (restartable) snapshot holds and how:
        ``"state"`` (float64, the integrator's state), ``"rate"`` (a stored rate: float32, exact
        since it was rounded) or ``"view"`` (recomputed before use: float32, for viewing)."""
        base = list(("x", "y", "z")[:dim]) + list(("u", "v", "w")[:dim]) + ["m", "rho", "p"]
        fluid = {n: "state" for n in base}
        fluid.update({n: "view" for n in self.derived_fluid})
        fluid.update({n: "rate" for n in self.stored_rates(dim)})
        wall = {n: "state" for n in base + _expand(self.restart_wall, dim)}
        wall.update({n: "view" for n in self.derived_wall})
        return {"fluid": fluid, "wall": wall}

    def body_layout(self, name: str) -> dict[str, str]:
        """The properties a named body's snapshot group holds beyond the wall's layout, and how
        (as in :meth:`snapshot_layout`); none unless a scheme keeps state per body."""
        return {}

    def restart_fields(self, dim: int) -> dict[str, list[str]]:
        """Per particle array, the properties a default snapshot holds (see
        :meth:`snapshot_layout`); everything else (integrator scratch, number density, ...) is
        recomputed before use."""
        return {a: list(props) for a, props in self.snapshot_layout(dim).items()}

    def evolved(self) -> list[str]:
        """Fluid properties checked for NaN every step (with the carried rates, stored_rates):
        positions and velocities of the configured dimension, and the pressure."""
        return list(("x", "y", "z")[: self.dim]) + list(("u", "v", "w")[: self.dim]) + ["p"]


def _expand(names: tuple[str, ...], dim: int) -> list[str]:
    """'a*' stands for the dim components of a vector property (auhat -> auhat, avhat[, awhat])."""
    out: list[str] = []
    for n in names:
        if n.endswith("*"):
            stem = n[:-1]
            out += [stem.replace("@", c) for c in ("u", "v", "w")[:dim]]
        else:
            out.append(n)
    return out


Scheme._option_table = bind_defaults(Scheme, Scheme.OPTIONS)
