"""The friction coefficient mu of Eqs. (5), (7), (13), (19): its effect and a grid check.

SI units; mass losses are fractions.
"""

from __future__ import annotations

from itertools import product

import numpy as np
import pandas as pd

from replicate.cases import case
from replicate.laws import mass_loss_exact
from replicate.procedure import Numerics, simulate, sweep

from .peer_laws import nose_frame, nose_metrics


def friction_study(
    case_numbers=(3, 5),
    frictions=(0.0, 0.05, 0.1, 0.2),
    velocities_m_s=(400.0, 700.0, 1000.0, 1300.0),
    nose_velocity: float = 1000.0,
) -> dict[str, pd.DataFrame]:
    """Effect of the friction coefficient mu on depth, mass loss and nose shape (Eqs. (5), (13), (19)).

    The paper's cases and forcing, Eq. (2) constants; both schemes, with abrasion and without
    (rigid, same scheme). mu enters the axial force (Eq. (19)) and the abrasion velocity (Eq. (13)).

    ``"summary"``: ``scheme``, ``case``, ``friction``, ``striking_velocity_m_s``, ``depth_m``,
    ``depth_rigid_m``, ``mass_loss``, ``mass_loss_exact`` (1 - exp(-p X^q), which does not depend
    on mu), ``nose_length_m``, ``depth_ratio`` and ``depth_rigid_ratio`` (depth over the mu = 0
    depth of the same scheme, case, velocity and model), ``abrasion_depth_ratio`` (depth with
    abrasion over the rigid depth, same mu). ``"noses"``: ``scheme``, ``case``, ``friction``,
    ``striking_velocity_m_s`` and :func:`~analysis.studies.peer_laws.nose_metrics` at
    ``nose_velocity``; ``"profiles"``: the same labels, ``r_m``, ``h_m``: the final noses there
    and the intact nose (friction NaN).
    """
    v = np.asarray(velocities_m_s, dtype=float)
    rows, noses, profiles = [], [], []
    for scheme in ("godunov", "paper"):
        for number in case_numbers:
            c = case(number)
            exact = mass_loss_exact(v, c.projectile, c.target)
            base = None
            for mu in frictions:
                kw = {"friction": mu, "scheme": scheme}
                ab, rg = sweep(c, v, **kw), sweep(c, v, abrasion=False, **kw)
                d, d_rigid = ab["depth_m"].to_numpy(), rg["depth_m"].to_numpy()
                base = (d, d_rigid) if base is None else base
                labels = {"scheme": scheme, "case": number, "friction": mu}
                row = labels | {"striking_velocity_m_s": v, "depth_m": d, "depth_rigid_m": d_rigid}
                row |= {"mass_loss": ab["mass_loss"].to_numpy(), "mass_loss_exact": exact}
                row |= {"nose_length_m": ab["nose_length_m"].to_numpy()}
                row |= {"depth_ratio": d / base[0], "depth_rigid_ratio": d_rigid / base[1]}
                rows.append(pd.DataFrame(row | {"abrasion_depth_ratio": d / d_rigid}))
                labels["striking_velocity_m_s"] = nose_velocity
                res = simulate(c, nose_velocity, **kw)
                noses.append(labels | nose_metrics(res, c.projectile))
                profiles.append(nose_frame(res.nose, **labels))
            profiles.append(nose_frame(res.nose_initial, **labels | {"friction": np.nan}))
    return {
        "summary": pd.concat(rows, ignore_index=True),
        "noses": pd.DataFrame(noses),
        "profiles": pd.concat(profiles, ignore_index=True),
    }


def friction_convergence(
    number: int = 3,
    velocity: float = 1000.0,
    frictions=(0.0, 0.05, 0.2),
    nodes=(64, 128, 256, 512),
    schemes=("godunov", "paper"),
) -> pd.DataFrame:
    """Grid check of the friction runs: depth, mass loss and nose at several node counts.

    Case ``number`` at ``velocity`` (m/s), the paper's forcing and Eq. (2) constants, default
    time steps, :class:`~replicate.Numerics` ``nodes`` varied. Columns ``case``,
    ``striking_velocity_m_s``, ``scheme``, ``friction``, ``nodes`` and
    :func:`~analysis.studies.peer_laws.nose_metrics`.
    """
    c = case(number)
    rows = []
    for scheme, mu, n in product(schemes, frictions, nodes):
        res = simulate(c, velocity, friction=mu, scheme=scheme, numerics=Numerics(nodes=n))
        row = {"case": number, "striking_velocity_m_s": velocity, "scheme": scheme}
        rows.append(row | {"friction": mu, "nodes": n} | nose_metrics(res, c.projectile))
    return pd.DataFrame(rows)
