"""The depth verdict: which model fits the measured depths of the paper's cases 3 and 5.

Errors of each model's predicted depth, with the paper's forcing constant A (Eq. (17)) and with A
refitted per model on the slow shots (so that the fast shots isolate abrasion from the forcing
function). A measured depth is where the nose tip ended up, so every prediction is the tip depth
(:attr:`replicate.Result.tip_depth`), not the body's displacement. Runs that are not valid are
left out of the statistics and counted. SI units; errors in percent.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.optimize import minimize_scalar

from replicate.adapters import depth_flagged
from replicate.cases import case
from replicate.closed_form import forrestal_depth
from replicate.forcing import Forcing
from replicate.procedure import sweep

#: Models compared: label -> keyword arguments of :func:`replicate.sweep` (None: Forrestal's
#: closed form, :func:`replicate.forrestal_depth`).
MODELS: dict[str, dict | None] = {
    "rigid": {"abrasion": False},
    "Forrestal (crater)": None,
    "paper scheme": {"scheme": "paper"},
    "default scheme": {"scheme": "godunov"},
}
#: Model-form variants (tip rules, wear laws, Forrestal's crater phase), compared like MODELS.
VARIANTS: dict[str, dict] = {
    "paper scheme, pinned junction": {"scheme": "paper", "junction": "pinned"},
    "paper scheme, one-sided tip": {"scheme": "paper", "tip": "one-sided"},
    "paper scheme, remeshed tip": {"scheme": "paper", "tip": "remesh"},
    # as printed, the sliding law moves the junction far in (about 56 % of the shank face unloaded
    # at case 3's fastest shot, a depth a third beyond the rigid one): the loaded junction closes it
    "paper scheme, sliding law, loaded junction": {
        "scheme": "paper",
        "law": "sliding",
        "junction": "loaded",
    },
    "default scheme, sliding law": {"scheme": "godunov", "law": "sliding"},
    "rigid, crater": {"abrasion": False, "crater": True},
    "paper scheme, crater": {"scheme": "paper", "crater": True},
    "default scheme, crater": {"scheme": "godunov", "crater": True},
}
#: Striking velocity in m/s above which a shot counts as fast (a chosen criterion).
FAST = 900.0
#: A is refitted on the shots at or below this striking velocity in m/s (a chosen criterion).
FIT_MAX_VELOCITY = 830.0
#: The two forcings of the verdict: the paper's A, and A refitted on the slow shots.
FORCINGS = ("paper A", f"A refit on Vs <= {FIT_MAX_VELOCITY:.0f} m/s")
#: Subsets of shots the errors are averaged over.
SUBSETS = ("all shots", "unflagged shots", f"Vs > {FAST:.0f} m/s")
#: Bounds of the refitted A, as factors of the paper's A.
_A_BOUNDS = (0.3, 3.0)


def predict(model, projectile, target, velocities_m_s, forcing) -> pd.DataFrame:
    """Tip depths (m) of one model (an entry of :data:`MODELS`) and ``valid``, per velocity."""
    v = np.atleast_1d(np.asarray(velocities_m_s, dtype=float))
    if model is None:
        depth = np.atleast_1d(forrestal_depth(projectile, target, v, forcing=forcing))
        return pd.DataFrame({"tip_depth_m": depth, "valid": np.ones(v.size, dtype=bool)})
    runs = sweep(projectile, target, v, forcing=forcing, **model)
    return runs[["tip_depth_m", "valid"]]


def fit_A(model, projectile, target, velocities_m_s, depths_m, forcing) -> float:
    """The forcing constant A in Pa (Eq. (17)) that fits the model to the measured depths: least
    squares of predicted/measured - 1 of the valid runs, log A within :data:`_A_BOUNDS` times
    ``forcing.A`` (bounded Brent), B and C kept."""
    v = np.asarray(velocities_m_s, dtype=float)
    depth = np.asarray(depths_m, dtype=float)
    if v.size == 0 or v.shape != depth.shape:
        raise ValueError(
            f"velocities_m_s and depths_m must be non-empty and of equal length, got "
            f"{v.size} and {depth.size}"
        )

    def cost(log_a):
        trial = Forcing(A=float(np.exp(log_a)), B=forcing.B, C=forcing.C)
        pred = predict(model, projectile, target, v, trial)
        ok = pred["valid"].to_numpy()
        residual = pred["tip_depth_m"].to_numpy()[ok] / depth[ok] - 1.0
        return float(np.sum(residual**2)) if ok.any() else np.inf

    lo, hi = (np.log(forcing.A * f) for f in _A_BOUNDS)
    best = minimize_scalar(cost, bounds=(lo, hi), method="bounded", options={"xatol": 1e-4})
    return float(np.exp(best.x))


def verdict(case_numbers=(3, 5), models: dict | None = None) -> pd.DataFrame:
    """Errors 100 (predicted/measured - 1) of each model's tip depth (default numerics) against
    the paper's cases, ``models`` default :data:`MODELS` and :data:`VARIANTS`: one row per case,
    forcing (:data:`FORCINGS`), model and subset (:data:`SUBSETS`), with ``n`` valid runs."""
    models = {**MODELS, **VARIANTS} if models is None else models
    summary = []
    for number in case_numbers:
        c = case(number)
        shots = c.shots().sort_values("striking_velocity_m_s")
        v = shots["striking_velocity_m_s"].to_numpy(float)
        depth = shots["depth_m"].to_numpy(float)
        slow = v <= FIT_MAX_VELOCITY
        masks = (np.ones(v.size, bool), ~depth_flagged(shots).to_numpy(), v > FAST)
        subsets = dict(zip(SUBSETS, masks))
        for label, model in models.items():
            refit = fit_A(model, c.projectile, c.target, v[slow], depth[slow], c.forcing)
            for forcing_label, a in zip(FORCINGS, (c.forcing.A, refit)):
                forcing = Forcing(A=a, B=c.forcing.B, C=c.forcing.C)
                pred = predict(model, c.projectile, c.target, v, forcing)
                valid, tip = (pred[k].to_numpy() for k in ("valid", "tip_depth_m"))
                err = pd.Series(np.where(valid, 100.0 * (tip / depth - 1.0), np.nan))
                keys = {"case": number, "forcing": forcing_label, "model": label, "A_Pa": a}
                for subset, mask in subsets.items():
                    e = err[mask]
                    row = {"subset": subset, "n_invalid": int((mask & ~valid).sum())}
                    row |= {"n": int(e.notna().sum()), "mean_abs_err_pct": float(e.abs().mean())}
                    summary.append(keys | row | {"bias_pct": float(e.mean())})
    return pd.DataFrame(summary)


def table(summary: pd.DataFrame, forcing: str = FORCINGS[0]) -> pd.DataFrame:
    """The verdict as strings, one row per model, one column "case N: <subset> (shots)" per case
    and subset (none for a subset with all of the case's shots): "mean |error| / bias" in
    percent, and "(2 of 3)" shots left where runs were invalid."""
    sel = summary[summary["forcing"] == forcing]
    columns, every = {}, {}
    for (number, subset), g in sel.groupby(["case", "subset"], sort=False):
        shots = int((g["n"] + g["n_invalid"]).max())
        if every.setdefault(number, shots) == shots and subset != SUBSETS[0]:
            continue  # the subsets come in the order of SUBSETS: the first is all shots
        cells = {}
        for r in g.itertuples():
            cell = f"{r.mean_abs_err_pct:.1f} / {r.bias_pct:+.1f}" if r.n else "no valid run"
            cells[r.model] = cell + (f" ({r.n} of {shots})" if r.n_invalid else "")
        label = subset.replace(" shots", "").replace("Vs > ", "> ")
        columns[f"case {number}: {label} ({shots})"] = cells
    return pd.DataFrame(columns)
