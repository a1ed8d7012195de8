"""Figures of the "is it an artefact?" study (:mod:`analysis.studies.artefact`) and
:func:`html_table`, the chapters' compact HTML tables.

Each function returns ``(fig, data)``, ``data`` the DataFrame of what is drawn (SI units in
unit-suffixed columns); the figures show noses in mm.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from analysis.admissibility import hamiltonian, tip_slope
from matplotlib.patches import Patch

from replicate.cases import case
from replicate.procedure import LAWS
from replicate.procedure import SCHEMES as _SCHEMES

from ._common import _MM, STYLES, figure, handle, legend_below, shades, st

_NODE_MARKERS = {64: "o", 128: "s", 256: "^"}
_SHANK_MM = 8.0  # shank drawn behind each nose, mm
#: Style key (:data:`analysis.figures._common.STYLES`) and legend label of each variant.
_VARIANTS = {
    "default, Eq. (7)": ("godunov", "Godunov, Eq. (7)"),
    "default, sliding law": ("sliding", "Godunov, sliding law"),
    "paper, mirror tip": ("paper", "paper's, as printed"),
    "paper, one-sided tip": ("paper_one_sided", "paper's, one-sided tip"),
    "paper, remesh tip": ("paper_remesh", "paper's, remeshed tip"),
}


def html_table(table: pd.DataFrame, columns: dict | None = None, na_rep: str = "NaN") -> str:
    """``table`` as an HTML table without its index, in stable text (which nbval compares).

    ``columns`` (default: every column, as ``str``) maps each column shown to its header, or to
    ``(header, format string)`` or ``(header, format string, scale)`` (e.g. 100 for percent);
    a missing value in a formatted column is shown as ``na_rep``."""
    shown, formatters = pd.DataFrame(index=table.index), {}
    for name, spec in (columns or {c: c for c in table.columns}).items():
        header, fmt, *scale = spec if isinstance(spec, tuple) else (spec, None)
        shown[header] = table[name] * scale[0] if scale else table[name]
        formatters[header] = fmt.format if fmt else str
    kw = {"index": False, "border": 0, "classes": "dataframe", "na_rep": na_rep}
    return shown.to_html(formatters=formatters, **kw)


def _silhouette(ax, x0, r, h, length, top_label, bottom_label, **fill):
    """A nose (tip up) centred on x0 mm: the contour (r, h) in m mirrored about the axis."""
    r_mm, h_mm = r * _MM, h * _MM
    top = length * _MM + _SHANK_MM
    xs = np.r_[x0 - r_mm[::-1], x0 + r_mm, x0 + r_mm[-1], x0 - r_mm[-1]]
    ys = -np.r_[h_mm[::-1], h_mm, top, top]
    ax.fill(xs, ys, edgecolor="black", lw=0.8, alpha=0.85, **fill)
    ax.text(x0, 4.0, top_label, ha="center", va="bottom")
    ax.text(x0, -top - 3.0, bottom_label, ha="center", va="top")


def noses_figure(runs: pd.DataFrame, noses: pd.DataFrame, nodes: int = 128):
    """Final noses of :func:`analysis.studies.artefact.variant_runs` at ``nodes``, one row per case:
    the intact ogive with the rigid depth, then each variant (colour and legend :data:`_VARIANTS`)
    with its depth (m) and abrasion effect; invalid runs hatched grey. Data: the drawn rows."""
    sel = runs[runs["nodes"] == nodes].reset_index(drop=True)
    cases = sorted(sel["case"].unique())
    width = 1 + sel.groupby("case").size().max()
    p0 = case(cases[0]).projectile
    spacing = 2.9 * p0.diameter * _MM
    # equal aspect: the row height follows from the drawn extent (mm) at the figure's width
    extent = (p0.nose_length * _MM + _SHANK_MM + 58.0) / (width * spacing)
    fig, axes = figure(len(cases), 1, len(cases) * 5.4 * extent + 1.0)
    for ax, n in zip(axes[:, 0], cases):
        p, g = case(n).projectile, sel[sel["case"] == n]
        h0 = np.linspace(0.0, p.nose_length, 200)
        rigid = f"intact\n{g['rigid_depth_m'].iloc[0]:.2f} m"
        speed = f"case {n}\n{g['striking_velocity_m_s'].iloc[0]:.0f} m/s"
        _silhouette(ax, 0.0, p.nose_radius(h0), h0, p.nose_length, speed, rigid, facecolor="0.85")
        for i, row in enumerate(g.itertuples(), start=1):
            mask = (noses["case"] == n) & (noses["variant"] == row.variant)
            nose = noses[mask & (noses["nodes"] == nodes)]
            key = _VARIANTS[row.variant][0]
            bottom = f"{row.depth_m:.2f} m\n{100 * row.abrasion_effect:+.1f} %"
            fill = {"facecolor": STYLES[key]["color"], "gid": key}
            if not row.valid:
                bottom += "\ninvalid"
                fill = {"facecolor": "0.6", "hatch": "//", "gid": "invalid"}
            r, h = nose["r_m"].to_numpy(), nose["h_m"].to_numpy()
            _silhouette(ax, i * spacing, r, h, p.nose_length, f"({i})", bottom, **fill)
        bottom = -(p.nose_length * _MM + _SHANK_MM) - 38.0
        ax.set(aspect="equal", xlim=(-0.5 * spacing, (width - 0.5) * spacing), ylim=(bottom, 14.0))
        ax.axis("off")
    variants = [_VARIANTS[v] for v in dict.fromkeys(sel["variant"])]
    handles = [
        Patch(facecolor=STYLES[k]["color"], label=f"({i}) {label}", gid=k)
        for i, (k, label) in enumerate(variants, start=1)
    ]
    legend_below(fig, handles, ncols=2, handlelength=1.2)
    return fig, sel


def rounded_tip_figure(runs: pd.DataFrame):
    """Depth against tip radius (:func:`analysis.studies.artefact.rounded_tip_runs`), one panel
    per case; colour: the scheme, markers: node counts, grey crosses: invalid runs."""
    cases = sorted(runs["case"].unique())
    fig, axes = figure(len(cases), 1, 2.6 * len(cases) + 1.6, sharex=True)
    for ax, n in zip(axes[:, 0], cases):
        g = runs[runs["case"] == n]
        for (scheme, count), d in g.groupby(["scheme", "nodes"], sort=True):
            d = d.sort_values("tip_radius_m")
            ok, bad = d[d["valid"]], d[~d["valid"]]
            marker = _NODE_MARKERS.get(count, "o")
            kw = st(scheme, marker=marker, ms=6, lw=1, mfc="none", alpha=0.85)
            ax.plot(ok["tip_radius_m"] * _MM, ok["depth_m"], **kw)
            kw = st("invalid", ls="none", marker="x", ms=8)
            ax.plot(bad["tip_radius_m"] * _MM, bad["depth_m"], **kw)
        ax.set(title=f"case {n}, {g['striking_velocity_m_s'].iloc[0]:.0f} m/s", ylabel="depth (m)")
    axes[-1, 0].set_xlabel("tip radius (mm)")
    kw = {"ls": "none", "color": "0.3", "mfc": "none", "gid": None}
    schemes = [handle(s) for s in _SCHEMES]
    nodes = [
        handle("invalid", marker=m, label=f"{k} nodes", **kw) for k, m in _NODE_MARKERS.items()
    ]
    invalid = handle("invalid", ls="none", marker="x", label="invalid run")
    legend_below(fig, [*schemes, *nodes, invalid], ncols=2)
    return fig, runs


_LAW = {"paper": ("eq7", "Eq. (7)"), "sliding": ("sliding", "sliding law")}


def hamiltonian_figure(case_number: int = 3, velocities=(200.0, 600.0, 1000.0)):
    """H(theta) / H(theta_0) for each local wear law (one panel each, stacked), frictionless.

    H is the axial recession speed of a surface element whose tangent makes the angle theta with
    the axis (:func:`analysis.admissibility.hamiltonian`, slope s = cot theta); theta_0 is the
    ogive's angle at the tip (dotted line) and 90 degrees a face normal to the axis. A curve above
    1 between theta_0 and 90 degrees means the face outruns the flank: the tip blunts. Shades of
    the law's colour: the striking velocities (m/s), light to dark. Data: the ratio per law,
    velocity and angle (rad).
    """
    c = case(case_number)
    p = c.projectile
    theta = np.linspace(np.radians(5.0), 0.5 * np.pi, 300)
    slope = 1.0 / np.tan(theta)
    slope[-1] = 0.0
    rows = []
    fig, axes = figure(len(LAWS), 1, 2.7 * len(LAWS) + 0.6, sharex=True)
    for ax, law in zip(axes[:, 0], LAWS):
        key, title = _LAW[law]
        for v, colour in zip(velocities, shades(key, len(velocities))):
            h = hamiltonian(slope, v, p, c.target, c.forcing, law=law)
            h0 = float(hamiltonian(tip_slope(p), v, p, c.target, c.forcing, law=law))
            ax.plot(np.degrees(theta), h / h0, **st(key, color=colour, label=f"{v:.0f} m/s"))
            row = {"law": law, "striking_velocity_m_s": v, "theta_rad": theta, "ratio": h / h0}
            rows.append(pd.DataFrame(row))
        ax.axvline(np.degrees(float(p.tip_angle)), color="0.3", ls=":", lw=1)
        ax.axhline(1.0, color="0.3", lw=0.8)
        ax.set_title(title, loc="left")
        ax.set(ylabel=r"$H / H(\theta_0)$", ylim=(0.0, 3.0))  # the sliding law's rise cut off
    axes[-1, 0].set_xlabel(r"angle $\theta$ to the axis (deg)")
    keys = [_LAW[law][0] for law in LAWS]
    handles = [tuple(handle(k, color=shades(k, len(velocities))[i]) for k in keys)
               for i in range(len(velocities))]  # fmt: skip
    labels = [f"{v:.0f} m/s" for v in velocities]
    legend_below(fig, handles, ncols=len(velocities), labels=labels)
    return fig, pd.concat(rows, ignore_index=True)


def rounded_noses_figure(noses: pd.DataFrame):
    """Final nose contours of :func:`analysis.studies.artefact.rounded_tip_noses`, r against h
    (mm, from the initial tip): one panel per scheme, one line per initial tip radius (shades of the
    scheme's colour, darker for larger radii; grey dotted: invalid runs)."""
    fig, axes = figure(2, 1, 5.6, sharex=True, sharey=True)
    radii = sorted(noses["tip_radius_m"].unique())
    for ax, scheme in zip(axes[:, 0], _SCHEMES):
        for b, colour in zip(radii, shades(scheme, len(radii))):
            d = noses[(noses["scheme"] == scheme) & (noses["tip_radius_m"] == b)]
            kw = st(scheme, color=colour, lw=1.6) if d["valid"].all() else st("invalid", lw=1.6)
            ax.plot(d["h_m"] * _MM, d["r_m"] * _MM, **kw)
        ax.set_title(STYLES[scheme]["label"], loc="left")
        ax.set_ylabel("$r$ (mm)")
    axes[-1, 0].set_xlabel("$h$ from the initial tip (mm)")
    handles = [tuple(handle(s, color=shades(s, len(radii))[k], lw=1.6) for s in _SCHEMES)
               for k in range(len(radii))]  # fmt: skip
    labels = [f"tip radius {b * _MM:g} mm" for b in radii]
    if not noses["valid"].all():
        handles.append(handle("invalid", lw=1.6))
        labels.append("invalid run")
    legend_below(fig, handles, ncols=2, labels=labels)
    return fig, noses
