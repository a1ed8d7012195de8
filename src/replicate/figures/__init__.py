"""One function per figure of the paper; each returns ``(fig, data)``, data being what it plotted.

Figs. 1, 2, 4 (mass loss): :mod:`replicate.figures.mass_loss`; Fig. 3 and the procedure chapter's
checks: :mod:`replicate.figures.procedure`; Fig. 5 (depth): :mod:`replicate.figures.depth`;
Figs. 6, 7 (nose shapes): :mod:`replicate.figures.noses`. Figures beyond the paper:
:mod:`replicate.figures.beyond`, :mod:`replicate.figures.artefact`,
:mod:`replicate.figures.calibration`, :mod:`replicate.figures.performance`.
"""

from .depth import fig5
from .mass_loss import fig1, fig2, fig4
from .noses import fig6, fig7
from .procedure import fig3

__all__ = ["fig1", "fig2", "fig3", "fig4", "fig5", "fig6", "fig7"]
