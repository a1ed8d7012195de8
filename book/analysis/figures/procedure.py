"""Figures of the procedure chapter: the paper's Fig. 3 and the book's checks of the procedure.

:func:`fig3` (the coordinates and nodes of the procedure, Eqs. (8)-(22)); :func:`verification_figure`
(rigid limit and exact mass law) with :func:`scheme_differences`; :func:`convergence_figure`
(errors of refined runs, :mod:`replicate.convergence`); :func:`tip_figure` (the tip under the two
schemes). Every figure function returns ``(fig, data)``, data being a DataFrame (or a dict of
DataFrames) of exactly what was plotted, SI units in unit-suffixed columns.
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
from replicate.procedure import SCHEMES, Numerics, simulate
from replicate.schemes import paper as _lg

from ._common import (
    _CASE_LS,
    _MM,
    _SHORT,
    _STYLE,
    FIG_WIDTH_IN,
    _axes,
    _sweep,
    _velocity_array,
)

__all__ = [
    "CHECK_VELOCITIES",
    "convergence_figure",
    "fig3",
    "scheme_differences",
    "tip_figure",
    "verification_figure",
]

#: Striking velocities of the verification in m/s: 200-1500 m/s by 100.
CHECK_VELOCITIES = np.linspace(200.0, 1500.0, 14)


# ---------------------------------------------------------------------------------- Fig. 3


def fig3(case_number: int = 3, nodes: int = 6, node: int = 2, ax=None):
    """The paper's Fig. 3: global (X, Z) and local (r, h) coordinates of the CRH-3 ogive nose.

    Draws the projectile of the case (nose and the front of the shank) at the moment its tip has
    reached a depth of 1.1 nose lengths, the target face Z = 0, the initial node contour of the
    paper's scheme (:class:`replicate.schemes.paper.Contour` with ``nodes`` segments), the segment
    j = ``node`` from node j to node j+1 with its angle theta_j to the axis (Eq. (16)), the inward
    normal at node j+1 (the averaged angle of Eqs. (11)-(12)) along which the node moves at the
    abrasion velocity v_a (Eqs. (13)-(15)), and the projectile velocity Vz.

    Parameters
    ----------
    case_number : int
        3 or 5 (both use the same projectile).
    nodes : int
        Number of segments of the drawn contour (a few, for legibility).
    node : int
        Index j of the highlighted segment, 0 <= j < nodes - 1.
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    (matplotlib.figure.Figure, dict of pandas.DataFrame)
        ``"contour"``: the outline (``part`` "nose" or "shank", ``side`` +1 upper / -1 lower,
        ``h_m``, ``r_m`` local, ``Z_m``, ``X_m`` global); ``"nodes"``: ``node``, ``h_m``, ``r_m``,
        ``Z_m``, ``X_m``, ``segment_angle_rad`` (theta_j of the segment from this node to the
        next, NaN at the last node) and ``node_angle_rad`` (the mean angle of Eq. (11));
        ``"vectors"``: the arrows drawn (``name``, ``Z_m``, ``X_m`` of the tail, ``dZ_m``, ``dX_m``).
    """
    c = _case(case_number)
    proj = c.projectile
    if not (isinstance(node, int) and 0 <= node < nodes - 1):
        raise ValueError(f"node must be an integer from 0 to {nodes - 2}, got {node!r}")
    a, l = proj.radius, proj.nose_length
    z_tip = 1.1 * l
    shank = 1.0 * proj.diameter

    h_nose = np.linspace(0.0, l, 201)
    r_nose = proj.nose_radius(h_nose)
    r_nose[-1] = a
    h_shank = np.array([l, l + shank])
    r_shank = np.array([a, a])
    rows = []
    for part, hh, rr in (("nose", h_nose, r_nose), ("shank", h_shank, r_shank)):
        for side in (1, -1):
            rows.append(
                pd.DataFrame(
                    {
                        "part": part,
                        "side": side,
                        "h_m": hh,
                        "r_m": rr,
                        "Z_m": z_tip - hh,
                        "X_m": side * rr,
                    }
                )
            )
    contour = pd.concat(rows, ignore_index=True)

    cont = _lg.Contour(proj, nodes)
    rn, hn = cont.r.copy(), cont.h.copy()
    phi = _lg.node_angles(rn, hn)
    theta = np.append(np.arctan2(np.diff(rn), np.diff(hn)), np.nan)
    node_table = pd.DataFrame(
        {
            "node": np.arange(rn.size),
            "h_m": hn,
            "r_m": rn,
            "Z_m": z_tip - hn,
            "X_m": rn,
            "segment_angle_rad": theta,
            "node_angle_rad": phi,
        }
    )

    fig, ax = _axes(ax, figsize=(7.0, 4.4))
    mm = _MM
    zmax = (z_tip + 0.3 * l) * mm
    ax.axvspan(0.0, zmax, color="0.9", zorder=0)
    ax.axvline(0.0, color="0.3", lw=1.0)
    ax.text(0.93 * zmax, 1.9 * a * mm, "target", ha="right", va="center", color="0.35")
    for (part, side), d in contour.groupby(["part", "side"], sort=False):
        ax.plot(d["Z_m"] * mm, d["X_m"] * mm, color="k", lw=1.4)
    ax.plot([(z_tip - l - shank) * mm] * 2, [-a * mm, a * mm], color="k", lw=0.8, ls=":")
    ax.plot([(z_tip - l) * mm] * 2, [-a * mm, a * mm], color="0.5", lw=0.6, ls="--")
    ax.axhline(0.0, color="0.5", lw=0.6, ls="-.", zorder=1)
    ax.plot(
        node_table["Z_m"] * mm,
        node_table["X_m"] * mm,
        "o",
        color="tab:blue",
        ms=4.5,
        zorder=3,
        label=f"nodes of the paper's scheme ({nodes} segments)",
    )
    j = node
    pj, pk = node_table.iloc[j], node_table.iloc[j + 1]
    zj, xj, zk, xk = pj["Z_m"] * mm, pj["X_m"] * mm, pk["Z_m"] * mm, pk["X_m"] * mm
    ax.plot([zj, zk], [xj, xk], color="tab:blue", lw=2.4, zorder=2)
    ax.annotate(
        "node j",
        (zj, xj),
        xytext=(zj + 3.0, xj + 3.5),
        color="tab:blue",
        ha="left",
        arrowprops={"arrowstyle": "-", "color": "tab:blue", "lw": 0.6},
    )
    ax.annotate(
        "node j+1",
        (zk, xk),
        xytext=(zk - 1.0, xk + 4.5),
        color="tab:blue",
        ha="center",
        arrowprops={"arrowstyle": "-", "color": "tab:blue", "lw": 0.6},
    )
    # theta_j: between the segment j -> j+1 and the axis direction towards the tail (-Z)
    ref = 1.15 * (zj - zk)
    ax.plot([zj, zj - ref], [xj, xj], color="tab:blue", lw=0.8, ls="--")
    th_deg = np.degrees(theta[j])
    radius = 0.75 * ref
    ax.add_patch(
        Arc(
            (zj, xj),
            2 * radius,
            2 * radius,
            theta1=180.0 - th_deg,
            theta2=180.0,
            color="tab:blue",
            lw=1.0,
        )
    )
    ax.text(zj - 0.6 * ref, xj - 0.4, r"$\theta_j$", color="tab:blue", ha="center", va="top")
    # inward normal at node j+1: (dh, dr) = (sin phi, -cos phi), so dZ = -sin phi, dX = -cos phi
    arrow = 0.5 * a
    nz, nx = -np.sin(phi[j + 1]) * arrow, -np.cos(phi[j + 1]) * arrow
    vectors = [("inward normal, v_a", pk["Z_m"], pk["X_m"], nz, nx)]
    vectors += [
        ("local h", z_tip, 0.0, -0.5 * l, 0.0),
        ("local r", z_tip, 0.0, 0.0, 1.3 * a),
        ("global Z", 0.0, -1.65 * a, 0.45 * l, 0.0),
        ("global X", 0.0, -1.65 * a, 0.0, 0.8 * a),
        ("Vz", z_tip - l - 0.7 * shank, 1.4 * a, 0.35 * l, 0.0),
    ]
    colours = {
        "inward normal, v_a": "tab:red",
        "local h": "tab:green",
        "local r": "tab:green",
        "global Z": "k",
        "global X": "k",
        "Vz": "tab:purple",
    }
    for name, z0, x0, dz, dx in vectors:
        ax.annotate(
            "",
            xy=((z0 + dz) * mm, (x0 + dx) * mm),
            xytext=(z0 * mm, x0 * mm),
            arrowprops={"arrowstyle": "-|>", "color": colours[name], "lw": 1.4},
        )
    ax.text(
        zk + nz * mm - 0.6,
        xk + nx * mm + 0.2,
        r"$v_a$ along the inward normal",
        color="tab:red",
        ha="right",
        va="center",
    )
    ax.text((z_tip - 0.5 * l) * mm - 0.5, -0.6, "h", color="tab:green", ha="right", va="top")
    ax.text(z_tip * mm + 0.7, 1.3 * a * mm, "r", color="tab:green", ha="left", va="center")
    ax.text(z_tip * mm + 0.7, -0.7, "o (tip)", color="tab:green", ha="left", va="top")
    ax.text(0.45 * l * mm + 0.7, -1.65 * a * mm, "Z", ha="left", va="center")
    ax.text(0.7, (-1.65 * a + 0.8 * a) * mm, "X", ha="left", va="center")
    ax.text(-0.7, -1.65 * a * mm, "O", ha="right", va="center")
    ax.text(
        (z_tip - l - 0.7 * shank + 0.175 * l) * mm,
        1.4 * a * mm + 0.6,
        r"$V_z$",
        color="tab:purple",
        ha="center",
        va="bottom",
    )
    ax.text(
        (z_tip - l) * mm + 0.5,
        -a * mm + 0.6,
        "junction",
        color="0.4",
        ha="left",
        va="bottom",
    )
    ax.set_xlim((z_tip - l - shank) * mm - 2.0, zmax)
    ax.set_ylim(-2.2 * a * mm, 2.3 * a * mm)
    ax.set_aspect("equal")
    ax.set_xlabel("Z (mm), depth below the target face")
    ax.set_ylabel("X (mm)")
    ax.set_title(
        f"CRH-{proj.crh:g} ogive, d = {proj.diameter * mm:.1f} mm, nose length l = {l * mm:.1f} mm",
    )
    ax.legend(loc="lower left")
    vec = pd.DataFrame(vectors, columns=["name", "Z_m", "X_m", "dZ_m", "dX_m"])
    return fig, {"contour": contour, "nodes": node_table, "vectors": vec}


# ----------------------------------------------------------------- procedure chapter helpers


def verification_figure(velocities=None, case_numbers=(3, 5)):
    """Checks of the procedure against exact results, both schemes, the given cases.

    (a) Without abrasion the procedure must give the exact rigid depth
    (:func:`replicate.rigid_depth`); (b) with abrasion the mass loss must follow the exact
    integral of Eq. (4) (:func:`replicate.mass_loss_exact`); (c) depth with abrasion of the paper
    scheme relative to the default scheme.

    Parameters
    ----------
    velocities : array, optional
        Striking velocities in m/s (default :data:`CHECK_VELOCITIES`, 200-1500 m/s by 100).
    case_numbers : sequence of int

    Returns
    -------
    (matplotlib.figure.Figure, pandas.DataFrame)
        One row per case, scheme and velocity: ``case``, ``scheme``, ``striking_velocity_m_s``,
        ``depth_no_abrasion_m``, ``rigid_depth_exact_m``, ``rigid_rel_error``, ``depth_m`` (with
        abrasion), ``mass_loss``, ``mass_loss_exact``, ``mass_loss_rel_error``, ``reason``,
        ``depth_vs_default_percent`` (100 (depth/depth of the default scheme - 1)).
    """
    v = _velocity_array(velocities, CHECK_VELOCITIES)
    frames = []
    for n in case_numbers:
        c = _case(n)
        exact_depth = np.atleast_1d(rigid_depth(c.projectile, c.forcing, v))
        exact_loss = np.atleast_1d(mass_loss_exact(v, c.projectile, c.target))
        for scheme in SCHEMES:
            rigid = _sweep(n, v, scheme, False)
            abr = _sweep(n, v, scheme, True)
            frames.append(
                pd.DataFrame(
                    {
                        "case": n,
                        "scheme": scheme,
                        "striking_velocity_m_s": v,
                        "depth_no_abrasion_m": rigid["depth_m"].to_numpy(),
                        "rigid_depth_exact_m": exact_depth,
                        "rigid_rel_error": rigid["depth_m"].to_numpy() / exact_depth - 1.0,
                        "depth_m": abr["depth_m"].to_numpy(),
                        "mass_loss": abr["mass_loss"].to_numpy(),
                        "mass_loss_exact": exact_loss,
                        "mass_loss_rel_error": abr["mass_loss"].to_numpy() / exact_loss - 1.0,
                        "reason": abr["reason"].to_numpy(),
                    }
                )
            )
    data = pd.concat(frames, ignore_index=True)
    default = data[data["scheme"] == "godunov"].set_index(["case", "striking_velocity_m_s"])[
        "depth_m"
    ]
    ref = default.reindex(
        pd.MultiIndex.from_frame(data[["case", "striking_velocity_m_s"]])
    ).to_numpy()
    data["depth_vs_default_percent"] = 100.0 * (data["depth_m"].to_numpy() / ref - 1.0)

    fig, axes = plt.subplots(3, 1, figsize=(FIG_WIDTH_IN, 8.0), sharex=True)
    for (n, scheme), d in data.groupby(["case", "scheme"], sort=True):
        st = {"color": _STYLE[scheme]["color"], "ls": _CASE_LS.get(n, "-"), "lw": 1.4}
        label = f"case {n}, {_SHORT[scheme]}"
        axes[0].plot(
            d["striking_velocity_m_s"], 100 * d["rigid_rel_error"].abs(), label=label, **st
        )
        axes[1].plot(d["striking_velocity_m_s"], 100 * d["mass_loss_rel_error"].abs(), **st)
        if scheme != "godunov":
            axes[2].plot(d["striking_velocity_m_s"], d["depth_vs_default_percent"], **st)
    axes[0].set_ylabel("|depth/exact - 1| (%)")
    axes[0].set_title("(a) no abrasion: depth against the exact rigid depth")
    axes[1].set_ylabel("|dm/m0/exact - 1| (%)")
    axes[1].set_title("(b) with abrasion: mass loss against Eq. (4)")
    for ax in axes[:2]:
        ax.set_yscale("log")
        ax.axhline(0.1, color="0.4", lw=0.8, ls=":")
    axes[2].axhline(0.0, color="0.4", lw=0.8)
    axes[2].set_ylabel("paper/default - 1 (%)")
    axes[2].set_title("(c) with abrasion: depth, paper against default scheme")
    axes[2].set_xlabel("striking velocity Vs (m/s)")
    # one legend below the panels: inside them it hid curves, beside them it widened the figure
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", ncols=2)
    return fig, data


def scheme_differences(verification: pd.DataFrame) -> pd.DataFrame:
    """Depth and mass loss of the two schemes side by side, from :func:`verification_figure`'s data.

    Returns
    -------
    pandas.DataFrame
        One row per case and velocity: ``depth_godunov_m``, ``depth_paper_m``,
        ``depth_diff_percent`` (100 (paper/godunov - 1)), ``mass_loss_godunov``,
        ``mass_loss_paper``, ``mass_loss_diff_percent``, ``depth_rigid_m`` (exact rigid depth).
    """
    keys = ["case", "striking_velocity_m_s"]
    g = verification[verification["scheme"] == "godunov"].set_index(keys)
    p = verification[verification["scheme"] == "paper"].set_index(keys)
    out = pd.DataFrame({"depth_godunov_m": g["depth_m"], "depth_paper_m": p["depth_m"]})
    out["depth_diff_percent"] = 100.0 * (out["depth_paper_m"] / out["depth_godunov_m"] - 1.0)
    out["mass_loss_godunov"] = g["mass_loss"]
    out["mass_loss_paper"] = p["mass_loss"]
    out["mass_loss_diff_percent"] = 100.0 * (
        out["mass_loss_paper"] / out["mass_loss_godunov"] - 1.0
    )
    out["depth_rigid_m"] = g["rigid_depth_exact_m"]
    return out.reset_index()


def convergence_figure(study: dict):
    """Relative error of each refinement level against the study's reference value.

    Parameters
    ----------
    study : dict
        :func:`replicate.convergence.study`'s result (``"runs"`` and ``"summary"``).

    Returns
    -------
    (matplotlib.figure.Figure, pandas.DataFrame)
        One row per run and quantity: ``case``, ``scheme``, ``parameter``, ``level``, ``dt_s``,
        ``cfl``, ``nodes``, ``striking_velocity_m_s``, ``quantity``, ``value``,
        ``reference_value``, ``rel_error`` (|value/reference - 1|; zero errors are not drawn on
        the log scale). Columns (depth, mass loss) by rows (scheme and refined parameter).
    """
    runs, summary = study["runs"], study["summary"]
    keys = ["case", "scheme", "parameter", "striking_velocity_m_s"]
    long = runs.melt(
        id_vars=keys + ["level", "dt_s", "cfl", "nodes"],
        value_vars=["depth_m", "mass_loss"],
        var_name="quantity",
        value_name="value",
    )
    data = long.merge(summary[keys + ["quantity", "reference_value"]], on=keys + ["quantity"])
    data["rel_error"] = (data["value"] / data["reference_value"] - 1.0).abs()
    data = data.sort_values(keys + ["quantity", "level"]).reset_index(drop=True)

    columns = [(s, p) for s in SCHEMES for p in ("dt", "nodes")]
    quantities = [("depth_m", "depth"), ("mass_loss", "mass loss")]
    # one row per scheme and refined parameter, one column per quantity: two panels side by side
    fig, axes = plt.subplots(4, 2, figsize=(FIG_WIDTH_IN, 10.0), sharey="col")
    speeds = sorted(pd.unique(data["striking_velocity_m_s"]))
    cmap = plt.get_cmap("viridis")
    colour = {v: cmap(0.85 * k / max(len(speeds) - 1, 1)) for k, v in enumerate(speeds)}
    markers = {3: "o", 5: "s"}
    for i, (quantity, qname) in enumerate(quantities):
        for j, (scheme, parameter) in enumerate(columns):
            ax = axes[j, i]
            sel = data[
                (data["scheme"] == scheme)
                & (data["parameter"] == parameter)
                & (data["quantity"] == quantity)
            ]
            for (n, v), d in sel.groupby(["case", "striking_velocity_m_s"], sort=True):
                x = d["dt_s"] * 1e6 if parameter == "dt" else d["nodes"]
                y = (100 * d["rel_error"]).where(d["rel_error"] > 0)
                ax.plot(
                    x,
                    y,
                    marker=markers.get(n, "^"),
                    ms=3.5,
                    color=colour[v],
                    ls=_CASE_LS.get(n, "-"),
                    lw=1.0,
                )
            ax.axhline(0.1, color="0.4", lw=0.8, ls=":")
            ax.set_xscale("log")
            ax.set_yscale("log")
            ticks = sorted(pd.unique(sel["dt_s"] * 1e6 if parameter == "dt" else sel["nodes"]))
            ax.set_xticks(
                ticks,
                [f"{x:g}" for x in ticks],
                rotation=45 if parameter == "dt" else 0,
            )
            ax.xaxis.set_minor_locator(plt.NullLocator())
            # short titles: two panels side by side leave about 2.7 in for each
            ax.set_title(
                f"{qname}: {'default' if scheme == 'godunov' else 'paper'}, "
                f"{'Δt' if parameter == 'dt' else 'cells'} refined"
            )
            ax.set_xlabel("largest Δt (µs)" if parameter == "dt" else "cells on the nose")
            if i == 0:
                ax.set_ylabel("|f / f* - 1| (%)")
    handles = [Line2D([], [], color=colour[v], lw=1.5, label=f"{v:.0f} m/s") for v in speeds]
    handles += [
        Line2D(
            [],
            [],
            color="0.3",
            marker=markers.get(n, "^"),
            ls=_CASE_LS.get(n, "-"),
            label=f"case {n}",
        )
        for n in sorted(pd.unique(data["case"]))
    ]
    handles.append(Line2D([], [], color="0.4", ls=":", label="0.1 %"))
    fig.legend(handles=handles, loc="outside lower center", ncols=4)
    return fig, data


def _front_face_radius(nose) -> float:
    """Radius in m out to which the contour, from its tip, stays within 45 degrees of normal to the axis."""
    dr, dh = np.diff(nose.r), np.diff(nose.h)
    steep = np.abs(dh) <= np.abs(dr)
    steep &= dr > 0
    k = int(np.argmin(steep)) if not steep.all() else steep.size
    return float(nose.r[k])


def tip_figure(velocities=(1000.0, 1500.0), case_numbers=(3, 5), numerics: Numerics | None = None):
    """The tip under the two schemes: final nose contours, one panel per case and striking velocity.

    The paper's scheme leaves its tip node in place (with mu = 0 the averaged angle there is 0)
    and moves the nodes behind it onto the axis (a zero-radius needle; the nodes are clipped at
    r = 0). At high velocity its contour can also turn backwards (r decreasing towards the tail:
    there Vn < 0 in Eq. (11) and Eq. (13) gives a negative abrasion velocity, so the node moves
    outwards) or fold (h decreasing along it: self-intersection). The default scheme's viscosity
    solution blunts the tip into a face normal to the axis. The r axis is stretched.

    Parameters
    ----------
    velocities : sequence of float
        Striking velocities in m/s (one row of panels each).
    case_numbers : sequence of int
        Paper cases (one column of panels each; two fit side by side).
    numerics : replicate.Numerics, optional

    Returns
    -------
    (matplotlib.figure.Figure, dict of pandas.DataFrame)
        ``"contours"``: ``case``, ``striking_velocity_m_s``, ``scheme`` ("original", "godunov",
        "paper"), ``point``, ``h_m``, ``r_m``, ``on_axis`` (r = 0 behind the first point),
        ``backward`` (r decreases into this point), ``folded`` (h decreases into this point).
        ``"summary"``: ``case``, ``striking_velocity_m_s``, ``scheme``, ``nose_length_m``,
        ``tip_h_m`` (axial position of the first point), ``needle_length_m`` (contour on the
        axis behind the first point), ``nodes_on_axis``, ``backward_segments``, ``folds``,
        ``valid`` (:attr:`replicate.Nose.valid`), ``max_r_m``, ``front_face_radius_m``
        (:func:`_front_face_radius`), ``depth_m``, ``mass_loss``, ``mass_loss_exact``.
    """
    v = _velocity_array(velocities, None)
    frames, summary = [], []
    for n in case_numbers:
        c = _case(n)
        for vs in v:
            labels = {"case": n, "striking_velocity_m_s": float(vs)}
            res = {
                s: simulate(
                    c.projectile,
                    c.target,
                    float(vs),
                    forcing=c.forcing,
                    scheme=s,
                    numerics=numerics,
                )
                for s in SCHEMES
            }
            curves = {"original": res["godunov"].nose_initial, **{s: res[s].nose for s in SCHEMES}}
            for name, nose in curves.items():
                on_axis = np.r_[False, nose.r[1:] == 0.0]
                backward = np.r_[False, np.diff(nose.r) < 0.0]
                folded = np.r_[False, np.diff(nose.h) < 0.0]
                frames.append(
                    pd.DataFrame(
                        {
                            **labels,
                            "scheme": name,
                            "point": np.arange(nose.r.size),
                            "h_m": nose.h,
                            "r_m": nose.r,
                            "on_axis": on_axis,
                            "backward": backward,
                            "folded": folded,
                        }
                    )
                )
                if name == "original":
                    continue
                off = np.flatnonzero(nose.r > 0)
                needle = float(nose.h[off[0] - 1] - nose.h[0]) if off.size and off[0] > 0 else 0.0
                summary.append(
                    {
                        **labels,
                        "scheme": name,
                        "nose_length_m": nose.length,
                        "tip_h_m": float(nose.h[0]),
                        "needle_length_m": needle,
                        "nodes_on_axis": int(on_axis.sum()),
                        "backward_segments": int(backward.sum()),
                        "folds": int(folded.sum()),
                        "valid": nose.valid,
                        "max_r_m": float(nose.r.max()),
                        "front_face_radius_m": _front_face_radius(nose),
                        "depth_m": res[name].depth,
                        "mass_loss": res[name].mass_loss,
                        "mass_loss_exact": float(
                            mass_loss_exact(float(vs), c.projectile, c.target)
                        ),
                    }
                )
    contours = pd.concat(frames, ignore_index=True)
    summary = pd.DataFrame(summary)

    fig, axes = plt.subplots(
        v.size,
        len(case_numbers),
        figsize=(FIG_WIDTH_IN, 2.0 * v.size + 1.8),
        sharex=True,
        sharey=True,
        squeeze=False,
    )
    styles = {
        "original": {"color": "k", "ls": "--", "lw": 1.0},
        "godunov": {"color": "tab:red", "ls": "-", "lw": 1.6},
        "paper": {"color": "tab:blue", "ls": "-", "lw": 0.9, "marker": ".", "ms": 3},
    }
    marks = {
        "on_axis": {
            "marker": "|",
            "color": "tab:blue",
            "ms": 7,
            "mew": 1.2,
            "ls": "none",
            "label": "paper node on the axis",
        },
        "backward": {
            "marker": "v",
            "color": "tab:green",
            "mfc": "none",
            "ms": 6,
            "mew": 1.2,
            "ls": "none",
            "label": "paper contour turns back",
        },
        "folded": {
            "marker": "o",
            "color": "tab:orange",
            "mfc": "none",
            "ms": 8,
            "mew": 1.5,
            "ls": "none",
            "label": "paper contour folds",
        },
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
            for flag, style in marks.items():
                sel = p[p[flag]]
                ax.plot(
                    sel["h_m"] * _MM,
                    sel["r_m"] * _MM,
                    **{k: x for k, x in style.items() if k != "label"},
                )
            ax.axhline(a * _MM, color="0.6", lw=0.6, ls=":")
            ax.set_title(f"case {n}, Vs = {vs:.0f} m/s")
            ax.set_ylim(-0.6, 1.15 * a * _MM)
            if j == 0:
                ax.set_ylabel("r (mm)")
            if i == v.size - 1:
                ax.set_xlabel("h from the original tip (mm)")
    handles = [
        Line2D([], [], **styles["original"], label="original"),
        Line2D([], [], **styles["godunov"], label="default scheme"),
        Line2D([], [], **styles["paper"], label="paper scheme (nodes)"),
        Line2D([], [], color="0.6", lw=0.6, ls=":", label="shank radius a"),
    ]
    handles += [Line2D([], [], **style) for style in marks.values()]
    fig.legend(handles=handles, loc="outside lower center", ncols=2)
    return fig, {"contours": contours, "summary": summary}
