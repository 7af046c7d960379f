"""Importing edacsph makes waiting OpenMP threads sleep unless the user chose a policy."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

PROBE = "import os, edacsph; print(os.environ.get('OMP_WAIT_POLICY'))"


def _policy_after_import(**env_over: str) -> str:
    env = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT")}
    env.update(env_over)
    out = subprocess.run(
        [sys.executable, "-c", PROBE], env=env, capture_output=True, text=True, check=True
    )
    return out.stdout.strip()


def test_passive_by_default():
    assert _policy_after_import() == "PASSIVE"


@pytest.mark.parametrize(
    "env,expected",
    [({"OMP_WAIT_POLICY": "ACTIVE"}, "ACTIVE"), ({"GOMP_SPINCOUNT": "1000"}, "None")],
)
def test_user_choice_kept(env, expected):
    assert _policy_after_import(**env) == expected
