"""Is a sharp nose tip admissible? The tip as a kink of the Hamilton-Jacobi front, and the nose factor.

The default scheme moves the nose profile h = f(r, t) by the Hamilton-Jacobi equation
(:mod:`replicate.schemes.godunov`)

    f_t = H(f_r),    H(u) = k Vz^(2q-1) g(|u|, Vz)    (m/s),

with g the load of Eqs. (7) and (17) and k the coefficient of Eq. (13). Continued to r < 0 by
mirror symmetry, f(r) = f(|r|), the slope u = f_r obeys the scalar conservation law

    u_t + G(u)_r = 0,    G(u) = -H(u),

and the sharp tip of an ogive is a jump of u at r = 0 from u_L = -s0 to u_R = +s0, where
s0 = cot(theta_0) is the ogive's slope at the tip. Its characteristic speeds are G'(u_L) and
G'(u_R) (m/s: the speed in r at which the slope travels); since G is even, the jump's
Rankine-Hugoniot speed is 0. Oleinik's entropy condition admits the jump if and only if

    (G(u) - G(u_L)) / (u - u_L) >= 0 >= (G(u) - G(u_R)) / (u - u_R)  for every u in (u_L, u_R),

that is, H(u) <= H(s0) for every |u| < s0: no orientation between the flank and a face normal to
the axis may recede faster than the flank. Otherwise the kink opens into an expansion fan that
contains u = 0 (a face normal to the axis): the viscosity solution blunts the tip, which is what
Godunov's flux computes. The paper's node scheme keeps the tip node in place instead (its angle
is 0 by the mirror-segment rule). The same test applies to any local wear law written as a
Hamiltonian (:func:`wear_laws`).

Everything is SI: m/s, Pa; slopes and nose factors are dimensionless.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from replicate import _validate as check
from replicate.abrasion import PAPER, sliding_ratio, velocity_power
from replicate.forcing import intact_integrals
from replicate.laws import Q_PAPER, abrasion_coefficient
from replicate.procedure import LAWS, Result
from replicate.schemes.godunov import RadialGrid, eno2_slopes, godunov_flux, surface_load, wear_load
from replicate.schemes.paper import node_angles

#: Slopes |u| between 0 and s0 on which Oleinik's condition is checked.
SAMPLES = 2001


def tip_slope(projectile) -> float:
    """The ogive's slope s0 = dh/dr = cot(theta_0) at its tip (dimensionless; 0 for a rounded tip)."""
    return float(1.0 / np.tan(projectile.tip_angle))


def hamiltonian(s, velocity, projectile, target, forcing, *, friction=0.0, law="paper"):
    """Axial recession speed H(s) = f_t in m/s of a surface element of slope s = |f_r|.

    The solver's own load (:func:`replicate.schemes.godunov.wear_load`) times k Vz^(2q-1).
    ``law="paper"``: Eq. (7), H = k Vz^(2q-1) g(s, Vz). ``law="sliding"``: the recession speed
    along the normal is proportional to the sliding work sigma_n Vz cos(theta) (zero on a face
    normal to the axis), scaled by :func:`replicate.abrasion.sliding_ratio` so that the intact
    nose loses mass at Eq. (4)'s rate; friction does not enter it.
    """
    check.choice("law", law, LAWS)
    v = check.finite("velocity", velocity, gt=0, unit="m/s")
    A, B, C = forcing.A, forcing.B, forcing.C
    ratio = sliding_ratio(v, A, B, C, intact_integrals(projectile)) if law == "sliding" else 1.0
    kv = abrasion_coefficient(projectile, target) * velocity_power(v, Q_PAPER)
    s = np.abs(np.asarray(s, dtype=float))
    return kv * wear_load(s, v, A, B, C, friction, LAWS.index(law), ratio)


def tip_admissibility(
    projectile, target, forcing, velocities_m_s, *, friction=0.0, law="paper"
) -> pd.DataFrame:
    """Characteristic speeds and Oleinik's check at the sharp tip, one row per striking velocity.

    Columns: ``striking_velocity_m_s``, ``tip_slope`` (s0), ``speed_left_m_s`` (G'(-s0)) and
    ``speed_right_m_s`` (G'(s0)), with G'(u) = -sign(u) H'(|u|) by a central difference of
    relative step 1e-6, ``expansion`` (the speeds diverge; converging ones would be a
    compression), ``oleinik_margin`` (max over |u| < s0 of H(u)/H(s0) - 1, on :data:`SAMPLES`
    slopes: <= 0 admits the tip, a positive margin says by how much a blunter orientation
    outruns the flank), ``sharp_admissible``, ``entropy_tip_slope``, ``tip_rate_m_s`` (H(0), the
    recession speed of a face normal to the axis) and ``flank_rate_m_s`` (H(s0)).

    The entropy solution from the sharp tip follows the lower convex envelope of G = -H on
    [-s0, s0]; with H even it holds the stationary jump from -s* to s*, s* the (first) slope at
    which H is largest on [0, s0]: s* = s0, the tip stays; 0 < s* < s0, a blunter cone; s* = 0, a
    face normal to the axis appears and spreads (an expansion fan through u = 0).
    """
    s0 = tip_slope(projectile)
    step = 1e-6 * max(s0, 1.0)
    s = np.linspace(0.0, s0, SAMPLES)
    grid = np.r_[s, s0 + step, s0 - step]  # the samples, then the central difference at s0
    rows = []
    for v in np.atleast_1d(np.asarray(velocities_m_s, dtype=float)):
        hv = hamiltonian(grid, v, projectile, target, forcing, friction=friction, law=law)
        hs, left = hv[:-2], float((hv[-2] - hv[-1]) / (2.0 * step))
        margin = float(hs[:-1].max() / hs[-1] - 1.0)
        row = {"striking_velocity_m_s": float(v), "tip_slope": s0, "speed_left_m_s": left}
        row |= {"speed_right_m_s": -left, "expansion": bool(left < -left)}
        row |= {"oleinik_margin": margin, "sharp_admissible": bool(margin <= 0.0)}
        row |= {"entropy_tip_slope": float(s[int(np.argmax(hs))])}
        rows.append(row | {"tip_rate_m_s": float(hs[0]), "flank_rate_m_s": float(hs[-1])})
    return pd.DataFrame(rows)


def friction_threshold(s0, velocity, forcing) -> float:
    """Smallest friction coefficient mu at which Eq. (7)'s law admits a sharp tip of slope s0.

    g(s) = sigma(s)(1 + mu s) <= g(s0) for all s < s0 is sigma(s) - sigma(s0) <= mu (sigma(s0) s0
    - sigma(s) s), so mu* = max over s < s0 of (sigma(s) - sigma(s0)) / (sigma(s0) s0 - sigma(s) s)
    (sigma = sigma_n(V sin theta), Eq. (17)); inf if some s needs a non-positive denominator.
    Dimensionless; independent of k, Vz^(2q-1) and the projectile's material.
    """
    s = np.linspace(0.0, s0, SAMPLES)[:-1]
    A, B, C, v = forcing.A, forcing.B, forcing.C, float(velocity)
    sig, sig0 = surface_load(s, v, A, B, C, 0.0), float(surface_load(s0, v, A, B, C, 0.0))
    num, den = sig - sig0, sig0 * s0 - sig * s
    need = num > 0.0
    if np.any(need & (den <= 0.0)):
        return float("inf")
    return float(np.max(np.where(need, num / np.where(den > 0.0, den, 1.0), 0.0)))


def wear_laws(projectile, target, forcing, velocities_m_s) -> pd.DataFrame:
    """Which frictionless local wear law keeps the tip sharp: one row per law and velocity.

    Columns: ``law``, ``striking_velocity_m_s``, ``increasing`` (H rises with |f_r| over
    [0, s_max], s_max = 20, about 3 degrees from the axis), Oleinik's check of
    :func:`tip_admissibility` and ``face_rate_ratio`` (H(0)/H(s0): how fast a face normal to the
    axis recedes against the flank at the tip).
    """
    s = np.linspace(0.0, 20.0, SAMPLES)
    frames = []
    for law in LAWS:
        t = tip_admissibility(projectile, target, forcing, velocities_m_s, law=law)
        t.insert(0, "law", law)
        h = (hamiltonian(s, v, projectile, target, forcing, law=law) for v in t.iloc[:, 1])
        t.insert(2, "increasing", [bool(np.all(np.diff(x) > 0.0)) for x in h])
        frames.append(t.assign(face_rate_ratio=t["tip_rate_m_s"] / t["flank_rate_m_s"]))
    cols = ["law", "striking_velocity_m_s", "increasing", "oleinik_margin", "sharp_admissible"]
    return pd.concat(frames, ignore_index=True)[[*cols, "entropy_tip_slope", "face_rate_ratio"]]


def effective_nose_factor(r, h, radius: float) -> float:
    """Effective nose factor N* = (2/a^2) int_0^a r sin^2(theta) dr of a contour (dimensionless).

    The frictionless axial force of the forcing function A + C Vn^2 (Eq. (17), B = 0) on a nose
    of radius a whose surface makes the angle theta with the axis is, with Vn = Vz sin(theta),
    F = pi a^2 (A + N* C Vz^2): the static term sees only the projected area. Forrestal's
    N* = (8 psi - 1)/(24 psi^2) for an ogive of CRH psi (0.106 at psi = 3); 1 for a flat face.

    The contour is the polyline through (r_j, h_j) in m from the tip to the junction: on segment
    j, sin^2(theta) = dr^2/(dr^2 + dh^2) and int r dr = (r_{j+1}^2 - r_j^2)/2, exactly. Segments
    on the axis (a needle) add nothing; segments that turn back (dr < 0) subtract, as in Eq. (19).
    """
    r, h = np.asarray(r, dtype=float), np.asarray(h, dtype=float)
    a = check.finite("radius", radius, gt=0, unit="m")
    if r.shape != h.shape or r.ndim != 1 or r.size < 2:
        raise ValueError(
            f"r and h must be 1-D arrays of the same length >= 2, got shapes {r.shape} and {h.shape}"
        )
    dr, dh = np.diff(r), np.diff(h)
    length2 = dr * dr + dh * dh
    sin2 = np.divide(dr * dr, length2, out=np.zeros_like(dr), where=length2 > 0.0)
    return float(np.sum(sin2 * np.diff(r * r)) / a**2)


def scheme_nose_factor(result: Result) -> float:
    """Nose factor N of a run's final nose as its own scheme integrates the load (dimensionless).

    The inertial part of the scheme's axial force on :attr:`Result.nose` divided by
    pi a^2 C Vz^2 (frictionless, B = 0): for ``scheme="paper"`` Eqs. (11), (17) and (19) at the
    mirror-segment rule's node angles phi_j (whatever tip rule moved the nodes),
    N = sum_j (sin^2 phi_j + sin^2 phi_{j+1})(r_{j+1}^2 - r_j^2) / (2 a^2); for the default
    scheme Godunov's load of Eq. (17) (whatever wear law moved the profile) with the quadrature
    weights of :class:`replicate.schemes.godunov.RadialGrid`. On a smooth nose both equal
    :func:`effective_nose_factor`; where they differ, the scheme's force does not see the shape.
    """
    if result.inputs["friction"] != 0.0:
        raise ValueError(f"result must be frictionless, got friction {result.inputs['friction']:g}")
    projectile, nose = result.inputs["projectile"], result.nose
    a = projectile.radius
    if result.scheme == "paper":
        sin2 = np.sin(node_angles(nose.r, nose.h)) ** 2
        return float(np.sum((sin2[1:] + sin2[:-1]) * np.diff(nose.r**2)) / (2.0 * a**2))
    grid = RadialGrid(projectile, nose.r.size - 1)
    pm, pp = np.empty(nose.r.size), np.empty(nose.r.size)
    eno2_slopes(nose.h, grid.dr, pm, pp)
    load = (1.0, 0.0, 0.0, 1.0, 0.0, PAPER, 1.0, 0.0, np.inf)  # V, A, B, C, mu, law, c, extrema
    sin2 = np.array([godunov_flux(m, q, *load) for m, q in zip(pm, pp)])
    return float(np.sum(grid.weights * sin2) / (np.pi * a**2))


def nose_factor_history(result: Result) -> pd.DataFrame:
    """The nose factor N(t) that a run's deceleration implies, while Vz > 0 (dimensionless).

    From m dVz/dt = -pi a^2 (A + N C Vz^2) (frictionless, B = 0):
    N = (m |dVz/dt| / (pi a^2) - A) / (C Vz^2). Columns ``t_s``, ``depth_m``, ``velocity_m_s``,
    ``nose_factor``. The static term A pi a^2 holds where the load reaches the shank radius a;
    the printed junction's static load A pi r_J(t)^2 moves with a junction radius that is not
    recorded, so such a run (with abrasion) is refused rather than given a biased N.
    """
    forcing = result.inputs["forcing"]
    if result.inputs["friction"] != 0.0 or forcing.B != 0.0:
        raise ValueError(
            "result must be frictionless with B = 0, got friction "
            f"{result.inputs['friction']:g} and B {forcing.B:g} Pa s/m"
        )
    if result.abrasion and result.inputs.get("junction") == "printed":
        raise ValueError(
            "result must load the shank radius (junction 'pinned' or 'loaded'), got junction "
            "'printed', whose static load A pi r_J^2 moves with the junction radius"
        )
    a = result.inputs["projectile"].radius
    moving = result.v > 0.0
    v = result.v[moving]
    n = (result.a[moving] * result.m[moving] / (np.pi * a**2) - forcing.A) / (forcing.C * v**2)
    out = {"t_s": result.t[moving], "depth_m": result.z[moving], "velocity_m_s": v}
    return pd.DataFrame(out | {"nose_factor": n})


def mean_nose_factor(result: Result) -> float:
    """Depth-weighted mean of :func:`nose_factor_history` over the penetration (dimensionless);
    NaN for a worn run of the printed junction, whose static load is not recorded."""
    if result.abrasion and result.inputs.get("junction") == "printed":
        return np.nan
    hist = nose_factor_history(result)
    z = hist["depth_m"].to_numpy()
    return float(np.trapezoid(hist["nose_factor"].to_numpy(), z) / (z[-1] - z[0]))
