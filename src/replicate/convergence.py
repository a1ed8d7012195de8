"""Convergence study of the numerical procedure, Eqs. (8)-(22): refined runs, Richardson extrapolation.

The procedure has two numerical parameters (:class:`replicate.Numerics`): the largest time step
Delta t (Eqs. (8)-(10), (22)) and the number of cells on the nose (Eqs. (11)-(20)). A study refines
one of them by a constant ratio r per level while the other stays at its default, runs the solver
at every level, and estimates from the three finest levels

* the observed order p = ln((f1 - f2) / (f2 - f3)) / ln r (f1 coarsest, f3 finest), and
* the Richardson-extrapolated value f* = f3 + (f3 - f2) / (r^p - 1),

so that the error of the default numerics (level 0) is |f0 - f*| / |f*|. When the time step is
refined the front's CFL number of the default scheme is divided by the same ratio, so that the
time step really shrinks; when the cells are refined the CFL number stays at its default (the
default scheme's step then shrinks with the cell width where the CFL condition binds).

Everything is SI: s, m; mass loss is a fraction of the initial mass.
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
#: Outcomes of :func:`extrapolate`.
STATUSES = ("asymptotic", "converged", "erratic")


@dataclass(frozen=True)
class Extrapolation:
    """Result of :func:`extrapolate`.

    Attributes
    ----------
    value : float
        The reference value: Richardson-extrapolated if ``status`` is "asymptotic", else the value
        of the finest level.
    order : float
        Observed order p: of the three finest levels if ``status`` is "asymptotic", of the
        finest three above the noise floor if "converged" (NaN if there are none), NaN if
        "erratic".
    status : str
        "asymptotic": the three finest levels converge monotonically (the differences shrink by a
        factor > 1 and keep their sign); "converged": the last difference is below the noise floor,
        so there is nothing to extrapolate; "erratic": neither (the finest value is
        returned and the order is undefined).
    """

    value: float
    order: float
    status: str


def observed_order(coarse: float, medium: float, fine: float, ratio: float = 2.0) -> float:
    """Observed order of convergence from three levels refined by ``ratio``.

    p = ln((f1 - f2) / (f2 - f3)) / ln r. Returns NaN when the differences change sign or do not
    shrink (no asymptotic convergence), or when a difference is zero.

    Parameters
    ----------
    coarse, medium, fine : float
        The quantity at three successive levels, coarsest first.
    ratio : float
        Refinement ratio r > 1 between levels (for example 2: dt halved, nodes doubled).
    """
    r = check.finite("ratio", ratio, gt=1)
    d1, d2 = float(coarse) - float(medium), float(medium) - float(fine)
    if d1 == 0.0 or d2 == 0.0 or d1 * d2 < 0.0 or abs(d1) <= abs(d2):
        return math.nan
    return math.log(d1 / d2) / math.log(r)


def richardson(medium: float, fine: float, ratio: float, order: float) -> float:
    """Richardson extrapolation f* = f_fine + (f_fine - f_medium) / (r^p - 1).

    Exact when the error is C h^p: with f(h) = f* + C h^p, f_medium = f(r h) and f_fine = f(h).

    Parameters
    ----------
    medium, fine : float
        The quantity at two successive levels, the finer second.
    ratio : float
        Refinement ratio r > 1.
    order : float
        Order p > 0 of the leading error term.
    """
    r = check.finite("ratio", ratio, gt=1)
    p = check.finite("order", order, gt=0)
    return float(fine) + (float(fine) - float(medium)) / (r**p - 1.0)


def extrapolate(values: Sequence[float], ratio: float = 2.0, rtol: float = 1e-7) -> Extrapolation:
    """Reference value and observed order from a refinement sequence, coarsest level first.

    If the last difference is above the noise floor (``rtol``), the three finest levels give the
    order (:func:`observed_order`) and the extrapolated value (:func:`richardson`). If it is
    below, the sequence has converged: the reference is the finest value, and the order is that
    of the finest three levels whose differences are still above the floor (NaN if none).

    Parameters
    ----------
    values : sequence of float
        The quantity at three or more levels refined by ``ratio``.
    ratio : float
        Refinement ratio r > 1.
    rtol : float
        Noise floor: relative change between levels below which the sequence counts as
        converged ("converged"). With the CFL-limited step and the shortened last step, a
        converged result still changes by about 1e-7 (relative) from level to level without a
        trend, which has no order; that is ten thousand times below the book's 0.1 % target.

    Returns
    -------
    Extrapolation
    """
    f = np.asarray(values, dtype=float)
    if f.ndim != 1 or f.size < 3 or not np.all(np.isfinite(f)):
        raise ValueError(f"values must be three or more finite numbers, got {values!r}")
    floor = rtol * max(abs(f[-1]), 1e-300)
    if abs(f[-1] - f[-2]) <= floor:
        order = math.nan
        for k in range(f.size - 1, 1, -1):
            f1, f2, f3 = f[k - 2 : k + 1]
            if abs(f3 - f2) > floor:
                order = observed_order(f1, f2, f3, ratio)
                break
        return Extrapolation(float(f[-1]), order, "converged")
    p = observed_order(*f[-3:], ratio)
    if math.isnan(p):
        return Extrapolation(float(f[-1]), math.nan, "erratic")
    return Extrapolation(richardson(f[-2], f[-1], ratio, p), p, "asymptotic")


def refined_numerics(
    parameter: str,
    level: int,
    *,
    scheme: str = "godunov",
    ratio: float = 2.0,
    base: Numerics | None = None,
    options: dict | None = None,
) -> tuple[Numerics, dict]:
    """The numerics and the scheme options of refinement ``level`` (0 = ``base`` and ``options``).

    ``parameter="dt"`` divides the time step (and a scheme's ``cfl`` option, default 0.5) by
    ``ratio**level``; ``parameter="nodes"`` multiplies the number of cells by it (rounded to an
    integer). Returns ``(numerics, options)`` for ``sweep(..., numerics=numerics, **options)``.
    """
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
    return replace(
        base,
        dt=dt / factor,
        max_steps=min(max(base.max_steps, int(base.max_steps * factor)), 2**62),
    ), options


def converged(values: Sequence[float], valid: Sequence[bool], rtol: float = 1e-3) -> bool:
    """The convergence rule: True only if every level tried is valid and the last two agree.

    ``values`` (coarsest first, at least two) agree when |f_last / f_before_last - 1| <= ``rtol``.
    A claim of convergence therefore includes its finest level: a run that folds or breaks down
    at any level (invalid) makes the velocity not converged, however well the coarser levels
    agree. (:func:`extrapolate`'s status "converged" only says that the last change is below
    its noise floor; it knows nothing of validity.)
    """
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

    Parameters
    ----------
    case_number : int
        3 or 5 (:func:`replicate.cases.case`).
    velocities_m_s : array_like
        Striking velocities in m/s.
    parameter : {"dt", "nodes"}
        What is refined (:func:`refined_numerics`).
    levels : int
        Number of levels, at least 3; level 0 is ``base``.
    scheme : {"godunov", "paper"}
    ratio : float
        Refinement ratio between levels.
    base : Numerics, optional
        Level 0; the defaults if None.
    **options
        Passed to :func:`replicate.sweep` (``law``, ``junction``, ``cfl`` at level 0, ...).

    Returns
    -------
    pandas.DataFrame
        One row per level and velocity: ``case``, ``scheme``, ``parameter``, ``level``, ``dt_s``
        (largest time step), ``cfl`` (NaN for a scheme without one), ``nodes``,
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

    Parameters
    ----------
    runs : pandas.DataFrame
        Rows of :func:`refinement_runs` (several cases, schemes and parameters may be stacked).
    ratio : float
        The refinement ratio the runs used.
    rtol : float
        Tolerance of :func:`converged` between the two finest levels.

    Returns
    -------
    pandas.DataFrame
        One row per case, scheme, parameter, striking velocity and quantity (``depth_m`` or
        ``mass_loss``): ``levels``, ``default_value`` (level 0), ``finest_value``,
        ``reference_value`` (:func:`extrapolate`), ``observed_order``, ``status``,
        ``default_rel_error`` = |default - reference| / |reference|, ``all_valid`` and
        ``converged`` (:func:`converged` with ``rtol``; every level valid, where the runs have a
        ``valid`` column).
    """
    keys = ["case", "scheme", "parameter", "striking_velocity_m_s"]
    rows = []
    for key, group in runs.sort_values("level").groupby(keys, sort=True):
        for quantity in QUANTITIES:
            values = group[quantity].to_numpy()
            valid = group["valid"].to_numpy() if "valid" in group else np.ones(len(values), bool)
            ex = extrapolate(values, ratio)
            rows.append(
                dict(
                    zip(keys, key),
                    quantity=quantity,
                    levels=len(values),
                    default_value=float(values[0]),
                    finest_value=float(values[-1]),
                    reference_value=ex.value,
                    observed_order=ex.order,
                    status=ex.status,
                    default_rel_error=abs(values[0] - ex.value) / abs(ex.value),
                    all_valid=bool(np.all(valid)),
                    converged=converged(values, valid, rtol),
                )
            )
    return pd.DataFrame(rows)


def study(
    case_numbers: Sequence[int] = (3, 5),
    velocities_m_s: Sequence[float] = (200.0, 600.0, 1000.0, 1500.0),
    levels: dict | None = None,
    ratio: float = 2.0,
) -> dict[str, pd.DataFrame]:
    """The book's convergence study: both parameters, both schemes, the given cases and velocities.

    Parameters
    ----------
    case_numbers : sequence of int
    velocities_m_s : sequence of float
        Striking velocities in m/s.
    levels : dict, optional
        Number of levels per (scheme, parameter); default 5 for the default scheme's time step,
        4 for its cells, 3 for the paper scheme's time step (its runs at small steps are slow) and 4 for its cells.
    ratio : float
        Refinement ratio.

    Returns
    -------
    dict of pandas.DataFrame
        ``"runs"`` (:func:`refinement_runs`, stacked) and ``"summary"`` (:func:`summarize`).
    """
    default_levels = {
        ("godunov", "dt"): 5,
        ("godunov", "nodes"): 4,
        ("paper", "dt"): 3,
        ("paper", "nodes"): 4,
    }
    levels = default_levels if levels is None else {**default_levels, **levels}
    frames = [
        refinement_runs(
            n,
            velocities_m_s,
            parameter=parameter,
            levels=levels[(scheme, parameter)],
            scheme=scheme,
            ratio=ratio,
        )
        for scheme in SCHEMES
        for parameter in PARAMETERS
        for n in case_numbers
    ]
    runs = pd.concat(frames, ignore_index=True)
    return {"runs": runs, "summary": summarize(runs, ratio)}


def default_error(summary: pd.DataFrame) -> pd.DataFrame:
    """Bound on the error of the default numerics: the time-step and cell errors added.

    Parameters
    ----------
    summary : pandas.DataFrame
        :func:`summarize`'s table with both parameters for each case, scheme and velocity.

    Returns
    -------
    pandas.DataFrame
        One row per case, scheme, striking velocity and quantity: ``dt_rel_error``,
        ``nodes_rel_error``, their sum ``rel_error_bound``, and ``asymptotic`` (True if both
        sequences were "asymptotic" or "converged", i.e. the bound rests on a converging sequence,
        and every level was valid where the summary has ``all_valid``).
    """
    keys = ["case", "scheme", "striking_velocity_m_s", "quantity"]
    wide = summary.pivot_table(
        index=keys, columns="parameter", values="default_rel_error", sort=True
    )
    valid = summary.get("all_valid", True)
    ok = summary.assign(ok=(summary["status"] != "erratic") & valid).pivot_table(
        index=keys, columns="parameter", values="ok", aggfunc="all", sort=True
    )
    out = pd.DataFrame({"dt_rel_error": wide["dt"], "nodes_rel_error": wide["nodes"]})
    out["rel_error_bound"] = out["dt_rel_error"] + out["nodes_rel_error"]
    out["asymptotic"] = ok["dt"].astype(bool) & ok["nodes"].astype(bool)
    return out.reset_index()
