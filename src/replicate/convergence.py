"""Convergence of the numerical procedure, Eqs. (8)-(22): refined runs, Richardson extrapolation.

A study refines one numerical parameter of :class:`replicate.Numerics` (the time step, with the
default scheme's ``cfl`` divided alike, or the number of cells) by a ratio r per level, the other
at its default, and extrapolates from the three finest levels (:func:`extrapolate`); the error
of the default numerics (level 0) is |f0 - f*| / |f*|. SI units; mass loss a fraction.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from . import _validate as check
from .cases import case as load_case
from .procedure import SCHEMES, Numerics, sweep
from .schemes import SCHEMES as SCHEME_CLASSES

#: The refinable parameters of :class:`replicate.Numerics`.
PARAMETERS = ("dt", "nodes")
#: The quantities a study extrapolates: depth of penetration in m, mass loss as a fraction.
QUANTITIES = ("depth_m", "mass_loss")


@dataclass(frozen=True)
class Extrapolation:
    """Result of :func:`extrapolate`: the reference ``value``, the observed ``order`` and the
    ``status``, "asymptotic" (the three finest levels converge monotonically: ``value`` is
    extrapolated), "converged" (the last change is below the noise floor: ``value`` is the
    finest, ``order`` that of the finest three levels above the floor, NaN if none) or "erratic"
    (neither: the finest value, order NaN)."""

    value: float
    order: float
    status: str


def observed_order(coarse: float, medium: float, fine: float, ratio: float = 2.0) -> float:
    """Observed order p = ln((f1 - f2) / (f2 - f3)) / ln r of three levels refined by ``ratio``
    r > 1, coarsest first; NaN when the differences change sign, do not shrink or vanish."""
    r = check.finite("ratio", ratio, gt=1)
    d1, d2 = float(coarse) - float(medium), float(medium) - float(fine)
    if d1 == 0.0 or d2 == 0.0 or d1 * d2 < 0.0 or abs(d1) <= abs(d2):
        return math.nan
    return math.log(d1 / d2) / math.log(r)


def extrapolate(values: Sequence[float], ratio: float = 2.0, rtol: float = 1e-7) -> Extrapolation:
    """Reference value and observed order of three or more ``values`` refined by ``ratio``,
    coarsest first (:class:`Extrapolation`, :func:`observed_order`): Richardson's
    f* = f_fine + (f_fine - f_medium) / (r^p - 1), exact when the error is C h^p.

    ``rtol`` is the noise floor, the relative change below which the sequence counts as
    converged: a converged run still changes by about 1e-7 between levels, with no trend.
    """
    f = np.asarray(values, dtype=float)
    if f.ndim != 1 or f.size < 3 or not np.all(np.isfinite(f)):
        raise ValueError(f"values must be three or more finite numbers, got {values!r}")
    floor = rtol * max(abs(f[-1]), 1e-300)
    if abs(f[-1] - f[-2]) <= floor:
        moved = [k for k in range(f.size - 1, 1, -1) if abs(f[k] - f[k - 1]) > floor]
        order = observed_order(*f[moved[0] - 2 : moved[0] + 1], ratio) if moved else math.nan
        return Extrapolation(float(f[-1]), order, "converged")
    p = observed_order(*f[-3:], ratio)
    if math.isnan(p):
        return Extrapolation(float(f[-1]), math.nan, "erratic")
    value = float(f[-1]) + (float(f[-1]) - float(f[-2])) / (float(ratio) ** p - 1.0)
    return Extrapolation(value, p, "asymptotic")


def refined_numerics(parameter, level, *, scheme="godunov", ratio=2.0, base=None, options=None):
    """``(numerics, options)`` of refinement ``level`` (0: ``base``, ``options``) for
    ``sweep(..., numerics=numerics, **options)``: "dt" divides the time step (and a ``cfl``
    option) by ``ratio**level``, "nodes" multiplies the cells by it."""
    check.choice("parameter", parameter, PARAMETERS)
    method = SCHEME_CLASSES[check.choice("scheme", scheme, SCHEMES)]
    level = check.integer("level", level, ge=0)
    factor = check.finite("ratio", ratio, gt=1) ** level
    base = Numerics() if base is None else base
    options = dict(options or {})  # scheme and model options; only cfl is refined
    if parameter == "nodes":
        return replace(base, nodes=round(base.nodes * factor)), options
    if "cfl" in method.options:
        options["cfl"] = options.get("cfl", method.options["cfl"].default) / factor
    dt = method.default_dt if base.dt is None else base.dt
    max_steps = min(max(base.max_steps, int(base.max_steps * factor)), 2**62)
    return replace(base, dt=dt / factor, max_steps=max_steps), options


def converged(values: Sequence[float], valid: Sequence[bool], rtol: float = 1e-3) -> bool:
    """The convergence rule: every level (coarsest first, two or more) ``valid`` and the last two
    ``values`` within |f_last / f_before_last - 1| <= ``rtol``."""
    f = np.asarray(values, dtype=float)
    if f.ndim != 1 or f.size < 2 or np.size(valid) != f.size:
        raise ValueError(f"values and valid must be two or more levels each, got {values!r}")
    if not np.all(valid) or not np.all(np.isfinite(f)):
        return False
    return bool(abs(f[-1] / f[-2] - 1.0) <= check.finite("rtol", rtol, gt=0))


def refinement_runs(
    case_number: int,
    velocities_m_s: Sequence[float],
    *,
    parameter: str,
    levels: int = 3,
    scheme: str = "godunov",
    ratio: float = 2.0,
    base: Numerics | None = None,
    **options,
) -> pd.DataFrame:
    """Run one of the paper's cases (with abrasion, its forcing) at successive refinement levels.

    ``levels`` >= 3 levels of :func:`refined_numerics` of ``parameter``, at ``velocities_m_s``
    (m/s); ``options`` go to :func:`replicate.sweep`. One row per level and velocity: ``case``,
    ``scheme``, ``parameter``, ``level``, ``dt_s``, ``cfl`` (NaN without one), ``nodes``,
    ``striking_velocity_m_s``, ``depth_m``, ``mass_loss``, ``steps``, ``reason``, ``valid``.
    """
    levels = check.integer("levels", levels, ge=3)
    c = load_case(case_number)
    frames = []
    for level in range(levels):
        num, opts = refined_numerics(
            parameter, level, scheme=scheme, ratio=ratio, base=base, options=options
        )
        res = sweep(c, velocities_m_s, scheme=scheme, numerics=num, **opts)
        meta = {"case": c.number, "scheme": scheme, "parameter": parameter, "level": level}
        meta.update(dt_s=num.dt or SCHEME_CLASSES[scheme].default_dt, cfl=opts.get("cfl", np.nan))
        columns = ["striking_velocity_m_s", "depth_m", "mass_loss", "steps", "reason", "valid"]
        frames.append(res[columns].assign(**meta, nodes=num.nodes)[[*meta, "nodes", *columns]])
    return pd.concat(frames, ignore_index=True)


def summarize(runs: pd.DataFrame, ratio: float = 2.0, rtol: float = 1e-3) -> pd.DataFrame:
    """Observed order, reference value and the default's error for each group of ``runs``.

    ``runs`` of :func:`refinement_runs` (stacked), refined by ``ratio``. One row per case,
    scheme, parameter, striking velocity and quantity (:data:`QUANTITIES`): ``levels``,
    ``default_value`` (level 0), ``finest_value``, ``reference_value`` (:func:`extrapolate`),
    ``observed_order``, ``status``, ``default_rel_error`` = |default - reference| / |reference|,
    ``all_valid`` and ``converged`` (:func:`converged` with ``rtol``).
    """
    keys = ["case", "scheme", "parameter", "striking_velocity_m_s"]
    rows = []
    for key, group in runs.sort_values("level").groupby(keys, sort=True):
        for quantity in QUANTITIES:
            values = group[quantity].to_numpy()
            valid = group["valid"].to_numpy() if "valid" in group else np.ones(len(values), bool)
            ex = extrapolate(values, ratio)
            row = dict(zip(keys, key), quantity=quantity, levels=len(values))
            row |= {"default_value": float(values[0]), "finest_value": float(values[-1])}
            row |= {"reference_value": ex.value, "observed_order": ex.order, "status": ex.status}
            row |= {"default_rel_error": abs(values[0] - ex.value) / abs(ex.value)}
            row |= {"all_valid": bool(np.all(valid)), "converged": converged(values, valid, rtol)}
            rows.append(row)
    return pd.DataFrame(rows)
