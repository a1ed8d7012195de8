"""The forcing function of the target response, Eq. (17): sigma_n = A + B Vn + C Vn^2."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _validate as check
from .target import Target


def forrestal_s(strength: float) -> float:
    """Forrestal's empirical constant S = 82.6 (f_c / 1 MPa)^-0.544 (dimensionless), ref. [5].

    Parameters
    ----------
    strength : float
        Unconfined compressive strength f_c in Pa.
    """
    fc = check.finite("strength", strength, gt=0, unit="Pa")
    return 82.6 * (fc / 1e6) ** -0.544


@dataclass(frozen=True)
class Forcing:
    """Normal stress on the nose as a polynomial of the normal velocity, Eq. (17).

    Parameters
    ----------
    A : float
        Static term in Pa (> 0, so that the projectile stops).
    B : float
        Linear term in Pa s/m (>= 0).
    C : float
        Quadratic (inertial) term in kg/m^3 (>= 0).
    """

    A: float
    B: float = 0.0
    C: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "A", check.finite("A", self.A, gt=0, unit="Pa"))
        object.__setattr__(self, "B", check.finite("B", self.B, ge=0, unit="Pa s/m"))
        object.__setattr__(self, "C", check.finite("C", self.C, ge=0, unit="kg/m^3"))

    @classmethod
    def forrestal(cls, target: Target) -> "Forcing":
        """Forrestal's semi-empirical recipe used by the paper: A = S f_c, B = 0, C = rho_t.

        The paper rounds the result to A = 540 MPa (f_c = 63 MPa) and 530 MPa (58.4 MPa); the
        recipe itself gives 546 MPa and 528 MPa.
        """
        return cls(A=forrestal_s(target.strength) * target.strength, B=0.0, C=target.density)

    def stress(self, vn):
        """Normal stress sigma_n in Pa at normal velocity ``vn`` in m/s, Eq. (17)."""
        vn = np.asarray(vn, dtype=float)
        return self.A + self.B * vn + self.C * vn**2
