"""What the schemes' time loops share: model and control records, history, stopping rules."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

#: The reason codes the kernels return (RUNNING: not ended yet). The last four are breakdowns of
#: the paper scheme (:func:`replicate.schemes.paper.breakdown`).
RUNNING = -1
STOPPED, EXHAUSTED, TIME_LIMIT, STEP_LIMIT, FOLDED, THRUST, MASS_GAIN, COLLAPSED_MOVING = range(8)
#: The one table of reasons, as scipy's MESSAGES: code -> (name, message). Only "stopped" can be
#: valid (:class:`replicate.Result`).
MESSAGES = {
    STOPPED: ("stopped", "Vz reached 0"),
    EXHAUSTED: ("nose exhausted", "the nose was abraded back to the tail, or the mass to 0"),
    TIME_LIMIT: ("time limit", "the run reached Numerics.t_max"),
    STEP_LIMIT: ("step limit", "the run reached Numerics.max_steps"),
    FOLDED: ("folded contour", "h decreases along the contour, or a radius leaves [0, r_J]"),
    THRUST: ("thrust", "the resisting force is not positive while the projectile moves"),
    MASS_GAIN: ("mass gain", "the mass grew by more than rounding in a step"),
    COLLAPSED_MOVING: ("collapsed while moving", "all radii but the junction's below 1 % of a"),
}


class Model(NamedTuple):
    """The model constants a kernel needs (the defaults are the paper's model).

    ``k``: Eqs. (7)/(13)'s coefficient, m^3/kg (s/m)^(2q), 0 for the rigid projectile; ``q``:
    Eq. (2)'s exponent; ``A`` (Pa), ``B`` (Pa s/m), ``C`` (kg/m^3): Eq. (17); ``mu``: friction;
    ``law``: :data:`replicate.abrasion.PAPER` or ``SLIDING``; ``sin_cap``: the largest sin(theta)
    in Eq. (17) (1: none); ``intact``: :func:`replicate.forcing.intact_integrals` (m^2, for the
    sliding law); ``crater_depth`` (m, 0: none) and ``crater_slope`` (N/m): Forrestal's crater.
    """

    k: float
    q: float
    A: float
    B: float
    C: float
    mu: float
    law: int = 0
    sin_cap: float = 1.0
    intact: tuple = (1.0, 1.0, 1.0, 1.0, 1.0, 1.0)
    crater_depth: float = 0.0
    crater_slope: float = 0.0


class Control(NamedTuple):
    """How a kernel steps and stops: largest step ``dt`` (s), limits ``t_max`` (s) and
    ``max_steps``, ``record`` every history row (else the first and last), the mass gain in kg
    that rounding may give in a step (``mass_tolerance``)."""

    dt: float
    t_max: float
    max_steps: int
    record: bool
    mass_tolerance: float


@njit(cache=True)
def new_history(record, t, z, v, deceleration, mass):
    """A history array of rows (t, z, v, deceleration, m) holding the initial row."""
    hist = np.empty((1024 if record else 2, 5))
    hist[0] = (t, z, v, deceleration, mass)
    return hist


@njit(cache=True)
def add_row(hist, rows, record, t, z, v, deceleration, mass):
    """Append a row (growing the array as needed; with ``record`` False keep only the latest):
    returns the (possibly new) array and the number of rows in use."""
    if record and rows == hist.shape[0]:
        grown = np.empty((2 * rows, 5))
        grown[:rows] = hist
        hist = grown
    hist[rows if record else 1] = (t, z, v, deceleration, mass)
    return hist, (rows + 1 if record else 2)


@njit(cache=True)
def stop_reason(v, exhausted, t, t_max, steps, max_steps):
    """The reason to stop after a step, or RUNNING: Vz = 0, the nose used up, the time or step limit."""
    if v <= 0.0:
        return STOPPED
    if exhausted:
        return EXHAUSTED
    if t >= t_max:
        return TIME_LIMIT
    if steps >= max_steps:
        return STEP_LIMIT
    return RUNNING


@njit(cache=True)
def crater_factor(z, force, crater_depth, crater_slope):
    """The factor ``crater_slope * z / force`` that scales every nose load to Forrestal's crater
    force while the displacement ``z`` (m) is below ``crater_depth`` (m), so that the abrasion
    follows it; ``force`` (N) is the tunnel force of Eqs. (17), (19)-(20). 1 outside."""
    if z >= crater_depth or force <= 0.0:
        return 1.0
    return crater_slope * z / force


#: A step is shortened to end at the crater's depth only if more than this fraction of the depth
#: is left: a run that rounding leaves a hair short of it then takes no vanishing steps.
CRATER_GAP = 1e-9


@njit(cache=True)
def crater_step(dt, z, v, acc, crater_depth):
    """The step in s, shortened to end where the displacement reaches ``crater_depth`` (the
    force's kink), so that the integrators keep their order: the displacement over the step is
    v dt + acc dt^2 / 2 (``acc`` negative, 0 for forward Euler). Unchanged otherwise."""
    gap = crater_depth - z
    if gap <= CRATER_GAP * crater_depth or v * dt + 0.5 * acc * dt * dt <= gap:
        return dt
    disc = v * v + 2.0 * acc * gap
    if disc < 0.0:
        return dt
    return 2.0 * gap / (v + np.sqrt(disc))
