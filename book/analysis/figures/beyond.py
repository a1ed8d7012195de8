"""Figures beyond the paper (:mod:`analysis.studies`): each returns ``(fig, data)``.

``data`` is a :class:`pandas.DataFrame` (or a dict of them) of exactly what is plotted, with
unit-suffixed column names (SI); axes show m, mm, m/s and percent.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from analysis.studies import validation as val
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ._common import FIG_WIDTH_IN

__all__ = [
    "depth_curve_data",
    "fig_depth_curves",
    "fig_friction",
    "fig_parity",
    "fig_peer_laws",
    "fig_sensitivity",
]

_SERIES_STYLE = {
    "forrestal1994": ("tab:red", "s"),
    "forrestal1996": ("tab:blue", "o"),
    "forrestal2003": ("tab:green", "^"),
    "frew1998": ("tab:purple", "D"),
    "frew2006": ("tab:orange", "v"),
}


def _parity_axes(ax, lo, hi):
    x = np.array([lo, hi])
    ax.plot(x, x, color="black", lw=1.0, label="1:1")
    ax.plot(x, 1.2 * x, color="grey", lw=0.8, ls="--", label="+-20 %")
    ax.plot(x, 0.8 * x, color="grey", lw=0.8, ls="--")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(lo, hi)
    ax.set_ylim(lo, hi)
    ax.set_aspect("equal")
    ax.set_xlabel("measured depth (m)")


def fig_parity(pred: pd.DataFrame):
    """Predicted against measured depth for every shot (three panels), by series, log axes.

    (a) the procedure without abrasion, (b) with abrasion: a marker at the known Moh, a vertical
    bar over Moh 3-7 where the aggregate is unknown, (c) Forrestal's closed form. 1:1 and +-20 %
    lines; shots with a flagged measured depth are circled and labelled.

    Parameters
    ----------
    pred : DataFrame
        Output of :func:`replicate.validation.predict_shots`.

    Returns
    -------
    fig, data
        ``data``: one row per shot and panel: ``shot_id``, ``reference_key``, ``panel``,
        ``measured_depth_m``, ``predicted_depth_m`` (NaN for a band), ``band_low_m``,
        ``band_high_m`` (NaN unless a band), ``marked``.
    """
    # three panels and the legend on a 2 x 2 grid: at most two panels side by side
    fig, grid = plt.subplots(2, 2, figsize=(FIG_WIDTH_IN, 7.6))
    axes = grid.ravel()[:3]
    lo, hi = 0.05, 4.0
    panels = [
        ("(a) no abrasion", "depth_rigid_m"),
        ("(b) abrasion, Eq. (2)", "depth_known_m"),
        ("(c) Forrestal closed form", "depth_forrestal_m"),
    ]
    rows = []
    for ax, (title, col) in zip(axes, panels):
        _parity_axes(ax, lo, hi)
        ax.set_title(title)
        for key, (color, marker) in _SERIES_STYLE.items():
            sub = pred[pred["reference_key"] == key]
            if sub.empty:
                continue
            label = f"{val.SERIES[key]} ({len(sub)})"
            meas = sub["depth_m"].to_numpy()
            if col == "depth_known_m":
                known = sub["mohs"].notna().to_numpy()
                ax.scatter(
                    meas[known],
                    sub[col].to_numpy()[known],
                    color=color,
                    marker=marker,
                    s=22,
                    label=label,
                    zorder=3,
                )
                lo_b, hi_b = sub["band_low_m"].to_numpy(), sub["band_high_m"].to_numpy()
                mid = np.sqrt(lo_b * hi_b)
                ax.errorbar(
                    meas[~known],
                    mid[~known],
                    yerr=[mid[~known] - lo_b[~known], hi_b[~known] - mid[~known]],
                    fmt=marker,
                    ms=4.5,
                    mfc="none",
                    mec=color,
                    ecolor=color,
                    elinewidth=1.2,
                    capsize=1.5,
                    zorder=3,
                )
                for i, (_, r) in enumerate(sub.iterrows()):
                    rows.append(
                        {
                            "shot_id": r["shot_id"],
                            "reference_key": key,
                            "panel": title,
                            "measured_depth_m": r["depth_m"],
                            "predicted_depth_m": r[col] if known[i] else np.nan,
                            "band_low_m": np.nan if known[i] else r["band_low_m"],
                            "band_high_m": np.nan if known[i] else r["band_high_m"],
                            "marked": r["mark"] == "*",
                        }
                    )
            else:
                ax.scatter(meas, sub[col], color=color, marker=marker, s=22, label=label, zorder=3)
                for _, r in sub.iterrows():
                    rows.append(
                        {
                            "shot_id": r["shot_id"],
                            "reference_key": key,
                            "panel": title,
                            "measured_depth_m": r["depth_m"],
                            "predicted_depth_m": r[col],
                            "band_low_m": np.nan,
                            "band_high_m": np.nan,
                            "marked": r["mark"] == "*",
                        }
                    )
        flagged = pred[pred["mark"] == "*"]
        y = (
            flagged[col]
            if col != "depth_known_m"
            else flagged[col].fillna(np.sqrt(flagged["band_low_m"] * flagged["band_high_m"]))
        )
        ax.scatter(
            flagged["depth_m"],
            y,
            s=110,
            facecolors="none",
            edgecolors="black",
            lw=0.8,
            zorder=4,
            label="flagged depth (*)",
        )
        for k, ((_, r), yy) in enumerate(zip(flagged.iterrows(), y)):
            ax.annotate(
                r["shot_id"].replace("shot-", ""),
                (r["depth_m"], yy),
                xytext=(6, -12) if k % 2 == 0 else (-22, 6),
                textcoords="offset points",
            )
    for ax in axes:
        ax.set_ylabel("predicted depth (m)")
    # what filled and open markers mean in (b), in the legend panel (as text in (b) it hid points)
    handles = axes[0].get_legend_handles_labels()[0] + [
        Line2D([], [], color="0.4", ls="none", marker="o", label="(b) filled: known Moh"),
        Line2D(
            [], [], color="0.4", ls="none", marker="o", mfc="none", label="(b) open: Moh 3-7 bar"
        ),
    ]
    grid[1, 1].set_axis_off()
    grid[1, 1].legend(handles=handles, loc="center")
    return fig, pd.DataFrame(rows)


#: Sets shown by :func:`fig_depth_curves`, with their velocity ranges in m/s.
CURVE_SETS = {
    "forrestal1996_62.8MPa_0.478kg": (300.0, 1150.0),
    "frew1998_58.7MPa_0.478kg": (300.0, 1250.0),
    "forrestal1996_51.0MPa_1.6kg": (300.0, 1250.0),
    "frew2006_23MPa_13kg": (100.0, 400.0),
}


#: Styles (and legend labels) of :func:`fig_depth_curves`.
_CURVE_STYLE = {
    "band": {"color": "tab:blue", "alpha": 0.18, "lw": 0, "label": "abrasion, Moh 3-7"},
    "known": {"color": "tab:blue", "lw": 2.0, "label": "abrasion, known Moh"},
    "bound": {"color": "tab:blue", "lw": 0.8, "label": "abrasion, Moh 3 or 7"},
    "rigid": {"color": "black", "lw": 1.2, "label": "rigid (no abrasion)"},
    "forrestal": {"color": "tab:green", "ls": ":", "lw": 1.5, "label": "Forrestal closed form"},
    "paper": {"color": "tab:red", "ls": "--", "lw": 1.2, "label": "paper scheme, known Moh"},
    "measured": {"color": "black", "ls": "none", "marker": "o", "ms": 5, "label": "measured"},
    "flagged": {
        "color": "black",
        "ls": "none",
        "marker": "o",
        "ms": 11,
        "mfc": "none",
        "label": "flagged depth (*)",
    },
}


def depth_curve_data(sets=None, points: int = 16) -> pd.DataFrame:
    """:func:`analysis.studies.validation.velocity_curves` of each set of ``sets`` (default
    :data:`CURVE_SETS`: set -> velocity range in m/s), ``points`` velocities each."""
    sets = CURVE_SETS if sets is None else sets
    return pd.concat(
        [val.velocity_curves(name, np.linspace(v0, v1, points)) for name, (v0, v1) in sets.items()],
        ignore_index=True,
    )


def fig_depth_curves(pred: pd.DataFrame, sets=None, points: int = 16, curves=None):
    """Depth against striking velocity for a few sets: the models and the measured shots.

    Per set (:data:`CURVE_SETS`): rigid procedure, the procedure with abrasion at Moh 3 and 7
    (band shaded; the known Moh drawn bold), the paper's scheme at the known Moh, Forrestal's
    closed form, and the set's measured depths (flagged ones circled). Draws ``curves``
    (:func:`depth_curve_data`, computed from ``sets`` and ``points`` if not given).

    Returns
    -------
    fig, data
        ``data``: dict with ``"curves"`` (:func:`replicate.validation.velocity_curves` of every
        set) and ``"shots"`` (``set``, ``shot_id``, ``striking_velocity_m_s``, ``depth_m``,
        ``marked``).
    """
    sets = CURVE_SETS if sets is None else sets
    curves = depth_curve_data(sets, points) if curves is None else curves
    # one legend below the panels: one inside each hid the curves
    fig, axes = plt.subplots(2, 2, figsize=(FIG_WIDTH_IN, 8.4))
    shots = []
    for ax, name in zip(axes.ravel(), sets):
        c = curves[curves["set"] == name]
        sub = pred[pred["set"] == name]
        moh = sub["mohs"].iloc[0]

        def line(model, c=c):
            return c[c["model"] == model]

        v = line(val.MODELS["rigid"])["striking_velocity_m_s"].to_numpy()
        d3 = line("procedure, abrasion, Moh 3")["depth_m"].to_numpy()
        d7 = line("procedure, abrasion, Moh 7")["depth_m"].to_numpy()
        ax.fill_between(v, d7, d3, **_CURVE_STYLE["band"])
        for m, d in ((3, d3), (7, d7)):
            ax.plot(v, d, **_CURVE_STYLE["known" if m == moh else "bound"])
        ax.plot(v, line(val.MODELS["rigid"])["depth_m"], **_CURVE_STYLE["rigid"])
        ax.plot(v, line(val.MODELS["forrestal"])["depth_m"], **_CURVE_STYLE["forrestal"])
        paper = c[c["model"].str.startswith("paper scheme")]
        if not paper.empty:
            ax.plot(v, paper["depth_m"], **_CURVE_STYLE["paper"])
        ax.plot(sub["striking_velocity_m_s"], sub["depth_m"], zorder=4, **_CURVE_STYLE["measured"])
        flagged = sub[sub["mark"] == "*"]
        ax.plot(
            flagged["striking_velocity_m_s"],
            flagged["depth_m"],
            zorder=4,
            **_CURVE_STYLE["flagged"],
        )
        ax.set_title(f"{name}\n(Moh {'unknown' if np.isnan(moh) else f'{moh:.0f} known'})")
        ax.set_xlabel("striking velocity (m/s)")
        ax.set_ylabel("depth (m)")
        shots.append(
            pd.DataFrame(
                {
                    "set": name,
                    "shot_id": sub["shot_id"],
                    "striking_velocity_m_s": sub["striking_velocity_m_s"],
                    "depth_m": sub["depth_m"],
                    "marked": sub["mark"] == "*",
                }
            )
        )
    handles = [
        Patch(**_CURVE_STYLE["band"]) if key == "band" else Line2D([], [], **style)
        for key, style in _CURVE_STYLE.items()
    ]
    fig.legend(handles=handles, loc="outside lower center", ncols=2)
    return fig, {
        "curves": curves,
        "shots": pd.concat(shots, ignore_index=True),
    }


def fig_peer_laws(peer: pd.DataFrame, noses: dict):
    """Eq. (2) against Silling and Forrestal's Eq. (1) on the same solver.

    (a) Mass loss against striking velocity for cases 3 and 5: the procedure (markers) and the
    exact integral 1 - exp(-p X^q) (lines); (b), (c) final noses at equal mass loss, case 3 and 5.

    Parameters
    ----------
    peer : DataFrame
        :func:`replicate.validation.peer_mass_loss`.
    noses : dict
        :func:`replicate.validation.equal_mass_loss_noses`.

    Returns
    -------
    fig, data
        dict with ``"mass_loss"`` (``case``, ``law``, ``striking_velocity_m_s``, ``mass_loss``,
        ``mass_loss_exact``) and ``"profiles"`` (``case``, ``target_mass_loss``, ``law``,
        ``r_m``, ``h_m``).
    """
    # the mass-loss panel across the top, the two nose panels below it
    fig, mosaic = plt.subplot_mosaic([["a", "a"], ["b", "c"]], figsize=(FIG_WIDTH_IN, 7.0))
    axes = [mosaic["a"], mosaic["b"], mosaic["c"]]
    ax = axes[0]
    colors = {3: "tab:red", 5: "tab:blue"}
    for (number, law), sub in peer.groupby(["case", "law"], sort=False):
        eq1 = law.startswith("Eq. (1)")
        v = sub["striking_velocity_m_s"].to_numpy()
        ax.plot(
            v, 100 * sub["mass_loss_exact"], color=colors[number], ls="--" if eq1 else "-", lw=1.0
        )
        ax.scatter(
            v,
            100 * sub["mass_loss"],
            color=colors[number],
            marker="s" if eq1 else "o",
            s=14,
            facecolors="none" if eq1 else colors[number],
            label=f"case {number}, {law}",
        )
    ax.set_xlabel("striking velocity (m/s)")
    ax.set_ylabel("mass loss (%)")
    ax.set_title("(a) mass loss; lines: 1 - exp(-p X^q)")
    ax.legend(loc="upper left")
    prof = noses["profiles"]
    ml_colors = dict(
        zip(sorted(prof["target_mass_loss"].unique()), ["tab:orange", "tab:purple", "tab:brown"])
    )
    for ax, number, tag in ((axes[1], 3, "(b)"), (axes[2], 5, "(c)")):
        sub = prof[prof["case"] == number]
        intact = sub[sub["law"] == "intact"].drop_duplicates("r_m")
        ax.plot(
            1e3 * intact["h_m"], 1e3 * intact["r_m"], color="grey", ls=":", lw=1.0, label="intact"
        )
        for (ml, law), s in sub[sub["law"] != "intact"].groupby(
            ["target_mass_loss", "law"], sort=False
        ):
            eq1 = law.startswith("Eq. (1)")
            ax.plot(
                1e3 * s["h_m"],
                1e3 * s["r_m"],
                color=ml_colors[ml],
                ls="--" if eq1 else "-",
                lw=1.4 if eq1 else 1.0,
                label=f"{100 * ml:.0f} %: {law.split(':')[0]}",
            )
        ax.set_xlabel("h from the original tip (mm)")
        ax.set_ylabel("radius r (mm)")
        ax.set_title(f"{tag} case {number}, equal mass loss")
        ax.legend(loc="lower right")
    data = {
        "mass_loss": peer[["case", "law", "striking_velocity_m_s", "mass_loss", "mass_loss_exact"]],
        "profiles": prof[["case", "target_mass_loss", "law", "r_m", "h_m"]],
    }
    return fig, data


def fig_friction(study: dict, convergence: pd.DataFrame):
    """Friction: depth ratio, mass loss, noses and the grid check (2 x 2 panels).

    (a) depth with friction over the depth without, against velocity (paper's scheme; case 3
    solid, case 5 dashed; thin grey: rigid); (b) mass loss against velocity (every mu; the
    default scheme); (c) final noses at the nose velocity, case 3, both schemes; (d) depth
    against the number of nodes for each mu and scheme (:func:`replicate.validation.friction_convergence`).

    Parameters
    ----------
    study : dict
        :func:`replicate.validation.friction_study`.
    convergence : DataFrame
        :func:`replicate.validation.friction_convergence`.

    Returns
    -------
    fig, data
        dict with ``"summary"``, ``"profiles"`` (case 3) and ``"convergence"`` as plotted.
    """
    # the colours (mu) in one legend below the panels, each
    # panel's own legend names only its line styles or markers, so that none hides the curves
    fig, axes = plt.subplots(2, 2, figsize=(FIG_WIDTH_IN, 8.0))
    summ, prof = study["summary"], study["profiles"]
    mus = [m for m in sorted(summ["friction"].unique()) if m > 0]
    cmap = dict(zip(mus, ["tab:green", "tab:orange", "tab:red", "tab:purple"]))
    schemes = {"godunov": ("-", "default scheme"), "paper": ("--", "paper scheme")}
    ax = axes[0, 0]
    for number, ls in ((3, "-"), (5, "--")):
        for mu in mus:
            s = summ[
                (summ["scheme"] == "paper") & (summ["case"] == number) & (summ["friction"] == mu)
            ]
            ax.plot(
                s["striking_velocity_m_s"],
                s["depth_ratio"],
                color=cmap[mu],
                ls=ls,
                marker="o",
                ms=3,
            )
            ax.plot(
                s["striking_velocity_m_s"],
                s["depth_rigid_ratio"],
                color=cmap[mu],
                ls=ls,
                lw=0.6,
                alpha=0.6,
            )
    ax.set_xlabel("striking velocity (m/s)")
    ax.set_ylabel("depth / depth at mu = 0")
    ax.set_title("(a) paper scheme")
    ax.legend(
        handles=[
            Line2D([], [], color="0.3", ls="-", marker="o", ms=3, label="case 3"),
            Line2D([], [], color="0.3", ls="--", marker="o", ms=3, label="case 5"),
            Line2D([], [], color="0.3", lw=0.6, label="rigid projectile"),
        ],
        loc="best",
    )
    ax = axes[0, 1]
    for number, marker in ((3, "o"), (5, "s")):
        for mu in sorted(summ["friction"].unique()):
            s = summ[
                (summ["scheme"] == "godunov") & (summ["case"] == number) & (summ["friction"] == mu)
            ]
            ax.scatter(
                s["striking_velocity_m_s"],
                100 * s["mass_loss"],
                marker=marker,
                s=60 - 200 * mu,
                facecolors="none",
                edgecolors=cmap.get(mu, "black"),
            )
        s = summ[(summ["scheme"] == "godunov") & (summ["case"] == number) & (summ["friction"] == 0)]
        ax.plot(s["striking_velocity_m_s"], 100 * s["mass_loss_exact"], color="grey", lw=0.8)
    ax.set_xlabel("striking velocity (m/s)")
    ax.set_ylabel("mass loss (%)")
    ax.set_title("(b) default scheme")
    ax.legend(
        handles=[
            Line2D([], [], color="0.3", ls="none", marker="o", mfc="none", label="case 3"),
            Line2D([], [], color="0.3", ls="none", marker="s", mfc="none", label="case 5"),
            Line2D([], [], color="grey", lw=0.8, label="1 - exp(-p X^q)"),
        ],
        loc="best",
    )
    ax = axes[1, 0]
    p3 = prof[prof["case"] == 3]
    intact = p3[p3["friction"].isna() & (p3["scheme"] == "godunov")]
    ax.plot(1e3 * intact["h_m"], 1e3 * intact["r_m"], color="grey", ls=":", label="intact")
    for scheme, (ls, _) in schemes.items():
        for mu in sorted(summ["friction"].unique()):
            s = p3[(p3["scheme"] == scheme) & (p3["friction"] == mu)]
            ax.plot(1e3 * s["h_m"], 1e3 * s["r_m"], color=cmap.get(mu, "black"), ls=ls, lw=1.0)
    v_nose = p3["striking_velocity_m_s"].iloc[0]
    ax.set_xlabel("h from the original tip (mm)")
    ax.set_ylabel("radius r (mm)")
    ax.set_title(f"(c) case 3 noses, {v_nose:.0f} m/s")
    style_handles = [
        Line2D([], [], color="0.3", ls=ls, label=name) for ls, name in schemes.values()
    ]
    # upper left: the noses start on the axis and reach the shank radius further back
    ax.legend(handles=[*ax.get_legend_handles_labels()[0], *style_handles], loc="upper left")
    ax = axes[1, 1]
    for (scheme, mu), s in convergence.groupby(["scheme", "friction"], sort=False):
        ax.plot(
            s["nodes"],
            s["depth_m"],
            color=cmap.get(mu, "black"),
            ls=schemes[scheme][0],
            marker="o",
            ms=3,
        )
    ax.set_xscale("log", base=2)
    ax.set_xlabel("nodes on the nose")
    ax.set_ylabel("depth (m)")
    lo, hi = convergence["depth_m"].min(), convergence["depth_m"].max()
    span = max(hi - lo, 0.05 * hi)
    ax.set_ylim(lo - 0.1 * span, hi + 0.45 * span)
    ax.set_title(
        f"(d) grid, case {convergence['case'].iloc[0]}, "
        f"{convergence['striking_velocity_m_s'].iloc[0]:.0f} m/s"
    )
    ax.legend(handles=style_handles, loc="upper center")
    colours = [
        Line2D([], [], color=cmap.get(mu, "black"), label=f"mu = {mu:g}")
        for mu in sorted(summ["friction"].unique())
    ]
    fig.legend(handles=colours, loc="outside lower center", ncols=len(colours))
    return fig, {"summary": summ, "profiles": p3, "convergence": convergence}


def fig_sensitivity(el: pd.DataFrame, step: float = 0.01):
    """Ranked elasticities of depth (a) and mass loss (b) at one velocity, both cases and schemes.

    Bars for case 3 and 5 with the default scheme (solid) and the paper's scheme (hatched),
    inputs ranked by the largest absolute elasticity of the panel.

    Parameters
    ----------
    el : DataFrame
        :func:`replicate.validation.elasticities`.
    step : float
        Which relative step to plot.

    Returns
    -------
    fig, data
        ``data``: ``panel``, ``input``, ``scheme``, ``case``, ``step``, ``elasticity`` as plotted
        (rank order within a panel).
    """
    sub = el[np.isclose(el["step"], step)]
    # one legend below both panels
    fig, axes = plt.subplots(1, 2, figsize=(FIG_WIDTH_IN, 6.4))
    combos = [(s, c) for s in sub["scheme"].unique() for c in sorted(sub["case"].unique())]
    colors = {3: "tab:red", 5: "tab:blue"}
    width = 0.8 / len(combos)
    rows = []
    for ax, col, title in (
        (axes[0], "elasticity_depth", "(a) depth"),
        (axes[1], "elasticity_mass_loss", "(b) mass loss"),
    ):
        rank = sub.groupby("input")[col].apply(lambda x: x.abs().max()).sort_values(ascending=True)
        order = list(rank.index)
        for k, (scheme, number) in enumerate(combos):
            s = (
                sub[(sub["scheme"] == scheme) & (sub["case"] == number)]
                .set_index("input")
                .loc[order]
            )
            y = np.arange(len(order)) + (k - (len(combos) - 1) / 2) * width
            ax.barh(
                y,
                s[col],
                height=width,
                color=colors[number],
                alpha=1.0 if scheme == "godunov" else 0.45,
                hatch=None if scheme == "godunov" else "///",
                edgecolor="black",
                lw=0.3,
                label=f"case {number}, {scheme}",
            )
            for name, e in zip(order, s[col]):
                rows.append(
                    {
                        "panel": title,
                        "input": name,
                        "scheme": scheme,
                        "case": number,
                        "step": step,
                        "elasticity": e,
                    }
                )
        ax.set_yticks(np.arange(len(order)))
        ax.set_yticklabels(order)
        ax.axvline(0.0, color="black", lw=0.8)
        ax.set_xlabel("elasticity d ln y / d ln x")
        ax.set_title(title)
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", ncols=2)
    return fig, pd.DataFrame(rows)
