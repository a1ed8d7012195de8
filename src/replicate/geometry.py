"""The projectile: a tangent-ogive nose on a cylindrical shank (paper, section 3 and Fig. 3).

Coordinates follow the paper's local frame: ``h`` is measured along the axis from the nose tip
towards the tail, ``r`` is the distance from the axis. All lengths in m, masses in kg.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _validate as check


@dataclass(frozen=True)
class Projectile:
    """A rigid ogive-nose projectile; only its nose abrades.

    Parameters
    ----------
    mass : float
        Initial total mass m0 in kg.
    diameter : float
        Shank diameter d = 2a in m.
    crh : float
        Caliber radius head psi: ogive radius s = psi d. At least 0.5 (a hemisphere).
    length : float
        Overall length L in m (tip to tail); must exceed the nose length.
    density : float
        Density of the projectile steel rho_p in kg/m^3.
    yield_strength : float
        Yield strength Y_p in Pa (enters Eq. (2)).

    Notes
    -----
    The shank mass is ``mass`` minus the mass of a solid nose of density ``density``; real
    penetrators are hollow, so the shank is allowed any positive mass.
    """

    mass: float
    diameter: float
    crh: float
    length: float
    density: float
    yield_strength: float

    def __post_init__(self):
        for name, unit in (("mass", "kg"), ("diameter", "m"), ("length", "m"),
                           ("density", "kg/m^3"), ("yield_strength", "Pa")):
            object.__setattr__(self, name, check.finite(name, getattr(self, name), gt=0, unit=unit))
        object.__setattr__(self, "crh", check.finite("crh", self.crh, ge=0.5))
        if self.nose_length > self.length:
            raise ValueError(f"length must be at least the nose length {self.nose_length:.6g} m "
                             f"(crh {self.crh:g}, diameter {self.diameter:g} m), got {self.length:g}")
        if self.nose_mass >= self.mass:
            raise ValueError(f"mass must exceed the mass of the solid nose, {self.nose_mass:.6g} kg, "
                             f"got {self.mass:g}")

    @property
    def radius(self) -> float:
        """Shank radius a = d/2 in m."""
        return 0.5 * self.diameter

    @property
    def ogive_radius(self) -> float:
        """Ogive radius s = 2 psi a in m."""
        return 2.0 * self.crh * self.radius

    @property
    def nose_length(self) -> float:
        """Nose length l = a sqrt(4 psi - 1) in m."""
        return self.radius * np.sqrt(4.0 * self.crh - 1.0)

    @property
    def nose_factor(self) -> float:
        """Forrestal's nose shape factor N = (8 psi - 1) / (24 psi^2) (dimensionless).

        The axial force of the forcing function A + C Vn^2 on the intact nose is
        pi a^2 (A + N C Vz^2).
        """
        return (8.0 * self.crh - 1.0) / (24.0 * self.crh**2)

    @property
    def nose_volume(self) -> float:
        """Volume of the solid tangent-ogive nose in m^3 (exact integral of pi r(h)^2 dh)."""
        a, s, l = self.radius, self.ogive_radius, self.nose_length
        return np.pi * (s**2 * l - l**3 / 3.0 + (s - a) ** 2 * l
                        - (s - a) * (l * (s - a) + s**2 * np.arcsin(l / s)))

    @property
    def nose_mass(self) -> float:
        """Mass of the solid nose in kg."""
        return self.density * self.nose_volume

    def nose_radius(self, h):
        """Radius r(h) = sqrt(s^2 - (l - h)^2) - (s - a) of the intact nose, in m, for 0 <= h <= l."""
        h = np.asarray(h, dtype=float)
        s, a, l = self.ogive_radius, self.radius, self.nose_length
        return np.sqrt(np.maximum(s**2 - (l - h) ** 2, 0.0)) - (s - a)

    def nose_height(self, r):
        """Axial position h(r) = l - sqrt(s^2 - (r + s - a)^2) of the intact nose, in m, for 0 <= r <= a.

        This is the profile ``f0(r)`` that the default scheme evolves.
        """
        r = np.asarray(r, dtype=float)
        s, a, l = self.ogive_radius, self.radius, self.nose_length
        return l - np.sqrt(np.maximum(s**2 - (r + s - a) ** 2, 0.0))

    @property
    def tip_angle(self) -> float:
        """Angle theta between the surface tangent and the axis at the tip, in rad."""
        return float(np.arctan2(self.nose_length, self.ogive_radius - self.radius))
