"""Closed-form depths of penetration for a rigid projectile (the tunnel alone, Forrestal's crater
and tunnel, Li and Chen's formula), for comparison with the procedure."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from . import _validate as check
from .forcing import Forcing
from .geometry import DIAMETER_MAX, Projectile
from .laws import _scalar, velocities
from .target import Target

#: Depth of Forrestal's crater in shank radii a (2 calibers, refs. [5], [6]).
CRATER_RADII = 4.0


def rigid_depth(projectile: Projectile, forcing: Forcing, velocity):
    """Exact depth in m of the rigid projectile under sigma_n = A + C Vn^2 (``forcing.B`` = 0),
    no friction, striking ``velocity`` in m/s: m dV/dt = -pi a^2 (A + N C V^2) integrates to
    P = m / (2 pi a^2 C N) ln(1 + N C Vs^2 / A), the limit of ``simulate(abrasion=False)``."""
    v, m, area, n = _rigid(projectile, forcing, velocity)
    if forcing.B != 0:
        raise ValueError(f"forcing.B must be 0 for the closed form, got {forcing.B:g}")
    if forcing.C == 0:
        return _scalar(m * v**2 / (2 * area * forcing.A))
    return _scalar(m / (2 * area * forcing.C * n) * np.log1p(n * forcing.C * v**2 / forcing.A))


def rigid_duration(projectile: Projectile, forcing: Forcing, velocity):
    """Time in s for the rigid projectile at ``velocity`` m/s to stop under A + C Vn^2, no
    friction: t = m / (pi a^2 sqrt(A N C)) arctan(Vs sqrt(N C / A)). B and friction only add
    resistance, so this bounds the rigid penetration time (the procedure's step scales with it).
    """
    v, m, area, n = _rigid(projectile, forcing, velocity)
    if forcing.C == 0:
        return _scalar(m * v / (area * forcing.A))
    nc = n * forcing.C
    return _scalar(m / (area * np.sqrt(forcing.A * nc)) * np.arctan(v * np.sqrt(nc / forcing.A)))


def _rigid(projectile, forcing, velocity):
    """The checked velocities (m/s) and m (kg), pi a^2 (m^2), N* of the rigid closed forms."""
    check.instance("projectile", projectile, Projectile)
    check.instance("forcing", forcing, Forcing)
    v, a = velocities(velocity), projectile.radius
    return v, projectile.mass, np.pi * a**2, projectile.nose_factor


def crater_exit_velocity(mass, crater_depth, f0, f1, f2, velocity):
    """Velocity V1 in m/s at the end of Forrestal's crater (refs. [5], [6]); its one definition.

    Over the crater of depth D (m) the force F = c z meets the tunnel force
    F0(V1) = f0 + f1 V1 + f2 V1^2 (N, N s/m, N s^2/m^2) and takes the kinetic energy
    m (Vs^2 - V1^2) / 2 = c D^2 / 2: V1 is the positive root of
    (m + D f2) V1^2 + D f1 V1 + D f0 - m Vs^2 = 0, or 0 (the projectile stops in the crater).
    """
    v = np.asarray(velocity, dtype=float)
    quad, lin, const = mass + crater_depth * f2, crater_depth * f1, crater_depth * f0 - mass * v * v
    root = (-lin + np.sqrt(np.maximum(lin * lin - 4.0 * quad * const, 0.0))) / (2.0 * quad)
    return _scalar(np.where(const < 0.0, root, 0.0))


def _rigid_inputs(
    projectile, target, forcing, *, mass=None, diameter=None, crh=None, strength=None, density=None
):
    """(m in kg, d in m, N*, nose length in m, A = S f_c in Pa, rho_t in kg/m^3) of a closed form,
    from a :class:`Projectile` or a sharp ogive's ``mass``, ``diameter``, ``crh`` (N* and the
    nose length by :class:`Projectile`'s own formulas), and from ``forcing`` (B = 0) or
    Forrestal's recipe of ``target`` or of ``strength`` and ``density``."""
    if projectile is None:
        m = check.finite("mass", mass, gt=0, unit="kg")
        d = check.finite("diameter", diameter, gt=0, le=DIAMETER_MAX, unit="m")
        shape = SimpleNamespace(crh=check.finite("crh", crh, ge=0.5), radius=d / 2, tip_radius=0.0)
        n, length = Projectile.nose_factor.fget(shape), Projectile.sharp_nose_length.fget(shape)
    else:
        if not (mass is None and diameter is None and crh is None):
            raise ValueError("give the projectile either as a Projectile or as mass, diameter, crh")
        p = check.instance("projectile", projectile, Projectile)
        m, d, n, length = p.mass, p.diameter, p.nose_factor, p.nose_length
    if forcing is None:
        if target is None:
            target = Target(density=density, strength=strength)
        forcing = Forcing.forrestal(check.instance("target", target, Target))
    check.instance("forcing", forcing, Forcing)
    if forcing.B != 0:
        raise ValueError(f"forcing.B must be 0 for the closed form, got {forcing.B:g}")
    return m, d, n, length, forcing.A, forcing.C


def forrestal_depth(projectile=None, target=None, velocity=None, forcing=None, **quantities):
    """Forrestal's closed-form depth (refs. [5], [6]): a crater of depth 4a, then a tunnel, in m.

    P = m / (2 pi a^2 rho_t N*) ln(1 + N* rho_t V1^2 / (S f_c)) + 4a, V1 the velocity at the end
    of the crater (:func:`crater_exit_velocity`); P = Vs sqrt(m / c) <= 4a, c = pi a S f_c / 4,
    where the projectile stops in the crater. ``velocity`` in m/s; a :class:`Projectile` or its
    ``mass`` (kg), ``diameter`` (m), ``crh``; ``forcing`` (A for S f_c, C for rho_t), else
    Forrestal's recipe of a :class:`Target` or of its ``strength`` (Pa) and ``density`` (kg/m^3).

    Examples
    --------
    >>> round(forrestal_depth(velocity=800.0, mass=0.478, diameter=0.0203, crh=3.0,
    ...                       strength=63e6, density=2300.0), 3)
    0.781
    """
    m, d, n, _, s_fc, rho = _rigid_inputs(projectile, target, forcing, **quantities)
    v = velocities(velocity)
    a = d / 2
    area = np.pi * a * a
    v1 = crater_exit_velocity(m, CRATER_RADII * a, area * s_fc, 0.0, area * n * rho, v)
    tunnel = m / (2 * area * rho * n) * np.log1p(n * rho * v1**2 / s_fc) + CRATER_RADII * a
    crater = v * np.sqrt(4 * m / (np.pi * a * s_fc))
    return _scalar(np.where(v1 > 0, tunnel, crater))


def li_chen_depth(projectile=None, target=None, velocity=None, forcing=None, **quantities):
    """Li and Chen's dimensionless depth of penetration of a rigid projectile into concrete, in m.

    Li and Chen (2003), Int. J. Impact Eng. 28, 93-116 (``li2003``). With the impact function
    I = M Vs^2 / (S f_c d^3), the geometry function N = M / (N* rho_t d^3) and the crater depth
    k d, k = 0.707 + h/d for a nose of length h:

    x/d = sqrt((1 + k pi / (4N)) / (1 + I/N) * 4 k I / pi)        for x/d <= k (crater only),
    x/d = (2 N / pi) ln((1 + I/N) / (1 + k pi / (4N))) + k         for x/d > k.

    N* is :attr:`Projectile.nose_factor`; S f_c is ``forcing.A`` or Forrestal's
    (:meth:`Forcing.forrestal`), not Li and Chen's own fit, so that this formula and
    :func:`forrestal_depth` differ only by the crater. Inputs as for :func:`forrestal_depth`.
    """
    m, d, n_star, h, s_fc, rho = _rigid_inputs(projectile, target, forcing, **quantities)
    v = velocities(velocity)
    impact, geometry, k = m * v**2 / (s_fc * d**3), m / (n_star * rho * d**3), 0.707 + h / d
    entry = 1 + k * np.pi / (4 * geometry)
    crater = np.sqrt(entry / (1 + impact / geometry) * 4 * k * impact / np.pi)
    tunnel = 2 * geometry / np.pi * np.log((1 + impact / geometry) / entry) + k
    return _scalar(d * np.where(impact <= k * np.pi / 4, crater, tunnel))
