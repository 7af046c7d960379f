"""The catalogue of bad input: each entry is a call that must fail with a clear message.

Used by unit/test_errors_catalogue.py (each entry is a test) and by docs/make_errors_md.py (which
writes docs/errors.md with the message each entry actually gets).
"""

from __future__ import annotations

import errno
import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

import edacsph
from edacsph import Kernel, ParticleArray, Scene, cases, find_pairs


@dataclass
class Entry:
    id: str
    area: str
    what: str
    call: Callable[[Any], Any]  # receives a tmp directory (pathlib.Path)
    exc: type
    match: str


P2 = np.array([[0.2, 0.2], [0.4, 0.4]])


def _tg(nx=10, **kw):
    return cases.get("taylor_green").make(nx=nx, **kw)


def _channel():
    return cases.get("poiseuille").make(nx=10, layers=3)


def _scene(**over):
    args = dict(
        case="custom",
        dim=2,
        lo=[0, 0],
        hi=[1, 1],
        periodic=[True, True],
        dx=0.1,
        fluid=ParticleArray("fluid", x=[0.5], y=[0.5], m=1.0, rho=1.0),
        params=dict(rho0=1.0, nu=0.01, U=1.0),
    )
    args.update(over)
    return Scene(**args)


def _tank():
    return cases.get("hydrostatic_tank").make(nx=10)


def _block():
    return ParticleArray("box", x=[0.45, 0.55], y=[0.7, 0.7], m=0.01, rho=1.0)


def _tank_body(name, arr, **kw):
    scene = _tank()
    scene.add_body(name, arr, **kw)
    return scene


def _restart_without_motion(tmp):
    scene = _tank_body("box", _block(), motion=edacsph.Motion(lambda t: (0.0, 0.01 * t)))
    sim = edacsph.Simulation(scene, "edac", tf=0.1, max_steps=2, output_dir=tmp / "run")
    sim.run()
    return edacsph.Simulation.restart(sim.info.checkpoints[-1], tf=0.1)


def _scene3(**over):
    args = dict(
        case="custom",
        dim=3,
        lo=[0, 0, 0],
        hi=[1, 1, 1],
        periodic=[True, True, True],
        dx=0.1,
        fluid=ParticleArray("fluid", dim=3, x=[0.5], y=[0.5], z=[0.5], m=1.0, rho=1.0),
        params=dict(rho0=1.0, nu=0.01, U=1.0),
    )
    args.update(over)
    return Scene(**args)


def _probes(points, **kw):
    from edacsph.probes import Probes

    return Probes(points, **kw)


def _with(scene_fn, mutate):
    s = scene_fn()
    mutate(s)
    return s


def _sim(scene_fn=_tg, scheme="edac-tv", **kw):
    kw.setdefault("tf", 1.0)
    return lambda tmp: edacsph.Simulation(scene_fn(), scheme, **kw)


def _thrown_up(u=0.0, v=12.0, headroom=0.5):
    """The coarse dam break's column thrown with velocity (u, v) under that headroom."""
    dam = cases.get("dam_break")
    scene = dam.make(nx=10, headroom=headroom)
    scene.fluid["u"][:] = u
    scene.fluid["v"][:] = v
    return edacsph.Simulation(scene, "edac", tf=1.0, **dam.scheme_options("edac"))


def _full_disk(tmp):
    import edacsph.io.hdf5 as h

    def boom(*a, **k):
        raise OSError(errno.ENOSPC, "No space left on device")

    sim = edacsph.Simulation(_tg(), "edac-tv", tf=1.0, output_dir=tmp)
    real = h.h5py.File
    h.h5py.File = boom
    try:
        sim.write()
    finally:
        h.h5py.File = real


def _restart_from(content: bytes | None, make_h5=None):
    def call(tmp):
        p = tmp / "snap.h5"
        if make_h5 is not None:
            import h5py

            with h5py.File(p, "w") as f:
                make_h5(f)
        else:
            p.write_bytes(content)
        edacsph.Simulation.restart(p, tf=1.0)

    return call


def _truncated(tmp):
    d = tmp / "run"
    edacsph.Simulation(_tg(), "edac-tv", tf=1e-3, output_dir=d).run()
    snap = sorted((d / "checkpoints").glob("*.h5"))[-1]
    bad = tmp / "trunc.h5"
    bad.write_bytes(snap.read_bytes()[:1500])
    edacsph.Simulation.restart(bad, tf=1.0)


def _old_version(tmp):
    import h5py

    d = tmp / "run"
    edacsph.Simulation(_tg(), "edac-tv", tf=1e-3, output_dir=d).run()
    snap = sorted((d / "checkpoints").glob("*.h5"))[-1]
    with h5py.File(snap, "r+") as f:
        f.attrs["format_version"] = 99
    edacsph.Simulation.restart(snap, tf=1.0)


def _edited_numerics(tmp):
    import json

    import h5py

    d = tmp / "run"
    edacsph.Simulation(_tg(), "edac-tv", tf=1e-3, output_dir=d).run()
    snap = sorted((d / "checkpoints").glob("*.h5"))[-1]
    with h5py.File(snap, "r+") as f:
        numerics = json.loads(f.attrs["numerics"])
        numerics["h"] *= 1.5
        f.attrs["numerics"] = json.dumps(numerics)
    edacsph.Simulation.restart(snap, tf=1.0)


def _ob():
    from edacsph import open_boundary

    return open_boundary


def _open_sim(zones, scheme="edac-tv"):
    ob = _ob()
    scene = ob.open_channel(nx=8, length=1.0)
    if zones is not None:
        scene.open_boundaries = zones(ob)
    return edacsph.Simulation(scene, scheme, tf=0.1)


def _fluid_in_wall():
    s = _channel()
    s.fluid.y[0] = s.wall.y[0] + 0.1 * s.dx
    s.fluid.x[0] = s.wall.x[0]
    return s


def _resized(tmp):
    scene = _channel()
    sim = edacsph.Simulation(scene, "edac", tf=0.01)
    scene.wall.resize(len(scene.wall) - 5)
    sim.run()


def _stale_stage(tmp):
    scene = _channel()
    sim = edacsph.Simulation(scene, "edac", tf=0.01)
    scene.fluid.resize(len(scene.fluid) - 5)
    sim.scheme.evaluate(sim.system, sim.t)  # a stage called past Simulation.run's checks


def _replaced(tmp):
    scene = _tg()
    sim = edacsph.Simulation(scene, "edac-tv", tf=0.01)
    scene.fluid = _tg().fluid
    sim.run()


def _busy(tmp):
    import threading
    import time

    sim = edacsph.Simulation(_tg(nx=30), "edac-tv", tf=1e9, max_steps=300)
    worker = threading.Thread(target=sim.run)
    worker.start()
    try:
        while sim.step_count == 0 and worker.is_alive():
            time.sleep(0.001)
        sim.run()
    finally:
        worker.join()


def _empty_fluid():
    s = _tg()
    s.fluid.resize(0)
    return s


def _unwritable(tmp):
    blocker = tmp / "file"
    blocker.write_text("x")
    edacsph.Simulation(_tg(), "edac-tv", tf=1.0, output_dir=blocker / "sub")


def _snapshot(tmp, checkpoint=True):
    """A real checkpoint (Taylor-Green, nx = 10, step 2) in tmp/run/checkpoints, or with
    ``checkpoint=False`` the output snapshot of that step in tmp/run (what plots read)."""
    d = tmp / "run"
    if not d.exists():
        edacsph.Simulation(_tg(), "edac-tv", tf=1e3, max_steps=2, pfreq=2, output_dir=d).run()
    return sorted((d / "checkpoints" if checkpoint else d).glob("*_000002.h5"))[-1]


def _output_snapshot(tmp):
    """A restart from an output snapshot (for viewing), whose run left a checkpoint."""
    edacsph.Simulation.restart(_snapshot(tmp, checkpoint=False), tf=1.0)


def _json_edit(attr, **change):
    """Edit the JSON object in root attribute ``attr`` (a value None removes the key; a
    ``_whole`` value replaces the object)."""

    def edit(f):
        import json

        if "_whole" in change:
            f.attrs[attr] = json.dumps(change["_whole"])
            return
        obj = json.loads(f.attrs[attr])
        for k, v in change.items():
            if v is None:
                obj.pop(k, None)
            else:
                obj[k] = v
        f.attrs[attr] = json.dumps(obj)

    return edit


def _params_edit(**change):
    return _json_edit("params", **change)


def _attr_edit(**change):
    def edit(f):
        for k, v in change.items():
            f.attrs[k] = v

    return edit


def _replace(path, make):
    """Replace dataset ``path`` by make(group, name)."""

    def edit(f):
        group, name = path.rsplit("/", 1)
        del f[path]
        make(f[group], name)

    return edit


def _huge(f):
    """Every fluid dataset declares 10^9 values and stores none (a file of a few kB)."""
    g = f["fluid"]
    for name in list(g):
        del g[name]
        g.create_dataset(name, shape=(10**9,), dtype="f8", chunks=(1 << 16,), compression="gzip")


def _flip_chunk(f):
    """Flip one bit in the middle of the compressed data of fluid/u."""
    info = f["fluid/u"].id.get_chunk_info(0)
    offset = info.byte_offset + info.size // 2
    name = f.filename
    f.flush()
    with open(name, "r+b") as raw:
        raw.seek(offset)
        b = raw.read(1)[0]
        raw.seek(offset)
        raw.write(bytes([b ^ 0x10]))


def _bad_file(edit, then="restart"):
    """A real checkpoint and output snapshot, each edited by ``edit(h5py.File)``, then the
    checkpoint restarted from or the output snapshots plotted."""

    def call(tmp):
        import h5py

        snap = _snapshot(tmp)
        for p in (snap, _snapshot(tmp, checkpoint=False)):
            with h5py.File(p, "r+") as f:
                edit(f)
        if then == "restart":
            edacsph.Simulation.restart(snap, tf=1.0, output_dir=tmp / "out")
        else:
            from edacsph.analysis.plots import plot_run

            plot_run(snap.parent.parent)

    return call


def _other_run(tmp):
    """A second run into a directory holding another run's snapshots."""
    d = tmp / "run"
    edacsph.Simulation(_tg(), "edac-tv", tf=1e3, max_steps=1, output_dir=d).run()
    edacsph.Simulation(_tg(), "edac-tv", tf=1e3, max_steps=1, output_dir=d)


def _locked(tmp):
    """A directory another process has locked (a lock held through a separate descriptor)."""
    import fcntl

    d = tmp / "run"
    d.mkdir()
    with open(d / ".edacsph.lock", "w") as fh:
        fcntl.flock(fh.fileno(), fcntl.LOCK_EX)
        fh.write("4242\n")
        fh.flush()
        edacsph.Simulation(_tg(), "edac-tv", tf=1e3, output_dir=d)


E = Entry
CATALOGUE: list[Entry] = [
    # --- neighbour search ---------------------------------------------------------------
    E(
        "pairs-shape",
        "find_pairs",
        "points of shape (N, 4)",
        lambda t: find_pairs(np.zeros((3, 4)), 0.1),
        ValueError,
        r"shape \(N, 2\) or \(N, 3\)",
    ),
    E(
        "pairs-1d",
        "find_pairs",
        "points a 1-D array",
        lambda t: find_pairs(np.zeros(5), 0.1),
        ValueError,
        "shape",
    ),
    E(
        "pairs-complex",
        "find_pairs",
        "complex points",
        lambda t: find_pairs(np.zeros((3, 2), complex), 0.1),
        ValueError,
        "dtype complex",
    ),
    E(
        "pairs-str",
        "find_pairs",
        "string points",
        lambda t: find_pairs(np.array([["a", "b"]]), 0.1),
        ValueError,
        "real numbers",
    ),
    E(
        "pairs-nan",
        "find_pairs",
        "a NaN coordinate",
        lambda t: find_pairs(np.array([[0.0, np.nan]]), 0.1),
        ValueError,
        r"row 0, axis y",
    ),
    E(
        "pairs-inf",
        "find_pairs",
        "an infinite coordinate",
        lambda t: find_pairs(np.array([[0, 0], [np.inf, 0]]), 0.1),
        ValueError,
        r"row 1, axis x",
    ),
    E(
        "pairs-r0",
        "find_pairs",
        "radius 0",
        lambda t: find_pairs(P2, 0.0),
        ValueError,
        "radius must be a positive",
    ),
    E(
        "pairs-rneg",
        "find_pairs",
        "negative radius",
        lambda t: find_pairs(P2, -1),
        ValueError,
        "radius must be a positive",
    ),
    E(
        "pairs-rnan",
        "find_pairs",
        "NaN radius",
        lambda t: find_pairs(P2, float("nan")),
        ValueError,
        "radius must be a positive",
    ),
    E(
        "pairs-rstr",
        "find_pairs",
        "radius not a number",
        lambda t: find_pairs(P2, "big"),
        ValueError,
        "radius must be a number",
    ),
    E(
        "pairs-outside",
        "find_pairs",
        "a point outside a non-periodic box",
        lambda t: find_pairs(np.array([[0.5, 1.5]]), 0.1, [0, 0], [1, 1]),
        ValueError,
        "point 0 lies outside the box along axis y",
    ),
    E(
        "pairs-lohi",
        "find_pairs",
        "lo >= hi",
        lambda t: find_pairs(P2, 0.1, [0, 1], [1, 1]),
        ValueError,
        "lo must be less than hi along axis y",
    ),
    E(
        "pairs-lolen",
        "find_pairs",
        "lo with the wrong length",
        lambda t: find_pairs(P2, 0.1, [0, 0, 0], [1, 1]),
        ValueError,
        "lo must have 2 entries",
    ),
    E(
        "pairs-onlylo",
        "find_pairs",
        "lo without hi",
        lambda t: find_pairs(P2, 0.1, lo=[0, 0]),
        ValueError,
        "both lo and hi",
    ),
    E(
        "pairs-perbox",
        "find_pairs",
        "periodic axes without a box",
        lambda t: find_pairs(P2, 0.1, periodic=[True, True]),
        ValueError,
        "periodic axes need the box",
    ),
    E(
        "pairs-perlen",
        "find_pairs",
        "periodic with the wrong length",
        lambda t: find_pairs(P2, 0.1, [0, 0], [1, 1], [True]),
        ValueError,
        "expected 2 entries",
    ),
    E(
        "pairs-perbool",
        "find_pairs",
        "periodic entries not bools",
        lambda t: find_pairs(P2, 0.1, [0, 0], [1, 1], [1, 0]),
        ValueError,
        r"periodic\[0\] \(axis x\)",
    ),
    E(
        "pairs-perradius",
        "find_pairs",
        "radius above half a periodic box length",
        lambda t: find_pairs(P2, 0.3, [0, 0], [1, 0.5], [False, True]),
        ValueError,
        "too large for the periodic axis y",
    ),
    # --- kernels ------------------------------------------------------------------------
    E(
        "kernel-name",
        "Kernel",
        "unknown kernel name",
        lambda t: Kernel("gauss"),
        ValueError,
        "unknown kernel 'gauss'",
    ),
    E(
        "kernel-dim",
        "Kernel",
        "dimension 1",
        lambda t: Kernel("cubic", 1),
        ValueError,
        "dim must be 2 or 3",
    ),
    E(
        "kernel-h0",
        "Kernel",
        "h = 0",
        lambda t: Kernel("cubic").value(np.array([0.1]), 0.0),
        ValueError,
        "h must be a positive",
    ),
    E(
        "kernel-hnan",
        "Kernel",
        "h NaN",
        lambda t: Kernel("cubic").value(np.array([0.1]), float("nan")),
        ValueError,
        "h must be a positive",
    ),
    E(
        "kernel-rneg",
        "Kernel",
        "negative distance",
        lambda t: Kernel("cubic").value(np.array([-0.1]), 1.0),
        ValueError,
        "non-negative",
    ),
    E(
        "kernel-gshape",
        "Kernel",
        "gradient of (N, 3) separations in 2D",
        lambda t: Kernel("cubic").gradient(np.zeros((4, 3)), 1.0),
        ValueError,
        r"shape \(N, 2\)",
    ),
    # --- particle arrays ----------------------------------------------------------------
    E(
        "pa-dim",
        "ParticleArray",
        "dimension 4",
        lambda t: ParticleArray("f", dim=4),
        ValueError,
        "dim must be 2 or 3",
    ),
    E(
        "pa-name",
        "ParticleArray",
        "empty name",
        lambda t: ParticleArray(""),
        ValueError,
        "non-empty string",
    ),
    E(
        "pa-len",
        "ParticleArray",
        "properties of different lengths",
        lambda t: ParticleArray("f", x=[0, 1, 2], m=[1, 2]),
        ValueError,
        "property 'm' has 2 values, expected 3",
    ),
    E(
        "pa-setlen",
        "ParticleArray",
        "assigning the wrong number of values",
        lambda t: setattr(ParticleArray("f", n=3), "u", [1.0, 2.0]),
        ValueError,
        "expected 3 values",
    ),
    E(
        "pa-setnan",
        "ParticleArray",
        "assigning NaN",
        lambda t: setattr(ParticleArray("f", n=2), "u", [1.0, np.nan]),
        ValueError,
        "must be finite",
    ),
    E(
        "pa-unknown",
        "ParticleArray",
        "an unknown property",
        lambda t: ParticleArray("f", n=2)["q"],
        KeyError,
        "no property 'q'",
    ),
    E(
        "pa-propname",
        "ParticleArray",
        "a property name that is not an identifier",
        lambda t: ParticleArray("f", n=2).add_property("1x"),
        ValueError,
        "identifier",
    ),
    E(
        "pa-resize",
        "ParticleArray",
        "negative size",
        lambda t: ParticleArray("f", n=2).resize(-1),
        ValueError,
        "non-negative integer",
    ),
    E(
        "pa-perm",
        "ParticleArray",
        "permutation with repeats",
        lambda t: ParticleArray("f", n=3).permute([0, 0, 1]),
        ValueError,
        "not a permutation",
    ),
    E(
        "pa-builtin",
        "ParticleArray",
        "removing a position",
        lambda t: ParticleArray("f", n=3).remove_property("x"),
        ValueError,
        "built-in",
    ),
    # --- scenes ---------------------------------------------------------------------------
    E(
        "scene-dim",
        "Scene",
        "dimension 5",
        lambda t: _scene(dim=5),
        ValueError,
        "dim must be 2 or 3",
    ),
    E(
        "scene-rho0",
        "Scene",
        "params without rho0",
        lambda t: _scene(params=dict(nu=0.1, U=1.0)),
        ValueError,
        "missing 'rho0'",
    ),
    E(
        "scene-nu",
        "Scene",
        "negative viscosity",
        lambda t: _scene(params=dict(rho0=1.0, nu=-1.0, U=1.0)),
        ValueError,
        "nu must be a non-negative",
    ),
    E(
        "scene-rho0neg",
        "Scene",
        "rho0 = 0",
        lambda t: _scene(params=dict(rho0=0.0, nu=0.0, U=1.0)),
        ValueError,
        "rho0 must be a positive",
    ),
    E(
        "scene-g",
        "Scene",
        "g with 3 components in 2D",
        lambda t: _scene(params=dict(rho0=1.0, nu=0.0, U=1.0, g=[0, 0, -1])),
        ValueError,
        "g must be a finite vector of 2",
    ),
    E("scene-dx", "Scene", "dx = 0", lambda t: _scene(dx=0.0), ValueError, "dx must be a positive"),
    E(
        "scene-box",
        "Scene",
        "box with lo >= hi",
        lambda t: _scene(hi=[1, 0]),
        ValueError,
        "lo must be less than hi along axis y",
    ),
    E(
        "scene-arrdim",
        "Scene",
        "a 3D array in a 2D scene",
        lambda t: _scene(fluid=ParticleArray("fluid", dim=3, n=1)),
        ValueError,
        "is 3D in a 2D scene",
    ),
    E(
        "scene-box-3d",
        "Scene",
        "a 3D scene with a 2D box",
        lambda t: _scene3(lo=[0, 0], hi=[1, 1]),
        ValueError,
        r"scene box: lo must have 3 entries, got shape \(2,\)",
    ),
    E(
        "scene-box-3d-z",
        "Scene",
        "a 3D box with lo >= hi along z",
        lambda t: _scene3(lo=[0, 0, 1], hi=[1, 1, 1]),
        ValueError,
        "lo must be less than hi along axis z",
    ),
    E(
        "scene-periodic-3d",
        "Scene",
        "two periodic flags in 3D",
        lambda t: _scene3(periodic=[True, True]),
        ValueError,
        r"periodic: expected 3 entries \(one per axis\), got 2",
    ),
    E(
        "scene-periodic-3d-type",
        "Scene",
        "a periodic flag that is not a bool",
        lambda t: _scene3(periodic=[True, True, 1]),
        ValueError,
        r"periodic\[2\] \(axis z\): expected a bool",
    ),
    E(
        "scene-g-3d",
        "Scene",
        "g with 2 components in 3D",
        lambda t: _scene3(params=dict(rho0=1.0, nu=0.0, U=1.0, g=[0, -1])),
        ValueError,
        "g must be a finite vector of 3",
    ),
    E(
        "run-periodic-3d-short",
        "Simulation",
        "a periodic z too short for the kernel",
        lambda t: edacsph.Simulation(_tg(nx=4, dim=3), "edac", tf=0.1, hdx=1.3),
        ValueError,
        "too large for the periodic axis",
    ),
    E(
        "run-outside-3d",
        "Simulation",
        "a 3D particle outside the box along z",
        lambda t: edacsph.Simulation(
            _scene3(
                fluid=ParticleArray("fluid", dim=3, x=[0.5], y=[0.5], z=[1.5], m=1, rho=1),
                periodic=[True, True, False],
            ),
            "edac",
            tf=0.1,
        ),
        ValueError,
        "outside the domain along z",
    ),
    # --- probes -----------------------------------------------------------------------------
    E(
        "probe-outside",
        "Probes",
        "a probe outside a 3D box",
        lambda t: edacsph.Simulation(
            _tg(nx=8, dim=3), "edac", tf=0.1, probes=_probes({"A": (0.5, 0.5, 2.0)})
        ),
        ValueError,
        "probe A: z = 2 is outside the domain",
    ),
    E(
        "probe-dim",
        "Probes",
        "a 2D probe in a 3D scene",
        lambda t: edacsph.Simulation(
            _tg(nx=8, dim=3), "edac", tf=0.1, probes=_probes({"A": (0.5, 0.5)})
        ),
        ValueError,
        "probe A: 2 coordinates in a 3D scene",
    ),
    E(
        "probe-field",
        "Probes",
        "a field the fluid does not have",
        lambda t: edacsph.Simulation(
            _tg(nx=8), "edac", tf=0.1, probes=_probes({"A": (0.5, 0.5)}, fields="q")
        ),
        ValueError,
        "the fluid has no property 'q'",
    ),
    E(
        "probe-position",
        "Probes",
        "a probe with one coordinate",
        lambda t: _probes({"A": (0.5,)}),
        ValueError,
        "probe A: position must be 2 or 3 finite numbers",
    ),
    E(
        "probe-every",
        "Probes",
        "every = 0",
        lambda t: _probes({"A": (0.5, 0.5)}, every=0),
        ValueError,
        "every must be a positive integer",
    ),
    # --- named bodies, forces, motion ---------------------------------------------------------
    E(
        "body-duplicate",
        "bodies",
        "two bodies of one name",
        lambda t: _tank_body("box", _block()).add_body("box", _block()),
        ValueError,
        "body name 'box' is already used in this scene",
    ),
    E(
        "body-reserved",
        "bodies",
        "a body named wall",
        lambda t: _tank().add_body("wall", _block()),
        ValueError,
        "body name 'wall' is reserved",
    ),
    E(
        "body-name",
        "bodies",
        "a body name that is not a word",
        lambda t: _tank().add_body("my box", _block()),
        ValueError,
        "body name 'my box' must be a word",
    ),
    E(
        "body-unknown",
        "bodies",
        "a body the scene does not have",
        lambda t: _tank_body("box", _block()).body("paddle"),
        ValueError,
        re.escape("no body named 'paddle' in this scene (its bodies: box)"),
    ),
    E(
        "body-no-mass",
        "bodies",
        "a body array without m",
        lambda t: _tank().add_body("box", ParticleArray("box", x=[0.5], y=[0.7], rho=1.0)),
        ValueError,
        "body box: the array must set property 'm'",
    ),
    E(
        "forces-unknown-body",
        "bodies",
        "forces on a body the scene does not have",
        lambda t: edacsph.Simulation(
            _tank_body("box", _block()), "edac", tf=0.1, writers=[edacsph.Forces(bodies="lid")]
        ),
        ValueError,
        re.escape("forces: no body named 'lid' in the scene (there are: wall, box)"),
    ),
    E(
        "motion-shape",
        "bodies",
        "a translation(t) returning one number in 2D",
        lambda t: edacsph.Simulation(
            _tank_body("box", _block(), motion=edacsph.Motion(lambda t: 0.1)), "edac", tf=0.1
        ),
        ValueError,
        re.escape("body box: translation(0) must return 2 finite numbers, got 0.1"),
    ),
    E(
        "motion-angle",
        "bodies",
        "a rotation(t) returning a vector",
        lambda t: edacsph.Simulation(
            _tank_body("box", _block(), motion=edacsph.Motion(rotation=lambda t: (t, t))),
            "edac",
            tf=0.1,
        ),
        ValueError,
        re.escape("body box: rotation(0) must return one finite number (an angle), got (0.0, 0.0)"),
    ),
    E(
        "free-body-mass",
        "bodies",
        "a free body of zero mass",
        lambda t: edacsph.FreeBody(mass=0.0),
        ValueError,
        "FreeBody: mass must be a positive finite number, got 0.0",
    ),
    E(
        "free-body-dofs",
        "bodies",
        "a free body along an axis that is not x, y or z",
        lambda t: edacsph.FreeBody(mass=1.0, dofs="r"),
        ValueError,
        "FreeBody: dofs must be axes among x, y, z",
    ),
    E(
        "body-left-domain",
        "bodies",
        "a prescribed motion that carries the body out of the box",
        lambda t: edacsph.Simulation(
            _tank_body("box", _block(), motion=edacsph.Motion(lambda t: (0.0, 2.5 * t))),
            "edac",
            tf=0.5,
        ).run(),
        edacsph.BlowUpError,
        "body box left the domain at t = ",
    ),
    E(
        "restart-motion",
        "bodies",
        "a restart of a prescribed body without its motion",
        lambda t: _restart_without_motion(t),
        ValueError,
        re.escape("pass motions={'box': Motion(...)} to Simulation.restart"),
    ),
    E(
        "case-duct-2d",
        "cases",
        "a 2D duct (the case is 3D only)",
        lambda t: cases.get("duct").make(nx=8, dim=2),
        ValueError,
        "case 'duct' is 3D only",
    ),
    # --- runs -------------------------------------------------------------------------------
    E("run-tf", "Simulation", "negative final time", _sim(tf=-1.0), ValueError, "tf must be"),
    E("run-dt0", "Simulation", "dt = 0", _sim(dt=0.0), ValueError, "dt must be a positive"),
    E(
        "run-dtneg",
        "Simulation",
        "negative dt",
        _sim(dt=-1e-3),
        ValueError,
        "dt must be a positive",
    ),
    E(
        "run-pfreq",
        "Simulation",
        "pfreq = 0",
        _sim(pfreq=0),
        ValueError,
        "pfreq must be a positive",
    ),
    E(
        "run-checkpoint-every",
        "Simulation",
        "checkpoint_every = -1",
        _sim(checkpoint_every=-1),
        ValueError,
        "checkpoint_every must be a non-negative integer",
    ),
    E(
        "run-skin",
        "Simulation",
        "skin = -0.1 (a fraction of h)",
        _sim(skin=-0.1),
        ValueError,
        "skin must be a non-negative number",
    ),
    E(
        "run-skin-periodic",
        "Simulation",
        "a skin that does not fit a small periodic box",
        _sim(scene_fn=lambda: _tg(nx=6), skin=0.2),
        ValueError,
        "more than half a periodic axis",
    ),
    E(
        "run-adaptive-dt",
        "Simulation",
        "adaptive_dt = 'yes'",
        _sim(adaptive_dt="yes"),
        ValueError,
        "adaptive_dt must be True or False",
    ),
    E(
        "run-escaped",
        "Simulation",
        "escaped = 'drop'",
        _sim(escaped="drop"),
        ValueError,
        "escaped must be one of stop, remove",
    ),
    E(
        "run-escaped-confined",
        "Simulation",
        "escaped = 'remove' on a scene without a free surface",
        _sim(scene_fn=lambda: _tg(nx=8), escaped="remove"),
        ValueError,
        "has no free surface",
    ),
    E(
        "run-splash-top",
        "Simulation",
        "a free surface's fluid thrown out through the top of the box",
        lambda t: _thrown_up().run(),
        edacsph.BlowUpError,
        "a splash left the domain above its walls \\(through the top\\)",
    ),
    E(
        "run-splash-side",
        "Simulation",
        "a free surface's fluid thrown sideways over the walls and out of the box",
        lambda t: _thrown_up(u=6.0, v=10.0, headroom=12.0).run(),
        edacsph.BlowUpError,
        "a splash left the domain above its walls \\(along x\\)",
    ),
    E(
        "run-maxsteps",
        "Simulation",
        "negative max_steps",
        _sim(max_steps=-1),
        ValueError,
        "max_steps",
    ),
    E(
        "run-threads",
        "Simulation",
        "threads = 0",
        _sim(threads=0),
        ValueError,
        "threads must be a positive",
    ),
    E(
        "run-scheme",
        "Simulation",
        "unknown scheme",
        _sim(scheme="sph"),
        ValueError,
        "unknown scheme 'sph'",
    ),
    E(
        "run-form",
        "Simulation",
        "unknown EDAC form",
        _sim(scheme="edac", form="paper"),
        ValueError,
        "unknown EDAC form",
    ),
    E(
        "run-pressure-diffusivity",
        "Simulation",
        "unknown EDAC pressure diffusivity",
        _sim(scheme="edac", pressure_diffusivity="kinematic"),
        ValueError,
        "pressure_diffusivity.*'kinematic'; choose one of alpha, nu",
    ),
    E(
        "run-alpha",
        "Simulation",
        "negative EDAC alpha",
        _sim(scheme="edac", alpha=-1.0),
        ValueError,
        "alpha",
    ),
    E(
        "run-av-alpha",
        "Simulation",
        "negative EDAC artificial viscosity",
        _sim(scheme="edac", av_alpha=-0.1),
        ValueError,
        "av_alpha must be a non-negative",
    ),
    E(
        "run-wall-mirror",
        "Simulation",
        "a mirror coefficient of the wall velocity above 1",
        _sim(scheme="edac", wall_mirror=1.5),
        ValueError,
        "wall_mirror must be a finite number in",
    ),
    E(
        "run-wall-impedance",
        "Simulation",
        "a negative acoustic wall impedance",
        _sim(scheme="edac", wall_impedance=-1.0),
        ValueError,
        "wall_impedance must be a non-negative",
    ),
    E(
        "run-alias-twice",
        "Simulation",
        "an option under its old and its new name",
        _sim(scheme="edac", alpha=0.3, edac_alpha=0.4),
        ValueError,
        "option 'edac_alpha' given twice",
    ),
    E(
        "run-bool-option",
        "Simulation",
        "a word for a True/False option",
        _sim(scheme="wcsph", viscosity="no"),
        ValueError,
        "viscosity must be True or False",
    ),
    E(
        "run-gamma",
        "Simulation",
        "a Tait exponent below 1",
        _sim(scheme="wcsph", gamma=0.5),
        ValueError,
        r"gamma \(Tait exponent\) must be a finite number >= 1",
    ),
    E(
        "run-other-scheme-option",
        "Simulation",
        "an option of another scheme",
        _sim(scheme="tvf", alpha=0.5),
        ValueError,
        "scheme 'tvf': unexpected keyword argument 'alpha'",
    ),
    E(
        "run-scheme-object-options",
        "Simulation",
        "options beside a scheme object",
        lambda t: edacsph.Simulation(_tg(), edacsph.schemes.EDAC(), tf=1.0, alpha=1.0),
        ValueError,
        "given with a 'edac' scheme object",
    ),
    E("run-hdx", "Simulation", "h/dx = 0", _sim(hdx=0.0), ValueError, "hdx"),
    E(
        "run-edac-c-free-surface",
        "Simulation",
        "edac-c on a free-surface case",
        lambda t: edacsph.Simulation(cases.get("dam_break").make(nx=8), "edac-c", tf=0.1),
        ValueError,
        "scheme 'edac-c' cannot run case 'dam_break': it has a free surface",
    ),
    E(
        "run-edac-c-shift-limit",
        "Simulation",
        "a shift limit of 0",
        _sim(scheme="edac-c", shift_limit=0.0),
        ValueError,
        "shift_limit must be a positive",
    ),
    E(
        "run-c0",
        "Simulation",
        "negative sound speed",
        _sim(c0=-10.0),
        ValueError,
        "c0 must be a positive",
    ),
    E("run-eta", "Simulation", "eta = 0", _sim(eta=0.0), ValueError, "eta"),
    E(
        "run-option",
        "Simulation",
        "an option the scheme does not have",
        _sim(colour="red"),
        ValueError,
        "unexpected keyword argument 'colour'",
    ),
    E(
        "run-nan",
        "Simulation",
        "a NaN velocity at the start",
        _sim(lambda: _with(_tg, lambda s: s.fluid.u.__setitem__(3, np.nan))),
        ValueError,
        "fluid particle 3: property 'u' is nan",
    ),
    E(
        "run-outside",
        "Simulation",
        "a fluid particle outside the domain",
        _sim(lambda: _with(_channel, lambda s: s.fluid.y.__setitem__(5, 5.0)), scheme="edac"),
        ValueError,
        "fluid particle 5 lies outside the domain along y",
    ),
    E(
        "run-inwall",
        "Simulation",
        "a fluid particle inside a wall",
        _sim(_fluid_in_wall, scheme="edac"),
        ValueError,
        "fluid particle 0 .* is inside the wall",
    ),
    E(
        "run-m0",
        "Simulation",
        "zero mass",
        _sim(lambda: _with(_channel, lambda s: s.fluid.m.__setitem__(2, 0.0)), scheme="edac"),
        ValueError,
        "m must be positive",
    ),
    E(
        "run-rhoneg",
        "Simulation",
        "negative density",
        _sim(lambda: _with(_channel, lambda s: s.wall.rho.__setitem__(1, -1.0)), scheme="edac"),
        ValueError,
        "wall particle 1: rho must be positive",
    ),
    E(
        "run-periodic",
        "Simulation",
        "a periodic box too small for the kernel support",
        _sim(lambda: _tg(nx=4), scheme="edac"),
        ValueError,
        "too large for the periodic axis x",
    ),
    E(
        "run-mach",
        "Simulation",
        "a sound speed too small for the flow (Mach 0.5)",
        _sim(c0=2.0),
        ValueError,
        r"Mach = 0.5 > 0.3",
    ),
    E(
        "run-mach-wall",
        "Simulation",
        "a wall moving at 4 U (Mach 0.4 at c0 = 10 U)",
        _sim(
            lambda: _with(_channel, lambda s: s.wall.u.__setitem__(0, 4.0 * s.params["U"])),
            scheme="edac",
        ),
        ValueError,
        r"too small for the flow speed .*: Mach = 0.4 > 0.3",
    ),
    E(
        "run-empty",
        "Simulation",
        "a fluid array with no particles",
        _sim(_empty_fluid),
        ValueError,
        "has no particles: nothing to run",
    ),
    E(
        "run-resized",
        "Simulation.run",
        "a wall array resized after the Simulation was built",
        _resized,
        ValueError,
        "the wall array was resized from",
    ),
    E(
        "stage-stale-lists",
        "System stages",
        "a stage called on the core's System after the fluid array was resized",
        _stale_stage,
        ValueError,
        "neighbour lists are stale: built for .* fluid and .* wall particles",
    ),
    E(
        "run-replaced",
        "Simulation.run",
        "the scene's fluid array replaced after the Simulation was built",
        _replaced,
        ValueError,
        "fluid array was replaced",
    ),
    E(
        "run-busy",
        "Simulation.run",
        "run() called while the same Simulation runs in another thread",
        _busy,
        RuntimeError,
        "already running in another thread",
    ),
    E(
        "run-unwritable",
        "Simulation",
        "an unwritable output directory",
        _unwritable,
        ValueError,
        "not writable",
    ),
    E(
        "run-diskfull",
        "Simulation",
        "a full disk while writing a snapshot",
        _full_disk,
        edacsph.OutputError,
        "No space left on device",
    ),
    E(
        "restart-garbage",
        "Simulation.restart",
        "a file that is not HDF5",
        _restart_from(b"junk" * 10),
        ValueError,
        "not a readable HDF5",
    ),
    E(
        "restart-foreign",
        "Simulation.restart",
        "an HDF5 file of another program",
        _restart_from(None, lambda f: f.create_dataset("x", data=[1.0])),
        ValueError,
        "not an edacsph snapshot",
    ),
    E(
        "restart-truncated",
        "Simulation.restart",
        "a truncated snapshot",
        _truncated,
        ValueError,
        "not a readable HDF5",
    ),
    E(
        "restart-version",
        "Simulation.restart",
        "a snapshot of another format version",
        _old_version,
        ValueError,
        "format version 99",
    ),
    E(
        "restart-numerics",
        "Simulation.restart",
        "derived parameters that its scene and options do not give",
        _edited_numerics,
        ValueError,
        "cannot be restarted exactly",
    ),
    E(
        "restart-output-snapshot",
        "Simulation.restart",
        "an output snapshot (for viewing), not a checkpoint",
        _output_snapshot,
        ValueError,
        "restart from the run's newest checkpoint",
    ),
    # --- snapshot files (restart, plot) -------------------------------------------------------
    E(
        "file-case-path",
        "Simulation.restart",
        "a snapshot whose case is a path (../../escaped)",
        _bad_file(_attr_edit(case="../../escaped")),
        ValueError,
        "case '../../escaped' cannot name a file",
    ),
    E(
        "file-case-abs",
        "plot_run",
        "a snapshot whose case is an absolute path",
        _bad_file(_attr_edit(case="/tmp/escaped"), then="plot"),
        ValueError,
        "case '/tmp/escaped' cannot name a file",
    ),
    E(
        "file-huge",
        "Simulation.restart",
        "datasets declaring 10^9 values in a file of a few kB",
        _bad_file(_huge),
        ValueError,
        "declares 8000000000 bytes but stores 0",
    ),
    E(
        "file-shape",
        "Simulation.restart",
        "a property longer than the particle count",
        _bad_file(_replace("fluid/u", lambda g, k: g.create_dataset(k, data=np.zeros(7)))),
        ValueError,
        r"/fluid/u has shape \(7,\), expected \(100,\)",
    ),
    E(
        "file-2d",
        "Simulation.restart",
        "a property stored as a 2-D dataset",
        _bad_file(_replace("fluid/u", lambda g, k: g.create_dataset(k, data=np.zeros((100, 2))))),
        ValueError,
        r"/fluid/u has shape \(100, 2\)",
    ),
    E(
        "file-dtype",
        "Simulation.restart",
        "a property of strings",
        _bad_file(_replace("fluid/u", lambda g, k: g.create_dataset(k, data=np.full(100, b"x")))),
        ValueError,
        "/fluid/u has dtype",
    ),
    E(
        "file-nofluid",
        "Simulation.restart",
        "a snapshot without its fluid group",
        _bad_file(lambda f: f.__delitem__("fluid")),
        ValueError,
        "has no fluid group",
    ),
    E(
        "file-nopos",
        "plot_run",
        "a fluid group without y",
        _bad_file(lambda f: f.__delitem__("fluid/y"), then="plot"),
        ValueError,
        "/fluid lacks the positions 'y'",
    ),
    E(
        "file-group",
        "Simulation.restart",
        "an unexpected group",
        _bad_file(lambda f: f.create_group("notes")),
        ValueError,
        "unexpected object /notes",
    ),
    E(
        "file-softloop",
        "Simulation.restart",
        "a soft link that points to itself",
        _bad_file(
            lambda f: f["fluid"].__setitem__("loop", __import__("h5py").SoftLink("/fluid/loop"))
        ),
        ValueError,
        r"/fluid/loop is a link \(SoftLink\)",
    ),
    E(
        "file-external",
        "plot_run",
        "an external link into another file",
        _bad_file(
            lambda f: f["fluid"].__setitem__(
                "q", __import__("h5py").ExternalLink("/etc/x.h5", "/q")
            ),
            then="plot",
        ),
        ValueError,
        r"/fluid/q is a link \(ExternalLink\)",
    ),
    E(
        "file-params-list",
        "Simulation.restart",
        "params a JSON list",
        _bad_file(_attr_edit(params="[1, 2]")),
        ValueError,
        "params' is a JSON list, not an object",
    ),
    E(
        "file-params-json",
        "plot_run",
        "params not JSON",
        _bad_file(_attr_edit(params="{'dt': 1"), then="plot"),
        ValueError,
        "params' is not valid JSON",
    ),
    E(
        "file-nodt",
        "Simulation.restart",
        "numerics without dt",
        _bad_file(_json_edit("numerics", dt=None)),
        ValueError,
        "numerics dt = None is not a positive finite number",
    ),
    E(
        "file-nodx",
        "Simulation.restart",
        "params with dx a string",
        _bad_file(_params_edit(dx="0.1")),
        ValueError,
        "params dx = '0.1' is not a positive finite number",
    ),
    E(
        "file-h-list",
        "plot_run",
        "params with h a list",
        _bad_file(_params_edit(h=[0.1]), then="plot"),
        ValueError,
        r"params h = \[0.1\] is not a positive finite number",
    ),
    E(
        "file-g",
        "plot_run",
        "params with g a string",
        _bad_file(_params_edit(g="down"), then="plot"),
        ValueError,
        "params g = 'down' is not a list of finite numbers",
    ),
    E(
        "file-options",
        "Simulation.restart",
        "scheme_options a JSON list",
        _bad_file(_json_edit("scheme_options", _whole=[1])),
        ValueError,
        "attribute 'scheme_options' is a JSON list, not an object",
    ),
    E(
        "file-t-nan",
        "Simulation.restart",
        "time NaN",
        _bad_file(_attr_edit(t=float("nan"))),
        ValueError,
        "time t = nan is not a finite number >= 0",
    ),
    E(
        "file-step-neg",
        "Simulation.restart",
        "a negative step number",
        _bad_file(_attr_edit(step=-5)),
        ValueError,
        "step = -5 is not an integer >= 0",
    ),
    E(
        "file-step-float",
        "plot_run",
        "a fractional step number",
        _bad_file(_attr_edit(step=2.5), then="plot"),
        ValueError,
        "step = 2.5 is not an integer",
    ),
    E(
        "file-dim",
        "Simulation.restart",
        "dim = 7",
        _bad_file(_attr_edit(dim=7)),
        ValueError,
        "dim = 7 is not 2 or 3",
    ),
    E(
        "file-box",
        "Simulation.restart",
        "a box with lo above hi",
        _bad_file(_attr_edit(lo=np.array([2.0, 0.0]))),
        ValueError,
        "the box lo = .* is not below hi",
    ),
    E(
        "file-value-nan",
        "Simulation.restart",
        "a NaN velocity in the file",
        _bad_file(lambda f: f["fluid/u"].__setitem__(3, np.nan)),
        ValueError,
        r"/fluid/u\[3\] = nan is not finite",
    ),
    E(
        "file-bitflip",
        "Simulation.restart",
        "a flipped bit in compressed data",
        _bad_file(_flip_chunk),
        ValueError,
        "damaged snapshot",
    ),
    E(
        "file-noattr",
        "Simulation.restart",
        "a snapshot without its step attribute",
        _bad_file(lambda f: f.attrs.__delitem__("step")),
        ValueError,
        "missing attribute 'step'",
    ),
    # --- output directories ------------------------------------------------------------------
    E(
        "run-other-run",
        "Simulation",
        "an output directory holding another run's snapshots",
        _other_run,
        ValueError,
        "holds 2 snapshots and 1 checkpoint of another run .*--overwrite",
    ),
    E(
        "run-locked",
        "Simulation",
        "an output directory another process is writing to",
        _locked,
        ValueError,
        r"is in use by another run \(process 4242\)",
    ),
    E(
        "run-case-name",
        "Simulation",
        "a scene whose case name is a path, with an output directory",
        lambda t: edacsph.Simulation(
            _scene(case="../up"), "edac", tf=1.0, output_dir=t / "o", eta=0.01
        ),
        ValueError,
        "case name '../up' cannot name a file",
    ),
    # --- cases ---------------------------------------------------------------------------------
    E(
        "case-name",
        "cases",
        "unknown case",
        lambda t: cases.get("vortex"),
        ValueError,
        "unknown case 'vortex'",
    ),
    E("case-nx", "cases", "nx = 2", lambda t: _tg(nx=2), ValueError, "nx must be an integer >= 4"),
    E(
        "case-re",
        "cases",
        "negative Reynolds number",
        lambda t: _tg(re=-5.0),
        ValueError,
        "re must be a positive",
    ),
    E(
        "case-perturb",
        "cases",
        "perturbation of half a spacing",
        lambda t: _tg(perturb=0.5),
        ValueError,
        "perturb must be",
    ),
    E(
        "case-layers",
        "cases",
        "zero wall layers",
        lambda t: cases.get("couette").make(nx=10, layers=0),
        ValueError,
        "layers must be an integer >= 1",
    ),
    E(
        "case-param",
        "cases",
        "a parameter the case does not declare",
        lambda t: _tg(layers=3),
        ValueError,
        "case 'taylor_green' has no parameter 'layers'",
    ),
    E(
        "case-scheme",
        "cases",
        "a scene for an unknown scheme",
        lambda t: cases.get("poiseuille").make(nx=10, scheme="bogus"),
        ValueError,
        "unknown scheme 'bogus'",
    ),
    E("case-dim", "cases", "dim = 4", lambda t: _tg(dim=4), ValueError, "dim must be one of 2, 3"),
    E(
        "case-dim-2d-only",
        "cases",
        "a 3D cavity (the case is 2D only)",
        lambda t: cases.get("cavity").make(nx=10, dim=3),
        ValueError,
        "case 'cavity' is 2D only",
    ),
    E(
        "case-tank-depth",
        "cases",
        "a tank depth not on the lattice",
        lambda t: cases.get("hydrostatic_tank").make(nx=20, H=0.52, dim=3),
        ValueError,
        "whole multiple",
    ),
    E(
        "case-tank-shallow",
        "cases",
        "a tank two rows deep (nothing below the surface layer to check)",
        lambda t: cases.get("hydrostatic_tank").make(nx=4),
        ValueError,
        "the tank needs at least 3",
    ),
    E(
        "geometry-sides-3d",
        "wall_layers",
        "a z side for a 2D box",
        lambda t: edacsph.wall_layers([0, 0], [1, 1], 0.1, 3, sides="lrbn"),
        ValueError,
        "sides must use the letters l, r, b, t in 2D",
    ),
    E(
        "case-dambreak",
        "cases",
        "a dam-break column not on the lattice",
        lambda t: cases.get("dam_break").make(nx=7, H=2.05),
        ValueError,
        "whole multiples",
    ),
    E(
        "case-memory",
        "cases",
        "a lattice too large for the machine's memory",
        lambda t: _tg(nx=200_000),
        ValueError,
        "a lattice of 40,000,000,000 points would need about",
    ),
    # --- inlets and outlets ------------------------------------------------------------
    E(
        "inlet-profile",
        "open boundaries",
        "an inlet profile that does not exist",
        lambda t: _ob().Inlet(face=0.0, U=1.0, profile="cubic"),
        ValueError,
        "inlet: profile must be one of uniform, parabolic, got 'cubic'",
    ),
    E(
        "inlet-layers",
        "open boundaries",
        "an inlet zero layers thick",
        lambda t: _ob().Inlet(face=0.0, U=1.0, layers=0),
        ValueError,
        "inlet: layers must be a positive integer, got 0",
    ),
    E(
        "inlet-face",
        "open boundaries",
        "an inlet plane at NaN",
        lambda t: _ob().Inlet(face=float("nan"), U=1.0),
        ValueError,
        "inlet: face must be a finite number, got nan",
    ),
    E(
        "outlet-treatment",
        "open boundaries",
        "an outlet treatment that does not exist",
        lambda t: _ob().Outlet(face=1.0, treatment="absorbing"),
        ValueError,
        "outlet: treatment must be one of hybrid, frozen",
    ),
    E(
        "open-thin",
        "open boundaries",
        "a zone thinner than the kernel support",
        lambda t: _open_sim(lambda ob: [ob.Inlet(face=0.0, U=1.0, layers=1)]),
        ValueError,
        r"1 layers \(0.125\) are thinner than the kernel support 0.375; give layers >= 3",
    ),
    E(
        "open-outside",
        "open boundaries",
        "an outlet zone beyond the box",
        lambda t: _open_sim(lambda ob: [ob.Outlet(face=1.5, layers=6)]),
        ValueError,
        r"the zone \[1.5, 2.25\] is not inside the box",
    ),
    E(
        "open-periodic",
        "open boundaries",
        "an inlet across a periodic axis",
        lambda t: _open_sim(lambda ob: [ob.Inlet(face=0.5, U=1.0, axis="y")]),
        ValueError,
        "axis y is periodic; an open boundary needs a bounded axis",
    ),
    E(
        "open-scheme",
        "open boundaries",
        "inlets and outlets with WCSPH",
        lambda t: _open_sim(None, "wcsph"),
        ValueError,
        "scheme 'wcsph' cannot run inlets and outlets",
    ),
    E(
        "threads",
        "set_threads",
        "zero threads",
        lambda t: edacsph.set_threads(0),
        ValueError,
        "threads must be a positive integer",
    ),
    E(
        "serial-below",
        "set_serial_below",
        "a negative particle count",
        lambda t: edacsph.set_serial_below(-1),
        ValueError,
        "serial_below must be a non-negative integer",
    ),
]

# The command line: (id, argv, expected exit code, message fragment)
CLI_CATALOGUE = [
    ("cli-case", ["run", "nocase"], 2, "unknown case 'nocase'"),
    ("cli-scheme", ["run", "taylor_green", "--scheme", "bogus"], 2, "unknown scheme 'bogus'"),
    ("cli-nx0", ["run", "taylor_green", "--nx", "0"], 2, "expected an integer >= 4"),
    ("cli-nxword", ["run", "taylor_green", "--nx", "ten"], 2, "expected an integer >= 4"),
    ("cli-tf", ["run", "taylor_green", "--tf", "-1"], 2, "expected a finite number >= 0"),
    ("cli-threads", ["run", "taylor_green", "--threads", "-2"], 2, "expected a positive integer"),
    ("cli-re", ["run", "taylor_green", "--re", "nan"], 2, "expected a positive finite number"),
    ("cli-pfreq", ["run", "taylor_green", "--pfreq", "0"], 2, "expected a positive integer"),
    ("cli-flag", ["run", "poiseuille", "--perturb", "0.1"], 2, "has no option --perturb"),
    ("cli-layers", ["run", "taylor_green", "--layers", "3"], 2, "has no option --layers"),
    ("cli-dim4", ["run", "taylor_green", "--dim", "4"], 2, "dim must be one of 2, 3"),
    ("cli-dim3-2d-only", ["run", "cavity", "--dim", "3"], 2, "case 'cavity' is 2D only"),
    ("cli-dim2-3d-only", ["run", "duct", "--dim", "2"], 2, "case 'duct' is 3D only"),
    (
        "cli-probe-syntax",
        ["run", "duct", "--probe", "A:1,2,3"],
        2,
        "expected NAME=X,Y or NAME=X,Y,Z",
    ),
    ("cli-probe-none", ["run", "duct", "--probe-every", "5"], 2, "declares no probes"),
    (
        "cli-probe-outside",
        ["run", "dam_break_3d", "--nx", "6", "--probe", "A=9,0,0.1"],
        2,
        "probe A: x = 9 is outside the domain",
    ),
    (
        "cli-av-alpha",
        ["run", "taylor_green", "--scheme", "tvf", "--av-alpha", "0.1"],
        2,
        "has no option --av-alpha",
    ),
    ("cli-kernel", ["run", "taylor_green", "--kernel", "gauss"], 2, "unknown kernel 'gauss'"),
    (
        "cli-option-scheme",
        ["run", "taylor_green", "--scheme", "tvf", "--alpha", "0.1"],
        2,
        "scheme 'tvf' has no option --alpha",
    ),
    (
        "cli-alias-twice",
        ["run", "couette", "--alpha", "0.1", "--edac-alpha", "0.2"],
        2,
        "both set option edac_alpha",
    ),
    (
        "cli-gamma",
        ["run", "taylor_green", "--scheme", "wcsph", "--gamma", "0.5"],
        2,
        "expected a finite number >= 1",
    ),
    ("cli-form", ["run", "couette", "--form", "paper"], 2, "invalid choice: 'paper'"),
    (
        "cli-bool-value",
        ["run", "taylor_green", "--scheme", "wcsph", "--viscosity=no"],
        2,
        "ignored explicit argument 'no'",
    ),
    ("cli-nocommand", [], 2, "argument command"),
    ("cli-unknownflag", ["run", "taylor_green", "--colour", "red"], 2, "unrecognized arguments"),
    (
        "cli-memory",
        ["run", "taylor_green", "--nx", "20000"],
        2,
        "a run of 400,000,000 particles with edac-tv would need about",
    ),
    ("cli-mach", ["run", "taylor_green", "--nx", "10", "--c0", "2"], 2, "Mach = 0.5 > 0.3"),
    (
        "cli-blowup-finite",
        ["run", "taylor_green", "--nx", "20", "--dt", "0.11", "--tf", "100", "--no-plots", "-q"],
        3,
        "blow-up at step 2, t = 0.22",
    ),
    (
        "cli-forces-no-bodies",
        ["run", "taylor_green", "--nx", "10", "--forces-every", "5"],
        2,
        "--forces-every: the case's scene has no named bodies",
    ),
    (
        "cli-rate-bits",
        ["run", "taylor_green", "--rate-bits", "30"],
        2,
        "expected an integer in [2, 24]",
    ),
    (
        "cli-restart-missing",
        ["run", "taylor_green", "--restart-file", "/nonexistent.h5"],
        2,
        "not a readable HDF5",
    ),
]
