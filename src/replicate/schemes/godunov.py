"""The default scheme (``scheme="godunov"``): the eroding nose as a Hamilton-Jacobi front.

Each point of the surface moves along its inward normal at the abrasion velocity of Eq. (7);
for the profile h = f(r, t) (axial position at radius r, from the original tip) that is

    f_t = k Vz^(2q-1) g(|f_r|, Vz),    g(s, Vz) = sigma_n(Vz / sqrt(1 + s^2)) (1 + mu s),

with sin(theta) = 1/sqrt(1 + f_r^2) and k of Eq. (13). The axial force is int_0^a 2 pi r g dr
(Eqs. (19)-(20)), so the discrete mass loss obeys Eq. (4) exactly. At the tip, a kink, Godunov's
numerical Hamiltonian picks the viscosity solution, which blunts it. Under ``law="sliding"``
g = c(Vz) sigma_n s (:mod:`replicate.abrasion`) and the force is :func:`polyline_force`.

Grid: r_k = k a / N, k = 0..N; second-order ENO slopes, mirrored at the axis; beyond r = a the
ghost values continue the profile as a face normal to the axis, so that the junction recedes
along the shank no faster than such a face (this keeps the friction runs convergent). Time:
explicit midpoint or forward Euler, the front's CFL number below ``cfl``; the last step ends
where Vz = 0.
"""

from __future__ import annotations

from typing import ClassVar, NamedTuple

import numpy as np
from numba import njit

from ..abrasion import PAPER, SLIDING, sliding_ratio, velocity_power, wear_speed
from ..contour import Nose
from ..forcing import Forcing, normal_stress
from ..geometry import Projectile
from ..stepping import RUNNING, add_row, crater_factor, crater_step, new_history, stop_reason
from .base import Range
from .base import Scheme as Base

#: Time integrators (``integrator``), the default first.
INTEGRATORS = ("midpoint", "euler")


class RadialGrid:
    """The default scheme's grid of ``nodes`` cells on [0, a]: radii ``r`` and width ``dr`` (m),
    ``weights`` w_k (m^2) with sum_k w_k phi_k = int_0^a 2 pi r phi(r) dr exactly for the
    piecewise-linear phi, and the intact profile ``f0`` (m)."""

    def __init__(self, projectile: Projectile, nodes: int):
        a = projectile.radius
        self.r, dr = np.linspace(0.0, a, nodes + 1), a / nodes
        rk, self.dr, self.weights = self.r[:-1], dr, np.zeros(nodes + 1)
        self.weights[:-1] += 2 * np.pi * (rk * dr / 2 + dr**2 / 6)
        self.weights[1:] += 2 * np.pi * (rk * dr / 2 + dr**2 / 3)
        self.f0 = projectile.nose_height(self.r)


@njit(cache=True)
def wear_load(s, v, A, B, C, mu, law, ratio, cap2=1.0):
    """g(s, V) in Pa under wear law ``law``, s = |f_r| = cot(theta): the axial rate of the
    profile per unit of k Vz^(2q-1) (:func:`replicate.abrasion.wear_speed` with (1, s)); ``ratio``
    is the sliding law's c(V), ``cap2`` < 1 bounds sin^2 theta (``load="false-nose"``)."""
    sin2 = 1.0 / (1.0 + s * s)
    if cap2 < 1.0:
        sin2 = np.minimum(sin2, cap2)
    return wear_speed(1.0, normal_stress(v, np.sqrt(sin2), sin2, A, B, C), 1.0, s, mu, law, ratio)


@njit(cache=True)
def surface_load(s, v, A, B, C, mu):
    """g(s, V) = sigma_n(V sin theta) (1 + mu s) in Pa of Eq. (7) (:func:`wear_load`)."""
    return wear_load(s, v, A, B, C, mu, PAPER, 1.0)


@njit(cache=True)
def _ghost(f, j):
    n = f.size - 1
    if j < 0:
        return f[-j]  # mirror symmetry about the axis
    if j > n:
        return f[n]  # beyond r = a: a face normal to the axis
    return f[j]


@njit(cache=True)
def _minmod(x, y):
    if x * y <= 0.0:
        return 0.0
    return x if abs(x) < abs(y) else y


@njit(cache=True)
def eno2_slopes(f, dr, pm, pp):
    """Fill ``pm``, ``pp`` with the left and right slopes of ``f`` at every node (second-order ENO)."""
    for k in range(f.size):
        fm2, fm1, fc = _ghost(f, k - 2), _ghost(f, k - 1), f[k]
        fp1, fp2 = _ghost(f, k + 1), _ghost(f, k + 2)
        d2m, d2c, d2p = fc - 2.0 * fm1 + fm2, fp1 - 2.0 * fc + fm1, fp2 - 2.0 * fp1 + fc
        pm[k] = (fc - fm1 + 0.5 * _minmod(d2m, d2c)) / dr
        pp[k] = (fp1 - fc - 0.5 * _minmod(d2c, d2p)) / dr


@njit(cache=True)
def godunov_flux(pm, pp, v, A, B, C, mu, law, ratio, s_max, s_min, cap2=1.0):
    """Godunov's numerical Hamiltonian of f_t = k V^(2q-1) g(|f_r|): its g part at one node, in Pa.

    The maximum of g (:func:`wear_load`) over [p-, p+] where p- <= p+, the minimum over
    [p+, p-] otherwise. Under Eq. (7) with mu = 0 g decreases in s = |p|; otherwise the extremes
    lie at the ends or at the interior extremes ``s_max`` / ``s_min`` (:func:`load_extrema`)
    clipped to the range.
    """
    a, b = abs(pm), abs(pp)
    s_lo = 0.0 if pm * pp < 0.0 else min(a, b)
    s_hi = max(a, b)
    if mu == 0.0 and law == PAPER:
        return wear_load(s_lo if pm <= pp else s_hi, v, A, B, C, 0.0, PAPER, 1.0, cap2)
    g_lo = wear_load(s_lo, v, A, B, C, mu, law, ratio, cap2)
    g_hi = wear_load(s_hi, v, A, B, C, mu, law, ratio, cap2)
    if pm <= pp:
        s_in = min(max(s_max, s_lo), s_hi)
        return max(g_lo, g_hi, wear_load(s_in, v, A, B, C, mu, law, ratio, cap2))
    s_in = min(max(s_min, s_lo), s_hi)
    return min(g_lo, g_hi, wear_load(s_in, v, A, B, C, mu, law, ratio, cap2))


def load_extrema(v_max, forcing, friction, samples=129, resolution=4096, law=PAPER, cap2=1.0):
    """Table (V, s_max(V), s_min(V)) of the interior local maximum and minimum of g(s, V) over s >= 0.

    For 0 <= V <= v_max (m/s), g of :func:`wear_load`, found on ``resolution`` angles arctan(s)
    in [0, pi/2); 0 where g has none, (0, inf) under Eq. (7) without friction (g decreases).
    """
    v = np.linspace(0.0, v_max, samples)
    if friction == 0 and law == PAPER:
        return v, np.zeros(samples), np.full(samples, np.inf)
    s = np.tan(np.linspace(0.0, 0.5 * np.pi, resolution, endpoint=False))
    g = wear_load(s[None, :], v[:, None], forcing.A, forcing.B, forcing.C, friction, law, 1.0, cap2)
    rising = np.diff(g, axis=1) > 0
    s_max, s_min = np.zeros(samples), np.zeros(samples)
    for i in range(samples):
        falls = np.flatnonzero(rising[i, :-1] & ~rising[i, 1:])
        if falls.size:
            s_max[i] = s[falls[0] + 1]
            rises = np.flatnonzero(~rising[i, falls[0] : -1] & rising[i, falls[0] + 1 :])
            s_min[i] = s[falls[0] + rises[0] + 1] if rises.size else np.inf
    return v, s_max, s_min


@njit(cache=True)
def load_slope_bound(v, A, B, C, mu, law=PAPER, ratio=1.0):
    """An upper bound of |dg/ds| over s >= 0 in Pa, for the front's CFL condition: from
    max |d sin/ds| = 0.385, max |d sin^2/ds| = 0.650, max s |d sin/ds| = 0.385 and
    max s |d sin^2/ds| = 0.5 (sliding: |dg/ds| <= ratio (|sigma_n| + s |d sigma_n/ds|))."""
    bv, cv2 = B * v, C * v * v
    if law == SLIDING:
        return ratio * (A + 1.385 * bv + 1.5 * cv2)
    return bv * 0.385 * (1.0 + mu) + cv2 * (0.650 + 0.5 * mu) + mu * (A + bv + cv2)


class Grid(NamedTuple):
    """The kernel's body: :class:`RadialGrid`'s f0 (m), weights (m^2), dr (m); m0 (kg), rho_p
    (kg/m^3), L (m); the :func:`load_extrema` table, rows V, s_max, s_min; ``cfl``; ``midpoint``."""

    f0: np.ndarray
    weights: np.ndarray
    dr: float
    m0: float
    rho: float
    length: float
    table: np.ndarray
    cfl: float
    midpoint: bool


@njit(cache=True)
def polyline_force(f, dr, v, A, B, C, mu, cap2=1.0):
    """Eqs. (19)-(20) on the piecewise-linear profile ``f`` (m, cells of width ``dr`` m), in N:
    cell k, of constant slope s, carries pi (r_{k+1}^2 - r_k^2) sigma_n(V sin theta) (1 + mu s)
    exactly (the sliding law's force, where the nodal load is not the force density)."""
    force = 0.0
    for j in range(f.size - 1):
        s = abs(f[j + 1] - f[j]) / dr
        force += np.pi * dr * dr * (2 * j + 1) * wear_load(s, v, A, B, C, mu, PAPER, 1.0, cap2)
    return force


@njit(cache=True)
def _rates(body, model, v, z, f, pm, pp, load):
    """Deceleration dV/dt (m/s^2, negative) and mass (kg); fills ``load`` with g at the nodes (Pa).

    Eqs. (18)-(20) on the grid: F = sum_k w_k g_k (sliding law: :func:`polyline_force`) and
    m = m0 - rho sum_k w_k (f_k - f0_k); in the crater (``z`` below ``model.crater_depth``) F and
    the load are scaled by :func:`crater_factor`.
    """
    A, B, C, mu, w = model.A, model.B, model.C, model.mu, body.weights
    cap2 = model.sin_cap * model.sin_cap
    eno2_slopes(f, body.dr, pm, pp)
    tabulated = mu > 0.0 or model.law != PAPER
    s_max = np.interp(v, body.table[0], body.table[1]) if tabulated else 0.0
    s_min = np.interp(v, body.table[0], body.table[2]) if tabulated else np.inf
    force, volume = 0.0, 0.0
    ratio = 1.0 if model.law == PAPER else sliding_ratio(v, A, B, C, model.intact)
    for j in range(f.size):
        load[j] = godunov_flux(pm[j], pp[j], v, A, B, C, mu, model.law, ratio, s_max, s_min, cap2)
        force += w[j] * load[j]
        volume += w[j] * (f[j] - body.f0[j])
    if model.law != PAPER:  # the sliding law's load is not the force density
        force = polyline_force(f, body.dr, v, A, B, C, mu, cap2)
    if model.crater_depth > 0.0:
        factor = crater_factor(z, force, model.crater_depth, model.crater_slope)
        force *= factor
        for j in range(f.size):
            load[j] *= factor
    mass = body.m0 - body.rho * volume
    return -force / mass, mass


@njit(cache=True)
def run(body, model, control, v0):
    """One penetration at ``v0`` m/s of the :class:`Grid` ``body``: (history, steps, reason, f)."""
    k, q, dr, n = model.k, model.q, body.dr, body.f0.size
    f, f_half = body.f0.copy(), body.f0.copy()
    pm, pp, load, load_half = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    z, v, t, steps, reason = 0.0, v0, 0.0, 0, RUNNING
    acc, mass = _rates(body, model, v, z, f, pm, pp, load)
    hist, rows = new_history(control.record, t, z, v, -acc, mass), 1
    while reason == RUNNING:
        dt = min(control.dt, control.t_max - t)  # t = min(t + dt, t_max): never past it
        if k > 0.0:
            ratio = sliding_ratio(v, model.A, model.B, model.C, model.intact)
            bound = load_slope_bound(v, model.A, model.B, model.C, model.mu, model.law, ratio)
            speed = k * velocity_power(v, q) * bound
            if speed * dt > body.cfl * dr:
                dt = body.cfl * dr / speed
        if model.crater_depth > 0.0:
            dt = crater_step(dt, z, v, acc if body.midpoint else 0.0, model.crater_depth)
        final = v + acc * dt <= 0.0
        if final:
            dt = v / -acc
        v_rate, acc_rate, rate = v, acc, load  # forward Euler, or the midpoint's half step
        if body.midpoint:
            c = 0.5 * dt * k * velocity_power(v, q)
            for j in range(n):
                f_half[j] = f[j] + c * load[j]
            v_rate = v + 0.5 * dt * acc
            acc_rate = _rates(body, model, v_rate, z + 0.5 * dt * v, f_half, pm, pp, load_half)[0]
            rate = load_half
        z += dt * v_rate
        v_new = v + dt * acc_rate
        c = dt * k * velocity_power(v_rate, q)
        for j in range(n):
            f[j] += c * rate[j]
        v = 0.0 if (final or v_new < 0.0) else v_new
        t = min(t + dt, control.t_max)
        steps += 1
        acc, mass = _rates(body, model, v, z, f, pm, pp, load)
        hist, rows = add_row(hist, rows, control.record, t, z, v, -acc, mass)
        exhausted = f.max() >= body.length or mass <= 0.0
        reason = stop_reason(v, exhausted, t, control.t_max, steps, control.max_steps)
    return hist[:rows], steps, reason, f


class Scheme(Base):
    """``scheme="godunov"``: options ``integrator`` (:data:`INTEGRATORS`) and ``cfl``, the largest
    Courant number of the front, 0 < cfl <= 1 (default 0.5)."""

    name = "godunov"
    #: The CFL condition usually takes over from the default step.
    default_dt = 1e-5
    dt_fraction = 0.1
    options: ClassVar[dict] = {"integrator": INTEGRATORS, "cfl": Range(0.5, 0.0, 1.0)}

    def __init__(self, projectile: Projectile, nodes, forcing: Forcing, model, v_max, **options):
        super().__init__(projectile, nodes, forcing, model, v_max, **options)
        grid, p = RadialGrid(projectile, nodes), projectile
        table = load_extrema(v_max, forcing, model.mu, law=model.law, cap2=model.sin_cap**2)
        midpoint = self.settings["integrator"] == "midpoint"
        body = (grid.f0, grid.weights, grid.dr, p.mass, p.density, p.length, np.array(table))
        self.r, self.body = grid.r, Grid(*body, self.settings["cfl"], midpoint)
        self.nose_initial = Nose(grid.r.copy(), grid.f0.copy())

    def run(self, model, control, v0: float):
        hist, steps, reason, f = run(self.body, model, control, v0)
        return hist, steps, reason, Nose(self.r.copy(), f)
