"""Silling and Forrestal's Eq. (1) as a peer of Eq. (2) on the same solver.

:func:`peer_mass_loss` and :func:`equal_mass_loss_noses` run Eq. (1), distributed over the nose
like Eq. (2) (q = 1, p = c0 Y_p / (Moh rho_t), :func:`eq1_p`), against Eq. (2) itself. SI units;
mass losses are fractions.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from replicate.cases import case
from replicate.geometry import Projectile
from replicate.laws import P_PAPER, Q_PAPER, hardness_group, mass_loss_eq2, mass_loss_exact
from replicate.procedure import Numerics, simulate, sweep
from replicate.target import Target

__all__ = [
    "eq1_p",
    "equal_mass_loss_noses",
    "equal_mass_loss_velocity",
    "law_crossing_velocity",
    "nose_metrics",
    "peer_mass_loss",
]


def eq1_p(c0: float, projectile: Projectile, target: Target) -> float:
    """The p that turns Eq. (2) with q = 1 into Silling and Forrestal's Eq. (1).

    With q = 1, Eq. (2) reads dm/m0 = p Moh rho_t Vs^2 / (2 Y_p); it equals c0 Vs^2 / 2 for
    p = c0 Y_p / (Moh rho_t) (dimensionless). Distributed over the nose by Eqs. (3)-(7), this is
    Eq. (1) as a local law.

    Parameters
    ----------
    c0 : float
        Constant of Eq. (1) in s^2/m^2.
    projectile, target : Projectile, Target
        Y_p (Pa), rho_t (kg/m^3) and the aggregate's Mohs hardness.
    """
    return c0 / (2.0 * hardness_group(projectile, target))


def law_crossing_velocity(number: int) -> float:
    """Striking velocity in m/s where Eq. (1) (the case's c0) and Eq. (2) give the same mass loss.

    c0 Vs^2 / 2 = p (G Vs^2)^q with G = Moh rho_t / (2 Y_p) gives
    Vs = (2 p G^q / c0)^(1 / (2 (1 - q))); below it Eq. (1) loses less mass, above it more.
    """
    c = case(number)
    g = hardness_group(c.projectile, c.target)
    return float((2.0 * P_PAPER * g**Q_PAPER / c.c0) ** (1.0 / (2.0 * (1.0 - Q_PAPER))))


def _laws(number: int):
    """The two laws of the peer comparison for case ``number``: (label, p, q) pairs."""
    c = case(number)
    return [
        (f"Eq. (2): p = {P_PAPER:g}, q = {Q_PAPER:g}", P_PAPER, Q_PAPER),
        (
            f"Eq. (1): c0 = {c.c0 * 1e6:g} s^2/km^2 (q = 1)",
            eq1_p(c.c0, c.projectile, c.target),
            1.0,
        ),
    ]


def peer_mass_loss(
    case_numbers=(3, 5), velocities_m_s=None, *, numerics: Numerics | None = None
) -> pd.DataFrame:
    """Mass loss and depth against striking velocity for Eq. (2) and the distributed Eq. (1).

    The paper's cases (projectile, target, the paper's forcing, mu = 0), default scheme.

    Returns
    -------
    pandas.DataFrame
        Columns ``case``, ``law``, ``p``, ``q``, ``striking_velocity_m_s``, ``mass_loss``
        (procedure), ``mass_loss_exact`` (1 - exp(-p X^q), the exact integral of Eq. (4), X the
        argument of Eq. (2)), ``mass_loss_first_order`` (Eq. (1) c0 Vs^2/2, or Eq. (2) p X^q),
        ``depth_m``.
    """
    v = (
        np.arange(200.0, 1501.0, 100.0)
        if velocities_m_s is None
        else np.asarray(velocities_m_s, float)
    )
    frames = []
    for number in case_numbers:
        c = case(number)
        for label, p, q in _laws(number):
            r = sweep(c.projectile, c.target, v, forcing=c.forcing, p=p, q=q, numerics=numerics)
            first = mass_loss_eq2(v, c.projectile, c.target, p=p, q=q)
            frames.append(
                pd.DataFrame(
                    {
                        "case": number,
                        "law": label,
                        "p": p,
                        "q": q,
                        "striking_velocity_m_s": v,
                        "mass_loss": r["mass_loss"].to_numpy(),
                        "mass_loss_exact": mass_loss_exact(v, c.projectile, c.target, p=p, q=q),
                        "mass_loss_first_order": first,
                        "depth_m": r["depth_m"].to_numpy(),
                    }
                )
            )
    return pd.concat(frames, ignore_index=True)


def equal_mass_loss_velocity(
    number: int,
    p: float,
    q: float,
    mass_loss: float,
    *,
    bracket=(50.0, 3000.0),
    numerics: Numerics | None = None,
) -> float:
    """Striking velocity in m/s at which the procedure (case ``number``, law p, q) loses ``mass_loss``.

    A root-find (Brent) on the simulated mass loss, bracketed by a coarse :func:`replicate.sweep`.
    """
    c = case(number)
    grid = np.linspace(bracket[0], bracket[1], 30)
    ml = (
        sweep(c.projectile, c.target, grid, forcing=c.forcing, p=p, q=q, numerics=numerics)[
            "mass_loss"
        ].to_numpy()
        - mass_loss
    )
    change = np.flatnonzero(np.sign(ml[:-1]) != np.sign(ml[1:]))
    if change.size == 0:
        raise ValueError(
            f"mass loss {mass_loss:g} is not reached between {bracket[0]:g} and "
            f"{bracket[1]:g} m/s for case {number}"
        )
    lo, hi = grid[change[0]], grid[change[0] + 1]

    def f(vs):
        return (
            simulate(
                c.projectile, c.target, vs, forcing=c.forcing, p=p, q=q, numerics=numerics
            ).mass_loss
            - mass_loss
        )

    return float(brentq(f, lo, hi, xtol=1e-6, rtol=1e-12))


def nose_metrics(res, projectile: Projectile) -> dict:
    """Mass loss, depth (m), nose length (m), tip recession (m, :attr:`replicate.Result.tip_recession`)
    and junction recession (m, of the nose-shank junction from its original position) of a run."""
    return {
        "mass_loss": res.mass_loss,
        "depth_m": res.depth,
        "nose_length_m": res.nose.length,
        "tip_recession_m": res.tip_recession,
        "junction_recession_m": float(res.nose.h[-1] - projectile.nose_length),
    }


def equal_mass_loss_noses(
    case_numbers=(3, 5), mass_losses=(0.02, 0.05), *, numerics: Numerics | None = None
) -> dict[str, pd.DataFrame]:
    """Final noses of Eq. (2) and the distributed Eq. (1) at equal mass loss.

    For each case and target mass loss, :func:`equal_mass_loss_velocity` finds each law's
    velocity; :func:`replicate.simulate` gives the final nose there.

    Returns
    -------
    dict of DataFrames
        ``"summary"``: ``case``, ``target_mass_loss``, ``law``, ``striking_velocity_m_s``,
        ``mass_loss``, ``depth_m``, ``nose_length_m``, ``tip_recession_m`` (axial recession of
        the tip), ``junction_recession_m`` (of the nose-shank junction), ``max_profile_gap_m``
        (largest axial gap between the two laws' final profiles, same radius grid).
        ``"profiles"``: ``case``, ``target_mass_loss``, ``law``, ``r_m``, ``h_m`` (final contours)
        and the intact nose with ``law`` = "intact".
    """
    summary, profiles = [], []
    for number in case_numbers:
        c = case(number)
        for target in mass_losses:
            noses = []
            for label, p, q in _laws(number):
                vs = equal_mass_loss_velocity(number, p, q, target, numerics=numerics)
                res = simulate(
                    c.projectile, c.target, vs, forcing=c.forcing, p=p, q=q, numerics=numerics
                )
                noses.append(res.nose.h)
                summary.append(
                    dict(
                        case=number,
                        target_mass_loss=target,
                        law=label,
                        striking_velocity_m_s=vs,
                        **nose_metrics(res, c.projectile),
                    )
                )
                profiles.append(
                    pd.DataFrame(
                        {
                            "case": number,
                            "target_mass_loss": target,
                            "law": label,
                            "r_m": res.nose.r,
                            "h_m": res.nose.h,
                        }
                    )
                )
            gap = float(np.max(np.abs(noses[0] - noses[1])))
            for row in summary[-2:]:
                row["max_profile_gap_m"] = gap
            profiles.append(
                pd.DataFrame(
                    {
                        "case": number,
                        "target_mass_loss": target,
                        "law": "intact",
                        "r_m": res.nose_initial.r,
                        "h_m": res.nose_initial.h,
                    }
                )
            )
    return {"summary": pd.DataFrame(summary), "profiles": pd.concat(profiles, ignore_index=True)}
