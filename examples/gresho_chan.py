"""The Gresho-Chan vortex, scripted through the public API: a steady inviscid vortex (velocity and
pressure in shared/refdata/analytic.md) that the scheme should hold in place. Errors of the
azimuthal velocity after a time, with EDAC + transport velocity.   python examples/gresho_chan.py
"""

import os

import numpy as np

import edacsph
from edacsph import ParticleArray, Scene, lattice


def exact(r):
    vphi = np.where(r < 0.2, 5 * r, np.where(r < 0.4, 2 - 5 * r, 0.0))
    rs = np.maximum(r, 1e-12)
    p = np.where(r < 0.2, 5 + 12.5 * r**2,
                 np.where(r < 0.4, 9 + 12.5 * r**2 - 20 * r + 4 * np.log(5 * rs), 3 + 4 * np.log(2)))
    return vphi, p


def run(small: bool = False) -> dict:
    nx, tf = (32, 0.2) if small else (50, 1.0)
    dx = 1.0 / nx
    pts = lattice([0, 0], [1, 1], dx)
    dxy = pts - 0.5
    r = np.hypot(dxy[:, 0], dxy[:, 1])
    vphi, p = exact(r)
    rs = np.maximum(r, 1e-12)
    fluid = ParticleArray("fluid", x=pts[:, 0], y=pts[:, 1], u=-vphi * dxy[:, 1] / rs,
                          v=vphi * dxy[:, 0] / rs, p=p - p.mean(), m=dx * dx, rho=1.0)
    scene = Scene("gresho_chan", 2, [0, 0], [1, 1], [True, True], dx, fluid, None,
                  dict(rho0=1.0, nu=0.0, U=1.0, g=[0.0, 0.0]))
    edacsph.Simulation(scene, "edac-tv", tf=tf).run()
    d = np.column_stack([fluid.x, fluid.y]) - 0.5
    r = np.hypot(d[:, 0], d[:, 1])
    v_sph = (-fluid.u * d[:, 1] + fluid.v * d[:, 0]) / np.maximum(r, 1e-12)
    ve, _ = exact(r)
    return dict(t=tf, l1=float(np.mean(np.abs(v_sph - ve)) / np.mean(np.abs(ve))),
                peak=float(v_sph[(r > 0.15) & (r < 0.25)].mean()))


if __name__ == "__main__":
    res = run(os.environ.get("EDACSPH_EXAMPLE_SMALL") == "1")
    print(f"t = {res['t']:g}: L1 error of v_phi {100 * res['l1']:.2f} % of its mean; "
          f"mean v_phi near the peak (exact 1 at r = 0.2): {res['peak']:.3f}")
