"""Mass-loss laws and the abrasion velocity: the paper's Eqs. (1)-(7)."""

from __future__ import annotations

import numpy as np

from . import _validate as check
from ._validate import V_MAX
from .abrasion import PAPER, wear_speed
from .forcing import STRESS_MAX
from .geometry import Projectile
from .target import Target

#: Eq. (2) constants fitted by the paper (section 2), dimensionless.
P_PAPER = 0.0162
Q_PAPER = 0.805


def velocities(velocity, name: str = "velocity") -> np.ndarray:
    """Return ``velocity`` (m/s, scalar or array) as a float array, every value finite, > 0 and
    at most :data:`V_MAX` (5 km/s): ``TypeError`` naming ``name`` for what is no real number
    (``True``, ``b"800"``, ``["800"]``), ``ValueError`` naming the first bad value."""
    v = check.array(name, velocity, "m/s")
    ok = np.isfinite(v) & (v > 0) & (v <= V_MAX)
    if v.size == 0 or not np.all(ok):
        bad = float(v[~ok].ravel()[0]) if v.size else None
        hint = f"; did you mean {bad / 1e3:g}?" if bad and 1e4 <= bad <= 1e3 * V_MAX else ""
        raise ValueError(
            f"{name} must be finite numbers > 0 and <= {V_MAX:g} m/s (values are in m/s), "
            f"got {'no values' if bad is None else f'{bad:g}'}{hint}"
        )
    return v


#: Largest p and q of Eq. (2) accepted, so that every product of the kernels stays finite in
#: float64 (p = 100 exhausts the nose in a few steps; q = 2 makes the wear rate grow as Vz^3).
P_MAX, Q_MAX = 100.0, 2.0


def check_pq(p: float, q: float) -> tuple[float, float]:
    """Validate the Eq. (2) constants: 0 < p <= :data:`P_MAX`, 0 < q <= :data:`Q_MAX`."""
    return check.finite("p", p, gt=0, le=P_MAX), check.finite("q", q, gt=0, le=Q_MAX)


def hardness_group(projectile: Projectile, target: Target) -> float:
    """The coefficient Moh rho_t / (2 Y_p) of Eq. (2), in s^2/m^2."""
    check.instance("projectile", projectile, Projectile)
    check.instance("target", target, Target)
    if target.mohs is None:
        raise ValueError(
            "target.mohs must be a number from 1 to 10 for the abrasion law (Eq. (2)), got None"
        )
    return target.mohs * target.density / (2.0 * projectile.yield_strength)


def mass_loss_eq1(velocity, c0: float):
    """Silling and Forrestal's mass-loss law, Eq. (1): dm/m0 = c0 Vs^2 / 2.

    ``velocity`` Vs in m/s; ``c0`` in s^2/m^2 (the paper: 0.13e-6 for case 3, 0.067e-6 for
    case 5). Returns the mass loss as a fraction; a fit, it exceeds 1 above Vs = sqrt(2 / c0).
    """
    v = velocities(velocity)
    c0 = check.finite("c0", c0, gt=0, unit="s^2/m^2")
    return _scalar(0.5 * c0 * v**2)


def mass_loss_eq2(velocity, projectile: Projectile, target: Target, *, p=P_PAPER, q=Q_PAPER):
    """The paper's dimensionless mass-loss law, Eq. (2): dm/m0 = p (Moh rho_t Vs^2 / (2 Y_p))^q.

    ``velocity`` Vs in m/s; the projectile and target supply Y_p (Pa), rho_t (kg/m^3) and Moh;
    ``p``, ``q`` dimensionless. Returns the mass loss as a fraction; a fit, it exceeds 1 where
    the group exceeds p^(-1/q) (:func:`mass_loss_exact` never does).
    """
    v = velocities(velocity)
    p, q = check_pq(p, q)
    return _scalar(p * (hardness_group(projectile, target) * v**2) ** q)


def mass_loss_exact(velocity, projectile: Projectile, target: Target, *, p=P_PAPER, q=Q_PAPER):
    """Exact integral of Eq. (4) over the whole penetration: dm/m0 = 1 - exp(-p (Moh rho_t Vs^2/(2 Y_p))^q).

    Eq. (4) states dm/m = p (Moh rho_t/(2 Y_p))^q d(Vz^(2q)); integrating from Vs to 0 gives this
    whatever the forcing function and nose shape. Eq. (2) is its first-order expansion.
    """
    return _scalar(-np.expm1(-np.asarray(mass_loss_eq2(velocity, projectile, target, p=p, q=q))))


def abrasion_coefficient(projectile: Projectile, target: Target, *, p=P_PAPER, q=Q_PAPER) -> float:
    """The factor k = (2 p q / rho_p) (Moh rho_t / (2 Y_p))^q of Eqs. (7) and (13), in
    m^3/kg (s/m)^(2q): times Vz^(2q-1) sigma_n (sin theta + mu cos theta) the abrasion velocity."""
    p, q = check_pq(p, q)
    group = hardness_group(projectile, target)  # checks the types first
    return 2.0 * p * q / projectile.density * group**q


def abrasion_velocity(
    vz, sigma_n, theta, projectile, target, *, p=P_PAPER, q=Q_PAPER, friction=0.0
):
    """Abrasion velocity of the nose surface in m/s: :func:`replicate.abrasion.wear_speed`
    (Eqs. (7)/(13)) with the coefficient of :func:`abrasion_coefficient`.

    ``vz`` Vz in m/s (>= 0), ``sigma_n`` in Pa (0 to :data:`replicate.forcing.STRESS_MAX`),
    ``theta`` between the surface tangent and the axis in rad (0 to pi/2), scalars or arrays;
    ``friction`` mu, 0 <= mu <= 1.
    """
    mu = check.friction(friction)
    limits = {"vz": (V_MAX, "m/s"), "sigma_n": (STRESS_MAX, "Pa"), "theta": (0.5 * np.pi, "rad")}
    vz, sigma_n, theta = (check.array(n, x) for n, x in zip(limits, (vz, sigma_n, theta)))
    for (name, (hi, unit)), x in zip(limits.items(), (vz, sigma_n, theta)):
        bad = x[~(np.isfinite(x) & (x >= 0) & (x <= hi))].ravel()
        if bad.size:
            raise ValueError(
                f"{name} must be finite numbers >= 0 and <= {hi:g} {unit}, got {bad[0]:g}"
            )
    k = abrasion_coefficient(projectile, target, p=p, q=q)
    with np.errstate(divide="ignore"):  # Vz^(2q-1) is taken as 0 at Vz = 0, as in the kernels
        kv = k * np.where(vz > 0, vz ** (2 * q - 1), 0.0)
    args = np.broadcast_arrays(kv, sigma_n, np.sin(theta), np.cos(theta))
    if args[0].ndim == 0:
        return float(wear_speed(*(float(x) for x in args), mu, PAPER, 1.0))
    return wear_speed(*(np.ascontiguousarray(x) for x in args), mu, PAPER, 1.0)


def _scalar(x):
    x = np.asarray(x, dtype=float)
    return float(x) if x.ndim == 0 else x
