"""Silling and Forrestal's Eq. (1) as a peer of Eq. (2) on the same solver.

Eq. (1) is distributed over the nose like Eq. (2), with q = 1 and p = c0 Y_p / (Moh rho_t)
(:func:`eq1_p`). SI units; mass losses are fractions.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from replicate import laws
from replicate.cases import case
from replicate.procedure import simulate, sweep


def eq1_p(c0: float, projectile, target) -> float:
    """The p (dimensionless) that turns Eq. (2) with q = 1 into Eq. (1), c0 in s^2/m^2.

    With q = 1, Eq. (2) reads dm/m0 = p Moh rho_t Vs^2 / (2 Y_p); it equals c0 Vs^2 / 2 for
    p = c0 Y_p / (Moh rho_t). Distributed over the nose by Eqs. (3)-(7), this is Eq. (1) as a
    local law.
    """
    return c0 / (2.0 * laws.hardness_group(projectile, target))


def law_crossing_velocity(number: int) -> float:
    """Striking velocity in m/s where Eq. (1) (the case's c0) and Eq. (2) give the same mass loss.

    c0 Vs^2 / 2 = p (G Vs^2)^q at Vs^(2 - 2q) = Eq. (2) / Eq. (1) at 1 m/s; below it Eq. (1)
    loses less mass, above it more.
    """
    c = case(number)
    ratio = laws.mass_loss_eq2(1.0, c.projectile, c.target) / laws.mass_loss_eq1(1.0, c0=c.c0)
    return float(ratio ** (1.0 / (2.0 * (1.0 - laws.Q_PAPER))))


def _laws(number: int):
    """The two laws of the peer comparison for case ``number``: (label, p, q) triples."""
    c = case(number)
    eq2 = f"Eq. (2): p = {laws.P_PAPER:g}, q = {laws.Q_PAPER:g}"
    eq1 = f"Eq. (1): c0 = {c.c0 * 1e6:g} s^2/km^2 (q = 1)"
    return [(eq2, laws.P_PAPER, laws.Q_PAPER), (eq1, eq1_p(c.c0, c.projectile, c.target), 1.0)]


def peer_mass_loss(case_numbers=(3, 5), velocities_m_s=None) -> pd.DataFrame:
    """Mass loss and depth against striking velocity for Eq. (2) and the distributed Eq. (1).

    The paper's cases (projectile, target, the paper's forcing, mu = 0), default scheme, at
    ``velocities_m_s`` (default 200 to 1500 m/s). Columns ``case``, ``law``, ``p``, ``q``,
    ``striking_velocity_m_s``, ``mass_loss`` (procedure), ``mass_loss_exact`` (1 - exp(-p X^q),
    the exact integral of Eq. (4)), ``mass_loss_first_order`` (p X^q: Eq. (2), or Eq. (1)'s
    c0 Vs^2/2), ``depth_m``.
    """
    v = np.arange(200.0, 1501.0, 100.0) if velocities_m_s is None else np.asarray(velocities_m_s)
    frames = []
    for number in case_numbers:
        c = case(number)
        for label, p, q in _laws(number):
            r = sweep(c, v, p=p, q=q)
            frame = {"case": number, "law": label, "p": p, "q": q, "striking_velocity_m_s": v}
            frame["mass_loss"] = r["mass_loss"].to_numpy()
            frame["mass_loss_exact"] = laws.mass_loss_exact(v, c.projectile, c.target, p=p, q=q)
            frame["mass_loss_first_order"] = laws.mass_loss_eq2(v, c.projectile, c.target, p=p, q=q)
            frames.append(pd.DataFrame(frame | {"depth_m": r["depth_m"].to_numpy()}))
    return pd.concat(frames, ignore_index=True)


def equal_mass_loss_velocity(number: int, p: float, q: float, mass_loss: float) -> float:
    """Striking velocity in m/s at which the procedure (case ``number``, law p, q) loses ``mass_loss``.

    A root-find (Brent) on the simulated mass loss, bracketed by a coarse :func:`replicate.sweep`
    over 50-3000 m/s.
    """
    c, grid = case(number), np.linspace(50.0, 3000.0, 30)
    coarse = sweep(c, grid, p=p, q=q)["mass_loss"].to_numpy() - mass_loss
    change = np.flatnonzero(np.diff(np.sign(coarse)))
    if change.size == 0:
        raise ValueError(f"mass loss {mass_loss:g} is not reached in 50-3000 m/s for case {number}")

    def excess(v):
        return simulate(c, v, p=p, q=q).mass_loss - mass_loss

    return float(brentq(excess, grid[change[0]], grid[change[0] + 1], xtol=1e-6, rtol=1e-12))


def nose_metrics(res, projectile) -> dict:
    """Depth (m), mass loss, nose length (m), tip recession (m, :attr:`replicate.Result.tip_recession`)
    and junction recession (m, of the nose-shank junction from its original position) of a run."""
    return {
        "depth_m": res.depth,
        "mass_loss": res.mass_loss,
        "nose_length_m": res.nose.length,
        "tip_recession_m": res.tip_recession,
        "junction_recession_m": float(res.nose.h[-1] - projectile.nose_length),
    }


def nose_frame(nose, **labels) -> pd.DataFrame:
    """The contour of ``nose`` (columns ``r_m``, ``h_m``) after the constant columns ``labels``."""
    return pd.DataFrame({**labels, "r_m": nose.r, "h_m": nose.h})


def equal_mass_loss_noses(case_numbers=(3, 5), mass_losses=(0.02, 0.05)) -> dict[str, pd.DataFrame]:
    """Final noses of Eq. (2) and the distributed Eq. (1) at equal mass loss.

    For each case and mass loss, :func:`equal_mass_loss_velocity` finds each law's velocity;
    :func:`replicate.simulate` gives the final nose there. ``"summary"``: ``case``,
    ``target_mass_loss``, ``law``, ``striking_velocity_m_s``, :func:`nose_metrics` and
    ``max_profile_gap_m`` (largest axial gap between the two laws' final profiles, same radius
    grid); ``"profiles"``: ``case``, ``target_mass_loss``, ``law``, ``r_m``, ``h_m`` (the final
    contours, and the intact nose with ``law`` = "intact").
    """
    summary, profiles = [], []
    for number in case_numbers:
        c = case(number)
        for target in mass_losses:
            noses = []
            for label, p, q in _laws(number):
                vs = equal_mass_loss_velocity(number, p, q, target)
                res = simulate(c, vs, p=p, q=q)
                noses.append(res.nose.h)
                labels = {"case": number, "target_mass_loss": target, "law": label}
                run = labels | {"striking_velocity_m_s": vs}
                summary.append(run | nose_metrics(res, c.projectile))
                profiles.append(nose_frame(res.nose, **labels))
            for row in summary[-2:]:
                row["max_profile_gap_m"] = float(np.max(np.abs(noses[0] - noses[1])))
            profiles.append(nose_frame(res.nose_initial, **labels | {"law": "intact"}))
    return {"summary": pd.DataFrame(summary), "profiles": pd.concat(profiles, ignore_index=True)}
