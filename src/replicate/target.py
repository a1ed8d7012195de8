"""The concrete target (paper, section 3): density, unconfined compressive strength, aggregate hardness."""

from __future__ import annotations

from dataclasses import dataclass

from . import _validate as check

#: Accepted densities in kg/m^3 and strengths in Pa (grouts to ultra-high-performance concrete).
DENSITY_RANGE = (500.0, 30_000.0)
STRENGTH_RANGE = (1e6, 1e9)


@dataclass(frozen=True)
class Target:
    """A concrete (or grout) target.

    ``density`` rho_t in kg/m^3 and unconfined compressive ``strength`` f_c in Pa within
    :data:`DENSITY_RANGE` and :data:`STRENGTH_RANGE`; ``mohs``, the aggregate's Mohs hardness
    (1 to 10), needed by Eq. (2), None for rigid runs.

    Notes
    -----
    An aggregate takes the Mohs hardness of its dominant mineral (Klein and Dutrow, *Manual of
    Mineral Science*, 23rd ed., 2007): quartzite, quartz sand and gravel 7 (the paper's case 3);
    granite 6-7; basalt about 6; dolomite 3.5-4; limestone and marble 3 (case 5). When it is
    unknown, run Moh 3 and Moh 7 and report the band between the two depths.
    """

    density: float
    strength: float
    mohs: float | None = None

    def __post_init__(self):
        ranges = {"density": (*DENSITY_RANGE, "kg/m^3"), "strength": (*STRENGTH_RANGE, "Pa")}
        for name, (lo, hi, unit) in ranges.items():
            object.__setattr__(self, name, check.physical(name, getattr(self, name), lo, hi, unit))
        if self.mohs is not None:
            object.__setattr__(self, "mohs", check.finite("mohs", self.mohs, ge=1, le=10))
