"""The book's convergence study of the default numerics (the procedure chapter), run with
:mod:`replicate.convergence`."""

from __future__ import annotations

import pandas as pd

from replicate.convergence import PARAMETERS, refinement_runs, summarize
from replicate.procedure import SCHEMES

#: Levels per (scheme, parameter) (the paper scheme's small steps are slow).
LEVELS = {("godunov", "dt"): 5, ("godunov", "nodes"): 4, ("paper", "dt"): 3, ("paper", "nodes"): 4}


def study(case_numbers=(3, 5), velocities_m_s=(200.0, 600.0, 1000.0, 1500.0)) -> dict:
    """Both parameters and both schemes at the given cases and velocities, refined by 2 per
    level: ``{"runs": refinement_runs, stacked, "summary": summarize(runs)}``."""
    frames = [
        refinement_runs(n, velocities_m_s, parameter=p, levels=LEVELS[(s, p)], scheme=s)
        for s in SCHEMES
        for p in PARAMETERS
        for n in case_numbers
    ]
    runs = pd.concat(frames, ignore_index=True)
    return {"runs": runs, "summary": summarize(runs)}


def default_error(summary: pd.DataFrame) -> pd.DataFrame:
    """Bound on the error of the default numerics: the time-step and cell errors added.

    From :func:`replicate.convergence.summarize`'s table with both parameters; one row per case,
    scheme, striking velocity and quantity: ``dt_rel_error``, ``nodes_rel_error``, their sum
    ``rel_error_bound`` and ``asymptotic`` (both sequences not "erratic" and every level valid).
    """
    keys = ["case", "scheme", "striking_velocity_m_s", "quantity"]
    wide = summary.pivot_table(index=keys, columns="parameter", values="default_rel_error")
    ok = summary.assign(ok=(summary["status"] != "erratic") & summary["all_valid"]).pivot_table(
        index=keys, columns="parameter", values="ok", aggfunc="all"
    )
    out = pd.DataFrame({"dt_rel_error": wide["dt"], "nodes_rel_error": wide["nodes"]})
    out["rel_error_bound"] = out["dt_rel_error"] + out["nodes_rel_error"]
    out["asymptotic"] = ok["dt"].astype(bool) & ok["nodes"].astype(bool)
    return out.reset_index()
