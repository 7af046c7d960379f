"""Importing edacsph chooses how waiting OpenMP threads wait: a bounded spin when the cores the run
will use are free of other work, else sleep at once; a user's own choice is kept. The one-thread
threshold for small scenes follows the choice."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import pytest

from edacsph import _wait

PROBE = (
    "import json, os, edacsph; print(json.dumps(dict(chosen=edacsph.wait_policy(), "
    "policy=os.environ.get('OMP_WAIT_POLICY'), spin=os.environ.get('GOMP_SPINCOUNT'), "
    "serial=edacsph.serial_below())))"
)


def _after_import(**env_over: str) -> dict:
    env = {
        k: v
        for k, v in os.environ.items()
        # a user's fresh environment: not this process's choice (and its mark) inherited
        if k
        not in (
            "OMP_WAIT_POLICY",
            "GOMP_SPINCOUNT",
            "EDACSPH_SERIAL_BELOW",
            "OMP_NUM_THREADS",
            _wait.MARK,
        )
    }
    env.update(env_over)
    out = subprocess.run(
        [sys.executable, "-c", PROBE], env=env, capture_output=True, text=True, check=True
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_the_environment_says_what_was_chosen():
    got = _after_import()
    assert got["chosen"] in ("spin", "sleep")  # which one depends on the machine's load now
    if got["chosen"] == "spin":
        assert got["spin"] == str(_wait.SPIN_ROUNDS) and got["policy"] is None
        assert got["serial"] == 500
    else:
        assert got["policy"] == "PASSIVE" and got["spin"] is None
        assert got["serial"] == 5000


def test_a_busy_machine_gets_sleeping_waiters():
    # one process spinning on a core: every core cannot be free for the run's threads
    busy = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        time.sleep(0.3)
        got = _after_import()
    finally:
        busy.kill()
        busy.wait()
    assert got == dict(chosen="sleep", policy="PASSIVE", spin=None, serial=5000)


@pytest.mark.parametrize(
    "env,policy,spin,serial",
    [
        ({"OMP_WAIT_POLICY": "ACTIVE"}, "ACTIVE", None, 500),
        ({"OMP_WAIT_POLICY": "PASSIVE"}, "PASSIVE", None, 5000),
        ({"GOMP_SPINCOUNT": "1000"}, None, "1000", 500),
        ({"GOMP_SPINCOUNT": "0"}, None, "0", 5000),
    ],
)
def test_user_choice_kept(env, policy, spin, serial):
    got = _after_import(**env)
    assert got == dict(chosen="user", policy=policy, spin=spin, serial=serial)


def test_an_explicit_threshold_wins_over_the_policy():
    assert _after_import(EDACSPH_SERIAL_BELOW="77")["serial"] == 77


@pytest.mark.parametrize(
    "others,threads,cores,spin",
    [
        (0.0, 2, 2, True),
        (0.4, 2, 2, True),  # a process now and then: half a process of slack
        (1.0, 2, 2, False),
        (1.0, 1, 2, True),
        (2.0, 4, 8, True),
        (5.0, 4, 8, False),
        (None, 1, 64, False),  # load unknown: sleep
    ],
)
def test_spin_only_where_the_threads_fit_beside_the_others(others, threads, cores, spin):
    assert _wait.should_spin(others, threads, cores) is spin


def test_choose_sets_the_environment_it_is_given():
    env: dict[str, str] = {"OMP_NUM_THREADS": "1"}
    assert _wait.choose(env, sample=lambda: 0.0) == "spin"
    spin = {"GOMP_SPINCOUNT": str(_wait.SPIN_ROUNDS), _wait.MARK: "spin"}
    assert env == {"OMP_NUM_THREADS": "1", **spin}
    env = {}
    assert _wait.choose(env, sample=lambda: 1e6) == "sleep"
    assert env == {"OMP_WAIT_POLICY": "PASSIVE", _wait.MARK: "sleep"}
    env = {"GOMP_SPINCOUNT": "5"}
    assert _wait.choose(env, sample=lambda: 0.0) == "user"
    assert env == {"GOMP_SPINCOUNT": "5"}


def test_an_inherited_choice_is_made_again():
    # a process started from one that imported edacsph inherits its choice, marked
    env = {"OMP_WAIT_POLICY": "PASSIVE", _wait.MARK: "sleep"}
    assert _wait.choose(env, sample=lambda: 0.0) in ("spin", "user")
    assert "OMP_WAIT_POLICY" not in env
    # the mark with a setting the user changed since: the user's
    env = {"OMP_WAIT_POLICY": "ACTIVE", _wait.MARK: "sleep"}
    assert _wait.choose(env, sample=lambda: 0.0) == "user"
    assert env == {"OMP_WAIT_POLICY": "ACTIVE"}


def test_without_choice_gives_a_peer_its_own_default():
    env = {"PATH": "/bin", "GOMP_SPINCOUNT": str(_wait.SPIN_ROUNDS), _wait.MARK: "spin"}
    assert _wait.without_choice(env) == {"PATH": "/bin"}
    assert _wait.without_choice({"OMP_WAIT_POLICY": "ACTIVE"}) == {"OMP_WAIT_POLICY": "ACTIVE"}


def test_a_child_of_an_edacsph_process_chooses_again():
    # the parent chose: the child does not take that for a user's choice
    code = "import subprocess, sys, edacsph; subprocess.run([sys.executable, '-c', sys.argv[1]])"
    env = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT")}
    out = subprocess.run(
        [sys.executable, "-c", code, PROBE], env=env, capture_output=True, text=True, check=True
    )
    assert json.loads(out.stdout.strip().splitlines()[-1])["chosen"] in ("spin", "sleep")


@pytest.mark.parametrize(
    "raw,threads", [("3", 3), ("2,1", 2), ("", None), ("0", None), ("many", None)]
)
def test_threads_asked(raw, threads):
    assert _wait.threads_asked({"OMP_NUM_THREADS": raw}) == (threads or _wait.cores())


def test_runnable_others_reads_a_count():
    n = _wait.runnable_others(samples=3, gap=0.0)
    assert n is None or n >= 0.0
