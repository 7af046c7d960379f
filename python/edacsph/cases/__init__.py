"""Built-in cases. Each is a module with ``NAME``, ``DESCRIPTION``, ``DEFAULTS``, ``make(...)``
returning a :class:`~edacsph.scene.Scene`, and ``errors(scene, t)`` against its exact solution."""

from __future__ import annotations

from types import ModuleType

from . import cavity, couette, dam_break, poiseuille, taylor_green

CASES: dict[str, ModuleType] = {
    m.NAME: m for m in (taylor_green, poiseuille, couette, cavity, dam_break)
}


def get(name: str) -> ModuleType:
    """The case module called ``name``, or ValueError listing the known cases."""
    key = str(name).strip().lower().replace("-", "_")
    if key not in CASES:
        raise ValueError(f"unknown case {name!r}; choose one of {', '.join(CASES)}")
    return CASES[key]


def names() -> list[str]:
    return list(CASES)


def scheme_options(case: str | ModuleType, scheme: str) -> dict:
    """The options a case needs for a scheme (e.g. h/dx = 1.3 for the dam break); a user's
    options override them."""
    mod = get(case) if isinstance(case, str) else case
    return dict(getattr(mod, "SCHEME_OPTIONS", {}).get(scheme, {}))
