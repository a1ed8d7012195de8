"""The paper's procedure, Eqs. (8)-(22), transcribed in plain Python: the speed baseline of
``make bench`` and an oracle of ``replicate``'s ``scheme="paper"`` (``tests/test_baseline.py``).

One loop over the time steps, inner loops over the contour nodes, :mod:`math` and lists, the way
the paper's MATLAB procedure reads; no numpy, no numba. The numerics are those of the paper
scheme: J segments, nodes j = 0 (tip) .. J (junction) equally spaced in h on the intact tangent
ogive; Eq. (16) at one time level, theta = arctan(dr/dh) of each segment; the angle at a node the
mean of its two segments' (at the tip the mirror image of the first, at the junction the shank's
0), Eqs. (11)-(12); Eq. (13) with v_a = 0 once Vz = 0; Eqs. (14)-(15) with r clipped at the axis,
every node moved (``junction="printed"``: Eq. (18) as frustums plus the shank) or the junction
kept at r = a (``"pinned"``: the shank less the length the junction has receded along); a_0 = 0,
a constant deceleration per step, the last step shortened to end at Vz = 0, no step past t_max.
After each step the run ends, in this order, on a folded contour (h decreasing, or r outside [0, r_J]), a non-positive axial force while Vz > 0 ("thrust"), a mass
gain above 1e-12 m0, every node but the junction within 1 % of a from the axis while Vz > 0
("collapsed while moving"); then at Vz = 0 ("stopped"), a node at the tail or no mass left ("nose
exhausted"), t >= t_max ("time limit") or max_steps ("step limit"). Everything is SI.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass
class BaselineResult:
    """Outcome of :func:`simulate`: depth (m), mass_loss ((m0 - m) / m0), reason, steps; the
    histories t (s), z (m), v (m/s), a (deceleration, m/s^2, positive), m (kg) as lists; the final
    node radii r and axial positions h (m), tip to junction."""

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
    junction="printed",
):
    """Run Eqs. (8)-(22) for one striking velocity ``velocity`` (m/s).

    Reads only the attributes of ``projectile`` (mass, diameter, crh, length, density,
    yield_strength), ``target`` (density, mohs) and ``forcing`` (A, B, C of Eq. (17)); ``p``, ``q``
    are Eq. (2)'s constants, ``friction`` is mu of Eqs. (13) and (19), ``dt`` the step (s),
    ``nodes`` the number of segments J, ``t_max`` (s) and ``max_steps`` the limits. Returns a
    :class:`BaselineResult`.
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
        if junction == "pinned":
            r[J] = a_shank  # the junction stays on the shank
        mass_before = mass
        mass = shank_mass + frustum_mass(r, h, rho)  # Eq. (18)
        if junction == "pinned":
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

        folded = (
            any(h[j + 1] < h[j] for j in range(J)) or min(r) < 0.0 or max(r) > min(r[J], a_shank)
        )
        if folded:
            reason = "folded contour"
            break
        if v > 0.0 and force <= 0.0:
            reason = "thrust"
            break
        if mass > mass_before + 1e-12 * m0:
            reason = "mass gain"
            break
        if v > 0.0 and max(r[:J]) < 0.01 * a_shank:
            reason = "collapsed while moving"
            break
        if v <= 0.0:
            reason = "stopped"
            break
        if max(h) >= projectile.length or mass <= 0.0:
            reason = "nose exhausted"
            break
        if t >= t_max:
            reason = "time limit"
            break
        if steps >= max_steps:
            reason = "step limit"
            break
    return BaselineResult(
        depth=z,
        mass_loss=1.0 - mass / m0,
        reason=reason,
        steps=steps,
        t=T,
        z=Z,
        v=V,
        a=D,
        m=M,
        r=r,
        h=h,
    )
