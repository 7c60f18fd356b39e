"""The :class:`Integrator`: steps ``y' = f(t, y)`` with a fixed or adaptive step.

>>> import numpy as np
>>> integ = Integrator(lambda t, y: -y, 0.0, [1.0], method="RK45")
>>> while integ.t < 1.0:
...     res = integ.step(t_bound=1.0)
>>> integ.t, bool(abs(integ.y[0] - np.exp(-1.0)) < 1e-6)
(1.0, True)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from .._validation import check_signature, finite_float
from ..errors import IntegrationError, InvalidTypeError, NonFiniteError
from . import _limits, _options
from ._checks import StepChecks
from .control import (
    Status,
    accept_factor,
    clip_step,
    error_norm,
    make_config,
    next_step,
    retry_step,
    retry_step_by,
)
from .controllers import (
    ConstantController,
    Controller,
    IController,
    PIController,
    PIDController,
    check_controller,
)
from .dense import StepInterpolant
from .norms import get_norm
from .registry import get_tableau
from .stepper import RKStepper, initial_step
from .tableau import ButcherTableau
from .unrolled import MAX_FLOAT_SIZE, FloatPath, FloatSteps, StepInfo

#: Validates a ``max_steps`` value (a positive int), with the Integrator's message.
check_max_steps = _limits.check_max_steps

__all__ = ["DEFAULT_MAX_STEPS", "Integrator", "StepInfo", "StepResult", "check_max_steps"]

_isfinite = math.isfinite
_new = tuple.__new__
_copysign = math.copysign
_INF = math.inf
# Controllers whose rules are the step-control core's (through StepConfig); any other
# controller object is used through its accept()/reject() methods.
_BUILTIN_CONTROLLERS = (Controller, IController, PIController, PIDController, ConstantController)
#: Default step limit of an Integrator (steps accepted over its life; see ``max_steps``).
DEFAULT_MAX_STEPS = 10_000_000


class StepResult(NamedTuple):
    """What one call of :meth:`Integrator.step` did."""

    t_old: float  #: time at the start of the step
    t: float  #: time at the end of the step
    h: float  #: step taken (signed), ``t - t_old`` up to rounding
    y: np.ndarray  #: new state (a fresh array, safe to keep)
    error_norm: float  #: normalized error of the accepted step; NaN without an estimate
    h_next: float  #: suggested next step (signed)
    n_rejected: int  #: attempts discarded during this call


class Integrator(FloatPath, StepChecks):
    """Explicit Runge-Kutta integrator of ``y' = fun(t, y)`` on flat float64 arrays.

    Contract (what the bodies and the simulation runner rely on):

    ``Integrator(fun, t0, y0, method="RK4", *, adaptive=None, rtol=1e-6, atol=1e-9, first_step=None,
    min_step=0.0, max_step=inf, controller=None, norm="rms", on_reject=None, max_steps=10_000_000,
    begin_step=None, float_fun=None)``
        ``fun(t, y)`` receives a fresh float64 array ``y`` of shape ``(n,)`` (it must not
        modify it) and returns ``n`` derivative values (an array or a sequence).
        ``adaptive`` defaults to ``True`` iff the method has an error estimate.
        ``rtol`` (>= 0) and ``atol`` (> 0) are scalars or per-component arrays.
        ``controller`` defaults to :class:`~rigidmotion.integrate.controllers.IController`
        (adaptive) or a :class:`~rigidmotion.integrate.controllers.ConstantController`.
        ``norm`` is ``"rms"`` or ``"max"`` (see :mod:`rigidmotion.integrate.norms`).
        ``on_reject(t, h, error_norm)`` is called for every discarded attempt.
        ``max_steps`` bounds the accepted steps over the integrator's life (settable
        as ``integ.max_steps``; a runner sets it per run); see :mod:`._limits`.
        ``begin_step(y, f, f_valid) -> bool`` is called at the start of every step
        with the current state and derivative rows (writable, in place): a change of
        coordinates that keeps the solution, such as re-centring an attitude chart.
        It returns whether it changed anything (then the last step's dense output is
        dropped, as by :meth:`reset`). FSAL reuse, ``h_next`` and the controller
        history are kept.
        ``float_fun(t, y)``, if given, is ``fun`` on a tuple of ``n`` Python floats, returning
        ``n`` Python floats (a tuple or list). Then fixed steps of a method without an error
        estimate on at most :data:`~rigidmotion.integrate.unrolled.MAX_FLOAT_SIZE` components
        run on floats, in code generated from the tableau (:mod:`.unrolled`), with the
        results of the NumPy stepper to rounding (:attr:`float_steps` says whether); the
        ``begin_step`` hook then receives lists. Everything else runs on NumPy rows.
    ``res = integ.step(h=None, t_bound=None)``
        Fixed mode: takes exactly ``h`` (or the last ``h``, or ``first_step``).
        Adaptive mode: takes one accepted step, trying ``h`` first (default: the
        suggested ``h_next``, or an automatic Hairer-Wanner initial step); rejected
        attempts (normalized error > 1) are retried smaller and counted.
        Both never step past ``t_bound``: a step that would is clipped to land
        exactly on it (``res.t == t_bound``). ``h`` is signed; its sign (or the side
        of ``t_bound``) sets the direction, so integrating backwards works.
        Returns a :class:`StepResult` ``(t_old, t, h, y, error_norm, h_next, n_rejected)``;
        ``integ.advance(h, t_bound)`` takes the same step and returns it without ``y``
        (a :class:`StepInfo`), which on the float path touches no array.
        Raises :class:`~rigidmotion.errors.StepSizeError` when the tolerance cannot be
        met at ``min_step`` (or the step underflows), naming ``t``, ``h`` and the worst
        components, or when a step would not advance time (``t + h == t``);
        :class:`~rigidmotion.errors.MaxStepsError` at ``max_steps`` (or when ``t_bound``
        cannot be reached within it), :class:`~rigidmotion.errors.StiffnessError` when
        the step is held at the method's stability limit far below the span; and
        :class:`~rigidmotion.errors.IntegrationError` when a derivative is non-finite,
        naming ``t``, ``h``, the stage and the components. Nothing is ever accepted
        silently.
    ``integ.t, integ.y`` (a copy), ``integ.y_list()``, ``integ.h_next``, ``integ.nfev``, ``integ.n_accepted``,
    ``integ.n_rejected``
        Current time and state, suggested next step, and counters (``nfev`` counts
        every call of ``fun``, including the initial-step trial and dense stages).
    ``integ.f``
        Derivative at ``(integ.t, integ.y)`` if already known (FSAL stage, dense
        output end derivative, or given to :meth:`reset`), else ``None`` (a copy).
    ``integ.reset(t, y, f=None, h=None)``
        Continue from an external state. ``f``, if given, is the derivative at
        ``(t, y)`` and becomes the first stage; otherwise FSAL reuse is dropped and
        the next step evaluates ``fun(t, y)``. ``h`` sets the next step to try.
        The controller history is kept. Cheap (no derivative evaluation).
    ``integ.dense_output()``
        Interpolant of the last accepted step, callable on ``[t_old, t]``. It may
        cost derivative evaluations (Hermite end derivative for non-FSAL methods,
        reused as the next step's first stage; DOP853's three extra stages).

    The state handed in is the only state used: there is no hidden derivative cache
    that survives a :meth:`reset` without ``f``.
    """

    __slots__ = (
        "_adaptive",
        "_begin",
        "_bufs",
        "_builtin",
        "_checked",
        "_config",
        "_controller",
        "_estimates",
        "_f_valid",
        "_first_step",
        "_floats",
        "_fun",
        "_h_next",
        "_history",
        "_last",
        "_last_extra",
        "_low",
        "_max_steps",
        "_n",
        "_n_accepted",
        "_n_rejected",
        "_nfev",
        "_on_reject",
        "_q",
        "_shape",
        "_stepper",
        "_t",
        "_tableau",
        "_watch",
        "_which",
    )

    def __init__(
        self,
        fun: Callable[[float, np.ndarray], Any],
        t0: float,
        y0: Any,
        method: str | ButcherTableau = "RK4",
        *,
        adaptive: bool | None = None,
        rtol: float | np.ndarray = 1e-6,
        atol: float | np.ndarray = 1e-9,
        first_step: float | None = None,
        min_step: float = 0.0,
        max_step: float = math.inf,
        controller: Any = None,
        norm: str = "rms",
        on_reject: Callable[[float, float, float], Any] | None = None,
        max_steps: int = DEFAULT_MAX_STEPS,
        begin_step: Callable[[np.ndarray, np.ndarray, bool], bool] | None = None,
        float_fun: Callable[[float, tuple[float, ...]], Any] | None = None,
    ) -> None:
        self._fun = check_signature(fun, "fun", "t, y")
        self._tableau = tableau = get_tableau(method)
        y = _options.initial_state(y0)
        self._n = n = y.size
        self._shape = (n,)
        self._t = finite_float(t0, "t0")
        self._adaptive = adaptive = _options.mode(adaptive, tableau)
        self._first_step = None if first_step is None else self._check_h(first_step, "first_step")
        if controller is None:
            controller = IController() if adaptive else ConstantController()
        self._controller = check_controller(controller)
        self._builtin = type(controller) in _BUILTIN_CONTROLLERS
        self._history = controller.initial_history()
        get_norm(norm)  # validated with its own message
        self._q = q = tableau.error_order if tableau.adaptive else tableau.order
        self._config = make_config(
            n, rtol, atol, norm=norm, error_order=q, min_step=min_step, max_step=max_step,
            controller=controller if self._builtin else None, adaptive=adaptive,
        )  # fmt: skip
        if on_reject is not None and not callable(on_reject):
            raise InvalidTypeError(
                f"on_reject must be callable as on_reject(t, h, error_norm), got {on_reject!r}"
            )
        if begin_step is not None and not callable(begin_step):
            raise InvalidTypeError(
                f"begin_step must be callable as begin_step(y, f, f_valid), got {begin_step!r}"
            )
        self._on_reject = on_reject
        self._begin = begin_step
        self._max_steps = _limits.check_max_steps(max_steps)
        self._watch = _limits.LimitWatch(tableau) if adaptive else None
        self._low = tableau.b_error_low is not None
        self._stepper = RKStepper(tableau, n)
        self._bufs = self._stepper.buffers
        self._estimates = tableau.adaptive
        self._which = 0
        self._bufs[0][0] = y
        self._f_valid = False
        self._checked = False
        self._h_next = self._first_step
        self._last = None
        self._last_extra = False
        self._nfev = self._n_accepted = self._n_rejected = 0
        if float_fun is not None:
            check_signature(float_fun, "float_fun", "t, y")
        floats = float_fun is not None and not adaptive and not tableau.adaptive and n <= MAX_FLOAT_SIZE
        self._floats = FloatSteps(float_fun, tableau, n) if floats else None

    # -- public state ----------------------------------------------------------------------

    @property
    def t(self) -> float:
        """Current time."""
        return self._t

    @property
    def y(self) -> np.ndarray:
        """Current state (a copy)."""
        floats = self._floats
        if floats is not None and floats.y is not None:
            return np.array(floats.y, dtype=np.float64)
        return self._bufs[self._which][0].copy()

    @property
    def f(self) -> np.ndarray | None:
        """Derivative at ``(t, y)`` if known, else ``None`` (a copy)."""
        floats = self._floats
        if floats is not None and floats.y is not None:
            return None if floats.f is None else np.array(floats.f, dtype=np.float64)
        return self._bufs[self._which][1].copy() if self._f_valid else None

    def y_list(self) -> list[float]:
        """Current state as a list of floats (cheaper than ``integ.y`` when floats are wanted)."""
        floats = self._floats
        if floats is not None and floats.y is not None:
            return list(floats.y)
        return self._bufs[self._which][0].tolist()

    @property
    def float_steps(self) -> bool:
        """Whether steps run on Python floats (see ``float_fun`` in the class docstring)."""
        return self._floats is not None

    @property
    def max_steps(self) -> int:
        """Limit on :attr:`n_accepted`: :meth:`step` raises MaxStepsError there (settable)."""
        return self._max_steps

    @max_steps.setter
    def max_steps(self, value: int) -> None:
        self._max_steps = _limits.check_max_steps(value)
        if self._watch is not None:
            self._watch.clear()

    @property
    def config(self) -> Any:
        """The step-control settings (:class:`~rigidmotion.integrate.control.StepConfig`)."""
        return self._config

    @property
    def controller(self) -> Any:
        """The step-size controller."""
        return self._controller

    @property
    def on_reject(self) -> Callable[[float, float, float], Any] | None:
        """The callback called for every discarded attempt, or ``None``."""
        return self._on_reject

    @property
    def h_next(self) -> float | None:
        """Suggested next step (signed), or ``None`` before the first adaptive step."""
        return self._h_next

    @property
    def nfev(self) -> int:
        """Number of calls of ``fun`` so far."""
        return self._nfev

    @property
    def n_accepted(self) -> int:
        """Number of accepted steps."""
        return self._n_accepted

    @property
    def n_rejected(self) -> int:
        """Number of rejected (discarded) attempts."""
        return self._n_rejected

    @property
    def tableau(self) -> ButcherTableau:
        """The method's tableau."""
        return self._tableau

    @property
    def adaptive(self) -> bool:
        """Whether steps are adapted to the tolerance."""
        return self._adaptive

    @property
    def n(self) -> int:
        """Number of state components."""
        return self._n

    # -- state changes ---------------------------------------------------------------------

    def reset(self, t: float, y: Any, f: Any = None, h: float | None = None) -> None:
        """Continue from ``(t, y)``; ``f`` is the known derivative there (see the contract)."""
        if type(t) is not float or t - t != 0.0:  # fast path for a finite float
            t = finite_float(t, "t")
        if getattr(y, "shape", None) != self._shape or y.dtype != np.float64:
            y = self._as_vector(y, "y")
        if not _isfinite(y.dot(y)) and not np.all(np.isfinite(y)):
            bad = np.flatnonzero(~np.isfinite(y)).tolist()
            raise NonFiniteError(f"y must be finite, got non-finite components {bad}")
        if self._floats is not None:
            self._floats.clear()
        buf = self._bufs[self._which]
        buf[0] = y
        if f is None:
            self._f_valid = False
        else:
            if getattr(f, "shape", None) != self._shape:
                f = self._as_vector(f, "f")
            buf[1] = f
            self._f_valid = True
        if h is not None:
            self._h_next = self._check_h(h)
        self._t = t
        self._last = None
        if self._watch is not None:
            self._watch.clear()

    # -- stepping --------------------------------------------------------------------------

    def _initial_step(self, direction: float, t_bound: float | None) -> float:
        span = _INF if t_bound is None else abs(t_bound - self._t)
        buf = self._bufs[self._which]
        config = self._config
        h_abs, nfev = initial_step(self._fun, self._t, buf[0].copy(), buf[1].copy(), direction, config,
                                   min(config.max_step, span))  # fmt: skip
        self._nfev += nfev
        return _copysign(h_abs, direction)

    def step(self, h: float | None = None, t_bound: float | None = None) -> StepResult:
        """Take one (accepted) step; see the class docstring for the contract."""
        floats = self._floats
        if floats is not None:
            t_old, t, h, error, h_next, _ = self.advance(h, t_bound)
            return _new(StepResult, (t_old, t, h, np.array(floats.y, dtype=np.float64), error, h_next, 0))
        if t_bound is None and type(h) is float and h != 0.0 and h - h == 0.0:  # a finite float h
            direction = 0.0
        else:
            h, t_bound, direction = self._direction_and_h(h, t_bound)
        if self._begin is not None:
            buf = self._bufs[self._which]
            if self._begin(buf[0], buf[1], self._f_valid):
                self._last = None
        if self._n_accepted >= self._max_steps:
            raise _limits.max_steps_error(self, h)
        if not self._f_valid:
            self._first_stage()
        if h is None:
            h = self._initial_step(direction or 1.0, t_bound)
        bound = _copysign(_INF, h) if t_bound is None else t_bound
        if self._adaptive:
            return self._step_adaptive(h, bound)
        return self._step_fixed(h, bound)

    def _attempt(self, t: float, h: float, which: int) -> np.ndarray:
        try:
            y_new = self._stepper.attempt(self._fun, t, h, which)
        except (TypeError, ValueError) as exc:
            self._check_return(t, h, exc)
            raise
        self._nfev += self._stepper.stages - 1
        return y_new

    def _step_fixed(self, h: float, bound: float) -> StepResult:
        t = self._t
        self._h_next = h
        h, t_new = clip_step(t, h, bound)
        if t_new == t:
            raise _limits.step_failure(self, Status.STALLED, t, h, h, math.nan, self._which, None)
        which = self._which
        y_new = self._attempt(t, h, which)
        if not _isfinite(self._stepper.stages_sum(which)):
            self._check_finite(t, h, which, y_new)
        err = self._error_norm(which, y_new) if self._estimates else math.nan
        self._accept(t, t_new, h, y_new, which)
        if self._stepper.fsal:  # y_new is the last stage's argument, which fun has seen: copy it
            y_new = y_new.copy()
        return _new(StepResult, (t, t_new, h, y_new, err, self._h_next, 0))

    def _step_adaptive(self, h: float, bound: float) -> StepResult:
        t = self._t
        which = self._which
        config = self._config
        h = _copysign(min(max(abs(h), config.min_step), config.max_step), h)
        rejected = 0
        while True:
            h_try, t_new = clip_step(t, h, bound)
            if t_new == t:
                raise _limits.step_failure(self, Status.STALLED, t, h_try, h_try, math.nan, which, None)
            y_new = self._attempt(t, h_try, which)
            err = self._error_norm(which, y_new)
            if not (_isfinite(err) and _isfinite(self._stepper.stages_sum(which))):
                self._check_finite(t, h_try, which, y_new)  # else finite values whose norm overflows
            if err <= 1.0:
                break
            rejected += 1
            self._n_rejected += 1
            if self._on_reject is not None:
                self._on_reject(t, h_try, err)
            if self._builtin:
                h, status = retry_step(t, h_try, err, config)
            else:
                h, status = retry_step_by(t, h_try, self._controller.reject(err, self._q), config)
            if status != Status.OK:
                raise _limits.step_failure(self, status, t, h_try, h, err, which, y_new)
        if self._builtin:
            history = self._history
            factor = accept_factor(err, history[0], history[1], config)
            self._history = (err, history[0])
        else:
            factor, self._history = self._controller.accept(err, self._history, self._q)
        h_next = next_step(h, h_try, factor, rejected, config)
        self._accept(t, t_new, h_try, y_new, which)
        self._h_next = h_next
        if bound != _INF and bound != -_INF:
            self._watch.after_step(self, which, h_try, y_new, bound)
        return StepResult(t, t_new, h_try, y_new.copy(), err, h_next, rejected)

    def _error_norm(self, which: int, y_new: np.ndarray) -> float:
        stepper = self._stepper
        low = stepper.error_vector_low(which) if self._low else None
        return error_norm(stepper.error_vector(which), self._bufs[which][0], y_new, self._config, low)

    def _accept(self, t: float, t_new: float, h: float, y_new: np.ndarray, which: int) -> None:
        stepper = self._stepper
        other = 1 - which
        new = self._bufs[other]
        new[0] = y_new
        if stepper.fsal:
            new[1] = self._bufs[which][stepper.stages]
            self._f_valid = True
        else:
            self._f_valid = False
        self._which = other
        self._last = (t, t_new, h, which)
        self._last_extra = False
        self._t = t_new
        self._n_accepted += 1

    # -- dense output ------------------------------------------------------------------------

    def dense_output(self) -> StepInterpolant:
        """Interpolant of the last accepted step (valid on ``[t_old, t]``)."""
        self._settle()
        if self._last is None:
            raise IntegrationError("no accepted step to interpolate since construction or the last reset()")
        t_old, t_new, h, which = self._last
        stepper = self._stepper
        buf = self._bufs[which]
        if stepper.dense_stages and not self._last_extra:
            self._nfev += stepper.dense_extra_stages(self._fun, t_old, h, which)
            extra = buf[1 + stepper.stages :]
            if not np.all(np.isfinite(extra)):
                raise IntegrationError(
                    f"non-finite derivative in a dense-output stage of the step from t={t_old!r} with h={h!r}"
                )
            self._last_extra = True
            end = self._tableau.dense_end_stage
            if end is not None and end >= stepper.stages and not self._f_valid:
                self._bufs[self._which][1] = buf[end + 1]
                self._f_valid = True
        return StepInterpolant(t_old, t_new, buf[0].copy(), stepper.dense_coefficients(h, which))

    def __repr__(self) -> str:
        mode = "adaptive" if self._adaptive else "fixed-step"
        return f"<Integrator {self._tableau.name} ({mode}) at t={self._t!r}, n={self._n}>"
