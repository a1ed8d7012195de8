"""The contract every scheme implements (:class:`Scheme`), in the style of scipy's solve_ivp methods."""

from __future__ import annotations

from typing import ClassVar, NamedTuple

from .. import _validate as check


class Range(NamedTuple):
    """A numeric scheme option: its default and the interval (low, high] it must lie in."""

    default: float
    low: float
    high: float


class Scheme:
    """Base class of the schemes of :data:`replicate.schemes.SCHEMES`.

    A subclass declares the class attributes below, prepares its kernel's body in ``__init__``
    (after calling this one) and runs the kernel in :meth:`run`; :func:`replicate.simulate`
    builds one per batch of striking velocities (``v_max`` the largest, in m/s) with the checked
    ``model`` (:class:`replicate.stepping.Model`) and the scheme's own ``options``, a name it
    does not declare refused. It sets ``settings`` (the options checked, defaults filled in)
    and ``nose_initial`` (the intact :class:`replicate.Nose`).
    """

    #: The name under which :func:`replicate.simulate` finds the scheme.
    name = ""
    #: Default largest time step in s, and the largest as a fraction of the rigid penetration
    #: time (:func:`replicate.rigid_duration`).
    default_dt = 0.0
    dt_fraction = 0.0
    #: Option name -> allowed values with the default first (a tuple of names), or a Range.
    options: ClassVar[dict] = {}

    def __init__(self, projectile, nodes, forcing, model, v_max, **options):
        for key in options:
            if key not in self.options:
                raise check.InputTypeError(
                    f"scheme={self.name!r} takes no option {key!r} "
                    f"(its options: {', '.join(self.options) or 'none'})"
                )
        self.settings = {}
        for key, spec in self.options.items():
            value = options.get(key, spec[0])
            if isinstance(spec, Range):
                self.settings[key] = check.finite(key, value, gt=spec.low, le=spec.high)
            else:
                self.settings[key] = check.choice(key, value, spec)

    def warnings(self, nose) -> tuple[str, ...]:
        """Why a run that ended with the final ``nose`` may misrepresent the physics (none here)."""
        return ()

    def run(self, model, control, v0: float):
        """One penetration at ``v0`` m/s: (history rows (t, z, v, deceleration, m), steps, reason
        code of :data:`replicate.stepping.MESSAGES`, final :class:`replicate.Nose`)."""
        raise NotImplementedError
