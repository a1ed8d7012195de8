"""Input checks shared by every public function: one clear ``ValueError`` per bad value.

Every message names the parameter, the value it got and what is allowed, for example
``velocity must be a finite number > 0 m/s, got -5``.
"""

from __future__ import annotations

import math
from numbers import Integral, Real


class InputTypeError(TypeError, ValueError):
    """An input of the wrong type. Also a ``ValueError``, so that code catching the package's
    input errors as ``ValueError`` (the command line) catches it too."""


def finite(
    name: str,
    value,
    *,
    gt: float | None = None,
    ge: float | None = None,
    le: float | None = None,
    unit: str = "",
) -> float:
    """Return ``value`` as a float, or raise ``ValueError`` naming the parameter and the allowed range.

    Parameters
    ----------
    name : str
        Parameter name used in the message.
    value : real
        The value to check.
    gt, ge, le : float, optional
        Strict lower, inclusive lower and inclusive upper bounds.
    unit : str
        Unit shown in the message (for example ``"m/s"``).
    """
    bounds = [f"{op} {b:g}" for op, b in ((">", gt), (">=", ge), ("<=", le)) if b is not None]
    allowed = (
        "a finite number"
        + (" " + " and ".join(bounds) if bounds else "")
        + (f" {unit}" if unit else "")
    )
    if isinstance(value, bool) or not isinstance(value, Real):
        raise InputTypeError(f"{name} must be {allowed}, got {value!r}")
    x = float(value)
    ok = (
        math.isfinite(x)
        and (gt is None or x > gt)
        and (ge is None or x >= ge)
        and (le is None or x <= le)
    )
    if not ok:
        raise ValueError(f"{name} must be {allowed}, got {x:g}")
    return x


def integer(name: str, value, *, ge: int) -> int:
    """Return ``value`` as an int >= ``ge`` or raise ``ValueError`` naming the parameter."""
    if isinstance(value, bool) or not isinstance(value, Integral) or int(value) < ge:
        raise ValueError(f"{name} must be an integer >= {ge}, got {value!r}")
    return int(value)


def choice(name: str, value, allowed: tuple[str, ...]) -> str:
    """Return ``value`` if it is one of ``allowed``, else raise ``ValueError`` listing them."""
    if value not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, allowed))}, got {value!r}")
    return value


def instance(name: str, value, cls: type):
    """Return ``value`` if it is a ``cls``, else raise :class:`InputTypeError` naming the parameter."""
    if not isinstance(value, cls):
        raise InputTypeError(
            f"{name} must be a replicate.{cls.__name__}, got {type(value).__name__} {value!r:.60}"
        )
    return value


#: Largest striking or projectile velocity the package accepts, in m/s (the paper's range ends
#: at 1.6 km/s; beyond a few km/s penetration becomes hydrodynamic and none of its laws hold).
V_MAX = 5000.0


def physical(name: str, value, lo: float, hi: float, unit: str) -> float:
    """Return ``value`` as a float if it lies in [lo, hi] ``unit``, else raise ``ValueError``.

    Values outside the range are taken for unit slips: the message names the parameter, the
    value, the range, the unit the package works in and, where a power of 1000 would bring the
    value into range, that value ("strength 63 Pa is outside 1e+06-1e+09 Pa: values are in Pa;
    did you mean 6.3e+07?").
    """
    x = finite(name, value, unit=unit)
    if lo <= x <= hi:
        return x
    hint = next((x * f for f in (1e6, 1e3, 1e9, 1e-3, 1e-6, 1e-9) if lo <= x * f <= hi), None)
    raise ValueError(
        f"{name} {x:g} {unit} is outside {lo:g}-{hi:g} {unit}: values are in {unit}"
        + (f"; did you mean {hint:g}?" if hint is not None else "")
    )


def friction(value) -> float:
    """Return the friction coefficient mu as a float, 0 <= mu <= 1, or raise ``ValueError``."""
    return finite("friction", value, ge=0, le=1)
