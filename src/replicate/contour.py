"""The nose contour and its diagnostics: where a contour stops representing a solid nose.

A polyline of radii ``r`` and axial positions ``h`` (m, from the original tip towards the tail),
tip first, junction last, is a solid of revolution only if unfolded: ``h`` never decreases and
0 <= r <= the junction radius; otherwise Eq. (18) counts negative mass and Eq. (19) thrust.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit


@njit(cache=True)
def folded(r, h, radius):
    """True if the contour is folded: h decreases along it, or a radius is < 0 or > ``radius`` (m)."""
    for j in range(r.size):
        if r[j] < 0.0 or r[j] > radius:
            return True
        if j > 0 and h[j] < h[j - 1]:
            return True
    return False


@njit(cache=True)
def volume_and_force(sigma, r, h, mu):
    """Eqs. (18)-(20) in one pass over the segments: volume of the frustums (m^3) and axial force (N).

    Eq. (18) fixed: (pi/3)(r_j^2 + r_j r_{j+1} + r_{j+1}^2)(h_{j+1} - h_j); Eq. (19):
    (pi/2)(sigma_{j+1} + sigma_j)(r_{j+1}^2 - r_j^2 + 2 mu r_j (h_{j+1} - h_j)), ``sigma`` in Pa.
    """
    volume, force = 0.0, 0.0
    for j in range(r.size - 1):
        r1, r2, dh = r[j], r[j + 1], h[j + 1] - h[j]
        volume += np.pi / 3.0 * (r1 * r1 + r1 * r2 + r2 * r2) * dh
        force += 0.5 * np.pi * (sigma[j + 1] + sigma[j]) * (r2 * r2 - r1 * r1 + 2.0 * mu * r1 * dh)
    return volume, force


@dataclass(frozen=True)
class Nose:
    """A nose contour from the tip to the shank junction: radii ``r`` and axial positions ``h`` in m
    (the module docstring's frame)."""

    r: np.ndarray
    h: np.ndarray

    @property
    def front(self) -> float:
        """Axial position in m of the foremost point of nose material: the last point on the axis
        before the first one off it (a zero-radius needle in front holds no material); the
        junction if no point is off the axis."""
        off_axis = np.flatnonzero(self.r > 0)
        return float(self.h[max(off_axis[0] - 1, 0)] if off_axis.size else self.h[-1])

    @property
    def length(self) -> float:
        """Axial distance in m from :attr:`front` to the shank junction."""
        return float(self.h[-1] - self.front)

    @property
    def volume(self) -> float:
        """Volume in m^3 of the solid under the contour (Eq. (18), fixed, without rho_p)."""
        r, h = np.asarray(self.r, float), np.asarray(self.h, float)
        return float(volume_and_force(np.zeros(r.size), r, h, 0.0)[0])

    @property
    def valid(self) -> bool:
        """True if the contour is not :func:`folded` (h non-decreasing, 0 <= r <= junction radius)."""
        return not folded(self.r, self.h, float(self.r[-1]))

    def sawtooth(self, last: int = 20, order: int = 1) -> int:
        """Sign changes of the radius differences of ``order`` over the ``last`` segments before
        the junction: 0 on a smooth nose, about ``last - order`` on an odd-even pattern."""
        d = np.diff(np.asarray(self.r, float)[-last - 1 :], n=order)
        return int(np.count_nonzero(d[1:] * d[:-1] < 0.0))

    @property
    def front_face_radius(self) -> float:
        """Radius in m out to which the contour, from its tip, stays within 45 degrees of normal
        to the axis (the blunt face that the default scheme forms)."""
        dr, dh = np.diff(self.r), np.diff(self.h)
        steep = (np.abs(dh) <= np.abs(dr)) & (dr > 0)
        k = int(np.argmin(steep)) if not steep.all() else steep.size
        return float(self.r[k])
