"""Figure and tables of the decomposition (:mod:`analysis.decomposition`): the ladder of the steps'
effects, and the chapter's HTML tables of the steps and the odd-even pattern.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from analysis.decomposition import STEPS

from ._common import STYLES, figure
from .artefact import html_table

#: Style key (:data:`analysis.figures._common.STYLES`) of each step: the admissible scheme's or
#: its wear law's; the paper scheme's, with its tip rule if it has one (not the junction's).
_TIPS = {"one-sided": "paper_one_sided", "remesh": "paper_remesh"}
STEP_KEYS = {
    s.key: s.options.get("law", "godunov") if s.scheme == "godunov"
    else _TIPS.get(s.options.get("tip"), "paper")
    for s in STEPS
}  # fmt: skip


def ladder_figure(table: pd.DataFrame):
    """The steps of :func:`analysis.decomposition.steps_table` on the ladder and the bound.

    Each row is a bar from the parent step's effect (0, the rigid depth, for the printed scheme)
    to the step's effect in percent; the false-nose bound is hatched. A step that is not
    converged or not valid has no bar, only its status. Data: the drawn rows, effects in %.
    """
    sel = table[table["role"].isin(("ladder", "bound"))]
    n_cases, rows_per = sel["case"].nunique(), sel.groupby("case").size().max()
    fig, axes = figure(n_cases, 1, height=n_cases * (0.42 * rows_per + 1.0), sharex=True)
    drawn = []
    for ax, (n, g) in zip(axes[:, 0], sel.groupby("case", sort=True)):
        effects = g.set_index("step")["effect"] * 100.0
        for y, row in enumerate(g.itertuples()):
            start = effects.get(row.parent, 0.0) if row.parent else 0.0
            end = row.effect * 100.0
            key = STEP_KEYS[row.step]
            shown = row.status == "converged" and np.isfinite(start)
            out = {"case": n, "step": row.step, "label": row.label, "from_pct": start}
            drawn.append(out | {"to_pct": end if shown else np.nan, "status": row.status})
            if not shown:
                ax.text(np.nan_to_num(start), y, f" {row.status}", va="center", color="0.3")
                continue
            hatch = "//" if row.role == "bound" else None
            ax.barh(y, end - start, left=start, height=0.6, color=STYLES[key]["color"], hatch=hatch,
                    edgecolor="black", lw=0.6, gid=key)  # fmt: skip
            right = end >= start  # the label at the bar's end, outside the bar
            ax.text(end + (0.4 if right else -0.4), y, f"{end:.1f} %", va="center",
                    ha="left" if right else "right")  # fmt: skip
        ax.axvline(0.0, color="black", lw=0.8)
        ax.set_yticks(range(len(g)), g["label"])
        ax.set_title(f"case {n}, {g['striking_velocity_m_s'].iloc[0]:.0f} m/s")
        ax.set(ylim=(len(g) - 0.4, -0.6), xlim=(-6.0, 30.0))  # effects > 0; room for labels
    axes[-1, 0].set_xlabel("depth shallower than rigid (%)")
    return fig, pd.DataFrame(drawn)


def steps_html(table: pd.DataFrame) -> str:
    """The steps table for the chapter, effects and shares in % (blank where a step is not quoted;
    the bound has a survival instead of a share). Every step is quoted at the same finest level, so
    the numerics are left to the caption (narrow enough for the column at 1280 px)."""
    share, increment = (table[c].where(table["role"] != "bound") for c in ("share", "increment"))
    return html_table(table.assign(share=share, increment=increment), {
        "case": "case", "label": "step", "status": "status",
        "last_change": ("last change (%)", "{:.2g}", 100), "effect": ("effect (%)", "{:+.2f}", 100),
        "tip_effect": ("tip-depth effect (%)", "{:+.2f}", 100), "share": ("share (%)", "{:.1f}", 100),
        "increment": ("increment (%)", "{:+.1f}", 100), "survival": ("survival (%)", "{:.0f}", 100),
    }, na_rep="")  # fmt: skip


def sawtooth_html(saw: pd.DataFrame) -> str:
    """The table of :func:`analysis.decomposition.sawtooth_table` for the chapter."""
    return html_table(saw, {
        "case": "case", "junction": "junction", "nodes": "nodes", "dt_s": ("dt (ns)", "{:.3g}", 1e9),
        "sawtooth": "sawtooth", "staircase": "staircase",
        "odd_even_load": ("dynamic load change (%)", "{:+.2g}", 100),
    }, na_rep="")  # fmt: skip
