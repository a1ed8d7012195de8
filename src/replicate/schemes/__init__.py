"""The schemes that integrate the procedure, one module each, registered by name.

In the style of :func:`scipy.integrate.solve_ivp`'s methods: every entry of :data:`SCHEMES` is a
subclass of :class:`Scheme` (:mod:`replicate.schemes.base`, the contract: constructor, declared
``options``, ``run``, ``default_dt``, ``dt_fraction``), and :func:`replicate.simulate` picks one
with ``scheme=`` (a name or the class) and passes it the options it declares.

``"godunov"`` (:mod:`replicate.schemes.godunov`) is the default; ``"paper"``
(:mod:`replicate.schemes.paper`) is the paper's node scheme.
"""

from . import godunov, paper
from .base import Range, Scheme

SCHEMES = {"godunov": godunov.Scheme, "paper": paper.Scheme}
__all__ = ["SCHEMES", "Range", "Scheme"]
