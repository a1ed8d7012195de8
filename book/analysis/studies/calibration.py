"""How much the measured depths can say about abrasion: a grid likelihood of (A, kappa) per series.

The model is the default scheme (:func:`replicate.sweep`) with the forcing constant A of
Eq. (17) free (B and C kept) and Eq. (2)'s p scaled by an abrasion multiplier kappa:
p = kappa P_PAPER, so kappa = 0 is the rigid projectile and kappa = 1 the paper's law. Each
prediction is the tip depth (:attr:`replicate.Result.tip_depth`).

Likelihood. The residuals are relative, r_i = predicted/measured - 1, independent and Gaussian
with one unknown scale sigma per series. With the scale-invariant prior 1/sigma, marginalising
sigma gives L(A, kappa) proportional to S^(-n/2), S = sum of r_i^2 over the series' n shots;
profiling sigma (sigma^2 = S/n) gives the same function up to a constant, so both choices lead to
the same likelihood ratios and, with flat priors on A and kappa over the grid, the same posterior.
A grid point where any run is not valid (:attr:`replicate.Result.valid`) gets no likelihood
(log L = -inf) and is counted.

The 58.7 MPa series (:data:`SERIES`) take case 5's target (density, Moh 3) and forcing as the
reference (58.7 MPa is the compilation's strength; the paper gives 58.4 MPa): A is free anyway.
"""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np
import pandas as pd

from replicate import data
from replicate.adapters import PROJECTILE_KEYS, depth_flagged, shot_projectile
from replicate.cases import case
from replicate.forcing import Forcing
from replicate.laws import P_PAPER
from replicate.procedure import Numerics, sweep
from replicate.target import Target

#: label -> (paper case whose target and forcing are the reference, ``set`` values of
#: ``data/shots.csv`` or None for the case's shots, whether flagged depths are left out).
SERIES = {
    "case 3": (3, None, False),
    "case 3, unflagged shots": (3, None, True),
    "case 5": (5, None, False),
    "1.62 kg, 4340 (58.7 MPa)": (5, ("frew1998_58.7MPa_1.62kg",), False),
    "AerMet 100 (58.7 MPa)": (
        5,
        ("frew1998_58.7MPa_0.478kg_aermet", "frew1998_58.7MPa_1.62kg_aermet"),
        False,
    ),
}

#: The grid: A as factors of the series' reference A (0.6-1.4 by 0.025) and kappa 0-2.5 by 1/16.
A_FACTORS = np.linspace(0.6, 1.4, 33)
KAPPAS = np.linspace(0.0, 2.5, 41)
#: Numerics of the grid's runs: coarser than the defaults (64 cells, largest step 20 us) to fit
#: the chapter's time budget; :func:`numerics_check` bounds the change of the tip depths.
NUMERICS = Numerics(nodes=64, dt=2e-5)


@dataclass(frozen=True)
class Series:
    """Shots of one calibration series: ``forcing`` is the reference of Eq. (17) (A scaled on the
    grid, B and C kept); ``groups`` one (projectile, velocities in m/s, depths in m) each."""

    label: str
    target: Target
    forcing: Forcing
    groups: tuple

    @property
    def depths(self) -> np.ndarray:
        """Measured depths in m, in the order of the groups."""
        return np.concatenate([g[2] for g in self.groups])


def series(label: str) -> Series:
    """The calibration series ``label`` (a key of :data:`SERIES`)."""
    if label not in SERIES:
        raise ValueError(f"series must be one of {', '.join(map(repr, SERIES))}, got {label!r}")
    number, sets, unflagged = SERIES[label]
    c = case(number)
    shots = c.shots() if sets is None else data.load("shots").query("set in @sets")
    if unflagged:
        shots = shots[~depth_flagged(shots).to_numpy()]
    shots = shots.sort_values(PROJECTILE_KEYS + ["striking_velocity_m_s"])
    groups = tuple(
        (
            c.projectile if sets is None else shot_projectile(g.iloc[0]),
            g["striking_velocity_m_s"].to_numpy(float),
            g["depth_m"].to_numpy(float),
        )
        for _, g in shots.groupby(PROJECTILE_KEYS, sort=False)
    )
    return Series(label, c.target, c.forcing, groups)


def _row(s: Series, A: float, kappas, numerics: Numerics | None):
    """Tip depths (m) and validity of the series' shots at A (Pa) and each of ``kappas``: arrays
    of shape (len(kappas), shots)."""
    forcing = Forcing(A=A, B=s.forcing.B, C=s.forcing.C)
    tip, valid = [], []
    for k in map(float, kappas):
        kw = {"abrasion": False} if k == 0 else {"p": k * P_PAPER}
        kw |= {"forcing": forcing, "numerics": numerics}
        runs = pd.concat([sweep(p, s.target, v, **kw) for p, v, _ in s.groups])
        tip.append(runs["tip_depth_m"].to_numpy())
        valid.append(runs["valid"].to_numpy())
    return np.array(tip), np.array(valid)


@dataclass(frozen=True)
class LikelihoodGrid:
    """Result of :func:`likelihood_grid`: A in Pa (shape (nA,)), kappa (nk,), the predicted tip
    depths in m and their validity (nA, nk, shots), and log L = -(n/2) ln S up to a constant,
    -inf where a run is not valid (nA, nk)."""

    series: Series
    A_Pa: np.ndarray
    kappa: np.ndarray
    tip_depth_m: np.ndarray
    valid: np.ndarray
    log_likelihood: np.ndarray

    @property
    def posterior(self) -> np.ndarray:
        """Posterior on the grid (flat priors on A and kappa over the grid), summing to 1."""
        w = np.exp(self.log_likelihood - np.max(self.log_likelihood))
        return w / w.sum()

    def marginal_kappa(self) -> np.ndarray:
        """Marginal posterior of kappa on the grid (summed over A), shape (nk,)."""
        return self.posterior.sum(axis=0)


def likelihood_grid(
    s: Series | str, A_values_Pa, kappas, *, numerics: Numerics | None = None, pool=None
) -> LikelihoodGrid:
    """Predicted tip depths and log-likelihood of one series (or a key of :data:`SERIES`) on an
    (A, kappa) grid: A of Eq. (17) in Pa (> 0), kappa >= 0 (0 runs the rigid projectile), the
    rows of A on ``pool`` (a :class:`concurrent.futures.Executor`) or in this process."""
    s = series(s) if isinstance(s, str) else s
    A = np.asarray(A_values_Pa, dtype=float).ravel()
    k = np.asarray(kappas, dtype=float).ravel()
    if A.size == 0 or not np.all(np.isfinite(A) & (A > 0)):
        raise ValueError(f"A_values_Pa must be finite numbers > 0 Pa, got {A_values_Pa!r}")
    if k.size == 0 or not np.all(np.isfinite(k) & (k >= 0)):
        raise ValueError(f"kappas must be finite numbers >= 0, got {kappas!r}")
    run = map if pool is None else pool.map
    rows = list(run(_row, [s] * A.size, A, [k] * A.size, [numerics] * A.size))
    tip, valid = map(np.array, zip(*rows))
    sq = np.sum((tip / s.depths - 1.0) ** 2, axis=-1)
    # a perfect fit (S = 0) would give log L = +inf and no posterior: floor S at the tiniest float
    sq = np.maximum(sq, np.finfo(float).tiny)
    loglik = np.where(valid.all(axis=-1), -0.5 * s.depths.size * np.log(sq), -np.inf)
    return LikelihoodGrid(s, A, k, tip, valid, loglik)


def credible_interval(kappa: np.ndarray, weights: np.ndarray, level: float = 0.95):
    """Equal-tailed credible interval of kappa from grid weights, each the probability of a cell
    centred on its grid point (the CDF interpolated linearly, clipped to the grid's ends)."""
    if not 0 < level < 1:
        raise ValueError(f"level must be a number between 0 and 1, got {level!r}")
    w = np.asarray(weights, dtype=float) / np.sum(weights)
    edges = np.concatenate([[kappa[0]], 0.5 * (kappa[1:] + kappa[:-1]), [kappa[-1]]])
    cdf = np.concatenate([[0.0], np.cumsum(w)])
    tail = 0.5 * (1.0 - level)
    return float(np.interp(tail, cdf, edges)), float(np.interp(1.0 - tail, cdf, edges))


def summary(grids: list[LikelihoodGrid]) -> pd.DataFrame:
    """How strongly each series constrains kappa (kappa = 0 and 1 must be on the grid): per
    series the grid's maximum, its root-mean-square relative residual (a fraction), the profile
    likelihood ratio max_A L(kappa=1) / max_A L(kappa=0), the 95 % equal-tailed credible interval
    of kappa, P(kappa < 0.5) and the number of grid points left out."""
    rows = []
    for g in grids:
        k, marginal = g.kappa, g.marginal_kappa()
        if not (np.any(k == 0) and np.any(k == 1)):
            raise ValueError("the kappa grid must contain 0 and 1")
        prof = np.max(g.log_likelihood, axis=0)
        i, j = np.unravel_index(np.argmax(g.log_likelihood), g.log_likelihood.shape)
        n = g.series.depths.size
        lo, hi = credible_interval(k, marginal)
        rms = np.sqrt(np.exp(-2.0 * g.log_likelihood[i, j] / n) / n)
        row = {"series": g.series.label, "shots": n, "A_best_Pa": float(g.A_Pa[i])}
        row |= {"kappa_best": float(k[j]), "rms_rel_err_best": float(rms)}
        row |= {"lr_1_vs_0": float(np.exp(prof[k == 1][0] - prof[k == 0][0])), "kappa_lo": lo}
        row |= {"kappa_hi": hi, "p_kappa_below_half": float(marginal[k < 0.5].sum())}
        rows.append(row | {"invalid_points": int((~g.valid.all(axis=-1)).sum())})
    return pd.DataFrame(rows)


def numerics_check(s: Series | str, a_factor: float = 1.0, kappas=(0.0, 1.0, 2.5)) -> float:
    """Largest relative change (a fraction) of the series' tip depths with :data:`NUMERICS`
    against the defaults, at ``a_factor`` times the reference A and each of ``kappas``."""
    s = series(s) if isinstance(s, str) else s
    a = a_factor * s.forcing.A
    return float(np.max(np.abs(_row(s, a, kappas, NUMERICS)[0] / _row(s, a, kappas, None)[0] - 1)))


def calibrate() -> list[LikelihoodGrid]:
    """:func:`likelihood_grid` of each series at :data:`A_FACTORS` times its reference A,
    :data:`KAPPAS` and :data:`NUMERICS`, on one pool of two processes."""
    with ProcessPoolExecutor(2) as pool:
        return [
            likelihood_grid(s, A_FACTORS * s.forcing.A, KAPPAS, numerics=NUMERICS, pool=pool)
            for s in map(series, SERIES)
        ]
