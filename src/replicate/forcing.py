"""The forcing function of the target response, Eq. (17): sigma_n = A + B Vn + C Vn^2."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from . import _validate as check
from .geometry import Projectile
from .target import STRENGTH_RANGE, Target

#: Gauss-Legendre points per piece of the intact nose (ogive, cap): rounding error (smooth).
QUADRATURE_POINTS = 64

#: Accepted static terms A in Pa (Forrestal's recipe gives 83 MPa to 1.9 GPa).
A_RANGE = (1e5, 1e12)
#: Largest normal stress in Pa that the forcing may reach at 5 km/s (about 100 times that of
#: any concrete); larger constants are unit slips and overflow the kernels' products.
STRESS_MAX = 1e14


@njit(cache=True)
def normal_stress(vz, sin_theta, sin2_theta, A, B, C):
    """Eq. (17): sigma_n = A + B Vn + C Vn^2 in Pa, with Vn = Vz sin(theta) (Eq. (11)).

    The one definition, called by both kernels and :meth:`Forcing.stress`. ``vz`` in m/s, ``sin_theta`` and its square
    (passed apart: the default scheme squares no root), A in Pa, B in Pa s/m, C in kg/m^3.
    """
    return A + B * vz * sin_theta + C * vz * vz * sin2_theta


def intact_integrals(projectile: Projectile, friction: float = 0.0) -> tuple[float, ...]:
    """Load integrals over the intact nose surface, in m^2: (J0, J1, J2, K0, K1, K2).

    J_n = int sin^n(theta) (sin theta + mu cos theta) dS and K_n = int sin^n(theta) cos theta dS
    (friction mu): with Eq. (17) the axial force of Eqs. (19)-(20) on the intact nose is
    A J0 + B V J1 + C V^2 J2, and int sigma_n cos theta dS = A K0 + B V K1 + C V^2 K2.
    Gauss-Legendre quadrature on the ogive and on a rounded tip's cap.
    """
    check.instance("projectile", projectile, Projectile)
    mu = check.friction(friction)
    a, s, b = projectile.radius, projectile.ogive_radius, projectile.tip_radius
    r_t = projectile.cap[1]
    beta_t = np.arccos((r_t + s - a) / s)  # the ogive's angle at its front end
    x, w = np.polynomial.legendre.leggauss(QUADRATURE_POINTS)
    beta = 0.5 * beta_t * (x + 1.0)
    pieces = [(beta, 2 * np.pi * (s * np.cos(beta) - (s - a)) * s * 0.5 * beta_t * w)]
    if b > 0.0:
        alpha_t = 0.5 * np.pi - beta_t
        alpha = 0.5 * alpha_t * (x + 1.0)
        pieces.append((0.5 * np.pi - alpha, 2 * np.pi * b * np.sin(alpha) * b * 0.5 * alpha_t * w))
    out = np.zeros(6)
    for theta, ds in pieces:
        sin, cos = np.sin(theta), np.cos(theta)
        for n in range(3):
            out[n] += np.sum(sin**n * (sin + mu * cos) * ds)
            out[3 + n] += np.sum(sin**n * cos * ds)
    return tuple(float(x) for x in out)


def intact_force(forcing: Forcing, integrals: tuple[float, ...], velocity: float) -> float:
    """Axial force in N of Eq. (17) on the intact nose at ``velocity`` (m/s): A J0 + B V J1 + C V^2 J2,
    ``integrals`` of :func:`intact_integrals`."""
    j0, j1, j2 = integrals[:3]
    return forcing.A * j0 + forcing.B * velocity * j1 + forcing.C * velocity**2 * j2


def forrestal_s(strength: float) -> float:
    """Forrestal's empirical constant S = 82.6 (f_c / 1 MPa)^-0.544 (dimensionless), ref. [5], of
    the strength f_c in Pa (within :data:`replicate.target.STRENGTH_RANGE`)."""
    fc = check.physical("strength", strength, *STRENGTH_RANGE, "Pa")
    return 82.6 * (fc / 1e6) ** -0.544


@dataclass(frozen=True)
class Forcing:
    """Normal stress on the nose as a polynomial of the normal velocity, Eq. (17).

    ``A`` in Pa within :data:`A_RANGE`, ``B`` >= 0 in Pa s/m, ``C`` >= 0 in kg/m^3, keeping the
    stress at 5 km/s below :data:`STRESS_MAX`.
    """

    A: float
    B: float = 0.0
    C: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "A", check.physical("A", self.A, *A_RANGE, "Pa"))
        object.__setattr__(self, "B", check.finite("B", self.B, ge=0, unit="Pa s/m"))
        object.__setattr__(self, "C", check.finite("C", self.C, ge=0, unit="kg/m^3"))
        top = self.A + self.B * check.V_MAX + self.C * check.V_MAX**2
        if not top <= STRESS_MAX:
            raise ValueError(
                f"B {self.B:g} Pa s/m and C {self.C:g} kg/m^3 give a stress of {top:.3g} Pa at "
                f"{check.V_MAX:g} m/s, above {STRESS_MAX:g} Pa: values are in SI units "
                "(C is about the target density, 2300 kg/m^3 for concrete)"
            )

    @classmethod
    def forrestal(cls, target: Target) -> Forcing:
        """Forrestal's semi-empirical recipe used by the paper: A = S f_c, B = 0, C = rho_t.

        The paper rounds the result to A = 540 MPa (f_c = 63 MPa) and 530 MPa (58.4 MPa); the
        recipe itself gives 546 MPa and 528 MPa.
        """
        check.instance("target", target, Target)
        return cls(A=forrestal_s(target.strength) * target.strength, B=0.0, C=target.density)

    def stress(self, vn):
        """Normal stress sigma_n in Pa of Eq. (17) at normal velocity ``vn`` in m/s."""
        return normal_stress(np.asarray(vn, dtype=float), 1.0, 1.0, self.A, self.B, self.C)
