"""Figures of the "is it an artefact?" study (:mod:`analysis.studies.artefact`).

:func:`noses_figure`
    The same projectile after the same shot under each scheme, tip rule and wear law: the final
    noses side by side, each with its depth and abrasion effect.
:func:`rounded_tip_figure`
    Depth against the tip radius of the initial nose, both schemes, three node counts.
:func:`rounded_noses_figure`
    The final noses of both schemes started from rounded tips.
:func:`hamiltonian_figure`
    The recession speed H of a surface element against its angle to the axis, for each local wear
    law: whether a face normal to the axis outruns the flank at the tip (blunting).
:func:`html_table`
    A compact HTML table (no index, fixed formats) for the chapters.

Each function returns ``(fig, data)``, ``data`` the DataFrame of what is drawn (SI units in
unit-suffixed columns); the figures show millimetres for the noses. Invalid runs
(``valid`` False) are drawn hatched in grey or as crosses, and say so in the legend.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from analysis.admissibility import LOCAL_LAWS, hamiltonian, tip_slope
from matplotlib.lines import Line2D

from replicate.cases import case

from ._common import FIG_WIDTH_IN

__all__ = [
    "hamiltonian_figure",
    "html_table",
    "noses_figure",
    "rounded_noses_figure",
    "rounded_tip_figure",
]

_MM = 1e3
_SCHEME_COLOR = {"godunov": "tab:red", "paper": "tab:blue"}
_NODE_MARKERS = {64: "o", 128: "s", 256: "^"}
_SHANK_MM = 8.0  # shank drawn behind each nose, mm


def html_table(table: pd.DataFrame, formats: dict | None = None) -> str:
    """``table`` as an HTML table without its index, each column formatted by ``formats``
    (a format string such as ``"{:.3f}"`` per column name; others as ``str``), so that the
    output is stable text (nbval compares it)."""
    formats = formats or {}
    formatters = {c: (formats[c].format if c in formats else str) for c in table.columns}
    return table.to_html(
        index=False, formatters=formatters, border=0, classes="dataframe", escape=True
    )


def _silhouette(ax, x0, r, h, length, color, hatch, label_top, label_bottom):
    """A nose (tip up) centred on x0 mm: the contour (r, h) in m mirrored about the axis."""
    r_mm, h_mm = r * _MM, h * _MM
    top = length * _MM + _SHANK_MM
    xs = np.r_[x0 - r_mm[::-1], x0 + r_mm, x0 + r_mm[-1], x0 - r_mm[-1]]
    ys = -np.r_[h_mm[::-1], h_mm, top, top]
    ax.fill(xs, ys, facecolor=color, edgecolor="black", lw=0.8, hatch=hatch, alpha=0.85)
    ax.text(x0, 4.0, label_top, ha="center", va="bottom")
    ax.text(x0, -top - 3.0, label_bottom, ha="center", va="top")


def noses_figure(runs: pd.DataFrame, noses: pd.DataFrame, nodes: int = 128):
    """Final noses of :func:`analysis.studies.artefact.variant_runs` at ``nodes``, one row per case.

    The intact ogive comes first with the rigid depth; each variant is labelled with its depth
    (m) and its abrasion effect (depth / rigid depth - 1). Invalid runs are hatched in grey.

    Returns
    -------
    fig, data
        ``data``: the drawn rows of ``runs`` (``case``, ``variant``, ``depth_m``,
        ``abrasion_effect``, ``valid``, ...).
    """
    sel = runs[runs["nodes"] == nodes].reset_index(drop=True)
    cases = sorted(sel["case"].unique())
    width = 1 + sel.groupby("case").size().max()
    p0 = case(cases[0]).projectile
    # equal aspect: the row height follows from the drawn extent (mm) at the figure's width
    extent = (p0.nose_length * _MM + _SHANK_MM + 38.0) / (width * 2.7 * p0.diameter * _MM)
    fig, axes = plt.subplots(
        len(cases),
        1,
        figsize=(FIG_WIDTH_IN, len(cases) * (FIG_WIDTH_IN * extent + 0.4)),
        squeeze=False,
    )
    for ax, n in zip(axes[:, 0], cases):
        c = case(n)
        p = c.projectile
        g = sel[sel["case"] == n]
        spacing = 2.7 * p.diameter * _MM
        h0 = np.linspace(0.0, p.nose_length, 200)
        v = g["striking_velocity_m_s"].iloc[0]
        _silhouette(
            ax,
            0.0,
            p.nose_radius(h0),
            h0,
            p.nose_length,
            "0.85",
            None,
            f"case {n}\n{v:.0f} m/s",
            f"intact, rigid\n{g['rigid_depth_m'].iloc[0]:.3f} m",
        )
        for i, row in enumerate(g.itertuples(), start=1):
            nose = noses[
                (noses["case"] == n) & (noses["variant"] == row.variant) & (noses["nodes"] == nodes)
            ]
            top = row.variant.replace(", ", "\n")
            bottom = f"{row.depth_m:.3f} m\n{100 * row.abrasion_effect:+.1f} %"
            if not row.valid:
                bottom += "\ninvalid"
            color = _SCHEME_COLOR[row.scheme] if row.valid else "0.6"
            _silhouette(
                ax,
                i * spacing,
                nose["r_m"].to_numpy(),
                nose["h_m"].to_numpy(),
                p.nose_length,
                color,
                None if row.valid else "//",
                top,
                bottom,
            )
        ax.set_aspect("equal")
        ax.set_xlim(-0.6 * spacing, (width - 0.4) * spacing)
        ax.set_ylim(-(p.nose_length * _MM + _SHANK_MM) - 22.0, 16.0)
        ax.axis("off")
    return fig, sel


def rounded_tip_figure(runs: pd.DataFrame):
    """Depth against tip radius (:func:`analysis.studies.artefact.rounded_tip_runs`).

    One panel per case; red: default scheme, blue: paper scheme; markers: node counts; crosses
    without a line: invalid runs.

    Returns
    -------
    fig, data
        ``data``: ``runs`` as drawn.
    """
    cases = sorted(runs["case"].unique())
    fig, axes = plt.subplots(
        1, len(cases), figsize=(FIG_WIDTH_IN, 4.0), squeeze=False, sharey=False
    )
    for ax, n in zip(axes[0], cases):
        g = runs[runs["case"] == n]
        for (scheme, count), d in g.groupby(["scheme", "nodes"], sort=True):
            d = d.sort_values("tip_radius_m")
            ok = d[d["valid"]]
            bad = d[~d["valid"]]
            marker = _NODE_MARKERS.get(count, "o")
            ax.plot(
                ok["tip_radius_m"] * _MM,
                ok["depth_m"],
                marker=marker,
                ms=5,
                lw=1,
                color=_SCHEME_COLOR[scheme],
                alpha=0.8,
                mfc="none",
            )
            ax.plot(
                bad["tip_radius_m"] * _MM, bad["depth_m"], "x", ms=7, color=_SCHEME_COLOR[scheme]
            )
        ax.set_xlabel("tip radius (mm)")
    axes[0, 0].set_ylabel("depth (m)")
    handles = [
        Line2D([], [], color=c, lw=1, label=s)
        for s, c in (
            ("default scheme", _SCHEME_COLOR["godunov"]),
            ("paper scheme", _SCHEME_COLOR["paper"]),
        )
    ]
    handles += [
        Line2D([], [], color="0.3", marker=m, mfc="none", ls="none", label=f"{k} nodes")
        for k, m in _NODE_MARKERS.items()
    ]
    handles.append(Line2D([], [], color="0.3", marker="x", ls="none", label="invalid run"))
    fig.legend(handles=handles, loc="outside lower center", ncol=3)
    return fig, runs


_LAW_TITLE = {"paper": "Eq. (7)", "sliding": "sliding work"}


def hamiltonian_figure(case_number: int = 3, velocities=(200.0, 600.0, 1000.0)):
    """H(theta) / H(theta_0) for each local wear law (one panel each), frictionless.

    H is the axial recession speed of a surface element whose tangent makes the angle theta with
    the axis (:func:`analysis.admissibility.hamiltonian`, slope s = cot theta); theta_0 is the
    ogive's angle at the tip (dotted line) and 90 degrees a face normal to the axis. A curve above
    1 between theta_0 and 90 degrees means the face outruns the flank: the tip blunts.

    Returns
    -------
    fig, data
        ``data``: ``law``, ``striking_velocity_m_s``, ``theta_rad``, ``ratio`` (H / H(theta_0)).
    """
    c = case(case_number)
    p = c.projectile
    theta0 = float(p.tip_angle)
    theta = np.linspace(np.radians(5.0), 0.5 * np.pi, 300)
    slope = 1.0 / np.tan(theta)
    slope[-1] = 0.0
    rows = []
    fig, axes = plt.subplots(
        1, len(LOCAL_LAWS), figsize=(FIG_WIDTH_IN, 3.8), sharey=True, squeeze=False
    )
    for ax, law in zip(axes[0], LOCAL_LAWS):
        for v in velocities:
            h = hamiltonian(slope, v, p, c.target, c.forcing, law=law)
            h0 = float(hamiltonian(tip_slope(p), v, p, c.target, c.forcing, law=law))
            ratio = h / h0
            ax.plot(np.degrees(theta), ratio, label=f"{v:.0f} m/s")
            rows.append(
                pd.DataFrame(
                    {"law": law, "striking_velocity_m_s": v, "theta_rad": theta, "ratio": ratio}
                )
            )
        ax.axvline(np.degrees(theta0), color="0.3", ls=":", lw=1)
        ax.axhline(1.0, color="0.3", lw=0.8)
        ax.set_title(_LAW_TITLE.get(law, law), loc="left")
        ax.set_xlabel("angle to the axis (deg)")
    axes[0, 0].set_ylim(0.0, 3.0)  # the sliding law's rise towards the axis is cut off
    axes[0, 0].set_ylabel("H / H at the tip's flank")
    axes[0, 0].legend(loc="upper left")
    return fig, pd.concat(rows, ignore_index=True)


_SCHEME_TITLE = {"godunov": "default scheme", "paper": "paper scheme"}


def rounded_noses_figure(noses: pd.DataFrame):
    """Final nose contours of :func:`analysis.studies.artefact.rounded_tip_noses`.

    One panel per scheme (default left, paper right), one line per initial tip radius; r (mm)
    against h (mm, from the tip of the initial nose); dashed: invalid runs.

    Returns
    -------
    fig, data
        ``data``: ``noses`` as drawn.
    """
    fig, axes = plt.subplots(1, 2, figsize=(FIG_WIDTH_IN, 3.8), sharey=True, squeeze=False)
    radii = sorted(noses["tip_radius_m"].unique())
    colors = plt.cm.viridis(np.linspace(0.0, 0.85, len(radii)))
    for ax, scheme in zip(axes[0], ("godunov", "paper")):
        for b, color in zip(radii, colors):
            d = noses[(noses["scheme"] == scheme) & (noses["tip_radius_m"] == b)]
            ls = "-" if d["valid"].all() else "--"
            label = f"{b * _MM:g} mm" + ("" if d["valid"].all() else " (invalid)")
            ax.plot(d["h_m"] * _MM, d["r_m"] * _MM, ls=ls, color=color, lw=1.5, label=label)
        ax.set_title(_SCHEME_TITLE[scheme], loc="left")
        ax.set_xlabel("h (mm)")
        ax.legend(title="tip radius", loc="lower right" if scheme == "godunov" else "upper left")
    axes[0, 0].set_ylabel("r (mm)")
    return fig, noses
