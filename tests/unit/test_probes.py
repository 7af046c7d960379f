"""Probes: SPH-interpolated fields at points, sampled on a trigger during a run, written to
probes.csv and probes.h5, continued without duplicates by a restart."""

from __future__ import annotations

import h5py
import numpy as np
import pytest

import edacsph
from edacsph import cases
from edacsph.probes import Probes, read_probes

pytestmark = pytest.mark.usefixtures("one_thread")


def tank(nx=10):
    return cases.get("hydrostatic_tank").make(nx=nx)


def test_linear_field_is_read_exactly_inside_the_fluid():
    """Shepard interpolation reproduces a linear field where the support is full and the
    lattice symmetric about the probe; next to a wall (support cut) it is still exact for a
    constant."""
    scene = tank(nx=20)  # the supports (radius 0.15) lie inside the fluid
    probes = Probes({"A": (0.5, 0.25), "B": (0.3, 0.2)}, fields=("p", "u"))
    sim = edacsph.Simulation(scene, "edac", tf=0.0, probes=probes)
    f = scene.fluid
    f.p[:] = 2.0 + 3.0 * f.x - 5.0 * f.y
    f.u[:] = 7.0
    vals = probes.values(scene)
    assert vals[:, 0] == pytest.approx([2.0 + 1.5 - 1.25, 2.0 + 0.9 - 1.0], rel=1e-12)
    assert vals[:, 1] == pytest.approx([7.0, 7.0], rel=1e-12)
    assert probes.columns == ["t", "A_p", "A_u", "B_p", "B_u"]
    assert len(probes.rows) == 1 and sim.step_count == 0  # sampled at t = 0


def test_sampled_every_k_steps_into_csv_and_h5(tmp_path):
    scene = tank()
    probes = Probes({"P1": (0.5, 0.1), "P2": (0.5, 0.3)}, every=4)
    sim = edacsph.Simulation(
        scene, "edac", tf=1.0, max_steps=22, output_dir=tmp_path, probes=probes
    )
    sim.run()
    table = read_probes(tmp_path)
    assert list(table) == ["t", "P1", "P2"]
    assert len(table["t"]) == 1 + 22 // 4
    np.testing.assert_allclose(table["t"], np.arange(0, 22, 4) * sim.dt, rtol=1e-14)
    # the rows hold the values the run sampled, bit for bit
    np.testing.assert_array_equal(table["P1"], probes.table()["P1"])
    # pressure grows with depth once the tank settles: the deeper probe reads more
    assert table["P1"][-1] > table["P2"][-1] > 0
    with h5py.File(tmp_path / "probes.h5") as fh:
        for c in ("t", "P1", "P2"):
            np.testing.assert_array_equal(fh[c][()], table[c])
        np.testing.assert_array_equal(fh["points"][()], [[0.5, 0.1], [0.5, 0.3]])


def test_a_dry_probe_reads_nan_as_an_empty_field(tmp_path):
    scene = tank(nx=20)  # the support (0.15) of a point 0.2 above the surface holds no fluid
    probes = Probes({"air": (0.5, 0.7), "water": (0.5, 0.2)}, every=1)
    sim = edacsph.Simulation(scene, "edac", tf=1.0, max_steps=2, output_dir=tmp_path, probes=probes)
    sim.run()
    lines = (tmp_path / "probes.csv").read_text().splitlines()
    assert len(lines) == 4 and all(line.split(",")[1] == "" for line in lines[1:])
    assert np.isnan(read_probes(tmp_path)["air"]).all()


def test_restart_continues_the_csv_without_duplicates(tmp_path):
    """An uninterrupted run and one restarted from a mid-run checkpoint (after the first went on
    past it, as a killed run does) write the same probes.csv, byte for byte."""
    whole, parts = tmp_path / "whole", tmp_path / "parts"
    pts = {"P1": (0.5, 0.1)}
    edacsph.Simulation(
        tank(), "edac", tf=1.0, max_steps=30, pfreq=10, output_dir=whole, probes=Probes(pts, 3)
    ).run()
    edacsph.Simulation(
        tank(),
        "edac",
        tf=1.0,
        max_steps=25,
        pfreq=10,
        checkpoint_every=1,
        output_dir=parts,
        probes=Probes(pts, 3),
    ).run()
    snap = parts / "checkpoints" / "hydrostatic_tank_000020.h5"
    sim = edacsph.Simulation.restart(
        snap, tf=1.0, max_steps=30, pfreq=10, output_dir=parts, probes=Probes(pts, 3)
    )
    sim.run()
    assert (parts / "probes.csv").read_text() == (whole / "probes.csv").read_text()
    assert len(read_probes(parts)["t"]) == 1 + 30 // 3


def test_restart_with_other_probes_is_refused(tmp_path):
    edacsph.Simulation(
        tank(),
        "edac",
        tf=1.0,
        max_steps=10,
        pfreq=10,
        output_dir=tmp_path,
        probes=Probes({"P1": (0.5, 0.1)}),
    ).run()
    with pytest.raises(ValueError, match="restart into another output directory"):
        edacsph.Simulation.restart(
            tmp_path / "checkpoints" / "hydrostatic_tank_000010.h5",
            tf=1.0,
            output_dir=tmp_path,
            probes=Probes({"Q": (0.5, 0.1)}),
        )


@pytest.mark.parametrize(
    "points,kw,match",
    [
        ({"A": (0.5, 2.0)}, {}, r"probe A: y = 2 is outside the domain"),
        ({"A": (0.5, 0.2, 0.1)}, {}, "3 coordinates in a 2D scene"),
        ({"A": (0.5, 0.2)}, dict(fields=("nope",)), "the fluid has no property 'nope'"),
    ],
)
def test_bad_probes_against_the_scene(points, kw, match):
    with pytest.raises(ValueError, match=match):
        edacsph.Simulation(tank(), "edac", tf=0.0, probes=Probes(points, **kw))


@pytest.mark.parametrize(
    "args,match",
    [
        (({},), "at least one point"),
        (({"A": (1.0,)},), "probe A: position must be 2 or 3 finite numbers"),
        (({"A": (1.0, np.nan)},), "probe A: position must be 2 or 3 finite numbers"),
        (({"A": (1, 2), "B": (1, 2, 3)},), "same number of coordinates"),
        (({"A B": (1, 2)},), "must be a non-empty word"),
        (({"A": (1, 2)}, 0), "every must be a positive integer"),
    ],
)
def test_bad_probe_declarations(args, match):
    with pytest.raises(ValueError, match=match):
        Probes(*args)


def test_writers_must_be_writers():
    with pytest.raises(ValueError, match=r"writers\[0\]: .* is not a writer"):
        edacsph.Simulation(tank(), "edac", tf=0.0, writers=[object()])


def test_a_writer_runs_on_its_trigger():
    """The general mechanism: any object with every, attach, sample, flush."""

    class Count:
        every = 3

        def __init__(self):
            self.steps, self.flushed = [], 0

        def attach(self, sim):
            self.steps.append(("attach", sim.step_count))

        def sample(self, sim):
            self.steps.append(sim.step_count)

        def flush(self, sim):
            self.flushed += 1

    w = Count()
    sim = edacsph.Simulation(tank(), "edac", tf=1.0, max_steps=10, writers=[w])
    sim.run()
    assert w.steps == [("attach", 0), 3, 6, 9] and w.flushed == 1
