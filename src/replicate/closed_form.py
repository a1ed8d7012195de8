"""Closed-form depths of penetration for a rigid projectile, for comparison with the procedure."""

from __future__ import annotations

import numpy as np

from . import _validate as check
from .forcing import Forcing, forrestal_s
from .geometry import Projectile
from .laws import _scalar, velocities
from .target import Target


def rigid_depth(projectile: Projectile, forcing: Forcing, velocity):
    """Exact depth of the rigid projectile under sigma_n = A + C Vn^2 with no friction, in m.

    m dV/dt = -pi a^2 (A + N C V^2) integrates to P = m / (2 pi a^2 C N) ln(1 + N C Vs^2 / A).
    This is the limit the numerical procedure must reach with ``abrasion=False`` (B = 0, mu = 0).

    Parameters
    ----------
    projectile : Projectile
    forcing : Forcing
        Must have B = 0; with C = 0 the depth is m Vs^2 / (2 pi a^2 A).
    velocity : float or array
        Striking velocity in m/s.
    """
    check.instance("projectile", projectile, Projectile)
    check.instance("forcing", forcing, Forcing)
    if forcing.B != 0:
        raise ValueError(f"forcing.B must be 0 for the closed form, got {forcing.B:g}")
    v = velocities(velocity)
    m, a, n = projectile.mass, projectile.radius, projectile.nose_factor
    if forcing.C == 0:
        return _scalar(m * v**2 / (2 * np.pi * a**2 * forcing.A))
    return _scalar(
        m / (2 * np.pi * a**2 * forcing.C * n) * np.log1p(n * forcing.C * v**2 / forcing.A)
    )


def rigid_duration(projectile: Projectile, forcing: Forcing, velocity):
    """Time in s for the rigid projectile to stop under sigma_n = A + C Vn^2 with no friction.

    m dV/dt = -pi a^2 (A + N C V^2) gives t = m / (pi a^2 sqrt(A N C)) arctan(Vs sqrt(N C / A))
    (t = m Vs / (pi a^2 A) with C = 0). ``forcing.B`` and friction only add resistance, so this is
    an upper bound on the rigid penetration time; the procedure measures its step against it.

    Parameters
    ----------
    projectile : Projectile
    forcing : Forcing
    velocity : float or array
        Striking velocity in m/s.
    """
    check.instance("projectile", projectile, Projectile)
    check.instance("forcing", forcing, Forcing)
    v = velocities(velocity)
    m, a, n = projectile.mass, projectile.radius, projectile.nose_factor
    area = np.pi * a**2
    if forcing.C == 0:
        return _scalar(m * v / (area * forcing.A))
    nc = n * forcing.C
    return _scalar(m / (area * np.sqrt(forcing.A * nc)) * np.arctan(v * np.sqrt(nc / forcing.A)))


def forrestal_depth(
    projectile: Projectile, target: Target, velocity, forcing: Forcing | None = None
):
    """Forrestal's closed-form depth (ref. [5]): a crater of depth 4a, then a tunnel, in m.

    P = m / (2 pi a^2 rho_t N) ln(1 + N rho_t V1^2 / (S f_c)) + 4a, with
    V1^2 = (m Vs^2 - 4 pi a^3 S f_c) / (m + 4 pi a^3 N rho_t) the velocity at the end of the crater.

    Parameters
    ----------
    projectile, target : Projectile, Target
    velocity : float or array
        Striking velocity in m/s.
    forcing : Forcing, optional
        Use its A for S f_c and its C for rho_t (for example the paper's rounded A = 540 MPa);
        by default Forrestal's recipe S = 82.6 (f_c/1 MPa)^-0.544, rho_t of the target.

    Notes
    -----
    Below the velocity at which V1 = 0 the projectile stops in the crater, where the force grows
    linearly with depth (F = c z, c = pi a S f_c / 4): there P = Vs sqrt(m / c) <= 4a.
    """
    check.instance("projectile", projectile, Projectile)
    check.instance("target", target, Target)
    if forcing is not None:
        check.instance("forcing", forcing, Forcing)
    v = velocities(velocity)
    s_fc = forrestal_s(target.strength) * target.strength if forcing is None else forcing.A
    rho = target.density if forcing is None else forcing.C
    m, a, n = projectile.mass, projectile.radius, projectile.nose_factor
    v1sq = (m * v**2 - 4 * np.pi * a**3 * s_fc) / (m + 4 * np.pi * a**3 * n * rho)
    tunnel = (
        m / (2 * np.pi * a**2 * rho * n) * np.log1p(n * rho * np.maximum(v1sq, 0.0) / s_fc) + 4 * a
    )
    crater = v * np.sqrt(4 * m / (np.pi * a * s_fc))
    return _scalar(np.where(v1sq > 0, tunnel, crater))
