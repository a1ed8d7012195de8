"""The paper's mass-loss figures: Figs. 1 (dm/m0 vs Vs^2), 2 (vs Moh rho_t Vs^2/(2 Y_p)) and 4.

Every figure function returns ``(fig, data)``: the Matplotlib figure and a long-format
:class:`pandas.DataFrame` of exactly what was plotted, one row per plotted point, with the columns

``series``
    Legend label of the line or point set.
``kind``
    ``"law"`` (Eqs. (1), (2), the exact integral of Eq. (4)), ``"procedure"`` (the numerical
    procedure, Eqs. (8)-(22)) or ``"test"`` (a measured point of ``data/mass_loss.csv``).
``case``
    The paper's case (3 or 5); <NA> for a test point of no case.
``scheme``, ``set``
    The procedure's scheme, the test point's set ("" otherwise).
``striking_velocity_m_s``, ``mass_loss``
    SI values: Vs in m/s and dm/m0 as a fraction.
``mass_loss_percent``
    The plotted ordinate, dm/m0 in %.
``valid``
    False for a run of the procedure that ended in a breakdown of its scheme (the sweep's
    ``valid`` column, :attr:`replicate.Result.valid`); True for every other row. Fig. 4 draws
    such runs apart (grey, labelled "invalid run") and its summaries leave them out.

plus the plotted abscissa where it is not Vs: ``velocity_squared_km2_s2`` (Fig. 1) or
``hardness_group_1`` (Fig. 2, the dimensionless Moh rho_t Vs^2/(2 Y_p)).

The measured mass loss of refs. [6], [7], [13] is not available (``data/mass_loss.csv`` has no
rows); the figures then say so on their face. Points added with ``python -m replicate digitize``
appear without any change here.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from replicate import data as _data
from replicate import laws
from replicate.cases import case as _case
from replicate.procedure import Numerics, sweep

__all__ = [
    "FIG4_VELOCITIES",
    "LINE_VELOCITIES",
    "NO_DATA_NOTE",
    "eq2_vs_exact",
    "eq2_vs_exact_table",
    "fig1",
    "fig2",
    "fig4",
    "fig4_differences",
    "fig4_summary",
]

#: Text written on a figure whose measured points are missing.
NO_DATA_NOTE = "no measured mass-loss points available: see data appendix"
#: Default striking velocities of the model lines of Figs. 1 and 2, in m/s.
LINE_VELOCITIES = np.linspace(10.0, 1500.0, 150)
#: Default striking velocities of Fig. 4 (the procedure runs at each), in m/s: 200-1500 by 50.
FIG4_VELOCITIES = np.linspace(200.0, 1500.0, 27)

_CASES = (3, 5)
_COLOURS = {3: "tab:red", 5: "tab:blue"}
_MARKERS = ("o", "s", "^", "v", "D", "P", "X", "<", ">")
_COLUMNS = [
    "series",
    "kind",
    "case",
    "scheme",
    "set",
    "striking_velocity_m_s",
    "mass_loss",
    "mass_loss_percent",
    "valid",
]


def _velocities(velocities, default):
    v = default if velocities is None else velocities
    return np.atleast_1d(laws.velocities(v, "velocities")).astype(float)


def _mass_loss_table(mass_loss, data_dir) -> pd.DataFrame:
    """The measured points: the given DataFrame, or ``data.load("mass_loss", data_dir)``."""
    table = _data.load("mass_loss", data_dir) if mass_loss is None else mass_loss
    if not isinstance(table, pd.DataFrame):
        kind = type(table).__name__
        raise ValueError(  # noqa: TRY004 - the package reports every bad input as ValueError
            f"mass_loss must be a pandas DataFrame like data.load('mass_loss'), got {kind}"
        )
    missing = {"striking_velocity_m_s", "mass_loss", "set", "paper_case"} - set(table.columns)
    if missing:
        raise ValueError(f"mass_loss table lacks the column(s) {', '.join(sorted(missing))}")
    return table.reset_index(drop=True)


def _rows(series, kind, case, v, loss, scheme="", set_name="", valid=True, **extra) -> pd.DataFrame:
    v = np.asarray(v, dtype=float)
    loss = np.asarray(loss, dtype=float)
    frame = pd.DataFrame(
        {
            "series": series,
            "kind": kind,
            "case": pd.array([case] * v.size, dtype="Int64"),
            "scheme": scheme,
            "set": set_name,
            "striking_velocity_m_s": v,
            "mass_loss": loss,
            "mass_loss_percent": 100.0 * loss,
            "valid": np.broadcast_to(np.asarray(valid, dtype=bool), v.shape),
        }
    )
    for name, values in extra.items():
        frame[name] = np.asarray(values, dtype=float)
    return frame


def _axes(ax, figsize=None):
    if ax is None:
        _, ax = plt.subplots(figsize=figsize)
    return ax.figure, ax


def _no_data(ax, text=NO_DATA_NOTE):
    ax.text(
        0.5,
        0.97,
        text,
        transform=ax.transAxes,
        ha="center",
        va="top",
        bbox={"boxstyle": "round", "facecolor": "lightyellow", "edgecolor": "0.6"},
    )


def _concat(frames, extra=()) -> pd.DataFrame:
    cols = _COLUMNS + list(extra)
    frames = [f for f in frames if len(f)]
    return pd.concat(frames, ignore_index=True)[cols] if frames else pd.DataFrame(columns=cols)


def _case_of(row) -> int | None:
    """The paper case of a mass-loss row (every row of a set has its set's case), or None."""
    c = row["paper_case"]
    return None if pd.isna(c) else int(c)


def _test_label(set_name: str, table: pd.DataFrame) -> str:
    key = table.loc[table["set"] == set_name, "reference_key"] if "reference_key" in table else None
    return f"test: {set_name}" + (f" ({key.iloc[0]})" if key is not None and len(key) else "")


def fig1(ax=None, velocities=None, mass_loss=None, data_dir: str | Path | None = None):
    """The paper's Fig. 1: dm/m0 against Vs^2 with Eq. (1) (c0 of cases 3 and 5) and Eq. (2).

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure if omitted.
    velocities : array, optional
        Striking velocities of the model lines in m/s (default 10-1500 m/s, 150 points).
    mass_loss : pandas.DataFrame, optional
        Measured points as returned by ``data.load("mass_loss")``; read from ``data_dir`` if
        omitted.
    data_dir : str or Path, optional
        Data folder (default: the project's ``data/``), for the points and the cases.

    Returns
    -------
    (matplotlib.figure.Figure, pandas.DataFrame)
        The figure and what it plotted (see the module docstring), with ``velocity_squared_km2_s2``.
    """
    fig, ax = _axes(ax)
    v = _velocities(velocities, LINE_VELOCITIES)
    frames = []
    for n in _CASES:
        c = _case(n, data_dir)
        for label, loss, style in (
            (f"Eq. (1), case {n}, c0 = {c.c0 * 1e6:.3g} s²/km²", laws.mass_loss_eq1(v, c.c0), "-"),
            (
                f"Eq. (2), case {n} (Moh = {c.target.mohs:g})",
                laws.mass_loss_eq2(v, c.projectile, c.target),
                "--",
            ),
        ):
            loss = np.atleast_1d(loss)
            ax.plot((v / 1e3) ** 2, 100 * loss, style, color=_COLOURS[n], label=label)
            frames.append(_rows(label, "law", n, v, loss, velocity_squared_km2_s2=(v / 1e3) ** 2))
    table = _mass_loss_table(mass_loss, data_dir)
    for k, (set_name, rows) in enumerate(table.groupby("set", sort=True)):
        vs, loss = rows["striking_velocity_m_s"].to_numpy(float), rows["mass_loss"].to_numpy(float)
        label = _test_label(set_name, table)
        ax.plot(
            (vs / 1e3) ** 2,
            100 * loss,
            _MARKERS[k % len(_MARKERS)],
            color="k",
            mfc="none",
            label=label,
        )
        frames.append(
            _rows(
                label,
                "test",
                _case_of(rows.iloc[0]),
                vs,
                loss,
                set_name=set_name,
                velocity_squared_km2_s2=(vs / 1e3) ** 2,
            )
        )
    if table.empty:
        _no_data(ax)
    ax.set_xlabel("Vs² (km²/s²)")
    ax.set_ylabel("dm/m0 (%)")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.legend(loc="upper left", bbox_to_anchor=(0.0, 0.9))  # under the note
    return fig, _concat(frames, ["velocity_squared_km2_s2"])


def fig2(ax=None, velocities=None, mass_loss=None, data_dir: str | Path | None = None):
    """The paper's Fig. 2: dm/m0 against Moh rho_t Vs^2/(2 Y_p), Eqs. (2) and (1) of both cases.

    Eq. (2) is one curve in these coordinates; it is drawn over each case's range of the group
    (Vs within ``velocities``). Eq. (1) of each case becomes the straight line
    dm/m0 = (c0 / (2 K)) X with K = Moh rho_t/(2 Y_p). A test point is placed only if it belongs to
    case 3 or 5 (``paper_case``), whose Moh, rho_t and Y_p are known; the others are counted on
    the figure.

    Parameters, returns: as :func:`fig1`; the abscissa column is ``hardness_group_1``.
    """
    fig, ax = _axes(ax)
    v = _velocities(velocities, LINE_VELOCITIES)
    frames = []
    for n in _CASES:
        c = _case(n, data_dir)
        k = laws.hardness_group(c.projectile, c.target)
        x = k * v**2
        for label, loss, style in (
            (
                f"Eq. (2), p = {laws.P_PAPER:g}, q = {laws.Q_PAPER:g} (case {n} range)",
                laws.mass_loss_eq2(v, c.projectile, c.target),
                "-",
            ),
            (f"Eq. (1), case {n}, c0 = {c.c0 * 1e6:.3g} s²/km²", laws.mass_loss_eq1(v, c.c0), ":"),
        ):
            loss = np.atleast_1d(loss)
            ax.plot(
                x,
                100 * loss,
                style,
                color=_COLOURS[n],
                label=label,
                lw=2.4 if style == "-" and n == 3 else 1.5,
            )
            frames.append(_rows(label, "law", n, v, loss, hardness_group_1=x))
    table = _mass_loss_table(mass_loss, data_dir)
    unplaced = 0
    for j, (set_name, rows) in enumerate(table.groupby("set", sort=True)):
        label = _test_label(set_name, table)
        placed = []
        for _, row in rows.iterrows():
            cn = _case_of(row)
            if cn is None:
                unplaced += 1
                continue
            c = _case(cn, data_dir)
            vs = float(row["striking_velocity_m_s"])
            placed.append(
                (
                    cn,
                    vs,
                    float(row["mass_loss"]),
                    laws.hardness_group(c.projectile, c.target) * vs**2,
                )
            )
        if placed:
            cn, vs, loss, x = map(np.array, zip(*placed))
            ax.plot(x, 100 * loss, _MARKERS[j % len(_MARKERS)], color="k", mfc="none", label=label)
            frames.append(
                _rows(label, "test", int(cn[0]), vs, loss, set_name=set_name, hardness_group_1=x)
            )
    if table.empty:
        _no_data(ax)
    elif unplaced:
        _no_data(ax, f"{unplaced} measured point(s) of no paper case not shown (Moh unknown)")
    ax.set_xlabel("Moh ρt Vs² / (2 Yp) (dimensionless)")
    ax.set_ylabel("dm/m0 (%)")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.legend(loc="upper left", bbox_to_anchor=(0.0, 0.9))  # under the note
    return fig, _concat(frames, ["hardness_group_1"])


def fig4(
    case_number: int,
    ax=None,
    velocities=None,
    mass_loss=None,
    data_dir: str | Path | None = None,
    schemes=("godunov", "paper"),
    numerics: Numerics | None = None,
):
    """One panel of the paper's Fig. 4: dm/m0 against Vs for case 3 (panel a) or case 5 (panel b).

    Lines: Eq. (1) with the case's c0, Eq. (2), the exact integral of Eq. (4), and the numerical
    procedure (:func:`replicate.sweep`, ``abrasion=True``, the paper's forcing of the case) under
    each scheme of ``schemes``; markers: the case's test points of ``data/mass_loss.csv`` (or a
    note on the figure that there are none).

    Parameters
    ----------
    case_number : int
        3 or 5.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure if omitted.
    velocities : array, optional
        Striking velocities in m/s (default :data:`FIG4_VELOCITIES`, 200-1500 m/s by 50).
    mass_loss, data_dir
        As in :func:`fig1`.
    schemes : sequence of {"godunov", "paper"}
        Schemes of the procedure to draw.
    numerics : replicate.Numerics, optional
        Numerical parameters (default: each scheme's default).

    Returns
    -------
    (matplotlib.figure.Figure, pandas.DataFrame)
        The figure and what it plotted (see the module docstring).
    """
    c = _case(case_number, data_dir)
    fig, ax = _axes(ax)
    v = _velocities(velocities, FIG4_VELOCITIES)
    frames = []
    lines = (
        ("Eq. (1)", laws.mass_loss_eq1(v, c.c0), {"ls": ":", "color": "0.35"}),
        (
            "Eq. (2)",
            laws.mass_loss_eq2(v, c.projectile, c.target),
            {"ls": "--", "color": "tab:green"},
        ),
        (
            "exact integral of Eq. (4)",
            laws.mass_loss_exact(v, c.projectile, c.target),
            {"ls": "-", "color": "tab:purple", "lw": 1.0},
        ),
    )
    for label, loss, style in lines:
        loss = np.atleast_1d(loss)
        ax.plot(v, 100 * loss, label=label, **style)
        frames.append(_rows(label, "law", c.number, v, loss))
    marks = {
        "godunov": ("o", "tab:red", "numerical, scheme godunov"),
        "paper": ("x", "tab:blue", "numerical, scheme paper"),
    }
    for scheme in schemes:
        if scheme not in marks:
            raise ValueError(f"scheme must be one of {', '.join(marks)}, got {scheme!r}")
        res = sweep(
            c.projectile,
            c.target,
            v,
            forcing=c.forcing,
            abrasion=True,
            scheme=scheme,
            numerics=numerics,
        )
        marker, colour, label = marks[scheme]
        loss = res["mass_loss"].to_numpy(float)
        valid = res["valid"].to_numpy(bool)
        for ok, (col, name) in (
            (True, (colour, label)),
            (False, ("0.55", f"{label}, invalid run")),
        ):
            if (valid == ok).any():
                ax.plot(
                    v[valid == ok],
                    100 * loss[valid == ok],
                    marker,
                    color=col,
                    ms=4,
                    mfc="none" if marker == "o" else None,
                    label=name,
                )
        frames.append(_rows(label, "procedure", c.number, v, loss, scheme=scheme, valid=valid))
    table = _mass_loss_table(mass_loss, data_dir)
    mine = table[(table["paper_case"] == c.number).fillna(False)]
    for k, (set_name, rows) in enumerate(mine.groupby("set", sort=True)):
        label = _test_label(set_name, table)
        vs, loss = rows["striking_velocity_m_s"].to_numpy(float), rows["mass_loss"].to_numpy(float)
        ax.plot(vs, 100 * loss, _MARKERS[(k + 2) % len(_MARKERS)], color="k", ms=6, label=label)
        frames.append(_rows(label, "test", c.number, vs, loss, set_name=set_name))
    if mine.empty:
        _no_data(ax, f"no measured mass-loss points for case {c.number}: see data appendix")
    panel = {3: "(a)", 5: "(b)"}.get(c.number, "")
    ax.set_title(f"{panel} case {c.number}: {c.aggregate} aggregate, Moh {c.target.mohs:g}".strip())
    ax.set_xlabel("striking velocity Vs (m/s)")
    ax.set_ylabel("dm/m0 (%)")
    ax.set_ylim(bottom=0)
    ax.legend(loc="upper left", bbox_to_anchor=(0.0, 0.9))  # under the note
    return fig, _concat(frames)


def fig4_summary(data: pd.DataFrame, at=(400.0, 800.0, 1200.0)) -> pd.DataFrame:
    """Fig. 4's lines at a few striking velocities, one row per (case, velocity).

    Parameters
    ----------
    data : pandas.DataFrame
        ``fig4``'s data (one or several cases concatenated).
    at : sequence of float
        Striking velocities in m/s; each must be one of the plotted velocities.

    Returns
    -------
    pandas.DataFrame
        Columns ``case``, ``striking_velocity_m_s`` and one column per law or procedure series
        (dm/m0 as a fraction), named after the series; NaN where the run is invalid.
    """
    lines = data[data["kind"] != "test"].copy()
    lines.loc[~lines["valid"].astype(bool), "mass_loss"] = np.nan  # invalid runs are left out
    wide = lines.pivot_table(
        dropna=False,
        index=["case", "striking_velocity_m_s"],
        columns="series",
        values="mass_loss",
        sort=False,
    ).reset_index()
    wide.columns.name = None
    picked = []
    for n in pd.unique(wide["case"]):
        of_case = wide[wide["case"] == n]
        for v in at:
            hit = of_case[np.isclose(of_case["striking_velocity_m_s"], v, rtol=0, atol=1e-9)]
            if hit.empty:
                raise ValueError(f"{v:g} m/s is not a plotted velocity of case {n}")
            picked.append(hit)
    order = ["case", "striking_velocity_m_s"] + list(pd.unique(lines["series"]))
    return pd.concat(picked, ignore_index=True)[order]


def fig4_differences(data: pd.DataFrame) -> pd.DataFrame:
    """Largest relative difference of the numerical mass loss from Eq. (2) and from the exact law.

    Parameters
    ----------
    data : pandas.DataFrame
        ``fig4``'s data (one or several cases).

    Returns
    -------
    pandas.DataFrame
        One row per (case, scheme): ``case``, ``scheme``, ``max_rel_diff_eq2`` and
        ``max_rel_diff_exact`` (largest |numerical/law - 1| over the plotted velocities of the
        valid runs) and the velocities where they occur, ``at_eq2_m_s``, ``at_exact_m_s``, and
        ``invalid_runs``, the number of runs left out.
    """
    rows = []
    for n in pd.unique(data["case"].dropna()):
        d = data[data["case"] == n]
        laws_ = {
            s: d[(d["kind"] == "law") & (d["series"] == s)].set_index("striking_velocity_m_s")[
                "mass_loss"
            ]
            for s in ("Eq. (2)", "exact integral of Eq. (4)")
        }
        for scheme in pd.unique(d.loc[d["kind"] == "procedure", "scheme"]):
            runs = d[(d["kind"] == "procedure") & (d["scheme"] == scheme)]
            num = runs[runs["valid"].astype(bool)].set_index("striking_velocity_m_s")["mass_loss"]
            out = {"case": int(n), "scheme": scheme, "invalid_runs": int((~runs["valid"]).sum())}
            for key, law in (
                ("eq2", laws_["Eq. (2)"]),
                ("exact", laws_["exact integral of Eq. (4)"]),
            ):
                rel = (num / law.reindex(num.index) - 1.0).abs()
                out[f"max_rel_diff_{key}"] = float(rel.max())
                out[f"at_{key}_m_s"] = float(rel.idxmax())
            rows.append(out)
    return pd.DataFrame(
        rows,
        columns=[
            "case",
            "scheme",
            "max_rel_diff_eq2",
            "at_eq2_m_s",
            "max_rel_diff_exact",
            "at_exact_m_s",
            "invalid_runs",
        ],
    )


def eq2_vs_exact(velocities=None, data_dir: str | Path | None = None, figsize=(7.0, 3.8)):
    """How far Eq. (2) departs from the exact law for cases 3 and 5 (not a figure of the paper).

    Left: dm/m0 of both laws against Vs; right: the relative departure Eq. (2)/exact - 1 in %.

    Parameters
    ----------
    velocities : array, optional
        Striking velocities in m/s (default 10-1500 m/s, 150 points).
    data_dir : str or Path, optional
        Data folder for the cases.
    figsize : (float, float)
        Figure size in inches.

    Returns
    -------
    (matplotlib.figure.Figure, pandas.DataFrame)
        The figure and a DataFrame with ``case``, ``striking_velocity_m_s``, ``eq2``, ``exact``
        (dm/m0, fractions), ``eq2_percent``, ``exact_percent`` and ``departure_percent``.
    """
    v = _velocities(velocities, LINE_VELOCITIES)
    frame = eq2_vs_exact_table(v, data_dir)
    fig, (left, right) = plt.subplots(1, 2, figsize=figsize)
    for n, d in frame.groupby("case", sort=True):
        left.plot(
            d["striking_velocity_m_s"],
            d["eq2_percent"],
            "--",
            color=_COLOURS[n],
            label=f"Eq. (2), case {n}",
        )
        left.plot(
            d["striking_velocity_m_s"],
            d["exact_percent"],
            "-",
            color=_COLOURS[n],
            lw=1.0,
            label=f"exact, case {n}",
        )
        right.plot(
            d["striking_velocity_m_s"], d["departure_percent"], color=_COLOURS[n], label=f"case {n}"
        )
    left.set_xlabel("striking velocity Vs (m/s)")
    left.set_ylabel("dm/m0 (%)")
    left.legend()
    right.set_xlabel("striking velocity Vs (m/s)")
    right.set_ylabel("Eq. (2) / exact - 1 (%)")
    right.legend()
    for a in (left, right):
        a.set_xlim(0, v.max())
        a.set_ylim(bottom=0)
    return fig, frame


def eq2_vs_exact_table(velocities, data_dir: str | Path | None = None) -> pd.DataFrame:
    """Eq. (2) and the exact law at ``velocities`` (m/s), cases 3 and 5 (see ``eq2_vs_exact``)."""
    v = _velocities(velocities, LINE_VELOCITIES)
    frames = []
    for n in _CASES:
        c = _case(n, data_dir)
        eq2 = np.atleast_1d(laws.mass_loss_eq2(v, c.projectile, c.target))
        exact = np.atleast_1d(laws.mass_loss_exact(v, c.projectile, c.target))
        frames.append(
            pd.DataFrame(
                {
                    "case": n,
                    "striking_velocity_m_s": v,
                    "eq2": eq2,
                    "exact": exact,
                    "eq2_percent": 100 * eq2,
                    "exact_percent": 100 * exact,
                    "departure_percent": 100 * (eq2 / exact - 1.0),
                }
            )
        )
    return pd.concat(frames, ignore_index=True)
