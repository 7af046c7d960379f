"""ParaView-ready output: the XDMF index is well-formed and names every snapshot and field; sizes."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import h5py
import numpy as np

import edacsph
from edacsph import cases
from edacsph.io import list_snapshots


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
    """Bytes per particle of a 2D snapshot: the default (restartable, lossless) and a chosen
    subset in float32. Measured at nx = 50: 52.6 B (TG, edac), 67.6 B (TG, edac-tv), 41 B (dam
    break nx = 30, edac); u, v, p in float32: 15.7 B."""
    scene = cases.get("taylor_green").make(nx=50)
    d1, d2 = tmp_path / "a", tmp_path / "b"
    edacsph.Simulation(scene, "edac", tf=1e3, max_steps=5, output_dir=d1, pfreq=5).run()
    n = len(scene.fluid)
    full = list_snapshots(d1)[-1].stat().st_size / n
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
    assert full < 60 and small < 20
    assert np.isfinite(full)
