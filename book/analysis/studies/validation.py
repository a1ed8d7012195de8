"""Predictive validation on every shot of ``data/shots.csv`` with the paper's recipe.

:func:`predict_shots` predicts the depth of every shot with the paper's own recipe (forcing
:meth:`replicate.Forcing.forrestal`: A = S f_c, B = 0, C = rho_t, mu = 0, Eq. (17); the shot's
own projectile), without abrasion, with abrasion (Eqs. (2)-(7), (13)) at Moh 3 and Moh 7 (the
band where the aggregate is unknown; the value where it is known), and with Forrestal's closed
form; :func:`error_summary`, :func:`set_table` and :func:`shot_table` condense the errors.

A measured depth is where the nose tip ended up, so the procedure's predictions are tip depths
(:attr:`replicate.Result.tip_depth`); a run that is not valid (:attr:`replicate.Result.valid`)
gives no prediction (NaN) and is counted in ``invalid_runs``. SI units (m, kg, s, Pa); mass
losses are fractions, errors in percent.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from analysis.headline import valid_tip_depth

from replicate import data
from replicate.adapters import (
    DEPTH_FLAGS,
    PROJECTILE_KEYS,
    TARGET_KEYS,
    shot_projectile,
    shot_target,
)
from replicate.cases import case
from replicate.closed_form import forrestal_depth
from replicate.forcing import Forcing
from replicate.geometry import Projectile
from replicate.procedure import Numerics, sweep

__all__ = [
    "DEPTH_FLAGS",
    "FLAG_CODES",
    "MODELS",
    "MOH_BAND",
    "SERIES",
    "error_summary",
    "flag_codes",
    "known_mohs",
    "predict_shots",
    "set_table",
    "shot_table",
    "velocity_curves",
]

#: Bounds of the Mohs hardness band used where a shot's aggregate is not known: limestone (3,
#: the paper's case 5) to quartz (7, case 3).
MOH_BAND = (3.0, 7.0)

#: The five test series (``reference_key`` of ``data/shots.csv``) and their display labels.
SERIES = {
    "forrestal1994": "Forrestal 1994 (13 kg)",
    "forrestal1996": "Forrestal 1996",
    "forrestal2003": "credited 2003 (0.9 kg)",
    "frew1998": "Frew 1998 (58.7 MPa)",
    "frew2006": "Frew 2006 (13 kg)",
}

#: One-letter codes of the caveat flags of ``data/shots.csv`` (see ``data/datapackage.json``).
FLAG_CODES = {
    "secondary_source": "s",
    "concrete_labelled_grout": "g",
    "generic_4340_strength": "y",
    "aermet_steel": "a",
    "credited_2006_probably_frew1998": "c",
    "strength_differs_from_paper": "f",
    "provenance_unresolved": "p",
    "quoted_forrestal1994_shot14": "q",
    "suspicious": "X",
    "depth_saturation": "T",
}

#: Flags that question the measured depth itself; rows carrying one are marked "*".

# --------------------------------------------------------------------------------------------
# 1. predictive validation


def flag_codes(flags) -> str:
    """Compact code string of a ';'-separated flags value (e.g. ``"sgy"``); '' for none.

    Raises ``ValueError`` for a flag outside :data:`FLAG_CODES`.
    """
    if flags is None or (isinstance(flags, float) and math.isnan(flags)) or flags is pd.NA:
        return ""
    out = []
    for flag in str(flags).split(";"):
        if flag:
            if flag not in FLAG_CODES:
                raise ValueError(f"unknown flag {flag!r}; known: {', '.join(FLAG_CODES)}")
            out.append(FLAG_CODES[flag])
    return "".join(out)


def known_mohs(shots: pd.DataFrame) -> pd.DataFrame:
    """Aggregate Mohs hardness of every shot where the paper states it, and where it comes from.

    The paper gives Moh 7 (quartz) for case 3 and Moh 3 (limestone) for case 5
    (:func:`replicate.cases.case`). A shot of a paper case gets its case's value; a shot of the
    same article into the same concrete (same density and strength as the case's shots, e.g. the
    1.62 kg and AerMet rods of Frew et al. 1998) gets it too ("same concrete as case N"); all
    other shots get NaN ("unknown").

    Returns
    -------
    pandas.DataFrame
        Index of ``shots``; columns ``mohs`` (float, NaN if unknown) and ``mohs_source`` (str).
    """
    out = pd.DataFrame({"mohs": np.nan, "mohs_source": "unknown"}, index=shots.index)
    for number in (3, 5):
        c = case(number)
        own = shots["paper_case"].eq(number).fillna(False).astype(bool)
        if not own.any():
            continue
        ref = shots.loc[own, ["reference_key"] + TARGET_KEYS].drop_duplicates()
        for _, r in ref.iterrows():
            same = (
                (shots["reference_key"] == r["reference_key"])
                & np.isclose(shots["target_density_kg_m3"], r["target_density_kg_m3"])
                & np.isclose(shots["target_strength_Pa"], r["target_strength_Pa"])
                & ~own
            )
            out.loc[same, "mohs"] = c.target.mohs
            out.loc[same, "mohs_source"] = f"same concrete as case {number}"
        out.loc[own, "mohs"] = c.target.mohs
        out.loc[own, "mohs_source"] = f"case {number}"
    return out


#: Model tags of :func:`predict_shots` (column ``depth_<tag>_m``) and their display names.
MODELS = {
    "rigid": "procedure, rigid (no abrasion)",
    "known": "procedure, abrasion, known Moh",
    "paper_scheme": "paper scheme, abrasion, known Moh",
    "moh3": "procedure, abrasion, Moh 3",
    "moh7": "procedure, abrasion, Moh 7",
    "band": "procedure, abrasion, Moh 3-7 band",
    "forrestal": "Forrestal closed form",
}


def _needed_over_recipe(projectile: Projectile, forcing: Forcing, v: np.ndarray, depth: np.ndarray):
    """A the rigid procedure (B = 0, mu = 0) needs to reach the measured depth, over the recipe's A.

    Inverts P = m / (2 pi a^2 C N) ln(1 + N C Vs^2 / A) (:func:`replicate.rigid_depth`).
    """
    m, a, n, c = projectile.mass, projectile.radius, projectile.nose_factor, forcing.C
    needed = n * c * v**2 / np.expm1(2 * np.pi * a**2 * c * n * depth / m)
    return needed / forcing.A


def predict_shots(
    shots: pd.DataFrame | None = None,
    *,
    paper_scheme: bool = True,
    numerics: Numerics | None = None,
) -> pd.DataFrame:
    """Predict the depth of every shot with the paper's recipe; one row per shot, none dropped.

    For each shot: forcing :meth:`~replicate.Forcing.forrestal` of its target (A = S f_c, B = 0,
    C = rho_t; Eq. (17)), mu = 0, its own projectile; shots with identical projectile and target
    are run together with :func:`replicate.sweep` (default scheme). The procedure's predictions
    are tip depths in m (sweep's ``tip_depth_m``; NaN for a run that is not valid, counted in
    ``invalid_runs``):

    ``depth_rigid_m``
        Procedure without abrasion (equals :func:`replicate.rigid_depth`).
    ``depth_moh3_m``, ``depth_moh7_m``, ``mass_loss_moh3``, ``mass_loss_moh7``
        Procedure with abrasion (Eqs. (2)-(7), p = 0.0162, q = 0.805) at the ends of
        :data:`MOH_BAND`; ``band_low_m`` / ``band_high_m`` are their minimum / maximum.
    ``depth_known_m``, ``mass_loss_known``
        With abrasion at the known Moh (:func:`known_mohs`), NaN where it is unknown.
    ``depth_paper_scheme_m``
        Known Moh with ``scheme="paper"`` (the paper's node contour), if ``paper_scheme``.
    ``depth_forrestal_m``
        Forrestal's closed form (:func:`replicate.forrestal_depth`), crater included.

    Errors ``err_<model>_pct`` are 100 (predicted - measured) / measured; ``err_band_pct`` is
    the error of the nearest end of the Moh band (0 if the measured depth lies inside, which
    ``in_band`` tells). ``A_needed_over_recipe`` is the A the rigid procedure would need to hit
    the measured depth, divided by the recipe's S f_c (> 1: the target resisted more than the
    recipe says). ``mark`` is "*" for shots whose measured depth
    is flagged (:data:`DEPTH_FLAGS`), ``flag_codes`` lists every flag (:data:`FLAG_CODES`).
    ``model_input`` is "ok" or the reason why no projectile could be built (then the predictions
    are NaN; the row stays).

    Parameters
    ----------
    shots : DataFrame, optional
        Rows of ``data.load("shots")``; default all of them.
    paper_scheme : bool
        Also run the paper's scheme at the known Moh (slower; only the shots with a known Moh).
    numerics : Numerics, optional
        Passed to the solver.
    """
    shots = data.load("shots") if shots is None else shots
    shots = shots.reset_index(drop=True)
    moh = known_mohs(shots)
    out = pd.DataFrame(
        {
            "shot_id": shots["shot_id"],
            "series": shots["reference_key"].map(SERIES),
            "reference_key": shots["reference_key"],
            "set": shots["set"],
            "paper_case": shots["paper_case"],
            "flags": shots["flags"].fillna(""),
            "flag_codes": shots["flags"].map(flag_codes),
            "mark": [
                ("*" if any(f in str(fl).split(";") for f in DEPTH_FLAGS) else "")
                for fl in shots["flags"].fillna("")
            ],
            "projectile_mass_kg": shots["projectile_mass_kg"].astype(float),
            "striking_velocity_m_s": shots["striking_velocity_m_s"].astype(float),
            "depth_m": shots["depth_m"].astype(float),
            "mohs": moh["mohs"],
            "mohs_source": moh["mohs_source"],
            "model_input": "ok",
        }
    )
    cols = [
        "depth_rigid_m",
        "depth_moh3_m",
        "depth_moh7_m",
        "mass_loss_moh3",
        "mass_loss_moh7",
        "depth_known_m",
        "mass_loss_known",
        "depth_paper_scheme_m",
        "depth_forrestal_m",
        "A_needed_over_recipe",
    ]
    for c in cols:
        out[c] = np.nan
    out["invalid_runs"] = 0

    def tip(res, index):
        """Tip depths of a sweep, NaN for invalid runs (counted per shot)."""
        out.loc[index, "invalid_runs"] += (~res["valid"]).to_numpy().astype(int)
        return valid_tip_depth(res).to_numpy()

    ok = np.ones(len(shots), dtype=bool)
    for i, row in shots.iterrows():
        try:
            shot_projectile(row)
            shot_target(row)
        except ValueError as exc:
            out.loc[i, "model_input"] = str(exc)
            ok[i] = False
    keys = PROJECTILE_KEYS + TARGET_KEYS
    for _, group in shots[ok].groupby(keys, sort=True):
        idx = group.index.to_numpy()
        first = group.iloc[0]
        proj = shot_projectile(first)
        targ = shot_target(first)
        forcing = Forcing.forrestal(targ)
        v = group["striking_velocity_m_s"].to_numpy(float)
        kw = {"forcing": forcing, "numerics": numerics}
        out.loc[idx, "depth_rigid_m"] = tip(sweep(proj, targ, v, abrasion=False, **kw), idx)
        for m in MOH_BAND:
            res = sweep(proj, shot_target(first, m), v, **kw)
            out.loc[idx, f"depth_moh{m:.0f}_m"] = tip(res, idx)
            out.loc[idx, f"mass_loss_moh{m:.0f}"] = res["mass_loss"].to_numpy()
        out.loc[idx, "depth_forrestal_m"] = np.atleast_1d(forrestal_depth(proj, targ, v))
        out.loc[idx, "A_needed_over_recipe"] = _needed_over_recipe(
            proj, forcing, v, group["depth_m"].to_numpy(float)
        )
        known = moh.loc[idx, "mohs"].dropna()
        for m, sub in known.groupby(known):
            sidx = sub.index.to_numpy()
            if m in MOH_BAND:
                tag = f"moh{m:.0f}"
                out.loc[sidx, "depth_known_m"] = out.loc[sidx, f"depth_{tag}_m"]
                out.loc[sidx, "mass_loss_known"] = out.loc[sidx, f"mass_loss_{tag}"]
            else:
                res = sweep(
                    proj, shot_target(first, m), out.loc[sidx, "striking_velocity_m_s"], **kw
                )
                out.loc[sidx, "depth_known_m"] = tip(res, sidx)
                out.loc[sidx, "mass_loss_known"] = res["mass_loss"].to_numpy()
            if paper_scheme:
                res = sweep(
                    proj,
                    shot_target(first, m),
                    out.loc[sidx, "striking_velocity_m_s"],
                    scheme="paper",
                    **kw,
                )
                out.loc[sidx, "depth_paper_scheme_m"] = tip(res, sidx)
    out["band_low_m"] = out[["depth_moh3_m", "depth_moh7_m"]].min(axis=1, skipna=False)
    out["band_high_m"] = out[["depth_moh3_m", "depth_moh7_m"]].max(axis=1, skipna=False)
    out["in_band"] = (out["depth_m"] >= out["band_low_m"]) & (out["depth_m"] <= out["band_high_m"])
    for model in MODELS:
        if model != "band":
            out[f"err_{model}_pct"] = 100.0 * (out[f"depth_{model}_m"] / out["depth_m"] - 1.0)
    nearest = out["depth_m"].clip(lower=out["band_low_m"], upper=out["band_high_m"])
    out["err_band_pct"] = (100.0 * (nearest / out["depth_m"] - 1.0)).where(
        out["band_low_m"].notna()
    )
    return out


def error_summary(
    pred: pd.DataFrame, by: str = "series", models=None, heavy_kg: float | None = 5.0
) -> pd.DataFrame:
    """Error statistics of :func:`predict_shots` per group and model (long format).

    Parameters
    ----------
    pred : DataFrame
        Output of :func:`predict_shots`.
    by : str
        Grouping column (``"series"``, ``"set"``, ...); a group "all" follows, covering every shot.
    heavy_kg : float or None
        If given, a last group "all below <heavy_kg> kg" covers the shots with projectiles
        lighter than ``heavy_kg`` (kg); the default leaves out the 13-kg shots.
    models : sequence of str, optional
        Tags of :data:`MODELS`; default all.

    Returns
    -------
    pandas.DataFrame
        Columns ``group``, ``model``, ``n`` (shots with a prediction), ``mean_abs_err_pct``,
        ``max_abs_err_pct``, ``bias_pct`` (mean signed error), ``in_band`` (number of shots whose
        measured depth lies in the Moh 3-7 band, for the band model only; else NaN). Rows with
        n = 0 are left out. The band model's error is the distance from the measured depth to the
        nearest end of the band (0 inside).
    """
    models = list(MODELS) if models is None else list(models)
    rows = []
    groups = [(str(g), sub) for g, sub in pred.groupby(by, sort=False)] + [("all", pred)]
    if heavy_kg is not None:
        light = pred[pred["projectile_mass_kg"] < heavy_kg]
        groups.append((f"all below {heavy_kg:g} kg", light))
    for g, sub in groups:
        for model in models:
            err = sub[f"err_{model}_pct"].dropna()
            if err.empty:
                continue
            band = float(sub.loc[err.index, "in_band"].sum()) if model == "band" else np.nan
            rows.append(
                {
                    "group": g,
                    "model": MODELS[model],
                    "n": int(err.size),
                    "mean_abs_err_pct": float(err.abs().mean()),
                    "max_abs_err_pct": float(err.abs().max()),
                    "bias_pct": float(err.mean()),
                    "in_band": band,
                }
            )
    return pd.DataFrame(rows)


def set_table(pred: pd.DataFrame) -> pd.DataFrame:
    """One row per ``set`` of :func:`predict_shots`: where and by how much each model misses.

    Returns
    -------
    pandas.DataFrame
        Columns ``set``, ``series``, ``n``, ``v_min_m_s``, ``v_max_m_s``, ``mohs_source``,
        ``bias_rigid_pct``, ``bias_moh3_pct``, ``bias_moh7_pct``, ``n_in_band``,
        ``bias_forrestal_pct``, ``mass_loss_moh7_max`` (largest predicted mass loss at Moh 7),
        ``A_needed_over_recipe`` (median over the set).
    """
    rows = []
    for name, sub in pred.groupby("set", sort=False):
        rows.append(
            {
                "set": name,
                "series": sub["series"].iloc[0],
                "n": len(sub),
                "v_min_m_s": sub["striking_velocity_m_s"].min(),
                "v_max_m_s": sub["striking_velocity_m_s"].max(),
                "mohs_source": sub["mohs_source"].iloc[0],
                "bias_rigid_pct": sub["err_rigid_pct"].mean(),
                "bias_moh3_pct": sub["err_moh3_pct"].mean(),
                "bias_moh7_pct": sub["err_moh7_pct"].mean(),
                "n_in_band": int(sub["in_band"].sum()),
                "bias_forrestal_pct": sub["err_forrestal_pct"].mean(),
                "mass_loss_moh7_max": sub["mass_loss_moh7"].max(),
                "A_needed_over_recipe": sub["A_needed_over_recipe"].median(),
            }
        )
    return pd.DataFrame(rows)


def shot_table(pred: pd.DataFrame) -> pd.DataFrame:
    """The per-shot table of :func:`predict_shots` as display strings (depths in mm, errors in %).

    Columns: ``shot``, ``set``, ``Vs m/s``, ``measured mm``, ``rigid mm``, ``abrasion mm`` (at
    the known Moh, or the Moh 3-7 band "low-high"), ``paper sch. mm``, ``Forrestal mm``,
    ``err rigid %``, ``err abr. %`` (known Moh, or distance to the band, "in band" if inside),
    ``err Forr. %``,
    ``Moh`` (3, 7 or "3-7"), ``flags`` (:data:`FLAG_CODES`), ``*`` (measured depth flagged).
    Missing values print as "n/a".
    """

    def mm(x):
        return "n/a" if pd.isna(x) else f"{1e3 * x:.0f}"

    def pct(x):
        return "n/a" if pd.isna(x) else f"{x:+.1f}"

    rows = []
    for _, r in pred.iterrows():
        known = not pd.isna(r["mohs"])
        rows.append(
            {
                "shot": r["shot_id"],
                "set": r["set"],
                "Vs m/s": f"{r['striking_velocity_m_s']:.0f}",
                "measured mm": mm(r["depth_m"]),
                "rigid mm": mm(r["depth_rigid_m"]),
                "abrasion mm": (
                    mm(r["depth_known_m"])
                    if known
                    else f"{mm(r['band_low_m'])}-{mm(r['band_high_m'])}"
                ),
                "paper sch. mm": mm(r["depth_paper_scheme_m"]),
                "Forrestal mm": mm(r["depth_forrestal_m"]),
                "err rigid %": pct(r["err_rigid_pct"]),
                "err abr. %": (
                    pct(r["err_known_pct"])
                    if known
                    else "in band"
                    if r["in_band"]
                    else pct(r["err_band_pct"])
                ),
                "err Forr. %": pct(r["err_forrestal_pct"]),
                "Moh": f"{r['mohs']:.0f}" if known else "3-7",
                "flags": r["flag_codes"],
                "*": r["mark"],
            }
        )
    return pd.DataFrame(rows)


def velocity_curves(
    set_name: str, velocities_m_s, *, paper_scheme: bool = True, numerics: Numerics | None = None
) -> pd.DataFrame:
    """Depth against striking velocity for the projectile and target of one ``set`` of shots.

    Uses the set's first shot's projectile and target (its sets share them up to the quoted
    mass), the recipe's forcing, mu = 0; models rigid, abrasion at Moh 3 and 7, the known Moh
    with the paper's scheme (if known and ``paper_scheme``) and Forrestal's closed form.

    Returns
    -------
    pandas.DataFrame
        Columns ``set``, ``model``, ``mohs`` (NaN for rigid/closed form), ``striking_velocity_m_s``,
        ``depth_m`` (the tip depth of the procedure, NaN for an invalid run; Forrestal's depth),
        ``mass_loss``.
    """
    shots = data.load("shots")
    sub = shots[shots["set"] == set_name]
    if sub.empty:
        raise ValueError(f"set {set_name!r} is not in data/shots.csv")
    row = sub.iloc[0]
    moh = known_mohs(shots).loc[sub.index[0], "mohs"]
    proj, targ = shot_projectile(row), shot_target(row)
    forcing = Forcing.forrestal(targ)
    v = np.asarray(velocities_m_s, dtype=float)
    frames = []

    def add(model, m, depth, ml):
        frames.append(
            pd.DataFrame(
                {
                    "set": set_name,
                    "model": model,
                    "mohs": m,
                    "striking_velocity_m_s": v,
                    "depth_m": depth,
                    "mass_loss": ml,
                }
            )
        )

    r = sweep(proj, targ, v, forcing=forcing, abrasion=False, numerics=numerics)
    add(MODELS["rigid"], np.nan, valid_tip_depth(r), r["mass_loss"])
    for m in MOH_BAND:
        r = sweep(proj, shot_target(row, m), v, forcing=forcing, numerics=numerics)
        add(
            f"procedure, abrasion, Moh {m:.0f}",
            m,
            valid_tip_depth(r),
            r["mass_loss"],
        )
    if paper_scheme and not np.isnan(moh):
        r = sweep(
            proj, shot_target(row, moh), v, forcing=forcing, scheme="paper", numerics=numerics
        )
        add(
            f"paper scheme, abrasion, Moh {moh:.0f}",
            moh,
            valid_tip_depth(r),
            r["mass_loss"],
        )
    add(MODELS["forrestal"], np.nan, np.atleast_1d(forrestal_depth(proj, targ, v)), 0.0)
    return pd.concat(frames, ignore_index=True)
