"""Scenes that are not built-in cases, scripted through the public API only (examples/): each is
checked against its analytic solution at a small size."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples"))

import elliptical_drop  # noqa: E402
import gresho_chan  # noqa: E402
import sloshing_tank_3d  # noqa: E402


def test_elliptical_drop_semi_axis_follows_the_ode():
    """nx = 20 (about 310 particles), t = 0.0038: semi-major axis within 1 % of the ODE's 1.4392,
    several times the error this resolution gives (which hardly changes at nx = 40)."""
    r = elliptical_drop.run(small=True)
    assert r["b_exact"] == pytest.approx(1.4392, abs=2e-4)  # the analytic.md table
    assert r["error"] < 0.01


def test_gresho_chan_vortex_holds():
    """nx = 32, t = 0.2: L1 error of v_phi under 4 % of its mean, about half as much again as
    the error of this short run; the error grows with time as the kinks of the profile at r = 0.2
    and 0.4 are smoothed, so the bound holds for this end time only."""
    r = gresho_chan.run(small=True)
    assert r["l1"] < 0.04
    assert 0.8 < r["peak"] < 1.0


def test_examples_are_short():
    for name in (
        "elliptical_drop.py",
        "gresho_chan.py",
        "hydrostatic_tank.py",
        "sloshing_tank_3d.py",
    ):
        code = [
            ln
            for ln in (Path(__file__).resolve().parents[2] / "examples" / name)
            .read_text()
            .splitlines()
            if ln.strip() and not ln.strip().startswith("#")
        ]
        assert len(code) <= 60, name


@pytest.mark.slow
def test_sloshing_tank_3d_period_follows_linear_theory():
    """nx = 20 (dx = 0.05, about 2100 fluid particles), A/d = 0.1, to 1.2 periods: the first
    mode's period from the probes within 5 % of linear theory's 1.182 s, about twice the
    shortfall of this coarse run's period."""
    r = sloshing_tank_3d.run()
    assert r["period"] == pytest.approx(1.182, abs=1e-3)
    assert abs(r["measured"] - r["period"]) < 0.05 * r["period"]
