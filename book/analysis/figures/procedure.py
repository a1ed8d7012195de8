"""Figures of the procedure chapter: the paper's Fig. 3 (Eqs. (8)-(22)) and the book's checks.

Every figure function returns ``(fig, data)``, data being a DataFrame (or a dict of DataFrames) of
exactly what was plotted, SI units in unit-suffixed columns.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.lines import Line2D
from matplotlib.patches import Arc

from replicate.cases import case as _case
from replicate.closed_form import rigid_depth
from replicate.laws import mass_loss_exact
from replicate.procedure import SCHEMES, simulate
from replicate.schemes import paper as _lg

from ._common import (
    _MM,
    CASE_MARKER,
    STYLES,
    _axes,
    _sweep,
    _velocity_array,
    case_handles,
    figure,
    handle,
    legend_below,
    shades,
    st,
)

#: Striking velocities of the verification in m/s: 200-1500 m/s by 100.
CHECK_VELOCITIES = np.linspace(200.0, 1500.0, 14)


def fig3(case_number: int = 3, nodes: int = 6, node: int = 2):
    """The paper's Fig. 3: global (X, Z) and local (r, h) coordinates of the CRH-3 ogive nose.

    The projectile with its tip at a depth of 1.1 nose lengths, the paper scheme's initial node
    contour (``nodes`` segments), segment j = ``node`` with its angle theta_j (Eq. (16)) and the
    inward normal at node j+1 (Eqs. (11)-(12)) along which the node moves at v_a (Eqs. (13)-(15)).
    Data: ``"contour"``, ``"nodes"`` (h, r, Z, X in m; theta_j and the Eq. (11) angle in rad) and
    ``"vectors"`` (the arrows drawn).
    """
    proj = _case(case_number).projectile
    if not (isinstance(node, int) and 0 <= node < nodes - 1):
        raise ValueError(f"node must be an integer from 0 to {nodes - 2}, got {node!r}")
    a, l = proj.radius, proj.nose_length
    z_tip, shank = 1.1 * l, 1.0 * proj.diameter
    h_nose = np.linspace(0.0, l, 201)
    r_nose = proj.nose_radius(h_nose)
    r_nose[-1] = a
    frames = []
    for part, hh, rr in (("nose", h_nose, r_nose), ("shank", np.r_[l, l + shank], np.r_[a, a])):
        for side in (1, -1):
            frame = {"part": part, "side": side, "h_m": hh, "r_m": rr, "Z_m": z_tip - hh}
            frames.append(pd.DataFrame(frame).assign(X_m=side * rr))
    contour = pd.concat(frames, ignore_index=True)
    cont = _lg.Contour(proj, nodes)
    rn, hn = cont.r, cont.h
    phi = _lg.node_angles(rn, hn)
    theta = np.append(np.arctan2(np.diff(rn), np.diff(hn)), np.nan)
    node_table = pd.DataFrame({"node": np.arange(rn.size), "h_m": hn, "r_m": rn, "Z_m": z_tip - hn})
    node_table = node_table.assign(X_m=rn, segment_angle_rad=theta, node_angle_rad=phi)

    fig, ax = _axes(None, 4.4)
    mm, blue = _MM, STYLES["paper"]["color"]
    zmax = (z_tip + 0.3 * l) * mm
    ax.axvspan(0.0, zmax, color="0.9", zorder=0)
    ax.axvline(0.0, color="0.3", lw=1.0)
    ax.text(0.97 * zmax, 1.9 * a * mm, "target", ha="right", va="center", color="0.35")
    for _, d in contour.groupby(["part", "side"], sort=False):
        ax.plot(d["Z_m"] * mm, d["X_m"] * mm, color="k", lw=1.4)
    ax.plot([(z_tip - l - shank) * mm] * 2, [-a * mm, a * mm], color="k", lw=0.8, ls=":")
    ax.plot([(z_tip - l) * mm] * 2, [-a * mm, a * mm], color="0.5", lw=0.6, ls="--")
    ax.axhline(0.0, color="0.5", lw=0.6, ls="-.", zorder=1)
    label = f"nodes of the paper's scheme ({nodes} segments)"
    ax.plot(node_table["Z_m"] * mm, node_table["X_m"] * mm, "o", color=blue, ms=4.5, zorder=3,
            gid="paper", label=label)  # fmt: skip
    pj, pk = node_table.iloc[node], node_table.iloc[node + 1]
    zj, xj, zk, xk = pj["Z_m"] * mm, pj["X_m"] * mm, pk["Z_m"] * mm, pk["X_m"] * mm
    ax.plot([zj, zk], [xj, xk], color=blue, lw=2.4, zorder=2)
    line = {"arrowstyle": "-", "color": blue, "lw": 0.6}
    ax.annotate("node j", (zj, xj), (zj + 3.0, xj + 3.5), color=blue, arrowprops=line)
    ax.annotate("node j+1", (zk, xk), (zk - 1, xk + 4.5), color=blue, ha="center", arrowprops=line)
    # theta_j: between the segment j -> j+1 and the axis direction towards the tail (-Z)
    ref = 1.15 * (zj - zk)
    ax.plot([zj, zj - ref], [xj, xj], color=blue, lw=0.8, ls="--")
    th = np.degrees(theta[node])
    ax.add_patch(Arc((zj, xj), 1.5 * ref, 1.5 * ref, theta1=180.0 - th, theta2=180.0, color=blue))
    ax.text(zj - 0.6 * ref, xj - 0.4, r"$\theta_j$", color=blue, ha="center", va="top")
    # inward normal at node j+1: (dh, dr) = (sin phi, -cos phi), so dZ = -sin phi, dX = -cos phi
    nz, nx = -np.sin(phi[node + 1]) * 0.5 * a, -np.cos(phi[node + 1]) * 0.5 * a
    vectors = [
        ("inward normal, v_a", pk["Z_m"], pk["X_m"], nz, nx, "tab:red"),
        ("local h", z_tip, 0.0, -0.5 * l, 0.0, "tab:green"),
        ("local r", z_tip, 0.0, 0.0, 1.3 * a, "tab:green"),
        ("global Z", 0.0, -1.65 * a, 0.45 * l, 0.0, "k"),
        ("global X", 0.0, -1.65 * a, 0.0, 0.8 * a, "k"),
        ("Vz", z_tip - l - 0.7 * shank, 1.4 * a, 0.35 * l, 0.0, "tab:purple"),
    ]
    for _name, z0, x0, dz, dx, colour in vectors:
        arrow = {"arrowstyle": "-|>", "color": colour, "lw": 1.4}
        ax.annotate("", ((z0 + dz) * mm, (x0 + dx) * mm), (z0 * mm, x0 * mm), arrowprops=arrow)
    labels = [
        (zk + nz * mm - 0.6, xk + nx * mm + 0.2, r"$v_a$ along the inward normal", "tab:red", "right", "center"),
        ((z_tip - 0.5 * l) * mm - 0.5, -0.6, "$h$", "tab:green", "right", "top"),
        (z_tip * mm + 0.7, 1.3 * a * mm, "$r$", "tab:green", "left", "center"),
        (z_tip * mm + 0.7, -0.7, "o (tip)", "tab:green", "left", "top"),
        (0.45 * l * mm + 0.7, -1.65 * a * mm, "$Z$", "k", "left", "center"),
        (0.7, -0.85 * a * mm, "$X$", "k", "left", "center"),
        (-0.7, -1.65 * a * mm, "O", "k", "right", "center"),
        ((z_tip - l - 0.525 * shank) * mm, 1.4 * a * mm + 0.6, "$V_z$", "tab:purple", "center", "bottom"),
        ((z_tip - l) * mm + 0.5, -a * mm + 0.6, "junction", "0.4", "left", "bottom"),
    ]  # fmt: skip
    for x, y, text, colour, ha, va in labels:
        ax.text(x, y, text, color=colour, ha=ha, va=va)
    ax.set(xlim=((z_tip - l - shank) * mm - 2.0, zmax), ylim=(-2.2 * a * mm, 2.3 * a * mm))
    title = f"CRH-{proj.crh:g} ogive, $d$ = {proj.diameter * mm:.1f} mm, $l$ = {l * mm:.1f} mm"
    ax.set(aspect="equal", xlabel="$Z$ (mm), depth below the target face", ylabel="$X$ (mm)")
    ax.set_title(title)
    legend_below(fig, ax.get_legend_handles_labels()[0])
    vec = pd.DataFrame([v[:5] for v in vectors], columns=["name", "Z_m", "X_m", "dZ_m", "dX_m"])
    return fig, {"contour": contour, "nodes": node_table, "vectors": vec}


def verification_figure(velocities=None, case_numbers=(3, 5)):
    """Checks of both schemes against exact results: (a) without abrasion, the rigid depth
    (:func:`replicate.rigid_depth`); (b) the mass loss against the exact integral of Eq. (4); (c)
    the paper scheme's depth against the default's. ``velocities`` in m/s (default
    :data:`CHECK_VELOCITIES`). Data: one row per case, scheme and velocity; depths in m."""
    v = _velocity_array(velocities, CHECK_VELOCITIES)
    frames = []
    for n in case_numbers:
        c = _case(n)
        exact_depth = rigid_depth(c.projectile, c.forcing, v)
        exact_loss = mass_loss_exact(v, c.projectile, c.target)
        runs = {scheme: _sweep(n, v, scheme, True) for scheme in SCHEMES}
        default = runs["godunov"]["depth_m"].to_numpy()
        for scheme, abr in runs.items():
            rigid = _sweep(n, v, scheme, False)["depth_m"].to_numpy()
            loss, depth = abr["mass_loss"].to_numpy(), abr["depth_m"].to_numpy()
            frame = {"case": n, "scheme": scheme, "striking_velocity_m_s": v}
            frame |= {"depth_no_abrasion_m": rigid, "rigid_depth_exact_m": exact_depth}
            frame |= {"rigid_rel_error": rigid / exact_depth - 1, "depth_m": depth}
            frame |= {"mass_loss": loss, "mass_loss_exact": exact_loss}
            frame |= {"mass_loss_rel_error": loss / exact_loss - 1, "reason": abr["reason"].values}
            frame["depth_vs_default_percent"] = 100.0 * (depth / default - 1.0)
            frames.append(pd.DataFrame(frame))
    data = pd.concat(frames, ignore_index=True)

    fig, axes = figure(3, 1, 8.6, sharex=True)
    axes = axes[:, 0]
    for (n, scheme), d in data.groupby(["case", "scheme"], sort=True):
        kw = st(scheme, marker=CASE_MARKER[n], ms=5, mfc="none", lw=1.4)
        x = d["striking_velocity_m_s"]
        axes[0].plot(x, 100 * d["rigid_rel_error"].abs(), **kw)
        axes[1].plot(x, 100 * d["mass_loss_rel_error"].abs(), **kw)
        if scheme != "godunov":
            axes[2].plot(x, d["depth_vs_default_percent"], **kw)
    panels = (  # title, y label, y scale, reference line
        ("(a) no abrasion: depth vs exact rigid depth", "|depth/exact $-$ 1| (%)", "log", 0.1),
        ("(b) abrasion: mass loss vs Eq. (4)", r"$|\Delta m/m_0$/exact $-$ 1| (%)", "log", 0.1),
        ("(c) abrasion: depth, paper's vs Godunov", "paper/Godunov $-$ 1 (%)", "linear", 0.0),
    )
    for ax, (title, ylabel, scale, y0) in zip(axes, panels):
        ax.set(title=title, ylabel=ylabel, yscale=scale)
        ax.axhline(y0, color="0.4", lw=0.8, ls=":" if y0 else "-")
    axes[2].set_xlabel(r"striking velocity $V_s$ (m/s)")
    legend_below(fig, [handle(s) for s in SCHEMES] + case_handles(case_numbers), ncols=2)
    return fig, data


def scheme_differences(verification: pd.DataFrame) -> pd.DataFrame:
    """Depth (m) and mass loss of the two schemes side by side per case and velocity, with their
    differences in percent (100 (paper/godunov - 1)), from :func:`verification_figure`'s data."""
    keys = ["case", "striking_velocity_m_s"]
    g, p = (verification[verification["scheme"] == s].set_index(keys) for s in SCHEMES)
    out = pd.DataFrame({"depth_godunov_m": g["depth_m"], "depth_paper_m": p["depth_m"]})
    out["depth_diff_percent"] = 100.0 * (out["depth_paper_m"] / out["depth_godunov_m"] - 1.0)
    out["mass_loss_godunov"], out["mass_loss_paper"] = g["mass_loss"], p["mass_loss"]
    out["mass_loss_diff_percent"] = 100.0 * (out["mass_loss_paper"] / out["mass_loss_godunov"] - 1)
    out["depth_rigid_m"] = g["rigid_depth_exact_m"]
    return out.reset_index()


def convergence_figure(study: dict):
    """|value/reference - 1| of each refinement level of :func:`replicate.convergence.study`'s
    result (zeros not drawn on the log scale). Rows: parameter and quantity; columns: scheme
    (shades: striking velocity; markers: case)."""
    runs, summary = study["runs"], study["summary"]
    keys = ["case", "scheme", "parameter", "striking_velocity_m_s"]
    ids = keys + ["level", "dt_s", "cfl", "nodes"]
    long = runs.melt(ids, ["depth_m", "mass_loss"], var_name="quantity", value_name="value")
    data = long.merge(summary[keys + ["quantity", "reference_value"]], on=keys + ["quantity"])
    data["rel_error"] = (data["value"] / data["reference_value"] - 1.0).abs()
    data = data.sort_values(keys + ["quantity", "level"]).reset_index(drop=True)
    panels = dict(list(data.groupby(["parameter", "quantity", "scheme"])))  # a study may lack some
    rows = [(p, q) for p in ("dt", "nodes") for q in ("depth_m", "mass_loss")]
    speeds = sorted(pd.unique(data["striking_velocity_m_s"]))
    colour = {s: dict(zip(speeds, shades(s, len(speeds)))) for s in SCHEMES}
    fig, axes = figure(len(rows), len(SCHEMES), 10.4, sharey="row")
    for i, (parameter, quantity) in enumerate(rows):
        dt = parameter == "dt"
        for j, scheme in enumerate(SCHEMES):
            ax, sel = axes[i, j], panels.get((parameter, quantity, scheme), data[:0])
            for (n, v), d in sel.groupby(["case", "striking_velocity_m_s"], sort=True):
                y = (100 * d["rel_error"]).where(d["rel_error"] > 0)
                kw = st(scheme, color=colour[scheme][v], marker=CASE_MARKER[n], ms=4, lw=1.0)
                ax.plot(d["dt_s"] * 1e6 if dt else d["nodes"], y, **kw)
            ax.axhline(0.1, color="0.4", lw=0.8, ls=":")
            ax.set(xscale="log", yscale="log")
            ticks = sorted(pd.unique(sel["dt_s"] * 1e6 if dt else sel["nodes"]))
            ax.set_xticks(ticks[::2], [f"{x:g}" for x in ticks[::2]])
            ax.xaxis.set_minor_locator(plt.NullLocator())
            what = "depth" if quantity == "depth_m" else "mass loss"
            xlabel = r"largest $\Delta t$ ($\mu$s)" if dt else "cells on the nose"
            ax.set(title=f"{scheme.replace('godunov', 'Godunov')}: {what}", xlabel=xlabel)
        axes[i, 0].set_ylabel("$|f/f^* - 1|$ (%)")
    handles = [tuple(handle(s, color=colour[s][v]) for s in SCHEMES) for v in speeds]
    cases = case_handles(sorted(pd.unique(data["case"])))
    labels = [f"{v:.0f} m/s" for v in speeds] + [h.get_label() for h in cases]
    legend_below(fig, handles + cases, ncols=3, labels=labels)
    return fig, data


_FLAG = {"ls": "none", "color": STYLES["paper"]["color"]}
_FLAGS = {
    "on_axis": ({"marker": "|", "ms": 8, "mew": 1.4}, "paper node on the axis"),
    "backward": ({"marker": "v", "mfc": "none", "ms": 7, "mew": 1.2}, "paper contour turns back"),
    "folded": ({"marker": "o", "mfc": "none", "ms": 9, "mew": 1.5}, "paper contour folds"),
}


def tip_figure(velocities=(1000.0, 1500.0), case_numbers=(3, 5)):
    """The tip under the two schemes: final nose contours, one panel per case and striking velocity.

    The paper's scheme leaves its tip node in place (with mu = 0 the averaged angle there is 0)
    and moves the nodes behind it onto the axis (a needle; nodes are clipped at r = 0). At high
    velocity its contour can turn backwards (Vn < 0 in Eq. (11): Eq. (13) moves the node outwards)
    or fold. The default scheme's viscosity solution blunts the tip into a face normal to the axis.
    Rows: velocities (m/s), columns: cases; the r axis is stretched. Data: ``"contours"`` (h, r in
    m, with the flags) and ``"summary"`` (per run, lengths in m, the exact Eq. (4) mass loss).
    """
    v = _velocity_array(velocities, None)
    frames, summary = [], []
    for n in case_numbers:
        c = _case(n)
        for vs in v:
            labels = {"case": n, "striking_velocity_m_s": float(vs)}
            res = {s: simulate(c, float(vs), scheme=s) for s in SCHEMES}
            curves = {"original": res["godunov"].nose_initial, **{s: res[s].nose for s in SCHEMES}}
            exact = float(mass_loss_exact(float(vs), c.projectile, c.target))
            for name, nose in curves.items():
                flags = {
                    "on_axis": nose.on_axis,
                    "backward": np.r_[False, np.diff(nose.r) < 0.0],
                    "folded": np.r_[False, np.diff(nose.h) < 0.0],
                }
                point = {"point": np.arange(nose.r.size), "h_m": nose.h, "r_m": nose.r}
                frames.append(pd.DataFrame({**labels, "scheme": name} | point | flags))
                if name == "original":
                    continue
                counts = ("nodes_on_axis", "backward_segments", "folds")
                row = {"scheme": name, "nose_length_m": nose.length, "tip_h_m": float(nose.h[0])}
                row |= {"needle_length_m": nose.needle_length}
                row |= {k: int(f.sum()) for k, f in zip(counts, flags.values())}
                row |= {"valid": nose.valid, "max_r_m": float(nose.r.max())}
                row |= {"front_face_radius_m": nose.front_face_radius, "depth_m": res[name].depth}
                row |= {"mass_loss": res[name].mass_loss, "mass_loss_exact": exact}
                summary.append(labels | row)
    contours = pd.concat(frames, ignore_index=True)

    fig, axes = figure(v.size, len(case_numbers), 2.0 * v.size + 2.4, sharex=True, sharey=True)
    styles = {
        "original": st("rigid", lw=1.0, label="original nose"),
        "godunov": st("godunov", lw=1.6),
        "paper": st("paper", lw=1.0, marker=".", ms=4),
    }
    a = _case(case_numbers[0]).projectile.radius
    for j, n in enumerate(case_numbers):
        for i, vs in enumerate(v):
            ax = axes[i, j]
            d = contours[(contours["case"] == n) & (contours["striking_velocity_m_s"] == vs)]
            for name, style in styles.items():
                e = d[d["scheme"] == name]
                ax.plot(e["h_m"] * _MM, e["r_m"] * _MM, **style)
            p = d[d["scheme"] == "paper"]
            for flag, (style, label) in _FLAGS.items():
                sel = p[p[flag]]
                ax.plot(sel["h_m"] * _MM, sel["r_m"] * _MM, **_FLAG, **style)
            ax.axhline(a * _MM, color="0.6", lw=0.6, ls=":")
            ax.set(title=f"case {n}, {vs:.0f} m/s", ylim=(-0.6, 1.15 * a * _MM))
        axes[i, 0].set_ylabel("$r$ (mm)")
    for ax in axes[-1]:
        ax.set_xlabel("$h$ from the tip (mm)")
    handles = [Line2D([], [], **s) for s in styles.values()]
    handles.append(Line2D([], [], color="0.6", lw=0.6, ls=":", label="shank radius $a$"))
    handles += [Line2D([], [], label=label, **_FLAG, **s) for s, label in _FLAGS.values()]
    legend_below(fig, handles, ncols=1)
    return fig, {"contours": contours, "summary": pd.DataFrame(summary)}
