"""The walls' no-slip ghost velocity, for the schemes that evaluate Adami's wall state from Python
(``System.wall_bc``): Adami's mirror, or the linear one that continues a linear profile through
the wall (docs/schemes.md, "Linear ghost velocity")."""

from __future__ import annotations

from typing import Any

import numpy as np

from .options import Option

GHOST_VELOCITY = Option(
    "ghost_velocity",
    str,
    "the walls' no-slip ghost velocity: adami (2 u_w less the fluid's Shepard mean) or linear "
    "(the fluid's mean mirrored by the ratio of the wall particle's and the mean's distances from "
    "the surface: a linear profile is continued through the wall)",
    choices=("adami", "linear"),
)

#: the wall columns of the linear ghost velocity: each wall particle less its foot on the surface
OFFSETS = ("dwx", "dwy", "dwz")


class GhostVelocity:
    """Mixin of a scheme with the ``ghost_velocity`` option. The scheme sets
    ``self.ghost_velocity`` in its constructor, adds :meth:`ghost_wall_properties` to its wall
    properties, calls :meth:`bind_walls` from ``configure`` and :meth:`wall_state` where it
    would call ``system.wall_bc``."""

    ghost_velocity: str = "adami"
    dim: int
    p: dict[str, Any]

    @property
    def linear_ghost(self) -> bool:
        return self.ghost_velocity == "linear"

    def ghost_wall_properties(self, dim: int) -> dict[str, float]:
        """The offset columns (linear ghost velocity only)."""
        return {k: 0.0 for k in OFFSETS[:dim]} if self.linear_ghost else {}

    def snapshot_layout(self, dim: int) -> dict[str, dict[str, str]]:
        layout = super().snapshot_layout(dim)  # type: ignore[misc]
        if self.linear_ghost:  # found on the start lattice: a restart keeps them
            layout["wall"].update({k: "state" for k in OFFSETS[:dim]})
        return layout

    def bind_walls(self, scene: Any) -> None:
        """Keep the scene's walls for the offsets and refuse bodies that rotate (their offsets
        are found once and would not turn with them; translating bodies keep theirs)."""
        self._ghost_wall = scene.wall
        self._offsets_found = False
        if not self.linear_ghost:  # no d_floor: files of Adami runs stay as they were
            return
        self.p["d_floor"] = 0.5 * self.p["dx"]  # the least distance of the fluid's mean
        for name, body in getattr(scene, "bodies", {}).items():
            m = body.motion
            if getattr(m, "rotation", None) is not None or getattr(m, "rotates", False):
                raise ValueError(
                    f"scheme {getattr(self, 'name', '?')!r} with ghost_velocity='linear': body "
                    f"{name!r} rotates, but the wall offsets are found once and would not turn "
                    "with it; use ghost_velocity='adami'"
                )

    def wall_state(self, system: Any, clamp_p: bool) -> None:
        """Adami's wall pressure and the ghost velocity; the linear one finds the offsets on a
        scene's first evaluation (the start lattice), unless the scene set them (a case that
        knows its surfaces, e.g. the cylinder's) or a restart brought them: any nonzero offset
        keeps them all."""
        d_floor = self.p.get("d_floor", 0.0)
        if d_floor > 0.0 and not self._offsets_found:
            self._offsets_found = True
            wall = self._ghost_wall
            names = OFFSETS[: self.dim]
            if wall is not None and len(wall) and not any(np.any(wall[k] != 0.0) for k in names):
                system.wall_surface_offsets(d_floor)
        system.wall_bc(self.p["g"], clamp_p, d_floor)
