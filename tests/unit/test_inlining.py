"""The kernel profiles are inlined into the pair loops: a call left in a row loop makes it run
scalar (edac-tv's rate stage took more than twice as long when GCC called
QuinticSpline::dwdq out of line). The built core must hold no out-of-line copy of them.

An installed core is stripped (no symbol table to read), so the test skips there; the sanitizer
build of ``.ci/sanitize`` keeps its symbols and runs it."""

from __future__ import annotations

import os
import re
import shutil
import subprocess

import pytest

from edacsph import _core

SHAPES = ("CubicSpline", "QuinticSpline", "WendlandC2", "WendlandC4")


@pytest.mark.skipif(shutil.which("nm") is None, reason="needs nm (binutils)")
def test_no_kernel_profile_is_left_out_of_line():
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}  # nm is not instrumented
    out = subprocess.run(
        ["nm", "-C", "--defined-only", _core.__file__],
        capture_output=True,
        text=True,
        env=env,
    ).stdout
    if "run_terms" not in out:
        pytest.skip("the core carries no symbol table (stripped at install)")
    pattern = re.compile(rf"edacsph::(?:{'|'.join(SHAPES)})::(?:w|dwdq)\(double\)")
    assert not pattern.findall(out)
