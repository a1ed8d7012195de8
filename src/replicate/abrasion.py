"""The abrasion velocity of the nose surface, Eqs. (7) and (13): the one definition that both
schemes' kernels and :func:`replicate.laws.abrasion_velocity` call. Compiled with numba.

Eq. (7): v_a = (2 p q / rho_p) (Moh rho_t / (2 Y_p))^q Vz^(2q-1) sigma_n (sin theta + mu cos theta),
with theta the angle between the surface tangent and the axis. Eq. (13) is the same in the
procedure's variables, V^(2q-2) sigma_n (Vn + mu Vt) with Vn = Vz sin theta, Vt = Vz cos theta;
written as Eq. (7) it has no 0 times infinity at Vz = 0.
"""

from __future__ import annotations

from numba import njit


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
