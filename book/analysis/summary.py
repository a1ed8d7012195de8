"""The book's "results at a glance": each claim of the paper, what the replication finds, a verdict.

Runs that are not valid or whose default numerics do not converge
(:func:`analysis.studies.artefact.convergence_map`) are never quoted: the table says over which
velocities each scheme converges. Each claim has a ``key``; the book maps keys to its pages.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from analysis import headline
from analysis.studies import artefact
from analysis.studies import verdict as depth_verdict

from replicate.closed_form import rigid_depth
from replicate.laws import mass_loss_eq2
from replicate.procedure import SCHEMES, sweep

#: Short names of the schemes in the table's cells.
SHORT = {"godunov": "Godunov scheme", "paper": "paper's scheme"}
#: Shorter still, where a cell lists both schemes per case.
CELL = {"godunov": "Godunov", "paper": "paper's scheme"}
#: The claims of :func:`at_a_glance`, in the order of the table: key -> (the claim, the paper's
#: statement).
CLAIMS = {
    "mass_law": ("Numerical mass loss follows Eq. (2)", "almost identical (Fig. 4)"),
    "exact_law": ("Numerical mass loss vs the exact integral of Eq. (4)", "not stated"),
    "eq2_data": ("Eq. (2) fits measured mass loss better than Eq. (1)", "yes (Figs. 1, 2, 4)"),
    "depth": ("Depth agrees with the tests (paper's scheme, tip depth)", "good agreement (Fig. 5)"),
    "one_model": ("One abrasion model fits both series", "implied (Fig. 5)"),
    "abrasion_effect": (
        "Abrasion changes depth by a few percent at the fastest test",
        "within a few percent",
    ),
    "rigid": ("Rigid projectile vs the closed form", "not stated"),
    "nose_shapes": ("Predicted vs observed nose shapes", "some differences (Figs. 6, 7)"),
}
#: Criteria of the verdicts (chosen): "almost identical" mass loss within 10 %, "good
#: agreement" of depth a mean absolute error within 10 % in both cases, the rigid limit within
#: 0.1 %; "within a few percent" is :data:`analysis.studies.artefact.FEW_PERCENT`.
ALMOST_IDENTICAL, GOOD_AGREEMENT, RIGID_TOLERANCE = 0.10, 10.0, 1e-3


def case_numbers(case, convergence: pd.DataFrame) -> dict:
    """Headline numbers of one paper case (fractions, velocities in m/s) over the velocities of
    ``convergence`` (:func:`analysis.studies.artefact.convergence_map`), per scheme up to where it
    converges (:func:`analysis.headline.converged_range`): the largest |mass loss / Eq. (2) - 1|
    (``eq2_gap``) and the abrasion effect at the fastest shot (NaN above that range)."""
    n, v_max = case.number, headline.fastest_shot(case.number)
    cmap = convergence[convergence["case"] == n]
    ranges = headline.converged_range(cmap).set_index("scheme")
    v = np.sort(cmap["striking_velocity_m_s"].unique())
    rigid = sweep(case, v, abrasion=False)["depth_m"].to_numpy()
    rigid = rigid / rigid_depth(case.projectile, case.forcing, v)
    out = {"v_max": v_max, "rigid_gap": float(np.max(np.abs(rigid - 1)))}
    keys = ("converged_to", "not_converged", "eq2_gap", "exact_gap", "abrasion_effect")
    out |= {k: {} for k in keys}
    for scheme in SCHEMES:
        top = float(ranges.loc[scheme, "converged_to_m_s"])
        ok = v <= top
        out["converged_to"][scheme] = top
        out["not_converged"][scheme] = v[~ok]
        worn = sweep(case, v[ok], scheme=scheme)["mass_loss"].to_numpy()
        eq2 = mass_loss_eq2(v[ok], case.projectile, case.target)
        out["eq2_gap"][scheme] = float(np.max(np.abs(worn / eq2 - 1)))
        out["exact_gap"][scheme] = headline.exact_gap(n, scheme, cmap)
        out["abrasion_effect"][scheme] = headline.effect_at(n, scheme) if v_max <= top else np.nan
    return out


def best_models(summary: pd.DataFrame, forcing: str, subset: str = "all shots") -> pd.Series:
    """Per case, the model of the depth verdict with the smallest mean absolute error."""
    sel = summary.query("forcing == @forcing and subset == @subset and n > 0")
    return sel.loc[sel.groupby("case")["mean_abs_err_pct"].idxmin()].set_index("case")["model"]


def label(model: str) -> str:
    """A model of the depth verdict as the book's prose names it."""
    return (
        model.replace("Forrestal (crater)", "Forrestal")
        .replace("default scheme", SHORT["godunov"])
        .replace("paper scheme", SHORT["paper"])
    )


def _pct(x: float) -> str:
    return "n/a" if np.isnan(x) else f"{100 * x:.2g} %"


def at_a_glance(vs: pd.DataFrame, n: dict) -> pd.DataFrame:
    """One row per claim of the paper (:data:`CLAIMS`): the claim, the paper's statement, the
    replication (two significant digits) and a verdict, from ``vs``
    (:func:`analysis.studies.verdict.verdict`) and ``n``, case number -> :func:`case_numbers`."""

    def both(fmt):
        return "; ".join(f"case {k}: {fmt(v)}" for k, v in n.items())

    def per_scheme(key):
        def cell(v, s):
            top = "" if v["not_converged"][s].size == 0 else f" (to {v['converged_to'][s]:.0f} m/s)"
            return f"{CELL[s]} {_pct(v[key][s])}{top}"

        return both(lambda v: ", ".join(cell(v, s) for s in SCHEMES))

    paper_a = depth_verdict.FORCINGS[0]
    sel = vs.query("forcing == @paper_a and subset == 'all shots'")
    mae = sel.set_index(["case", "model"])["mean_abs_err_pct"]
    best = best_models(vs, paper_a)
    best_refit = best_models(vs, depth_verdict.FORCINGS[1], depth_verdict.SUBSETS[2])

    def err(k, model):
        return f"{mae[(k, model)]:.2g} %"

    worst_eq2 = max(v["eq2_gap"][s] for v in n.values() for s in SCHEMES)
    paper_depth = max(mae[(k, "paper scheme")] for k in n)
    effects = [v["abrasion_effect"][s] for v in n.values() for s in SCHEMES]
    small = {
        s: all(abs(v["abrasion_effect"][s]) <= artefact.FEW_PERCENT for v in n.values())
        for s in SCHEMES
    }
    if any(np.isnan(effects)):
        effect_verdict = "not testable"
    elif small["paper"]:
        effect_verdict = "holds" if small["godunov"] else "holds for the paper's scheme only"
    else:
        effect_verdict = "does not hold"
    depths = "; ".join(
        f"case {k}: {err(k, 'paper scheme')} (rigid {err(k, 'rigid')}, "
        f"Forrestal {err(k, 'Forrestal (crater)')})"
        for k in n
    )
    fits = "; ".join(f"case {k}: {label(best[k])} ({err(k, best[k])})" for k in n)
    fits += f"; {depth_verdict.SUBSETS[2]} with A refitted: "
    fits += ", ".join(f"case {k} {label(best_refit[k])}" for k in n)

    def effect(v):
        cells = ", ".join(f"{SHORT[s]} {_pct(v['abrasion_effect'][s])}" for s in SCHEMES)
        return f"{cells} at {v['v_max']:.0f} m/s (body depth)"

    rigid_ok = max(v["rigid_gap"] for v in n.values()) <= RIGID_TOLERANCE
    replicated = {
        "mass_law": per_scheme("eq2_gap"),
        "exact_law": per_scheme("exact_gap"),
        "eq2_data": "per-shot mass-loss data not available",
        "depth": "mean |error| " + depths,
        "one_model": "best fit " + fits,
        "abrasion_effect": both(effect),
        "rigid": both(lambda v: f"within {_pct(v['rigid_gap'])}"),
        "nose_shapes": "observed silhouettes not available",
    }
    verdicts = {
        "mass_law": "holds" if worst_eq2 <= ALMOST_IDENTICAL else "does not hold",
        "exact_law": "verification",
        "eq2_data": "not testable",
        "depth": "holds" if paper_depth <= GOOD_AGREEMENT else "does not hold",
        "one_model": "does not hold" if best.nunique() > 1 or best_refit.nunique() > 1 else "holds",
        "abrasion_effect": effect_verdict,
        "rigid": "verification" if rigid_ok else "verification fails",
        "nose_shapes": "not testable",
    }
    rows = [(k, *CLAIMS[k], replicated[k], verdicts[k]) for k in CLAIMS]
    return pd.DataFrame(rows, columns=["key", "claim", "paper", "replicated", "verdict"])
