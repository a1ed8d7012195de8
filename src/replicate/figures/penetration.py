"""Figures of the procedure, depth and nose-shape chapters: the paper's Figs. 3, 5, 6 and 7, and helpers.

Paper figures
    :func:`fig3` (the coordinates and nodes of the procedure, Eqs. (8)-(22)), :func:`fig5` (depth
    of penetration against striking velocity, panel (a) case 3, (b) case 5), :func:`fig6` and
    :func:`fig7` (original and predicted nose shapes of cases 3 and 5; the paper's section 3.3
    calls them Figs. 7 and 8).
Helper figures of the procedure chapter
    :func:`verification_figure` (rigid limit and exact mass law), :func:`convergence_figure`
    (errors of refined runs, :mod:`replicate.convergence`) and :func:`tip_figure` (the tip under
    the two schemes).
Tables
    :func:`depth_comparison` (measured against predicted depth per shot), :func:`abrasion_effect`,
    :func:`scheme_differences`.

Every figure function returns ``(fig, data)``, data being a DataFrame (or a dict of DataFrames) of
exactly what was plotted, SI units in unit-suffixed columns (``_m``, ``_m_s``, ``_s``, ``_rad``;
mass loss as a fraction). The figures show millimetres where the nose is drawn. The paper's
experimental nose silhouettes (photographs) are not available; Figs. 6 and 7 say so on their face.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.lines import Line2D
from matplotlib.patches import Arc

from .. import lagrangian as _lg
from ..cases import case as _case
from ..closed_form import forrestal_depth, rigid_depth
from ..laws import mass_loss_exact
from ..laws import velocities as _check_velocities
from ..procedure import SCHEMES, Numerics, simulate, sweep
from ..studies import verdict as depth_verdict

__all__ = [
    "CHECK_VELOCITIES",
    "FIG5_VELOCITIES",
    "NO_SILHOUETTES_NOTE",
    "abrasion_effect",
    "convergence_figure",
    "depth_comparison",
    "depth_curves",
    "fig3",
    "fig5",
    "fig6",
    "fig7",
    "marked_flags",
    "nose_shapes",
    "scheme_differences",
    "tip_figure",
    "verification_figure",
]

#: Striking velocities of Fig. 5's lines in m/s: 100-1500 m/s by 25.
FIG5_VELOCITIES = np.linspace(100.0, 1500.0, 57)
#: Striking velocities of the verification in m/s: 200-1500 m/s by 100.
CHECK_VELOCITIES = np.linspace(200.0, 1500.0, 14)
#: Written on Figs. 6 and 7.
NO_SILHOUETTES_NOTE = "experimental nose silhouettes (the paper's photographs) not available"

_STYLE = {
    "godunov": {"color": "tab:red", "ls": "-", "label": "with abrasion, default scheme (godunov)"},
    "paper": {"color": "tab:blue", "ls": "-.", "label": "with abrasion, paper scheme"},
}
_SHORT = {"godunov": "default scheme", "paper": "paper scheme"}
_CASE_LS = {3: "-", 5: "--"}
#: Column tags of :func:`depth_comparison` -> models of :data:`replicate.studies.verdict.MODELS`.
_VERDICT_MODELS = {
    "rigid": "rigid",
    "godunov": "default scheme",
    "paper": "paper scheme",
    "forrestal": "Forrestal (crater)",
}
_MM = 1e3


def _velocity_array(velocities, default) -> np.ndarray:
    v = default if velocities is None else velocities
    return np.atleast_1d(_check_velocities(v, "velocities")).astype(float)


def _sweep(case_number, velocities, scheme, abrasion, numerics=None) -> pd.DataFrame:
    """:func:`replicate.sweep` of a paper case with its forcing."""
    c = _case(case_number)
    return sweep(
        c.projectile,
        c.target,
        np.atleast_1d(velocities),
        forcing=c.forcing,
        abrasion=abrasion,
        scheme=scheme,
        numerics=numerics,
    )


def _tip(runs: pd.DataFrame) -> np.ndarray:
    """Tip depths of a sweep in m, NaN where the run is not valid (never drawn or quoted)."""
    return runs["tip_depth_m"].where(runs["valid"]).to_numpy()


def _axes(ax, figsize=None):
    if ax is None:
        _fig, ax = plt.subplots(figsize=figsize)
    return ax.figure, ax


def _panel(case_number: int) -> str:
    return {3: "(a)", 5: "(b)"}.get(case_number, "")


# ---------------------------------------------------------------------------------- Fig. 3


def fig3(case_number: int = 3, nodes: int = 6, node: int = 2, ax=None):
    """The paper's Fig. 3: global (X, Z) and local (r, h) coordinates of the CRH-3 ogive nose.

    Draws the projectile of the case (nose and the front of the shank) at the moment its tip has
    reached a depth of 1.1 nose lengths, the target face Z = 0, the initial node contour of the
    paper's scheme (:class:`replicate.lagrangian.Contour` with ``nodes`` segments), the segment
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


# ---------------------------------------------------------------------------------- Fig. 5


def marked_flags(shots: pd.DataFrame) -> pd.Series:
    """The flags of each shot that not every shot of the table carries, ';'-joined ('' if none).

    Caveats of a whole set (secondary source, labelled grout, ...) are shared by all its shots;
    what remains singles a shot out (for example ``depth_saturation``).
    """
    flags = shots["flags"].fillna("").map(lambda s: [f for f in s.split(";") if f])
    common = set.intersection(*(set(f) for f in flags)) if len(flags) else set()
    return flags.map(lambda fs: ";".join(f for f in fs if f not in common))


def depth_curves(
    case_number: int, velocities=None, numerics: Numerics | None = None
) -> pd.DataFrame:
    """The model curves of Fig. 5: depth against striking velocity for one paper case.

    Without abrasion (rigid nose), with abrasion under each scheme (:func:`replicate.sweep` with
    the case's forcing) and Forrestal's closed form (:func:`replicate.forrestal_depth` with the
    case's A and C).

    Parameters
    ----------
    case_number : int
    velocities : array, optional
        Striking velocities in m/s (default :data:`FIG5_VELOCITIES`).
    numerics : replicate.Numerics, optional

    Returns
    -------
    pandas.DataFrame
        ``striking_velocity_m_s``, ``depth_rigid_m``; per scheme ``depth_<scheme>_m`` (the
        body's displacement), ``tip_depth_<scheme>_m`` (the nose tip's final depth, NaN for an
        invalid run), ``valid_<scheme>``, ``reason_<scheme>``; ``depth_forrestal_m``.
    """
    c = _case(case_number)
    v = _velocity_array(velocities, FIG5_VELOCITIES)
    curves = pd.DataFrame(
        {
            "striking_velocity_m_s": v,
            "depth_rigid_m": _sweep(c.number, v, "godunov", False, numerics)["depth_m"].to_numpy(),
        }
    )
    for scheme in SCHEMES:
        runs = _sweep(c.number, v, scheme, True, numerics)
        curves[f"depth_{scheme}_m"] = runs["depth_m"].to_numpy()
        curves[f"tip_depth_{scheme}_m"] = _tip(runs)
        curves[f"valid_{scheme}"] = runs["valid"].to_numpy()
        curves[f"reason_{scheme}"] = runs["reason"].to_numpy()
    curves["depth_forrestal_m"] = np.atleast_1d(
        forrestal_depth(c.projectile, c.target, v, forcing=c.forcing)
    )
    return curves


def fig5(
    case_number: int,
    ax=None,
    velocities=None,
    numerics: Numerics | None = None,
    curves: pd.DataFrame | None = None,
):
    """One panel of the paper's Fig. 5: depth of penetration against striking velocity.

    Draws :func:`depth_curves` (computed here unless ``curves`` is given): the rigid depth,
    each scheme's tip depth (invalid runs left out of the line) and Forrestal's closed form.
    Markers: the case's test shots (:meth:`replicate.cases.Case.shots`); shots with a flag of
    their own (:func:`marked_flags`, e.g. ``depth_saturation``) are drawn open and labelled.

    Parameters
    ----------
    case_number : int
        3 (panel a) or 5 (panel b).
    ax : matplotlib.axes.Axes, optional
    velocities, numerics
        Passed to :func:`depth_curves` when ``curves`` is not given.
    curves : DataFrame, optional
        :func:`depth_curves` of this case.

    Returns
    -------
    (matplotlib.figure.Figure, dict of pandas.DataFrame)
        ``"curves"``: :func:`depth_curves`; ``"shots"``: ``shot_id``, ``striking_velocity_m_s``,
        ``depth_m``, ``marked_flags``, ``marked``.
    """
    c = _case(case_number)
    curves = depth_curves(case_number, velocities, numerics) if curves is None else curves
    v = curves["striking_velocity_m_s"].to_numpy()
    shots = c.shots()
    table = pd.DataFrame(
        {
            "shot_id": shots["shot_id"],
            "striking_velocity_m_s": shots["striking_velocity_m_s"],
            "depth_m": shots["depth_m"],
            "marked_flags": marked_flags(shots),
        }
    )
    table["marked"] = table["marked_flags"] != ""

    fig, ax = _axes(ax, figsize=(_FIG_WIDTH_IN, 6.6))
    ax.plot(
        v,
        curves["depth_rigid_m"],
        color="k",
        ls="--",
        lw=1.3,
        label="without abrasion (rigid nose)",
    )
    for scheme in SCHEMES:
        st = _STYLE[scheme]
        ax.plot(
            v,
            curves[f"tip_depth_{scheme}_m"],
            color=st["color"],
            ls=st["ls"],
            lw=1.6,
            label=st["label"] + ", tip depth",
        )
    ax.plot(
        v,
        curves["depth_forrestal_m"],
        color="0.45",
        ls=":",
        lw=1.6,
        label=f"Forrestal's closed form (A = {c.forcing.A / 1e6:.0f} MPa, C = {c.forcing.C:.0f} kg/m³)",
    )
    ref = ", ".join(pd.unique(shots["reference_key"]))
    fc = ", ".join(f"{x / 1e6:.1f}" for x in pd.unique(shots["target_strength_Pa"]))
    plain = table[~table["marked"]]
    ax.plot(
        plain["striking_velocity_m_s"],
        plain["depth_m"],
        "o",
        color="k",
        ms=6,
        label=f"test shots, {ref} ({fc} MPa), n = {len(plain)}",
    )
    for k, (flag, d) in enumerate(table[table["marked"]].groupby("marked_flags", sort=True)):
        ax.plot(
            d["striking_velocity_m_s"],
            d["depth_m"],
            "sD^v"[k % 4],
            color="tab:orange",
            mfc="none",
            mew=1.8,
            ms=8,
            label=f"test shots flagged {flag.replace(';', ', ')}, n = {len(d)}",
        )
    ax.set_title(
        f"{_panel(c.number)} case {c.number}: {c.aggregate} aggregate, "
        f"{c.target.strength / 1e6:.1f} MPa, {c.target.density:.0f} kg/m³".strip()
    )
    ax.set_xlabel("striking velocity Vs (m/s)")
    ax.set_ylabel("depth of penetration (m)")
    ax.set_xlim(0, v.max())
    ax.set_ylim(bottom=0)
    # below the axes, so that it hides no curve or shot
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14))
    return fig, {"curves": curves, "shots": table}


def depth_comparison(case_number: int, numerics: Numerics | None = None) -> pd.DataFrame:
    """Measured against predicted depth for each test shot of the case, with the errors in percent.

    Returns
    -------
    pandas.DataFrame
        ``shot_id``, ``striking_velocity_m_s``, ``depth_m`` (measured), ``marked_flags``, the
        predicted tip depths ``depth_rigid_m``, ``depth_godunov_m``, ``depth_paper_m``,
        ``depth_forrestal_m`` (:func:`replicate.studies.verdict.predict`; NaN for an invalid
        run) and for each ``error_<model>_percent`` = 100 (predicted/measured - 1).
    """
    c = _case(case_number)
    shots = c.shots().sort_values("striking_velocity_m_s").reset_index(drop=True)
    v = shots["striking_velocity_m_s"].to_numpy(float)
    out = pd.DataFrame(
        {
            "shot_id": shots["shot_id"],
            "striking_velocity_m_s": v,
            "depth_m": shots["depth_m"],
            "marked_flags": marked_flags(shots),
        }
    )
    for key, label in _VERDICT_MODELS.items():
        pred = depth_verdict.predict(
            depth_verdict.MODELS[label], c.projectile, c.target, v, c.forcing, numerics
        )
        out[f"depth_{key}_m"] = pred["tip_depth_m"].where(pred["valid"]).to_numpy()
    for model in ("rigid", "godunov", "paper", "forrestal"):
        out[f"error_{model}_percent"] = 100.0 * (out[f"depth_{model}_m"] / out["depth_m"] - 1.0)
    return out


def abrasion_effect(
    case_number: int, velocities=None, numerics: Numerics | None = None
) -> pd.DataFrame:
    """How much abrasion reduces the depth, under each scheme, at the given striking velocities.

    Parameters
    ----------
    case_number : int
    velocities : array, optional
        Striking velocities in m/s; default the highest test shot of the case and 1500 m/s.

    Returns
    -------
    pandas.DataFrame
        ``striking_velocity_m_s``, ``depth_rigid_m``, ``depth_godunov_m``, ``depth_paper_m``
        (the body's displacement, the paper's quantity), ``effect_godunov_percent`` and
        ``effect_paper_percent`` (100 (depth/rigid - 1)), ``tip_effect_godunov_percent`` and
        ``tip_effect_paper_percent`` (the same for the tip depth), ``mass_loss_godunov``,
        ``mass_loss_paper`` (fractions). Invalid runs give NaN.
    """
    c = _case(case_number)
    if velocities is None:
        velocities = [float(c.shots()["striking_velocity_m_s"].max()), 1500.0]
    v = _velocity_array(velocities, None)
    rigid = _sweep(c.number, v, "godunov", False, numerics)
    out = pd.DataFrame({"striking_velocity_m_s": v, "depth_rigid_m": rigid["depth_m"].to_numpy()})
    for scheme in SCHEMES:
        res = _sweep(c.number, v, scheme, True, numerics)
        out[f"depth_{scheme}_m"] = res["depth_m"].where(res["valid"]).to_numpy()
        out[f"tip_depth_{scheme}_m"] = _tip(res)
        out[f"mass_loss_{scheme}"] = res["mass_loss"].where(res["valid"]).to_numpy()
    for scheme in SCHEMES:
        out[f"effect_{scheme}_percent"] = 100.0 * (
            out[f"depth_{scheme}_m"] / out["depth_rigid_m"] - 1.0
        )
        out[f"tip_effect_{scheme}_percent"] = 100.0 * (
            out[f"tip_depth_{scheme}_m"] / out["depth_rigid_m"] - 1.0
        )
    return out[
        [
            "striking_velocity_m_s",
            "depth_rigid_m",
            "depth_godunov_m",
            "depth_paper_m",
            "effect_godunov_percent",
            "effect_paper_percent",
            "tip_effect_godunov_percent",
            "tip_effect_paper_percent",
            "mass_loss_godunov",
            "mass_loss_paper",
        ]
    ]


# --------------------------------------------------------------------------- Figs. 6 and 7


def _contour_rows(nose, **labels) -> pd.DataFrame:
    return pd.DataFrame(
        {**labels, "part": "nose", "point": np.arange(nose.r.size), "h_m": nose.h, "r_m": nose.r}
    )


def nose_data(case_number: int, numerics: Numerics | None = None, shank_to_m: float = 0.05) -> dict:
    """The runs behind :func:`nose_shapes`: each scheme at the velocity of each test shot of the case.

    Parameters
    ----------
    case_number : int
    numerics : replicate.Numerics, optional
    shank_to_m : float
        Axial position in m up to which the shank is given (and drawn).

    Returns
    -------
    dict of pandas.DataFrame
        ``"contours"`` and ``"summary"`` as described in :func:`nose_shapes`.
    """
    c = _case(case_number)
    shots = c.shots().sort_values("striking_velocity_m_s").reset_index(drop=True)
    a = c.projectile.radius
    frames, summary = [], []
    for _, shot in shots.iterrows():
        vs = float(shot["striking_velocity_m_s"])
        labels = {"shot_id": shot["shot_id"], "striking_velocity_m_s": vs}
        res = {
            s: simulate(c.projectile, c.target, vs, forcing=c.forcing, scheme=s, numerics=numerics)
            for s in SCHEMES
        }
        curves = {"original": res["godunov"].nose_initial, **{s: res[s].nose for s in SCHEMES}}
        for name, nose in curves.items():
            frames.append(_contour_rows(nose, **labels, curve=name))
            frames.append(
                pd.DataFrame(
                    {
                        **labels,
                        "curve": name,
                        "part": "shank",
                        "point": [0, 1],
                        "h_m": [float(nose.h[-1]), max(shank_to_m, float(nose.h[-1]))],
                        "r_m": [a, a],
                    }
                )
            )
        summary.append(
            {
                **labels,
                "depth_measured_m": float(shot["depth_m"]),
                "nose_length_original_m": curves["original"].length,
                "nose_length_godunov_m": res["godunov"].nose.length,
                "nose_length_paper_m": res["paper"].nose.length,
                "body_front_godunov_m": float(res["godunov"].nose.h[-1])
                - res["godunov"].nose.length,
                "body_front_paper_m": float(res["paper"].nose.h[-1]) - res["paper"].nose.length,
                "mass_loss_godunov": res["godunov"].mass_loss,
                "mass_loss_paper": res["paper"].mass_loss,
                "depth_godunov_m": res["godunov"].depth,
                "depth_paper_m": res["paper"].depth,
            }
        )
    contours = pd.concat(frames, ignore_index=True)
    return {"contours": contours, "summary": pd.DataFrame(summary)}


def nose_shapes(
    case_number: int,
    figure_number: int | None = None,
    numerics: Numerics | None = None,
    shank_to_m: float = 0.05,
    data: dict | None = None,
):
    """Original and predicted nose shapes at the striking velocities of the case's test shots.

    One panel per shot (in order of velocity): the original ogive (dashed), the final contour of
    the paper's scheme (red solid, the paper's convention for its prediction) and of the
    default scheme (blue dash-dot), each mirrored about the axis
    and continued by the shank (r = a) to h = ``shank_to_m``. The experimental silhouettes are
    not available; the figure says so.

    Parameters
    ----------
    case_number : int
        3 (the paper's Fig. 6) or 5 (Fig. 7).
    figure_number : int, optional
        Number shown in the title (default 6 for case 3, 7 for case 5).
    numerics : replicate.Numerics, optional
    shank_to_m : float
        Axial position in m up to which the shank is drawn.
    data : dict, optional
        :func:`nose_data` of this case (computed here with ``numerics`` and ``shank_to_m`` if
        not given).

    Returns
    -------
    (matplotlib.figure.Figure, dict of pandas.DataFrame)
        ``"contours"``: ``shot_id``, ``striking_velocity_m_s``, ``curve`` ("original", "godunov",
        "paper"), ``part`` ("nose": the contour tip -> junction, :attr:`replicate.Result.nose`;
        "shank": the two points of the drawn shank), ``point``, ``h_m``, ``r_m`` (the upper half;
        the lower half drawn is its mirror image). ``"summary"``: per shot ``shot_id``,
        ``striking_velocity_m_s``, ``depth_measured_m``, ``nose_length_original_m``,
        ``nose_length_godunov_m``, ``nose_length_paper_m`` (:attr:`replicate.Nose.length`: from the
        front of the body to the junction; the paper scheme's zero-radius needle is not counted),
        ``body_front_godunov_m``, ``body_front_paper_m`` (axial position of that front, from the
        original tip), ``mass_loss_godunov``, ``mass_loss_paper`` (fractions), ``depth_godunov_m``,
        ``depth_paper_m``.
    """
    c = _case(case_number)
    number = figure_number if figure_number is not None else {3: 6, 5: 7}.get(c.number)
    data = nose_data(case_number, numerics, shank_to_m) if data is None else data
    contours, summary = data["contours"], data["summary"]
    shots = summary[["shot_id"]]
    a = c.projectile.radius

    n = len(shots)
    ncols = 2
    nrows = int(np.ceil(n / ncols))
    fig, axes = plt.subplots(
        nrows,
        ncols,
        figsize=(_FIG_WIDTH_IN, 2.05 * nrows + 1.3),
        sharex=True,
        sharey=True,
        squeeze=False,
    )
    # the paper's convention: broken line the original nose, red solid its (paper scheme's) prediction
    styles = {
        "original": {"color": "k", "ls": "--", "lw": 1.1},
        "paper": {"color": "tab:red", "ls": "-", "lw": 1.6},
        "godunov": {"color": "tab:blue", "ls": "-.", "lw": 1.3},
    }
    for k, ax in enumerate(axes.flat):
        if k >= n:
            ax.set_axis_off()
            continue
        sid = shots.loc[k, "shot_id"]
        d = contours[contours["shot_id"] == sid]
        for name, style in styles.items():
            for part in ("nose", "shank"):
                e = d[(d["curve"] == name) & (d["part"] == part)]
                for side in (1, -1):
                    ax.plot(e["h_m"] * _MM, side * e["r_m"] * _MM, **style)
        row = summary.iloc[k]
        # two lines: one line at the rc font size is wider than a panel of a 7-in figure
        ax.set_title(
            f"{sid}, Vs = {row['striking_velocity_m_s']:.0f} m/s\n"
            f"measured depth {row['depth_measured_m']:.2f} m",
        )
        ax.set_aspect("equal")
        ax.set_xlim(-2.0, shank_to_m * _MM)
        ax.set_ylim(-1.25 * a * _MM, 1.25 * a * _MM)
        if k % ncols == 0:
            ax.set_ylabel("r (mm)")
        if k >= n - ncols:
            ax.set_xlabel("h from the original tip (mm)")
            ax.xaxis.set_tick_params(labelbottom=True)
    handles = [
        Line2D([], [], **styles["original"], label="original nose"),
        Line2D([], [], **styles["paper"], label="predicted, paper scheme"),
        Line2D([], [], **styles["godunov"], label="predicted, default scheme"),
    ]
    fig.legend(handles=handles, loc="outside lower center", ncols=2)
    fig.suptitle(f"Paper Fig. {number}: case {c.number} ({c.aggregate})\n{NO_SILHOUETTES_NOTE}")
    return fig, data


def fig6(numerics: Numerics | None = None, data: dict | None = None):
    """The paper's Fig. 6 (called Fig. 7 in its section 3.3): nose shapes of case 3, see :func:`nose_shapes`."""
    return nose_shapes(3, 6, numerics, data=data)


def fig7(numerics: Numerics | None = None, data: dict | None = None):
    """The paper's Fig. 7 (called Fig. 8 in its section 3.3): nose shapes of case 5, see :func:`nose_shapes`."""
    return nose_shapes(5, 7, numerics, data=data)


# ----------------------------------------------------------------- procedure chapter helpers


# Width of the book's figures: the inline backend saves with bbox_inches="tight" and
# 0.1 in of padding on each side, so 6.8 in at 200 dpi stays within 1400 px (7 in).
_FIG_WIDTH_IN = 6.8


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

    fig, axes = plt.subplots(3, 1, figsize=(_FIG_WIDTH_IN, 8.0), sharex=True)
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
    fig, axes = plt.subplots(4, 2, figsize=(_FIG_WIDTH_IN, 10.0), sharey="col")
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
        figsize=(_FIG_WIDTH_IN, 2.0 * v.size + 1.8),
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
