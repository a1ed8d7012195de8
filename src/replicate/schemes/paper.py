"""The paper's scheme (``scheme="paper"``): nodes on the nose contour moved along averaged normals.

Eqs. (8)-(22) in the paper's order, a_0 = 0 and the deceleration constant over each step, with
the two fixes the book's errata table lists: Eq. (16) takes both differences at one time level,
and Eq. (18) is the frustum volume (pi/3)(r_j^2 + r_j r_{j+1} + r_{j+1}^2)(h_{j+1} - h_j) rho_p
(the shank keeps the rest of m0). Choices the paper leaves open (listed in the book): nodes start
equally spaced in h; at the junction Eq. (11)'s missing segment is the shank (angle 0); a node
whose radius would become negative is put on the axis; the last step ends where Vz = 0.

Options: ``tip`` (:data:`TIP_RULES`): "mirror" mirrors the first segment (the tip's angle is 0),
"one-sided" gives the tip the first segment's angle, "remesh" also moves the tip back along the
axis (:func:`tip_recession`) and redistributes the nodes (:func:`remesh`) every
:data:`REMESH_EVERY` steps. ``junction`` (:data:`JUNCTIONS`): "printed" moves the junction node
like the others and loads only the contour, so the exposed shank face pi (a^2 - r_J^2) carries
no load (:meth:`Scheme.warnings`); "pinned" keeps r_J = a, the junction sliding along the shank;
"loaded" moves it as printed and loads the exposed annulus with sigma_n(Vn = Vz). With "pinned"
and "loaded" the shank starts at the junction and loses pi a^2 rho_p (h_J - h_J0).

:func:`breakdown` ends a run the scheme can no longer represent; otherwise it is kept literal.
"""

from __future__ import annotations

from typing import ClassVar, NamedTuple

import numpy as np
from numba import njit

from .. import stepping
from ..abrasion import PAPER, sliding_ratio, velocity_power, wear_speed
from ..contour import Nose, folded, volume_and_force
from ..forcing import normal_stress
from ..geometry import Projectile
from ..stepping import RUNNING, add_row, crater_factor, crater_step, new_history, stop_reason
from .base import Scheme as Base

#: Tip rules (``tip``), indexed by the kernel's codes :data:`MIRROR`, :data:`ONE_SIDED`,
#: :data:`REMESH`; the first is the default.
TIP_RULES = ("mirror", "one-sided", "remesh")
MIRROR, ONE_SIDED, REMESH = range(3)
#: Junction treatments (``junction``), indexed by the codes :data:`PRINTED`, :data:`PINNED`,
#: :data:`LOADED`; the first is the default.
JUNCTIONS = ("printed", "pinned", "loaded")
PRINTED, PINNED, LOADED = range(3)
#: A printed-junction run carries a warning when the exposed, unloaded shank face exceeds this
#: fraction of its area.
EXPOSED_FACE = 0.01
#: A run carries a warning when the intact contour's discrete nose factor (Eq. (19)'s C V^2 part
#: with the node angles of Eq. (11)) misses the exact N* by more than this fraction (the depth
#: error is about a quarter of it).
RESOLUTION = 0.004
#: The nose counts as collapsed when all its radii but the junction's are below this fraction of a.
COLLAPSED = 0.01
#: The "remesh" tip rule redistributes the nodes by arc length every this many steps.
REMESH_EVERY = 10


class Contour:
    """The initial contour of ``nodes`` segments J: node radii ``r`` and axial positions ``h`` in m,
    j = 0 (tip) .. J (junction), and ``shank_mass``, m0 minus the contour's frustum mass in kg (so
    that Eq. (18) gives m0 at t = 0)."""

    def __init__(self, projectile: Projectile, nodes: int):
        self.h = np.linspace(0.0, projectile.nose_length, nodes + 1)
        self.r = projectile.nose_radius(self.h)
        self.r[-1] = projectile.radius
        self.shank_mass = projectile.mass - projectile.density * frustum_volume(self.r, self.h)


@njit(cache=True)
def node_directions(r, h, cos_phi, sin_phi, tip=MIRROR):
    """Eqs. (11)-(12): fill cos and sin of each node's angle, the mean of its two segments' angles.

    Each segment's angle is Eq. (16)'s arctan(dr/dh) in (-pi/2, pi/2] (0 for a zero-length
    segment); the mean of two is the direction of the sum of their unit vectors, so no
    trigonometric function is needed. At the junction the other segment is the shank; at the tip
    the mirrored first segment (MIRROR) or the first itself (ONE_SIDED, REMESH). Branch-free
    loops, which the compiler vectorises.
    """
    n = r.size - 1
    for j in range(n):  # unit vectors of the segments, stored in place
        dr, dh = r[j + 1] - r[j], h[j + 1] - h[j]
        length = np.sqrt(dr * dr + dh * dh)
        inv = (-1.0 if dh < 0.0 else 1.0) / (length if length > 0.0 else 1.0)
        cos_phi[j + 1] = dh * inv if length > 0.0 else 1.0
        sin_phi[j + 1] = dr * inv
    mirror = -1.0 if tip == MIRROR else 1.0  # the mirror image of the first segment, or itself
    cos_phi[0], sin_phi[0] = cos_phi[1], mirror * sin_phi[1]
    for j in range(n + 1):  # bisect segment j-1 and segment j
        c1, s1 = cos_phi[j], sin_phi[j]
        c2, s2 = (cos_phi[j + 1], sin_phi[j + 1]) if j < n else (1.0, 0.0)
        x, y = c1 + c2, s1 + s2
        length = np.sqrt(x * x + y * y)
        inv = 1.0 / (length if length > 0.0 else 1.0)
        cos_phi[j] = x * inv if length > 0.0 else 1.0
        sin_phi[j] = y * inv


def node_angles(r, h, tip: int = MIRROR):
    """The angle at each node (Eqs. (11)-(12)), in rad: the mean of its two segments' angles."""
    c, s = np.empty(np.size(r)), np.empty(np.size(r))
    node_directions(np.asarray(r, float), np.asarray(h, float), c, s, tip)
    return np.arctan2(s, c)


@njit(cache=True)
def tip_recession(kv_dt, sigma, sin_theta, cos_theta, mu, law, ratio):
    """How far in m the tip node moves back along the axis in one step under the "remesh" rule:
    the first segment, moved along its normal by v_a dt (:func:`replicate.abrasion.wear_speed`,
    ``kv_dt`` = k Vz^(2q-1) dt, ``sigma`` in Pa), meets the axis v_a dt / sin(theta) further back
    (infinity for sin theta = 0, which the kernel clips at the next node)."""
    if sin_theta <= 0.0:
        return np.inf
    return wear_speed(kv_dt, sigma, 1.0, cos_theta / sin_theta, mu, law, ratio)


@njit(cache=True)
def remesh(r, h, arc, target):
    """Redistribute the nodes of the contour (``r``, ``h`` in m) evenly by arc length along the old
    polyline, in place; tip and junction stay. ``arc`` and ``target`` are work arrays."""
    n = r.size
    arc[0] = 0.0
    for j in range(1, n):
        dr, dh = r[j] - r[j - 1], h[j] - h[j - 1]
        arc[j] = arc[j - 1] + np.sqrt(dr * dr + dh * dh)
    for j in range(n):
        target[j] = arc[n - 1] * j / (n - 1)
    new_r, new_h = np.interp(target, arc, r), np.interp(target, arc, h)
    for j in range(1, n - 1):
        r[j], h[j] = new_r[j], new_h[j]


def frustum_volume(r, h) -> float:
    """Eq. (18) (fixed) without rho_p: the sum of frustum volumes between nodes, in m^3."""
    r, h = np.asarray(r, float), np.asarray(h, float)
    return volume_and_force(np.zeros(r.size), r, h, 0.0)[0]


@njit(cache=True)
def breakdown(r, h, radius, v, force, mass, mass_before, mass_tolerance):
    """The reason the paper scheme can no longer represent the penetration, or RUNNING: after a
    step, the contour folded (:func:`replicate.contour.folded`), thrust while moving, a mass gain
    above ``mass_tolerance`` kg, or every node but the junction within :data:`COLLAPSED` of the
    axis while moving. ``radius`` is the shank radius a in m."""
    if folded(r, h, min(r[-1], radius)):
        return stepping.FOLDED
    if v > 0.0 and force <= 0.0:
        return stepping.THRUST
    if mass > mass_before + mass_tolerance:
        return stepping.MASS_GAIN
    if v > 0.0 and r[:-1].max() < COLLAPSED * radius:
        return stepping.COLLAPSED_MOVING
    return RUNNING


class Nodes(NamedTuple):
    """The kernel's body: :class:`Contour`'s r0, h0 (m) and shank mass (kg), rho_p (kg/m^3), L
    (m), and the codes of ``tip`` and ``junction``."""

    r0: np.ndarray
    h0: np.ndarray
    shank_mass: float
    rho: float
    length: float
    tip: int
    junction: int


@njit(cache=True)
def run(body, model, control, v0):
    """One penetration at ``v0`` m/s of the :class:`Nodes` ``body``: (history, steps, reason, r, h),
    options as in the module docstring, the crater by :func:`replicate.stepping.crater_factor`."""
    r0, h0, rho, mu, law, tip = body.r0, body.h0, body.rho, model.mu, model.law, body.tip
    junction, cap = body.junction, model.sin_cap
    n, radius = r0.size, r0[-1]
    shank_area = np.pi * radius * radius
    r, h = r0.copy(), h0.copy()
    cos_phi, sin_phi, sigma = np.empty(n), np.empty(n), np.zeros(n)
    arc, target = np.empty(n), np.empty(n)
    z, v, t, a, steps, reason = 0.0, v0, 0.0, 0.0, 0, RUNNING  # a_0 = 0
    mass = body.shank_mass + rho * volume_and_force(sigma, r, h, 0.0)[0]
    hist, rows = new_history(control.record, t, z, v, -a, mass), 1
    while reason == RUNNING:
        dt = min(control.dt, control.t_max - t)  # t = min(t + dt, t_max): never past it
        if model.crater_depth > 0.0:
            dt = crater_step(dt, z, v, a, model.crater_depth)
        final = v + a * dt <= 0.0  # Vz reaches 0 in this step
        if final:
            dt = v / -a
        z += v * dt + 0.5 * a * dt * dt  # Eqs. (8)-(9)
        v = 0.0 if final else v + a * dt  # Eq. (10)
        t = min(t + dt, control.t_max)  # Eq. (22)
        node_directions(r, h, cos_phi, sin_phi, tip)  # angles at time level i
        kv_dt = model.k * velocity_power(v, model.q) * dt
        ratio = 1.0 if law == PAPER else sliding_ratio(v, model.A, model.B, model.C, model.intact)
        for j in range(n):
            sin_j = sin_phi[j] if cap >= 1.0 else min(sin_phi[j], cap)  # Vn = Vz sin(phi), (11)
            sigma[j] = normal_stress(v, sin_j, sin_j * sin_j, model.A, model.B, model.C)  # Eq. (17)
        # the shank face outside the junction (LOADED): Eq. (17) at Vn = Vz, sin = 1 (or the cap)
        face = normal_stress(v, min(1.0, cap), min(1.0, cap) ** 2, model.A, model.B, model.C)
        factor = 1.0
        if model.crater_depth > 0.0 and z < model.crater_depth:
            tunnel = volume_and_force(sigma, r, h, mu)[1]
            if junction == LOADED:
                tunnel += face * (shank_area - np.pi * r[n - 1] * r[n - 1])
            factor = crater_factor(z, tunnel, model.crater_depth, model.crater_slope)
        h_tip = h[0]
        for j in range(n):
            sigma[j] *= factor
            va_dt = wear_speed(kv_dt, sigma[j], sin_phi[j], cos_phi[j], mu, law, ratio)  # Eq. (13)
            r[j] = max(r[j] - va_dt * cos_phi[j], 0.0)  # Eq. (14), clipped at the axis
            h[j] += va_dt * sin_phi[j]  # Eq. (15)
        if junction == PINNED:
            r[n - 1] = radius  # the junction stays on the shank
        if tip == REMESH:
            recession = tip_recession(kv_dt, sigma[0], sin_phi[0], cos_phi[0], mu, law, ratio)
            h[0] = min(h_tip + recession, h[1])  # not past the next node: no fold
            h[n - 1] = max(h[n - 1], h[n - 2])  # the junction goes back with a node behind it
            if kv_dt > 0.0 and (steps + 1) % REMESH_EVERY == 0:  # only after the nodes moved
                remesh(r, h, arc, target)
        mass_before = mass
        volume, force = volume_and_force(sigma, r, h, mu)  # Eqs. (18)-(20), (18) fixed
        if junction != PRINTED:
            volume -= shank_area * (h[n - 1] - h0[n - 1])  # the shank now starts at the junction
        if junction == LOADED:
            force += factor * face * (shank_area - np.pi * r[n - 1] * r[n - 1])
        mass = body.shank_mass + rho * volume
        a = -force / mass  # Eq. (21)
        steps += 1
        hist, rows = add_row(hist, rows, control.record, t, z, v, -a, mass)
        reason = breakdown(r, h, radius, v, force, mass, mass_before, control.mass_tolerance)
        if reason == RUNNING:
            exhausted = h.max() >= body.length or mass <= 0.0
            reason = stop_reason(v, exhausted, t, control.t_max, steps, control.max_steps)
    return hist[:rows], steps, reason, r, h


class Scheme(Base):
    """``scheme="paper"``: options ``tip`` (:data:`TIP_RULES`) and ``junction`` (:data:`JUNCTIONS`)."""

    name = "paper"
    #: The scheme is first order and its first step has no deceleration (a_0 = 0).
    default_dt = 2.5e-7
    dt_fraction = 0.01
    options: ClassVar[dict] = {"tip": TIP_RULES, "junction": JUNCTIONS}

    def __init__(self, projectile: Projectile, nodes, forcing, model, v_max, **options):
        super().__init__(projectile, nodes, forcing, model, v_max, **options)
        contour, p = Contour(projectile, nodes), projectile
        codes = TIP_RULES.index(self.settings["tip"]), JUNCTIONS.index(self.settings["junction"])
        self.body = Nodes(contour.r, contour.h, contour.shank_mass, p.density, p.length, *codes)
        self.nose_initial = Nose(contour.r.copy(), contour.h.copy())
        sin2 = np.sin(node_angles(contour.r, contour.h, self.body.tip)) ** 2
        n_star = np.sum((sin2[1:] + sin2[:-1]) * np.diff(contour.r**2)) / (2 * contour.r[-1] ** 2)
        self.nose_factor_error = n_star / projectile.nose_factor - 1.0

    def warnings(self, nose) -> tuple[str, ...]:
        out = []
        if abs(self.nose_factor_error) > RESOLUTION:
            error = f"{100 * self.nose_factor_error:+.2f} %"
            out.append(f"the intact contour's nose factor is {error} off the exact N*: raise nodes")
        exposed = 1.0 - (nose.r[-1] / self.body.r0[-1]) ** 2
        if self.body.junction == PRINTED and exposed > EXPOSED_FACE:
            out.append(
                f"junction='printed': the junction moved in to r_J = {1e3 * nose.r[-1]:.2f} mm and "
                f"the exposed {100 * exposed:.1f} % of the shank face carries no load (Eqs. "
                "(19)-(20) sum over the contour only; 'loaded' loads it)"
            )
        return tuple(out)

    def run(self, model, control, v0: float):
        hist, steps, reason, r, h = run(self.body, model, control, v0)
        return hist, steps, reason, Nose(r, h)
