"""The book's figures: one function per figure, returning ``(fig, data)``, data what it plotted.

Figs. 1, 2, 4 (mass loss): :mod:`analysis.figures.mass_loss`; Fig. 3 and the procedure chapter's
checks: :mod:`analysis.figures.procedure`; Fig. 5 (depth): :mod:`analysis.figures.depth`;
Figs. 6, 7 (nose shapes): :mod:`analysis.figures.noses`. Figures beyond the paper:
:mod:`analysis.figures.beyond`, :mod:`analysis.figures.artefact`,
:mod:`analysis.figures.calibration`, :mod:`analysis.figures.performance`.
"""
