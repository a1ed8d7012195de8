"""Predictive validation on every shot of ``data/shots.csv`` with the paper's recipe.

Forcing :meth:`replicate.Forcing.forrestal` (A = S f_c, B = 0, C = rho_t, Eq. (17)), mu = 0, the
shot's own projectile; without abrasion, with abrasion (Eqs. (2)-(7), (13)) at Moh 3 and Moh 7
(the band where the aggregate is unknown; the value where it is known), and Forrestal's closed
form. A measured depth is where the nose tip ended up, so the procedure's predictions are tip
depths; a run that is not valid gives none (NaN) and is counted in ``invalid_runs``. SI units
(m, kg, s, Pa); mass losses are fractions, errors in percent.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from analysis.headline import valid_tip_depth

from replicate import adapters, data
from replicate.adapters import TARGET_KEYS, shot_projectile, shot_target
from replicate.cases import case
from replicate.closed_form import forrestal_depth
from replicate.forcing import Forcing
from replicate.predict import MOH_BAND
from replicate.procedure import sweep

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

#: Model tags of :func:`predict_shots` (columns ``depth_<tag>_m``, ``err_<tag>_pct``), display names.
MODELS = {
    "rigid": "procedure, rigid (no abrasion)",
    "known": "procedure, abrasion, known Moh",
    "paper_scheme": "paper scheme, abrasion, known Moh",
    "moh3": "procedure, abrasion, Moh 3",
    "moh7": "procedure, abrasion, Moh 7",
    "band": "procedure, abrasion, Moh 3-7 band",
    "forrestal": "Forrestal closed form",
}

#: Sets drawn against velocity (:func:`velocity_curves`), with their velocity ranges in m/s.
CURVE_SETS = {
    "forrestal1996_62.8MPa_0.478kg": (300.0, 1150.0),
    "frew1998_58.7MPa_0.478kg": (300.0, 1250.0),
    "forrestal1996_51.0MPa_1.6kg": (300.0, 1250.0),
    "frew2006_23MPa_13kg": (100.0, 400.0),
}


def known_mohs(shots: pd.DataFrame) -> pd.DataFrame:
    """Aggregate Mohs hardness of every shot where the paper states it, and where it comes from.

    A shot of case 3 (Moh 7, quartz) or case 5 (Moh 3, limestone) gets its case's value; a shot
    of the same article into the same concrete (same density and strength, e.g. the 1.62 kg and
    AerMet rods of Frew et al. 1998) gets it too ("same concrete as case N"); all others NaN
    ("unknown"). Columns ``mohs``, ``mohs_source``; the index of ``shots``.
    """
    out = pd.DataFrame({"mohs": np.nan, "mohs_source": "unknown"}, index=shots.index)
    for number in (3, 5):
        mohs = case(number).target.mohs
        own = shots["paper_case"].eq(number).fillna(False).astype(bool)
        for _, r in shots.loc[own, ["reference_key"] + TARGET_KEYS].drop_duplicates().iterrows():
            same = np.isclose(shots[TARGET_KEYS], r[TARGET_KEYS].to_numpy(float)).all(axis=1)
            same &= (shots["reference_key"] == r["reference_key"]) & ~own
            out.loc[same, ["mohs", "mohs_source"]] = mohs, f"same concrete as case {number}"
        out.loc[own, ["mohs", "mohs_source"]] = mohs, f"case {number}"
    return out


def predict_shots(shots: pd.DataFrame | None = None, *, paper_scheme: bool = True) -> pd.DataFrame:
    """Predict the depth of every shot of ``shots`` (default all) with the paper's recipe.

    One row per shot, none dropped; shots with identical projectile and target run in one
    :func:`replicate.sweep` (default scheme). Depths in m, the procedure's are tip depths:
    ``depth_rigid_m`` without abrasion (equals :func:`replicate.rigid_depth`); ``depth_moh3_m``,
    ``depth_moh7_m``, ``mass_loss_moh3``, ``mass_loss_moh7`` with abrasion (p = 0.0162,
    q = 0.805) at the ends of :data:`replicate.predict.MOH_BAND`, ``band_low_m`` /
    ``band_high_m`` their minimum / maximum; ``depth_known_m``, ``mass_loss_known`` at the known
    Moh (:func:`known_mohs`), NaN where it is unknown; ``depth_paper_scheme_m`` the known Moh with
    ``scheme="paper"``, if ``paper_scheme`` (slower); ``depth_forrestal_m`` Forrestal's closed
    form (:func:`replicate.forrestal_depth`), crater included.

    ``err_<model>_pct`` is 100 (predicted - measured) / measured; ``err_band_pct`` that of the
    nearest end of the band (0 if the measured depth lies inside: ``in_band``).
    ``A_needed_over_recipe`` is the A with which the rigid procedure reaches the measured depth,
    over the recipe's S f_c (> 1: the target resisted more than the recipe says). ``mark`` is
    "*" for a flagged measured depth (:data:`replicate.adapters.DEPTH_FLAGS`), ``flag_codes``
    lists every flag (:data:`FLAG_CODES`); ``model_input`` is "ok" or why no projectile could be
    built (then the predictions are NaN).
    """
    shots = (data.load("shots") if shots is None else shots).reset_index(drop=True)
    keep = ["shot_id", "reference_key", "set", "paper_case", "projectile_mass_kg"]
    out = shots[keep + ["striking_velocity_m_s", "depth_m"]].join(known_mohs(shots))
    out["series"] = shots["reference_key"].map(SERIES)
    codes = shots["flags"].fillna("").str.split(";")
    out["flag_codes"] = codes.map(lambda flags: "".join(FLAG_CODES[f] for f in flags if f))
    out["mark"] = adapters.depth_flagged(shots).map({True: "*", False: ""})
    out["model_input"] = "ok"
    ml = ["mass_loss_moh3", "mass_loss_moh7", "mass_loss_known", "A_needed_over_recipe"]
    out[[f"depth_{m}_m" for m in MODELS if m != "band"] + ml] = np.nan
    out["invalid_runs"] = 0

    def record(index, tag, res):
        out.loc[index, f"depth_{tag}_m"] = valid_tip_depth(res).to_numpy()
        out.loc[index, "invalid_runs"] += (~res["valid"]).to_numpy().astype(int)
        if f"mass_loss_{tag}" in out:
            out.loc[index, f"mass_loss_{tag}"] = res["mass_loss"].to_numpy()

    for i, row in shots.iterrows():
        try:
            shot_projectile(row), shot_target(row)
        except ValueError as exc:
            out.loc[i, "model_input"] = str(exc)
    keys = adapters.PROJECTILE_KEYS + TARGET_KEYS
    for _, group in shots[out["model_input"] == "ok"].groupby(keys, sort=True):
        idx, first = group.index.to_numpy(), group.iloc[0]
        proj, targ = shot_projectile(first), shot_target(first)
        forcing = Forcing.forrestal(targ)
        v = group["striking_velocity_m_s"].to_numpy(float)
        record(idx, "rigid", sweep(proj, targ, v, forcing=forcing, abrasion=False))
        for m in MOH_BAND:
            record(idx, f"moh{m:.0f}", sweep(proj, shot_target(first, m), v, forcing=forcing))
        out.loc[idx, "depth_forrestal_m"] = forrestal_depth(proj, targ, v)
        # inverts P = m / (2 pi a^2 C N) ln(1 + N C Vs^2 / A) of replicate.rigid_depth for A
        n, c, depth = proj.nose_factor, forcing.C, group["depth_m"].to_numpy(float)
        needed = n * c * v**2 / np.expm1(2 * np.pi * proj.radius**2 * c * n * depth / proj.mass)
        out.loc[idx, "A_needed_over_recipe"] = needed / forcing.A
        known = out.loc[idx, "mohs"].dropna()
        for m, sub in known.groupby(known) if paper_scheme else ():
            vs = out.loc[sub.index, "striking_velocity_m_s"]
            res = sweep(proj, shot_target(first, m), vs, forcing=forcing, scheme="paper")
            record(sub.index.to_numpy(), "paper_scheme", res)
    # a known Moh is an end of the band (cases 3 and 5), else the column lookup fails
    for m in out["mohs"].dropna().unique():
        sel = out["mohs"] == m
        band = [f"depth_moh{m:.0f}_m", f"mass_loss_moh{m:.0f}"]
        out.loc[sel, ["depth_known_m", "mass_loss_known"]] = out.loc[sel, band].to_numpy()
    out["band_low_m"] = out[["depth_moh3_m", "depth_moh7_m"]].min(axis=1, skipna=False)
    out["band_high_m"] = out[["depth_moh3_m", "depth_moh7_m"]].max(axis=1, skipna=False)
    out["in_band"] = out["depth_m"].between(out["band_low_m"], out["band_high_m"])
    # the band's "depth" is its end nearest to the measured depth (the measured depth inside it)
    nearest = out["depth_m"].clip(lower=out["band_low_m"], upper=out["band_high_m"])
    out["depth_band_m"] = nearest.where(out["band_low_m"].notna())
    for model in MODELS:
        out[f"err_{model}_pct"] = 100.0 * (out[f"depth_{model}_m"] / out["depth_m"] - 1.0)
    return out.drop(columns="depth_band_m")


def error_summary(pred: pd.DataFrame, by="series", models=None, heavy_kg=5.0) -> pd.DataFrame:
    """Error statistics of :func:`predict_shots` per group of ``by`` and model (long format).

    Groups: each value of ``by``, then "all", then (if ``heavy_kg``) "all below <heavy_kg> kg",
    the shots with projectiles lighter than ``heavy_kg`` kg. ``models``: tags of :data:`MODELS`
    (default all). Columns ``group``, ``model``, ``n`` (shots with a prediction; groups with none
    are left out), ``mean_abs_err_pct``, ``max_abs_err_pct``, ``bias_pct`` (mean signed error),
    ``in_band`` (shots whose measured depth lies in the Moh 3-7 band, band model only, else NaN).
    """
    groups = [(str(g), sub) for g, sub in pred.groupby(by, sort=False)] + [("all", pred)]
    if heavy_kg is not None:
        groups.append((f"all below {heavy_kg:g} kg", pred[pred["projectile_mass_kg"] < heavy_kg]))
    rows = []
    for g, sub in groups:
        for model in MODELS if models is None else models:
            err = sub[f"err_{model}_pct"].dropna()
            if not err.empty:
                band = float(sub.loc[err.index, "in_band"].sum()) if model == "band" else np.nan
                row = {"group": g, "model": MODELS[model], "n": int(err.size)}
                row |= {"mean_abs_err_pct": float(err.abs().mean())}
                row |= {"max_abs_err_pct": float(err.abs().max()), "bias_pct": float(err.mean())}
                rows.append(row | {"in_band": band})
    return pd.DataFrame(rows)


def set_table(pred: pd.DataFrame) -> pd.DataFrame:
    """One row per ``set`` of :func:`predict_shots`: where and by how much each model misses.

    ``bias_<model>_pct`` are mean errors, ``mass_loss_moh7_max`` the largest predicted mass loss
    at Moh 7, ``A_needed_over_recipe`` the median over the set.
    """
    rows = []
    for name, sub in pred.groupby("set", sort=False):
        v = sub["striking_velocity_m_s"]
        rows.append(
            {"set": name, "series": sub["series"].iloc[0], "n": len(sub), "v_min_m_s": v.min()}
            | {"v_max_m_s": v.max(), "mohs_source": sub["mohs_source"].iloc[0]}
            | {f"bias_{m}_pct": sub[f"err_{m}_pct"].mean() for m in ("rigid", "moh3", "moh7")}
            | {"n_in_band": int(sub["in_band"].sum())}
            | {"bias_forrestal_pct": sub["err_forrestal_pct"].mean()}
            | {"mass_loss_moh7_max": sub["mass_loss_moh7"].max()}
            | {"A_needed_over_recipe": sub["A_needed_over_recipe"].median()}
        )
    return pd.DataFrame(rows)


def shot_table(pred: pd.DataFrame) -> pd.DataFrame:
    """The per-shot table of :func:`predict_shots` as display strings (depths in mm, errors in %).

    ``abrasion mm`` is at the known Moh, or the Moh 3-7 band "low-high"; ``err abr. %`` its error,
    or the distance to the band ("in band" if inside); ``Moh`` 3, 7 or "3-7"; ``flags`` the codes
    of :data:`FLAG_CODES`, ``*`` a flagged measured depth. Missing values print as "n/a".
    """

    def fmt(col, spec="+.1f", scale=1.0):
        return pred[col].map(lambda x: "n/a" if pd.isna(x) else format(scale * x, spec))

    mm = {"spec": ".0f", "scale": 1e3}
    known = pred["mohs"].notna()
    band = fmt("err_band_pct").where(~pred["in_band"], "in band")
    return pd.DataFrame(
        {
            "shot": pred["shot_id"],
            "set": pred["set"],
            "Vs m/s": pred["striking_velocity_m_s"].map("{:.0f}".format),
            "measured mm": fmt("depth_m", **mm),
            "rigid mm": fmt("depth_rigid_m", **mm),
            "abrasion mm": fmt("depth_known_m", **mm).where(
                known, fmt("band_low_m", **mm) + "-" + fmt("band_high_m", **mm)
            ),
            "paper sch. mm": fmt("depth_paper_scheme_m", **mm),
            "Forrestal mm": fmt("depth_forrestal_m", **mm),
            "err rigid %": fmt("err_rigid_pct"),
            "err abr. %": fmt("err_known_pct").where(known, band),
            "err Forr. %": fmt("err_forrestal_pct"),
            "Moh": pred["mohs"].map(lambda x: "3-7" if pd.isna(x) else f"{x:.0f}"),
            "flags": pred["flag_codes"],
            "*": pred["mark"],
        }
    )


def velocity_curves(sets=None, points: int = 16) -> pd.DataFrame:
    """Depth against striking velocity for the projectile and target of each of a few sets.

    ``sets``: set name -> velocity range in m/s (default :data:`CURVE_SETS`), ``points``
    velocities each. The set's first shot's projectile and target (its shots share them up to
    the quoted mass), the recipe's forcing, mu = 0; models rigid, abrasion at Moh 3 and 7, the
    paper's scheme at the known Moh (if known) and Forrestal's closed form. Columns ``set``,
    ``model``, ``mohs`` (NaN for rigid and the closed form), ``striking_velocity_m_s``,
    ``depth_m`` (the procedure's tip depth, NaN for an invalid run), ``mass_loss``.
    """
    shots = data.load("shots")
    mohs = known_mohs(shots)["mohs"]
    frames = []
    for name, (v0, v1) in (CURVE_SETS if sets is None else sets).items():
        sub = shots[shots["set"] == name]
        if sub.empty:
            raise ValueError(f"set {name!r} is not in data/shots.csv")
        row, known, v = sub.iloc[0], mohs[sub.index[0]], np.linspace(v0, v1, points)
        proj, targ = shot_projectile(row), shot_target(row)
        kw = {"forcing": Forcing.forrestal(targ)}
        runs = [(MODELS["rigid"], np.nan, sweep(proj, targ, v, abrasion=False, **kw))]
        for m in MOH_BAND:
            runs.append((MODELS[f"moh{m:.0f}"], m, sweep(proj, shot_target(row, m), v, **kw)))
        if not np.isnan(known):
            res = sweep(proj, shot_target(row, known), v, scheme="paper", **kw)
            runs.append((f"paper scheme, abrasion, Moh {known:.0f}", known, res))
        runs = [(model, m, valid_tip_depth(r), r["mass_loss"]) for model, m, r in runs]
        runs.append((MODELS["forrestal"], np.nan, forrestal_depth(proj, targ, v), 0.0))
        for model, m, depth, ml in runs:
            labels = {"set": name, "model": model, "mohs": m, "striking_velocity_m_s": v}
            frames.append(pd.DataFrame(labels | {"depth_m": depth, "mass_loss": ml}))
    return pd.concat(frames, ignore_index=True)
