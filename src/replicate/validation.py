"""Beyond the paper: predictive validation on every shot, peer mass-loss laws, friction, sensitivity.

Four studies on the same solver (:func:`replicate.simulate` / :func:`replicate.sweep`):

1. :func:`predict_shots` predicts the depth of every shot of ``data/shots.csv`` with the paper's
   own recipe (forcing :meth:`replicate.Forcing.forrestal`: A = S f_c, B = 0, C = rho_t, mu = 0,
   Eq. (17); the shot's own projectile), without abrasion, with abrasion (Eqs. (2)-(7), (13)) at
   Moh 3 and Moh 7 (the band where the aggregate is unknown; the value where it is known), and
   with Forrestal's closed form; :func:`error_summary` condenses the errors per group.
2. :func:`peer_mass_loss` and :func:`equal_mass_loss_noses` run Silling and Forrestal's Eq. (1),
   distributed over the nose like Eq. (2) (q = 1, p = c0 Y_p / (Moh rho_t), :func:`eq1_p`),
   against Eq. (2) itself.
3. :func:`friction_study` varies the friction coefficient mu of Eqs. (5), (7), (13), (19).
4. :func:`elasticities` gives d ln y / d ln x of depth and mass loss at one velocity.

Everything is SI (m, kg, s, Pa); mass losses are fractions, errors are in percent.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from . import data
from .cases import case
from .closed_form import forrestal_depth
from .forcing import Forcing
from .geometry import Projectile
from .laws import P_PAPER, Q_PAPER, hardness_group, mass_loss_exact
from .procedure import Numerics, simulate, sweep
from .target import Target

__all__ = [
    "FLAG_CODES", "MOH_BAND", "SERIES", "SENSITIVITY_INPUTS", "elasticities", "eq1_p",
    "equal_mass_loss_noses", "equal_mass_loss_velocity", "error_summary", "flag_codes",
    "friction_study", "known_mohs", "law_crossing_velocity", "mass_loss_elasticity_exact",
    "peer_mass_loss", "predict_shots", "set_table", "shot_projectile", "shot_table",
    "shot_target", "velocity_curves", "MODELS", "DEPTH_FLAGS", "base_inputs",
    "friction_convergence",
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
DEPTH_FLAGS = ("suspicious", "depth_saturation")

_PROJECTILE_KEYS = ["projectile_mass_kg", "projectile_diameter_m", "projectile_length_m", "crh",
                    "projectile_density_kg_m3", "projectile_yield_strength_Pa"]
_TARGET_KEYS = ["target_density_kg_m3", "target_strength_Pa"]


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


def shot_projectile(row) -> Projectile:
    """The :class:`~replicate.Projectile` of one shot (a row of ``data.load("shots")``).

    Raises ``ValueError`` (from :class:`~replicate.Projectile`) if the length is missing, shorter
    than the nose, or the mass is not larger than the solid nose of the given density.
    """
    values = {k: row[k] for k in _PROJECTILE_KEYS}
    for k, v in values.items():
        if v is None or v is pd.NA or (isinstance(v, float) and math.isnan(v)):
            raise ValueError(f"{k} is missing")
    return Projectile(mass=float(values["projectile_mass_kg"]),
                      diameter=float(values["projectile_diameter_m"]),
                      length=float(values["projectile_length_m"]), crh=float(values["crh"]),
                      density=float(values["projectile_density_kg_m3"]),
                      yield_strength=float(values["projectile_yield_strength_Pa"]))


def shot_target(row, mohs: float | None = None) -> Target:
    """The :class:`~replicate.Target` of one shot with aggregate Mohs hardness ``mohs``."""
    return Target(density=float(row["target_density_kg_m3"]),
                  strength=float(row["target_strength_Pa"]), mohs=mohs)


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
        ref = shots.loc[own, ["reference_key"] + _TARGET_KEYS].drop_duplicates()
        for _, r in ref.iterrows():
            same = ((shots["reference_key"] == r["reference_key"])
                    & np.isclose(shots["target_density_kg_m3"], r["target_density_kg_m3"])
                    & np.isclose(shots["target_strength_Pa"], r["target_strength_Pa"]) & ~own)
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


def predict_shots(shots: pd.DataFrame | None = None, *, paper_scheme: bool = True,
                  numerics: Numerics | None = None) -> pd.DataFrame:
    """Predict the depth of every shot with the paper's recipe; one row per shot, none dropped.

    For each shot: forcing :meth:`~replicate.Forcing.forrestal` of its target (A = S f_c, B = 0,
    C = rho_t; Eq. (17)), mu = 0, its own projectile; shots with identical projectile and target
    are run together with :func:`replicate.sweep` (default scheme). Predictions:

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
    out = pd.DataFrame({
        "shot_id": shots["shot_id"], "series": shots["reference_key"].map(SERIES),
        "reference_key": shots["reference_key"], "set": shots["set"],
        "paper_case": shots["paper_case"], "flags": shots["flags"].fillna(""),
        "flag_codes": shots["flags"].map(flag_codes),
        "mark": [("*" if any(f in str(fl).split(";") for f in DEPTH_FLAGS) else "")
                 for fl in shots["flags"].fillna("")],
        "projectile_mass_kg": shots["projectile_mass_kg"].astype(float),
        "striking_velocity_m_s": shots["striking_velocity_m_s"].astype(float),
        "depth_m": shots["depth_m"].astype(float),
        "mohs": moh["mohs"], "mohs_source": moh["mohs_source"], "model_input": "ok",
    })
    cols = ["depth_rigid_m", "depth_moh3_m", "depth_moh7_m", "mass_loss_moh3", "mass_loss_moh7",
            "depth_known_m", "mass_loss_known", "depth_paper_scheme_m", "depth_forrestal_m",
            "A_needed_over_recipe"]
    for c in cols:
        out[c] = np.nan
    ok = np.ones(len(shots), dtype=bool)
    for i, row in shots.iterrows():
        try:
            shot_projectile(row)
            shot_target(row)
        except ValueError as exc:
            out.loc[i, "model_input"] = str(exc)
            ok[i] = False
    keys = _PROJECTILE_KEYS + _TARGET_KEYS
    for _, group in shots[ok].groupby(keys, sort=True):
        idx = group.index.to_numpy()
        first = group.iloc[0]
        proj = shot_projectile(first)
        targ = shot_target(first)
        forcing = Forcing.forrestal(targ)
        v = group["striking_velocity_m_s"].to_numpy(float)
        kw = dict(forcing=forcing, numerics=numerics)
        out.loc[idx, "depth_rigid_m"] = sweep(proj, targ, v, abrasion=False, **kw)["depth_m"].to_numpy()
        for m in MOH_BAND:
            res = sweep(proj, shot_target(first, m), v, **kw)
            out.loc[idx, f"depth_moh{m:.0f}_m"] = res["depth_m"].to_numpy()
            out.loc[idx, f"mass_loss_moh{m:.0f}"] = res["mass_loss"].to_numpy()
        out.loc[idx, "depth_forrestal_m"] = np.atleast_1d(forrestal_depth(proj, targ, v))
        out.loc[idx, "A_needed_over_recipe"] = _needed_over_recipe(
            proj, forcing, v, group["depth_m"].to_numpy(float))
        known = moh.loc[idx, "mohs"].dropna()
        for m, sub in known.groupby(known):
            sidx = sub.index.to_numpy()
            if m in MOH_BAND:
                tag = f"moh{m:.0f}"
                out.loc[sidx, "depth_known_m"] = out.loc[sidx, f"depth_{tag}_m"]
                out.loc[sidx, "mass_loss_known"] = out.loc[sidx, f"mass_loss_{tag}"]
            else:
                res = sweep(proj, shot_target(first, m), out.loc[sidx, "striking_velocity_m_s"], **kw)
                out.loc[sidx, "depth_known_m"] = res["depth_m"].to_numpy()
                out.loc[sidx, "mass_loss_known"] = res["mass_loss"].to_numpy()
            if paper_scheme:
                res = sweep(proj, shot_target(first, m), out.loc[sidx, "striking_velocity_m_s"],
                            scheme="paper", **kw)
                out.loc[sidx, "depth_paper_scheme_m"] = res["depth_m"].to_numpy()
    out["band_low_m"] = out[["depth_moh3_m", "depth_moh7_m"]].min(axis=1, skipna=False)
    out["band_high_m"] = out[["depth_moh3_m", "depth_moh7_m"]].max(axis=1, skipna=False)
    out["in_band"] = (out["depth_m"] >= out["band_low_m"]) & (out["depth_m"] <= out["band_high_m"])
    for model in MODELS:
        if model != "band":
            out[f"err_{model}_pct"] = 100.0 * (out[f"depth_{model}_m"] / out["depth_m"] - 1.0)
    nearest = out["depth_m"].clip(lower=out["band_low_m"], upper=out["band_high_m"])
    out["err_band_pct"] = (100.0 * (nearest / out["depth_m"] - 1.0)).where(out["band_low_m"].notna())
    return out


def error_summary(pred: pd.DataFrame, by: str = "series", models=None,
                  heavy_kg: float | None = 5.0) -> pd.DataFrame:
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
            rows.append(dict(group=g, model=MODELS[model], n=int(err.size),
                             mean_abs_err_pct=float(err.abs().mean()),
                             max_abs_err_pct=float(err.abs().max()),
                             bias_pct=float(err.mean()), in_band=band))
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
        rows.append(dict(
            set=name, series=sub["series"].iloc[0], n=len(sub),
            v_min_m_s=sub["striking_velocity_m_s"].min(), v_max_m_s=sub["striking_velocity_m_s"].max(),
            mohs_source=sub["mohs_source"].iloc[0],
            bias_rigid_pct=sub["err_rigid_pct"].mean(), bias_moh3_pct=sub["err_moh3_pct"].mean(),
            bias_moh7_pct=sub["err_moh7_pct"].mean(), n_in_band=int(sub["in_band"].sum()),
            bias_forrestal_pct=sub["err_forrestal_pct"].mean(),
            mass_loss_moh7_max=sub["mass_loss_moh7"].max(),
            A_needed_over_recipe=sub["A_needed_over_recipe"].median()))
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
        rows.append({
            "shot": r["shot_id"], "set": r["set"], "Vs m/s": f"{r['striking_velocity_m_s']:.0f}",
            "measured mm": mm(r["depth_m"]), "rigid mm": mm(r["depth_rigid_m"]),
            "abrasion mm": (mm(r["depth_known_m"]) if known
                            else f"{mm(r['band_low_m'])}-{mm(r['band_high_m'])}"),
            "paper sch. mm": mm(r["depth_paper_scheme_m"]), "Forrestal mm": mm(r["depth_forrestal_m"]),
            "err rigid %": pct(r["err_rigid_pct"]),
            "err abr. %": (pct(r["err_known_pct"]) if known
                           else "in band" if r["in_band"] else pct(r["err_band_pct"])),
            "err Forr. %": pct(r["err_forrestal_pct"]),
            "Moh": f"{r['mohs']:.0f}" if known else "3-7", "flags": r["flag_codes"], "*": r["mark"],
        })
    return pd.DataFrame(rows)


def velocity_curves(set_name: str, velocities_m_s, *, paper_scheme: bool = True,
                    numerics: Numerics | None = None) -> pd.DataFrame:
    """Depth against striking velocity for the projectile and target of one ``set`` of shots.

    Uses the set's first shot's projectile and target (its sets share them up to the quoted
    mass), the recipe's forcing, mu = 0; models rigid, abrasion at Moh 3 and 7, the known Moh
    with the paper's scheme (if known and ``paper_scheme``) and Forrestal's closed form.

    Returns
    -------
    pandas.DataFrame
        Columns ``set``, ``model``, ``mohs`` (NaN for rigid/closed form), ``striking_velocity_m_s``,
        ``depth_m``, ``mass_loss``.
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
        frames.append(pd.DataFrame({"set": set_name, "model": model, "mohs": m,
                                    "striking_velocity_m_s": v, "depth_m": depth, "mass_loss": ml}))

    r = sweep(proj, targ, v, forcing=forcing, abrasion=False, numerics=numerics)
    add(MODELS["rigid"], np.nan, r["depth_m"], r["mass_loss"])
    for m in MOH_BAND:
        r = sweep(proj, shot_target(row, m), v, forcing=forcing, numerics=numerics)
        add(f"procedure, abrasion, Moh {m:.0f}", m, r["depth_m"], r["mass_loss"])
    if paper_scheme and not np.isnan(moh):
        r = sweep(proj, shot_target(row, moh), v, forcing=forcing, scheme="paper", numerics=numerics)
        add(f"paper scheme, abrasion, Moh {moh:.0f}", moh, r["depth_m"], r["mass_loss"])
    add(MODELS["forrestal"], np.nan, np.atleast_1d(forrestal_depth(proj, targ, v)), 0.0)
    return pd.concat(frames, ignore_index=True)


# --------------------------------------------------------------------------------------------
# 2. peer mass-loss laws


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
        (f"Eq. (1): c0 = {c.c0 * 1e6:g} s^2/km^2 (q = 1)", eq1_p(c.c0, c.projectile, c.target), 1.0),
    ]


def peer_mass_loss(case_numbers=(3, 5), velocities_m_s=None, *,
                   numerics: Numerics | None = None) -> pd.DataFrame:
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
    v = np.arange(200.0, 1501.0, 100.0) if velocities_m_s is None else np.asarray(velocities_m_s, float)
    frames = []
    for number in case_numbers:
        c = case(number)
        g = hardness_group(c.projectile, c.target)
        for label, p, q in _laws(number):
            r = sweep(c.projectile, c.target, v, forcing=c.forcing, p=p, q=q, numerics=numerics)
            first = p * (g * v**2) ** q
            frames.append(pd.DataFrame({
                "case": number, "law": label, "p": p, "q": q, "striking_velocity_m_s": v,
                "mass_loss": r["mass_loss"].to_numpy(), "mass_loss_exact": -np.expm1(-first),
                "mass_loss_first_order": first, "depth_m": r["depth_m"].to_numpy()}))
    return pd.concat(frames, ignore_index=True)


def equal_mass_loss_velocity(number: int, p: float, q: float, mass_loss: float, *,
                             bracket=(50.0, 3000.0), numerics: Numerics | None = None) -> float:
    """Striking velocity in m/s at which the procedure (case ``number``, law p, q) loses ``mass_loss``.

    A root-find (Brent) on the simulated mass loss, bracketed by a coarse :func:`replicate.sweep`.
    """
    c = case(number)
    grid = np.linspace(bracket[0], bracket[1], 30)
    ml = sweep(c.projectile, c.target, grid, forcing=c.forcing, p=p, q=q,
               numerics=numerics)["mass_loss"].to_numpy() - mass_loss
    change = np.flatnonzero(np.sign(ml[:-1]) != np.sign(ml[1:]))
    if change.size == 0:
        raise ValueError(f"mass loss {mass_loss:g} is not reached between {bracket[0]:g} and "
                         f"{bracket[1]:g} m/s for case {number}")
    lo, hi = grid[change[0]], grid[change[0] + 1]

    def f(vs):
        return simulate(c.projectile, c.target, vs, forcing=c.forcing, p=p, q=q,
                        numerics=numerics).mass_loss - mass_loss

    return float(brentq(f, lo, hi, xtol=1e-6, rtol=1e-12))


def _nose_metrics(res, projectile: Projectile) -> dict:
    r, h = res.nose.r, res.nose.h
    return dict(mass_loss=res.mass_loss, depth_m=res.depth, nose_length_m=res.nose.length,
                tip_recession_m=float(h[0]), junction_recession_m=float(h[-1] - projectile.nose_length))


def equal_mass_loss_noses(case_numbers=(3, 5), mass_losses=(0.02, 0.05), *,
                          numerics: Numerics | None = None) -> dict[str, pd.DataFrame]:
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
                res = simulate(c.projectile, c.target, vs, forcing=c.forcing, p=p, q=q,
                               numerics=numerics)
                noses.append(res.nose.h)
                summary.append(dict(case=number, target_mass_loss=target, law=label,
                                    striking_velocity_m_s=vs, **_nose_metrics(res, c.projectile)))
                profiles.append(pd.DataFrame({"case": number, "target_mass_loss": target,
                                              "law": label, "r_m": res.nose.r, "h_m": res.nose.h}))
            gap = float(np.max(np.abs(noses[0] - noses[1])))
            for row in summary[-2:]:
                row["max_profile_gap_m"] = gap
            profiles.append(pd.DataFrame({"case": number, "target_mass_loss": target,
                                          "law": "intact", "r_m": res.nose_initial.r,
                                          "h_m": res.nose_initial.h}))
    return {"summary": pd.DataFrame(summary), "profiles": pd.concat(profiles, ignore_index=True)}


# --------------------------------------------------------------------------------------------
# 3. friction


def friction_study(case_numbers=(3, 5), frictions=(0.0, 0.05, 0.1, 0.2),
                   velocities_m_s=(400.0, 700.0, 1000.0, 1300.0), nose_velocity: float = 1000.0, *,
                   schemes=("godunov", "paper"), numerics: Numerics | None = None) -> dict[str, pd.DataFrame]:
    """Effect of the friction coefficient mu on depth, mass loss and nose shape (Eqs. (5), (13), (19)).

    The paper's cases and forcing, Eq. (2) constants; each scheme with abrasion and without
    (rigid, same scheme). mu enters the axial force (Eq. (19)) and the abrasion velocity (Eq. (13)).

    Returns
    -------
    dict of DataFrames
        ``"summary"``: ``scheme``, ``case``, ``friction``, ``striking_velocity_m_s``, ``depth_m``,
        ``depth_rigid_m``, ``mass_loss``, ``mass_loss_exact`` (1 - exp(-p X^q), which does not
        depend on mu), ``nose_length_m``, ``depth_ratio`` and ``depth_rigid_ratio`` (depth over
        the mu = 0 depth of the same scheme, case, velocity and model), ``abrasion_depth_ratio``
        (depth with abrasion over the rigid depth, same mu).
        ``"noses"``: ``scheme``, ``case``, ``friction``, ``striking_velocity_m_s``, ``depth_m``,
        ``mass_loss``, ``nose_length_m``, ``tip_recession_m``, ``junction_recession_m`` at
        ``nose_velocity``.
        ``"profiles"``: ``scheme``, ``case``, ``friction``, ``striking_velocity_m_s``, ``r_m``,
        ``h_m``: the final noses at ``nose_velocity`` and the intact nose (friction NaN).
    """
    v = np.asarray(velocities_m_s, dtype=float)
    rows, noses, profiles = [], [], []
    for scheme in schemes:
        for number in case_numbers:
            c = case(number)
            exact = mass_loss_exact(v, c.projectile, c.target)
            base = None
            for mu in frictions:
                kw = dict(forcing=c.forcing, friction=mu, scheme=scheme, numerics=numerics)
                ab = sweep(c.projectile, c.target, v, **kw)
                rg = sweep(c.projectile, c.target, v, abrasion=False, **kw)
                d, d_rigid = ab["depth_m"].to_numpy(), rg["depth_m"].to_numpy()
                base = (d, d_rigid) if base is None else base
                rows.append(pd.DataFrame({
                    "scheme": scheme, "case": number, "friction": mu, "striking_velocity_m_s": v,
                    "depth_m": d, "depth_rigid_m": d_rigid, "mass_loss": ab["mass_loss"].to_numpy(),
                    "mass_loss_exact": exact, "nose_length_m": ab["nose_length_m"].to_numpy(),
                    "depth_ratio": d / base[0], "depth_rigid_ratio": d_rigid / base[1],
                    "abrasion_depth_ratio": d / d_rigid}))
                res = simulate(c.projectile, c.target, nose_velocity, **kw)
                noses.append(dict(scheme=scheme, case=number, friction=mu,
                                  striking_velocity_m_s=nose_velocity,
                                  **_nose_metrics(res, c.projectile)))
                profiles.append(pd.DataFrame({"scheme": scheme, "case": number, "friction": mu,
                                              "striking_velocity_m_s": nose_velocity,
                                              "r_m": res.nose.r, "h_m": res.nose.h}))
            profiles.append(pd.DataFrame({"scheme": scheme, "case": number, "friction": np.nan,
                                          "striking_velocity_m_s": nose_velocity,
                                          "r_m": res.nose_initial.r, "h_m": res.nose_initial.h}))
    return {"summary": pd.concat(rows, ignore_index=True), "noses": pd.DataFrame(noses),
            "profiles": pd.concat(profiles, ignore_index=True)}


def friction_convergence(number: int = 3, velocity: float = 1000.0, frictions=(0.0, 0.05, 0.2),
                         nodes=(64, 128, 256, 512), schemes=("godunov", "paper")) -> pd.DataFrame:
    """Grid check of the friction runs: depth, mass loss and nose at several node counts.

    Case ``number`` at ``velocity`` (m/s), the paper's forcing and Eq. (2) constants, default
    time steps; :class:`~replicate.Numerics` ``nodes`` varied.

    Returns
    -------
    pandas.DataFrame
        Columns ``case``, ``striking_velocity_m_s``, ``scheme``, ``friction``, ``nodes``,
        ``depth_m``, ``mass_loss``, ``nose_length_m``, ``tip_recession_m``,
        ``junction_recession_m``.
    """
    c = case(number)
    rows = []
    for scheme in schemes:
        for mu in frictions:
            for n in nodes:
                res = simulate(c.projectile, c.target, velocity, forcing=c.forcing, friction=mu,
                               scheme=scheme, numerics=Numerics(nodes=n))
                m = _nose_metrics(res, c.projectile)
                rows.append(dict(case=number, striking_velocity_m_s=velocity, scheme=scheme,
                                 friction=mu, nodes=n, depth_m=m["depth_m"],
                                 mass_loss=m["mass_loss"], nose_length_m=m["nose_length_m"],
                                 tip_recession_m=m["tip_recession_m"],
                                 junction_recession_m=m["junction_recession_m"]))
    return pd.DataFrame(rows)


# --------------------------------------------------------------------------------------------
# 4. sensitivity

#: Inputs of :func:`elasticities`: name -> (description, unit).
SENSITIVITY_INPUTS = {
    "p": ("Eq. (2) constant p", "1"),
    "q": ("Eq. (2) exponent q", "1"),
    "Moh": ("aggregate Mohs hardness", "1"),
    "A": ("forcing A (static)", "Pa"),
    "C": ("forcing C (inertial)", "kg/m^3"),
    "mu": ("friction coefficient", "1"),
    "CRH": ("nose caliber-radius-head", "1"),
    "d": ("projectile diameter", "m"),
    "m": ("projectile mass", "kg"),
}


def _evaluate(number: int, velocity: float, values: dict, numerics,
              scheme: str = "godunov") -> tuple[float, float]:
    """Depth (m) and mass loss of case ``number`` with the inputs ``values`` (see SENSITIVITY_INPUTS)."""
    c = case(number)
    pr = c.projectile
    proj = Projectile(mass=values["m"], diameter=values["d"], crh=values["CRH"], length=pr.length,
                      density=pr.density, yield_strength=pr.yield_strength)
    targ = Target(density=c.target.density, strength=c.target.strength, mohs=values["Moh"])
    forcing = Forcing(A=values["A"], B=c.forcing.B, C=values["C"])
    res = sweep(proj, targ, [velocity], forcing=forcing, p=values["p"], q=values["q"],
                friction=values["mu"], scheme=scheme, numerics=numerics)
    return float(res["depth_m"].iloc[0]), float(res["mass_loss"].iloc[0])


def base_inputs(number: int) -> dict:
    """The paper's values of the inputs of :data:`SENSITIVITY_INPUTS` for case ``number`` (mu = 0)."""
    c = case(number)
    return dict(p=P_PAPER, q=Q_PAPER, Moh=c.target.mohs, A=c.forcing.A, C=c.forcing.C, mu=0.0,
                CRH=c.projectile.crh, d=c.projectile.diameter, m=c.projectile.mass)


def mass_loss_elasticity_exact(name: str, number: int, velocity: float, values: dict | None = None) -> float:
    """Analytic d ln(dm/m0) / d ln x of the exact mass loss 1 - exp(-p X^q), X = Moh rho_t Vs^2/(2 Y_p).

    With u = p X^q: E_p = u e^-u / (1 - e^-u), E_Moh = q E_p, E_q = q ln(X) E_p, and 0 for every
    input that does not enter Eq. (4)'s integral (A, C, mu, CRH, d, m).
    """
    c = case(number)
    values = base_inputs(number) if values is None else values
    x = values["Moh"] * c.target.density * velocity**2 / (2.0 * c.projectile.yield_strength)
    u = values["p"] * x ** values["q"]
    e_p = u / math.expm1(u)
    return {"p": e_p, "Moh": values["q"] * e_p, "q": values["q"] * math.log(x) * e_p}.get(name, 0.0)


def elasticities(case_numbers=(3, 5), velocity: float = 1000.0, steps=(0.01, 0.02),
                 friction_base: float = 0.1, *, schemes=("godunov", "paper"),
                 numerics: Numerics | None = None) -> pd.DataFrame:
    """Elasticities d ln y / d ln x of depth and mass loss at ``velocity``, by central differences.

    E = [ln y(x (1+h)) - ln y(x (1-h))] / [ln(1+h) - ln(1-h)] for each relative step h in
    ``steps`` (the step-size check). Inputs: :data:`SENSITIVITY_INPUTS`, at the paper's values
    (:func:`base_inputs`, mu = 0), the paper's forcing, for each scheme. mu = 0 has no elasticity
    (x = 0), so the mu row is taken at mu = ``friction_base`` with the other inputs unchanged.
    Changing d, CRH or m keeps the other two and the length fixed (m changes the shank).

    Returns
    -------
    pandas.DataFrame
        Columns ``scheme``, ``case``, ``input``, ``description``, ``base_value``, ``unit``,
        ``step``, ``elasticity_depth``, ``elasticity_mass_loss``, ``elasticity_mass_loss_exact``
        (analytic, :func:`mass_loss_elasticity_exact`), ``depth_base_m``, ``mass_loss_base``.
    """
    rows = []
    for scheme in schemes:
        for number in case_numbers:
            bases = {}
            for name, (desc, unit) in SENSITIVITY_INPUTS.items():
                values = base_inputs(number)
                if name == "mu":
                    values["mu"] = friction_base
                if values["mu"] not in bases:
                    bases[values["mu"]] = _evaluate(number, velocity, values, numerics, scheme)
                d0, ml0 = bases[values["mu"]]
                for h in steps:
                    up, dn = dict(values), dict(values)
                    up[name] *= 1.0 + h
                    dn[name] *= 1.0 - h
                    dp, mp = _evaluate(number, velocity, up, numerics, scheme)
                    dm, mm = _evaluate(number, velocity, dn, numerics, scheme)
                    span = math.log1p(h) - math.log1p(-h)
                    rows.append(dict(
                        scheme=scheme, case=number, input=name, description=desc,
                        base_value=values[name], unit=unit, step=h,
                        elasticity_depth=(math.log(dp) - math.log(dm)) / span,
                        elasticity_mass_loss=(math.log(mp) - math.log(mm)) / span,
                        elasticity_mass_loss_exact=mass_loss_elasticity_exact(name, number, velocity, values),
                        depth_base_m=d0, mass_loss_base=ml0))
    return pd.DataFrame(rows)
