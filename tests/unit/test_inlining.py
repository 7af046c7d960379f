"""The kernel profiles are inlined into the pair loops: a call left in a row loop makes it run
scalar (edac-tv's rate stage took more than twice as long when GCC called
QuinticSpline::dwdq out of line). The built core must hold no out-of-line copy of them."""

from __future__ import annotations

import re
import shutil
import subprocess

import pytest

from edacsph import _core

SHAPES = ("CubicSpline", "QuinticSpline", "WendlandC2", "WendlandC4")


@pytest.mark.skipif(shutil.which("nm") is None, reason="needs nm (binutils)")
def test_no_kernel_profile_is_left_out_of_line():
    out = subprocess.run(
        ["nm", "-C", "--defined-only", _core.__file__], capture_output=True, text=True, check=True
    ).stdout
    pattern = re.compile(rf"edacsph::(?:{'|'.join(SHAPES)})::(?:w|dwdq)\(double\)")
    assert "run_terms" in out  # the symbols are there to be read
    assert not pattern.findall(out)
