"""edac-c: EDAC with consistent (corrected) operators and particle shifting, for internal flows.

The pressure evolves by EDAC's equation (Ramachandran & Puri 2019),
dp/dt = -rho c_s^2 div u + nu_edac lap p, nu_edac = edac_alpha h c_s / 8; momentum is
du/dt = -(1/rho) grad p + nu lap u + g. Following Negi & Ramachandran 2022 (Phys. Fluids 34,
arXiv 2107.11859), the operators are consistent:

* grad p and div u in the difference form with Bonet & Lok's corrected kernel gradient
  L_i grad W_ij, L_i = (sum_j V_j grad W_ij (x_j - x_i)^T)^-1, found by a pre-pass
  (``edac_c_gradients``) that also gives the corrected velocity gradient;
* the viscous Laplacian in Morris's form less its first-order error, with that gradient;
* volumes V = 1/sigma (number density, rho = m sigma), walls by Adami, Hu & Adams (2012) with
  the ghost velocity that continues a linear profile (``ghost_velocity``, edacsph.schemes.walls);
* particles move with u; after every step they are shifted (Sun et al. 2017) and u and p are
  corrected to the new positions by their Taylor series (``edac_c_shift``).

Time integration: PEC midpoint, one evaluation per step (as EDAC). Not for free surfaces: the
correction matrix of a particle at the surface is that of a truncated support, and the shift,
which evens out the particle arrangement, pushes surface particles outwards;
:meth:`EDACC.check_scene` refuses scenes flagged ``free_surface``. docs/schemes.md gives the
equations and the choice of every default.
"""

from __future__ import annotations

from typing import Any

from .. import _core
from .base import C0, C0_FACTOR, ETA, HDX, KERNEL, Scheme
from .edac import ALLOW_FREE_SURFACE, EDAC_ALPHA
from .options import Option
from .walls import GHOST_VELOCITY, GhostVelocity

SHIFT = Option(
    "shift",
    float,
    "shifting coefficient C: dr = -C h^2 sum_j V_j (1 + 0.2 (W/W(dx))^4) grad W (0 = off)",
    lo=0.0,
)
SHIFT_VOLUME = Option(
    "shift_volume",
    str,
    "neighbour volume in the shift sum: reference (m/rho0: the sum senses the number density) "
    "or number_density (m/rho with rho = m sigma)",
    choices=("reference", "number_density"),
)
SHIFT_LIMIT = Option(
    "shift_limit", float, "largest shift of a particle per step over dx", lo=0.0, strict=True
)

POISSON_DIFFUSION = Option(
    "poisson_diffusion",
    bool,
    "the pressure diffusion acts on lap p + rho tr(grad u grad u), the residual of the pressure "
    "Poisson equation, instead of lap p: it damps acoustic noise, not the flow's own pressure",
)

#: why edac-c refuses free surfaces (Scheme.refuse_free_surface)
FREE_SURFACE_REASON = (
    "the correction matrix is that of a truncated kernel support and the particle shifting "
    "pushes surface particles outwards"
)


class EDACC(GhostVelocity, Scheme):
    """EDAC with corrected gradients, a consistent viscous operator and particle shifting.

    Parameters
    ----------
    edac_alpha : pressure diffusion, nu_edac = edac_alpha h c0 / 8
    kernel, hdx : the kernel and h/dx (default quintic and 1.2 times the kernel's usual h/dx,
        ``SUPPORT`` x ``Kernel.usual_hdx``: a larger support than EDAC's, which the corrected
        operators need to converge)
    c0, c0_factor : artificial sound speed (default 10 U)
    eta : regulariser of the 1/r^2 terms over h^2
    shift, shift_limit : the shifting coefficient C and the largest shift per step over dx
    shift_volume : the neighbour volume of the shift sum, ``reference`` (m/rho0) or
        ``number_density`` (m/rho)
    poisson_diffusion : diffuse the residual of the pressure Poisson equation,
        lap p + rho tr(grad u grad u), instead of lap p (nu_edac lap p alone diffuses the
        incompressible pressure field too, an error proportional to h)
    ghost_velocity : ``linear`` (default): the walls' ghost velocity continues a linear profile
        through the wall (after Morris et al. 1997), from each wall particle's depth below the
        surface, found once on the start lattice (the fluid half a spacing from the surface) and
        kept in the wall columns dwx, dwy[, dwz]; ``adami``: Adami et al.'s mirror, first order
    allow_free_surface : run a free-surface scene anyway (to study the failure)
    """

    name = "edac-c"
    #: the default h/dx over the kernel's usual one
    SUPPORT = 1.2
    # the buffers set u and p (the pressure is evolved, not from an equation of state), and the
    # shift leaves them where their zone puts them
    open_boundaries = True
    restart_fluid = ("ap",)
    derived_fluid = ("rho",)
    OPTIONS = (
        EDAC_ALPHA,
        KERNEL,
        HDX,
        C0,
        C0_FACTOR,
        ETA,
        SHIFT,
        SHIFT_LIMIT,
        SHIFT_VOLUME,
        POISSON_DIFFUSION,
        GHOST_VELOCITY,
        ALLOW_FREE_SURFACE,
    )

    def __init__(
        self,
        edac_alpha: float = 0.5,
        kernel: str = "quintic",
        hdx: float | None = None,
        c0: float | None = None,
        c0_factor: float = 10.0,
        eta: float = 1e-4,
        shift: float = 0.6,
        shift_limit: float = 0.2,
        shift_volume: str = "reference",
        poisson_diffusion: bool = False,
        ghost_velocity: str = "linear",
        allow_free_surface: bool = False,
    ) -> None:
        super().__init__(kernel=kernel, hdx=hdx, c0=c0, c0_factor=c0_factor, eta=eta)
        self.alpha = float(edac_alpha)
        self.shift = float(shift)
        self.shift_limit = float(shift_limit)
        self.shift_volume = str(shift_volume)
        self.poisson_diffusion = bool(poisson_diffusion)
        self.ghost_velocity = str(ghost_velocity)
        self._fluid: Any = None
        self.allow_free_surface = bool(allow_free_surface)

    @classmethod
    def default_hdx(cls, kernel: str) -> float:
        """The kernel's usual h/dx, widened by ``SUPPORT``."""
        return cls.SUPPORT * super().default_hdx(kernel)

    def _gradient_names(self, dim: int) -> list[str]:
        L = ["L00", "L01", "L11"] + (["L02", "L12", "L22"] if dim == 3 else [])
        comps = ("u", "v", "w")[:dim]
        axes = ("x", "y", "z")[:dim]
        G = [f"d{c}d{a}" for c in comps for a in axes]
        P = [f"dpd{a}" for a in axes]
        return L + G + P

    def fluid_properties(self, dim: int) -> dict[str, float]:
        props = dict(p=0.0, ap=0.0, p0=0.0, sigma=0.0)
        props.update({k: 0.0 for k in ("au", "av", "aw")[:dim]})
        props.update({k: 0.0 for k in ("x0", "y0", "z0")[:dim]})
        props.update({k: 0.0 for k in ("u0", "v0", "w0")[:dim]})
        props.update({k: 0.0 for k in self._gradient_names(dim)})
        return props

    def wall_properties(self, dim: int) -> dict[str, float]:
        # sigma for the shared number_density stage (edac-c itself reads the walls' m/rho)
        props = dict(p=0.0, sigma=0.0)
        props.update({k: 0.0 for k in ("ug", "vg", "wg")[:dim]})
        props.update(self.ghost_wall_properties(dim))
        return props

    def configure(self, scene: Any) -> dict[str, Any]:
        p = super().configure(scene)
        self._fluid = scene.fluid  # the shift with reference volumes sets its rho for the pass
        p.update(
            alpha=self.alpha,
            nu_edac=self.alpha * p["h"] * p["c0"] / 8.0,
            shift=self.shift,
            shift_limit=self.shift_limit,
            poisson=1.0 if self.poisson_diffusion else 0.0,
        )
        self.bind_walls(scene)
        return p

    def check_scene(self, scene: Any) -> None:
        self.refuse_free_surface(scene, self.allow_free_surface, FREE_SURFACE_REASON)

    def rate_params(self) -> Any:
        """The core's parameters of the edac-c stages (``_core.EdacCParams``), from ``self.p``."""
        p = self.p
        return _core.EdacCParams(
            c0=p["c0"],
            nu=p["nu"],
            nu_edac=p["nu_edac"],
            eta2=p["eta2"],
            g=p["g"],
            shift=p["shift"],
            shift_limit=p["shift_limit"],
            dx=p["dx"],
            poisson=p["poisson"],
        )

    def evaluate(self, system: Any, t: float) -> None:
        params = self.rate_params()
        # the fluid-wall sums of sigma; the walls' own volume is m/rho
        system.number_density(set_rho=True, wall_sigma=False)
        self.wall_state(system, False)
        system.edac_c_gradients(params)
        system.edac_c_rates(params)
        if self.after_rates is not None:
            self.after_rates(system)

    _SCALARS = [("p", "ap", "p0")]

    def step(self, system: Any, dt: float, t: float, reorder: bool) -> None:
        system.pec_predict(dt, self._SCALARS)
        system.update_neighbors(reorder, True)  # with the fluid number density
        self.evaluate(system, t + 0.5 * dt)
        system.pec_correct(dt, self._SCALARS)
        if self.shift > 0.0:
            self.shift_particles(system)

    def shift_particles(self, system: Any) -> None:
        """The shift with its Taylor correction (``edac_c_shift``). With ``shift_volume`` reference
        the pass weighs the fluid neighbours by m/rho0 (rho set to rho0 for the pass, then
        restored): sum_j V0 grad W_ij is then the gradient of the number density, which the shift
        evens out; with V = 1/sigma the sum is that of a partition of unity, blind to a smooth
        variation of the number density (the particles drift from vortex centres towards saddle
        points unchecked). The corrected gradients of the Taylor correction stay first-order
        consistent with either volume."""
        if self.shift_volume != "reference":
            system.edac_c_shift(self.rate_params())
            return
        rho = self._fluid["rho"]
        kept = rho.copy()
        rho[:] = self.p["rho0"]
        try:
            system.edac_c_shift(self.rate_params())
        finally:
            rho[:] = kept
