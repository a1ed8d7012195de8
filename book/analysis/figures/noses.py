"""Figures of the nose-shape chapter: the paper's Figs. 6 and 7 (original and predicted nose shapes
of cases 3 and 5; the paper's section 3.3 calls them Figs. 7 and 8). The paper's experimental nose
silhouettes (photographs) are not available; the figures say so on their face.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.lines import Line2D

from replicate.cases import case as _case
from replicate.procedure import SCHEMES, simulate

from ._common import _MM, STYLES, figure, legend_below, st

#: Written on Figs. 6 and 7.
NO_SILHOUETTES_NOTE = "experimental nose silhouettes\n(the paper's photographs) not available"
_SHANK_TO_M = 0.05  # the shank is drawn up to h = 5 cm


def nose_shapes(case_number: int, data: dict | None = None):
    """Original and predicted nose shapes at the striking velocities of the case's test shots.

    One panel per shot: the original ogive and each scheme's final contour, mirrored, continued
    by the shank (r = a) to h = 5 cm. ``data`` (computed if not given):
    ``"contours"`` (upper half, h and r in m, of each nose and its shank) and ``"summary"`` per
    shot (nose lengths, :attr:`replicate.Nose.length`, and the body's front from the original
    tip, m; mass losses; depths, m).
    """
    c = _case(case_number)
    a = c.projectile.radius
    if data is None:  # each scheme at each test shot's velocity
        shots = c.shots().sort_values("striking_velocity_m_s").reset_index(drop=True)
        frames, summary = [], []
        for _, shot in shots.iterrows():
            vs = float(shot["striking_velocity_m_s"])
            labels = {"shot_id": shot["shot_id"], "striking_velocity_m_s": vs}
            res = {s: simulate(c, vs, scheme=s) for s in SCHEMES}
            curves = {"original": res["godunov"].nose_initial, **{s: res[s].nose for s in SCHEMES}}
            for name, nose in curves.items():
                points = {"point": np.arange(nose.r.size), "h_m": nose.h, "r_m": nose.r}
                frames.append(pd.DataFrame(labels | {"curve": name, "part": "nose"} | points))
                h = [float(nose.h[-1]), max(_SHANK_TO_M, float(nose.h[-1]))]
                shank = {"curve": name, "part": "shank", "point": [0, 1], "h_m": h, "r_m": [a, a]}
                frames.append(pd.DataFrame(labels | shank))
            row = labels | {"depth_measured_m": float(shot["depth_m"])}
            row["nose_length_original_m"] = curves["original"].length
            row |= {f"nose_length_{s}_m": res[s].nose.length for s in SCHEMES}
            row |= {
                f"body_front_{s}_m": float(res[s].nose.h[-1]) - res[s].nose.length for s in SCHEMES
            }
            row |= {f"mass_loss_{s}": res[s].mass_loss for s in SCHEMES}
            summary.append(row | {f"depth_{s}_m": res[s].depth for s in SCHEMES})
        data = {"contours": pd.concat(frames, ignore_index=True), "summary": pd.DataFrame(summary)}
    contours, summary = data["contours"], data["summary"]
    n, ncols = len(summary), 2
    nrows = int(np.ceil(n / ncols))
    fig, axes = figure(nrows, ncols, 1.95 * nrows + 1.9, sharex=True, sharey=True)
    styles = {"original": st("rigid", lw=1.1, label="original nose")}
    for s, lw in (("paper", 1.6), ("godunov", 1.3)):
        styles[s] = st(s, lw=lw, label=f"predicted, {STYLES[s]['label']}")
    for k, ax in enumerate(axes.flat):
        if k >= n:
            ax.set_axis_off()
            continue
        row = summary.iloc[k]
        d = contours[contours["shot_id"] == row["shot_id"]]
        for name, style in styles.items():
            for part in ("nose", "shank"):
                e = d[(d["curve"] == name) & (d["part"] == part)]
                for side in (1, -1):
                    ax.plot(e["h_m"] * _MM, side * e["r_m"] * _MM, **style)
        # two lines: one is wider than a panel
        ax.set_title(f"{row['shot_id']}, {row['striking_velocity_m_s']:.0f} m/s\n"
                     f"measured depth {row['depth_measured_m']:.2f} m")  # fmt: skip
        lim = 1.25 * a * _MM
        ax.set(aspect="equal", xlim=(-2.0, _SHANK_TO_M * _MM), ylim=(-lim, lim))
        if k % ncols == 0:
            ax.set_ylabel("$r$ (mm)")
        if k >= n - ncols:
            ax.set_xlabel("$h$ from the tip (mm)")
            ax.xaxis.set_tick_params(labelbottom=True)
    legend_below(fig, [Line2D([], [], **s) for s in styles.values()])
    number = {3: 6, 5: 7}[c.number]
    fig.suptitle(f"Paper Fig. {number}: case {c.number} ({c.aggregate})\n{NO_SILHOUETTES_NOTE}")
    return fig, data


def fig6(data: dict | None = None):
    """The paper's Fig. 6 (called Fig. 7 in its section 3.3): :func:`nose_shapes` of case 3."""
    return nose_shapes(3, data)


def fig7(data: dict | None = None):
    """The paper's Fig. 7 (called Fig. 8 in its section 3.3): :func:`nose_shapes` of case 5."""
    return nose_shapes(5, data)
