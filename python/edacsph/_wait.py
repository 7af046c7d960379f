"""How the core's OpenMP threads wait between parallel loops, chosen once, when edacsph is imported.

A step runs a dozen parallel loops, with barriers inside some. A thread that sleeps while it waits
must be woken for the next loop, and on a virtual machine whose other core has gone idle that wake
takes tens of microseconds, which at a few thousand particles is more than the loop it wakes for
(benchmarks/results/README.md, "Waiting threads"). A spinning waiter, though, takes a core from
other work, and on a machine busy with other processes it slows both: spinning without a bound
(``OMP_WAIT_POLICY=ACTIVE``) made two threads run many times slower than one there.

So the waiters spin for a short, bounded time (``GOMP_SPINCOUNT``, :data:`SPIN_ROUNDS` rounds:
about as long as one wake costs), then sleep; and only when the cores the run will use
are free of other work when edacsph is imported. Otherwise they sleep at once
(``OMP_WAIT_POLICY=PASSIVE``). A user's own ``OMP_WAIT_POLICY`` or ``GOMP_SPINCOUNT`` is kept.
The runtime reads these variables once, when the core is loaded, so importing this module makes
the choice and ``edacsph/__init__.py`` imports it before the core. Which way was chosen: :func:`wait_policy`.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, MutableMapping

#: GOMP_SPINCOUNT when spinning: rounds of the runtime's spin loop before a waiter sleeps
SPIN_ROUNDS = 3000

_USER_VARIABLES = ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT")
#: set beside the variables chosen here: a process started from this one inherits them, and must
#: tell them from a user's (a user who sets the very value chosen here in such a process, and keeps
#: the mark, is taken for this module's choice)
MARK = "EDACSPH_WAIT_CHOSEN"
_SETTINGS = {"spin": {"GOMP_SPINCOUNT": str(SPIN_ROUNDS)}, "sleep": {"OMP_WAIT_POLICY": "PASSIVE"}}


def _forget_choice(env: MutableMapping[str, str]) -> None:
    """Remove from env the settings an earlier choice made (by the mark), if they are unchanged."""
    mark = env.pop(MARK, None)
    own = _SETTINGS.get(mark or "")
    if own is None:
        return
    present = {k: env[k] for k in _USER_VARIABLES if k in env}
    if present == own:
        for k in own:
            del env[k]


def without_choice(environ: MutableMapping[str, str] | None = None) -> dict[str, str]:
    """A copy of the environment (this process's by default) without the wait policy edacsph
    chose at import: for starting another program that should wait as its own default says (a
    peer code in a benchmark); an edacsph started from here chooses anew in any case."""
    env = dict(os.environ if environ is None else environ)
    _forget_choice(env)
    return env


def _own_runnable() -> int:
    """This process's threads that are runnable now (this one among them)."""
    n = 0
    for task in os.listdir("/proc/self/task"):
        try:
            with open(f"/proc/self/task/{task}/stat") as fh:
                # the state follows the command name, which is in parentheses
                n += fh.read().rpartition(")")[2].split()[0] == "R"
        except (OSError, IndexError):
            continue  # a thread that has just ended
    return max(n, 1)


def runnable_others(samples: int = 10, gap: float = 0.0005) -> float | None:
    """Runnable threads of other processes now, averaged over a few milliseconds
    (``/proc/loadavg``'s count of runnable tasks less this process's own: a library's pool that
    spins for a while after it starts, such as OpenBLAS's when NumPy is imported, is not other
    work); None where the counts cannot be read."""
    counts = []
    try:
        for k in range(samples):
            with open("/proc/loadavg") as fh:
                total = int(fh.read().split()[3].split("/")[0])
            counts.append(max(0, total - _own_runnable()))
            if k + 1 < samples:
                time.sleep(gap)
    except (OSError, ValueError, IndexError):
        return None
    return sum(counts) / len(counts)


def cores() -> int:
    """Cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def threads_asked(environ: MutableMapping[str, str]) -> int:
    """The threads the core will start with: ``OMP_NUM_THREADS`` (its first level) or every
    core."""
    raw = environ.get("OMP_NUM_THREADS", "").split(",")[0].strip()
    try:
        n = int(raw)
    except ValueError:
        return cores()
    return n if n > 0 else cores()


def should_spin(others: float | None, threads: int, ncores: int) -> bool:
    """Spin when ``threads`` threads fit on the cores beside the ``others`` runnable processes
    (half a process of slack); never when the load is unknown."""
    return others is not None and others + threads <= ncores + 0.5


def choose(
    environ: MutableMapping[str, str] | None = None,
    sample: Callable[[], float | None] = runnable_others,
) -> str:
    """Set the wait policy in ``environ`` (the process environment by default) unless the user
    set one; returns ``"spin"`` (bounded spin), ``"sleep"`` (PASSIVE) or ``"user"``. Settings
    inherited from the edacsph that started this process (marked so) are not a user's: the
    choice is made again."""
    env = os.environ if environ is None else environ
    _forget_choice(env)  # inherited from the edacsph that started this process: choose anew
    if any(v in env for v in _USER_VARIABLES):
        return "user"
    chosen = "spin" if should_spin(sample(), threads_asked(env), cores()) else "sleep"
    env.update(_SETTINGS[chosen])
    env[MARK] = chosen
    return chosen


_chosen: str | None = None


def choose_once() -> str:
    """:func:`choose` for this process, the first time only."""
    global _chosen
    if _chosen is None:
        _chosen = choose()
    return _chosen


def spinning(environ: MutableMapping[str, str] | None = None) -> bool:
    """Whether waiting threads spin before they sleep in this process (by this module's choice or
    the user's)."""
    env = os.environ if environ is None else environ
    policy = env.get("OMP_WAIT_POLICY", "").strip().upper()
    if policy == "PASSIVE":
        return False
    return policy == "ACTIVE" or env.get("GOMP_SPINCOUNT", "0").strip() not in ("", "0")


def wait_policy() -> str:
    """How the core's waiting threads wait in this process: ``"spin"`` (for a bounded time, then
    sleep: the cores were free at import), ``"sleep"`` (at once: the cores were busy with other
    work, or their load unknown) or ``"user"`` (``OMP_WAIT_POLICY`` or ``GOMP_SPINCOUNT`` was set
    before import, and is kept)."""
    return choose_once()


choose_once()  # at import: edacsph/__init__.py imports this module before the core
