"""replicate: an open replication of an abrasion model for ogive-nose projectiles in concrete.

The paper's Eqs. (1)-(6) live in :mod:`replicate.laws`, the abrasion velocity Eqs. (7)/(13) in
:mod:`replicate.abrasion`, the forcing function Eq. (17) in :mod:`replicate.forcing`, the
projectile geometry in :mod:`replicate.geometry`, the nose contour with its mass and force
(Eqs. (18)-(20)) and its diagnostics in :mod:`replicate.contour`, the numerical procedure
Eqs. (8)-(22) in :mod:`replicate.procedure` (one module per scheme in :mod:`replicate.schemes`),
closed-form depths (rigid, Forrestal, Li and Chen) in :mod:`replicate.closed_form`, depths for a
table of the user's own shots in :mod:`replicate.predict`, a nose plot in :mod:`replicate.plot`,
the paper's two cases in :mod:`replicate.cases` and the data tables in :mod:`replicate.data`. Everything is SI: m, kg, s,
Pa. The book's own analyses and figures are not part of the package: they live beside the
chapters, in ``book/analysis``.
"""

from .cases import case
from .closed_form import forrestal_depth, li_chen_depth, rigid_depth, rigid_duration
from .forcing import Forcing, forrestal_s
from .geometry import Projectile
from .laws import (
    P_PAPER,
    Q_PAPER,
    abrasion_coefficient,
    abrasion_velocity,
    mass_loss_eq1,
    mass_loss_eq2,
    mass_loss_exact,
)
from .plot import plot_nose
from .predict import error_summary, predict
from .procedure import Nose, Numerics, Result, simulate, sweep
from .target import Target

__version__ = "0.1.0"

__all__ = [
    "P_PAPER",
    "Q_PAPER",
    "Forcing",
    "Nose",
    "Numerics",
    "Projectile",
    "Result",
    "Target",
    "abrasion_coefficient",
    "abrasion_velocity",
    "case",
    "error_summary",
    "forrestal_depth",
    "forrestal_s",
    "li_chen_depth",
    "mass_loss_eq1",
    "mass_loss_eq2",
    "mass_loss_exact",
    "plot_nose",
    "predict",
    "rigid_depth",
    "rigid_duration",
    "simulate",
    "sweep",
]
