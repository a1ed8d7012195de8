"""The projectile: a tangent-ogive nose on a cylindrical shank (paper, section 3 and Fig. 3).

``h`` runs along the axis from the nose tip towards the tail, ``r`` is the distance from the
axis (the paper's frame); lengths in m, masses in kg. A rounded tip (``tip_radius`` b > 0) is a
sphere of radius b centred on the axis and tangent to the ogive; ``h`` then starts at it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _validate as check

#: Allowed ranges (inclusive) of the material inputs, with the units a slip most likely came from.
DENSITY_RANGE = (500.0, 30_000.0)  # kg/m^3: from balsa-like fillers to beyond tungsten alloys
YIELD_RANGE = (50e6, 20e9)  # Pa: from soft aluminium to beyond maraging steel
#: Largest diameter in m: a 2 m penetrator is a unit slip (mm given as m), not a projectile.
DIAMETER_MAX = 2.0
#: Largest length in calibers L/d (long rods reach 30-40; a length in mm given as m, 1000 times).
CALIBERS_MAX = 200.0
#: Largest mass as a multiple of the solid body's (shape filled with ``density``; the data's
#: shots lie at 0.76-1.01, a mass in g given as kg at 1000).
SOLID_MASS_MAX = 100.0
#: Largest CRH: the nose volume's closed form loses digits to cancellation beyond (real ogives
#: have CRH below 20).
CRH_MAX = 100.0


@dataclass(frozen=True)
class Projectile:
    """A rigid ogive-nose projectile; only its nose abrades.

    ``mass`` m0 in kg (above the solid nose's, at most :data:`SOLID_MASS_MAX` times the solid
    body's); shank ``diameter`` d = 2a in m (at most :data:`DIAMETER_MAX`); ``crh`` psi, the
    ogive radius s = psi d over d, 0.5 (a hemisphere) to :data:`CRH_MAX`; overall ``length`` L in
    m (above the nose length, at most :data:`CALIBERS_MAX` d); ``density`` rho_p in kg/m^3 and
    ``yield_strength`` Y_p in Pa (Eq. (2)) within :data:`DENSITY_RANGE`, :data:`YIELD_RANGE`;
    ``tip_radius`` b in m of a spherical tip cap, 0 <= b < a (0: the paper's sharp ogive; 0 for
    CRH 0.5). ``ValueError`` names a value out of range and the likely unit slip (a yield
    strength given in MPa); ``TypeError`` for no real number.
    """

    mass: float
    diameter: float
    crh: float
    length: float
    density: float
    yield_strength: float
    tip_radius: float = 0.0

    def __post_init__(self):
        for name, unit in (("mass", "kg"), ("diameter", "m"), ("length", "m")):
            object.__setattr__(self, name, check.finite(name, getattr(self, name), gt=0, unit=unit))
        ranges = {"density": (*DENSITY_RANGE, "kg/m^3"), "yield_strength": (*YIELD_RANGE, "Pa")}
        for name, (lo, hi, unit) in ranges.items():
            object.__setattr__(self, name, check.physical(name, getattr(self, name), lo, hi, unit))
        object.__setattr__(self, "crh", check.finite("crh", self.crh, ge=0.5, le=CRH_MAX))
        tip = check.finite("tip_radius", self.tip_radius, ge=0, unit="m")
        object.__setattr__(self, "tip_radius", tip)
        check.physical("diameter", self.diameter, 0.0, DIAMETER_MAX, "m")
        if tip >= self.radius:
            raise ValueError(
                f"tip_radius must be >= 0 m and below the shank radius {self.radius:g} m, "
                f"got {tip:g}"
            )
        if tip > 0 and self.crh == 0.5:
            raise ValueError(
                f"tip_radius must be 0 for crh 0.5 (a hemispherical nose is round already), "
                f"got {tip:g}"
            )
        why = f" ({CALIBERS_MAX:g} diameters)"
        check.physical("length", self.length, 0, CALIBERS_MAX * self.diameter, "m", why)
        if self.nose_length > self.length:
            raise ValueError(
                f"length must be at least the nose length {self.nose_length:.6g} m "
                f"(crh {self.crh:g}, diameter {self.diameter:g} m), got {self.length:g}"
            )
        shank = np.pi * self.radius**2 * (self.length - self.nose_length)
        solid = SOLID_MASS_MAX * self.density * (self.nose_volume + shank)
        why = f" ({SOLID_MASS_MAX:g} times the solid body of this shape and density)"
        check.physical("mass", self.mass, 0.0, solid, "kg", why)
        if not self.density * self.nose_volume < self.mass:
            raise ValueError(
                "mass must exceed the mass of the solid nose, "
                f"{self.density * self.nose_volume:.6g} kg, got {self.mass:g}"
            )

    @property
    def radius(self) -> float:
        """Shank radius a = d/2 in m."""
        return 0.5 * self.diameter

    @property
    def ogive_radius(self) -> float:
        """Ogive radius s = 2 psi a in m."""
        return 2.0 * self.crh * self.radius

    @property
    def sharp_nose_length(self) -> float:
        """Length l = a sqrt(4 psi - 1) in m of the sharp ogive (from its point to the junction)."""
        return self.radius * np.sqrt(4.0 * self.crh - 1.0)

    @property
    def cap(self) -> tuple[float, float, float]:
        """(h_c, r_t, h_t) in m, in the sharp ogive's frame (h from the sharp point): the cap
        centre on the axis at h_c, tangent to the ogive at (r_t, h_t); 0 for a sharp tip."""
        b = self.tip_radius
        if b == 0.0:
            return 0.0, 0.0, 0.0
        s, a, l = self.ogive_radius, self.radius, self.sharp_nose_length
        depth = np.sqrt((s - b) ** 2 - (s - a) ** 2)
        return float(l - depth), float((s - a) * b / (s - b)), float(l - s * depth / (s - b))

    @property
    def tip_offset(self) -> float:
        """Height in m of the sharp point that the rounding removes: h_c - b (0 for a sharp tip)."""
        return self.cap[0] - self.tip_radius

    @property
    def nose_length(self) -> float:
        """Nose length in m from the tip to the junction: l = a sqrt(4 psi - 1), less the rounding."""
        return self.sharp_nose_length - self.tip_offset

    @property
    def nose_factor(self) -> float:
        """Forrestal's nose factor N* = (2/a^2) int_0^a r sin^2(theta) dr (dimensionless): the
        force of A + C Vn^2 on the intact nose is pi a^2 (A + N* C Vz^2). (8 psi - 1) / (24 psi^2)
        for the sharp ogive; cap and ogive in closed form for a rounded tip."""
        if self.tip_radius == 0.0:
            return (8.0 * self.crh - 1.0) / (24.0 * self.crh**2)
        a, b, s = self.radius, self.tip_radius, self.ogive_radius
        c, rt = s - a, self.cap[1]

        def ogive(r):  # antiderivative of r (1 - (r + c)^2 / s^2)
            return r**2 / 2 - (r**4 / 4 + 2 * c * r**3 / 3 + c**2 * r**2 / 2) / s**2

        cap = rt**2 / 2 - rt**4 / (4 * b**2)
        return float(2.0 / a**2 * (cap + ogive(a) - ogive(rt)))

    @property
    def nose_volume(self) -> float:
        """Volume of the solid nose in m^3 (exact integral of pi r(h)^2 dh, cap included)."""
        a, s, l = self.radius, self.ogive_radius, self.sharp_nose_length
        h_c, _, h_t = self.cap
        u = l - h_t  # the ogive runs from h_t to l, u = l - h in [0, l - h_t]
        # sqrt(s^2 - l^2) is s - a exactly: keep the sharp nose's volume bit-identical; u/s
        # just above 1 by rounding (CRH near 0.5) would make arcsin NaN
        root = (s - a) if self.tip_radius == 0.0 else np.sqrt(max(s**2 - u**2, 0.0))
        ogive = np.pi * (
            s**2 * u
            - u**3 / 3.0
            + (s - a) ** 2 * u
            - (s - a) * (u * root + s**2 * np.arcsin(min(u / s, 1.0)))
        )
        height = h_t - (h_c - self.tip_radius)
        return float(ogive + np.pi * height**2 * (3.0 * self.tip_radius - height) / 3.0)

    def nose_radius(self, h):
        """Radius r(h) in m of the intact nose, 0 <= h <= :attr:`nose_length`: the ogive
        sqrt(s^2 - (l - h)^2) - (s - a), behind the cap sqrt(b^2 - (h - b)^2) of a rounded tip."""
        h = np.asarray(h, dtype=float)
        s, a, l = self.ogive_radius, self.radius, self.sharp_nose_length
        b, offset = self.tip_radius, self.tip_offset  # 0, 0 for a sharp tip: the ogive alone
        ogive = np.sqrt(np.maximum(s**2 - (l - h - offset) ** 2, 0.0)) - (s - a)
        cap = np.sqrt(np.maximum(h * (2.0 * b - h), 0.0))  # b^2 - (h - b)^2, exact at the tip
        return np.where(h < self.cap[2] - offset, cap, ogive)

    def nose_height(self, r):
        """Axial position h(r) in m of the intact nose, 0 <= r <= a (the default scheme's f0): the
        ogive l - sqrt(s^2 - (r + s - a)^2), inside the cap b - sqrt(b^2 - r^2) of a rounded tip."""
        r = np.asarray(r, dtype=float)
        s, a, l = self.ogive_radius, self.radius, self.sharp_nose_length
        ogive = l - np.sqrt(np.maximum(s**2 - (r + s - a) ** 2, 0.0))
        b = self.tip_radius  # 0 for a sharp tip: no r < 0 lies on the cap, the offset is 0
        cap = b - np.sqrt(np.maximum(b**2 - r**2, 0.0))
        return np.where(r < self.cap[1], cap, ogive - self.tip_offset)

    @property
    def tip_angle(self) -> float:
        """Angle theta in rad between the surface tangent and the axis at the tip (pi/2 if rounded)."""
        if self.tip_radius > 0.0:
            return 0.5 * np.pi
        return float(np.arctan2(self.nose_length, self.ogive_radius - self.radius))
