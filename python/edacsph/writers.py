"""Writers: objects a run calls on a trigger (every k steps), as HOOMD's writers and analysers.

A writer has an ``every`` (its trigger: after every step whose count is a multiple of it, and
at step 0 of a fresh run) and three methods the run calls:

* ``attach(sim)`` once, when the :class:`~edacsph.Simulation` is built (after its first
  evaluation, or after a restart has restored the state): check the scene, open files;
* ``sample(sim)`` on the trigger;
* ``flush(sim)`` when a ``run()`` returns or stops (end, blow-up, signal): make what was
  sampled durable.

:class:`~edacsph.probes.Probes` is one; a force recorder on bodies would be another.
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

__all__ = ["Writer", "check_writers"]


@runtime_checkable
class Writer(Protocol):
    """What a run needs of a writer (see the module docstring)."""

    every: int

    def attach(self, sim: Any) -> None: ...

    def sample(self, sim: Any) -> None: ...

    def flush(self, sim: Any) -> None: ...


def check_writers(writers: Any) -> list[Any]:
    """``writers`` as a list, each one a :class:`Writer` with a positive integer ``every``."""
    if writers is None:
        return []
    out = list(writers) if isinstance(writers, (list, tuple)) else [writers]
    for k, w in enumerate(out):
        if not isinstance(w, Writer):
            raise ValueError(
                f"writers[{k}]: {w!r} is not a writer (it needs every, attach, sample and flush)"
            )
        every = getattr(w, "every", None)
        if not isinstance(every, int) or isinstance(every, bool) or every < 1:
            raise ValueError(f"writers[{k}]: every must be a positive integer, got {every!r}")
    return out
