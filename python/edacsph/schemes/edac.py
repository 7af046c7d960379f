"""Entropically Damped Artificial Compressibility SPH (Ramachandran & Puri 2019).

Density is not evolved; pressure is, by dp/dt = -rho c_s^2 div u + nu_edac lap p with
nu_edac = alpha h c_s / 8. Momentum: pressure gradient, laminar viscosity and a body force; walls
by Adami, Hu & Adams (2012). Time integration: PEC midpoint, one evaluation per step.

Two forms (``form=``):

``journal`` (default)
    The published version, as the reference implementation does it: number density
    sigma = sum W with volumes V = 1/sigma and rho = m sigma as weights, inter-particle averaged
    pressure gradient and viscosity, pressure rate with rho_i/rho_j.
``preprint`` (old name ``seed``)
    The 2015 preprint: rho = rho0 held constant, Monaghan's symmetric pressure gradient, Morris
    viscosity, and the Laplacian diffusion of p.

The diffusivity of the pressure, nu_edac, is alpha h c_s / 8 (``pressure_diffusivity="alpha"``,
the default) or, as the preprint prints its eq. 4, the fluid's kinematic viscosity nu
(``pressure_diffusivity="nu"``), in either form.

The diffusion coefficient alpha is the option ``edac_alpha`` (old spelling ``alpha``, still
accepted), so that it is not mistaken for the artificial viscosity's alpha (``av_alpha``).
The walls' no-slip ghost velocity is Adami's or, with ``ghost_velocity="linear"``, the one that
continues a linear profile through the wall (:mod:`edacsph.schemes.walls`).
"""

from __future__ import annotations

from typing import Any

from .. import _core
from .base import C0, C0_FACTOR, ETA, HDX, KERNEL, Scheme
from .options import Option
from .walls import GHOST_VELOCITY, GhostVelocity

FORMS = ("journal", "preprint")

FORM = Option(
    "form",
    str,
    "journal (published, number-density weights) or preprint (constant density)",
    choices=FORMS,
    value_aliases=(("seed", "preprint"),),
    what="EDAC form",
)
EDAC_ALPHA = Option(
    "edac_alpha",
    float,
    "pressure diffusion, nu_edac = edac_alpha h c0 / 8",
    lo=0.0,
    aliases=("alpha",),
    what="edac_alpha (EDAC pressure diffusion)",
)
DIFFUSIVITY = Option(
    "pressure_diffusivity",
    str,
    "nu_edac of the pressure diffusion: alpha (edac_alpha h c0 / 8, the journal's) or nu (the "
    "fluid's kinematic viscosity, as the preprint prints it)",
    choices=("alpha", "nu"),
    what="pressure_diffusivity (nu_edac)",
)
CLAMP = Option("clamp_wall_pressure", bool, "keep the Adami wall pressure >= 0 (free surfaces)")
AV_ALPHA = Option(
    "av_alpha", float, "Monaghan artificial viscosity alpha in the momentum equation", lo=0.0
)
PUSHES = Option(
    "wall_pushes_only",
    bool,
    "fluid-wall pressure terms ignore the fluid's negative pressure (clipping; None: as "
    "clamp_wall_pressure, the old default)",
    optional=True,
)
IMPEDANCE = Option(
    "wall_impedance",
    float,
    "k of the acoustic wall pressure k rho c0 max(0, (u_i - u_w).n) at impacts (0 = off)",
    lo=0.0,
)
MIRROR = Option(
    "wall_mirror",
    float,
    "m of the mirrored normal wall velocity in the EDAC divergence, in [0, 1] (0 = off)",
    lo=0.0,
    hi=1.0,
)
PB_FACTOR = Option(
    "pb_factor", float, "background pressure p_b = pb_factor rho0 c0^2 (0 = off)", lo=0.0
)
CTVF = Option(
    "ctvf",
    bool,
    "corrected transport velocity (Adepu & Ramachandran 2021): (u^ - u).grad p in dp/dt and "
    "-u div(u^ - u) in du/dt",
)
ALLOW_FREE_SURFACE = Option(
    "allow_free_surface", bool, "run a free-surface scene anyway (to study the failure)"
)


class EDAC(GhostVelocity, Scheme):
    name = "edac"
    open_boundaries = True
    restart_fluid = ("ap",)
    OPTIONS = (
        FORM,
        EDAC_ALPHA,
        KERNEL,
        HDX,
        C0,
        C0_FACTOR,
        CLAMP,
        ETA,
        AV_ALPHA,
        PUSHES,
        DIFFUSIVITY,
        IMPEDANCE,
        MIRROR,
        GHOST_VELOCITY,
    )

    def __init__(
        self,
        form: str = "journal",
        edac_alpha: float = 0.5,
        kernel: str = "quintic",
        hdx: float | None = None,
        c0: float | None = None,
        c0_factor: float = 10.0,
        clamp_wall_pressure: bool = False,
        eta: float = 0.01,
        av_alpha: float = 0.0,
        wall_pushes_only: bool | None = False,
        pressure_diffusivity: str = "alpha",
        wall_impedance: float = 0.0,
        wall_mirror: float = 0.0,
        ghost_velocity: str = "adami",
    ) -> None:
        super().__init__(kernel=kernel, hdx=hdx, c0=c0, c0_factor=c0_factor, eta=eta)
        self.ghost_velocity = str(ghost_velocity)
        self.form = form
        self.diffusivity = pressure_diffusivity
        # journal form: rho = m sigma is a weight recomputed every evaluation (EDAC holds density
        # constant), so snapshots hold it for viewing only
        self.derived_fluid = ("rho",) if form == "journal" else ()
        self.alpha = float(edac_alpha)
        self.clamp = bool(clamp_wall_pressure)
        self.av_alpha = float(av_alpha)
        # None: the old default, walls that cannot pull fluid with walls whose pressure cannot be
        # negative (files written with it restart as they ran)
        self.wall_pushes_only = self.clamp if wall_pushes_only is None else bool(wall_pushes_only)
        self.wall_impedance = float(wall_impedance)
        self.wall_mirror = float(wall_mirror)

    @property
    def impact_walls(self) -> bool:
        """Whether the impact wall terms (acoustic pressure, mirrored divergence) are on."""
        return self.wall_impedance > 0.0 or self.wall_mirror > 0.0

    def fluid_properties(self, dim: int) -> dict[str, float]:
        props = dict(p=0.0, ap=0.0, p0=0.0)
        props.update({k: 0.0 for k in ("au", "av", "aw")[:dim]})
        props.update({k: 0.0 for k in ("x0", "y0", "z0")[:dim]})
        props.update({k: 0.0 for k in ("u0", "v0", "w0")[:dim]})
        if self.form == "journal":
            props["sigma"] = 0.0
        return props

    def wall_properties(self, dim: int) -> dict[str, float]:
        props = dict(p=0.0)
        props.update({k: 0.0 for k in ("ug", "vg", "wg")[:dim]})
        if self.form == "journal":
            props["sigma"] = 0.0
        if self.impact_walls:
            props.update({k: 0.0 for k in ("nx", "ny", "nz")[:dim]})
        props.update(self.ghost_wall_properties(dim))
        return props

    def configure(self, scene: Any) -> dict[str, Any]:
        p = super().configure(scene)
        p.update(
            form=self.form,
            alpha=self.alpha,
            clamp_wall_pressure=self.clamp,
            av_alpha=self.av_alpha,
            wall_pushes_only=self.wall_pushes_only,
            # the preprint's eq. 4 prints the fluid's kinematic viscosity; the journal version
            # replaced it by alpha h c_s / 8, independent of the flow's Reynolds number
            nu_edac=self.alpha * p["h"] * p["c0"] / 8.0 if self.diffusivity == "alpha" else p["nu"],
        )
        if self.impact_walls:  # absent otherwise: files of runs without them stay as they were
            p.update(wall_impedance=self.wall_impedance, wall_mirror=self.wall_mirror)
        self.bind_walls(scene)
        return p

    def rate_params(self) -> Any:
        """The core's parameters of the EDAC rates (``_core.EdacParams``), from ``self.p``."""
        p = self.p
        return _core.EdacParams(
            c0=p["c0"],
            nu=p["nu"],
            nu_edac=p["nu_edac"],
            eta2=p["eta2"],
            journal=self.form == "journal",
            g=p["g"],
            alpha_av=self.av_alpha,
            wall_pushes_only=self.wall_pushes_only,
            wall_impedance=self.wall_impedance,
            wall_mirror=self.wall_mirror,
        )

    def evaluate(self, system: Any, t: float) -> None:
        if self.form == "journal":
            system.number_density(set_rho=True)
        self.wall_state(system, self.clamp)
        system.edac_rates(self.rate_params())
        if self.after_rates is not None:
            self.after_rates(system)

    _SCALARS = [("p", "ap", "p0")]

    def step(self, system: Any, dt: float, t: float, reorder: bool) -> None:
        system.pec_predict(dt, self._SCALARS)
        # the journal form's number density is summed while the list is built
        system.update_neighbors(reorder, self.form == "journal")
        self.evaluate(system, t + 0.5 * dt)
        system.pec_correct(dt, self._SCALARS)


class EDACTV(EDAC):
    """EDAC with transport velocity, for internal flows (Ramachandran & Puri 2019, section 3.2).

    Particles move with a transport velocity driven by a background pressure
    ``p_b = pb_factor * rho0 c_s^2``; the momentum equation gains the artificial stress term and
    subtracts the local average pressure. The pressure evolution is EDAC's; with ``ctvf=True``
    both equations gain the corrected transport-velocity terms of Adepu & Ramachandran (2021)
    (benchmarks/tv_terms.py compares the two). Journal form only (number density, inter-particle
    averages). Not for free surfaces.
    """

    name = "edac-tv"
    restart_fluid = ("ap", "a@hat*")
    OPTIONS = (
        PB_FACTOR,
        EDAC_ALPHA,
        KERNEL,
        HDX,
        C0,
        C0_FACTOR,
        ETA,
        ALLOW_FREE_SURFACE,
        CTVF,
        GHOST_VELOCITY,
    )

    def __init__(
        self,
        pb_factor: float = 1.0,
        edac_alpha: float = 0.5,
        kernel: str = "quintic",
        hdx: float | None = None,
        c0: float | None = None,
        c0_factor: float = 10.0,
        eta: float = 0.01,
        allow_free_surface: bool = False,
        ctvf: bool = False,
        ghost_velocity: str = "adami",
    ) -> None:
        super().__init__(
            form="journal",
            edac_alpha=edac_alpha,
            kernel=kernel,
            hdx=hdx,
            c0=c0,
            c0_factor=c0_factor,
            eta=eta,
            ghost_velocity=ghost_velocity,
        )
        self.allow_free_surface = bool(allow_free_surface)
        self.pb_factor = float(pb_factor)
        self.ctvf = bool(ctvf)

    def fluid_properties(self, dim: int) -> dict[str, float]:
        props = super().fluid_properties(dim)
        props.update({k: 0.0 for k in ("uhat", "vhat", "what")[:dim]})
        props.update({k: 0.0 for k in ("auhat", "avhat", "awhat")[:dim]})
        props["pavg"] = 0.0
        return props

    def configure(self, scene: Any) -> dict[str, Any]:
        p = super().configure(scene)
        p["pb"] = self.pb_factor * p["rho0"] * p["c0"] ** 2
        p["pb_factor"] = self.pb_factor
        return p

    def check_scene(self, scene: Any) -> None:
        self.refuse_free_surface(scene, self.allow_free_surface)

    def init_state(self, scene: Any) -> None:
        f = scene.fluid
        for v, vh in zip(("u", "v", "w")[: scene.dim], ("uhat", "vhat", "what")):
            f[vh] = f[v]

    def rate_params(self) -> Any:
        """The core's parameters of the EDAC-TV rates (``_core.TvParams``), from ``self.p``:
        pressure minus its neighbour average, and the EDAC pressure rate."""
        p = self.p
        return _core.TvParams(
            c0=p["c0"],
            nu=p["nu"],
            nu_edac=p["nu_edac"],
            pb=p["pb"],
            eta2=p["eta2"],
            subtract_average=True,
            edac=True,
            ctvf=self.ctvf,
            g=p["g"],
        )

    def evaluate(self, system: Any, t: float) -> None:
        system.number_density(set_rho=True)
        self.wall_state(system, False)
        # tv_rates finds the neighbour average of p (pavg) itself, row by row
        system.tv_rates(self.rate_params())
        if self.after_rates is not None:
            self.after_rates(system)

    def step(self, system: Any, dt: float, t: float, reorder: bool) -> None:
        system.pec_tv_step(dt, self._SCALARS, True)
        system.update_neighbors(reorder, True)  # with the fluid number density
        self.evaluate(system, t + 0.5 * dt)
        system.pec_tv_step(dt, self._SCALARS, False)
