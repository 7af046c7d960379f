"""ParaView-ready output: the XDMF index is well-formed and names every snapshot and field; sizes."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import h5py
import numpy as np
import pytest

import edacsph
from edacsph import cases
from edacsph.io import list_snapshots, read_snapshot


def test_xdmf_indexes_every_snapshot_and_field(tmp_path):
    scene = cases.get("couette").make(nx=8, layers=3)
    edacsph.Simulation(scene, "edac", tf=1e3, max_steps=25, output_dir=tmp_path, pfreq=10).run()
    snaps = list_snapshots(tmp_path)
    xmf = tmp_path / "couette.xmf"
    root = ET.parse(xmf).getroot()  # well-formed XML
    series = root.find("Domain/Grid")
    assert series.get("CollectionType") == "Temporal"
    steps = series.findall("Grid")
    assert len(steps) == len(snaps)
    for grid, snap in zip(steps, snaps):
        with h5py.File(snap) as f:
            assert float(grid.find("Time").get("Value")) == f.attrs["t"]
            for arr in grid.findall("Grid"):
                name = arr.get("Name")
                n = f[name]["x"].shape[0]
                assert arr.find("Topology").get("NumberOfElements") == str(n)
                attrs = {a.get("Name") for a in arr.findall("Attribute")}
                assert attrs == set(f[name]) - {"x", "y", "points"}
                geometry = arr.find("Geometry")
                assert geometry.get("GeometryType") == "XY"
                assert geometry.find("DataItem").text == f"{snap.name}:/{name}/points"
                assert f[name]["points"].shape == (n, 2)
                for item in arr.iter("DataItem"):
                    if item.get("Format") == "HDF":
                        fname, path = item.text.split(":")
                        assert fname == snap.name and path in f


def test_snapshot_sizes(tmp_path):
    """Bytes per particle at step 5 of a 2D run: its checkpoint (the full state, lossless), its
    default output snapshot (float32 fields) and a chosen subset in float32, both with the
    float32 ``points`` the index needs. Mid-run figures: docs/output.md
    (benchmarks/snapshot_size.py)."""
    scene = cases.get("taylor_green").make(nx=50)
    d1, d2 = tmp_path / "a", tmp_path / "b"
    info = edacsph.Simulation(scene, "edac", tf=1e3, max_steps=5, output_dir=d1, pfreq=5).run()
    n = len(scene.fluid)
    full = info.checkpoints[-1].stat().st_size / n
    view = list_snapshots(d1)[-1].stat().st_size / n
    scene = cases.get("taylor_green").make(nx=50)
    edacsph.Simulation(
        scene,
        "edac",
        tf=1e3,
        max_steps=5,
        output_dir=d2,
        pfreq=5,
        output_fields="u,v,p",
        output_float32=True,
    ).run()
    small = list_snapshots(d2)[-1].stat().st_size / n
    print(f"bytes per particle: checkpoint {full:.1f}, output {view:.1f}, u,v,p {small:.1f}")
    assert full < 60 and small < view < full and small < 20
    assert np.isfinite(full)


# -- constant cost per snapshot ------------------------------------------------------------------
def test_files_opened_per_write_do_not_grow(tmp_path, monkeypatch):
    """Each write opens the same number of HDF5 files (its own snapshot), however many snapshots
    the run already wrote: the index entries are kept in memory, not re-read."""
    opened = []
    real = h5py.File

    class Counting(real):
        def __init__(self, name, *args, **kwargs):
            opened.append(str(name))
            super().__init__(name, *args, **kwargs)

    monkeypatch.setattr(h5py, "File", Counting)
    sim = edacsph.Simulation(
        cases.get("taylor_green").make(nx=10),
        "edac-tv",
        tf=1e3,
        max_steps=0,
        pfreq=1,
        output_dir=tmp_path,
    )
    per_write = []
    for step in range(30):
        before = len(opened)
        sim.step_count = step  # a snapshot name per call; the state need not change
        sim.write()
        per_write.append(len(opened) - before)
    assert per_write == [1] * 30, per_write
    assert len(ET.parse(tmp_path / "taylor_green.xmf").getroot().find("Domain/Grid")) == 30


def test_index_bytes_written_per_write_do_not_grow(tmp_path, monkeypatch):
    """After the first write the index is appended in place: each write puts one entry's bytes
    on disk, not the whole index; the file is then byte for byte the index rebuilt from the
    snapshots."""
    import os

    from edacsph.io import xdmf

    written = []
    real_pwrite, real_rewrite = os.pwrite, xdmf.XdmfIndex._rewrite
    rewrites = []
    monkeypatch.setattr(
        os, "pwrite", lambda fd, data, off: written.append(len(data)) or real_pwrite(fd, data, off)
    )
    monkeypatch.setattr(
        xdmf.XdmfIndex, "_rewrite", lambda self: rewrites.append(1) or real_rewrite(self)
    )
    sim = edacsph.Simulation(
        cases.get("couette").make(nx=8, layers=3),
        "edac",
        tf=1e3,
        max_steps=40,
        pfreq=1,
        output_dir=tmp_path,
    )
    sim.run()
    assert len(rewrites) == 1 and len(written) == 40
    assert max(written) < 1.01 * min(written), (min(written), max(written))
    appended = (tmp_path / "couette.xmf").read_bytes()
    ET.fromstring(appended)
    assert xdmf.write_xdmf(tmp_path).read_bytes() == appended


def test_writes_never_read_earlier_snapshots(tmp_path):
    """Timing-free: once written, earlier snapshots are never read again. Destroy each snapshot
    right after it is written; the run still writes every later one and the index lists all."""
    sim = edacsph.Simulation(
        cases.get("couette").make(nx=8, layers=3),
        "edac",
        tf=1e3,
        max_steps=12,
        pfreq=1,
        output_dir=tmp_path,
    )
    real_write = sim.write

    def write_then_destroy():
        path = real_write()
        path.write_bytes(b"destroyed")
        return path

    sim.write = write_then_destroy
    sim.run()
    steps = ET.parse(tmp_path / "couette.xmf").getroot().find("Domain/Grid")
    assert [g.get("Name") for g in steps] == [f"step_{k:06d}" for k in range(13)]


# -- ParaView and VTK open the index, 2D and 3D -------------------------------------------------
def _scene3d(n=6):
    """A periodic-in-x, y box of n^3 fluid particles between two walls of 3 layers in z."""
    from edacsph import ParticleArray, Scene, lattice

    dx = 1.0 / n
    pts = lattice([0, 0, 0], [1, 1, 1], dx)
    u = 0.1 * np.sin(2 * np.pi * pts[:, 2])
    fluid = ParticleArray(
        "fluid", dim=3, x=pts[:, 0], y=pts[:, 1], z=pts[:, 2], u=u, m=dx**3, rho=1.0
    )
    w = np.concatenate(
        [lattice([0, 0, -3 * dx], [1, 1, 0], dx), lattice([0, 0, 1], [1, 1, 1 + 3 * dx], dx)]
    )
    wall = ParticleArray("wall", dim=3, x=w[:, 0], y=w[:, 1], z=w[:, 2], m=dx**3, rho=1.0)
    return Scene(
        "box3d",
        3,
        [0, 0, -3 * dx],
        [1, 1, 1 + 3 * dx],
        [True, True, False],
        dx,
        fluid,
        wall,
        dict(rho0=1.0, nu=0.01, U=1.0, g=[0.0, 0.0, 0.0]),
    )


def _run(tmp_path, dim):
    if dim == 2:
        scene, case = cases.get("couette").make(nx=8, layers=3), "couette"
    else:
        scene, case = _scene3d(), "box3d"
    edacsph.Simulation(scene, "edac", tf=1e3, max_steps=4, pfreq=2, output_dir=tmp_path).run()
    return tmp_path / f"{case}.xmf", list_snapshots(tmp_path)


def _expected(snap, dim):
    """{array: (count, sorted attribute names, points as float32 (n, 3))} of a snapshot."""
    out = {}
    with h5py.File(snap) as f:
        for name, g in f.items():
            pts = np.zeros((g["x"].shape[0], 3), np.float32)
            pts[:, :dim] = g["points"][:]
            attrs = sorted(set(g) - {"x", "y", "z", "points"})
            out[name] = (g["x"].shape[0], attrs, pts, {k: g[k][:] for k in attrs})
    return out


@pytest.mark.parametrize("dim", [2, 3])
def test_vtk_xdmf_reader_opens_the_index(tmp_path, dim):
    """VTK's XDMF reader (PyPI's vtk, the test extra) reads every time of the index, with each
    array's points at the snapshot's positions and every property as a point array."""
    xdmf2 = pytest.importorskip("vtkmodules.vtkIOXdmf2", reason="PyPI's vtk is not installed")
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp

    xmf, snaps = _run(tmp_path, dim)
    reader = xdmf2.vtkXdmfReader()
    reader.SetFileName(str(xmf))
    reader.UpdateInformation()
    times = reader.GetOutputInformation(0).Get(sddp.TIME_STEPS())
    assert list(times) == [read_snapshot(p)["t"] for p in snaps]
    for k, snap in enumerate(snaps):
        reader.UpdateTimeStep(times[k])
        data = reader.GetOutputDataObject(0)
        want = _expected(snap, dim)
        got = {}
        for i in range(data.GetNumberOfBlocks()):
            block = data.GetBlock(i)
            name = data.GetMetaData(i).Get(data.NAME()).split("[")[0]
            pd = block.GetPointData()
            arrays = {
                pd.GetArrayName(j): vtk_to_numpy(pd.GetArray(j))
                for j in range(pd.GetNumberOfArrays())
            }
            got[name] = (
                block.GetNumberOfPoints(),
                arrays,
                vtk_to_numpy(block.GetPoints().GetData()),
            )
        assert sorted(got) == sorted(want)
        for name, (n, attrs, pts, values) in want.items():
            assert got[name][0] == n and sorted(got[name][1]) == attrs
            np.testing.assert_array_equal(got[name][2], pts)
            for a in attrs:
                np.testing.assert_array_equal(got[name][1][a], values[a], err_msg=f"{name}.{a}")


_PV_SCRIPT = r"""
import json, sys
from paraview import simple, servermanager
path = sys.argv[1]
for reader in ("Xdmf3ReaderS", "Xdmf3ReaderT", "XDMFReader"):
    print("opening", reader, flush=True)
    if reader == "XDMFReader":
        r = simple.XDMFReader(FileNames=[path])
    else:
        r = getattr(simple, reader)(FileName=[path])
    times = list(r.TimestepValues)
    r.UpdatePipeline(times[-1])
    data = servermanager.Fetch(r)
    blocks = []
    it = data.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        b = it.GetCurrentDataObject()
        pd = b.GetPointData()
        names = sorted(pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays()))
        pts = b.GetPoints()
        zmax = max(abs(pts.GetPoint(i)[2]) for i in range(b.GetNumberOfPoints())) if pts else None
        blocks.append([b.GetNumberOfPoints(), names, zmax])
        it.GoToNextItem()
    print("RESULT", json.dumps(dict(reader=reader, times=len(times), blocks=blocks)), flush=True)
    simple.Delete(r)
"""


@pytest.mark.parametrize("dim", [2, 3])
def test_paraview_readers_open_the_index(tmp_path, dim):
    """ParaView's three readers of .xmf (Xdmf3ReaderS, Xdmf3ReaderT, the legacy XDMFReader) open
    the index without crashing, with every time, each array's particle count and properties.
    Run in pvpython (Debian's python3-paraview); skipped where it is not installed."""
    import shutil
    import subprocess

    pvpython = shutil.which("pvpython")
    if pvpython is None:
        pytest.skip("pvpython not found (install python3-paraview to run this check)")
    xmf, snaps = _run(tmp_path, dim)
    script = tmp_path / "open.py"
    script.write_text(_PV_SCRIPT)
    proc = subprocess.run(
        [pvpython, str(script), str(xmf.resolve())],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=tmp_path,
    )
    results = [
        json.loads(line[7:]) for line in proc.stdout.splitlines() if line.startswith("RESULT ")
    ]
    last_opened = [line for line in proc.stdout.splitlines() if line.startswith("opening")][-1:]
    assert proc.returncode == 0 and len(results) == 3, (last_opened, proc.stderr[-2000:])
    want = _expected(snaps[-1], dim)
    for res in results:
        assert res["times"] == len(snaps), res
        got = sorted((n, names) for n, names, _ in res["blocks"])
        assert got == sorted((n, attrs) for n, attrs, _, _ in want.values()), res
        zmax = max(z for _, _, z in res["blocks"])
        assert (zmax == 0.0) if dim == 2 else (zmax > 0.5), res


def test_no_index_no_points(tmp_path):
    """xdmf=False: no index and no points dataset (it serves only the index)."""
    edacsph.Simulation(
        cases.get("taylor_green").make(nx=10),
        "edac-tv",
        tf=1e3,
        max_steps=1,
        output_dir=tmp_path,
        xdmf=False,
    ).run()
    assert not list(tmp_path.glob("*.xmf"))
    for p in list_snapshots(tmp_path):
        with h5py.File(p) as f:
            assert "points" not in f["fluid"]
        assert set(read_snapshot(p)["arrays"]["fluid"]) >= {"x", "y", "u", "v", "p"}
