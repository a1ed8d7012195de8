"""One function per figure of the paper; each returns ``(fig, data)``, data being what it plotted.

Figs. 1, 2, 4 (mass loss): :mod:`analysis.figures.mass_loss`; Fig. 3 and the procedure chapter's
checks: :mod:`analysis.figures.procedure`; Fig. 5 (depth): :mod:`analysis.figures.depth`;
Figs. 6, 7 (nose shapes): :mod:`analysis.figures.noses`. Figures beyond the paper:
:mod:`analysis.figures.beyond`, :mod:`analysis.figures.artefact`,
:mod:`analysis.figures.calibration`, :mod:`analysis.figures.performance`.
"""

from .depth import fig5
from .mass_loss import fig1, fig2, fig4
from .noses import fig6, fig7
from .procedure import fig3

__all__ = ["fig1", "fig2", "fig3", "fig4", "fig5", "fig6", "fig7"]
