"""``solve``: a ``scipy.integrate.solve_ivp``-like front end for plain ODE systems.

>>> import numpy as np
>>> sol = solve(lambda t, y: -y, (0.0, 2.0), [1.0], rtol=1e-8)
>>> sol.status, bool(abs(sol.y[0, -1] - np.exp(-2.0)) < 1e-7)
(0, True)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import finite_float
from ..errors import IntegrationError, InvalidTypeError, InvalidValueError
from .control import Status
from .dense import DenseSolution, StepInterpolant
from .driver import DriveOptions, LazyDense, Stepping, drive
from .events import EventDetector, EventOccurrence, as_event_specs
from .integrator import Integrator
from .tableau import ButcherTableau

__all__ = ["SOLVE_MAX_STEPS", "Solution", "solve"]

#: Default ``max_steps`` of :func:`solve` (the scenarios' default too).
SOLVE_MAX_STEPS = 1_000_000


@dataclass(frozen=True, slots=True, eq=False)
class Solution:
    """Result of :func:`solve` (field names follow SciPy's ``OdeResult``).

    Attributes
    ----------
    t : ndarray, shape (m,)
        Output times: every accepted step end (and ``t0``), or ``t_eval``.
    y : ndarray, shape (n, m)
        States at ``t`` (``y[:, i]`` at ``t[i]``).
    sol : DenseSolution or None
        Continuous solution over the integrated range if ``dense_output=True``.
    t_events, y_events : list of ndarray or None
        For each event, the times (shape ``(k,)``) and states (shape ``(k, n)``) of
        its occurrences; ``None`` without events.
    nfev, njev, nlu : int
        Derivative evaluations; Jacobian evaluations and LU decompositions (always 0).
    n_accepted, n_rejected : int
        Accepted steps and rejected attempts.
    status : int
        0: reached the end of ``t_span``; 1: a terminal event stopped it; -1: failed
        (only with ``raise_on_failure=False``).
    message : str
        What happened, in words.
    method : str
        Name of the method used.
    """

    t: np.ndarray
    y: np.ndarray
    sol: DenseSolution | None
    t_events: list[np.ndarray] | None
    y_events: list[np.ndarray] | None
    nfev: int
    njev: int
    nlu: int
    n_accepted: int
    n_rejected: int
    status: int
    message: str
    method: str

    @property
    def success(self) -> bool:
        """``True`` unless the integration failed (``status >= 0``)."""
        return self.status >= 0


def _check_t_eval(t_eval: Any, t0: float, t_end: float) -> np.ndarray | None:
    if t_eval is None:
        return None
    times = np.asarray(t_eval, dtype=np.float64)
    if times.ndim != 1 or not np.all(np.isfinite(times)):
        raise InvalidValueError(f"t_eval must be a 1-D array of finite times, got {t_eval!r}")
    lo, hi = min(t0, t_end), max(t0, t_end)
    if np.any(times < lo) or np.any(times > hi):
        raise InvalidValueError(f"t_eval must lie within t_span [{t0!r}, {t_end!r}]")
    steps = np.diff(times) * (1.0 if t_end >= t0 else -1.0)
    if np.any(steps < 0.0):
        raise InvalidValueError("t_eval must be sorted in the direction of integration")
    return times


class _Recorder:
    """Collects output points, dense pieces and events during :func:`solve` (a driver sink)."""

    def __init__(
        self, t0: float, y0: np.ndarray, t_eval: np.ndarray | None, n_events: int, dense: bool
    ) -> None:
        self.t_eval = t_eval
        self.index = 0
        self.ts: list[float] = []
        self.ys: list[np.ndarray] = []
        if t_eval is None:
            self.ts.append(t0)
            self.ys.append(y0.copy())
        else:
            while self.index < t_eval.size and t_eval[self.index] == t0:
                self.ts.append(t0)
                self.ys.append(y0.copy())
                self.index += 1
        self.pieces: list[StepInterpolant] | None = [] if dense else None
        self.t_events: list[list[float]] = [[] for _ in range(n_events)]
        self.y_events: list[list[np.ndarray]] = [[] for _ in range(n_events)]

    def pending(self) -> np.ndarray | None:
        """The output times still to come (after those at ``t0``)."""
        return None if self.t_eval is None else self.t_eval[self.index :]

    def outputs(self, times: np.ndarray, dense: LazyDense, t_stop: float, y_stop: np.ndarray) -> None:
        values = dense.get()(times)
        for k, t in enumerate(times):
            self.ts.append(float(t))
            self.ys.append(y_stop.copy() if t == t_stop else values[:, k])

    def event(self, occurrence: EventOccurrence) -> None:
        self.t_events[occurrence.index].append(occurrence.t)
        self.y_events[occurrence.index].append(occurrence.y)

    def step_end(self, t: float, y: np.ndarray, dense: LazyDense, final: bool) -> None:
        if self.pieces is not None:
            piece = dense.get()
            self.pieces.append(piece if t == piece.t else piece.restricted(t))
        if self.t_eval is None:
            self.ts.append(t)
            self.ys.append(y)


def solve(
    fun: Callable[..., Any],
    t_span: tuple[float, float],
    y0: Any,
    method: str | ButcherTableau = "RK45",
    *,
    rtol: float | np.ndarray = 1e-6,
    atol: float | np.ndarray = 1e-9,
    events: Any = None,
    dense_output: bool = False,
    t_eval: Any = None,
    max_step: float = math.inf,
    first_step: float | None = None,
    min_step: float = 0.0,
    step: float | None = None,
    adaptive: bool | None = None,
    controller: Any = None,
    norm: str = "rms",
    on_reject: Callable[[float, float, float], Any] | None = None,
    max_steps: int = SOLVE_MAX_STEPS,
    args: tuple | None = None,
    raise_on_failure: bool = True,
) -> Solution:
    """Integrate ``y' = fun(t, y)`` over ``t_span`` from ``y0``.

    Parameters
    ----------
    fun : callable
        ``fun(t, y)`` (or ``fun(t, y, *args)``) returning ``n`` derivative values.
    t_span : (float, float)
        ``(t0, t_end)``; ``t_end < t0`` integrates backwards.
    y0 : array_like, shape (n,)
        Initial state.
    method : str or ButcherTableau
        A registered method name (see :func:`~rigidmotion.integrate.methods`).
    rtol, atol : float or array_like
        Relative and absolute tolerances (scalars or per component) of the error norm.
    events : callable or list of callables, optional
        Event functions ``g(t, y)`` with optional ``terminal`` and ``direction``
        attributes (see :mod:`rigidmotion.integrate.events`).
    dense_output : bool
        Build ``Solution.sol``, a continuous solution.
    t_eval : array_like, optional
        Output times (sorted in the direction of integration, inside ``t_span``),
        filled from dense output; by default every step end is output.
    max_step, first_step, min_step : float
        Step limits and the first step to try (adaptive), see :class:`Integrator`.
    step : float, optional
        Fixed step: integrate with ``adaptive=False`` on the grid ``t0 + k*step``,
        the last step ending exactly on ``t_end``. ``adaptive=False`` with
        ``first_step`` does the same.
    adaptive : bool, optional
        Default: adaptive iff the method has an error estimate and no ``step`` is given.
    controller, norm, on_reject
        Passed to :class:`Integrator`.
    max_steps : int
        Limit on the accepted steps (default 1,000,000). At the limit, or when the
        remaining span would need more steps than it leaves and the problem is found
        stiff (or the step has collapsed), :class:`~rigidmotion.errors.MaxStepsError`
        (:class:`~rigidmotion.errors.StiffnessError`) is raised, naming ``t``, the step
        and what to change (see :mod:`rigidmotion.integrate._limits`).
    args : tuple, optional
        Extra arguments for ``fun`` (and not for events).
    raise_on_failure : bool
        Raise the :class:`~rigidmotion.errors.IntegrationError` of a failed step
        (default); with ``False``, return the solution so far with ``status = -1``.

    Returns
    -------
    Solution

    Examples
    --------
    >>> def ground(t, y):
    ...     return y[0]
    >>> ground.terminal, ground.direction = True, -1
    >>> sol = solve(lambda t, y: [y[1], -9.81], (0.0, 10.0), [0.0, 10.0], events=ground)
    >>> round(float(sol.t_events[0][0]), 10) == round(2 * 10.0 / 9.81, 10), sol.status
    (True, 1)
    """
    if isinstance(t_span, str) or not hasattr(t_span, "__len__") or len(t_span) != 2:
        raise InvalidValueError(f"t_span must be a pair (t0, t_end), got {t_span!r}")
    t0 = finite_float(t_span[0], "t_span[0]")
    t_end = finite_float(t_span[1], "t_span[1]")
    if not callable(fun):
        raise InvalidTypeError(f"fun must be callable as fun(t, y), got {fun!r}")
    if args is not None:
        if not isinstance(args, tuple):
            raise InvalidTypeError(f"args must be a tuple, got {type(args).__name__}")
        user_fun = fun

        def fun(t: float, y: np.ndarray) -> Any:
            return user_fun(t, y, *args)

    if step is not None:
        if adaptive:
            raise InvalidValueError("step= sets a fixed step; it cannot be combined with adaptive=True")
        adaptive, first_step = False, step
    direction = 1.0 if t_end >= t0 else -1.0
    if first_step is not None:
        first_step = math.copysign(finite_float(first_step, "first_step"), direction)
    integ = Integrator(
        fun, t0, np.atleast_1d(np.asarray(y0, dtype=np.float64)), method, adaptive=adaptive, rtol=rtol,
        atol=atol, first_step=first_step, min_step=min_step, max_step=max_step, controller=controller,
        norm=norm, on_reject=on_reject, max_steps=max_steps,
    )  # fmt: skip
    if not integ.adaptive and first_step is None:
        raise InvalidValueError("fixed-step integration needs step= (or adaptive=False with first_step=)")
    y_start = integ.y
    specs = as_event_specs(events)
    detector = EventDetector(specs, t0, y_start) if specs else None
    recorder = _Recorder(t0, y_start, _check_t_eval(t_eval, t0, t_end), len(specs), bool(dense_output))
    status, message = _run(integ, t0, t_end, first_step, detector, recorder, raise_on_failure)
    return Solution(
        t=np.array(recorder.ts, dtype=np.float64),
        y=np.array(recorder.ys, dtype=np.float64).reshape(-1, integ.n).T.copy(),
        sol=DenseSolution(recorder.pieces) if recorder.pieces else None,
        t_events=[np.array(t, dtype=np.float64) for t in recorder.t_events] if specs else None,
        y_events=[np.array(y, float).reshape(-1, integ.n) for y in recorder.y_events] if specs else None,
        nfev=integ.nfev, njev=0, nlu=0, n_accepted=integ.n_accepted, n_rejected=integ.n_rejected,
        status=status, message=message, method=integ.tableau.name,
    )  # fmt: skip


def _run(integ: Integrator, t0: float, t_end: float, h_fixed: float | None, detector: EventDetector | None,
         recorder: _Recorder, raise_on_failure: bool) -> tuple[int, str]:  # fmt: skip
    if t_end == t0:
        return 0, "t_span is empty: nothing to integrate"
    step_size = None
    if not integ.adaptive:
        n_steps = max(1, math.ceil(abs(t_end - t0) / abs(h_fixed) * (1.0 - 1e-12)))

        def step_size(k: int) -> float:  # on the grid t0 + k h, the last step exactly on t_end
            return (t_end if k >= n_steps else t0 + k * h_fixed) - integ.t

    def advance(h: float | None, t_bound: float) -> tuple[float, np.ndarray]:
        res = integ.step(h, t_bound=t_bound)
        return res.t, res.y

    options = DriveOptions(t0, t_end, step_size, detector, recorder.pending())
    try:
        outcome = drive(Stepping(advance, integ.dense_output), options, recorder)
    except IntegrationError as exc:
        if raise_on_failure:
            raise
        return -1, str(exc)
    if outcome.status == Status.EVENT:
        return 1, f"a terminal event stopped the integration at t={outcome.t!r}"
    return 0, f"reached the end of t_span at t={t_end!r}"
