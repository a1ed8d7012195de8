"""replicate: an open replication of an abrasion model for ogive-nose projectiles in concrete.

The reusable solver, SI throughout (m, kg, s, Pa): the model objects, the laws Eqs. (1)-(7),
(13), (17), the closed forms, :func:`simulate` and :func:`sweep` (:mod:`replicate.procedure`,
schemes in :mod:`replicate.schemes`), :func:`predict`, convergence, data and the command line.
The book's own analyses live beside the chapters, in ``book/analysis``.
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
