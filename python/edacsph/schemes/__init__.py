"""Schemes by name. ``get(name, **options)`` builds one; unknown names fail with the list."""

from __future__ import annotations

from typing import Any

from .base import Scheme
from .edac import EDAC, EDACTV
from .tvf import TVF
from .wcsph import WCSPH

SCHEMES: dict[str, type[Scheme]] = {
    "edac": EDAC,
    "edac-tv": EDACTV,
    "tvf": TVF,
    "wcsph": WCSPH,
}


def get(name: str | Scheme, **options: Any) -> Scheme:
    if isinstance(name, Scheme):
        return name
    key = str(name).strip().lower()
    if key not in SCHEMES:
        raise ValueError(f"unknown scheme {name!r}; choose one of {', '.join(SCHEMES)}")
    return SCHEMES[key](**options)


def names() -> list[str]:
    return list(SCHEMES)


__all__ = ["EDAC", "EDACTV", "SCHEMES", "TVF", "WCSPH", "Scheme", "get", "names"]
