"""A straightforward transcription of the paper's procedure, Eqs. (8)-(22), in plain Python.

This is the speed baseline and an independent cross-check of ``replicate``'s ``scheme="paper"``:
one loop over time steps, inner loops over the contour nodes, scalars from the :mod:`math`
module and Python lists, the way the paper's MATLAB procedure reads. No numpy, no numba.

The numerics are exactly those of ``scheme="paper"`` (``replicate.schemes.paper``):

* the nose contour has J segments, nodes j = 0 (tip) .. J (shank junction), equally spaced in h
  from h = 0 to h = l, with r_j on the intact tangent ogive and r_J = a;
* Eq. (16) with both differences at the same time level: theta_j = arctan(dr/dh) of segment j
  (pi/2 with the sign of dr for a zero-length dh, 0 for a zero-length segment);
* Eqs. (11)-(12): the angle at a node is the mean of the two segments meeting there; at the tip
  the other segment is the mirror image of the first (angle -theta_0), at the junction the shank
  (angle 0);
* Eq. (13) with Vz = 0 giving v_a = 0; Eqs. (14)-(15) with r clipped at 0 (a node never crosses
  the axis); the junction node keeps r = a (it slides along the shank by Eq. (15) only);
* Eq. (18) with the frustum volume (pi/3)(r_j^2 + r_j r_{j+1} + r_{j+1}^2)(h_{j+1} - h_j) rho_p per
  segment plus the shank mass (m0 minus the initial frustum mass), less the shank length the
  junction has receded along (pi a^2 (h_J - l) rho_p);
* a_0 = 0; the deceleration is constant over a step; the step in which Vz would become negative
  is shortened to end at Vz = 0;
* no step ends past t_max;
* after each step the run ends, in this order, if the contour has folded (h decreasing along it,
  or r outside [0, a]: "folded contour"), if the axial force is not positive while Vz > 0
  ("thrust"), if the mass has grown by more than 1e-12 m0 ("mass gain"), if every node but the
  junction is within 1 % of a from the axis while Vz > 0 ("collapsed while moving"); then when
  Vz = 0 ("stopped"), when a node reaches the tail or the mass is used up ("nose exhausted"), at
  t >= t_max ("time limit") or after max_steps steps ("step limit").

Everything is SI: m, kg, s, m/s, Pa.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

REASONS = (
    "stopped",
    "nose exhausted",
    "time limit",
    "step limit",
    "folded contour",
    "thrust",
    "mass gain",
    "collapsed while moving",
)


@dataclass
class BaselineResult:
    """Outcome of :func:`simulate`: final values, histories (lists) and the final contour.

    Attributes
    ----------
    depth : float
        Depth of penetration z in m.
    mass_loss : float
        (m0 - m_final) / m0, a fraction.
    reason : str
    steps : int
    t, z, v, a, m : list of float
        Histories of time (s), depth (m), velocity (m/s), deceleration (m/s^2, positive), mass (kg).
    r, h : list of float
        Final node radii and axial positions in m, tip to junction.
    """

    depth: float
    mass_loss: float
    reason: str
    steps: int
    t: list
    z: list
    v: list
    a: list
    m: list
    r: list
    h: list


def segment_angle(dr, dh):
    """Eq. (16): the angle of a segment, arctan(dr/dh), in rad."""
    if dh == 0.0:
        return 0.0 if dr == 0.0 else math.copysign(0.5 * math.pi, dr)
    return math.atan(dr / dh)


def frustum_mass(r, h, rho):
    """Eq. (18) (fixed): the mass in kg of the frustums between the nodes."""
    mass = 0.0
    for j in range(len(r) - 1):
        mass += (
            math.pi / 3.0 * (r[j] ** 2 + r[j] * r[j + 1] + r[j + 1] ** 2) * (h[j + 1] - h[j]) * rho
        )
    return mass


def simulate(
    projectile,
    target,
    velocity,
    *,
    forcing,
    abrasion=True,
    p=0.0162,
    q=0.805,
    friction=0.0,
    dt=2.5e-7,
    nodes=128,
    t_max=0.1,
    max_steps=2_000_000,
):
    """Run Eqs. (8)-(22) for one striking velocity.

    Parameters
    ----------
    projectile : replicate.Projectile
        Only its attributes are read: mass (kg), diameter (m), crh, length (m), density (kg/m^3),
        yield_strength (Pa).
    target : replicate.Target
        density (kg/m^3) and mohs.
    velocity : float
        Striking velocity Vs in m/s.
    forcing : replicate.Forcing
        A (Pa), B (Pa s/m), C (kg/m^3) of Eq. (17).
    abrasion : bool
        False keeps the nose intact (v_a = 0).
    p, q : float
        Constants of Eq. (2).
    friction : float
        mu of Eqs. (13) and (19).
    dt : float
        Time step Delta t in s (Eq. (22)).
    nodes : int
        Number of contour segments J.
    t_max : float
        Time limit in s.
    max_steps : int
        Step limit.

    Returns
    -------
    BaselineResult
    """
    mu = friction
    A, B, C = forcing.A, forcing.B, forcing.C
    rho = projectile.density
    m0 = projectile.mass
    a_shank = 0.5 * projectile.diameter  # shank radius a
    s = 2.0 * projectile.crh * a_shank  # ogive radius
    l_nose = a_shank * math.sqrt(4.0 * projectile.crh - 1.0)  # nose length l
    # Eq. (7)'s constant: (2 p q / rho_p) (Moh rho_t / (2 Y_p))^q
    if abrasion:
        k = (
            2.0
            * p
            * q
            / rho
            * (target.mohs * target.density / (2.0 * projectile.yield_strength)) ** q
        )
    else:
        k = 0.0

    # initial contour: equal steps in h, r on the tangent ogive
    J = nodes
    h = [l_nose * j / J for j in range(J + 1)]
    r = [math.sqrt(max(s * s - (l_nose - hj) ** 2, 0.0)) - (s - a_shank) for hj in h]
    h[J] = l_nose
    r[J] = a_shank
    shank_mass = m0 - frustum_mass(r, h, rho)

    # initial conditions: t_0 = 0, a_0 = 0, Vz^0 = Vs, z_0 = 0
    t, z, v, a = 0.0, 0.0, float(velocity), 0.0
    mass = shank_mass + frustum_mass(r, h, rho)
    T, Z, V, D, M = [t], [z], [v], [-a], [mass]
    theta = [0.0] * (J + 1)  # node angles
    sigma = [0.0] * (J + 1)  # nodal normal stresses
    steps = 0
    while True:
        step = min(dt, t_max - t)  # never past t_max
        final = v + a * step <= 0.0
        if final:  # Vz reaches 0 within this step
            step = v / -a
        z = z + v * step + 0.5 * a * step * step  # Eqs. (8)-(9)
        v = 0.0 if final else v + a * step  # Eq. (10)
        t = min(t + step, t_max)  # Eq. (22)

        # node angles at time level i: means of adjacent segment angles, Eqs. (11)-(12), (16)
        previous = -segment_angle(r[1] - r[0], h[1] - h[0])  # the tip's mirror segment
        for j in range(J):
            current = segment_angle(r[j + 1] - r[j], h[j + 1] - h[j])
            theta[j] = 0.5 * (previous + current)
            previous = current
        theta[J] = 0.5 * previous  # the shank has angle 0

        for j in range(J + 1):
            vn = v * math.sin(theta[j])  # Eq. (11)
            vt = v * math.cos(theta[j])  # Eq. (12)
            sigma[j] = A + B * vn + C * vn * vn  # Eq. (17)
            if v > 0.0:  # Eq. (13)
                va = k * v ** (2.0 * q - 2.0) * sigma[j] * (vn + mu * vt)
            else:
                va = 0.0
            r[j] = max(r[j] - va * math.cos(theta[j]) * step, 0.0)  # Eq. (14), clipped at the axis
            h[j] = h[j] + va * math.sin(theta[j]) * step  # Eq. (15)
        r[J] = a_shank  # the junction stays on the shank

        mass_before = mass
        mass = shank_mass + frustum_mass(r, h, rho)  # Eq. (18)
        mass -= rho * math.pi * a_shank**2 * (h[J] - l_nose)  # the shank starts at the junction
        force = 0.0
        for j in range(J):  # Eqs. (19)-(20)
            area = r[j + 1] ** 2 - r[j] ** 2 + 2.0 * mu * r[j] * (h[j + 1] - h[j])
            force += 0.5 * math.pi * (sigma[j + 1] + sigma[j]) * area
        a = -force / mass  # Eq. (21)
        steps += 1
        T.append(t)
        Z.append(z)
        V.append(v)
        D.append(-a)
        M.append(mass)

        folded = any(h[j + 1] < h[j] for j in range(J)) or min(r) < 0.0 or max(r) > a_shank
        if folded:
            reason = 4
            break
        if v > 0.0 and force <= 0.0:
            reason = 5
            break
        if mass > mass_before + 1e-12 * m0:
            reason = 6
            break
        if v > 0.0 and max(r[:J]) < 0.01 * a_shank:
            reason = 7
            break
        if v <= 0.0:
            reason = 0
            break
        if max(h) >= projectile.length or mass <= 0.0:
            reason = 1
            break
        if t >= t_max:
            reason = 2
            break
        if steps >= max_steps:
            reason = 3
            break
    return BaselineResult(
        depth=z,
        mass_loss=1.0 - mass / m0,
        reason=REASONS[reason],
        steps=steps,
        t=T,
        z=Z,
        v=V,
        a=D,
        m=M,
        r=r,
        h=h,
    )
