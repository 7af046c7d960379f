"""Slow checks (pytest -m slow): without the eta floor EDAC converges at about second order on
the channel flows, and the seed form matches the journal form.

With eta = 1e-4, max |u - u_exact| / U at nx = 10, 20, 40: the bounds sit about 25 % above this
code's errors and the minimum orders about a tenth below the observed ones.
"""

from __future__ import annotations

import math

import pytest
from conftest import run_channel_errors

pytestmark = pytest.mark.slow


@pytest.mark.parametrize(
    "case,t,bounds,min_order",
    [
        ("poiseuille", 100.0, (0.0183, 0.0052, 0.0016), 1.6),
        ("couette", 2.0, (0.031, 0.0071, 0.0018), 1.9),
    ],
)
def test_second_order_without_eta_floor(case, t, bounds, min_order):
    errs = [run_channel_errors(case, nx, eta=1e-4, times=(2.0, 100.0))[t] for nx in (10, 20, 40)]
    for e, b in zip(errs, bounds):
        assert e < b
    assert math.log(errs[0] / errs[2]) / math.log(4) > min_order


@pytest.mark.parametrize("case", ["poiseuille", "couette"])
def test_seed_form_matches_journal_form(case):
    j = run_channel_errors(case, 20, times=(2.0, 100.0))
    s = run_channel_errors(case, 20, form="seed", times=(2.0, 100.0))
    for t in (2.0, 100.0):
        assert abs(j[t] - s[t]) < 0.1 * j[t]
