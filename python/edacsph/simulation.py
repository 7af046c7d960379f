"""The run loop: set up a scene with a scheme, step it in C++, write snapshots, guard blow-ups."""

from __future__ import annotations

import math
import operator
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import _core
from . import schemes as _schemes
from .io.hdf5 import RESTARTABLE_FORMATS, snapshot_name, write_snapshot
from .io.xdmf import write_xdmf
from .progress import Progress
from .scene import Scene

# Run settings recorded among the derived parameters (``numerics``) beside the scheme's own
_RUN_KEYS = ("dt", "single_precision_rates", "rate_bits")


class BlowUpError(RuntimeError):
    """The run became invalid (NaN, escaped particle, ...); the message names step, time and what."""


class OutputError(RuntimeError):
    """A snapshot could not be written (full disk, removed directory, ...); earlier ones are intact."""


@dataclass
class RunInfo:
    steps: int = 0
    t: float = 0.0
    dt: float = 0.0
    wall_time: float = 0.0
    snapshots: list[Path] = field(default_factory=list)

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
    output_dir : write snapshots there (t = 0, every ``pfreq`` steps, and the end)
    max_steps : stop after this many steps even before ``tf``
    reorder_every : sort the fluid by cell every this many steps (memory locality)
    output_fields, output_float32, xdmf : what a snapshot holds (``docs/output.md``)
    single_precision_rates, rate_bits : the rates carried between steps are float32 values of
        ``rate_bits`` significant bits (default 16; 24 is plain float32); False keeps float64
    probes : a :class:`~edacsph.probes.Probes`: fields sampled at points every k steps
        (``probes.csv`` in the output directory)
    writers : further writers called on their triggers (:mod:`edacsph.writers`)
    **scheme_options : the scheme's options, when ``scheme`` is a name

    Three sets of parameters are kept apart: ``scene.params`` (the physics, never changed by a
    run), the scheme's options (``scheme_options``) and the parameters derived from both
    (``numerics``: h, c0, eta2, nu_edac, ..., and dt). The simulation runs its own copy of the
    scheme, configured for its scene (``Scheme.configured``): a scheme object passed in is left
    as it is and can serve other simulations.
    """

    def __init__(
        self,
        scene: Scene,
        scheme: Any = "edac",
        *,
        tf: float,
        dt: float | None = None,
        output_dir: str | Path | None = None,
        pfreq: int = 100,
        max_steps: int | None = None,
        threads: int | None = None,
        reorder_every: int = 25,
        quiet: bool = True,
        output_fields: Any = None,
        output_float32: bool = False,
        xdmf: bool = True,
        single_precision_rates: bool = True,
        rate_bits: int = 16,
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
        self.xdmf = bool(xdmf)
        self.t = 0.0
        self.step_count = 0
        template.check_scene(scene)
        self.scheme = template.configured(scene)
        self.dt = self.scheme.stable_dt(scene) if dt is None else float(dt)
        if not (math.isfinite(self.dt) and self.dt > 0):
            raise ValueError(f"dt must be a positive finite number, got {dt!r}")
        self.numerics: dict[str, Any] = dict(self.scheme.p)
        self.numerics["dt"] = self.dt
        # Carried rates rounded to rate_bits significant bits of a float32 (see _round_rates):
        # exact restarts from snapshots of up to 22 bytes a particle less; False keeps them in
        # float64.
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
        self._allocate()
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
        self._rounded_rates = self.scheme.rounded_rates(scene.dim)
        self.info = RunInfo(dt=self.dt)
        if self.output_dir is not None:
            self._prepare_output()
        if _restart is None:
            self.scheme.init_state(scene)
            self.system.update_neighbors(True)
            self.scheme.evaluate(self.system, self.t)
            self._round_rates()
        else:
            # The snapshot holds the rates of the last evaluation: continue with them, unchanged,
            # so that the run reaches the same bits as one never interrupted.
            self.t = float(_restart["t"])
            self.step_count = int(_restart["step"])
        self._attach_writers(probes, writers)

    @classmethod
    def restart(
        cls, path: str | Path, *, tf: float, output_dir: str | Path | None = None, **kwargs: Any
    ) -> Simulation:
        """Continue a run from a snapshot written by :meth:`write`.

        The scene (with its parameters), the scheme (with its options), the time step and every
        stored rate come from the file; the other derived parameters are derived again and must
        be those the file records. The result at any later step is bitwise that of the
        uninterrupted run. Snapshots of format 2 (parameters merged) are read too.
        """
        from .io.hdf5 import read_snapshot
        from .particles import ParticleArray

        snap = read_snapshot(path)
        for key in ("dim", "scheme", "case", "step", "lo", "hi", "periodic"):
            if key not in snap:
                raise ValueError(f"{path}: snapshot lacks {key!r}; it cannot be restarted")
        if not snap.get("restartable", 1):
            raise ValueError(
                f"{path}: written with selected fields or float32, so it lacks the "
                "full integrator state; it cannot be restarted exactly"
            )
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
        template = _schemes.get(str(snap["scheme"]), **snap_scheme_options(snap))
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
        bound = template.configured(scene)
        if legacy:
            scene.params = _scene_params_of_merged(params, bound.p)
            bound = template.configured(scene)
        _check_numerics(path, numerics, bound.p)
        return cls(
            scene,
            template,
            tf=tf,
            dt=float(numerics["dt"]),
            output_dir=output_dir,
            single_precision_rates=bool(numerics.get("single_precision_rates", False)),
            # format-2 snapshots written before rate_bits carried plain float32 rates
            rate_bits=int(numerics.get("rate_bits", 24)),
            _restart=snap,
            **kwargs,
        )

    # -- set-up --------------------------------------------------------------------------------
    def _round_rates(self) -> None:
        """The rates carried to the next step are kept as float32 values of ``rate_bits``
        significant bits (default 16). Each step uses its own fresh rates at full precision; only
        the next predictor sees the rounded ones, in an O(dt) term that is itself half a step old:
        a change of 2^-16 relative sits far below that lag, and below the spread of the flow's own
        sensitivity to round-off (measured on Taylor-Green: ``docs/output.md``). A snapshot then
        holds them exactly in float32, with a zero low byte that compresses away: an exact restart
        costs about 2.3 bytes per rate instead of 7. Only rates that never update momentum
        directly are rounded (``Scheme.rounded_rates``), so momentum stays conserved to
        round-off."""
        if self.single_precision_rates:
            self.system.round_rates(self._rounded_rates, self.rate_bits)

    def _allocate(self) -> None:
        dim = self.scene.dim
        for name, val in self.scheme.fluid_properties(dim).items():
            if name not in self.scene.fluid:
                self.scene.fluid.add_property(name, val)
        if self.scene.wall is not None:
            for name, val in self.scheme.wall_properties(dim).items():
                if name not in self.scene.wall:
                    self.scene.wall.add_property(name, val)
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
            raise ValueError(
                f"fluid particle {int(i[k])} at {pts[i[k]].round(6).tolist()} is inside the wall "
                f"(closer than dx/2 to wall particle {int(j[k]) - nf})"
            )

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

    def _prepare_output(self) -> None:
        d = self.output_dir
        try:
            d.mkdir(parents=True, exist_ok=True)
            probe = d / ".edacsph-write-test"
            probe.write_bytes(b"x")
            probe.unlink()
        except OSError as exc:
            raise ValueError(f"output directory {d} is not writable: {exc}") from None

    def _attach_writers(self, probes: Any, writers: Any) -> None:
        from .writers import check_writers

        self.probes = probes
        self.writers = check_writers(([] if probes is None else [probes]) + check_writers(writers))
        for w in self.writers:
            w.attach(self)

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
    def write(self) -> Path | None:
        if self.output_dir is None:
            return None
        path = self.output_dir / snapshot_name(self.scene.case, self.step_count)
        sc = self.scene
        try:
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
                arrays=sc.arrays(),
                constants=dict(h=float(self.numerics["h"])) if self.output_fields is None else None,
                extra_attrs=dict(
                    lo=np.asarray(sc.lo),
                    hi=np.asarray(sc.hi),
                    periodic=np.asarray(sc.periodic, dtype=np.int8),
                ),
                fields=(
                    self.scheme.snapshot_layout(sc.dim)
                    if self.output_fields is None
                    else self.output_fields
                ),
                float32=self.output_float32,
                restartable=self.output_fields is None,
            )
            if self.xdmf:
                write_xdmf(self.output_dir, sc.case)
        except OSError as exc:
            raise OutputError(
                f"could not write snapshot {path} at step {self.step_count}, t = {self.t:.6g}: "
                f"{exc.strerror or exc}"
            ) from None
        self.info.snapshots.append(path)
        return path

    # -- the loop ------------------------------------------------------------------------------
    def _checked_properties(self) -> list[str]:
        """The fluid properties the blow-up check scans: evolved ones and carried rates."""
        names = self.scheme.evolved() + self.scheme.stored_rates(self.scene.dim)
        return [p for p in dict.fromkeys(names) if p in self.scene.fluid]

    def _check(self, props: list[str]) -> None:
        """Stop with a message naming step, time and quantity when the state is invalid: a
        non-finite evolved property or carried rate (the next step would use it, and a snapshot
        would keep it), or a particle outside the box. ``props``: _checked_properties(), which
        run() finds once rather than every step."""
        name, idx = self.system.first_non_finite(False, props)
        if idx >= 0:
            raise BlowUpError(
                f"blow-up at step {self.step_count}, t = {self.t:.6g}: fluid particle {idx} has "
                f"non-finite {name}"
            )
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
                    f"{sc.hi[a]:.6g}])"
                )

    def run(self) -> RunInfo:
        """Advance to ``tf`` (or ``max_steps``); returns timing and the snapshots written.

        SIGINT or SIGTERM during the run stop it after the current step: a final snapshot is
        written and :class:`Interrupted` is raised. A blow-up raises :class:`BlowUpError` and
        writes nothing more (the last snapshot on disk is the last good state).
        """
        n = len(self.scene.fluid)
        if self.step_count == 0:
            self.write()
        t_start = time.perf_counter()
        steps_done = 0
        progress = Progress(self.t, self.tf, n, quiet=self.quiet)
        stop: list[str] = []
        checked = self._checked_properties()  # fixed for the run: found once
        restore = _install_stop_handlers(stop)
        try:
            while self.t < self.tf * (1 - 1e-12):
                if self.max_steps is not None and self.step_count >= self.max_steps:
                    break
                dt = min(self.dt, self.tf - self.t)
                reorder = self.step_count % self.reorder_every == 0
                try:
                    self.scheme.step(self.system, dt, self.t, reorder)
                    self._round_rates()
                except ValueError as exc:  # the core refused the state mid-step (NaN, escape)
                    raise BlowUpError(
                        f"blow-up at step {self.step_count + 1}, t = {self.t + dt:.6g}: fluid {exc}"
                    ) from None
                self.step_count += 1
                steps_done += 1
                self.t = self.t + dt
                self._check(checked)
                self._call_writers()
                if self.step_count % self.pfreq == 0:
                    self.write()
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
        if self.step_count % self.pfreq != 0:
            self.write()
        if stop:
            where = f"; final snapshot {self.info.snapshots[-1]}" if self.info.snapshots else ""
            raise Interrupted(
                f"stopped by {stop[0]} at step {self.step_count}, t = {self.t:.6g}{where}"
            )
        return self.info


class Interrupted(RuntimeError):
    """The run was stopped by SIGINT or SIGTERM after writing a final snapshot."""


def snap_scheme_options(snap: dict[str, Any]) -> dict[str, Any]:
    """The scheme options a snapshot records (format 2: inside ``params``), as written: old
    spellings are resolved by the scheme's constructor."""
    return dict(snap.get("scheme_options") or snap["params"].get("scheme_options", {}))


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
