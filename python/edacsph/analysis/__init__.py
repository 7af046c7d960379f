"""Post-processing: SPH interpolation of particle fields and case-specific measures.

- :mod:`.interpolate`: Shepard-normalised SPH interpolation onto arbitrary points.
- :mod:`.cavity`: lid-driven cavity centreline profiles, time averages over a run directory,
  errors against Ghia et al. (1982) and a plot of both profiles.
"""

from .cavity import (
    average_profiles,
    centreline_profiles,
    ghia_errors,
    mean_profiles,
    plot_centrelines,
)
from .interpolate import interpolate, interpolate_arrays

__all__ = [
    "average_profiles",
    "centreline_profiles",
    "ghia_errors",
    "interpolate",
    "interpolate_arrays",
    "mean_profiles",
    "plot_centrelines",
]
