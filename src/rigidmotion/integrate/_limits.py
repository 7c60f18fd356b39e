"""Limits of an integration and the messages of its failures (private to the Integrator).

Three ways a run that cannot succeed is stopped instead of running on:

``max_steps``
    :meth:`Integrator.step <rigidmotion.integrate.Integrator.step>` raises
    :class:`~rigidmotion.errors.MaxStepsError` once ``n_accepted`` reaches it.
A stiff problem
    Once the remaining span has needed more steps at the current step size than
    ``max_steps`` leaves for :data:`WATCH_DELAY` consecutive steps (so that the
    small first steps of a run, which grow quickly, are not checked), every
    accepted step is checked with the step-control
    core's :func:`~rigidmotion.integrate.control.stiffness_estimate` (one extra
    derivative evaluation): ``|h| * rho`` along the error vector, ``rho`` the
    dominant eigenvalue's estimate (Shampine 1977, ACM TOMS 3(1); Hairer & Wanner,
    *Solving ODEs II*, Sect. IV.2). If it is at least :data:`STIFF_FRACTION` of
    the method's stability boundary for :data:`STIFF_COUNT` consecutive steps (the
    count of Hairer's DOPRI5 test), the step is held by stability, not accuracy:
    :class:`~rigidmotion.errors.StiffnessError`.
A hopeless span
    If the remaining span needs more than :data:`HOPELESS_FACTOR` times the steps
    ``max_steps`` leaves, for :data:`HOPELESS_COUNT` consecutive steps, the run is
    stopped early with :class:`~rigidmotion.errors.MaxStepsError` (e.g.
    ``y' = -sign(y)``, whose step collapses at the discontinuity).

A run that fits its budget is never checked, so these cost nothing there.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import InvalidTypeError, InvalidValueError, MaxStepsError, StepSizeError, StiffnessError
from .control import Status, error_scale, stability_boundary, stiffness_estimate
from .norms import weighted_errors

__all__ = ["HOPELESS_COUNT", "HOPELESS_FACTOR", "STIFF_COUNT", "STIFF_FRACTION", "WATCH_DELAY", "LimitWatch",
           "check_max_steps", "max_steps_error", "step_failure"]  # fmt: skip

#: Consecutive over-budget steps before the stiffness estimate runs.
WATCH_DELAY = 100
#: ``|h| rho`` at least this fraction of the stability boundary counts as stability-limited.
STIFF_FRACTION = 0.5
#: Consecutive stability-limited steps that make a problem stiff (Hairer's DOPRI5 uses 15).
STIFF_COUNT = 15
#: A span needing this many times the remaining budget, ...
HOPELESS_FACTOR = 10.0
#: ... for this many consecutive steps, ends the run early.
HOPELESS_COUNT = 1000

_BOUNDARIES: dict[str, float] = {}


def check_max_steps(value: Any) -> int:
    """``max_steps`` as a positive int."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise InvalidTypeError(f"max_steps must be a positive integer, got {value!r}")
    if value < 1:
        raise InvalidValueError(f"max_steps must be >= 1, got {value!r}")
    return int(value)


class LimitWatch:
    """Counters of the stiffness and hopeless-span checks of one Integrator."""

    __slots__ = ("boundary", "hopeless", "last", "over", "stiff")

    def __init__(self, tableau: Any) -> None:
        if tableau.name not in _BOUNDARIES:
            _BOUNDARIES[tableau.name] = stability_boundary(tableau.a, tableau.b)
        self.boundary = _BOUNDARIES[tableau.name]
        self.clear()

    def clear(self) -> None:
        """Forget the counts (after a reset or a new limit)."""
        self.stiff = self.hopeless = self.over = 0
        self.last = 0.0

    def after_step(self, integ: Any, which: int, h: float, y_new: np.ndarray, bound: float) -> None:
        """Check the accepted step ``h`` (stages in buffer ``which``) against the limits."""
        left = integ._max_steps - integ._n_accepted
        span = abs(bound - integ._t)
        h_next = abs(integ._h_next)
        if span <= h_next * left:
            self.stiff = self.hopeless = self.over = 0
            return
        self.over += 1
        self.hopeless = self.hopeless + 1 if span > HOPELESS_FACTOR * h_next * left else 0
        if integ._estimates and self.over >= WATCH_DELAY:
            self.last = self._estimate(integ, which, h, y_new)
            self.stiff = self.stiff + 1 if self.last >= STIFF_FRACTION * self.boundary else 0
        if self.stiff >= STIFF_COUNT:
            raise _stiff_error(integ, h, bound, span / h_next, left, self)
        if self.hopeless >= HOPELESS_COUNT:
            raise MaxStepsError(
                f"cannot reach t_bound={bound!r} within max_steps={integ._max_steps}: at t={integ._t!r} the "
                f"step has stayed near h={h!r} for {self.hopeless} steps, which needs about "
                f"{span / h_next:.3g} more steps ({left} left). Look for a discontinuity or singularity near "
                f"t={integ._t!r}, loosen rtol/atol, or raise max_steps"
            )

    @staticmethod
    def _estimate(integ: Any, which: int, h: float, y_new: np.ndarray) -> float:
        """The step's ``|h| rho`` (one extra evaluation; a non-FSAL method's end derivative is kept)."""
        if not integ._f_valid:
            integ._first_stage()
        f_new = integ._bufs[integ._which][1]
        y_low = y_new - integ._stepper.error_vector(which)
        f_low = np.asarray(integ._fun(integ._t, y_low), dtype=np.float64)
        integ._nfev += 1
        value = stiffness_estimate(h, f_new, f_low, y_new, y_low)
        return value if math.isfinite(value) else 0.0


def _stiff_error(integ: Any, h: float, bound: float, needed: float, left: int,
                 watch: LimitWatch) -> StiffnessError:  # fmt: skip
    name = integ._tableau.name
    return StiffnessError(
        f"the problem appears stiff at t={integ._t!r}: the step h={h!r} is held at the stability limit of "
        f"the explicit method {name} (|h| * |lambda| = {watch.last:.3g} for an estimated dominant eigenvalue "
        f"|lambda| = {watch.last / abs(h):.3g}; {name}'s stability boundary is {watch.boundary:.3g}) for "
        f"{watch.stiff} steps, and reaching t_bound={bound!r} would take about {needed:.3g} more steps "
        f"(max_steps={integ._max_steps} leaves {left}). Use an implicit method (e.g. scipy's Radau/BDF, "
        "scipy.integrate.solve_ivp(..., method='Radau')), or raise max_steps. (A right-hand side that is "
        "discontinuous in y gives the same symptom.)"
    )


def max_steps_error(integ: Any, h: Any) -> MaxStepsError:
    """The error of a step attempted at the ``max_steps`` limit."""
    last = integ._h_next if h is None else h
    hint = ""
    if integ._watch is not None and integ._watch.stiff:
        hint = " The last steps were held at the method's stability limit: the problem may be stiff."
    return MaxStepsError(
        f"reached max_steps={integ._max_steps} at t={integ._t!r} (step h={last!r}, {integ._n_accepted} "
        f"accepted and {integ._n_rejected} rejected steps, {integ._nfev} evaluations). Raise max_steps, "
        f"loosen rtol/atol, or check the model for a singularity near t={integ._t!r}.{hint}"
    )


def step_failure(integ: Any, status: int, t: float, h_try: float, h_new: float, err: float, which: int,
                 y_new: np.ndarray | None) -> StepSizeError:  # fmt: skip
    """The error for a step that ended with ``status`` (MIN_STEP, UNDERFLOW or STALLED)."""
    config = integ._config
    if status == Status.STALLED:
        y = integ._bufs[which][0]
        size = float(np.max(np.abs(y)))
        return StepSizeError(
            f"the step h={h_try!r} from t={t!r} does not advance time (t + h == t in floating point): the "
            f"step the tolerance needs is below what t can resolve; the solution may be unbounded near "
            f"t={t!r} "
            f"(max |y| = {size:.3g}). Check the model there, or loosen rtol/atol"
        )
    worst = _worst(integ, which, y_new)
    if status == Status.MIN_STEP:
        return StepSizeError(
            f"cannot meet the tolerance at t={t!r}: the step h={h_try!r} is at min_step={config.min_step!r} "
            f"and its normalized error is {err:.3g} > 1; {worst}. Loosen rtol/atol for those components, "
            "lower min_step, or look for a discontinuity"
        )
    return StepSizeError(
        f"step size underflow at t={t!r}: the tolerance needs a step below {abs(h_new):.3g}, which t cannot "
        f"resolve (last try h={h_try!r}, normalized error {err:.3g}); {worst}"
    )


def _worst(integ: Any, which: int, y_new: np.ndarray) -> str:
    scale = error_scale(integ._bufs[which][0], y_new, integ._config)
    weighted = weighted_errors(integ._stepper.error_vector(which), scale)
    order = np.argsort(weighted)[::-1][: min(3, weighted.size)]
    pairs = ", ".join(f"[{int(i)}] {weighted[i]:.3g}" for i in order)
    return f"worst components (index, weighted error): {pairs}"
