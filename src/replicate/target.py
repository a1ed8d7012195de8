"""The concrete target (paper, section 3): density, unconfined compressive strength, aggregate hardness."""

from __future__ import annotations

from dataclasses import dataclass

from . import _validate as check

#: Accepted densities in kg/m^3 (outside, a unit slip is likelier than a material) and
#: unconfined compressive strengths in Pa (1 MPa to 1 GPa spans grouts to ultra-high-performance
#: concretes).
DENSITY_RANGE = (500.0, 30_000.0)
STRENGTH_RANGE = (1e6, 1e9)


@dataclass(frozen=True)
class Target:
    """A concrete (or grout) target.

    Parameters
    ----------
    density : float
        Target density rho_t in kg/m^3, within :data:`DENSITY_RANGE`.
    strength : float
        Unconfined compressive strength f_c (the paper's Y_t) in Pa, within
        :data:`STRENGTH_RANGE`.
    mohs : float or None
        Mohs hardness of the aggregate (1 to 10). Required by the abrasion law, Eq. (2); may be
        None for rigid-projectile runs.

    Notes
    -----
    Mohs hardness is a property of minerals, and an aggregate rock takes that of the mineral that
    makes most of it. The scale's own reference minerals and the hardness of common rock-forming
    minerals (C. Klein and B. Dutrow, *Manual of Mineral Science*, 23rd ed., Wiley, 2007) give:

    ====================================  =========  ==========================================
    aggregate                             Mohs       dominant minerals
    ====================================  =========  ==========================================
    quartzite, quartz sand and gravel     7          quartz (reference mineral 7); the paper's
                                                     case 3
    granite, granitic gravel              6-7        quartz 7, feldspar 6 (orthoclase is
                                                     reference mineral 6)
    basalt, diabase                       about 6    plagioclase 6, pyroxene 5-6
    dolomite                              3.5-4      dolomite 3.5-4
    limestone, marble                     3          calcite (reference mineral 3); the paper's
                                                     case 5
    ====================================  =========  ==========================================

    Test reports rarely state the aggregate's mineralogy. When it is unknown, do not pick one
    value: run the model at Moh 3 and Moh 7 (limestone to quartz, the softest and the hardest of
    the common aggregates) and report the band between the two depths, as the book's
    beyond-validation chapter does; the band widens with the striking velocity.
    """

    density: float
    strength: float
    mohs: float | None = None

    def __post_init__(self):
        density = check.physical("density", self.density, *DENSITY_RANGE, unit="kg/m^3")
        strength = check.physical("strength", self.strength, *STRENGTH_RANGE, unit="Pa")
        object.__setattr__(self, "density", density)
        object.__setattr__(self, "strength", strength)
        if self.mohs is not None:
            object.__setattr__(self, "mohs", check.finite("mohs", self.mohs, ge=1, le=10))

    def require_mohs(self) -> float:
        """Return the Mohs hardness, or raise ``ValueError`` if the target has none."""
        if self.mohs is None:
            raise ValueError(
                "target.mohs must be a number from 1 to 10 for the abrasion law (Eq. (2)), got None"
            )
        return self.mohs
