"""Figures of the nose-shape chapter: the paper's Figs. 6 and 7 (original and predicted nose shapes
of cases 3 and 5; the paper's section 3.3 calls them Figs. 7 and 8).

:func:`nose_data` computes the contours, :func:`nose_shapes` draws them; :func:`fig6` and
:func:`fig7` are the two paper figures. The paper's experimental nose silhouettes (photographs) are
not available; the figures say so on their face.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.lines import Line2D

from replicate.cases import case as _case
from replicate.procedure import SCHEMES, Numerics, simulate

from ._common import _MM, STYLES, figure, legend_below, st

__all__ = ["NO_SILHOUETTES_NOTE", "fig6", "fig7", "nose_data", "nose_shapes"]

#: Written on Figs. 6 and 7.
NO_SILHOUETTES_NOTE = "experimental nose silhouettes\n(the paper's photographs) not available"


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
    the paper's scheme and of the default scheme (styles of :data:`analysis.figures._common.STYLES`),
    each mirrored about the axis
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

    n, ncols = len(shots), 2
    nrows = int(np.ceil(n / ncols))
    fig, axes = figure(nrows, ncols, 1.95 * nrows + 1.9, sharex=True, sharey=True)
    styles = {
        "original": st("rigid", lw=1.1, label="original nose"),
        "paper": st("paper", lw=1.6, label=f"predicted, {STYLES['paper']['label']}"),
        "godunov": st("godunov", lw=1.3, label=f"predicted, {STYLES['godunov']['label']}"),
    }
    for k, ax in enumerate(axes.flat):
        if k >= n:
            ax.set_axis_off()
            continue
        d = contours[contours["shot_id"] == shots.loc[k, "shot_id"]]
        for name, style in styles.items():
            for part in ("nose", "shank"):
                e = d[(d["curve"] == name) & (d["part"] == part)]
                for side in (1, -1):
                    ax.plot(e["h_m"] * _MM, side * e["r_m"] * _MM, **style)
        row = summary.iloc[k]
        # two lines: one is wider than a panel
        ax.set_title(f"{row['shot_id']}, {row['striking_velocity_m_s']:.0f} m/s\n"
                     f"measured depth {row['depth_measured_m']:.2f} m")  # fmt: skip
        ax.set_aspect("equal")
        ax.set_xlim(-2.0, shank_to_m * _MM)
        ax.set_ylim(-1.25 * a * _MM, 1.25 * a * _MM)
        if k % ncols == 0:
            ax.set_ylabel("$r$ (mm)")
        if k >= n - ncols:
            ax.set_xlabel("$h$ from the tip (mm)")
            ax.xaxis.set_tick_params(labelbottom=True)
    legend_below(fig, [Line2D([], [], **s) for s in styles.values()])
    fig.suptitle(f"Paper Fig. {number}: case {c.number} ({c.aggregate})\n{NO_SILHOUETTES_NOTE}")
    return fig, data


def fig6(numerics: Numerics | None = None, data: dict | None = None):
    """The paper's Fig. 6 (called Fig. 7 in its section 3.3): nose shapes of case 3, see :func:`nose_shapes`."""
    return nose_shapes(3, 6, numerics, data=data)


def fig7(numerics: Numerics | None = None, data: dict | None = None):
    """The paper's Fig. 7 (called Fig. 8 in its section 3.3): nose shapes of case 5, see :func:`nose_shapes`."""
    return nose_shapes(5, 7, numerics, data=data)
