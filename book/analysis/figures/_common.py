"""What the figure modules of the paper's chapters share: line styles, the book's figure width
and small helpers (a paper case's sweep, tip depths of valid runs, axes, panel letters)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from replicate.cases import case as _case
from replicate.laws import velocities as _check_velocities
from replicate.procedure import sweep

_STYLE = {
    "godunov": {"color": "tab:red", "ls": "-", "label": "with abrasion, default scheme (godunov)"},
    "paper": {"color": "tab:blue", "ls": "-.", "label": "with abrasion, paper scheme"},
}
_SHORT = {"godunov": "default scheme", "paper": "paper scheme"}
_CASE_LS = {3: "-", 5: "--"}
_MM = 1e3

# Width of the book's figures in inches: the inline backend saves with bbox_inches="tight" and
# 0.1 in of padding on each side, so 6.8 in at 200 dpi stays within 1400 px (7 in).
FIG_WIDTH_IN = 6.8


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
