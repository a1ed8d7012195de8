"""The schemes, registered by name as :func:`scipy.integrate.solve_ivp`'s methods are: each a
:class:`Scheme` (the contract), ``"godunov"`` the default, ``"paper"`` the paper's node scheme."""

from . import godunov, paper
from .base import Range, Scheme

SCHEMES = {"godunov": godunov.Scheme, "paper": paper.Scheme}
__all__ = ["SCHEMES", "Range", "Scheme"]
