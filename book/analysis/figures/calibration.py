"""Figures of the calibration chapter: each draws the grids it is given
(:class:`~analysis.studies.calibration.LikelihoodGrid`) and returns ``(fig, data)``."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ._common import SERIES_COLOURS, _axes, figure, legend_below, st

#: Contours of the relative likelihood L / L_max drawn: Delta ln L = 0.5, 2 and 4.5 (the 1, 2
#: and 3 standard-deviation levels of a Gaussian likelihood in one parameter).
LEVELS = (np.exp(-4.5), np.exp(-2.0), np.exp(-0.5))


def fig_likelihood(grids):
    """Relative likelihood L / L_max of (kappa, A) for each series, two panels per row: contours
    at :data:`LEVELS`, the maximum (+), the reference A of Eq. (17) (dotted), grid points with an
    invalid run (grey x). Data: one row per grid point."""
    ncols = 2 if len(grids) > 1 else 1
    nrows = int(np.ceil(len(grids) / ncols))
    fig, axes = figure(nrows, ncols, 2.9 * nrows, sharex=True)
    colours = ["#fee6ce", "#fdae6b", "#e6550d"]
    frames = []
    for ax, g in zip(axes.flat, grids):
        A, k = np.meshgrid(g.A_Pa, g.kappa, indexing="ij")
        rel = np.exp(g.log_likelihood - np.max(g.log_likelihood))
        frame = {"series": g.series.label, "A_Pa": A.ravel(), "kappa": k.ravel()}
        frame |= {"relative_likelihood": rel.ravel(), "all_valid": g.valid.all(axis=-1).ravel()}
        frames.append(pd.DataFrame(frame))
        ax.contourf(g.kappa, g.A_Pa / 1e6, rel, levels=[*LEVELS, 1.0001], colors=colours)
        ax.contour(g.kappa, g.A_Pa / 1e6, rel, levels=LEVELS, colors="k", linewidths=0.6)
        i, j = np.unravel_index(np.argmax(g.log_likelihood), rel.shape)
        ax.plot(g.kappa[j], g.A_Pa[i] / 1e6, "+", color="k", ms=12, mew=2, label="maximum")
        bad = ~g.valid.all(axis=-1)
        if bad.any():
            ax.plot(k[bad], A[bad] / 1e6, **st("invalid", ls="none", marker="x", ms=4))
        _kappa_lines(ax)
        ref = {"color": "0.3", "lw": 0.9, "ls": (0, (1, 3)), "label": "reference $A$"}
        ax.axhline(g.series.forcing.A / 1e6, **ref)
        ax.set(title=g.series.label, ylabel="$A$ (MPa)")
    for ax in axes.flat:
        ax.set_xlabel(r"abrasion multiplier $\kappa$")
        ax.xaxis.set_tick_params(labelbottom=True)
    handles = axes[0, 0].get_legend_handles_labels()[0]
    spare = list(axes.flat)[len(grids) :]
    for ax in spare:
        ax.set_axis_off()
    if spare:  # the legend in the empty panel
        spare[0].legend(handles=handles, loc="center")
    else:
        legend_below(fig, handles, ncols=2)
    return fig, pd.concat(frames, ignore_index=True)


def _kappa_lines(ax):
    """kappa = 0 (the rigid projectile) and kappa = 1 (the paper's wear law)."""
    ax.axvline(0.0, **st("rigid", lw=1.2, label=r"$\kappa$ = 0: rigid"))
    ax.axvline(1.0, **st("eq7", lw=1.2, label=r"$\kappa$ = 1: the paper's law"))


def fig_kappa(grids):
    """Marginal posterior density of kappa (per unit kappa) for each series, flat priors."""
    frames, (fig, ax) = [], _axes(None, 4.6)
    for g, colour in zip(grids, SERIES_COLOURS):
        density = g.marginal_kappa() / np.gradient(g.kappa)
        row = {"series": g.series.label, "kappa": g.kappa, "posterior_density": density}
        frames.append(pd.DataFrame(row))
        ax.plot(g.kappa, density, lw=1.8, color=colour, label=g.series.label)
    _kappa_lines(ax)
    ax.set(xlabel=r"abrasion multiplier $\kappa$", ylabel="posterior density")
    ax.set(xlim=(g.kappa[0], g.kappa[-1]), ylim=(0, None))
    legend_below(fig)
    return fig, pd.concat(frames, ignore_index=True)
