"""Depths of penetration for a table of the user's own shots, in the user's units: :func:`predict`.

The table's columns carry their units in their names (:data:`COLUMNS`); values are converted to
SI here, once, and every model runs in SI. Other columns are carried through.
"""

from __future__ import annotations

import warnings
from dataclasses import replace

import numpy as np
import pandas as pd

from ._validate import V_MAX
from .closed_form import forrestal_depth, li_chen_depth, rigid_depth
from .forcing import Forcing
from .geometry import Projectile
from .procedure import Numerics, simulate
from .target import Target

#: A shot's columns, units in their names: column -> (model object, its field, factor to SI,
#: the value taken where the column is blank or absent, in its unit: None, required; NaN, none;
#: else the paper's 4340 Rc 45 steel, Y_p entering only Eq. (2), with the code that ``warnings``
#: then carries). Moh where missing: :data:`MOH_BAND`.
COLUMNS = {
    "mass_kg": ("projectile", "mass", 1.0, None),
    "diameter_mm": ("projectile", "diameter", 1e-3, None),
    "length_mm": ("projectile", "length", 1e-3, None),
    "crh": ("projectile", "crh", 1.0, None),
    "fc_MPa": ("target", "strength", 1e6, None),
    "target_density_kg_m3": ("target", "density", 1.0, None),
    "velocity_m_s": ("shot", "velocity", 1.0, None),
    "depth_mm": ("shot", "depth", 1e-3, np.nan),
    "moh": ("target", "mohs", 1.0, np.nan),
    "yield_MPa": ("projectile", "yield_strength", 1e6, 1481.0, "yield"),
    "projectile_density_kg_m3": ("projectile", "density", 1.0, 7850.0, "density"),
}
REQUIRED = [c for c, spec in COLUMNS.items() if spec[3] is None]
#: Mohs hardness band where ``moh`` is missing: limestone (3, the paper's case 5) to quartz (7,
#: case 3); abrasion models then run at both ends (``<model>_depth_low_mm``/``_high_mm``).
MOH_BAND = (3.0, 7.0)
#: Compressive strengths in MPa of the targets Forrestal's S was fitted to (ref. [6]).
S_FIT_FC_MPA = (13.5, 62.8)
#: Highest striking velocity in m/s of the tests the book compares with (data/shots.csv).
V_TESTED_MAX = 1408.0
#: Projectile mass in kg above which the book's validation finds every model too shallow.
MASS_TESTED_MAX = 5.0

#: Models: name -> (description, abrasion model?). Closed forms use Forcing.forrestal's A = S f_c.
MODELS = {
    "tunnel": ("rigid projectile, closed form without crater (rigid_depth)", False),
    "forrestal": ("Forrestal's closed form with crater (forrestal_depth)", False),
    "li_chen": ("Li and Chen (2003) dimensionless formula (li_chen_depth)", False),
    "abrasion": ("default scheme with abrasion, the paper's model (simulate), tip depth", True),
    "abrasion_crater": ("default scheme with abrasion and Forrestal's crater, tip depth", True),
}
_CLOSED_FORMS = {
    "tunnel": lambda p, t, v: rigid_depth(p, Forcing.forrestal(t), v),
    "forrestal": forrestal_depth,
    "li_chen": li_chen_depth,
}
#: Named recommendations: the deepest valid depth of these models (an abrasion model's deeper
#: end where Moh is unknown) is ``recommended_depth_mm``. See :func:`predict`.
PRESETS = {"design": ("tunnel", "forrestal", "abrasion")}
#: The warnings, by the code they leave in the column ``warnings``.
_MESSAGES = {
    "fc": f"f_c outside {S_FIT_FC_MPA[0]:g}-{S_FIT_FC_MPA[1]:g} MPa, where Forrestal's "
    "S = 82.6 f_c^-0.544 was fitted: A = S f_c is extrapolated",
    "moh": f"Mohs hardness unknown: abrasion models give the band Moh {MOH_BAND[0]:g}-"
    f"{MOH_BAND[1]:g} (<model>_depth_low_mm/_high_mm)",
    "velocity": f"striking velocity above {V_TESTED_MAX:g} m/s, the fastest test shot the book "
    "compares with",
    "mass": f"projectile mass above {MASS_TESTED_MAX:g} kg: the book finds every model stops far "
    "short of its 13 kg test series (an under-predicted depth is the unsafe error)",
    "yield": f"yield_MPa missing: {COLUMNS['yield_MPa'][3]:g} MPa assumed (the paper's 4340 Rc 45)",
    "density": "projectile_density_kg_m3 missing: "
    f"{COLUMNS['projectile_density_kg_m3'][3]:g} kg/m^3 assumed (steel)",
}


class RangeWarning(UserWarning):
    """An input outside the range where a formula was fitted or the models were tested."""


def predict(
    shots: pd.DataFrame,
    models=("tunnel", "forrestal", "li_chen", "abrasion"),
    *,
    preset: str | None = "design",
    numerics: Numerics | None = None,
) -> pd.DataFrame:
    """Predict the depth of every shot of ``shots`` with each of ``models``; one row per shot.

    ``shots`` has the columns :data:`REQUIRED`, optionally ``id`` and the rest of :data:`COLUMNS`
    (blank cells take the default; ``depth_mm``, measured, for :func:`error_summary`) and any
    others, carried through; ``models`` are names of :data:`MODELS` (the ``preset``'s, of
    :data:`PRESETS`, always run; None: no recommendation); ``numerics`` go to
    :func:`replicate.simulate`.

    Returns
    -------
    pandas.DataFrame
        The input columns, then ``<model>_depth_mm`` for each model; for the abrasion models also
        ``<model>_depth_low_mm``/``_high_mm`` (the Moh band's ends, both equal to the depth where
        Moh is known; ``<model>_depth_mm`` is NaN where it is not), ``<model>_valid`` and
        ``<model>_reason`` (a run that is not valid gives NaN, never a depth); then
        ``recommended_depth_mm``, ``recommended_model`` and ``warnings`` (';'-separated codes
        of ``_MESSAGES``, each also issued once as a :class:`RangeWarning`).

    Raises
    ------
    ValueError
        For a missing required column, an unknown model or preset, or a bad value: the message
        names the column (or parameter) and the row (1 = the first row of data).

    Notes
    -----
    The ``"design"`` preset is a choice: the paper's two test series do not pick one model (the
    book's verdict), so it takes the deepest of the credible ones (an under-predicted depth is
    the unsafe error). Li and Chen's formula, which the book does not test, is not among them.
    """
    if not isinstance(shots, pd.DataFrame):
        raise TypeError(f"shots must be a pandas DataFrame, got {type(shots).__name__}")
    if isinstance(models, str):
        models = [models]
    if preset is not None and preset not in PRESETS:
        raise ValueError(f"preset must be one of {', '.join(PRESETS)} or None, got {preset!r}")
    wanted = list(dict.fromkeys([*models, *(PRESETS[preset] if preset else ())]))
    unknown = [m for m in wanted if m not in MODELS]
    if unknown:
        raise ValueError(f"models must be among {', '.join(MODELS)}, got {unknown[0]!r}")
    if shots.empty:
        raise ValueError("shots has no rows")
    missing = [c for c in REQUIRED if c not in shots.columns]
    if missing:
        raise ValueError(
            f"missing required column(s) {', '.join(missing)} (required: {', '.join(REQUIRED)})"
        )
    si, flags = {}, [[] for _ in range(len(shots))]
    for c, (_, _, factor, default, *code) in COLUMNS.items():
        raw = shots.get(c, pd.Series("", index=shots.index))  # absent: blank
        values = pd.to_numeric(raw, errors="coerce").to_numpy(dtype=float)
        blank = raw.isna().to_numpy() | raw.astype(str).str.strip().eq("").to_numpy()
        bad = ~blank & ~(np.isfinite(values) & (values > 0)) | (blank & (default is None))
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            what = "is missing" if blank[i] else f"{str(raw.iloc[i])!r} is not a finite number > 0"
            raise ValueError(f"column {c}, row {i + 1}: {what}")
        if code:  # the paper's steel where blank, flagged
            for i in np.flatnonzero(np.isnan(values)):
                flags[i] += code
            values = np.where(np.isnan(values), default, values)
        si[c] = values * factor
    rows = []
    for i, v in enumerate(si["velocity_m_s"]):
        try:
            steel = {f: si[c][i] for c, (obj, f, *_) in COLUMNS.items() if obj == "projectile"}
            projectile = Projectile(**steel)
            mohs = None if np.isnan(si["moh"][i]) else si["moh"][i]
            target = Target(si["target_density_kg_m3"][i], si["fc_MPa"][i], mohs)
            if v > V_MAX:
                raise ValueError(f"velocity_m_s {v:g} is above {V_MAX:g}")
        except ValueError as exc:
            raise ValueError(f"row {i + 1}: {exc}") from None
        outside = {
            "fc": not S_FIT_FC_MPA[0] <= target.strength / 1e6 <= S_FIT_FC_MPA[1],
            "moh": mohs is None and any(MODELS[m][1] for m in wanted),
            "velocity": v > V_TESTED_MAX,
            "mass": projectile.mass > MASS_TESTED_MAX,
        }
        flags[i] += [code for code, out in outside.items() if out]
        rows.append((projectile, target, float(v)))
    out = shots.copy()
    for name in wanted:
        closed, results = _CLOSED_FORMS.get(name), []
        kw = {"numerics": numerics, "crater": name == "abrasion_crater"}
        for i, (p, t, v) in enumerate(rows):
            mohs = (t.mohs,) if t.mohs is not None else MOH_BAND  # unknown: both ends of the band
            try:
                if closed:
                    results.append(closed(p, t, v))
                else:
                    results.append([simulate(p, replace(t, mohs=m), v, **kw) for m in mohs])
            except ValueError as exc:  # e.g. a Numerics dt too large for this shot
                raise ValueError(f"row {i + 1}, model {name}: {exc}") from None
        if closed:
            out[f"{name}_depth_mm"] = [1e3 * d for d in results]
            continue
        depths = [[r.tip_depth if r.valid else np.nan for r in runs] for runs in results]
        low, high = 1e3 * np.array([[min(d), max(d)] for d in depths]).T
        out[f"{name}_depth_mm"] = np.where(np.isnan(si["moh"]), np.nan, low)
        out[f"{name}_depth_low_mm"], out[f"{name}_depth_high_mm"] = low, high
        out[f"{name}_valid"] = [all(r.valid for r in runs) for runs in results]
        out[f"{name}_reason"] = [
            "; ".join(dict.fromkeys(r.reason for r in runs)) for runs in results
        ]
    if preset:
        cols = [f"{m}_depth_high_mm" if MODELS[m][1] else f"{m}_depth_mm" for m in PRESETS[preset]]
        table = np.nan_to_num(out[cols].to_numpy(dtype=float), nan=-np.inf)
        deepest, found = table.max(axis=1), np.isfinite(table.max(axis=1))
        out["recommended_depth_mm"] = np.where(found, deepest, np.nan)
        names = np.array(PRESETS[preset])[table.argmax(axis=1)]
        out["recommended_model"] = np.where(found, names, "")
    out["warnings"] = [";".join(f) for f in flags]
    for code, message in _MESSAGES.items():
        where = [str(i + 1) for i, f in enumerate(flags) if code in f]
        if where:
            shown = ", ".join(where[:5]) + (", ..." if len(where) > 5 else "")
            warnings.warn(f"{message} (rows {shown})", RangeWarning, stacklevel=2)
    return out


def error_summary(predictions: pd.DataFrame) -> pd.DataFrame:
    """Errors of every depth column of :func:`predict`'s output against the measured ``depth_mm``:
    one row per column, ``column``, ``n`` (shots compared), ``mean_abs_error_pct`` and ``bias_pct``
    (of 100 (predicted - measured) / measured); empty without ``depth_mm``."""
    rows = []
    if "depth_mm" in predictions.columns:
        measured = pd.to_numeric(predictions["depth_mm"], errors="coerce")
        ours = {*MODELS, "recommended"}
        for col in [c for c in predictions.columns if c.split("_depth")[0] in ours]:
            err = (100 * (predictions[col] / measured - 1)).dropna()
            if len(err):
                rows.append((col, len(err), float(err.abs().mean()), float(err.mean())))
    return pd.DataFrame(rows, columns=["column", "n", "mean_abs_error_pct", "bias_pct"])
