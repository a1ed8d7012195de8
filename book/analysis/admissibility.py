"""Is a sharp nose tip admissible? The tip as a kink of the Hamilton-Jacobi front, and the nose factor.

The default scheme moves the nose profile h = f(r, t) by the Hamilton-Jacobi equation
(:mod:`replicate.schemes.godunov`)

    f_t = H(f_r),    H(u) = k Vz^(2q-1) g(|u|, Vz)    (m/s),

with g the load of Eqs. (7) and (17) (:func:`replicate.schemes.godunov.surface_load`, built on
:func:`replicate.forcing.normal_stress` and :func:`replicate.abrasion.surface_speed`) and k the
coefficient of Eq. (13). Continued to r < 0 by mirror symmetry, f(r) = f(|r|), the slope u = f_r
obeys the scalar conservation law

    u_t + G(u)_r = 0,    G(u) = -H(u),

and the sharp tip of an ogive is a jump of u at r = 0 from u_L = -s0 to u_R = +s0, where
s0 = cot(theta_0) is the ogive's slope at the tip. Its characteristic speeds are G'(u_L) and
G'(u_R) (m/s: the speed in r at which the slope travels); since G is even, the jump's
Rankine-Hugoniot speed is 0. Oleinik's entropy condition admits the jump if and only if

    (G(u) - G(u_L)) / (u - u_L) >= 0 >= (G(u) - G(u_R)) / (u - u_R)  for every u in (u_L, u_R),

that is, H(u) <= H(s0) for every |u| < s0: no orientation between the flank and a face normal to
the axis may recede faster than the flank. Otherwise the kink opens into an expansion fan that
contains u = 0 (a face normal to the axis): the viscosity solution blunts the tip, which is what
Godunov's flux computes (the maximum of g over [p-, p+] where p- <= p+). The paper's node scheme
keeps the tip node in place instead (its angle is 0 by the mirror-segment rule).

The same test applies to any local wear law written as a Hamiltonian: a law keeps the tip sharp
if H does not fall between |u| = s0 and |u| = 0, and blunts it if it does (:func:`wear_laws`).

Everything is SI: m/s, Pa; slopes and nose factors are dimensionless.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from replicate import _validate as check
from replicate.abrasion import sliding_ratio, velocity_power
from replicate.forcing import Forcing, intact_integrals
from replicate.geometry import Projectile
from replicate.laws import P_PAPER, Q_PAPER, abrasion_coefficient
from replicate.procedure import Result
from replicate.schemes.godunov import RadialGrid, eno2_slopes, godunov_load, surface_load
from replicate.schemes.paper import node_angles
from replicate.target import Target

#: The local wear laws analysed here: Eq. (7) (the paper's) and the sliding-work law.
LOCAL_LAWS = ("paper", "sliding")
#: Slopes |u| between 0 and s0 on which Oleinik's condition is checked.
SAMPLES = 2001


def tip_slope(projectile: Projectile) -> float:
    """The ogive's slope s0 = dh/dr = cot(theta_0) at its tip (dimensionless; 0 for a rounded tip)."""
    check.instance("projectile", projectile, Projectile)
    return float(1.0 / np.tan(projectile.tip_angle))


def _load(s, v, forcing: Forcing, friction: float):
    """g(s, V) of Eq. (17) times (1 + mu s), in Pa, from the solver's own definition."""
    return surface_load(
        np.asarray(s, dtype=float), float(v), forcing.A, forcing.B, forcing.C, friction
    )


def hamiltonian(
    s,
    velocity: float,
    projectile: Projectile,
    target: Target,
    forcing: Forcing,
    *,
    friction: float = 0.0,
    law: str = "paper",
    p: float = P_PAPER,
    q: float = Q_PAPER,
):
    """Axial recession speed H(s) = f_t in m/s of a surface element of slope s = |f_r|.

    ``law="paper"``: Eq. (7), v_a = k Vz^(2q-1) sigma_n (sin theta + mu cos theta) along the
    normal, so H = v_a sqrt(1 + s^2) = k Vz^(2q-1) g(s, Vz).

    ``law="sliding"``: the recession speed along the normal is proportional to the sliding work
    sigma_n Vt, Vt = Vz cos(theta) (zero on a face normal to the axis), so
    H = c(Vz) sigma_n(Vz sin theta) Vz s, with c(Vz) chosen so that the intact nose loses mass
    at Eq. (4)'s rate (:func:`sliding_coefficient`).
    """
    check.choice("law", law, LOCAL_LAWS)
    v = check.finite("velocity", velocity, gt=0, unit="m/s")
    s = np.abs(np.asarray(s, dtype=float))
    k = abrasion_coefficient(projectile, target, p=p, q=q)
    if law == "paper":
        return k * velocity_power(v, q) * _load(s, v, forcing, friction)
    return (
        sliding_coefficient(v, projectile, target, forcing, p=p, q=q)
        * v
        * s
        * _load(s, v, forcing, 0.0)
    )


def sliding_coefficient(
    velocity: float,
    projectile: Projectile,
    target: Target,
    forcing: Forcing,
    *,
    p: float = P_PAPER,
    q: float = Q_PAPER,
) -> float:
    """c(Vz) in 1/Pa of the sliding-work law (frictionless), so that the intact nose obeys Eq. (4).

    The solver's own definition: c Vz = k Vz^(2q-1) times
    :func:`replicate.abrasion.sliding_ratio` of the intact nose's load integrals
    (:func:`replicate.forcing.intact_integrals`), the ratio of Eq. (7)'s rate of mass loss on the
    intact nose to the sliding law's, int sigma_n sin(theta) dS / int sigma_n cos(theta) dS.
    """
    v = check.finite("velocity", velocity, gt=0, unit="m/s")
    k = abrasion_coefficient(projectile, target, p=p, q=q)
    ratio = sliding_ratio(v, forcing.A, forcing.B, forcing.C, intact_integrals(projectile))
    return float(k * velocity_power(v, q) * ratio / v)


def oleinik_margin(h_of_s, s0: float, samples: int = SAMPLES) -> float:
    """max over 0 <= |u| < s0 of H(u)/H(s0) - 1 (dimensionless) for a Hamiltonian ``h_of_s``.

    Oleinik's condition admits the sharp tip (the jump u_L = -s0 to u_R = s0) if and only if
    this is <= 0; a positive margin says by how much a blunter orientation outruns the flank.
    """
    s = np.linspace(0.0, s0, samples)
    h = np.asarray(h_of_s(s), dtype=float)
    return float(h[:-1].max() / h[-1] - 1.0)


def entropy_tip_slope(h_of_s, s0: float, samples: int = SAMPLES) -> float:
    """Slope s* in [0, s0] of the tip of the entropy solution that starts from the sharp tip.

    For u_L = -s0 < u_R = s0 the entropy solution follows the lower convex envelope of G = -H on
    [u_L, u_R]; with H even it holds the stationary jump from -s* to s*, s* the slope at which H
    is largest on [0, s0] (the first one if there are several). s* = s0: the tip stays as it is;
    0 < s* < s0: it stays pointed but blunter (a cone of slope s*); s* = 0: a face normal to the
    axis appears and spreads (an expansion fan through u = 0).
    """
    s = np.linspace(0.0, s0, samples)
    return float(s[int(np.argmax(np.asarray(h_of_s(s), dtype=float)))])


def characteristic_speeds(
    s0: float,
    velocity: float,
    projectile: Projectile,
    target: Target,
    forcing: Forcing,
    *,
    friction: float = 0.0,
    law: str = "paper",
    p: float = P_PAPER,
    q: float = Q_PAPER,
) -> tuple[float, float]:
    """G'(u_L) and G'(u_R) in m/s on the two sides of the tip, u_L = -s0, u_R = s0.

    G = -H, so G'(u) = -sign(u) H'(|u|); H' by a central difference of relative step 1e-6.
    Diverging speeds (G'(u_L) < G'(u_R)) are an expansion; converging ones, a compression.
    """
    step = 1e-6 * max(s0, 1.0)

    def h(s):
        return hamiltonian(
            s, velocity, projectile, target, forcing, friction=friction, law=law, p=p, q=q
        )

    dh = float((h(s0 + step) - h(s0 - step)) / (2.0 * step))
    return dh, -dh


def tip_admissibility(
    projectile: Projectile,
    target: Target,
    forcing: Forcing,
    velocities_m_s,
    *,
    friction: float = 0.0,
    law: str = "paper",
    p: float = P_PAPER,
    q: float = Q_PAPER,
) -> pd.DataFrame:
    """Characteristic speeds and Oleinik's check at the sharp tip, one row per striking velocity.

    Columns: ``striking_velocity_m_s``, ``tip_slope`` (s0), ``speed_left_m_s`` (G'(-s0)),
    ``speed_right_m_s`` (G'(s0)), ``expansion`` (speeds diverge), ``oleinik_margin``
    (:func:`oleinik_margin`), ``sharp_admissible`` (margin <= 0), ``entropy_tip_slope``
    (:func:`entropy_tip_slope`), ``tip_rate_m_s`` (H(0), the recession speed of a face normal to
    the axis) and ``flank_rate_m_s`` (H(s0)).
    """
    s0 = tip_slope(projectile)
    rows = []
    for v in np.atleast_1d(np.asarray(velocities_m_s, dtype=float)):

        def h(s, v=v):
            return hamiltonian(
                s, v, projectile, target, forcing, friction=friction, law=law, p=p, q=q
            )

        left, right = characteristic_speeds(
            s0, v, projectile, target, forcing, friction=friction, law=law, p=p, q=q
        )
        margin = oleinik_margin(h, s0)
        rows.append(
            {
                "striking_velocity_m_s": float(v),
                "tip_slope": s0,
                "speed_left_m_s": left,
                "speed_right_m_s": right,
                "expansion": bool(left < right),
                "oleinik_margin": margin,
                "sharp_admissible": bool(margin <= 0.0),
                "entropy_tip_slope": entropy_tip_slope(h, s0),
                "tip_rate_m_s": float(h(0.0)),
                "flank_rate_m_s": float(h(s0)),
            }
        )
    return pd.DataFrame(rows)


def friction_threshold(
    s0: float, velocity: float, forcing: Forcing, samples: int = SAMPLES
) -> float:
    """Smallest friction coefficient mu at which Eq. (7)'s law admits a sharp tip of slope s0.

    g(s) = sigma(s)(1 + mu s) <= g(s0) for all s < s0 is sigma(s) - sigma(s0) <= mu (sigma(s0) s0
    - sigma(s) s), so mu* = max over s < s0 of (sigma(s) - sigma(s0)) / (sigma(s0) s0 - sigma(s) s)
    (sigma = sigma_n(V sin theta), Eq. (17)); inf if some s needs a non-positive denominator.
    Dimensionless; independent of k, Vz^(2q-1) and the projectile's material.
    """
    s = np.linspace(0.0, s0, samples)[:-1]
    sig, sig0 = _load(s, velocity, forcing, 0.0), float(_load(s0, velocity, forcing, 0.0))
    num, den = sig - sig0, sig0 * s0 - sig * s
    need = num > 0.0
    if np.any(need & (den <= 0.0)):
        return float("inf")
    return float(np.max(np.where(need, num / np.where(den > 0.0, den, 1.0), 0.0)))


def wear_laws(
    projectile: Projectile,
    target: Target,
    forcing: Forcing,
    velocities_m_s,
    *,
    p: float = P_PAPER,
    q: float = Q_PAPER,
) -> pd.DataFrame:
    """Which frictionless local wear law keeps the tip sharp: one row per law and velocity.

    Columns: ``law``, ``striking_velocity_m_s``, ``increasing`` (H rises with |f_r| over
    [0, s_max], s_max = 20, about 3 degrees from the axis), ``oleinik_margin``,
    ``sharp_admissible``, ``entropy_tip_slope`` and ``face_rate_ratio`` (H(0)/H(s0): how fast
    a face normal to the axis recedes against the flank at the tip).
    """
    s0 = tip_slope(projectile)
    s = np.linspace(0.0, 20.0, SAMPLES)
    rows = []
    for law in LOCAL_LAWS:
        for v in np.atleast_1d(np.asarray(velocities_m_s, dtype=float)):

            def h(x, v=v, law=law):
                return hamiltonian(x, v, projectile, target, forcing, law=law, p=p, q=q)

            hs = h(s)
            margin = oleinik_margin(h, s0)
            rows.append(
                {
                    "law": law,
                    "striking_velocity_m_s": float(v),
                    "increasing": bool(np.all(np.diff(hs) > 0.0)),
                    "oleinik_margin": margin,
                    "sharp_admissible": bool(margin <= 0.0),
                    "entropy_tip_slope": entropy_tip_slope(h, s0),
                    "face_rate_ratio": float(h(0.0) / h(s0)),
                }
            )
    return pd.DataFrame(rows)


def effective_nose_factor(r, h, radius: float) -> float:
    """Effective nose factor N* = (2/a^2) int_0^a r sin^2(theta) dr of a contour (dimensionless).

    The frictionless axial force of the forcing function A + C Vn^2 (Eq. (17), B = 0) on a nose
    of radius a whose surface makes the angle theta with the axis is, with Vn = Vz sin(theta),
    F = pi a^2 (A + N* C Vz^2): the static term sees only the projected area, and N* is the
    inertial term divided by pi a^2 C Vz^2. Forrestal's N* = (8 psi - 1)/(24 psi^2) for an ogive
    of CRH psi (0.106 at psi = 3); 1 for a flat face.

    The contour is the polyline through (r_j, h_j) from the tip to the junction, in m (either
    scheme's :class:`replicate.Nose`): on segment j, sin^2(theta) = dr^2/(dr^2 + dh^2) and
    int r dr = (r_{j+1}^2 - r_j^2)/2, exactly. Segments on the axis (a needle) add nothing;
    segments that turn back (dr < 0) subtract, as in Eq. (19).
    """
    r, h = np.asarray(r, dtype=float), np.asarray(h, dtype=float)
    a = check.finite("radius", radius, gt=0, unit="m")
    if r.shape != h.shape or r.ndim != 1 or r.size < 2:
        raise ValueError(
            f"r and h must be 1-D arrays of the same length >= 2, got shapes "
            f"{r.shape} and {h.shape}"
        )
    dr, dh = np.diff(r), np.diff(h)
    length2 = dr * dr + dh * dh
    sin2 = np.divide(dr * dr, length2, out=np.zeros_like(dr), where=length2 > 0.0)
    return float(np.sum(sin2 * np.diff(r * r)) / a**2)


def scheme_nose_factor(result: Result) -> float:
    """Nose factor N of a run's final nose as its own scheme integrates the load (dimensionless).

    The inertial part of the scheme's axial force on :attr:`Result.nose` divided by
    pi a^2 C Vz^2 (frictionless, B = 0, so it does not depend on Vz): for ``scheme="paper"``
    Eqs. (11), (17) and (19), sigma_n at each node from its mean angle phi_j,
    N = sum_j (sin^2 phi_j + sin^2 phi_{j+1})(r_{j+1}^2 - r_j^2) / (2 a^2); for the default
    scheme Godunov's load at each radial node with the quadrature weights of
    :class:`replicate.schemes.godunov.RadialGrid`. The paper scheme's node angles are those of
    the mirror-segment rule (angle 0 at the tip node), whatever tip rule moved the nodes; the
    default scheme's load is that of Eq. (17) whatever wear law moved the profile. On a smooth
    nose both equal
    :func:`effective_nose_factor`; where they differ, the scheme's force does not see the shape.
    """
    check.instance("result", result, Result)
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
    sin2 = np.array(
        [godunov_load(m, q, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, np.inf) for m, q in zip(pm, pp)]
    )
    return float(np.sum(grid.weights * sin2) / (np.pi * a**2))


def nose_factor_history(result: Result) -> pd.DataFrame:
    """The nose factor N(t) that a run's deceleration implies, while Vz > 0 (dimensionless).

    From m dVz/dt = -pi a^2 (A + N C Vz^2) (frictionless, B = 0):
    N = (m |dVz/dt| / (pi a^2) - A) / (C Vz^2). Columns ``t_s``, ``depth_m``, ``velocity_m_s``,
    ``nose_factor``. Needs a recorded history (:func:`replicate.simulate`). The static term
    A pi a^2 holds where the load reaches the shank radius a: the default scheme, and the paper
    scheme with ``junction="pinned"`` or ``"loaded"``. The printed junction's static load is
    A pi r_J(t)^2 with a junction radius r_J that moves during the run and is not recorded, so
    such a run (with abrasion) is refused rather than given a biased N.
    """
    check.instance("result", result, Result)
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
    return pd.DataFrame(
        {"t_s": result.t[moving], "depth_m": result.z[moving], "velocity_m_s": v, "nose_factor": n}
    )


def mean_nose_factor(result: Result) -> float:
    """Depth-weighted mean of :func:`nose_factor_history` over the penetration (dimensionless)."""
    hist = nose_factor_history(result)
    z = hist["depth_m"].to_numpy()
    return float(np.trapezoid(hist["nose_factor"].to_numpy(), z) / (z[-1] - z[0]))
