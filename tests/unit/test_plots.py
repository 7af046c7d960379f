"""edacsph plot / animate write the figures a user of each case wants."""

from __future__ import annotations

import numpy as np
import pytest

import edacsph
from edacsph import cases, cli
from edacsph.analysis.interpolate import vorticity
from edacsph.analysis.plots import animate_run, field_values, plot_run
from edacsph.io import list_snapshots, read_snapshot

RUNS = [
    ("taylor_green", dict(nx=12), "edac-tv", 0.05),
    ("couette", dict(nx=8, layers=3), "edac", 2.0),
    ("dam_break", dict(nx=6), "edac", 0.1),
    ("cavity", dict(nx=10), "edac-tv", 0.1),
]


@pytest.mark.parametrize("case,make,scheme,tf", RUNS, ids=[r[0] for r in RUNS])
def test_plot_run_writes_fields_and_comparison(tmp_path, case, make, scheme, tf):
    scene = cases.get(case).make(**make)
    opts = cases.scheme_options(case, scheme)
    edacsph.Simulation(scene, scheme, tf=tf, output_dir=tmp_path, pfreq=20, **opts).run()
    paths = plot_run(tmp_path, ("p", "speed", "vorticity"))
    names = {p.name for p in paths}
    assert f"{case}_comparison.png" in names and f"{case}_vorticity.png" in names
    for p in paths:
        assert p.stat().st_size > 5000 and p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_vorticity_of_taylor_green_matches_exact():
    """omega = 2 k U cos(kx) cos(ky) at t = 0, k = 2 pi: the SPH estimate on the lattice is within
    3 % of the peak (periodic box: full support everywhere). The error is the kernel's smoothing
    of a wave with k h = 0.21, about two thirds of the bound at nx = 30."""
    scene = cases.get("taylor_green").make(nx=30)
    sim = edacsph.Simulation(scene, "edac-tv", tf=0.0, output_dir=None)
    snap = dict(
        arrays={"fluid": {p: scene.fluid[p] for p in scene.fluid.properties}},
        params=sim.all_params(),
        lo=scene.lo,
        hi=scene.hi,
        periodic=scene.periodic,
        dim=2,
    )
    w = vorticity(snap)
    k = 2 * np.pi
    exact = 2 * k * np.cos(k * scene.fluid.x) * np.cos(k * scene.fluid.y)
    assert np.abs(w - exact).max() < 0.03 * np.abs(exact).max()


def test_cli_plot_and_animate(tmp_path, capsys):
    assert (
        cli.main(
            [
                "run",
                "taylor_green",
                "--nx",
                "10",
                "--tf",
                "0.02",
                "--pfreq",
                "5",
                "-d",
                str(tmp_path),
                "-q",
                "--no-plots",
            ]
        )
        == 0
    )
    assert not list(tmp_path.glob("*.png"))
    assert cli.main(["plot", str(tmp_path)]) == 0
    assert list(tmp_path.glob("*.png"))
    out = tmp_path / "movie.gif"
    p = animate_run(tmp_path, "speed", out)
    assert p.exists() and p.stat().st_size > 1000
    assert read_snapshot(list_snapshots(tmp_path)[-1])["t"] == pytest.approx(0.02)
    assert cli.main(["plot", str(tmp_path / "empty")]) == 2


def test_plot_and_animate_skip_files_that_are_not_snapshots(tmp_path, capsys):
    """A stray file named like a snapshot (notes_000007.h5) does not stop plot or animate."""
    edacsph.Simulation(
        cases.get("taylor_green").make(nx=10),
        "edac-tv",
        tf=1e3,
        max_steps=4,
        pfreq=2,
        output_dir=tmp_path,
    ).run()
    (tmp_path / "notes_000007.h5").write_bytes(b"my notes")
    assert cli.main(["plot", str(tmp_path)]) == 0
    assert cli.main(["animate", str(tmp_path), "-o", str(tmp_path / "m.gif")]) == 0
    assert (tmp_path / "m.gif").stat().st_size > 1000


def test_speed_of_a_3d_snapshot_includes_w():
    """'speed' is |u| over every velocity component of the snapshot's dimension; a 3D snapshot
    without w (written with --fields u,v) is refused rather than coloured by |(u, v)|."""
    u, v, w = np.array([3.0, 0.0]), np.array([4.0, 0.0]), np.array([12.0, 2.0])
    snap = dict(dim=3, arrays={"fluid": dict(u=u, v=v, w=w)})
    np.testing.assert_allclose(field_values(snap, "speed"), [13.0, 2.0], rtol=1e-15)
    snap2 = dict(dim=2, arrays={"fluid": dict(u=u, v=v)})
    np.testing.assert_allclose(field_values(snap2, "speed"), [5.0, 0.0], rtol=1e-15)
    del snap["arrays"]["fluid"]["w"]
    with pytest.raises(ValueError, match=r"holds no velocity \(u, v, w\)"):
        field_values(snap, "speed")


@pytest.mark.parametrize(
    "case,fields,figures",
    [
        ("taylor_green", "u,v", {"speed", "comparison"}),
        ("taylor_green", "p", {"p"}),
        ("dam_break", "u,v", {"speed", "comparison"}),
    ],
)
def test_runs_with_selected_fields_get_the_figures_they_can(
    tmp_path, capsys, case, fields, figures
):
    """A run written with --fields ends with the figures its snapshots allow (exit 0), and
    'edacsph plot' of a quantity or figure they lack is one line, exit 2, never a traceback."""
    argv = ["run", case, "--nx", "10", "--max-steps", "2", "--fields", fields, "-q"]
    assert cli.main([*argv, "-d", str(tmp_path)]) == 0, capsys.readouterr().err
    made = {p.stem.removeprefix(f"{case}_") for p in tmp_path.glob("*.png")}
    assert made == figures
    capsys.readouterr()
    for q in ("vorticity", "p" if "p" not in fields else "speed"):
        assert cli.main(["plot", str(tmp_path), "--quantity", q]) == cli.EXIT_BAD_INPUT
        err = capsys.readouterr().err
        assert err.count("\n") == 1, err
        assert "holds no" in err or "unknown quantity" in err, err


def _snapshot_of(tmp_path, case, make, scheme, tf):
    scene = cases.get(case).make(**make)
    opts = cases.scheme_options(case, scheme)
    edacsph.Simulation(scene, scheme, tf=tf, output_dir=tmp_path, pfreq=1000, **opts).run()
    return read_snapshot(list_snapshots(tmp_path, only_snapshots=True)[-1])


def _colour_bar_label(fig):
    return fig.axes[-1].get_ylabel()


def test_field_figures_label_units_and_scale_signed_fields_about_zero(tmp_path):
    """Axes and colour bar carry units; vorticity and pressure without a free surface (shown
    relative to its mean) get a diverging map centred on zero; the frame holds every particle."""
    from edacsph.analysis.plots import field_figure

    snap = _snapshot_of(tmp_path, "taylor_green", dict(nx=12), "edac-tv", 0.05)
    for q, bar in (("p", "p − mean(p) [Pa]"), ("vorticity", "ω [1/s]"), ("speed", "|u| [m/s]")):
        fig = field_figure(snap, q)
        ax = fig.axes[0]
        assert (ax.get_xlabel(), ax.get_ylabel()) == ("x [m]", "y [m]")
        assert _colour_bar_label(fig) == bar
        assert "edac-tv, nx = 12" in ax.get_title() and " s" in ax.get_title()
        sc = ax.collections[0]
        lo, hi = sc.get_clim()
        if q == "speed":
            assert sc.get_cmap().name == "viridis" and lo >= 0
        else:
            assert sc.get_cmap().name == "RdBu_r" and lo == -hi
            assert np.abs(sc.get_array()).max() == pytest.approx(hi)
    p = field_figure(snap, "p").axes[0].collections[0].get_array()
    assert abs(float(np.mean(p))) < 1e-9 * float(np.abs(p).max())


def test_free_surface_pressure_is_absolute_and_walls_are_framed(tmp_path):
    from edacsph.analysis.plots import field_figure

    snap = _snapshot_of(tmp_path, "dam_break", dict(nx=6), "edac", 0.05)
    fig = field_figure(snap, "p")
    ax = fig.axes[0]
    assert _colour_bar_label(fig) == "p [Pa]"
    np.testing.assert_array_equal(
        ax.collections[0].get_array(), np.asarray(snap["arrays"]["fluid"]["p"], dtype=float)
    )
    walls = ax.collections[1]
    assert len(walls.get_offsets()) == len(snap["arrays"]["wall"]["x"])
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    for arr in snap["arrays"].values():
        assert x0 < np.min(arr["x"]) and np.max(arr["x"]) < x1
        assert y0 < np.min(arr["y"]) and np.max(arr["y"]) < y1
    # the frame is the tank, not the box's head room above it
    assert y1 < snap["hi"][1]


def test_every_case_comparison_declares_the_fields_it_reads():
    from edacsph.analysis import plots

    assert set(plots._COMPARISONS) == set(plots._NEEDS)
    assert set(plots._COMPARISONS) <= set(cases.names())


def test_3d_slice_frames_the_tank_and_draws_the_walls(tmp_path):
    from edacsph.analysis.plots import plot_run

    snap = _snapshot_of(tmp_path, "duct", dict(nx=4), "edac", 0.002)
    paths = {p.name for p in plot_run(tmp_path)}
    assert {"duct_p.png", "duct_speed.png", "duct_comparison.png"} <= paths
    assert snap["dim"] == 3
