"""The walls' no-slip ghost velocity, for the schemes that evaluate Adami's wall state from Python
(``System.wall_bc``): Adami's mirror, or the linear one that continues a linear profile through
the wall (docs/schemes.md, "Linear ghost velocity")."""

from __future__ import annotations

import math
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
#: a turning body's offsets in its own frame (at angle 0), turned with it before each use
BODY_OFFSETS = ("dwx0", "dwy0")


def _turns(body: Any) -> bool:
    m = body.motion
    return getattr(m, "rotation", None) is not None or bool(getattr(m, "rotates", False))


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
        """The offset columns (linear ghost velocity only), and the body-frame ones when a body
        turns."""
        if not self.linear_ghost:
            return {}
        names = OFFSETS[:dim] + (BODY_OFFSETS if getattr(self, "_turning", ()) else ())
        return {k: 0.0 for k in names}

    def snapshot_layout(self, dim: int) -> dict[str, dict[str, str]]:
        layout = super().snapshot_layout(dim)  # type: ignore[misc]
        if self.linear_ghost:  # found on the start lattice: a restart keeps them
            layout["wall"].update({k: "state" for k in OFFSETS[:dim]})
        return layout

    def body_layout(self, name: str) -> dict[str, str]:
        """A turning body's body-frame offsets are state: a restart turns the same ones."""
        turning = [b.name for b in getattr(self, "_turning", ())]
        return {k: "state" for k in BODY_OFFSETS} if name in turning else {}

    def bind_walls(self, scene: Any) -> None:
        """Keep the scene's walls for the offsets, and its bodies that turn: their offsets are
        kept in the body's frame and turned with it (a translating body keeps its own)."""
        self._ghost_wall = scene.wall
        self._offsets_found = False
        self._turning: list[Any] = []
        if not self.linear_ghost:  # no d_floor: files of Adami runs stay as they were
            return
        self.p["d_floor"] = 0.5 * self.p["dx"]  # the least distance of the fluid's mean
        self._turning = [b for b in getattr(scene, "bodies", {}).values() if _turns(b)]

    def wall_state(self, system: Any, clamp_p: bool) -> None:
        """Adami's wall pressure and the ghost velocity; the linear one finds the offsets on a
        scene's first evaluation (the start lattice), unless the scene set them (a case that
        knows its surfaces, e.g. the cylinder's) or a restart brought them: any nonzero offset
        keeps them all. A turning body's offsets are its body-frame ones turned by its angle."""
        d_floor = self.p.get("d_floor", 0.0)
        if d_floor > 0.0 and not self._offsets_found:
            self._offsets_found = True
            wall = self._ghost_wall
            names = OFFSETS[: self.dim]
            if wall is not None and len(wall) and not any(np.any(wall[k] != 0.0) for k in names):
                system.wall_surface_offsets(d_floor)
            for body in self._turning:  # to the body's frame, unless a restart brought it
                sl = slice(body.start, body.stop)
                if not (np.any(wall["dwx0"][sl] != 0.0) or np.any(wall["dwy0"][sl] != 0.0)):
                    self._turn(body, "dwx", "dwy", "dwx0", "dwy0", -body.angle)
        for body in self._turning:
            self._turn(body, "dwx0", "dwy0", "dwx", "dwy", body.angle)
        system.wall_bc(self.p["g"], clamp_p, d_floor)

    def _turn(self, body: Any, ax: str, ay: str, bx: str, by: str, angle: float) -> None:
        """(bx, by) = R(angle) (ax, ay) over the body's particles."""
        wall, sl = self._ghost_wall, slice(body.start, body.stop)
        cs, sn = math.cos(angle), math.sin(angle)
        x, y = np.array(wall[ax][sl]), np.array(wall[ay][sl])
        wall[bx][sl] = cs * x - sn * y
        wall[by][sl] = sn * x + cs * y
