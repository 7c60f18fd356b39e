"""Records and model-independent helpers of the compiled loop (private).

The generated engine modules (see :mod:`rigidmotion.compiled._template`) receive a
run as three small records instead of long argument lists: the core's
:class:`~rigidmotion.integrate.control.StepConfig`, a :class:`TableauRecord` (the
method's arrays) and a :class:`RunSpec` (times, limits, output times, events).
The helpers here know nothing of the model, so they are compiled once and shared
by every engine.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ._jit import njit

__all__ = [
    "EVENT_COLUMNS",
    "INFO_SIZE",
    "RunSpec",
    "TableauRecord",
    "bracket",
    "crossing",
    "grow",
    "stage_sum",
]

#: Columns of an event table row: kind, index, value, direction, terminal count.
EVENT_COLUMNS = 5
#: Entries of a run's info vector: status, accepted, rejected, nfev, t_stop, fault code.
INFO_SIZE = 6
_EPS = float(np.finfo(np.float64).eps)


class TableauRecord(NamedTuple):
    """A tableau's arrays for the jitted loop (writable C-contiguous float64 copies).

    ``a``, ``c`` cover the ``stages`` stages of a step followed by the continuous
    extension's extra stages (``total_stages`` in all); ``dense_pt`` is ``dense_p.T``;
    ``end_stage`` is the index of a stage that is exactly ``f(t + h, y_new)`` (-1: none).
    """

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    e: np.ndarray
    e_low: np.ndarray
    dense_pt: np.ndarray
    stages: int
    total_stages: int
    fsal: bool
    has_low: bool
    end_stage: int


class RunSpec(NamedTuple):
    """What one run does, besides step control.

    ``first_step`` > 0 is the fixed step (fixed-step methods) or the first trial
    step (adaptive ones); 0 asks for the automatic first step. ``output_times`` are
    sorted in the direction of integration and exclude ``t0``; ``events`` is the
    ``(n_events, 5)`` table (see :func:`~rigidmotion.compiled.simulate_compiled`).
    """

    t0: float
    t_end: float
    first_step: float
    adaptive: bool
    max_steps: int
    record_steps: bool
    output_times: np.ndarray
    events: np.ndarray
    n_probes: int


@njit
def stage_sum(y, h, weights, k, m, out):
    """``out = y + sum_{l<m} (h weights[l]) k[l]`` (the stepper's one sum, a scalar loop)."""
    for j in range(y.shape[0]):
        acc = y[j]
        for col in range(m):
            acc += (h * weights[col]) * k[col, j]
        out[j] = acc


@njit
def grow(rows, n):
    """``rows`` with room for row ``n`` (doubled when full)."""
    if n < rows.shape[0]:
        return rows
    bigger = np.empty((max(2 * rows.shape[0], 4), rows.shape[1]))
    bigger[: rows.shape[0]] = rows
    return bigger


@njit
def crossing(direction, g_old, g_new):
    """Whether ``g`` crosses zero in the step, as :mod:`rigidmotion.integrate.events` rules.

    A zero at the step start belongs to the previous step; ``direction`` filters.
    """
    if g_old == 0.0:
        return False
    up = g_old < 0.0 <= g_new
    down = g_old > 0.0 >= g_new
    return (up and direction >= 0.0) or (down and direction <= 0.0)


@njit
def bracket(t_old, t_new, g_old, g_new):
    """``(lo, hi, g_lo, g_hi, xtol)``: the crossing's bracket in increasing time and Brent's tolerance."""
    if t_old < t_new:
        lo, hi, g_lo, g_hi = t_old, t_new, g_old, g_new
    else:
        lo, hi, g_lo, g_hi = t_new, t_old, g_new, g_old
    return lo, hi, g_lo, g_hi, 4.0 * _EPS * max(abs(lo), abs(hi), 1e-300)
