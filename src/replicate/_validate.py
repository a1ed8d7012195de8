"""Input checks shared by every public function: a ``TypeError`` for a wrong type (booleans,
bytes and strings are no numbers), a ``ValueError`` for a wrong value, each naming the parameter,
the value and what is allowed (``velocity must be a finite number > 0 m/s, got -5``).
"""

from __future__ import annotations

import math
from numbers import Integral, Real

import numpy as np


class InputTypeError(TypeError, ValueError):
    """An input of the wrong type. Also a ``ValueError``, so that code catching the package's
    input errors as ``ValueError`` (the command line) catches it too."""


def finite(name: str, value, *, gt=None, ge=None, le=None, unit: str = "") -> float:
    """Return ``value`` as a float, or raise naming the parameter ``name``, the value and the
    allowed range: bounds ``gt`` (strict), ``ge``, ``le``, in ``unit`` (for the message)."""
    bounds = [f"{op} {b:g}" for op, b in ((">", gt), (">=", ge), ("<=", le)) if b is not None]
    allowed = " ".join(x for x in ("a finite number", " and ".join(bounds), unit) if x)
    if isinstance(value, bool) or not isinstance(value, Real):
        raise InputTypeError(f"{name} must be {allowed}, got {value!r}")
    x = float(value)
    inside = (gt is None or x > gt) and (ge is None or x >= ge) and (le is None or x <= le)
    if not (math.isfinite(x) and inside):
        raise ValueError(f"{name} must be {allowed}, got {x:g}")
    return x


def array(name: str, value, unit: str = "") -> np.ndarray:
    """Return ``value`` (a real number or an array of them) as a float array, or raise
    :class:`InputTypeError` naming the parameter (for booleans, bytes, strings, complex numbers,
    ``None``, mappings, sets and ragged lists). The values are not checked."""
    allowed = f"{name} must be real numbers{f' in {unit}' if unit else ''}"
    if isinstance(value, (str, bytes, dict, set, frozenset)) or value is None:
        raise InputTypeError(f"{allowed}, got {value!r:.60}")
    try:
        v = np.asarray(value)
    except ValueError:  # numpy refuses a ragged list
        raise InputTypeError(
            f"{allowed} (a scalar or a regular array), got {value!r:.60}"
        ) from None
    # numpy turns [True, 800.0] into [1.0, 800.0]: look at the elements of a list
    mixed = v.ndim and not isinstance(value, np.ndarray)
    if v.dtype.kind not in "iuf" or (
        mixed and any(isinstance(x, (bool, np.bool_)) for x in np.asarray(value, object).flat)
    ):
        raise InputTypeError(f"{allowed}, got {value!r:.60} ({v.dtype} values)")
    return v.astype(float)


def integer(name: str, value, *, ge: int, le: int | None = None) -> int:
    """Return ``value`` as an int in [ge, le]: :class:`InputTypeError` if it is no integer (a bool
    or a float such as 64.0 included), ``ValueError`` naming the parameter if out of range."""
    allowed = f"an integer >= {ge}" + (f" and <= {le:,}" if le is not None else "")
    if isinstance(value, bool) or not isinstance(value, Integral):
        raise InputTypeError(f"{name} must be {allowed}, got {value!r:.60}")
    if int(value) < ge or (le is not None and int(value) > le):
        raise ValueError(f"{name} must be {allowed}, got {value!r}")
    return int(value)


def choice(name: str, value, allowed: tuple[str, ...]) -> str:
    """Return ``value`` if it is one of ``allowed``: :class:`InputTypeError` if it is no string,
    ``ValueError`` listing them if it is another one."""
    listed = ", ".join(map(repr, allowed))
    if not isinstance(value, str):
        raise InputTypeError(f"{name} must be one of {listed}, got {value!r:.60}")
    if value not in allowed:
        raise ValueError(f"{name} must be one of {listed}, got {value!r}")
    return value


def instance(name: str, value, cls: type):
    """Return ``value`` if it is a ``cls``, else raise :class:`InputTypeError` naming the parameter."""
    if not isinstance(value, cls):
        raise InputTypeError(
            f"{name} must be a replicate.{cls.__name__}, got {type(value).__name__} {value!r:.60}"
        )
    return value


#: The unit slips that a value in each SI unit most likely is, as (factor, unit): the hints of
#: :func:`physical`.
SLIPS = {
    "Pa": ((1e6, "MPa"), (1e9, "GPa")),
    "kg/m^3": ((1e3, "g/cm^3"),),
    "m": ((1e-3, "mm"),),
    "kg": ((1e-3, "g"),),
}
#: Largest velocity the package accepts, in m/s (beyond a few km/s penetration is hydrodynamic).
V_MAX = 5000.0


def physical(name: str, value, lo: float, hi: float, unit: str, why: str = "") -> float:
    """Return ``value`` as a float if it lies in [lo, hi] ``unit``, else raise ``ValueError``
    taking it for a unit slip: "strength 63 Pa: values are in Pa, allowed 1e+06 to 1e+09 Pa; did
    you mean 63e6 (MPa)?", the first slip of :data:`SLIPS` that brings it into range; ``why``
    (appended to the range) says where the range comes from."""
    x = finite(name, value, unit=unit)
    if lo <= x <= hi:
        return x
    message = f"{name} {x:g} {unit}: values are in {unit}, allowed {lo:g} to {hi:g} {unit}{why}"
    for factor, label in SLIPS.get(unit, ()):
        if lo <= x * factor <= hi:
            message += f"; did you mean {x:g}e{round(math.log10(factor))} ({label})?"
            break
    raise ValueError(message)


def friction(value) -> float:
    """Return the friction coefficient mu as a float, 0 <= mu <= 1, or raise ``ValueError``."""
    return finite("friction", value, ge=0, le=1)
