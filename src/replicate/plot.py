"""A nose plot for any :class:`~replicate.Result`; matplotlib is imported only when it is called."""

from __future__ import annotations

import numpy as np

from . import _validate as check
from .procedure import Result


def plot_nose(result, ax=None):
    """Draw the initial and final nose contours of ``result``, mirrored about the axis, in mm.

    On ``ax`` (default: a new figure's), which it returns: h from the original tip on x, r on y,
    equal scales, with a legend.
    """
    check.instance("result", result, Result)
    if ax is None:
        import matplotlib.pyplot as plt

        ax = plt.subplots()[1]
    for nose, style, label in ((result.nose_initial, "--", "initial"), (result.nose, "-", "final")):
        h, r = 1e3 * nose.h, 1e3 * nose.r
        ax.plot(np.r_[h[::-1], h], np.r_[-r[::-1], r], style, label=f"{label} nose")
    ax.axhline(0.0, color="0.6", lw=0.5)
    ax.set(xlabel="h from the original tip (mm)", ylabel="r (mm)", aspect="equal")
    ax.legend()
    return ax
