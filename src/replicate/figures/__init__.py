"""One function per figure of the paper; each returns ``(fig, data)``, data being what it plotted.

Figs. 1, 2, 4 (mass loss): :mod:`replicate.figures.mass_loss`. Figs. 3, 5, 6, 7 (procedure,
depth, nose shapes): :mod:`replicate.figures.penetration`. Figures beyond the paper:
:mod:`replicate.figures.beyond`.
"""

from .mass_loss import fig1, fig2, fig4
from .penetration import fig3, fig5, fig6, fig7

__all__ = ["fig1", "fig2", "fig3", "fig4", "fig5", "fig6", "fig7"]
