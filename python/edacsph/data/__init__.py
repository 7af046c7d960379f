"""Reference data shipped with the package (see README.md here).

Dam-break surge fronts (``dambreak_front_*.csv``, read by ``edacsph.cases.dam_break.reference``).

``ghia1982(re)`` loads the lid-driven cavity centreline tables of Ghia, Ghia & Shin (1982),
J. Comput. Phys. 48, 387-411, Tables I (u along x = 0.5) and II (v along y = 0.5), for
Re = 100, 400, 1000, 3200, 5000, 7500, 10000. The files in ``ghia1982/`` are the project's
cross-checked transcription (see ``ghia1982/README.md``), not the reference implementation's copy
(which has a dropped digit at Re = 7500 and a different value at Re = 400).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from importlib import resources

import numpy as np

__all__ = ["GHIA_RE", "SUSPECT", "GhiaTable", "ghia1982", "reference_file"]

#: Reynolds numbers tabulated by Ghia, Ghia & Shin (1982)
GHIA_RE = (100, 400, 1000, 3200, 5000, 7500, 10000)


@dataclass(frozen=True)
class GhiaTable:
    """One Reynolds number of Ghia et al. (1982); non-dimensional (lid speed 1, side 1).

    y, u : u(0.5, y) at 17 heights, ascending (Table I)
    x, v : v(x, 0.5) at 17 abscissae, ascending (Table II)
    suspect_u, suspect_v : True where the published value is flagged as implausible although every
        transcription agrees (``ghia1982_flags.csv``); error norms should leave these out
    """

    re: int
    y: np.ndarray
    u: np.ndarray
    x: np.ndarray
    v: np.ndarray
    suspect_u: np.ndarray
    suspect_v: np.ndarray


def _files():
    return resources.files(__name__).joinpath("ghia1982")


def _read_pairs(name: str) -> tuple[np.ndarray, np.ndarray]:
    with _files().joinpath(name).open("r", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    data = np.array([[float(a), float(b)] for a, b in rows[1:]])
    return data[:, 0], data[:, 1]


#: Entries left out of error norms, as (Re, line, coordinate): published values that every
#: transcription agrees on but that do not fit their neighbours (Re 3200 u at y = 0.4531,
#: Re 400 v at x = 0.9063), and the disputed sign of Re 10000 u at y = 0.5. All three are listed,
#: with the reasons, in ghia1982/ghia1982_flags.csv.
SUSPECT = frozenset({(3200, "u", 0.4531), (400, "v", 0.9063), (10000, "u", 0.5)})


def ghia1982(re: float = 100) -> GhiaTable:
    """The Ghia, Ghia & Shin (1982) centreline table for Reynolds number ``re``."""
    try:
        key = int(re)
    except (TypeError, ValueError):
        raise ValueError(f"re must be a number, got {re!r}") from None
    if key != re or key not in GHIA_RE:
        raise ValueError(
            f"Ghia et al. (1982) tabulate Re = {', '.join(map(str, GHIA_RE))}; got {re!r}"
        )
    y, u = _read_pairs(f"ghia_u_Re{key}.csv")
    x, v = _read_pairs(f"ghia_v_Re{key}.csv")
    su = np.array([(key, "u", round(float(c), 4)) in SUSPECT for c in y])
    sv = np.array([(key, "v", round(float(c), 4)) in SUSPECT for c in x])
    return GhiaTable(key, y, u, x, v, su, sv)


def reference_file(name: str):
    """A Traversable for a shipped Ghia file (e.g. ``"ghia1982_flags.csv"``)."""
    return _files().joinpath(name)
