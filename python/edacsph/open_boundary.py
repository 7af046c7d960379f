"""Inlets and outlets: buffer zones where fluid particles are created and removed during a run.

An :class:`Inlet` or :class:`Outlet` is a slab across the whole box, ``layers`` particle spacings
thick, behind the plane ``x_axis = face``; the flow crosses the plane along ``direction`` (+1 or
-1). Its particles belong to the scene's fluid array (property ``ob_zone``: 0 for the fluid, k + 1
for zone k), so the fluid near a plane has its full kernel support; the scene's fluid lattice must
fill the zones (:func:`tag_zones` marks which particles lie in which). After every step the core
(``cpp/core/sph/open_boundary.hpp``) sets the buffers from the fluid and moves particles across
the planes:

* inlet: the prescribed velocity (``profile`` "uniform": ``U``; "parabolic": ``U`` on the
  centre line, ``U (1 - s^2)`` across each other axis of the box, mean (2/3)^(D-1) U), pressure
  extrapolated from the fluid; a particle past the plane becomes fluid and its copy enters at the
  back of the zone;
* outlet "frozen" (do-nothing): fluid past the plane keeps the velocity and pressure it had,
  and is removed at the end of the zone; "hybrid" (the default): the same mean state, plus the
  outgoing acoustic characteristic of the fluid with the incoming one set to zero, so that
  pressure waves leave without reflection (docs/open_boundaries.md).

>>> from edacsph.open_boundary import Inlet, Outlet
>>> scene.open_boundaries = [Inlet(face=0.0, U=1.0), Outlet(face=10.0)]   # flow along +x

Creating and removing particles goes through one entry point, ``System.apply_open_boundaries``
(``System::replace_fluid_rows`` in the core), which voids every neighbour list: the next
``update_neighbors`` rebuilds them from scratch. The particle arrays get fresh buffers then: a
NumPy view taken before keeps the old particles (valid memory, old values); take views anew.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from . import _core
from ._validate import AXES

__all__ = ["Inlet", "MassBalance", "Outlet", "from_json", "open_channel", "tag_zones", "to_json"]

PROFILES = ("uniform", "parabolic")
TREATMENTS = ("hybrid", "frozen")
ZONE = "ob_zone"


def _axis(axis: Any, dim: int | None, where: str) -> int:
    names = AXES[: dim or 3]
    if axis not in names:
        raise ValueError(f"{where}: axis must be one of {', '.join(names)}, got {axis!r}")
    return AXES.index(axis)


def _finite(v: Any, what: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ValueError(f"{what} must be a finite number, got {v!r}")
    return float(v)


def _direction(v: Any, where: str) -> int:
    if v not in (1, -1) or isinstance(v, bool):
        raise ValueError(f"{where}: direction must be +1 or -1, got {v!r}")
    return int(v)


def _layers(v: Any, where: str) -> int | None:
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
        raise ValueError(f"{where}: layers must be a positive integer, got {v!r}")
    return int(v)


@dataclass(frozen=True)
class Inlet:
    """Fluid enters across the plane ``x_axis = face`` with a prescribed velocity.

    face : the plane's coordinate; the inlet's particles lie in ``layers`` spacings upstream
    U : the speed: uniform, or on the centre line of a parabolic profile
    profile : "uniform" or "parabolic" (zero at the box's faces across the flow)
    axis, direction : the flow goes along ``direction`` (+1, -1) of ``axis`` ("x", "y", "z")
    layers : thickness in particle spacings (default: twice the kernel support, rounded up)
    lo, hi : the section a parabolic profile spans (D numbers each, the flow axis' unused;
        default: the box, which for a channel with wall particles is wider than the channel)
    """

    face: float
    U: float
    profile: str = "uniform"
    axis: str = "x"
    direction: int = 1
    layers: int | None = None
    lo: tuple[float, ...] | None = None
    hi: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        where = "inlet"
        _finite(self.face, f"{where}: face")
        if _finite(self.U, f"{where}: U") < 0:
            raise ValueError(
                f"{where}: U must be >= 0 (the flow enters along direction), got {self.U!r}"
            )
        if self.profile not in PROFILES:
            raise ValueError(
                f"{where}: profile must be one of {', '.join(PROFILES)}, got {self.profile!r}"
            )
        _axis(self.axis, None, where)
        _direction(self.direction, where)
        _layers(self.layers, where)
        if (self.lo is None) != (self.hi is None):
            raise ValueError(f"{where}: give both lo and hi of the section, or neither")
        if self.lo is not None:
            lo = tuple(_finite(v, f"{where}: lo") for v in self.lo)
            hi = tuple(_finite(v, f"{where}: hi") for v in self.hi)
            if len(lo) != len(hi) or len(lo) not in (2, 3):
                raise ValueError(
                    f"{where}: lo and hi need 2 or 3 numbers each, got {self.lo!r}, {self.hi!r}"
                )
            ax = AXES.index(self.axis)
            if any(h <= lo_ for a, (lo_, h) in enumerate(zip(lo, hi)) if a != ax):
                raise ValueError(
                    f"{where}: the section needs lo < hi across the flow, got {lo}, {hi}"
                )
            object.__setattr__(self, "lo", lo)
            object.__setattr__(self, "hi", hi)

    kind = "inlet"


@dataclass(frozen=True)
class Outlet:
    """Fluid leaves across the plane ``x_axis = face`` and is removed ``layers`` spacings beyond.

    treatment : "hybrid" (non-reflecting for pressure waves, the default) or "frozen"
        (do-nothing: particles keep the velocity and pressure they left with)
    tau : time of the running average that separates the mean flow from its acoustic part
        (hybrid); default: the time the reference speed U takes to cross the zone
    """

    face: float
    treatment: str = "hybrid"
    axis: str = "x"
    direction: int = 1
    layers: int | None = None
    tau: float | None = None

    def __post_init__(self) -> None:
        where = "outlet"
        _finite(self.face, f"{where}: face")
        if self.treatment not in TREATMENTS:
            raise ValueError(
                f"{where}: treatment must be one of {', '.join(TREATMENTS)}, got {self.treatment!r}"
            )
        _axis(self.axis, None, where)
        _direction(self.direction, where)
        _layers(self.layers, where)
        if self.tau is not None and _finite(self.tau, f"{where}: tau") <= 0:
            raise ValueError(f"{where}: tau must be > 0, got {self.tau!r}")

    kind = "outlet"


def to_json(zones: list[Any]) -> str:
    """The zones as a JSON string (snapshots keep it, a restart reads it back)."""
    return json.dumps([dict(kind=z.kind, **asdict(z)) for z in zones], sort_keys=True)


def from_json(text: str, where: str) -> list[Any]:
    """The zones of :func:`to_json`; ValueError naming ``where`` for anything else."""
    try:
        items = json.loads(text)
        if not isinstance(items, list):
            raise TypeError("not a list")
        out = []
        for it in items:
            kind = it.pop("kind")
            out.append({"inlet": Inlet, "outlet": Outlet}[kind](**it))
        return out
    except (ValueError, TypeError, KeyError, AttributeError) as exc:
        raise ValueError(
            f"{where}: open_boundaries is not a list of inlets and outlets ({exc})"
        ) from None


def check_zones(scene: Any, zones: list[Any], radius: float) -> list[tuple[Any, float]]:
    """Each zone with its thickness, checked against the scene: inside the box on a
    non-periodic axis, at least one kernel support thick, holding particles. Returns
    [(zone, length)]."""
    if not isinstance(zones, (list, tuple)):
        raise ValueError(f"scene.open_boundaries must be a list of Inlet and Outlet, got {zones!r}")
    out = []
    for k, z in enumerate(zones):
        if not isinstance(z, (Inlet, Outlet)):
            raise ValueError(f"open_boundaries[{k}]: {z!r} is not an Inlet or an Outlet")
        where = f"open_boundaries[{k}] ({z.kind} at {z.axis} = {z.face:g})"
        a = _axis(z.axis, scene.dim, where)
        if scene.periodic[a]:
            raise ValueError(
                f"{where}: axis {z.axis} is periodic; an open boundary needs a bounded axis"
            )
        layers = z.layers if z.layers is not None else int(math.ceil(2 * radius / scene.dx - 1e-9))
        length = layers * scene.dx
        if length < radius * (1 - 1e-9):
            raise ValueError(
                f"{where}: {layers} layers ({length:.4g}) are thinner than the kernel support "
                f"{radius:.4g}; give layers >= {math.ceil(radius / scene.dx - 1e-9)}"
            )
        lo, hi = float(scene.lo[a]), float(scene.hi[a])
        # the zone, upstream of the plane for an inlet and downstream for an outlet
        s = z.direction if isinstance(z, Outlet) else -z.direction
        ends = sorted((z.face, z.face + s * length))
        if ends[0] < lo - 1e-9 * (hi - lo) or ends[1] > hi + 1e-9 * (hi - lo):
            raise ValueError(
                f"{where}: the zone [{ends[0]:.6g}, {ends[1]:.6g}] is not inside the box "
                f"[{lo:.6g}, {hi:.6g}] along {z.axis}"
            )
        out.append((z, length))
    return out


def tag_zones(scene: Any, zones: list[tuple[Any, float]]) -> None:
    """Mark the fluid particles in each zone (``ob_zone``): inlet particles upstream of its plane,
    outlet particles downstream of it; the rest are fluid (0). Refuses an inlet that holds no
    particles (the scene's lattice must fill it)."""
    f = scene.fluid
    tag = np.zeros(len(f))
    for k, (z, length) in enumerate(zones):
        x = f[z.axis]
        depth = z.direction * (x - z.face)
        inside = (depth < 0) & (depth >= -length) if isinstance(z, Inlet) else depth >= 0
        inside &= tag == 0
        if isinstance(z, Inlet) and not inside.any():
            raise ValueError(
                f"inlet at {z.axis} = {z.face:g}: no fluid particle lies in its zone "
                f"({length:.4g} upstream of the plane); fill it with the fluid's lattice"
            )
        tag[inside] = k + 1
    f.add_property(ZONE, tag)


def core_params(
    scene: Any, zones: list[tuple[Any, float]], c0: float, zero_rates: list[str]
) -> Any:
    """The core's parameters (``_core.OpenParams``)."""
    P = _core.OpenParams()
    cz = []
    taus = []
    for z, length in zones:
        c = _core.OpenZone()
        c.kind = 1 if isinstance(z, Inlet) else 2
        c.axis = AXES.index(z.axis)
        c.direction = float(z.direction)
        c.face = float(z.face)
        c.length = float(length)
        if isinstance(z, Inlet):
            c.profile = PROFILES.index(z.profile)
            c.speed = float(z.U)
            if z.lo is not None and len(z.lo) != scene.dim:
                raise ValueError(
                    f"inlet at {z.axis} = {z.face:g}: lo and hi need {scene.dim} numbers"
                )
            c.lo = [float(v) for v in (z.lo if z.lo is not None else scene.lo)]
            c.hi = [float(v) for v in (z.hi if z.hi is not None else scene.hi)]
        else:
            c.treatment = 1 if z.treatment == "hybrid" else 0
            if c.treatment == 1:
                taus.append(z.tau if z.tau is not None else length / float(scene.params["U"]))
        cz.append(c)
    P.zones = cz
    P.rho0 = float(scene.params["rho0"])
    P.c0 = float(c0)
    P.average = bool(taus)
    P.tau = float(min(taus)) if taus else 1.0
    P.zero_rates = [r for r in zero_rates if r in scene.fluid]
    P.uhat = "uhat" in scene.fluid
    return P


def mean_properties(dim: int) -> list[str]:
    """The running averages a hybrid outlet needs on every fluid particle."""
    return ["ob_u", "ob_v", "ob_w"][:dim] + ["ob_p"]


def exact_sum(values: Any) -> Fraction:
    """The exact sum of float64 values (each is a dyadic rational)."""
    return sum((Fraction(float(v)) for v in np.asarray(values, dtype=float)), Fraction(0))


@dataclass
class MassBalance:
    """Particles and mass that entered and left a run with open boundaries (or escaped the box:
    ``Simulation(escaped="remove")``), in exact arithmetic (``held - held0 == created - removed
    - escaped`` holds exactly)."""

    held0: Fraction = Fraction(0)
    created: Fraction = Fraction(0)
    removed: Fraction = Fraction(0)
    n_held0: int = 0
    n_created: int = 0
    n_removed: int = 0
    escaped: Fraction = Fraction(0)
    n_escaped: int = 0

    def add(self, created: np.ndarray, removed: np.ndarray) -> None:
        self.n_created += len(created)
        self.n_removed += len(removed)
        if len(created):
            self.created += exact_sum(created)
        if len(removed):
            self.removed += exact_sum(removed)

    def add_escaped(self, masses: np.ndarray) -> None:
        self.n_escaped += len(masses)
        self.escaped += exact_sum(masses)

    def to_json(self) -> str:
        d = asdict(self)
        for k in ("held0", "created", "removed", "escaped"):
            d[k] = str(d[k])
        return json.dumps(d, sort_keys=True)

    @classmethod
    def from_json(cls, text: str, where: str) -> MassBalance:
        try:
            d = json.loads(text)
            out = cls(**{k: d[k] for k in ("n_held0", "n_created", "n_removed")})
            d.setdefault("escaped", "0")  # balances written before escapes were removed
            out.n_escaped = d.get("n_escaped", 0)
            for k in ("held0", "created", "removed", "escaped"):
                setattr(out, k, Fraction(str(d[k])))
            for k in ("n_held0", "n_created", "n_removed", "n_escaped"):
                if not isinstance(getattr(out, k), int) or getattr(out, k) < 0:
                    raise TypeError(f"{k} is not a count")
            return out
        except (ValueError, TypeError, KeyError, ZeroDivisionError) as exc:
            raise ValueError(f"{where}: mass_balance is not a mass balance ({exc})") from None

    def summary(self, held: Fraction, n_held: int, escaped: bool = False) -> dict[str, float]:
        """Floats for a log or a table: mass in, out, held (now and at the start), and counts;
        with ``escaped`` also the mass and count removed from the box's outside."""
        out = dict(
            mass_in=float(self.created),
            mass_out=float(self.removed),
            mass_held=float(held),
            mass_held0=float(self.held0),
            n_in=self.n_created,
            n_out=self.n_removed,
            n_held=n_held,
            n_held0=self.n_held0,
        )
        if escaped:
            out.update(mass_escaped=float(self.escaped), n_escaped=self.n_escaped)
        # the identity the exchange keeps, in exact arithmetic: 0 unless particles were lost
        out["imbalance"] = float(held - self.held0 - self.created + self.removed + self.escaped)
        return out


def open_channel(
    nx: int = 10,
    length: float = 2.0,
    width: float = 1.0,
    U: float = 1.0,
    *,
    profile: str = "uniform",
    walls: bool = False,
    nu: float = 0.01,
    rho0: float = 1.0,
    treatment: str = "hybrid",
    layers: int = 3,
    case: str = "open_channel",
) -> Any:
    """A plane channel along x between an inlet (plane x = 0) and an outlet (x = ``length``),
    ``nx`` particles across its ``width``, the fluid at the inlet's velocity: periodic across
    (``walls=False``) or between no-slip plates at y = 0 and y = width (``layers`` rows of wall
    particles each; a parabolic profile then spans the plates). The zones are ``2 layers`` thick
    (twice the support of a kernel that ``layers`` rows cover)."""
    from .geometry import lattice
    from .particles import ParticleArray
    from .scene import Scene

    dx = width / nx
    nbuf = 2 * layers
    lb = nbuf * dx
    t = layers * dx if walls else 0.0
    lo = [-lb, -t]
    hi = [length + lb + 2 * dx, width + t]
    pts = lattice([-lb, 0.0], [length + lb, width], dx)
    inlet = Inlet(
        face=0.0,
        U=U,
        profile=profile,
        layers=nbuf,
        lo=(0.0, 0.0) if walls else None,
        hi=(length, width) if walls else None,
    )
    if profile == "parabolic":
        s = (2 * pts[:, 1] - width) / width
        u0 = U * (1 - s * s)
    else:
        u0 = np.full(len(pts), float(U))
    m = rho0 * dx * dx
    fluid = ParticleArray("fluid", dim=2, x=pts[:, 0], y=pts[:, 1], m=m, rho=rho0, u=u0)
    fluid.add_property("p", 0.0)
    wall = None
    if walls:
        below = lattice([-lb, -t], [length + lb + 2 * dx, 0.0], dx)
        above = lattice([-lb, width], [length + lb + 2 * dx, width + t], dx)
        wp = np.concatenate([below, above])
        wall = ParticleArray("wall", dim=2, x=wp[:, 0], y=wp[:, 1], m=m, rho=rho0)
    params = dict(rho0=rho0, nu=nu, U=U, g=[0.0, 0.0])
    scene = Scene(case, 2, lo, hi, [False, not walls], dx, fluid, wall, params)
    scene.open_boundaries = [inlet, Outlet(face=length, treatment=treatment, layers=nbuf)]
    return scene
