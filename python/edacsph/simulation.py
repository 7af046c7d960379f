"""The run loop: set up a scene with a scheme, step it in C++, write snapshots, guard blow-ups."""

from __future__ import annotations

import inspect
import math
import operator
import threading
import time
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import _core, _guard, _memory
from . import schemes as _schemes
from ._threads import run_threads
from .bodies import FreeBody, Motion, place_prescribed, step_free
from .forces import FORCE_COLUMNS, body_forces
from .io import validate as _validate
from .io.hdf5 import (
    CHECKPOINT,
    OUTPUT,
    RESTARTABLE_FORMATS,
    checkpoint_dir,
    newest_checkpoint,
    snapshot_name,
    write_snapshot,
)
from .io.rundir import RunDir
from .io.xdmf import XdmfIndex, snapshot_entry
from .progress import Progress
from .scene import Scene
from .schemes.base import step_bound

# Run settings recorded among the derived parameters (``numerics``) beside the scheme's own
_RUN_KEYS = ("dt", "single_precision_rates", "rate_bits", "skin", "adaptive_dt", "escaped")

#: what a run does with fluid that leaves its box (``Simulation(escaped=...)``)
ESCAPED = ("stop", "remove")

#: default neighbour-list skin, a fraction of h (``Simulation(skin=...)``): none. A skin of about
#: 0.3 h shortens the dam break's step but not Taylor-Green's, and it costs checkpoint size (the
#: positions of the last build) and output compression (the fluid sorted by coarser cells), so it
#: is asked for (benchmarks/README.md, "Neighbour lists with a skin")
DEFAULT_SKIN = 0.0


class BlowUpError(RuntimeError):
    """The run became invalid (NaN, escaped particle, ...); the message names step, time and what."""


class OutputError(RuntimeError):
    """A snapshot could not be written (full disk, removed directory, ...); earlier ones are intact."""


@dataclass
class RunInfo:
    steps: int = 0
    t: float = 0.0
    dt: float = 0.0
    #: the least step taken, the last one's cut to land on tf aside (below ``dt`` only with
    #: ``adaptive_dt``)
    dt_min: float = math.inf
    wall_time: float = 0.0
    snapshots: list[Path] = field(default_factory=list)
    checkpoints: list[Path] = field(default_factory=list)
    #: with inlets or outlets, or ``escaped="remove"``: mass and particles in, out, escaped and
    #: held (Simulation.mass_balance)
    mass_balance: dict[str, float] | None = None
    #: the threads the last run's time loop used (one in scenes below ``serial_below()``)
    threads: int = 0

    @property
    def particle_steps_per_second(self) -> float:
        return self.particle_steps / self.wall_time if self.wall_time > 0 else float("nan")

    particle_steps: int = 0


class Simulation:
    """Run a scene with a scheme.

    >>> from edacsph import Simulation, cases
    >>> scene = cases.get("taylor_green").make(nx=32)
    >>> sim = Simulation(scene, "edac", tf=0.1)
    >>> info = sim.run()
    >>> scene.fluid.u      # the fields, as NumPy views

    Parameters
    ----------
    scene : the particles and parameters
    scheme : a scheme name (``"edac"``) or a :class:`~edacsph.schemes.Scheme`
    tf : final time; the last step lands on it exactly
    dt : fixed time step (default: the scheme's stable step)
    adaptive_dt : each step the least of ``dt`` and the steps that follow the fluid's largest
        speed and acceleration, 0.25 h/(c0 + |u|max) and 0.25 sqrt(h/|a|max) (the stable step
        takes the case's U and |g| for them), from the state and the last evaluation's
        accelerations; never longer than ``dt``. A restart continues with the snapshot's setting
    escaped : what to do with fluid that leaves the box: ``"stop"`` the run (a blow-up, the
        default), or, in a free-surface scene, ``"remove"`` it (a splash out of the tank, which
        would not come back): a particle outside the box, or that would be after one more step
        ``dt`` at its velocity, is removed after the step and counted in :meth:`mass_balance`
        (``mass_balance.csv``). A restart continues with the snapshot's setting unless given
    output_dir : write output snapshots there (t = 0, every ``pfreq`` steps, and the end) and
        checkpoints into its ``checkpoints/`` subfolder
    max_steps : stop after this many steps even before ``tf``
    reorder_every : sort the fluid by cell every this many steps (memory locality); with a
        skin, the fluid is sorted at every rebuild of the lists instead
    skin : keep the neighbour lists over several steps (Verlet lists): built with the kernel
        support plus this skin (a fraction of h), rebuilt when some particle has moved more than
        half of it; 0 (``DEFAULT_SKIN``) rebuilds them every step. A skin must fit a periodic box
        (support plus skin at most half its length). Any skin changes the order of the neighbour sums, hence the last
        bits of a trajectory; a restart continues with the snapshot's skin and lists
    output_fields, output_float32, xdmf : what an output snapshot holds (``docs/output.md``):
        output snapshots are for viewing (float32 by default) and cannot be restarted from
    checkpoint_every : write a checkpoint (the full float64 state, which a restart continues
        bitwise) every this many output snapshots, and always at the end of a run and when it is
        stopped by SIGINT/SIGTERM; 0: only then
    overwrite : replace another run's snapshots in ``output_dir`` (otherwise such a directory is
        refused; a restart continuing its own run there is always allowed)
    single_precision_rates, rate_bits : True rounds the rates carried between steps to float32
        values of ``rate_bits`` significant bits (16; 24 is plain float32), which makes
        checkpoints smaller but changes the trajectory; the default False keeps them in float64
    probes : a :class:`~edacsph.probes.Probes`: fields sampled at points every k steps
        (``probes.csv`` in the output directory)
    writers : further writers called on their triggers (:mod:`edacsph.writers`), e.g.
        :class:`~edacsph.forces.Forces` (forces on the scene's named bodies); bodies with a
        :class:`~edacsph.bodies.Motion` or :class:`~edacsph.bodies.FreeBody` move every step
    **scheme_options : the scheme's options, when ``scheme`` is a name

    A scene with inlets and outlets (``scene.open_boundaries``, :mod:`edacsph.open_boundary`)
    has particles created and removed after every step; :meth:`mass_balance` says how much
    mass came in, went out and is held (``mass_balance.csv`` in the output directory).

    Three sets of parameters are kept apart: ``scene.params`` (the physics, never changed by a
    run), the scheme's options (``scheme_options``) and the parameters derived from both
    (``numerics``: h, c0, eta2, nu_edac, ..., and dt). The simulation runs its own copy of the
    scheme, configured for its scene (``Scheme.configured``): a scheme object passed in is left
    as it is and can serve other simulations.
    allow_high_mach : run (with a warning) although the flow's Mach number U/c0 is above 0.3,
        which is otherwise refused (``docs/schemes.md``, "When a run is stopped")
    """

    def __init__(
        self,
        scene: Scene,
        scheme: Any = "edac",
        *,
        tf: float,
        dt: float | None = None,
        adaptive_dt: bool = False,
        escaped: str = "stop",
        output_dir: str | Path | None = None,
        pfreq: int = 100,
        max_steps: int | None = None,
        threads: int | None = None,
        reorder_every: int = 25,
        skin: float | None = None,
        quiet: bool = True,
        output_fields: Any = None,
        output_float32: bool = True,
        xdmf: bool = True,
        checkpoint_every: int = 10,
        single_precision_rates: bool = False,
        rate_bits: int = 16,
        overwrite: bool = False,
        allow_high_mach: bool = False,
        probes: Any = None,
        writers: Any = (),
        _restart: dict | None = None,
        **scheme_options: Any,
    ) -> None:
        self.scene = scene
        template = _schemes.get(scheme, **scheme_options)
        if not (isinstance(tf, (int, float)) and math.isfinite(tf) and tf >= 0):
            raise ValueError(f"tf must be a non-negative finite number, got {tf!r}")
        if not isinstance(pfreq, int) or pfreq < 1:
            raise ValueError(f"pfreq must be a positive integer, got {pfreq!r}")
        if max_steps is not None and (not isinstance(max_steps, int) or max_steps < 0):
            raise ValueError(f"max_steps must be a non-negative integer, got {max_steps!r}")
        if threads is not None:
            if not isinstance(threads, int) or threads < 1:
                raise ValueError(f"threads must be a positive integer, got {threads!r}")
            _core.set_threads(threads)
        self.tf = float(tf)
        self.pfreq = pfreq
        self.max_steps = max_steps
        self.reorder_every = max(int(reorder_every), 1)
        self.quiet = quiet
        self.output_dir = Path(output_dir) if output_dir is not None else None
        if output_fields is not None:
            if isinstance(output_fields, str):
                output_fields = [f.strip() for f in output_fields.split(",") if f.strip()]
            output_fields = list(output_fields)
            if not output_fields:
                raise ValueError("output_fields: give at least one property name")
        self.output_fields = output_fields
        self.output_float32 = bool(output_float32)
        try:
            every = None if isinstance(checkpoint_every, bool) else operator.index(checkpoint_every)
        except TypeError:
            every = None
        if every is None or every < 0:
            raise ValueError(
                f"checkpoint_every must be a non-negative integer, got {checkpoint_every!r}"
            )
        self.checkpoint_every = int(every)
        self._last_checkpoint: int | None = None
        self.xdmf = bool(xdmf)
        self.t = 0.0
        self.step_count = 0
        if not len(scene.fluid):
            raise ValueError(
                f"the scene's fluid array {scene.fluid.name!r} has no particles: nothing to run"
            )
        template.check_scene(scene)
        self.scheme = template.configured(scene)
        self.dt = self.scheme.stable_dt(scene) if dt is None else float(dt)
        if not (math.isfinite(self.dt) and self.dt > 0):
            raise ValueError(f"dt must be a positive finite number, got {dt!r}")
        self.numerics: dict[str, Any] = dict(self.scheme.p)
        self.numerics["dt"] = self.dt
        if not isinstance(adaptive_dt, (bool, np.bool_)):
            raise ValueError(f"adaptive_dt must be True or False, got {adaptive_dt!r}")
        self.adaptive_dt = bool(adaptive_dt)
        self.numerics["adaptive_dt"] = self.adaptive_dt
        self.escaped = self._escaped_of(scene, escaped)
        self.numerics["escaped"] = self.escaped
        # Carried rates optionally rounded to rate_bits significant bits of a float32 (see
        # _round_rates): smaller checkpoints, at the price of another trajectory; the default
        # keeps them in float64.
        self.single_precision_rates = bool(single_precision_rates)
        try:
            bits = None if isinstance(rate_bits, bool) else operator.index(rate_bits)
        except TypeError:
            bits = None
        if bits is None or not 2 <= bits <= 24:
            raise ValueError(f"rate_bits must be an integer in [2, 24], got {rate_bits!r}")
        self.rate_bits = int(bits)
        self.numerics["single_precision_rates"] = self.single_precision_rates
        self.numerics["rate_bits"] = self.rate_bits
        self.skin = self._skin_of(skin)
        self.numerics["skin"] = self.skin
        n_all = sum(len(pa) for pa in scene.arrays().values())
        _memory.check_run(n_all, self.scheme, scene.dim, self.skin, self._narrow_expected(scene))
        from .writers import check_writers

        self._writer_list = check_writers(
            ([] if probes is None else [probes]) + check_writers(writers)
        )
        # named bodies: moved ones, and whether the fluid-wall forces are kept (a writer takes
        # them, or a free body moves by them)
        self._moving = [b for b in scene.bodies.values() if b.motion is not None]
        self._free = [b for b in self._moving if isinstance(b.motion, FreeBody)]
        self._force_every = [
            w.every for w in self._writer_list if getattr(w, "needs_wall_forces", False)
        ]
        self._wants_forces = bool(self._force_every or self._free)
        self._allocate()
        if _restart is None:
            for b in self._moving:
                if isinstance(b.motion, Motion):
                    place_prescribed(scene.wall, b, 0.0, scene.dim)
        # with the walls' speeds where the run starts: prescribed bodies are placed by now
        _guard.check_mach(scene, float(self.numerics["c0"]), bool(allow_high_mach))
        self._setup_open_boundaries(_restart)
        if self.output_fields is not None:
            known = set().union(*(pa.properties for pa in scene.arrays().values()))
            unknown = [f for f in self.output_fields if f not in known]
            if unknown:
                raise ValueError(
                    f"output_fields: no particle property {unknown[0]!r} "
                    f"(there are: {', '.join(sorted(known))})"
                )
        scene.check_particles()
        if _restart is None:
            self._check_not_in_walls()
        self.system = self._build_system()
        if self.skin > 0:
            self.system.set_skin(self.skin * float(self.numerics["h"]))
            if _restart is not None:  # the lists of the last build, from its positions
                self.system.restore_lists()
        self._rounded_rates = self.scheme.rounded_rates(scene.dim)
        self.info = RunInfo(dt=self.dt)
        # snapshots of one run carry its id; a restart continues the run it reads
        self.run_id = str((_restart or {}).get("run_id") or uuid.uuid4().hex)
        self._legacy_case = (
            scene.case if _restart is not None and "run_id" not in _restart else None
        )
        self.overwrite = bool(overwrite)
        self._rundir: RunDir | None = None
        self._index: XdmfIndex | None = None
        self._lock = threading.Lock()
        self._layout = self._layout_now()
        if _restart is None:
            with self._claim():
                self.scheme.init_state(scene)
                self.system.update_neighbors(True)
                self.system.capture_wall_forces(self._wants_forces)
                self.scheme.evaluate(self.system, self.t)
                if self._wants_forces:
                    self.system.reduce_wall_forces()
                self._round_rates()
                self._apply_open_boundaries(0.0)
        else:
            # The snapshot holds the rates of the last evaluation: continue with them, unchanged,
            # so that the run reaches the same bits as one never interrupted.
            self.t = float(_restart["t"])
            self.step_count = int(_restart["step"])
        if self.output_dir is not None:
            self._prepare_output(resuming=_restart is not None)
        # the state the blow-up bounds are measured from: the one the first run() starts from
        # (a restart: the snapshot's), found by _bounds()
        self._reference: _guard.Reference | None = None
        self._attach_writers(probes, writers)

    @classmethod
    def restart(
        cls,
        path: str | Path,
        *,
        tf: float,
        output_dir: str | Path | None = None,
        motions: dict[str, Any] | None = None,
        **kwargs: Any,
    ) -> Simulation:
        """Continue a run from a checkpoint written by :meth:`write_checkpoint` (or a
        restartable snapshot of format 2 or 3). An output snapshot (:meth:`write`) is refused,
        naming the newest checkpoint of its run where there is one.

        The scene (with its parameters), the scheme (with its options), the time step and every
        stored rate come from the file; the other derived parameters are derived again and must
        be those the file records. The result at any later step is bitwise that of the
        uninterrupted run. Snapshots of format 2 (parameters merged) are read too.
        Named bodies come back with their ranges and free bodies with their state; a body with
        a prescribed motion needs its :class:`~edacsph.bodies.Motion` again, in ``motions``
        ({name: Motion}: a function is not stored in the file).
        """
        own = set(inspect.signature(cls.__init__).parameters) - {"self", "scene", "scheme"}
        foreign = sorted(k for k in kwargs if k not in own or k.startswith("_"))
        if foreign:
            raise ValueError(
                f"{path}: a restart takes the scheme and its options from the checkpoint; "
                f"{', '.join(foreign)} cannot be given (the run's own settings, such as pfreq or "
                "threads, can)"
            )
        scene, template, settings, snap = cls._from_checkpoint(path, motions)
        if "escaped" in kwargs:  # may change: neutral until fluid leaves, when "stop" stops
            settings["escaped"] = kwargs.pop("escaped")
        return cls(
            scene, template, tf=tf, output_dir=output_dir, _restart=snap, **settings, **kwargs
        )

    @classmethod
    @_validate.restart_errors
    def _from_checkpoint(
        cls, path: str | Path, motions: dict[str, Any] | None = None
    ) -> tuple[Scene, Any, dict[str, Any], dict]:
        """The scene, the scheme, the run's settings (dt, carried-rate precision) and the
        contents of a checkpoint: what the file says, each checked (a value of the wrong type is
        a ValueError naming the file, not a traceback)."""
        from .io.hdf5 import read_snapshot
        from .particles import ParticleArray

        snap = read_snapshot(path)  # checked: structure, sizes, names, finite values
        _validate.check_restart(path, snap)
        if not snap.get("restartable", 1):
            raise ValueError(_not_a_checkpoint(Path(path), snap))
        if snap.get("format_version") not in RESTARTABLE_FORMATS:
            raise ValueError(
                f"{path}: snapshot format version {snap.get('format_version')} is not one of "
                f"{', '.join(map(str, RESTARTABLE_FORMATS))}; it cannot be restarted by this version"
            )
        arrays = {}
        for name, props in snap["arrays"].items():
            pa = ParticleArray(name, dim=int(snap["dim"]), n=len(next(iter(props.values()))))
            for prop, values in props.items():
                if prop == "h":  # a constant written for readers; the run takes h from numerics
                    continue
                pa.add_property(prop, values)
            arrays[name] = pa
        if "fluid" not in arrays:
            raise ValueError(f"{path}: snapshot has no fluid particles")
        bodies = _validate.check_bodies(path, snap)
        if bodies:
            arrays["wall"] = _assemble_walls(arrays, bodies, int(snap["dim"]))
        try:
            template = _schemes.get(str(snap["scheme"]), **snap_scheme_options(snap))
        except ValueError as exc:  # the file's scheme or options are not valid ones
            raise ValueError(f"{path}: {exc}") from None
        # format 2 merged the scene's and the derived parameters in ``params``
        legacy = not snap.get("numerics")
        params = snap["params"]
        numerics = params if legacy else snap["numerics"]
        scene = Scene(
            str(snap["case"]),
            int(snap["dim"]),
            snap["lo"],
            snap["hi"],
            [bool(v) for v in snap["periodic"]],
            float(numerics["dx"]),
            arrays["fluid"],
            arrays.get("wall"),
            dict(params),
        )
        _restore_bodies(path, scene, bodies, motions)
        if "open_boundaries" in snap:
            from .open_boundary import from_json

            scene.open_boundaries = from_json(str(snap["open_boundaries"]), str(path))
        bound = template.configured(scene)
        if legacy:
            scene.params = _scene_params_of_merged(params, bound.p)
            bound = template.configured(scene)
        _check_numerics(path, numerics, bound.p)
        settings = dict(
            dt=float(numerics["dt"]),
            single_precision_rates=bool(numerics.get("single_precision_rates", False)),
            # format-2 snapshots written before rate_bits carried plain float32 rates
            rate_bits=int(numerics.get("rate_bits", 24)),
            # snapshots written before neighbour skins were rebuilt every step
            skin=float(numerics.get("skin", 0.0)),
            # snapshots written before adaptive steps took the fixed one
            adaptive_dt=bool(numerics.get("adaptive_dt", False)),
            # snapshots written before escaped fluid could be removed stopped
            escaped=str(numerics.get("escaped", "stop")),
        )
        return scene, template, settings, snap

    # -- set-up --------------------------------------------------------------------------------
    def _round_rates(self) -> None:
        """The rates carried to the next step are kept as float32 values of ``rate_bits``
        significant bits (default 16). Each step uses its own fresh rates at full precision; only
        the next predictor sees the rounded ones, in an O(dt) term that is itself half a step old:
        a change of 2^-16 relative sits far below that lag, and below the spread of the flow's own
        sensitivity to round-off (Taylor-Green: benchmarks/results/README.md, "Carried-rate
        precision"). A snapshot then holds them exactly in float32, with a zero low byte that
        compresses away: an exact restart costs a fraction of the bytes a float64 rate takes. Only
        rates that never update momentum
        directly are rounded (``Scheme.rounded_rates``), so momentum stays conserved to
        round-off."""
        if self.single_precision_rates:
            self.system.round_rates(self._rounded_rates, self.rate_bits)

    def _narrow_expected(self, scene: Scene) -> bool:
        """Whether the fluid-fluid list should fit the 16-bit form (``_memory.narrow_expected``)."""
        n = len(scene.fluid)
        if n == 0:
            return True
        if scene.periodic[0]:
            length = float(scene.hi[0] - scene.lo[0])
        else:
            x = np.asarray(scene.fluid["x"])
            length = float(np.nanmax(x) - np.nanmin(x))
        return _memory.narrow_expected(n, length, self.scheme.kernel.radius(self.numerics["h"]))

    def _skin_of(self, skin: Any) -> float:
        """The neighbour-list skin as a fraction of h: ``skin`` checked (a non-negative finite
        number that fits the periodic axes), or the default, reduced to what they leave room for."""
        sc = self.scene
        h = float(self.numerics["h"])
        radius = self.scheme.kernel.radius(h)
        room = min(
            (0.5 * (sc.hi[a] - sc.lo[a]) - radius for a, per in enumerate(sc.periodic) if per),
            default=math.inf,
        )
        if skin is None:
            return max(0.0, min(DEFAULT_SKIN, 0.999 * room / h))
        if isinstance(skin, bool) or not isinstance(skin, (int, float)):
            raise ValueError(f"skin must be a non-negative number (a fraction of h), got {skin!r}")
        skin = float(skin)
        if not (math.isfinite(skin) and skin >= 0):
            raise ValueError(f"skin must be a non-negative number (a fraction of h), got {skin!r}")
        if skin * h > room:
            raise ValueError(
                f"skin = {skin:g} h: the kernel support {radius:.4g} plus the skin {skin * h:.4g} "
                f"is more than half a periodic axis of the box (at most {max(room, 0) / h:.4g} h fits)"
            )
        return skin

    @staticmethod
    def _escaped_of(scene: Scene, escaped: Any) -> str:
        """``escaped`` checked: one of ESCAPED; "remove" needs a free surface (fluid that
        leaves a confined flow went through a wall)."""
        if not isinstance(escaped, str) or escaped not in ESCAPED:
            raise ValueError(f"escaped must be one of {', '.join(ESCAPED)}, got {escaped!r}")
        if escaped == "remove" and not scene.params.get("free_surface"):
            raise ValueError(
                f"escaped='remove' takes out fluid that splashes out of a tank; scene "
                f"{scene.case!r} has no free surface (params free_surface=True), so fluid "
                "that leaves it went through a wall"
            )
        return escaped

    def _checkpoint_layout(self) -> dict[str, dict[str, str]]:
        """The scheme's snapshot layout, with the positions of the last list build when the lists
        have a skin (a restart rebuilds the same lists from them)."""
        layout = self._snapshot_layout()
        if self.skin > 0:
            for c in ("x_nl", "y_nl", "z_nl")[: self.scene.dim]:
                layout["fluid"][c] = "state"
        return layout

    def _allocate(self) -> None:
        dim = self.scene.dim
        for name, val in self.scheme.fluid_properties(dim).items():
            if name not in self.scene.fluid:
                self.scene.fluid.add_property(name, val)
        if self.scene.wall is not None:
            for name, val in self.scheme.wall_properties(dim).items():
                if name not in self.scene.wall:
                    self.scene.wall.add_property(name, val)
            if self._wants_forces:
                for name in FORCE_COLUMNS[dim]:
                    if name not in self.scene.wall:
                        self.scene.wall.add_property(name, 0.0)
        for pa in self.scene.arrays().values():
            for name in ("m", "rho"):
                if name not in pa:
                    raise ValueError(f"{pa.name}: the scene must set property {name!r}")
                if not (pa[name] > 0).all():
                    i = int(np.argmin(pa[name] > 0))
                    raise ValueError(
                        f"{pa.name} particle {i}: {name} must be positive, got {pa[name][i]}"
                    )

    def _check_not_in_walls(self) -> None:
        """A fluid particle closer than dx/2 to a wall particle is inside the wall: refuse it."""
        sc = self.scene
        if sc.wall is None or not len(sc.wall) or not len(sc.fluid):
            return
        from .neighbors import find_pairs

        nf = len(sc.fluid)
        pts = np.concatenate([sc.fluid.positions(), sc.wall.positions()])
        lo = np.minimum(sc.lo, pts.min(axis=0))
        hi = np.maximum(sc.hi, pts.max(axis=0))
        i, j = find_pairs(pts, 0.5 * sc.dx, lo, hi, sc.periodic)
        mixed = (i < nf) & (j >= nf)
        if mixed.any():
            k = int(np.argmax(mixed))
            w = int(j[k]) - nf
            where = f"the wall (closer than dx/2 to wall particle {w})"
            for b in sc.bodies.values():
                if b.start <= w < b.stop:
                    where = (
                        f"body {b.name} (closer than dx/2 to its particle {w - b.start}; "
                        "Scene.remove_fluid clears its place)"
                    )
            raise ValueError(
                f"fluid particle {int(i[k])} at {pts[i[k]].round(6).tolist()} is inside {where}"
            )

    def _layout_now(self) -> tuple:
        """What the core system was built for: each array's object, size and properties."""
        return tuple(
            (name, pa.core, len(pa), frozenset(pa.properties))
            for name, pa in (("fluid", self.scene.fluid), ("wall", self.scene.wall))
            if pa is not None
        )

    def _check_layout(self) -> None:
        """Refuse to step arrays that were replaced, resized or lost a property after the
        Simulation was built: its neighbour lists and cell lists are sized for the old ones."""
        now = {k[0]: k for k in self._layout_now()}
        for name, core, n, props in self._layout:
            cur = now.get(name)
            if cur is None or cur[1] is not core:
                raise ValueError(
                    f"the scene's {name} array was replaced after the Simulation was built; "
                    "build a new Simulation for the new arrays"
                )
            if cur[2] != n:
                raise ValueError(
                    f"the {name} array was resized from {n} to {cur[2]} particles after the "
                    "Simulation was built (its neighbour lists are sized for the old count); "
                    "build a new Simulation"
                )
            lost = sorted(props - cur[3])
            if lost:
                raise ValueError(
                    f"the {name} array lost property {lost[0]!r} after the Simulation was "
                    "built; build a new Simulation"
                )

    @contextmanager
    def _claim(self) -> Iterator[None]:
        """Step this Simulation and its arrays from one thread at a time: a second caller (this
        Simulation from another thread, or another Simulation over the same arrays) is refused
        rather than racing the core on shared lists and buffers."""
        if not self._lock.acquire(blocking=False):
            raise RuntimeError(
                "this Simulation is already running in another thread; a Simulation runs one "
                "call at a time (use one Simulation, with its own scene, per thread)"
            )
        claimed: list[Any] = []
        try:
            with _ARRAYS_LOCK:
                for _, pa in self.scene.arrays().items():
                    if pa._in_use:
                        raise RuntimeError(
                            f"particle array {pa.name!r} is being stepped by another running "
                            "Simulation; give each Simulation its own scene"
                        )
                for pa in self.scene.arrays().values():
                    pa._in_use = True
                    claimed.append(pa)
            yield
        finally:
            with _ARRAYS_LOCK:
                for pa in claimed:
                    pa._in_use = False
            self._lock.release()

    def _build_system(self) -> Any:
        sc = self.scene
        cls = _core.System2D if sc.dim == 2 else _core.System3D
        wall = sc.wall.core if sc.wall is not None and len(sc.wall) else None
        radius = self.scheme.kernel.radius(self.numerics["h"])
        for a, per in enumerate(sc.periodic):
            length = sc.hi[a] - sc.lo[a]
            if per and radius > 0.5 * length:
                raise ValueError(
                    f"the kernel support {radius:.4g} is too large for the periodic axis "
                    f"{'xyz'[a]} of length {length:.4g} (it must be at most half of it)"
                )
        return cls(
            sc.fluid.core,
            wall,
            list(sc.lo),
            list(sc.hi),
            sc.periodic,
            self.scheme.kernel.kind,
            self.numerics["h"],
        )

    def _prepare_output(self, resuming: bool = False) -> None:
        """Create and claim the output directory (``io/rundir.py``): locked against a second
        run, refused if it holds another run's snapshots (unless ``overwrite``); a restart
        continuing its run there takes up its index up to the restart step."""
        d = self.output_dir
        _validate.check_name(self.scene.case, "case name")  # it names the snapshot files
        try:
            d.mkdir(parents=True, exist_ok=True)
            probe = d / ".edacsph-write-test"
            probe.write_bytes(b"x")
            probe.unlink()
        except OSError as exc:
            raise ValueError(f"output directory {d} is not writable: {exc}") from None
        self._rundir = RunDir(d, self.run_id, legacy_case=self._legacy_case)
        own = self._rundir.claim(overwrite=self.overwrite, upto=self.step_count if resuming else -1)
        self._index = XdmfIndex(d, self.scene.case)
        for step, entry in own.items():
            self._index.add(step, entry)

    def close(self) -> None:
        """Release the output directory (also done when a run ends and when the process
        exits); a later :meth:`write` claims it again."""
        if self._rundir is not None:
            self._rundir.release()

    def _attach_writers(self, probes: Any, writers: Any) -> None:
        self.probes = probes
        self.writers = self._writer_list
        for w in self.writers:
            w.attach(self)

    # -- bodies ---------------------------------------------------------------------------------
    def _before_step(self, dt: float) -> bool:
        """Keep the fluid-wall forces of the coming step when a force writer samples it or a
        free body needs them; prescribed bodies to where they are at the step's rate
        evaluation (``Scheme.rates_at``). Returns whether forces are captured."""
        nxt = self.step_count + 1
        capture = bool(self._free) or any(nxt % k == 0 for k in self._force_every)
        self.system.capture_wall_forces(capture)
        if self._moving:
            te = self.t + float(getattr(self.scheme, "rates_at", 0.5)) * dt
            for b in self._moving:
                if isinstance(b.motion, Motion):
                    place_prescribed(self.scene.wall, b, te, self.scene.dim)
            self._check_bodies_in_box(te)
            self.system.walls_changed()
        return capture

    def _reduce_forces(self, captured: bool) -> None:
        """The forces the step captured, reduced per wall particle (the walls' fx, fy[, fz] and
        fpx, ...), while the fluid rows are still those of its lists."""
        walls = self.scene.wall is not None and len(self.scene.wall) > 0
        if captured and not self.system.reduce_wall_forces() and walls:
            raise RuntimeError(
                f"step {self.step_count + 1}: the wall forces captured in the step could not be "
                "reduced (the fluid changed before they were)"
            )

    def _after_step(self, dt: float, captured: bool) -> None:
        """Free bodies advanced by the reduced forces over the step; prescribed bodies where they
        are at the new time."""
        sc = self.scene
        if not self._moving:
            return
        g = sc.g
        for b in self._moving:
            if isinstance(b.motion, Motion):
                place_prescribed(sc.wall, b, self.t, sc.dim)
            else:
                r = body_forces(sc, b.name)
                step_free(sc.wall, b, dt, g, r["f"], r["m"])
        self._check_bodies_in_box(self.t)
        self.system.walls_changed()

    def _check_bodies_in_box(self, t: float) -> None:
        sc = self.scene
        for b in self._moving:
            for a in range(sc.dim):
                if sc.periodic[a]:
                    continue
                x = sc.wall["xyz"[a]][b.start : b.stop]
                out = (x < sc.lo[a]) | (x > sc.hi[a])
                if out.any():
                    i = int(np.argmax(out))
                    raise BlowUpError(
                        f"body {b.name} left the domain at t = {t:.6g}: its particle {i} is at "
                        f"{'xyz'[a]} = {x[i]:.6g}, not in [{sc.lo[a]:.6g}, {sc.hi[a]:.6g}]"
                    )

    # -- inlets and outlets --------------------------------------------------------------------
    def _setup_open_boundaries(self, restart: dict | None) -> None:
        """Check the scene's inlets and outlets against the scheme and the box; mark the zones'
        particles (a fresh run) and start the mass balance (a restart: the checkpoint's)."""
        from . import open_boundary as ob

        sc = self.scene
        self._open: Any = None
        self._balance: ob.MassBalance | None = None
        if not sc.open_boundaries:
            if self.escaped == "remove":  # a balance of what escaped
                if restart is not None and "mass_balance" in restart:
                    self._balance = ob.MassBalance.from_json(
                        str(restart["mass_balance"]), "checkpoint"
                    )
                else:  # fresh, or a run that stopped on escapes: none has been removed
                    self._balance = ob.MassBalance(
                        held0=ob.exact_sum(sc.fluid["m"]), n_held0=len(sc.fluid)
                    )
            return
        if not self.scheme.open_boundaries:
            raise ValueError(
                f"scheme {self.scheme.name!r} cannot run inlets and outlets (it evolves density "
                "with an equation of state, which would undo the pressure the buffers set); use "
                "'edac', 'edac-tv' or 'edac-c'"
            )
        radius = self.scheme.kernel.radius(self.numerics["h"])
        zones = ob.check_zones(sc, sc.open_boundaries, radius)
        hybrid = any(isinstance(z, ob.Outlet) and z.treatment == "hybrid" for z, _ in zones)
        if restart is None:
            ob.tag_zones(sc, zones)
            if hybrid:
                for name, src in zip(ob.mean_properties(sc.dim), [*"uvw"[: sc.dim], "p"]):
                    sc.fluid.add_property(name, sc.fluid[src])
            self._balance = ob.MassBalance(held0=ob.exact_sum(sc.fluid["m"]), n_held0=len(sc.fluid))
        else:
            need = [ob.ZONE] + (ob.mean_properties(sc.dim) if hybrid else [])
            missing = [p for p in need if p not in sc.fluid]
            if missing or "mass_balance" not in restart:
                raise ValueError(
                    "the checkpoint has inlets or outlets but lacks "
                    f"{missing[0] if missing else 'its mass_balance'}; it cannot be restarted"
                )
            self._balance = ob.MassBalance.from_json(str(restart["mass_balance"]), "checkpoint")
        self._open = ob.core_params(
            sc, zones, float(self.numerics["c0"]), self.scheme.stored_rates(sc.dim)
        )
        self._open_fields = [ob.ZONE] + (ob.mean_properties(sc.dim) if hybrid else [])
        params = self._open
        self.scheme.after_rates = lambda system: system.zero_buffer_rates(params)

    def _apply_open_boundaries(self, dt: float) -> None:
        """Set the buffers and move particles across the inlet and outlet planes (the one place
        where a run creates and removes particles: ``System.apply_open_boundaries``, after which
        every neighbour list is rebuilt in full at the next update)."""
        if self._open is None:
            return
        created, removed = self.system.apply_open_boundaries(self._open, dt)
        if len(created) or len(removed):
            self._balance.add(created, removed)
            self._layout = self._layout_now()

    def _remove_escaped(self) -> None:
        """With ``escaped="remove"``: take out the fluid that is outside the box, or would be
        after one more step at its velocity (the next step's midpoint must find every particle
        inside), and count it in the mass balance."""
        if self.escaped != "remove":
            return
        sc, f = self.scene, self.scene.fluid
        out = np.zeros(len(f), dtype=bool)
        for a in range(sc.dim):
            if sc.periodic[a]:
                continue
            x = np.asarray(f["xyz"[a]])
            ahead = x + self.dt * np.asarray(f["uvw"[a]])
            out |= (np.minimum(x, ahead) < sc.lo[a]) | (np.maximum(x, ahead) > sc.hi[a])
        if not out.any():
            return
        if out.all():
            raise BlowUpError(
                f"blow-up at step {self.step_count}, t = {self.t:.6g}: every fluid particle "
                "left the domain"
            )
        masses = np.asarray(f["m"])[out].copy()
        self.system.remove_fluid(out)
        self._balance.add_escaped(masses)
        self._layout = self._layout_now()

    def mass_balance(self) -> dict[str, float] | None:
        """Mass (and particles) that entered through the inlets, left through the outlets (with
        ``escaped="remove"``: left the box) and is held now and at the start, or
        None without either. ``imbalance`` (held - held0 - in + out (+ escaped), in exact
        arithmetic) is 0 unless particles were lost."""
        if self._balance is None:
            return None
        from .open_boundary import exact_sum

        f = self.scene.fluid
        return self._balance.summary(exact_sum(f["m"]), len(f), escaped=self.escaped == "remove")

    def _open_attrs(self) -> dict[str, str]:
        """What a snapshot keeps of the open boundaries (their definition) and the balance."""
        out: dict[str, str] = {}
        if self._open is not None:
            from .open_boundary import to_json

            out["open_boundaries"] = to_json(self.scene.open_boundaries)
        if self._balance is not None:
            out["mass_balance"] = self._balance.to_json()
        return out

    def _snapshot_layout(self) -> dict[str, dict[str, str]]:
        """The scheme's snapshot layout, with the open boundaries' state (zone tags, running
        averages) in float64."""
        layout = self.scheme.snapshot_layout(self.scene.dim)
        if self._open is not None:
            layout["fluid"].update({n: "state" for n in self._open_fields})
        return layout

    def _write_mass_balance(self) -> None:
        """One row of ``mass_balance.csv`` (t, step, then :meth:`mass_balance`) in the output
        directory; a restart keeps the rows up to its step."""
        mb = self.mass_balance()
        if mb is None or self.output_dir is None:
            return
        path = self.output_dir / "mass_balance.csv"
        cols = ["t", "step", *mb]
        row = [repr(float(self.t)), str(self.step_count)] + [repr(v) for v in mb.values()]
        rows: list[str] = []
        if path.exists() and self.step_count > 0:
            for line in path.read_text().splitlines()[1:]:
                parts = line.split(",")
                if (
                    len(parts) == len(cols)
                    and parts[1].isdigit()
                    and int(parts[1]) < self.step_count
                ):
                    rows.append(line)
        try:
            path.write_text(
                ",".join(cols) + "\n" + "".join(r + "\n" for r in rows + [",".join(row)])
            )
        except OSError as exc:
            raise OutputError(f"could not write {path}: {exc.strerror or exc}") from None
        self.info.mass_balance = mb

    def _call_writers(self) -> None:
        for w in self.writers:
            if self.step_count % w.every == 0:
                w.sample(self)

    # -- parameters ----------------------------------------------------------------------------
    @property
    def params(self) -> dict[str, Any]:
        """The derived parameters (``numerics``); the scene's are ``scene.params``."""
        return self.numerics

    @property
    def scheme_options(self) -> dict[str, Any]:
        """The options of the scheme this simulation runs (current names, defaults included)."""
        return self.scheme.options()

    def all_params(self) -> dict[str, Any]:
        """Every parameter by name, for display: the derived ones and the scene's, the scene's
        value where a name is in both. Snapshots write them apart (``docs/output.md``)."""
        return {**self.numerics, **self.scene.params}

    # -- output --------------------------------------------------------------------------------
    def _claim_output(self) -> None:
        """The output directory prepared and held by this run before a file is written into it
        (set or changed after construction; or released when an earlier run() ended)."""
        self.output_dir = Path(self.output_dir)
        if self._rundir is None or self._rundir.directory != self.output_dir:
            self._prepare_output()
        elif not self._rundir.locked:
            self._rundir.claim(overwrite=self.overwrite, upto=-1)

    def _write_file(self, path: Path, what: str, **how: Any) -> dict[str, dict[str, int]]:
        """Write the current state to ``path`` (``how``: write_snapshot's fields, float32,
        restartable, points, kind); an OSError becomes OutputError naming ``what``. Returns the
        layout written (bytes per value of each dataset)."""
        sc = self.scene
        layout: dict[str, dict[str, int]] = {}
        try:
            path.parent.mkdir(exist_ok=True)
            write_snapshot(
                path,
                t=self.t,
                step=self.step_count,
                dim=sc.dim,
                scheme=self.scheme.name,
                case=sc.case,
                params=sc.params,
                scheme_options=self.scheme.options(),
                numerics=self.numerics,
                arrays=sc.named_arrays(),
                extra_attrs=dict(
                    lo=np.asarray(sc.lo),
                    hi=np.asarray(sc.hi),
                    periodic=np.asarray(sc.periodic, dtype=np.int8),
                    run_id=self.run_id,
                    **self._bodies_attr(),
                    **self._open_attrs(),
                ),
                layout=layout,
                **{**how, "fields": self._group_fields(how.get("fields"))},
            )
        except OSError as exc:
            raise OutputError(
                f"could not write {what} {path} at step {self.step_count}, t = {self.t:.6g}: "
                f"{exc.strerror or exc}"
            ) from None
        return layout

    def _bodies_attr(self) -> dict[str, str]:
        """The ``bodies`` root attribute (JSON: each named body's range, motion and state)."""
        import json

        sc = self.scene
        if not sc.bodies:
            return {}
        rec = {name: b.record() for name, b in sc.bodies.items()}
        return {"bodies": json.dumps(rec, sort_keys=True)}

    def _group_fields(self, fields: Any) -> Any:
        """A scheme layout ({array: {property: kind}}) extended to the body groups: the wall's
        layout, and a prescribed body's given positions (``xb0``, ...) as state."""
        sc = self.scene
        if not isinstance(fields, dict) or not sc.bodies:
            return fields
        from .bodies import REF_COLUMNS

        out = dict(fields)
        wall = dict(fields.get("wall", {}))
        for name, b in sc.bodies.items():
            lay = dict(wall)
            if b.motion is not None:
                lay.update({c: "state" for c in REF_COLUMNS[: sc.dim]})
            lay.update(self.scheme.body_layout(name))
            out[name] = lay
        return out

    def write(self) -> Path | None:
        """Write an output snapshot of the current state (for viewing: the fields
        ``output_fields``, float32 unless ``output_float32=False``; not restartable) and add it
        to the XDMF index. Returns its path, or None without an output directory."""
        if self.output_dir is None:
            return None
        self._claim_output()
        sc = self.scene
        path = self.output_dir / snapshot_name(sc.case, self.step_count)
        selected = self.output_fields is not None
        layout = self._write_file(
            path,
            "snapshot",
            constants=None if selected else dict(h=float(self.numerics["h"])),
            fields=self.output_fields if selected else self._snapshot_layout(),
            float32=self.output_float32,
            restartable=False,  # the state a restart needs is the checkpoints' job
            points=self.xdmf,  # the index's geometry: not needed without an index
            kind=OUTPUT,
        )
        counts = {name: len(pa) for name, pa in sc.named_arrays().items()}
        entry = snapshot_entry(
            path.name,
            self.t,
            self.step_count,
            sc.dim,
            {name: (counts[name], layout[name]) for name in layout},
        )
        try:
            self._index.add(self.step_count, entry)
            if self.xdmf:
                self._index.write()
        except OSError as exc:
            raise OutputError(
                f"could not write snapshot {path} at step {self.step_count}, t = {self.t:.6g}: "
                f"{exc.strerror or exc}"
            ) from None
        self.info.snapshots.append(path)
        self._write_mass_balance()
        return path

    def write_checkpoint(self) -> Path | None:
        """Write a checkpoint of the current state: ``checkpoints/CASE_STEP.h5`` in the output
        directory, every property a restart needs in float64 (the carried rates in float32 only
        when they are rounded to it: ``single_precision_rates``), whatever ``output_fields`` and
        ``output_float32`` say. A restart from it is bitwise the run never interrupted. Not
        listed in the XDMF index. Returns its path, or None without an output directory."""
        if self.output_dir is None:
            return None
        self._claim_output()
        sc = self.scene
        path = checkpoint_dir(self.output_dir) / snapshot_name(sc.case, self.step_count)
        self._write_file(
            path,
            "checkpoint",
            constants=dict(h=float(self.numerics["h"])),
            fields=self._checkpoint_layout(),
            restartable=True,
            points=False,  # read by restarts only, which take x, y (z)
            kind=CHECKPOINT,
        )
        self._last_checkpoint = self.step_count
        self.info.checkpoints.append(path)
        return path

    # -- the loop ------------------------------------------------------------------------------
    def _checked_properties(self) -> list[str]:
        """The fluid properties the blow-up check scans: evolved ones and carried rates."""
        names = self.scheme.evolved() + self.scheme.stored_rates(self.scene.dim)
        return [p for p in dict.fromkeys(names) if p in self.scene.fluid]

    def _bounds(self) -> _guard.Bounds:
        """The bounds the state must keep for this run (found once per run: _guard.Bounds),
        measured from the state at step 0 (set up after construction, if the user did) or, on a
        restart, from the snapshot's."""
        if self._reference is None or self.step_count == 0:
            self._reference = _guard.reference(self.scene, float(self.params["c0"]))
        # with the advection velocity of transport-velocity schemes, which snapshots hold too
        checked = self._checked_properties() + [
            p for p in ("uhat", "vhat", "what") if p in self.scene.fluid
        ]
        return _guard.Bounds(self.scene, float(self.params["c0"]), self._reference, checked)

    def _check(self, bounds: _guard.Bounds) -> None:
        """Stop with a message naming step, time, quantity and particle when the state is
        invalid: an evolved property or carried rate non-finite or beyond its physical bound
        (the next step would use it, and a snapshot would keep it), kinetic energy grown with
        nothing to feed it, or a particle outside the box. ``bounds``: _bounds(), which run()
        finds once rather than every step."""
        what = bounds.violation(self.system, self.scene)
        if what is not None:
            raise BlowUpError(f"blow-up at step {self.step_count}, t = {self.t:.6g}: {what}")
        sc = self.scene
        for a, ax in enumerate("xyz"[: sc.dim]):
            if sc.periodic[a]:
                continue
            x = sc.fluid[ax]
            out = (x < sc.lo[a]) | (x > sc.hi[a])
            if out.any():
                i = int(np.argmax(out))
                raise BlowUpError(
                    f"blow-up at step {self.step_count}, t = {self.t:.6g}: fluid particle {i} "
                    f"escaped the domain along {ax} ({x[i]:.6g} not in [{sc.lo[a]:.6g}, "
                    f"{sc.hi[a]:.6g}])" + self._over_the_top()
                )

    def _over_the_top(self) -> str:
        """What to do when a free surface's splash left the box above its walls (up is the
        last axis: through the top, or sideways over the walls): a hint for the blow-up
        message, else nothing."""
        sc = self.scene
        up = sc.dim - 1
        if not sc.params.get("free_surface") or sc.periodic[up]:
            return ""
        f = sc.fluid
        bounded = [a for a in range(sc.dim) if not sc.periodic[a]]
        past = {a: (f["xyz"[a]] < sc.lo[a]) | (f["xyz"[a]] > sc.hi[a]) for a in bounded}
        top = sc.wall["xyz"[up]].max() if sc.wall is not None and len(sc.wall) else -np.inf
        over = np.logical_or.reduce(list(past.values())) & (f["xyz"[up]] > top)
        if not over.any():
            return ""
        i = int(np.argmax(over))
        axes = ["xyz"[a] for a in bounded if past[a][i]]
        if axes == ["xyz"[up]]:
            return (
                "; a splash left the domain above its walls (through the top): give the scene "
                "more room above them (a dam break: its headroom), or remove such fluid "
                "(escaped='remove', CLI --remove-escaped)"
            )
        return (
            f"; a splash left the domain above its walls (along {', '.join(axes)}): give the "
            "scene room beside them or taller walls, or remove such fluid (escaped='remove', "
            "CLI --remove-escaped)"
        )

    def run(self) -> RunInfo:
        """Advance to ``tf`` (or ``max_steps``); returns timing and the snapshots written.

        Output snapshots are written at step 0, every ``pfreq`` steps and at the end; a
        checkpoint with every ``checkpoint_every``-th output snapshot and at the end. SIGINT or
        SIGTERM during the run stop it after the current step: a final snapshot and checkpoint
        are written and :class:`Interrupted` is raised. A blow-up raises :class:`BlowUpError`
        and writes nothing more (the last checkpoint and output snapshots on disk hold the last
        good states). A call while
        this Simulation (or another over the same arrays) runs in another thread raises
        RuntimeError; arrays resized or replaced since it was built raise ValueError.
        """
        with self._claim():
            self._check_layout()
            try:
                return self._run()
            except BaseException:
                # a failed run releases its folder (its files stay): the next run may take it
                self.close()
                raise

    def _step_dt(self) -> float:
        """The next step: ``dt``, or with ``adaptive_dt`` the least of it and the steps that
        follow the fluid's largest speed and (last evaluated) acceleration now."""
        if not self.adaptive_dt:
            return self.dt
        f, dim = self.scene.fluid, self.scene.dim
        h, c0 = float(self.numerics["h"]), float(self.numerics["c0"])
        u2 = np.asarray(f["u"]) ** 2
        a2 = np.asarray(f["au"]) ** 2
        for k in range(1, dim):
            u2 += np.asarray(f["uvw"[k]]) ** 2
            a2 += np.asarray(f[("au", "av", "aw")[k]]) ** 2
        # no acceleration bound before the first evaluation (all zero)
        umax, amax = math.sqrt(float(u2.max())), math.sqrt(float(a2.max()))
        return min(self.dt, step_bound(h, c0, umax, amax))

    def _run(self) -> RunInfo:
        n = len(self.scene.fluid)
        if self.step_count == 0:
            self.write()
        t_start = time.perf_counter()
        steps_done = 0
        progress = Progress(self.t, self.tf, n, quiet=self.quiet)
        stop: list[str] = []
        bounds = self._bounds()  # fixed for the run: found once
        # what a run that stopped would have left about to escape (a restart with "remove")
        self._remove_escaped()
        n_all = n + (len(self.scene.wall) if self.scene.wall is not None else 0)
        with run_threads(n_all) as threads:
            self.info.threads = threads
            restore = _install_stop_handlers(stop)
            try:
                while self.t < self.tf * (1 - 1e-12):
                    if self.max_steps is not None and self.step_count >= self.max_steps:
                        break
                    dt = self._step_dt()
                    self.info.dt_min = min(self.info.dt_min, dt)  # the last step's cut aside
                    dt = min(dt, self.tf - self.t)
                    reorder = self.step_count % self.reorder_every == 0
                    captured = self._before_step(dt)
                    try:
                        self.scheme.step(self.system, dt, self.t, reorder)
                        self._round_rates()
                        # before particles are created or removed: the captured forces belong
                        # to the lists of this step's evaluation, which that change voids
                        self._reduce_forces(captured)
                        self._apply_open_boundaries(dt)
                    except ValueError as exc:  # the core refused the state mid-step (NaN, escape)
                        raise BlowUpError(
                            f"blow-up at step {self.step_count + 1}, t = {self.t + dt:.6g}: fluid {exc}"
                            + self._over_the_top()
                        ) from None
                    self.step_count += 1
                    steps_done += 1
                    self.t = self.t + dt
                    self._after_step(dt, captured)
                    self._remove_escaped()
                    self._check(bounds)
                    self._call_writers()
                    if self.step_count % self.pfreq == 0:
                        self.write()
                        k = self.checkpoint_every
                        if k and (self.step_count // self.pfreq) % k == 0:
                            self.write_checkpoint()
                    progress.update(self.t, self.step_count)
                    if stop:
                        break
            finally:
                restore()
                progress.close()
                for w in self.writers:
                    w.flush(self)
                self.info.wall_time += time.perf_counter() - t_start
                self.info.steps = self.step_count
                self.info.t = self.t
                self.info.particle_steps += steps_done * n
                self.info.mass_balance = self.mass_balance()
        if self.step_count % self.pfreq != 0:
            self.write()
        if self._last_checkpoint != self.step_count:
            self.write_checkpoint()  # the end of every run, and a stop, leave a checkpoint
        self.close()
        if stop:
            where = (
                f"; final checkpoint {self.info.checkpoints[-1]}" if self.info.checkpoints else ""
            )
            raise Interrupted(
                f"stopped by {stop[0]} at step {self.step_count}, t = {self.t:.6g}{where}"
            )
        return self.info


# guards the claim of particle arrays by running Simulations (Simulation._claim)
_ARRAYS_LOCK = threading.Lock()


class Interrupted(RuntimeError):
    """The run was stopped by SIGINT or SIGTERM after writing a final snapshot and checkpoint."""


def _not_a_checkpoint(path: Path, snap: dict[str, Any]) -> str:
    """The one line refusing a restart from a file without the full state (an output snapshot,
    or one written with selected fields or float32), naming its run's newest checkpoint."""
    what = (
        "an output snapshot (for viewing)"
        if snap.get("kind") == OUTPUT
        else "written with selected fields or float32, so it"
    )
    head = f"{path}: {what} lacks the full integrator state; it cannot be restarted exactly"
    newest = newest_checkpoint(path.parent, snap.get("run_id"))
    if newest is not None:
        return f"{head}: restart from the run's newest checkpoint, {newest}"
    return f"{head}, and its folder holds no checkpoint of its run (checkpoints/)"


def _assemble_walls(arrays: dict[str, Any], bodies: list[tuple[str, dict]], dim: int) -> Any:
    """The one wall array of a snapshot with named bodies: the unnamed walls, then each body's
    group in the order of their ranges (a property missing in a group is zero there)."""
    from .particles import ParticleArray

    parts = ([arrays["wall"]] if "wall" in arrays else []) + [arrays[n] for n, _ in bodies]
    props = list(dict.fromkeys(p for pa in parts for p in pa.properties))
    n = sum(len(pa) for pa in parts)
    wall = ParticleArray("wall", dim=dim, n=n)
    for prop in props:
        cols = [np.asarray(pa[prop]) if prop in pa else np.zeros(len(pa)) for pa in parts]
        wall.add_property(prop, np.concatenate(cols))
    for name, _ in bodies:
        del arrays[name]
    return wall


def _restore_bodies(
    path: Any, scene: Scene, bodies: list[tuple[str, dict]], motions: dict[str, Any] | None
) -> None:
    """scene.bodies from a snapshot's records: ranges, reference values, free bodies' state;
    prescribed motions from ``motions``."""
    from .bodies import Body, check_body_name

    motions = dict(motions or {})
    for name, rec in bodies:
        check_body_name(name)
        kind = rec.get("kind", "fixed")
        motion: Any = None
        if kind == "prescribed":
            motion = motions.pop(name, None)
            if not isinstance(motion, Motion):
                raise ValueError(
                    f"{path}: body {name!r} moves by a prescribed motion, which a file does not "
                    f"hold: pass motions={{{name!r}: Motion(...)}} to Simulation.restart"
                )
        elif kind == "free":
            motion = FreeBody(
                mass=float(rec["mass"]),
                dofs=str(rec["dofs"]),
                rotates=bool(rec.get("rotates", False)),
                inertia=float(rec["inertia"]),
            )
        elif kind != "fixed":
            raise ValueError(f"{path}: body {name!r} has an unknown kind {kind!r}")
        b = Body(
            name,
            int(rec["start"]),
            int(rec["stop"]),
            motion,
            ref_point=np.asarray(rec.get("ref_point", np.zeros(scene.dim)), dtype=float),
            ref_velocity=rec.get("ref_velocity"),
            ref_length=rec.get("ref_length"),
        )
        if "disp" in rec:
            b.disp = np.asarray(rec["disp"], dtype=float)
            b.vel = np.asarray(rec["vel"], dtype=float)
            b.angle = float(rec.get("angle", 0.0))
        if kind == "free":
            b.extra.update(inertia=float(rec["inertia"]), omega=float(rec.get("omega", 0.0)))
        scene.bodies[name] = b
    if motions:
        raise ValueError(
            f"{path}: motions given for {', '.join(sorted(motions))}, which the snapshot has no "
            "prescribed body of that name for"
        )


def snap_scheme_options(snap: dict[str, Any]) -> dict[str, Any]:
    """The scheme options a snapshot records (format 2: inside ``params``), as written: old
    spellings are resolved by the scheme's constructor. Options recorded without ``hdx`` get the
    h/dx the run used (its numerics; else 1.0, the default before each kernel had its usual
    h/dx), so that such a snapshot restarts as it ran; options added later get the value the
    snapshot's run had before they existed."""
    options = dict(snap.get("scheme_options") or snap["params"].get("scheme_options", {}))
    if "hdx" not in options:
        numerics = snap.get("numerics") or snap["params"]
        options["hdx"] = float(numerics.get("hdx", 1.0))
    try:
        table = _schemes.scheme_class(str(snap.get("scheme"))).option_table()
    except ValueError:  # an unknown scheme: its restart says so
        return options
    for name, value in _OPTIONS_BEFORE_THEY_EXISTED.items():
        if name in table and name not in options:
            options[name] = value
    return options


#: options that schemes gained later, with the value that every file written before ran with
_OPTIONS_BEFORE_THEY_EXISTED = {"ghost_velocity": "adami"}


def _scene_params_of_merged(merged: dict[str, Any], derived: dict[str, Any]) -> dict[str, Any]:
    """The scene's parameters out of a format-2 ``params``, which merged the scene's parameters,
    the scheme's derived ones (``derived``: what its configure() returns, by name) and the run's
    settings. The scene's rho0, nu and g were copied among the derived ones; WCSPH replaced nu by
    the viscosity it applies and kept the scene's as ``nu_scene``."""
    drop = (set(derived) - {"rho0", "nu", "g"}) | set(_RUN_KEYS) | {"scheme_options"}
    scene = {k: v for k, v in merged.items() if k not in drop}
    if "nu_scene" in merged:
        scene["nu"] = merged["nu_scene"]
    return scene


def _check_numerics(path: Any, stored: dict[str, Any], derived: dict[str, Any]) -> None:
    """A restart derives its parameters again from the scene and the scheme options: they must be
    the numbers the snapshot's run used, or the continuation would not be that run."""
    for key, value in derived.items():
        if key in stored and not isinstance(value, str) and stored[key] != value:
            raise ValueError(
                f"{path}: the snapshot's run used {key} = {stored[key]!r}, but its scene and "
                f"scheme options give {value!r} in this version; it cannot be restarted exactly"
            )


def _install_stop_handlers(stop: list[str]) -> Any:
    """Make SIGINT and SIGTERM ask the loop to stop (main thread only); returns the restorer."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        return lambda: None
    old = {}

    def handler(signum: int, frame: Any) -> None:
        stop.append(signal.Signals(signum).name)

    for sig in (signal.SIGINT, signal.SIGTERM):
        old[sig] = signal.signal(sig, handler)

    def restore() -> None:
        for sig, h in old.items():
            signal.signal(sig, h)

    return restore
