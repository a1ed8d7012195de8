"""Figures and tables of the depth chapter: the paper's Fig. 5 (depth of penetration against
striking velocity, panel (a) case 3, (b) case 5) and the measured-against-predicted table.
Every comparison with a measured depth uses the tip depth (:attr:`replicate.Result.tip_depth`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from analysis.studies.verdict import MODELS, predict

from replicate.cases import case as _case
from replicate.closed_form import forrestal_depth
from replicate.procedure import SCHEMES

from ._common import STYLES, _axes, _panel, _sweep, _tip, _velocity_array, legend_below, mk, st

#: Striking velocities of Fig. 5's lines in m/s: 100-1500 m/s by 25.
FIG5_VELOCITIES = np.linspace(100.0, 1500.0, 57)
#: Column tags of :func:`depth_comparison` -> models of :data:`analysis.studies.verdict.MODELS`.
_VERDICT_MODELS = {
    "rigid": "rigid",
    "godunov": "default scheme",
    "paper": "paper scheme",
    "forrestal": "Forrestal (crater)",
}


def marked_flags(shots: pd.DataFrame) -> pd.Series:
    """The flags of each shot that not every shot of the table carries, ';'-joined ('' if none).

    Caveats of a whole set (secondary source, labelled grout, ...) are shared by all its shots;
    what remains singles a shot out (for example ``depth_saturation``).
    """
    flags = shots["flags"].fillna("").map(lambda s: [f for f in s.split(";") if f])
    common = set.intersection(*(set(f) for f in flags)) if len(flags) else set()
    return flags.map(lambda fs: ";".join(f for f in fs if f not in common))


def _shot_table(shots: pd.DataFrame) -> pd.DataFrame:
    table = shots[["shot_id", "striking_velocity_m_s", "depth_m"]].reset_index(drop=True)
    return table.assign(marked_flags=marked_flags(shots).to_numpy())


def depth_curves(case_number: int, velocities=None) -> pd.DataFrame:
    """The model curves of Fig. 5 for one paper case at ``velocities`` (m/s, default
    :data:`FIG5_VELOCITIES`): the rigid depth, each scheme's ``depth_<scheme>_m`` (the body's
    displacement) and ``tip_depth_<scheme>_m`` (NaN for an invalid run), Forrestal's closed form
    with the case's A and C; in m."""
    c = _case(case_number)
    v = _velocity_array(velocities, FIG5_VELOCITIES)
    rigid = _sweep(c.number, v, "godunov", False)["depth_m"].to_numpy()
    curves = pd.DataFrame({"striking_velocity_m_s": v, "depth_rigid_m": rigid})
    for scheme in SCHEMES:
        runs = _sweep(c.number, v, scheme, True)
        curves[f"depth_{scheme}_m"] = runs["depth_m"].to_numpy()
        curves[f"tip_depth_{scheme}_m"] = _tip(runs)
        curves[f"valid_{scheme}"] = runs["valid"].to_numpy()
        curves[f"reason_{scheme}"] = runs["reason"].to_numpy()
    curves["depth_forrestal_m"] = forrestal_depth(c.projectile, c.target, v, forcing=c.forcing)
    return curves


def fig5(case_number: int, curves: pd.DataFrame):
    """One panel of the paper's Fig. 5 (case 3: (a), 5: (b)): depth against striking velocity.

    Draws ``curves`` (:func:`depth_curves`; invalid runs left out of the lines) and the case's
    test shots, those with a flag of their own (:func:`marked_flags`) circled. Data:
    ``"curves"`` and ``"shots"``.
    """
    c = _case(case_number)
    v = curves["striking_velocity_m_s"].to_numpy()
    shots = c.shots()
    table = _shot_table(shots)
    table["marked"] = table["marked_flags"] != ""
    fig, ax = _axes(None, 6.2)
    label = "rigid projectile (no abrasion)"
    ax.plot(v, curves["depth_rigid_m"], **st("rigid", lw=1.3, label=label))
    for scheme in SCHEMES:
        label = f"{STYLES[scheme]['label']}, tip depth"
        ax.plot(v, curves[f"tip_depth_{scheme}_m"], **st(scheme, lw=1.6, label=label))
    A, C = f"{c.forcing.A / 1e6:.0f} MPa", f"{c.forcing.C:.0f} kg/m$^3$"
    label = f"{STYLES['forrestal']['label']}, $A$ = {A}, $C$ = {C}"
    ax.plot(v, curves["depth_forrestal_m"], **st("forrestal", lw=1.8, label=label))
    ref = ", ".join(pd.unique(shots["reference_key"]))
    fc = ", ".join(f"{x / 1e6:.1f}" for x in pd.unique(shots["target_strength_Pa"]))
    label = f"measured, {ref} ({fc} MPa), n = {len(table)}"
    ax.plot(table["striking_velocity_m_s"], table["depth_m"], **mk("measured", ms=6, label=label))
    for flag, d in table[table["marked"]].groupby("marked_flags", sort=True):
        label = f"flagged {flag.replace(';', ', ')} (circled), n = {len(d)}"
        ax.plot(d["striking_velocity_m_s"], d["depth_m"], **mk("flagged", label=label))
    title = f"{_panel(c.number)} case {c.number}: {c.aggregate}, {c.target.strength / 1e6:.1f} MPa"
    ax.set(title=title.strip(), xlabel=r"striking velocity $V_s$ (m/s)", xlim=(0, v.max()))
    ax.set(ylabel="depth of penetration (m)", ylim=(0, None))
    legend_below(fig)
    return fig, {"curves": curves, "shots": table}


def depth_comparison(case_number: int) -> pd.DataFrame:
    """Measured against predicted tip depth (m, :func:`analysis.studies.verdict.predict`, NaN for
    an invalid run) for each test shot of the case, with ``error_<model>_percent`` = 100
    (predicted/measured - 1)."""
    c = _case(case_number)
    shots = c.shots().sort_values("striking_velocity_m_s").reset_index(drop=True)
    v = shots["striking_velocity_m_s"].to_numpy(float)
    out = _shot_table(shots)
    for key, label in _VERDICT_MODELS.items():
        out[f"depth_{key}_m"] = _tip(predict(MODELS[label], c.projectile, c.target, v, c.forcing))
    for model in _VERDICT_MODELS:
        out[f"error_{model}_percent"] = 100.0 * (out[f"depth_{model}_m"] / out["depth_m"] - 1.0)
    return out
