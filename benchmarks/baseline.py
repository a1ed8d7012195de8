"""The paper's procedure, Eqs. (8)-(22), transcribed in plain Python: the speed baseline of
``make bench`` and an oracle of ``replicate``'s ``scheme="paper"`` (``tests/test_baseline.py``).

One loop over the time steps, loops over the contour nodes, :mod:`math` and lists, the way the
paper's MATLAB procedure reads; no numpy, no numba, nothing of ``replicate``. The paper scheme's
numerics: J segments, nodes j = 0 (tip) .. J (junction) equally spaced in h on the intact tangent
ogive; Eq. (16) at one time level; a node's angle the mean of its two segments' (at the tip the
mirror image of the first, at the junction the shank's 0); Eq. (13) with v_a = 0 once Vz = 0;
Eqs. (14)-(15) with r clipped at the axis, every node moved (``junction="printed"``: Eq. (18) as
frustums plus the shank) or the junction kept at r = a (``"pinned"``: the shank less the length
the junction has receded along); a_0 = 0, the last step shortened to end at Vz = 0, no step past
t_max. The reasons a run ends, checked after each step in the package's order, are those of
``scheme="paper"``. Everything is SI.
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


def frustums_and_force(r, h, sigma, rho, mu):
    """Eq. (18) (fixed): the frustums' mass in kg; Eqs. (19)-(20): the axial force in N."""
    mass = force = 0.0
    for j in range(len(r) - 1):
        dh = h[j + 1] - h[j]
        mass += math.pi / 3.0 * (r[j] ** 2 + r[j] * r[j + 1] + r[j + 1] ** 2) * dh * rho
        area = r[j + 1] ** 2 - r[j] ** 2 + 2.0 * mu * r[j] * dh
        force += 0.5 * math.pi * (sigma[j + 1] + sigma[j]) * area
    return mass, force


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
    """Run Eqs. (8)-(22) at the striking velocity ``velocity`` (m/s); ``p``, ``q`` are Eq. (2)'s
    constants, ``friction`` mu of Eqs. (13) and (19), ``forcing`` has A, B, C of Eq. (17),
    ``dt`` (s) the step, ``nodes`` J, ``t_max`` (s) and ``max_steps`` the limits."""
    mu = friction
    A, B, C = forcing.A, forcing.B, forcing.C
    rho, m0 = projectile.density, projectile.mass
    a_shank = 0.5 * projectile.diameter  # shank radius a
    s = 2.0 * projectile.crh * a_shank  # ogive radius
    l_nose = a_shank * math.sqrt(4.0 * projectile.crh - 1.0)  # nose length l
    # Eq. (7)'s constant: (2 p q / rho_p) (Moh rho_t / (2 Y_p))^q
    ratio = target.mohs * target.density / (2.0 * projectile.yield_strength)
    k = 2.0 * p * q / rho * ratio**q if abrasion else 0.0

    # initial contour: equal steps in h, r on the tangent ogive
    J = nodes
    h = [l_nose * j / J for j in range(J + 1)]
    r = [math.sqrt(max(s * s - (l_nose - hj) ** 2, 0.0)) - (s - a_shank) for hj in h]
    h[J], r[J] = l_nose, a_shank
    sigma = [0.0] * (J + 1)  # nodal normal stresses
    shank_mass = m0 - frustums_and_force(r, h, sigma, rho, mu)[0]

    # initial conditions: t_0 = 0, a_0 = 0, Vz^0 = Vs, z_0 = 0
    t, z, v, a = 0.0, 0.0, float(velocity), 0.0
    mass = shank_mass + frustums_and_force(r, h, sigma, rho, mu)[0]
    T, Z, V, D, M = [t], [z], [v], [-a], [mass]
    steps = 0
    while True:
        step = min(dt, t_max - t)  # never past t_max
        final = v + a * step <= 0.0
        if final:  # Vz reaches 0 within this step
            step = v / -a
        z = z + v * step + 0.5 * a * step * step  # Eqs. (8)-(9)
        v = 0.0 if final else v + a * step  # Eq. (10)
        t = min(t + step, t_max)  # Eq. (22)

        # node j's angle from the segments j-1 and j, both at time level i, before node j moves
        previous = -segment_angle(r[1] - r[0], h[1] - h[0])  # the tip's mirror segment
        for j in range(J + 1):
            current = segment_angle(r[j + 1] - r[j], h[j + 1] - h[j]) if j < J else 0.0
            theta = 0.5 * (previous + current)  # the shank's angle is 0
            previous = current
            vn = v * math.sin(theta)  # Eq. (11)
            vt = v * math.cos(theta)  # Eq. (12)
            sigma[j] = A + B * vn + C * vn * vn  # Eq. (17)
            va = k * v ** (2.0 * q - 2.0) * sigma[j] * (vn + mu * vt) if v > 0.0 else 0.0  # (13)
            r[j] = max(r[j] - va * math.cos(theta) * step, 0.0)  # Eq. (14), clipped at the axis
            h[j] = h[j] + va * math.sin(theta) * step  # Eq. (15)
        if junction == "pinned":
            r[J] = a_shank  # the junction stays on the shank
        mass_before = mass
        frustums, force = frustums_and_force(r, h, sigma, rho, mu)
        mass = shank_mass + frustums  # Eq. (18)
        if junction == "pinned":
            mass -= rho * math.pi * a_shank**2 * (h[J] - l_nose)  # the shank starts at the junction
        a = -force / mass  # Eq. (21)
        steps += 1
        T.append(t)
        Z.append(z)
        V.append(v)
        D.append(-a)
        M.append(mass)

        # r >= 0 by the clip, so a fold is h decreasing or a node outside the junction's radius
        ends = {
            "folded contour": any(h[j + 1] < h[j] for j in range(J)) or max(r) > min(r[J], a_shank),
            "thrust": v > 0.0 and force <= 0.0,
            "mass gain": mass > mass_before + 1e-12 * m0,
            "collapsed while moving": v > 0.0 and max(r[:J]) < 0.01 * a_shank,
            "stopped": v <= 0.0,
            "nose exhausted": max(h) >= projectile.length or mass <= 0.0,
            "time limit": t >= t_max,
            "step limit": steps >= max_steps,
        }
        reason = next((why for why, hit in ends.items() if hit), None)
        if reason:
            break
    return BaselineResult(z, 1.0 - mass / m0, reason, steps, T, Z, V, D, M, r, h)
