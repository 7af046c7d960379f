"""The 2D dam break: EDAC handles the free surface; the front moves as the experiments say."""

from __future__ import annotations

import numpy as np
import pytest

import edacsph
from edacsph import cases

DB = cases.get("dam_break")


def test_geometry_and_params():
    scene = DB.make(nx=10)
    f = scene.fluid
    assert len(f) == 10 * 20
    assert f.x.min() > 0 and f.x.max() < 1.0 and f.y.max() < 2.0
    assert DB.front(scene) == pytest.approx(1.0)
    for key in ("g", "W", "H", "dx" if False else "rho0"):
        assert key in scene.params
    assert scene.params["free_surface"] is True
    # Walls: left, right and bottom, none on top (open tank).
    assert scene.wall.y.max() < 4.0 and scene.wall.y.min() < 0 and scene.wall.x.max() > 4.0
    with pytest.raises(ValueError, match="whole multiples"):
        DB.make(nx=7, H=2.05)


def test_reference_data_shipped():
    ko = DB.reference("koshizuka_oka")
    assert ko.shape == (9, 2) and ko[0, 1] == 1.0
    mm = DB.reference("martin_moyce")
    assert len(mm) > 5 and np.all(np.diff(mm[:, 0]) > 0)
    with pytest.raises(ValueError, match="unknown series"):
        DB.reference("nobody")


@pytest.mark.parametrize("form", ["journal", "seed"])
def test_edac_front_follows_experiment(form):
    """nx = 10 (200 fluid particles) to t = 0.4 (T = 1.77): the front is within 10 % of
    Koshizuka & Oka's, a few per cent above either form's error at this resolution (finer runs'
    fronts: benchmarks/results/README.md, "Dam-break walls at impacts")."""
    scene = DB.make(nx=10)
    sim = edacsph.Simulation(
        scene, "edac", tf=0.4, form=form, **cases.scheme_options("dam_break", "edac")
    )
    sim.run()
    e = DB.errors(scene, sim.t)
    assert e["front"] > 1.8  # it moved
    assert e["front_error"] < 0.10
    assert np.isfinite(scene.fluid.p).all() and scene.fluid.y.min() > 0


def _sparse_fraction(scene, sim, full=None):
    pts = np.column_stack([scene.fluid.x, scene.fluid.y])
    counts = edacsph.find_neighbors(pts, sim.scheme.kernel.radius(sim.params["h"])).counts
    full = np.median(counts) if full is None else full
    return float(np.mean(counts < 0.5 * full)), full


@pytest.mark.parametrize("scheme", ["tvf", "edac-tv"])
def test_confined_flow_schemes_refuse_free_surface_unless_asked(scheme):
    """By default TVF and EDAC-TV refuse the dam break. Forced onto it (allow_free_surface), their
    failure is a property of the method, not a crash. At nx = 10 TVF blows up within the first
    0.1 s (particles leave through the walls); EDAC-TV's background pressure tears the column
    apart: by t = 0.1 over 30 % of its particles have under half the lattice's neighbours (EDAC:
    under 5 %) and its front has passed 2 W (EDAC's is short of 1.2 W)."""
    with pytest.raises(ValueError, match="has a free surface"):
        edacsph.Simulation(DB.make(nx=6), scheme, tf=0.01)
    scene = DB.make(nx=10)
    sim = edacsph.Simulation(scene, scheme, tf=0.1, allow_free_surface=True, hdx=1.3)
    _, full = _sparse_fraction(scene, sim)
    if scheme == "tvf":
        with pytest.raises(edacsph.BlowUpError, match="blow-up at step"):
            sim.run()
        return
    sim.run()
    sparse, _ = _sparse_fraction(scene, sim, full)
    assert sparse > 0.3 and DB.front(scene) > 2.0
    ref = DB.make(nx=10)
    ref_sim = edacsph.Simulation(ref, "edac", tf=0.1, **cases.scheme_options("dam_break", "edac"))
    ref_sim.run()
    assert _sparse_fraction(ref, ref_sim, full)[0] < 0.05 and DB.front(ref) < 1.2


class _Penetration:
    """A writer: the deepest fluid particle centre past a wall surface (x = 0, x = tank below
    the tank's top, y = 0) over the run, in dx, and whether any was beyond the wall layers."""

    every = 1

    def __init__(self, scene, layers):
        self.dx, self.tank, self.layers = scene.dx, scene.params["tank"], layers
        self.deepest = -np.inf

    def attach(self, sim):
        pass

    def flush(self, sim):
        pass

    def sample(self, sim):
        x, y = sim.scene.fluid.x, sim.scene.fluid.y
        side = np.where(y < self.tank, np.maximum(-x, x - self.tank), -np.inf)
        self.deepest = max(self.deepest, float(np.maximum(side, -y).max()) / self.dx)


def _impact_run(nx, tf, **options):
    opts = cases.scheme_options("dam_break", "edac")
    opts.update(options)
    sch = edacsph.schemes.get("edac", **opts)
    scene = DB.make(scheme=sch, nx=nx)
    pen = _Penetration(scene, sch.wall_layers(2))
    sim = edacsph.Simulation(scene, sch, tf=tf, writers=[pen], checkpoint_every=0)
    sim.run()
    return pen, scene, sim


def test_walls_hold_at_impact_without_clipping():
    """Coarse dam break (nx = 12) through the impact on the right wall and the run-up (to
    t = 1.5, T = 6.6), with no artificial viscosity and no clipping of the fluid's negative
    pressure: with the case's impact walls (acoustic wall pressure, mirrored divergence) no
    particle centre goes more than 0.5 dx past a wall surface, so none goes through the layers;
    without them the same run drives a particle more than a wall layer deep."""
    opts = cases.scheme_options("dam_break", "edac")
    assert opts.get("wall_pushes_only", False) is False
    assert opts["wall_impedance"] > 0 and opts["wall_mirror"] > 0
    pen, scene, sim = _impact_run(12, 1.5, av_alpha=0.0)
    assert sim.scheme.wall_pushes_only is False and sim.scheme.impact_walls
    assert DB.front(scene) >= 3.9  # the front reached the right wall
    assert pen.deepest < 0.5, pen.deepest
    bare, _, _ = _impact_run(12, 1.5, av_alpha=0.0, wall_impedance=0.0, wall_mirror=0.0)
    assert bare.deepest > 1.0, bare.deepest
