"""The book's "results at a glance": each claim of the paper next to the replicated number."""

from __future__ import annotations

import numpy as np
import pandas as pd

from .cases import all_cases
from .closed_form import rigid_depth
from .laws import mass_loss_eq2, mass_loss_exact
from .procedure import sweep

#: Striking velocities (m/s) of the model curves in the book.
VELOCITIES = np.linspace(200.0, 1500.0, 27)

#: Book chapters (page stems) where each claim is worked out, with a short title.
CHAPTERS = {"mass_loss_laws": "Eqs. (1)-(2), Figs. 1-2", "procedure": "Eqs. (8)-(22)",
            "fig4_mass_loss": "Fig. 4", "fig5_depth": "Fig. 5", "fig6_7_nose_shapes": "Figs. 6-7"}


def case_numbers(case) -> dict:
    """Headline numbers of one paper case (fractions, not percent).

    Returns
    -------
    dict
        ``eq2_gap`` and ``exact_gap`` per scheme: the largest |numerical/law - 1| over
        200-1500 m/s; ``rigid_gap``: the largest |rigid depth/closed form - 1|; ``depth_error``
        per scheme: mean |predicted/measured - 1| over the case's test shots; ``abrasion_effect``
        per scheme: 1 - depth with abrasion / without, at the highest test velocity; ``v_max``
        (m/s), ``shots``.
    """
    proj, targ, forcing = case.projectile, case.target, case.forcing
    shots = case.shots()
    v_shots = shots["striking_velocity_m_s"].to_numpy()
    v_max = float(v_shots.max())
    out = {"shots": len(shots), "v_max": v_max, "eq2_gap": {}, "exact_gap": {}, "depth_error": {},
           "abrasion_effect": {}}
    rigid = sweep(proj, targ, VELOCITIES, forcing=forcing, abrasion=False)
    out["rigid_gap"] = float(np.max(np.abs(rigid["depth_m"] / rigid_depth(proj, forcing, VELOCITIES) - 1)))
    for scheme in ("godunov", "paper"):
        worn = sweep(proj, targ, VELOCITIES, forcing=forcing, scheme=scheme)["mass_loss"].to_numpy()
        out["eq2_gap"][scheme] = float(np.max(np.abs(worn / mass_loss_eq2(VELOCITIES, proj, targ) - 1)))
        out["exact_gap"][scheme] = float(np.max(np.abs(worn / mass_loss_exact(VELOCITIES, proj, targ) - 1)))
        predicted = sweep(proj, targ, v_shots, forcing=forcing, scheme=scheme)["depth_m"].to_numpy()
        out["depth_error"][scheme] = float(np.mean(np.abs(predicted / shots["depth_m"].to_numpy() - 1)))
        pair = [sweep(proj, targ, [v_max], forcing=forcing, abrasion=a, scheme=scheme)["depth_m"].iloc[0]
                for a in (True, False)]
        out["abrasion_effect"][scheme] = float(1 - pair[0] / pair[1])
    return out


def at_a_glance() -> pd.DataFrame:
    """One row per claim of the paper: the claim, the paper's statement, what this replication finds.

    Columns: ``claim``, ``paper``, ``replicated``, ``chapter`` (a page stem of the book, see
    :data:`CHAPTERS`). Percentages are formatted to two significant digits; model ranges are
    200-1500 m/s.
    """
    n = {c.number: case_numbers(c) for c in all_cases()}

    def both(fmt):
        return "; ".join(f"case {k}: {fmt(v)}" for k, v in n.items())

    rows = [
        ("Numerical mass loss vs Eq. (2), 200-1500 m/s", "almost identical (Fig. 4)",
         both(lambda v: f"within {100 * v['eq2_gap']['godunov']:.2g} % (default scheme), "
                        f"{100 * v['eq2_gap']['paper']:.2g} % (paper's scheme)"), "fig4_mass_loss"),
        ("Numerical mass loss vs the exact integral of Eq. (4), 200-1500 m/s", "not stated",
         both(lambda v: f"{100 * v['exact_gap']['godunov']:.2g} % (default), "
                        f"{100 * v['exact_gap']['paper']:.2g} % (paper's scheme)"), "procedure"),
        ("Eq. (2) fits the measured mass loss better than Eq. (1); data collapse in Fig. 2",
         "yes (Figs. 1, 2, 4)", "not testable: the per-shot mass-loss data are not available",
         "mass_loss_laws"),
        ("Depth of penetration vs the test shots", "good agreement (Fig. 5)",
         both(lambda v: f"mean |error| {100 * v['depth_error']['godunov']:.2g} % (default), "
                        f"{100 * v['depth_error']['paper']:.2g} % (paper's scheme), {v['shots']} shots"),
         "fig5_depth"),
        ("Abrasion effect on depth at the highest test velocity", "within a few percent",
         both(lambda v: f"{100 * v['abrasion_effect']['godunov']:.2g} % (default), "
                        f"{100 * v['abrasion_effect']['paper']:.2g} % (paper's scheme) at {v['v_max']:.0f} m/s"),
         "fig5_depth"),
        ("Rigid projectile vs closed form", "not stated",
         both(lambda v: f"within {100 * v['rigid_gap']:.2g} % over 200-1500 m/s"), "procedure"),
        ("Predicted vs observed nose shapes", "some differences (Figs. 6, 7)",
         "computed for every test shot; the observed silhouettes are not available", "fig6_7_nose_shapes"),
    ]
    return pd.DataFrame(rows, columns=["claim", "paper", "replicated", "chapter"])
