"""What every figure module shares: the one style table of schemes and models, the book's figure
width, legend and panel helpers, and the sweeps of a paper case.

Style rules of the book's figures: the hue (and line style) names the scheme or model
(:data:`STYLES`); a shade of that hue a parameter (velocity, friction, tip radius: :func:`shades`);
the marker the paper case (:data:`CASE_MARKER`). Every drawn artist of a scheme or model carries
its key as ``gid`` (tests check its style against the table).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.colors import to_rgb
from matplotlib.legend_handler import HandlerTuple
from matplotlib.lines import Line2D

from replicate.cases import case as _case
from replicate.laws import velocities as _check_velocities
from replicate.procedure import sweep

#: Colour, line style, marker and legend label (mathtext where it has maths) of each scheme and
#: model: the only place where they are defined.
STYLES = {
    key: {"color": color, "ls": ls, "marker": marker, "label": label}
    for key, color, ls, marker, label in (
        ("godunov", "tab:red", "-", "o", "admissible (Godunov) scheme"),
        ("paper", "tab:blue", "-.", "x", "paper's scheme as printed"),
        ("paper_one_sided", "tab:cyan", "--", "+", "one-sided tip"),
        ("paper_remesh", "tab:pink", ":", "d", "remeshed tip"),
        ("eq7", "0.25", "-", "", "Eq. (7), the paper's wear law"),
        ("sliding", "tab:olive", "--", "^", "sliding law"),
        ("rigid", "black", "--", "", "rigid projectile"),
        ("forrestal", "0.45", ":", "", "Forrestal's closed form"),
        ("eq1", "tab:brown", ":", "s", "Eq. (1), $c_0 V_s^2/2$"),
        ("eq2", "tab:green", "--", "o", "Eq. (2), $p X^q$"),
        ("exact", "tab:purple", "-", "", r"exact, $1 - \exp(-p X^q)$"),
        ("measured", "black", "none", "o", "measured"),
        ("flagged", "black", "none", "o", "flagged (circled)"),
        ("invalid", "0.55", ":", "x", "invalid run"),
    )
}
#: Marker of each paper case (with a scheme's colour).
CASE_MARKER = {3: "o", 5: "s"}
#: Colours of data series that are not a scheme or model (measured sets, calibration series).
SERIES_COLOURS = ("#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#a6761d")
_MM = 1e3

# Width of the book's figures in inches. On a phone (390 px) an output image gets 342 CSS px: text
# of s pt in a PNG w in wide renders at s * 342 / (72 w) px, 10 px for 12 pt at 5.7 in. The inline
# backend saves with bbox_inches="tight" and 0.1 in of padding on each side: 5.4 in gives 5.6 in.
FIG_WIDTH_IN = 5.4


def st(key: str, **kw) -> dict:
    """Keyword arguments of ``ax.plot`` for a line of ``key`` (:data:`STYLES`); ``kw`` overrides
    or adds (line width, a label, a shade of the colour from :func:`shades`)."""
    s = STYLES[key]
    return {"color": s["color"], "ls": s["ls"], "label": s["label"], "gid": key} | kw


def mk(key: str, **kw) -> dict:
    """Keyword arguments of ``ax.plot`` for markers of ``key`` without a line."""
    s = STYLES[key]
    out = {"color": s["color"], "marker": s["marker"] or "o", "ls": "none", "label": s["label"]}
    if key == "flagged":  # a ring around the measured point
        out |= {"ms": 13, "mfc": "none", "mew": 1.2}
    return out | {"gid": key} | kw


def handle(key: str, **kw) -> Line2D:
    """A legend entry of ``key``'s line."""
    return Line2D([], [], **st(key, **kw))


def shades(key: str, n: int) -> list:
    """``n`` shades of ``key``'s colour, light to full (mixed with white: the hue stays)."""
    rgb = np.array(to_rgb(STYLES[key]["color"]))
    return [tuple(1 - t * (1 - rgb)) for t in np.linspace(0.35, 1.0, n)] if n > 1 else [tuple(rgb)]


def figure(nrows=1, ncols=1, height=3.6, **kw):
    """``plt.subplots`` at the book's width, ``height`` in inches, axes always 2-d."""
    return plt.subplots(nrows, ncols, figsize=(FIG_WIDTH_IN, height), squeeze=False, **kw)


def legend_below(fig, handles=None, ncols=1, labels=None, **kw):
    """One legend under all panels (inside them legends hid data) of ``handles`` (default: the
    first axes' labelled artists; a tuple of handles is one entry) and their ``labels``."""
    handles = handles if handles is not None else fig.axes[0].get_legend_handles_labels()[0]
    labels = [h.get_label() for h in handles] if labels is None else labels
    kw |= {"handler_map": {tuple: HandlerTuple(ndivide=None)}}
    return fig.legend(handles, labels, loc="outside lower center", ncols=ncols, **kw)


def case_handles(cases) -> list:
    """Legend entries of the paper cases' markers."""
    kw = {"color": "0.3", "ls": "none", "mfc": "none"}
    return [Line2D([], [], marker=CASE_MARKER[n], label=f"case {n}", **kw) for n in cases]


def note(ax, text):
    """A boxed note at the top of the axes (e.g. that measured points are missing)."""
    box = {"boxstyle": "round", "facecolor": "lightyellow", "edgecolor": "0.6"}
    ax.text(0.5, 0.97, text, transform=ax.transAxes, ha="center", va="top", bbox=box)


def _velocity_array(velocities, default) -> np.ndarray:
    v = default if velocities is None else velocities
    return np.atleast_1d(_check_velocities(v, "velocities")).astype(float)


def _sweep(case_number, velocities, scheme, abrasion) -> pd.DataFrame:
    return sweep(_case(case_number), velocities, abrasion=abrasion, scheme=scheme)


def _tip(runs: pd.DataFrame) -> np.ndarray:
    """Tip depths of a sweep in m, NaN where the run is not valid (never drawn or quoted)."""
    return runs["tip_depth_m"].where(runs["valid"]).to_numpy()


def _axes(ax, height):
    if ax is None:
        ax = figure(height=height)[1][0, 0]
    return ax.figure, ax


def _panel(case_number: int) -> str:
    return {3: "(a)", 5: "(b)"}.get(case_number, "")
