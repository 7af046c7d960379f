"""An output directory owned by one run at a time.

A run claims its directory before it writes: an advisory lock (``fcntl.flock`` on
``.edacsph.lock``, released when the run ends, when its process exits or is killed) keeps a second
run out while the first writes, and the directory must hold no snapshot of another run (each
snapshot carries its run's ``run_id``) unless the caller asked to overwrite, in which case the
other run's snapshots and index are removed. Files that only look like snapshots (``notes_000001.h5``
of another program) are left alone and never indexed.
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path

from . import validate
from .hdf5 import list_checkpoints, list_snapshots
from .xdmf import entry_from_file

LOCK_NAME = ".edacsph.lock"


class RunDir:
    """The output directory ``directory`` of run ``run_id``."""

    def __init__(
        self, directory: str | os.PathLike, run_id: str, legacy_case: str | None = None
    ) -> None:
        """``legacy_case``: a restart from a snapshot written before snapshots carried a run id
        counts that case's snapshots without a run id as its own run's."""
        self._lock = None
        self.directory = Path(directory)
        self.run_id = validate.check_name(run_id, "run_id")
        self.legacy_case = legacy_case

    @property
    def locked(self) -> bool:
        return self._lock is not None

    def claim(self, *, overwrite: bool = False, upto: int | None = None) -> dict[int, str]:
        """Lock the directory and check what it holds; returns the index entries {step: entry}
        of this run's own snapshots there up to step ``upto`` (a restart continuing its run),
        each file read once. ValueError when another process holds the lock, or when the
        directory holds another run's snapshots and ``overwrite`` is False."""
        self._acquire()
        try:
            return self._survey(overwrite, upto)
        except BaseException:
            self.release()
            raise

    def release(self) -> None:
        if self._lock is not None:
            self._lock.close()  # closing the descriptor drops the flock
            self._lock = None

    def __del__(self) -> None:  # a Simulation dropped without close(): let the folder go
        self.release()

    def _acquire(self) -> None:
        if self._lock is not None:
            return
        path = self.directory / LOCK_NAME
        try:
            fh = open(path, "a+")  # noqa: SIM115 - held open for the run's lifetime
        except OSError as exc:
            raise ValueError(f"output directory {self.directory} is not writable: {exc}") from None
        try:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            fh.seek(0)
            holder = fh.read(64).strip() or "unknown"
            fh.close()
            if holder == str(os.getpid()):
                raise ValueError(
                    f"output directory {self.directory} is in use by another Simulation of this "
                    "process (call its close(), or let it go, before starting another run there)"
                ) from None
            raise ValueError(
                f"output directory {self.directory} is in use by another run (process "
                f"{holder}); wait for it to end or choose another directory"
            ) from None
        fh.seek(0)
        fh.truncate()
        fh.write(f"{os.getpid()}\n")
        fh.flush()
        self._lock = fh

    def _survey(self, overwrite: bool, upto: int | None) -> dict[int, str]:
        own: dict[int, str] = {}
        others: list[tuple[Path, str]] = []
        checkpoints: list[tuple[Path, str]] = []  # another run's, in checkpoints/
        for p in list_snapshots(self.directory):
            try:
                with validate.open_snapshot(p) as f:
                    if "format_version" not in f.attrs or "case" not in f.attrs:
                        continue  # not an edacsph snapshot: not ours to judge or remove
                    rid = f.attrs.get("run_id")
                    rid = rid.decode() if isinstance(rid, bytes) else rid
                    case = f.attrs["case"]
                    case = case.decode() if isinstance(case, bytes) else str(case)
                    legacy = (
                        rid is None and self.legacy_case is not None and case == self.legacy_case
                    )
                    if rid != self.run_id and not legacy:
                        others.append((p, case))
                        continue
                    step, entry = entry_from_file(p, f)
            except (ValueError, OSError, RuntimeError, KeyError):
                continue  # unreadable: neither this run's nor a run's we could recognise
            if upto is None or step <= upto:
                own[step] = entry
        for p in list_checkpoints(self.directory):  # checkpoints/: never indexed
            try:
                with validate.open_snapshot(p) as f:
                    if "format_version" not in f.attrs or "case" not in f.attrs:
                        continue  # not an edacsph file: left alone
                    rid = f.attrs.get("run_id")
                    rid = rid.decode() if isinstance(rid, bytes) else rid
                    case = f.attrs["case"]
                    case = case.decode() if isinstance(case, bytes) else str(case)
            except (ValueError, OSError, RuntimeError, KeyError):
                continue
            if rid != self.run_id and not (rid is None and case == self.legacy_case):
                checkpoints.append((p, case))
        if (others or checkpoints) and not overwrite:
            listed = others or checkpoints
            names = ", ".join(p.name for p, _ in listed[:2]) + (", ..." if len(listed) > 2 else "")
            n_chk = len(checkpoints)
            what = f"{len(others)} snapshots" + (
                f" and {n_chk} checkpoint{'s' if n_chk != 1 else ''}" if n_chk else ""
            )
            raise ValueError(
                f"output directory {self.directory} holds {what} of another "
                f"run ({names}); choose another directory, or overwrite them (--overwrite; "
                "Python: overwrite=True)"
            )
        for p, case in others + checkpoints:
            p.unlink(missing_ok=True)
            try:
                (self.directory / f"{validate.check_name(case, 'case')}.xmf").unlink(
                    missing_ok=True
                )
            except ValueError:
                pass
        return own
