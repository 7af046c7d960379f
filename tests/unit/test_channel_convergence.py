"""EDAC against the start-up series solutions of Poiseuille and Couette flow: three resolutions,
one time in the transient (t = 2) and steady state (t = 100); each asserts an error bound at
every resolution and an observed order of convergence (journal form, eta = 0.01, quintic h = dx,
3 wall layers; max |u - u_exact| / U). The steady errors at nx = 10 and 20 beside PySPH's:
benchmarks/results/README.md, "Speed and accuracy against PySPH".

The steady errors converge at below first order: the regulariser eta h^2 in
F_ij/(r^2 + eta h^2) weakens the viscous term by about 1 % at the nearest neighbours, independent
of resolution. With eta = 1e-4 the steady Poiseuille error converges at nearly second order; that
check and the seed form are in tests/validation (pytest -m slow).
"""

from __future__ import annotations

import math

import pytest
from conftest import run_channel_errors

RESOLUTIONS = (10, 20, 40)
TIMES = (2.0, 100.0)

# Bounds: this code's errors at each resolution with a 25 % margin, so a regression trips them
# and round-off or compiler differences do not; minimum orders about a fifth below the observed.
BOUNDS = {
    ("poiseuille", 2.0): (0.0123, 0.0040, 0.0012),
    ("poiseuille", 100.0): (0.0253, 0.0125, 0.0091),
    ("couette", 2.0): (0.033, 0.0091, 0.0038),
    ("couette", 100.0): (5.8e-4, 3.2e-4, 1.75e-4),
}
MIN_ORDER = {
    ("poiseuille", 2.0): 1.4,
    ("poiseuille", 100.0): 0.6,
    ("couette", 2.0): 1.3,
    ("couette", 100.0): 0.7,
}


@pytest.fixture(scope="module")
def measured():
    return {
        case: {nx: run_channel_errors(case, nx, TIMES) for nx in RESOLUTIONS}
        for case in ("poiseuille", "couette")
    }


def observed_order(e_coarse: float, e_fine: float, ratio: float) -> float:
    return math.log(e_coarse / e_fine) / math.log(ratio)


@pytest.mark.parametrize("case", ["poiseuille", "couette"])
@pytest.mark.parametrize("t", TIMES)
def test_error_bound_and_order(measured, case, t):
    errs = [measured[case][nx][t] for nx in RESOLUTIONS]
    for nx, e, bound in zip(RESOLUTIONS, errs, BOUNDS[(case, t)]):
        assert e < bound, f"{case} t={t} nx={nx}: error {e:.3e} above {bound:.3e}"
    assert errs[0] > errs[1] > errs[2], f"{case} t={t}: errors do not fall: {errs}"
    order = observed_order(errs[0], errs[-1], RESOLUTIONS[-1] / RESOLUTIONS[0])
    assert order > MIN_ORDER[(case, t)], f"{case} t={t}: observed order {order:.2f}"
