"""Figures beyond the paper (:mod:`analysis.studies`): each returns ``(fig, data)``.

``data`` is a :class:`pandas.DataFrame` (or a dict of them) of exactly what is plotted, with
unit-suffixed column names (SI); axes show m, mm, m/s and percent. Schemes and models keep the
styles of :data:`analysis.figures._common.STYLES`; a shade of a scheme's colour is a friction
coefficient; a marker is a paper case or, in the parity plot, a measured series.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from analysis.studies import validation as val
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from . import _common
from ._common import CASE_MARKER, STYLES, case_handles, figure, handle, legend_below, mk, shades, st

_SERIES_MARKER = dict(zip(val.SERIES, "so^Dv"))
_SERIES_COLOUR = dict(zip(_SERIES_MARKER, _common.SERIES_COLOURS))
_VS = "striking velocity (m/s)"


def fig_parity(pred: pd.DataFrame):
    """Predicted against measured depth of every shot, by series, log axes, three panels.

    ``pred``: :func:`analysis.studies.validation.predict_shots`. (a) the procedure without
    abrasion, (b) with abrasion: a marker at the known Moh, a vertical bar over Moh 3-7 where the
    aggregate is unknown, (c) Forrestal's closed form. 1:1 and +-20 % lines; flagged measured
    depths circled (named in the legend: on the panels they hid points). Data: one row per shot
    and panel, the measured and predicted depths in m (a band's ends where Moh is unknown),
    ``marked``.
    """
    # at most two panels side by side; (c) centred below them, the legend under all three
    fig, mosaic = plt.subplot_mosaic([["a", "b"], ["c", "c"]], figsize=(_common.FIG_WIDTH_IN, 9.4))
    lo, hi = 0.05, 4.0
    panels = [
        ("(a) no abrasion", "depth_rigid_m"),
        ("(b) abrasion, Eq. (2)", "depth_known_m"),
        ("(c) Forrestal closed form", "depth_forrestal_m"),
    ]
    rows = []
    flagged = pred[pred["mark"] == "*"]
    for ax, (title, col) in zip([mosaic[k] for k in "abc"], panels):
        x = np.array([lo, hi])
        ax.plot(x, x, color="black", lw=1.0, label="1:1")
        ax.plot(x, 1.2 * x, color="grey", lw=0.8, ls="--", label=r"$\pm$20 %")
        ax.plot(x, 0.8 * x, color="grey", lw=0.8, ls="--")
        ax.set(xscale="log", yscale="log", xlim=(lo, hi), ylim=(lo, hi), aspect="equal")
        for key, marker in _SERIES_MARKER.items():
            sub = pred[pred["reference_key"] == key]
            colour, meas, y = _SERIES_COLOUR[key], sub["depth_m"].to_numpy(), sub[col].to_numpy()
            known = sub["mohs"].notna().to_numpy() | (col != "depth_known_m")
            label = f"{val.SERIES[key]} ({len(sub)})"
            ax.plot(meas[known], y[known], marker, color=colour, ms=5, ls="none", label=label,
                    zorder=3)  # fmt: skip
            lo_b, hi_b = (np.where(known, np.nan, sub[c]) for c in ("band_low_m", "band_high_m"))
            if not known.all():
                mid = np.sqrt(lo_b * hi_b)[~known]
                ax.errorbar(meas[~known], mid, yerr=[mid - lo_b[~known], hi_b[~known] - mid],
                            fmt=marker, ms=4.5, mfc="none", mec=colour, ecolor=colour,
                            elinewidth=1.2, capsize=1.5, zorder=3)  # fmt: skip
            row = {"shot_id": sub["shot_id"].to_numpy(), "reference_key": key, "panel": title}
            row |= {"measured_depth_m": meas, "predicted_depth_m": np.where(known, y, np.nan)}
            row |= {"band_low_m": lo_b, "band_high_m": hi_b}
            rows.append(pd.DataFrame(row | {"marked": (sub["mark"] == "*").to_numpy()}))
        y = flagged[col]
        if col == "depth_known_m":
            y = y.fillna(np.sqrt(flagged["band_low_m"] * flagged["band_high_m"]))
        names = ", ".join(flagged["shot_id"].str.replace("shot-", ""))
        ax.plot(flagged["depth_m"], y, zorder=4, **mk("flagged", label=f"flagged depth: {names}"))
        ax.set(title=title, xlabel="measured depth (m)", ylabel="predicted depth (m)")
    # what filled and open markers mean in (b), in the legend (as text in (b) it hid points)
    handles = mosaic["a"].get_legend_handles_labels()[0] + [
        Line2D([], [], color="0.4", ls="none", marker="o", label="(b) filled: known Moh"),
        Line2D([], [], color="0.4", ls="none", marker="o", mfc="none", label="(b) open: Moh 3-7"),
    ]
    legend_below(fig, handles)
    return fig, pd.concat(rows, ignore_index=True)


def fig_depth_curves(pred: pd.DataFrame, curves: pd.DataFrame):
    """Depth against striking velocity for the sets of ``curves``: models and measured shots.

    ``curves``: :func:`analysis.studies.validation.velocity_curves`. Per set: rigid procedure,
    the procedure with abrasion (Godunov scheme) at Moh 3 and 7 (band shaded; the known Moh
    bold), the paper's scheme at the known Moh, Forrestal's closed form, and the set's measured
    depths of ``pred`` (flagged ones circled). Data: ``"curves"`` and ``"shots"`` (the measured
    depths drawn, m).
    """
    fig, axes = figure(2, 2, 7.4)
    red = STYLES["godunov"]["color"]
    styles = {
        "band": {"color": red, "alpha": 0.18, "lw": 0, "label": "Godunov, Moh 3-7"},
        "known": st("godunov", lw=2.2, label="Godunov, known Moh"),
        "bound": st("godunov", lw=0.8, label="Godunov, Moh 3 or 7"),
        "rigid": st("rigid", lw=1.2),
        "forrestal": st("forrestal", lw=1.6, label="Forrestal"),
        "paper": st("paper", lw=1.4, label="paper's, known Moh"),
        "measured": mk("measured", ms=5),
        "flagged": mk("flagged"),
    }
    shots = []
    for ax, name in zip(axes.ravel(), curves["set"].unique()):
        c = curves[curves["set"] == name]
        line = c.pivot(index="striking_velocity_m_s", columns="model", values="depth_m")
        sub = pred[pred["set"] == name]
        moh, v = sub["mohs"].iloc[0], line.index.to_numpy()
        d3, d7 = line[val.MODELS["moh3"]], line[val.MODELS["moh7"]]
        ax.fill_between(v, d7, d3, **styles["band"])
        for m, d in ((3, d3), (7, d7)):
            ax.plot(v, d, **styles["known" if m == moh else "bound"])
        ax.plot(v, line[val.MODELS["rigid"]], **styles["rigid"])
        ax.plot(v, line[val.MODELS["forrestal"]], **styles["forrestal"])
        for paper in line.columns[line.columns.str.startswith("paper scheme")]:
            ax.plot(v, line[paper], **styles["paper"])
        flagged = sub[sub["mark"] == "*"]
        ax.plot(sub["striking_velocity_m_s"], sub["depth_m"], zorder=4, **styles["measured"])
        ax.plot(flagged["striking_velocity_m_s"], flagged["depth_m"], zorder=4, **styles["flagged"])
        head, *rest = name.split("_")
        known = "unknown" if np.isnan(moh) else f"{moh:.0f}"
        rest = ", ".join(r.replace("MPa", " MPa").replace("kg", " kg") for r in rest)
        ax.set(title=f"{head}, Moh {known}\n{rest}", xlabel=_VS, ylabel="depth (m)")
        drawn = sub[["set", "shot_id", "striking_velocity_m_s", "depth_m"]]
        shots.append(drawn.assign(marked=sub["mark"] == "*"))
    handles = [Patch(**styles["band"])] + [Line2D([], [], **s) for s in list(styles.values())[1:]]
    legend_below(fig, handles, ncols=2)
    return fig, {"curves": curves, "shots": pd.concat(shots, ignore_index=True)}


def fig_peer_laws(peer: pd.DataFrame, noses: dict):
    """Eq. (2) against Silling and Forrestal's Eq. (1) on the same solver: ``peer`` and ``noses``
    of :func:`analysis.studies.peer_laws.peer_mass_loss` and ``equal_mass_loss_noses``.

    (a) Mass loss against striking velocity, cases 3 and 5: the procedure (markers: the case) and
    the exact integral 1 - exp(-p X^q) of each law (lines); (b), (c) final noses at equal mass
    loss, case 3 and 5 (thin: the smaller, thick: the larger mass loss). Data: ``"mass_loss"``
    (fractions) and ``"profiles"`` (r, h in m) as plotted.
    """
    fig, axes = figure(3, 1, 9.0)
    ax = axes[0, 0]

    def key(law):
        return "eq1" if law.startswith("Eq. (1)") else "eq2"

    for (number, law), sub in peer.groupby(["case", "law"], sort=False):
        v = sub["striking_velocity_m_s"].to_numpy()
        ax.plot(v, 100 * sub["mass_loss_exact"], **st(key(law), lw=1.0, label="_"))
        kw = mk(key(law), marker=CASE_MARKER[number], mfc="none", ms=5, label="_")
        ax.plot(v, 100 * sub["mass_loss"], **kw)
    ax.set(xlabel=_VS, ylabel="mass loss (%)", title=r"(a) mass loss; lines: $1 - \exp(-p X^q)$")
    prof = noses["profiles"]
    targets = sorted(prof["target_mass_loss"].unique())
    width = dict(zip(targets, (1.0, 2.2, 3.2)))
    for ax, number, tag in ((axes[1, 0], 3, "(b)"), (axes[2, 0], 5, "(c)")):
        sub = prof[prof["case"] == number]
        intact = sub[sub["law"] == "intact"].drop_duplicates("r_m")
        ax.plot(1e3 * intact["h_m"], 1e3 * intact["r_m"], **st("rigid", lw=1.0, label="intact"))
        worn = sub[sub["law"] != "intact"]
        for (ml, law), s in worn.groupby(["target_mass_loss", "law"], sort=False):
            ax.plot(1e3 * s["h_m"], 1e3 * s["r_m"], **st(key(law), lw=width[ml]))
        title = f"{tag} case {number}, equal mass loss"
        ax.set(xlabel="$h$ from the original tip (mm)", ylabel="$r$ (mm)", title=title)
    handles = [handle("eq1", label="Eq. (1), $q$ = 1"), handle("eq2", label="Eq. (2)")]
    handles += case_handles((3, 5)) + [handle("rigid", lw=1.0, label="intact nose")]
    handles += [
        Line2D([], [], color="0.3", lw=width[t], label=f"nose at {100 * t:.0f} % loss")
        for t in targets
    ]
    legend_below(fig, handles, ncols=2)
    cols = ["case", "law", "striking_velocity_m_s", "mass_loss", "mass_loss_exact"]
    profiles = prof[["case", "target_mass_loss", "law", "r_m", "h_m"]]
    return fig, {"mass_loss": peer[cols], "profiles": profiles}


def fig_friction(study: dict, convergence: pd.DataFrame):
    """Friction: ``study`` and ``convergence`` of :func:`analysis.studies.friction.friction_study`
    and ``friction_convergence``, 2 x 2 panels.

    (a) depth with friction over the depth without, against velocity (paper's scheme; markers:
    the case; thin grey: rigid projectile); (b) mass loss against velocity (every mu; the Godunov
    scheme) on the exact integral; (c) final noses at the nose velocity, case 3, both schemes;
    (d) depth against the number of nodes for each mu and scheme. Shades of a scheme's colour:
    mu, light to dark as it grows; one legend below the panels (in them it hid curves). Data:
    ``"summary"``, ``"profiles"`` (case 3) and ``"convergence"`` as plotted.
    """
    fig, axes = figure(2, 2, 7.4)
    summ, prof = study["summary"], study["profiles"]
    mus = sorted(summ["friction"].unique())
    shade = {s: dict(zip(mus, shades(s, len(mus)))) for s in ("godunov", "paper", "rigid")}
    runs = dict(list(summ.groupby(["scheme", "case", "friction"])))
    cases = sorted(summ["case"].unique())

    ax = axes[0, 0]
    for (scheme, number, mu), s in runs.items():
        if scheme == "paper" and mu != mus[0]:
            v = s["striking_velocity_m_s"]
            kw = st("paper", color=shade["paper"][mu], marker=CASE_MARKER[number], ms=4)
            ax.plot(v, s["depth_ratio"], **kw)
            ax.plot(v, s["depth_rigid_ratio"], **st("rigid", color=shade["rigid"][mu], lw=0.7))
    ax.set(xlabel=_VS, ylabel=r"depth / depth at $\mu = 0$", title="(a) paper's scheme")
    ax = axes[0, 1]
    for number in cases:
        for mu in mus:
            s = runs[("godunov", number, mu)]
            kw = mk("godunov", color=shade["godunov"][mu], marker=CASE_MARKER[number], mfc="none")
            ax.plot(s["striking_velocity_m_s"], 100 * s["mass_loss"], ms=8 - 15 * mu, **kw)
        s = runs[("godunov", number, 0.0)]
        ax.plot(s["striking_velocity_m_s"], 100 * s["mass_loss_exact"], **st("exact", lw=0.8))
    ax.set(xlabel=_VS, ylabel="mass loss (%)", title="(b) Godunov scheme")
    ax = axes[1, 0]
    p3 = prof[prof["case"] == 3]
    intact = p3[p3["friction"].isna() & (p3["scheme"] == "godunov")]
    ax.plot(1e3 * intact["h_m"], 1e3 * intact["r_m"], **st("rigid", lw=1.0))
    for (scheme, mu), s in p3.groupby(["scheme", "friction"]):  # the intact nose (NaN) left out
        ax.plot(1e3 * s["h_m"], 1e3 * s["r_m"], **st(scheme, color=shade[scheme][mu], lw=1.0))
    v_nose = p3["striking_velocity_m_s"].iloc[0]
    ax.set(xlabel="$h$ from the tip (mm)", ylabel="$r$ (mm)", title=f"(c) case 3, {v_nose:.0f} m/s")
    ax = axes[1, 1]
    for (scheme, mu), s in convergence.groupby(["scheme", "friction"], sort=False):
        ax.plot(s["nodes"], s["depth_m"], **st(scheme, color=shade[scheme][mu], marker="o", ms=3))
    ax.set_xscale("log", base=2)
    n0, v0 = convergence["case"].iloc[0], convergence["striking_velocity_m_s"].iloc[0]
    ax.set(xlabel="nodes on the nose", ylabel="depth (m)", title=f"(d) case {n0}, {v0:.0f} m/s")
    handles = [tuple(handle(s, color=shade[s][mu]) for s in ("godunov", "paper")) for mu in mus]
    labels = [rf"$\mu$ = {mu:g}" for mu in mus]
    extra = case_handles((3, 5)) + [handle("rigid", lw=1.0, label="intact nose / rigid")]
    extra.append(handle("exact"))
    legend_below(fig, handles + extra, ncols=2, labels=labels + [h.get_label() for h in extra])
    return fig, {"summary": summ, "profiles": p3, "convergence": convergence}


def fig_sensitivity(el: pd.DataFrame):
    """Ranked elasticities ``el`` (:func:`analysis.studies.sensitivity.elasticities`, at the
    relative step 0.01) of depth (a) and mass loss (b), both cases and schemes, stacked panels.

    Bars in the scheme's colour, case 5 hatched, inputs ranked by the largest absolute elasticity
    of the panel. Data: the plotted elasticities in rank order within a panel.
    """
    sub = el[np.isclose(el["step"], 0.01)]
    fig, axes = figure(2, 1, 9.0)
    combos = [(s, c) for s in sub["scheme"].unique() for c in sorted(sub["case"].unique())]
    width = 0.8 / len(combos)
    rows = []
    panels = {"elasticity_depth": "(a) depth", "elasticity_mass_loss": "(b) mass loss"}
    for ax, (col, title) in zip(axes[:, 0], panels.items()):
        order = list(sub.groupby("input")[col].apply(lambda x: x.abs().max()).sort_values().index)
        for k, (scheme, number) in enumerate(combos):
            s = sub[(sub["scheme"] == scheme) & (sub["case"] == number)]
            s = s.set_index("input").loc[order]
            y = np.arange(len(order)) + (k - (len(combos) - 1) / 2) * width
            ax.barh(y, s[col], height=width, color=STYLES[scheme]["color"], gid=scheme,
                    hatch="///" if number != combos[0][1] else None, edgecolor="black", lw=0.3,
                    label=f"case {number}, {STYLES[scheme]['label']}")  # fmt: skip
            row = {"panel": title, "input": order, "scheme": scheme, "case": number, "step": 0.01}
            rows.append(pd.DataFrame(row | {"elasticity": s[col].to_numpy()}))
        ax.set_yticks(np.arange(len(order)), [{"mu": r"$\mu$"}.get(x, x) for x in order])
        ax.axvline(0.0, color="black", lw=0.8)
        ax.set(xlabel=r"elasticity $\partial \ln y / \partial \ln x$", title=title)
    legend_below(fig)
    return fig, pd.concat(rows, ignore_index=True)
