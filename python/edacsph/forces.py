"""Forces and moments of the fluid on named walls and bodies, sampled every k steps during a run.

The force on wall particle k is the reaction of the fluid-wall terms of the scheme's momentum
equation: with a_ik the acceleration wall particle k gives fluid particle i in the rate
evaluation (pressure, viscosity, artificial viscosity: whatever terms act on wall sources),

    F_k = - sum_i m_i a_ik,

summed in C++ per wall particle over its fluid neighbours in a fixed order
(``System.reduce_wall_forces``), then per body over its particles in index order: bitwise the
same for any thread count. ``F = F_p + F_v``: ``F_p`` is the part of the pressure terms (and
artificial viscosity where on), ``F_v`` the rest (the viscous terms). Where a scheme's pressure
term is no pair force (edac-tv's pressure shifted by each particle's neighbour average, edac-c's
difference form p_j - p_i: both leave a uniform pressure unfelt, so their fluid-wall pairs do
not carry the pressure a wall holds), ``F_p`` comes from the symmetric form of the same pressures
instead (edac-tv: the unshifted inter-particle averaged form; edac-c: Monaghan's); edac-c's
viscous operator less the linear part of the velocity (which is the wall's shear) likewise gives
``F_v`` from Morris's form. The total is ``F_p + F_v``; the fluid's own equations are unchanged. The moment is
about the body's reference point (which moves with a moving body): M = sum_k (x_k - x_ref) x F_k.
The sample at a step holds the forces of that step's rate evaluation (the midpoint state of the
PEC schemes, the end of the step for TVF's kick-drift-kick); the sample at t = 0 those of the
initial evaluation.

>>> from edacsph.forces import Forces
>>> forces = Forces(every=10)                        # every named body
>>> sim = Simulation(scene, "edac", tf=1.0, output_dir="out", writers=[forces])
>>> sim.run()
>>> forces.table()["cylinder_fx"]                    # also out/forces.csv

``forces.csv`` has a column ``t``, then per body ``<body>_fx``, ``<body>_fy`` (``_fz``), the
pressure parts ``<body>_fpx``, ... and viscous parts ``<body>_fvx``, ..., the moment
``<body>_mz`` (3D: ``_mx``, ``_my``, ``_mz``) and, for a body with reference values (``ref_length``;
``ref_velocity``, else the scene's ``U``), the coefficients ``<body>_cd = fx / (rho0 U^2 L^(D-1)
/ 2)`` and ``<body>_cl`` (from fy). ``forces.h5`` holds the same columns (``docs/output.md``).
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .probes import SeriesWriter, read_probes

__all__ = ["Forces", "read_forces", "body_forces", "CSV_NAME", "H5_NAME", "FORCE_COLUMNS"]

CSV_NAME = "forces.csv"
H5_NAME = "forces.h5"

#: the wall columns the core fills (total, then the pressure part), by dimension
FORCE_COLUMNS = {2: ("fx", "fy", "fpx", "fpy"), 3: ("fx", "fy", "fz", "fpx", "fpy", "fpz")}


def body_forces(scene: Any, name: str) -> dict[str, Any]:
    """The force (total ``f``, pressure part ``fp``, viscous part ``fv``: D-vectors) and moment
    (``m``: a number in 2D, a 3-vector in 3D) on the named array ``name`` (a body, or ``wall``:
    the unnamed walls) from the wall columns of the last reduced evaluation."""
    dim = scene.dim
    view = scene.body(name)
    if "fx" not in view:
        raise ValueError("no wall forces were computed in this run (give it a Forces writer)")
    ax = "xyz"[:dim]
    f = np.array([np.sum(view[f"f{a}"]) for a in ax])
    fp = np.array([np.sum(view[f"fp{a}"]) for a in ax])
    fv = np.array([np.sum(view[f"f{a}"] - view[f"fp{a}"]) for a in ax])
    ref = _ref_point(scene, name)
    r = [view[a] - ref[k] for k, a in enumerate(ax)]
    F = [view[f"f{a}"] for a in ax]
    if dim == 2:
        m: Any = float(np.sum(r[0] * F[1] - r[1] * F[0]))
    else:
        m = np.array(
            [
                np.sum(r[1] * F[2] - r[2] * F[1]),
                np.sum(r[2] * F[0] - r[0] * F[2]),
                np.sum(r[0] * F[1] - r[1] * F[0]),
            ]
        )
    return dict(f=f, fp=fp, fv=fv, m=m)


def _ref_point(scene: Any, name: str) -> np.ndarray:
    b = scene.bodies.get(name)
    if b is None:  # the unnamed walls: about the origin
        return np.zeros(scene.dim)
    ref = np.asarray(b.ref_point, dtype=float)
    return ref + b.disp if b.disp is not None else ref


class Forces(SeriesWriter):
    """Forces and moments on named walls and bodies every ``every`` steps.

    Parameters
    ----------
    every : sample after every step whose count is a multiple of this (and at t = 0)
    bodies : names of the arrays (bodies, or ``wall`` for the unnamed walls); default every
        named body, or ``wall`` when the scene has none
    """

    CSV_NAME = CSV_NAME
    WHAT = "forces"

    #: the run keeps the fluid-wall contributions of the evaluations this writer samples
    needs_wall_forces = True

    def __init__(self, every: int = 10, bodies: Sequence[str] | str | None = None) -> None:
        if not isinstance(every, int) or isinstance(every, bool) or every < 1:
            raise ValueError(f"forces: every must be a positive integer, got {every!r}")
        if isinstance(bodies, str):
            bodies = [b.strip() for b in bodies.split(",") if b.strip()]
        if bodies is not None:
            bodies = list(dict.fromkeys(bodies))
            if not bodies or not all(isinstance(b, str) and b for b in bodies):
                raise ValueError(f"forces: bodies must be array names, got {bodies!r}")
        self.every = every
        self.bodies = bodies
        self.columns: list[str] = ["t"]
        self.rows: list[list[float]] = []
        self._csv: Path | None = None
        self._h5: Path | None = None
        self._attrs: dict[str, Any] = {}

    # -- the writer protocol (edacsph.writers) ---------------------------------------------------
    def attach(self, sim: Any) -> None:
        """Check the names against the scene; open ``forces.csv``."""
        sc = sim.scene
        names = self.bodies
        if names is None:
            names = list(sc.bodies) or (["wall"] if sc.n_static_walls() else [])
            if not names:
                raise ValueError("forces: the scene has no walls or bodies to take forces on")
        for n in names:
            if n != "wall" and n not in sc.bodies:
                known = ", ".join(["wall"] * bool(sc.n_static_walls()) + list(sc.bodies))
                raise ValueError(f"forces: no body named {n!r} in the scene (there are: {known})")
            if n == "wall" and not sc.n_static_walls():
                raise ValueError("forces: the scene has no unnamed walls ('wall')")
        self.names = names
        self._rho0 = float(sc.params["rho0"])
        self._coef: dict[str, float] = {}
        ax = "xyz"[: sc.dim]
        cols = ["t"]
        for n in names:
            cols += [f"{n}_f{a}" for a in ax] + [f"{n}_fp{a}" for a in ax]
            cols += [f"{n}_fv{a}" for a in ax]
            cols += [f"{n}_mz"] if sc.dim == 2 else [f"{n}_m{a}" for a in ax]
            b = sc.bodies.get(n)
            if b is not None and b.ref_length is not None:
                U = b.ref_velocity if b.ref_velocity is not None else float(sc.params["U"])
                self._coef[n] = 0.5 * self._rho0 * U * U * b.ref_length ** (sc.dim - 1)
                cols += [f"{n}_cd", f"{n}_cl"]
        self.columns = cols
        self._attrs = dict(
            bodies=names, every=self.every, case=sc.case, scheme=sim.scheme.name, dim=sc.dim
        )
        self.rows = []
        if sim.output_dir is not None:
            self._csv = Path(sim.output_dir) / CSV_NAME
            self._h5 = Path(sim.output_dir) / H5_NAME
            self._open_csv(sim)
        if sim.step_count == 0:
            self.sample(sim)

    def sample(self, sim: Any) -> None:
        """The forces of the last rate evaluation; one row appended (and written)."""
        self._append([float(sim.t)] + self.values(sim.scene))

    def flush(self, sim: Any) -> None:
        """Write ``forces.h5`` (the series so far) when the run has an output directory."""
        if self._h5 is None:
            return
        tmp = self._h5.with_name(f".{H5_NAME}.tmp-{os.getpid()}")
        import h5py

        with h5py.File(tmp, "w", libver=("v110", "latest")) as fh:
            for name, col in self.table().items():
                fh.create_dataset(name, data=col)
            fh.attrs["columns"] = json.dumps(self.columns)
            for k, v in self._attrs.items():
                fh.attrs[k] = json.dumps(v) if isinstance(v, (list, dict)) else v
        os.replace(tmp, self._h5)

    # -- values -------------------------------------------------------------------------------
    def values(self, scene: Any) -> list[float]:
        out: list[float] = []
        for n in self.names:
            r = body_forces(scene, n)
            out += [float(v) for v in r["f"]] + [float(v) for v in r["fp"]]
            out += [float(v) for v in r["fv"]]
            out += [float(r["m"])] if scene.dim == 2 else [float(v) for v in r["m"]]
            if n in self._coef:
                out += [float(r["f"][0]) / self._coef[n], float(r["f"][1]) / self._coef[n]]
        return out


def read_forces(path: str | os.PathLike) -> dict[str, np.ndarray]:
    """A ``forces.csv`` (or the run directory holding one) as {column: array}."""
    p = Path(path)
    if p.is_dir():
        p = p / CSV_NAME
    if not p.exists():
        raise ValueError(f"{p}: no such forces file")
    return read_probes(p, "forces")
