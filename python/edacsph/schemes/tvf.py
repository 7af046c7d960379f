"""Transport Velocity Formulation (Adami, Hu & Adams 2013, J. Comput. Phys. 241, 292-307).

Weakly compressible SPH for confined flows in which particles are advected with a transport
velocity that a constant background pressure keeps close to a uniform arrangement:

* density by summation, rho_i = m_i sigma_i with sigma_i = sum_j W_ij (fluid and wall sources);
* linear equation of state p = p0 (rho/rho0 - 1), p0 = rho0 c0^2;
* momentum: number-density pressure gradient with the inter-particle averaged pressure, the
  artificial stress A = rho u (x) (u^ - u) (fluid sources), inter-particle averaged viscosity
  (walls through their no-slip ghost velocity) and the body force;
* transport velocity: du^/dt = du/dt - (p_b/m_i) sum_j (V_i^2 + V_j^2) grad_i W_ij,
  p_b = pb_factor * p0;
* walls by Adami, Hu & Adams (2012): extrapolated pressure and ghost velocity; wall density from
  the inverse EOS, rho_w = rho0 (p_w/p0 + 1);
* time integration by kick-drift-kick (eqs. 14-17): one evaluation per step.

The C++ stages are ``number_density``, ``linear_eos``, ``wall_bc``, ``wall_density_from_pressure``
and ``tv_rates`` (without average-pressure shift or pressure rate), stepped by ``kdk_tv_step``.

Wall number density is **not** recomputed (by default): each wall particle keeps the full-lattice
value sigma_w = 1/dx^D, as the reference implementation does. The walls continue the fluid
lattice and never move, so this is their number density; a sum recomputed every step would come
out deficient in the outer wall rows, whose support runs off the end of the wall, and would give
those rows too large a volume V_w = 1/sigma_w in the fluid-wall terms. (The choice hardly
changes the channel and cavity errors.) The fluid's own sigma does include its wall neighbours.
``recompute_wall_sigma=True`` sums the wall sigma every evaluation, as EDAC does.

TVF is for confined flows only: at a free surface summation density and the background pressure
produce a spurious push (missing neighbours), so :meth:`TVF.check_scene` refuses scenes flagged
``free_surface``.
"""

from __future__ import annotations

from typing import Any

from .. import _core
from .base import C0, C0_FACTOR, ETA, HDX, KERNEL, Scheme
from .edac import ALLOW_FREE_SURFACE
from .options import Option
from .walls import GHOST_VELOCITY, GhostVelocity

PB_FACTOR = Option(
    "pb_factor", float, "background pressure p_b = pb_factor p0, p0 = rho0 c0^2 (0 = off)", lo=0.0
)
RECOMPUTE_WALL_SIGMA = Option(
    "recompute_wall_sigma",
    bool,
    "sum the wall number density every evaluation instead of keeping 1/dx^D",
)


class TVF(GhostVelocity, Scheme):
    """Adami, Hu & Adams (2013) transport velocity SPH.

    Parameters
    ----------
    pb_factor : background pressure as a multiple of p0 = rho0 c0^2 (default 1, as the reference
        examples; 0 switches the transport velocity off: particles then move with u)
    recompute_wall_sigma : sum the wall number density every evaluation (as EDAC) instead of
        keeping the lattice value 1/dx^D (default False, see the module notes)
    allow_free_surface : run a scene flagged ``free_surface`` anyway (to study the failure)
    kernel, hdx, c0, c0_factor, eta : as for every scheme (c0 defaults to c0_factor * U)
    ghost_velocity : the walls' no-slip ghost velocity, ``adami`` or ``linear``
        (:mod:`edacsph.schemes.walls`)
    """

    name = "tvf"
    OPTIONS = (
        PB_FACTOR,
        KERNEL,
        HDX,
        C0,
        C0_FACTOR,
        RECOMPUTE_WALL_SIGMA,
        ALLOW_FREE_SURFACE,
        ETA,
        GHOST_VELOCITY,
    )

    def __init__(
        self,
        pb_factor: float = 1.0,
        kernel: str = "quintic",
        hdx: float | None = None,
        c0: float | None = None,
        c0_factor: float = 10.0,
        recompute_wall_sigma: bool = False,
        allow_free_surface: bool = False,
        eta: float = 0.01,
        ghost_velocity: str = "adami",
    ) -> None:
        super().__init__(kernel=kernel, hdx=hdx, c0=c0, c0_factor=c0_factor, eta=eta)
        self.ghost_velocity = str(ghost_velocity)
        self.allow_free_surface = bool(allow_free_surface)
        self.recompute_wall_sigma = bool(recompute_wall_sigma)
        self.pb_factor = float(pb_factor)

    restart_fluid = ("a@hat*",)
    restart_wall = ("sigma",)  # frozen at its lattice value
    derived_fluid = ("p", "rho")  # summation density and its equation of state
    derived_wall = ("p", "rho")  # Adami pressure and the density from it

    def rounded_rates(self, dim: int) -> list[str]:
        # the first kick adds dt/2 a to u: a must stay float64 for exact momentum conservation;
        # the transport accelerations only move particles
        return [n for n in self.stored_rates(dim) if n not in ("au", "av", "aw")]

    def fluid_properties(self, dim: int) -> dict[str, float]:
        props = dict(p=0.0, sigma=0.0)
        for names in (("au", "av", "aw"), ("uhat", "vhat", "what"), ("auhat", "avhat", "awhat")):
            props.update({k: 0.0 for k in names[:dim]})
        return props

    def wall_properties(self, dim: int) -> dict[str, float]:
        props = dict(p=0.0, sigma=0.0)
        props.update({k: 0.0 for k in ("ug", "vg", "wg")[:dim]})
        props.update(self.ghost_wall_properties(dim))
        return props

    def check_scene(self, scene: Any) -> None:
        self.refuse_free_surface(scene, self.allow_free_surface)

    def configure(self, scene: Any) -> dict[str, Any]:
        p = super().configure(scene)
        p0 = p["rho0"] * p["c0"] ** 2
        p.update(
            p0=p0,
            pb=self.pb_factor * p0,
            pb_factor=self.pb_factor,
            recompute_wall_sigma=self.recompute_wall_sigma,
        )
        self.bind_walls(scene)
        return p

    def init_state(self, scene: Any) -> None:
        """u^ = u for the fluid; walls get the full-lattice number density 1/dx^D (kept)."""
        f = scene.fluid
        for v, vh in zip(("u", "v", "w")[: scene.dim], ("uhat", "vhat", "what"), strict=False):
            f[vh] = f[v]
        if scene.wall is not None and len(scene.wall):
            scene.wall["sigma"] = 1.0 / scene.dx**scene.dim

    def rate_params(self) -> Any:
        """The core's parameters of the TVF rates (``_core.TvParams``), from ``self.p``: no
        average-pressure shift, no pressure rate."""
        p = self.p
        return _core.TvParams(
            c0=p["c0"],
            nu=p["nu"],
            pb=p["pb"],
            eta2=p["eta2"],
            subtract_average=False,
            edac=False,
            g=p["g"],
        )

    def evaluate(self, system: Any, t: float) -> None:
        p = self.p
        system.number_density(set_rho=True, wall_sigma=self.recompute_wall_sigma)
        system.linear_eos(p["rho0"], p["p0"])
        self.wall_state(system, False)
        system.wall_density_from_pressure(p["rho0"], p["p0"])
        system.tv_rates(self.rate_params())

    rates_at = 1.0  # kick-drift-kick: the rates of the end of the step

    def step(self, system: Any, dt: float, t: float, reorder: bool) -> None:
        system.kdk_tv_step(dt, True)  # kick to n+1/2, transport velocity, drift to n+1
        system.update_neighbors(reorder, True)  # with the fluid number density
        self.evaluate(system, t + dt)
        system.kdk_tv_step(dt, False)  # kick to n+1 with the new rates
