"""The abrasion velocity of the nose surface, Eqs. (7) and (13): the one definition that both
schemes' kernels and :func:`replicate.laws.abrasion_velocity` call. Compiled with numba.

Eq. (7): v_a = k Vz^(2q-1) sigma_n (sin theta + mu cos theta), theta the angle between the
surface tangent and the axis (Eq. (13) in the procedure's variables, written without 0 times
infinity at Vz = 0). ``law="sliding"``: v_a = k Vz^(2q-1) c(Vz) sigma_n cos theta, proportional
to the sliding work, with c(Vz) (:func:`sliding_ratio`) such that the intact nose loses mass at
Eq. (4)'s rate: the two laws differ only in where the mass comes off.
"""

from __future__ import annotations

from numba import njit

#: Codes of the wear laws (``replicate.procedure.LAWS`` names them): Eq. (7), and sliding work.
PAPER, SLIDING = 0, 1


@njit(cache=True)
def velocity_power(v, q):
    """Vz^(2q-1), taken as 0 at Vz = 0 (where the paper's V^(2q-2)(Vn + mu Vt) is 0 times infinity)."""
    return v ** (2.0 * q - 1.0) if v > 0.0 else 0.0


@njit(cache=True)
def sliding_ratio(v, A, B, C, intact):
    """c(Vz) of the sliding law: Eq. (7)'s rate of mass loss on the intact nose over the sliding law's.

    c = (A J0 + B V J1 + C V^2 J2) / (A K0 + B V K1 + C V^2 K2) (dimensionless) with the
    integrals ``intact`` of :func:`replicate.forcing.intact_integrals`: the axial force that
    drives Eq. (4) over int sigma_n cos theta dS. ``v`` in m/s, A in Pa, B in Pa s/m, C in kg/m^3.
    """
    j0, j1, j2, k0, k1, k2 = intact
    return (A * j0 + B * v * j1 + C * v * v * j2) / (A * k0 + B * v * k1 + C * v * v * k2)


@njit(cache=True)
def wear_speed(kv, sigma_n, sin_theta, cos_theta, mu, law, ratio):
    """The recession speed in m/s of the nose surface under wear law ``law`` (the module docstring;
    ``ratio`` = :func:`sliding_ratio`): ``kv`` = k Vz^(2q-1) in m/s per Pa (times dt: the step's
    displacement), ``sigma_n`` in Pa. With (sin, cos) = (1, cot theta) the axial recession rate."""
    if law == SLIDING:
        return kv * ratio * sigma_n * cos_theta
    return kv * sigma_n * (sin_theta + mu * cos_theta)
