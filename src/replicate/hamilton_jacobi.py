"""Former home of the default scheme, kept so that existing imports work: see
:mod:`replicate.schemes.godunov`."""

from .schemes.godunov import (
    RadialGrid,
    eno2_slopes,
    godunov_load,
    load_extrema,
    load_slope_bound,
    run,
    surface_load,
)

__all__ = [
    "RadialGrid",
    "eno2_slopes",
    "godunov_load",
    "load_extrema",
    "load_slope_bound",
    "run",
    "surface_load",
]
