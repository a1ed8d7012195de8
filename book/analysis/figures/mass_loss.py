"""The paper's mass-loss figures: Figs. 1 (dm/m0 vs Vs^2), 2 (vs Moh rho_t Vs^2/(2 Y_p)) and 4.

Every figure function returns ``(fig, data)``, data a long-format DataFrame of what was plotted,
one row per point: ``series``, ``kind`` ("law": Eqs. (1), (2), the exact integral of Eq. (4);
"procedure": Eqs. (8)-(22); "test": a point of ``data/mass_loss.csv``), ``case``, ``scheme``,
``set``, Vs in m/s, dm/m0 as a fraction and in %, ``valid`` (False for a run that broke down,
:attr:`replicate.Result.valid`: drawn apart, left out of summaries), plus the abscissa where it is
not Vs. The measured mass loss of refs. [6], [7], [13] is not available (``data/mass_loss.csv``
has no rows); the figures then say so on their face.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from replicate import data as _data
from replicate import laws
from replicate.cases import case as _case
from replicate.procedure import SCHEMES

from ._common import (
    CASE_MARKER,
    STYLES,
    _axes,
    _panel,
    _sweep,
    _velocity_array,
    figure,
    legend_below,
    mk,
    note,
    st,
)

#: Text written on a figure whose measured points are missing.
NO_DATA_NOTE = "no measured mass-loss points available:\nsee data appendix"
#: Default striking velocities of the model lines of Figs. 1 and 2, in m/s.
LINE_VELOCITIES = np.linspace(10.0, 1500.0, 150)
#: Default striking velocities of Fig. 4 (the procedure runs at each), in m/s: 200-1500 by 50.
FIG4_VELOCITIES = np.linspace(200.0, 1500.0, 27)

_CASES = (3, 5)
_MARKERS = ("o", "s", "^", "v", "D", "P", "X", "<", ">")
_YLABEL = r"$\Delta m / m_0$ (%)"
_VS = r"striking velocity $V_s$ (m/s)"
_V = "striking_velocity_m_s"


def _mass_loss_table(mass_loss, data_dir) -> pd.DataFrame:
    table = _data.load("mass_loss", data_dir) if mass_loss is None else mass_loss
    if not isinstance(table, pd.DataFrame):
        kind = type(table).__name__  # a ValueError, as for every bad input of the package
        msg = f"mass_loss must be a pandas DataFrame like data.load('mass_loss'), got {kind}"
        raise ValueError(msg)  # noqa: TRY004
    missing = {"striking_velocity_m_s", "mass_loss", "set", "paper_case"} - set(table.columns)
    if missing:
        raise ValueError(f"mass_loss table lacks the column(s) {', '.join(sorted(missing))}")
    return table.reset_index(drop=True)


def _rows(series, kind, case, v, loss, scheme="", set_name="", valid=True, **extra) -> pd.DataFrame:
    v, loss = np.asarray(v, dtype=float), np.asarray(loss, dtype=float)
    frame = {"series": series, "kind": kind, "case": pd.array([case] * v.size, dtype="Int64")}
    frame |= {"scheme": scheme, "set": set_name, "striking_velocity_m_s": v, "mass_loss": loss}
    frame |= {"mass_loss_percent": 100.0 * loss}
    frame["valid"] = np.broadcast_to(np.asarray(valid, dtype=bool), v.shape)
    return pd.DataFrame(frame | {k: np.asarray(x, dtype=float) for k, x in extra.items()})


def _law_line(ax, law, n, x, loss, label):
    kw = st(law, label=label, marker=CASE_MARKER[n], markevery=15, ms=5, mfc="none")
    ax.plot(x, 100 * loss, **kw)


def _tests(ax, table, x_of, extra=None):
    """The measured points of each set (x from ``x_of(row)``, None to skip a row), labelled with
    the set's reference: their frames (the abscissa in column ``extra``), the points skipped."""
    frames, unplaced = [], 0
    for k, (set_name, rows) in enumerate(table.groupby("set", sort=True)):
        label = f"test: {set_name}"
        if "reference_key" in rows:
            label += f" ({rows['reference_key'].iloc[0]})"
        x = np.array([x_of(r) for _, r in rows.iterrows()], dtype=object)
        keep = np.array([xi is not None for xi in x], dtype=bool)
        unplaced += int((~keep).sum())
        if not keep.any():
            continue
        rows, x = rows[keep], x[keep].astype(float)
        vs, loss = rows[_V].to_numpy(float), rows["mass_loss"].to_numpy(float)
        ax.plot(x, 100 * loss, **mk("measured", marker=_MARKERS[k % 9], mfc="none", label=label))
        case = rows["paper_case"].iloc[0]  # every row of a set has its set's case (or none)
        abscissa = {extra: x} if extra else {}
        frames.append(_rows(label, "test", case, vs, loss, set_name=set_name, **abscissa))
    return frames, unplaced


def _law_figure(ax, velocities, mass_loss, data_dir, hardness: bool):
    """Figs. 1 (``hardness`` False: against Vs^2) and 2 (against Moh rho_t Vs^2/(2 Y_p))."""
    fig, ax = _axes(ax, 4.6)
    v = _velocity_array(velocities, LINE_VELOCITIES)
    column = "hardness_group_1" if hardness else "velocity_squared_km2_s2"

    def x_of(n, vs):
        if not hardness:
            return (vs / 1e3) ** 2
        if pd.isna(n):  # a set of no paper case: its Moh, rho_t and Y_p are unknown
            return None
        c = _case(int(n), data_dir)
        return laws.hardness_group(c.projectile, c.target) * vs**2

    frames, pq = [], f"p = {laws.P_PAPER:g}, q = {laws.Q_PAPER:g}"
    for n in _CASES:
        c = _case(n, data_dir)
        c0, moh = f"{c.c0 * 1e6:.3g}", f"{c.target.mohs:g}"
        eq1, eq2 = laws.mass_loss_eq1(v, c.c0), laws.mass_loss_eq2(v, c.projectile, c.target)
        lines = [("eq1", f"Eq. (1), case {n}, c0 = {c0} s²/km²", f"$c_0$ = {c0} s$^2$/km$^2$", eq1)]
        if hardness:
            lines.insert(0, ("eq2", f"Eq. (2), {pq} (case {n} range)", f"${pq}$", eq2))
        else:
            lines.append(("eq2", f"Eq. (2), case {n} (Moh = {moh})", f"Moh {moh}", eq2))
        for law, series, label, loss in lines:
            _law_line(ax, law, n, x_of(n, v), loss, f"{series[:7]}, case {n}: {label}")
            frames.append(_rows(series, "law", n, v, loss, **{column: x_of(n, v)}))
    table = _mass_loss_table(mass_loss, data_dir)
    tests, unplaced = _tests(ax, table, lambda r: x_of(r["paper_case"], r[_V]), column)
    if table.empty:
        note(ax, NO_DATA_NOTE)
    elif unplaced:
        note(ax, f"{unplaced} measured point(s) of no paper case\nnot shown (Moh unknown)")
    xlabel = r"Moh $\rho_t V_s^2 / (2 Y_p)$" if hardness else r"$V_s^2$ (km$^2$/s$^2$)"
    ax.set(xlabel=xlabel, ylabel=_YLABEL)
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0, top=ax.get_ylim()[1] * 1.15)  # room for the note
    legend_below(fig, ax.get_legend_handles_labels()[0])
    return fig, pd.concat(frames + tests, ignore_index=True)


def fig1(ax=None, velocities=None, mass_loss=None, data_dir: str | Path | None = None):
    """The paper's Fig. 1: dm/m0 against Vs^2 (``velocity_squared_km2_s2``), Eqs. (1) and (2).

    ``velocities`` of the lines in m/s (default :data:`LINE_VELOCITIES`); measured points
    ``mass_loss`` as ``data.load("mass_loss")`` gives them (read from ``data_dir`` if omitted).
    """
    return _law_figure(ax, velocities, mass_loss, data_dir, hardness=False)


def fig2(ax=None, velocities=None, mass_loss=None, data_dir: str | Path | None = None):
    """The paper's Fig. 2: dm/m0 against Moh rho_t Vs^2/(2 Y_p) (``hardness_group_1``).

    Eq. (2) is one curve here, drawn over each case's range; Eq. (1) becomes the straight line
    dm/m0 = (c0 / (2 K)) X. A test point is placed only if its ``paper_case`` (3 or 5) gives its
    Moh, rho_t and Y_p; the others are counted on the figure. Parameters: as :func:`fig1`.
    """
    return _law_figure(ax, velocities, mass_loss, data_dir, hardness=True)


def fig4(
    case_number: int, ax=None, velocities=None, mass_loss=None, data_dir=None, schemes=SCHEMES
):
    """One panel of the paper's Fig. 4: dm/m0 against Vs for case 3 (panel a) or case 5 (panel b).

    Eqs. (1), (2), the exact integral of Eq. (4) and :func:`replicate.sweep` (abrasion, the
    case's forcing) under each of ``schemes`` at ``velocities`` (m/s, default
    :data:`FIG4_VELOCITIES`); the case's test points. On given axes the caller draws the legend.
    """
    c = _case(case_number, data_dir)
    own = ax is None
    fig, ax = _axes(ax, 4.6)
    v = _velocity_array(velocities, FIG4_VELOCITIES)
    frames = []
    for key, series, loss in (
        ("eq1", "Eq. (1)", laws.mass_loss_eq1(v, c.c0)),
        ("eq2", "Eq. (2)", laws.mass_loss_eq2(v, c.projectile, c.target)),
        ("exact", "exact integral of Eq. (4)", laws.mass_loss_exact(v, c.projectile, c.target)),
    ):
        ax.plot(v, 100 * loss, **st(key, lw=1.2))
        frames.append(_rows(series, "law", c.number, v, loss))
    for scheme in schemes:
        res = _sweep(c.number, v, scheme, True)
        loss, ok = res["mass_loss"].to_numpy(float), res["valid"].to_numpy(bool)
        label = STYLES[scheme]["label"]
        ax.plot(v[ok], 100 * loss[ok], **mk(scheme, ms=6, mfc="none", label=f"numerical, {label}"))
        if not ok.all():
            lab = f"numerical, {label.split(' ')[0]}: invalid run"
            ax.plot(v[~ok], 100 * loss[~ok], **mk("invalid", ms=6, label=lab))
        series = f"numerical, scheme {scheme}"
        frames.append(_rows(series, "procedure", c.number, v, loss, scheme=scheme, valid=ok))
    table = _mass_loss_table(mass_loss, data_dir)
    mine = table[(table["paper_case"] == c.number).fillna(False)]
    frames += _tests(ax, mine, lambda r: float(r[_V]))[0]
    if mine.empty:
        note(ax, f"no measured mass-loss points for case {c.number}:\nsee data appendix")
    title = f"{_panel(c.number)} case {c.number}: {c.aggregate}, Moh {c.target.mohs:g}"
    ax.set(title=title.strip(), xlabel=_VS, ylabel=_YLABEL)
    ax.set_ylim(bottom=0, top=ax.get_ylim()[1] * 1.2)  # room for the note
    if own:
        legend_below(fig, ax.get_legend_handles_labels()[0])
    return fig, pd.concat(frames, ignore_index=True)


def fig4_panels(**kwargs):
    """The paper's Fig. 4 as the book shows it: :func:`fig4` (``kwargs``) of cases 3 and 5
    stacked, one legend; the panels' data concatenated."""
    fig, axes = figure(len(_CASES), 1, 4.0 * len(_CASES) + 1.4, sharex=True)
    data = [fig4(n, ax=ax, **kwargs)[1] for n, ax in zip(_CASES, axes[:, 0])]
    axes[0, 0].set_xlabel("")
    legend_below(fig, axes[0, 0].get_legend_handles_labels()[0])
    return fig, pd.concat(data, ignore_index=True)


def fig4_summary(data: pd.DataFrame, at) -> pd.DataFrame:
    """Fig. 4's lines at the plotted velocities ``at`` (m/s): one row per case and velocity, a
    column of dm/m0 per series, NaN for an invalid run."""
    lines = data[data["kind"] != "test"].copy()
    lines.loc[~lines["valid"].astype(bool), "mass_loss"] = np.nan  # invalid runs are left out
    keys = ["case", "striking_velocity_m_s"]
    wide = lines.pivot_table("mass_loss", keys, "series", dropna=False, sort=False).reset_index()
    wide.columns.name = None
    picked = []
    for n in pd.unique(wide["case"]):
        for v in at:
            hit = wide[(wide["case"] == n) & np.isclose(wide[_V], v, rtol=0, atol=1e-9)]
            if hit.empty:
                raise ValueError(f"{v:g} m/s is not a plotted velocity of case {n}")
            picked.append(hit)
    order = keys + list(pd.unique(lines["series"]))
    return pd.concat(picked, ignore_index=True)[order]


def fig4_differences(data: pd.DataFrame) -> pd.DataFrame:
    """Largest |numerical/law - 1| of the mass loss (``fig4``'s data, valid runs) against Eq. (2)
    and the exact law, per case and scheme, the velocities (m/s) where they occur and the number
    of invalid runs left out."""
    rows = []
    for n in pd.unique(data["case"].dropna()):
        d = data[data["case"] == n]
        laws_of_case = d[d["kind"] == "law"].set_index(["series", "striking_velocity_m_s"])
        for scheme in pd.unique(d.loc[d["kind"] == "procedure", "scheme"]):
            runs = d[(d["kind"] == "procedure") & (d["scheme"] == scheme)]
            num = runs[runs["valid"].astype(bool)].set_index("striking_velocity_m_s")["mass_loss"]
            out = {"case": int(n), "scheme": scheme}
            for key, series in (("eq2", "Eq. (2)"), ("exact", "exact integral of Eq. (4)")):
                rel = (num / laws_of_case.loc[series, "mass_loss"].reindex(num.index) - 1.0).abs()
                out[f"max_rel_diff_{key}"] = float(rel.max())
                out[f"at_{key}_m_s"] = float(rel.idxmax())
            rows.append(out | {"invalid_runs": int((~runs["valid"]).sum())})
    return pd.DataFrame(rows)


def eq2_vs_exact(velocities=None):
    """How far Eq. (2) departs from the exact law for cases 3 and 5 (not a figure of the paper):
    dm/m0 of both, and Eq. (2)/exact - 1 in %, at ``velocities`` (m/s, default
    :data:`LINE_VELOCITIES`). Data: one row per case and velocity."""
    v = _velocity_array(velocities, LINE_VELOCITIES)
    fig, ((top,), (bottom,)) = figure(2, 1, 6.4, sharex=True)
    frames = []
    for n in _CASES:
        c = _case(n)
        eq2 = laws.mass_loss_eq2(v, c.projectile, c.target)
        exact = laws.mass_loss_exact(v, c.projectile, c.target)
        frame = {"case": n, "striking_velocity_m_s": v, "eq2": eq2, "exact": exact}
        frame |= {"eq2_percent": 100 * eq2, "exact_percent": 100 * exact}
        frames.append(pd.DataFrame(frame | {"departure_percent": 100 * (eq2 / exact - 1.0)}))
        _law_line(top, "eq2", n, v, eq2, f"Eq. (2), case {n}")
        _law_line(top, "exact", n, v, exact, f"exact, case {n}")
        _law_line(bottom, "eq2", n, v, frames[-1]["departure_percent"] / 100, f"case {n}")
    top.set_ylabel(_YLABEL)
    bottom.set(ylabel="Eq. (2) / exact $-$ 1 (%)", xlabel=_VS)
    for a in (top, bottom):
        a.set_xlim(0, v.max())
        a.set_ylim(bottom=0)
        a.legend(loc="upper left")
    return fig, pd.concat(frames, ignore_index=True)
