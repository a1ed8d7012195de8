"""The abrasion velocity of the nose surface, Eqs. (7) and (13): the one definition that both
schemes' kernels and :func:`replicate.laws.abrasion_velocity` call. Compiled with numba.

Eq. (7): v_a = (2 p q / rho_p) (Moh rho_t / (2 Y_p))^q Vz^(2q-1) sigma_n (sin theta + mu cos theta),
with theta the angle between the surface tangent and the axis. Eq. (13) is the same in the
procedure's variables, V^(2q-2) sigma_n (Vn + mu Vt) with Vn = Vz sin theta, Vt = Vz cos theta;
written as Eq. (7) it has no 0 times infinity at Vz = 0.

A second local law, ``law="sliding"`` (:func:`wear_speed`): the recession speed proportional to
the sliding work sigma_n Vt, Vt = Vz cos theta, v_a = k Vz^(2q-1) c(Vz) sigma_n cos theta, zero on
a face normal to the axis and largest where the surface runs along the axis. The factor c(Vz)
(:func:`sliding_ratio`) makes the intact nose lose mass at the rate of Eq. (4) at every Vz, so
the two laws differ only in where the mass comes off.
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
def surface_speed(kv, sigma_n, sin_theta, cos_theta, mu):
    """Eqs. (7)/(13): the abrasion velocity v_a = kv sigma_n (sin theta + mu cos theta), in m/s.

    Parameters
    ----------
    kv : float
        k Vz^(2q-1), k the coefficient of :func:`replicate.laws.abrasion_coefficient` and
        Vz^(2q-1) from :func:`velocity_power`, in m/s per Pa (a kernel passes it times dt to get
        the displacement in one step).
    sigma_n : float or array
        Normal stress in Pa (Eq. (17)).
    sin_theta, cos_theta : float or array
        Sine and cosine of the angle between the surface tangent and the axis. v_a is
        homogeneous in them: with (1, cot theta) it gives v_a / sin theta, the rate at which the
        profile h = f(r) recedes along the axis (the default scheme).
    mu : float
        Friction coefficient.
    """
    return kv * sigma_n * (sin_theta + mu * cos_theta)


@njit(cache=True)
def sliding_ratio(v, A, B, C, intact):
    """c(Vz) of the sliding law: Eq. (7)'s rate of mass loss on the intact nose over the sliding law's.

    c = (A J0 + B V J1 + C V^2 J2) / (A K0 + B V K1 + C V^2 K2) (dimensionless), with
    J_n = int sin^n(theta) (sin theta + mu cos theta) dS and K_n = int sin^n(theta) cos theta dS
    over the intact nose, ``intact = (J0, J1, J2, K0, K1, K2)`` in m^2
    (:func:`replicate.forcing.intact_integrals`): with sigma_n = A + B Vn + C Vn^2 (Eq. (17)),
    the numerator is the axial force of Eqs. (19)-(20) that drives Eq. (4), and the denominator
    is int sigma_n cos theta dS. ``v`` in m/s, A in Pa, B in Pa s/m, C in kg/m^3.
    """
    j0, j1, j2, k0, k1, k2 = intact
    return (A * j0 + B * v * j1 + C * v * v * j2) / (A * k0 + B * v * k1 + C * v * v * k2)


@njit(cache=True)
def wear_speed(kv, sigma_n, sin_theta, cos_theta, mu, law, ratio):
    """The recession speed of the nose surface under wear law ``law``, in m/s.

    ``PAPER``: Eq. (7), :func:`surface_speed`. ``SLIDING``: kv ``ratio`` sigma_n cos theta,
    proportional to the sliding work sigma_n Vt with Vt = Vz cos theta (the Vz is in kv), with
    ``ratio`` = :func:`sliding_ratio`. Both are homogeneous of degree 1 in (sin theta,
    cos theta), as :func:`surface_speed` is; the arguments are those of :func:`surface_speed`.
    """
    if law == SLIDING:
        return kv * ratio * sigma_n * cos_theta
    return surface_speed(kv, sigma_n, sin_theta, cos_theta, mu)
