"""Pieces shared by the two time loops (:func:`replicate.hamilton_jacobi.run` and
:func:`replicate.lagrangian.run`): the velocity factor of Eq. (13), the history record and the
stopping rules. Compiled with numba."""

from __future__ import annotations

import numpy as np
from numba import njit

#: Reason codes returned by the kernels; :data:`replicate.procedure.REASONS` names them. The
#: last four are breakdowns of the paper scheme (:func:`replicate.lagrangian.breakdown`).
RUNNING, STOPPED, EXHAUSTED, TIME_LIMIT, STEP_LIMIT = -1, 0, 1, 2, 3
FOLDED, THRUST, MASS_GAIN, COLLAPSED_MOVING = 4, 5, 6, 7


@njit(cache=True)
def velocity_power(v, q):
    """Vz^(2q-1), taken as 0 at Vz = 0 (where the paper's V^(2q-2)(Vn + mu Vt) is 0 times infinity)."""
    return v ** (2.0 * q - 1.0) if v > 0.0 else 0.0


@njit(cache=True)
def step_limit(dt_max, t, t_max):
    """The step in s: ``dt_max``, shortened so that the step ends at ``t_max`` rather than past it.

    The kernels advance the time as ``min(t + dt, t_max)``, so rounding cannot overrun t_max.
    """
    return min(dt_max, t_max - t)


@njit(cache=True)
def new_history(record, t, z, v, deceleration, mass):
    """A history array of rows (t, z, v, deceleration, m) holding the initial row."""
    hist = np.empty((1024 if record else 2, 5))
    hist[0] = (t, z, v, deceleration, mass)
    return hist


@njit(cache=True)
def add_row(hist, rows, record, t, z, v, deceleration, mass):
    """Append a row (growing the array as needed); with ``record`` False keep only the latest.

    Returns the (possibly new) array and the number of rows in use.
    """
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
