"""The step-control core: the one definition of every step-control rule.

Plain functions of floats and flat float64 arrays, written so that the NumPy path
(:class:`~rigidmotion.integrate.Integrator`) calls them as they are and the compiled
engine (:mod:`rigidmotion.compiled`) jits the very same source through numba's
``register_jitable``. Nothing here knows about objects, callbacks or the state's
meaning; the callers evaluate the right-hand side between the calls.

What lives here, and nowhere else:

- :class:`StepConfig`, the step-control settings of one run (a ``NamedTuple``,
  which numba passes by value), and :func:`make_config`, its validation;
- :func:`error_norm`: the weighted norm of the local error estimate (RMS or max;
  DOP853's combination of its fifth- and third-order estimates);
- :func:`accept_factor`, :func:`reject_factor`: the controller's step factors
  (Soderlind's filter, :func:`~rigidmotion.integrate.controllers.filter_factor`);
- :func:`next_step`, :func:`retry_step`: the rules for the step after an accepted
  attempt and the retry after a rejected one (limits, underflow, no growth right
  after a rejection, keeping the unclipped proposal after a step clipped at a bound);
- :func:`clip_step`: landing exactly on a bound, and refusing a step that does not
  advance time;
- :func:`first_step_trial`, :func:`first_step`: Hairer, Norsett & Wanner's automatic
  initial step, split around its one derivative evaluation;
- :func:`dense_coefficients`, :func:`dense_value`: the dense-output polynomial of a
  step from its stages;
- :func:`brent_start`, :func:`brent_next`, :func:`brent_update`: Brent's root finder
  (SciPy's ``brentq`` iterates) in reverse communication, for locating events on the
  dense output without a callback.

:class:`Status` numbers the ways a step or a run ends; the compiled engine returns
them and the NumPy path turns them into exceptions with their messages.

>>> import numpy as np
>>> config = make_config(2, rtol=1e-3, atol=1e-6)
>>> err = error_norm(np.array([1e-3, 0.0]), np.array([1.0, 1.0]), np.array([1.0, 1.0]), config)
>>> round(err, 6)
0.7064
>>> clip_step(0.0, 0.3, 0.25)
(0.25, 0.25)
"""

from __future__ import annotations

import math
from enum import IntEnum
from typing import Any, NamedTuple

import numpy as np

from ..errors import InvalidTypeError, InvalidValueError, UnknownNameError
from . import _options
from .controllers import ConstantController, Controller, IController, filter_factor

__all__ = [
    "NORM_MAX",
    "NORM_RMS",
    "Status",
    "StepConfig",
    "accept_factor",
    "brent_next",
    "brent_start",
    "brent_update",
    "clip_step",
    "dense_coefficients",
    "dense_value",
    "error_norm",
    "error_scale",
    "first_step",
    "first_step_trial",
    "make_config",
    "next_step",
    "reject_factor",
    "retry_step",
    "retry_step_by",
    "stability_boundary",
    "stiffness_estimate",
    "weighted_norm",
]

#: ``StepConfig.norm`` codes.
NORM_RMS = 0
NORM_MAX = 1
_NORM_CODES = {"rms": NORM_RMS, "max": NORM_MAX}

_EPS = float(np.finfo(np.float64).eps)
# Weight of DOP853's third-order estimate in its combined error (Hairer's DOP853).
_LOW_WEIGHT = 0.01


class Status(IntEnum):
    """How a step or a run ended (the compiled engine returns these codes)."""

    OK = 0  #: the step was accepted / the run reached its end time
    EVENT = 1  #: a terminal event stopped the run
    MAX_STEPS = 2  #: the run reached its ``max_steps`` limit
    MIN_STEP = 3  #: the tolerance cannot be met at ``min_step``
    UNDERFLOW = 4  #: the step the tolerance needs is below what ``t`` can resolve
    NON_FINITE = 5  #: a stage or the new state is not finite (fixed step)
    STALLED = 6  #: ``t + h == t``: the step would not advance time
    MODEL_FAULT = 7  #: the compiled model reported a fault (e.g. outside a table's range)
    STIFF = 8  #: the step is held at the stability limit far below the span (:func:`stiffness_estimate`)


class StepConfig(NamedTuple):
    """Step-control settings of one run (immutable; build with :func:`make_config`).

    ``rtol``/``atol`` are per-component arrays of shape ``(n,)``; ``error_order`` is
    the order ``q`` of the error estimate (the controller exponent is ``1/(q+1)``);
    ``beta1 .. reject_max`` are the controller's (see
    :class:`~rigidmotion.integrate.controllers.Controller`; a
    :class:`~rigidmotion.integrate.controllers.ConstantController` maps to
    ``beta = 0`` with factors fixed at 1 and ``reject_max`` its ``reject_factor``).
    """

    rtol: np.ndarray
    atol: np.ndarray
    norm: int
    error_order: float
    min_step: float
    max_step: float
    beta1: float
    beta2: float
    beta3: float
    safety: float
    min_factor: float
    max_factor: float
    reject_max: float


def _tolerance(value: Any, name: str, n: int, positive: bool) -> np.ndarray:
    """``value`` checked by the one tolerance rule (:func:`._options.tolerance`), as ``(n,)`` floats."""
    checked = _options.tolerance(value, name, n, positive)
    array = np.full(n, checked) if isinstance(checked, float) else np.array(checked)
    if positive and np.any(array < np.finfo(np.float64).tiny):
        raise InvalidValueError(
            f"{name} must be at least {np.finfo(np.float64).tiny:.3g} (a subnormal tolerance makes the "
            f"error norm overflow), got {value!r}"
        )
    array.setflags(write=False)
    return array


def make_config(n: int, rtol: Any = 1e-6, atol: Any = 1e-9, *, norm: str = "rms", error_order: float = 4.0,
                min_step: float = 0.0, max_step: float = math.inf, controller: Any = None,
                adaptive: bool = True) -> StepConfig:  # fmt: skip
    """A validated :class:`StepConfig` for ``n`` components.

    ``controller`` is a :class:`~rigidmotion.integrate.controllers.Controller` or a
    :class:`~rigidmotion.integrate.controllers.ConstantController` (default: the
    elementary controller for adaptive runs, a constant one otherwise).

    >>> make_config(3, rtol=1e-8).rtol.tolist()
    [1e-08, 1e-08, 1e-08]
    >>> make_config(3, rtol=float("nan"))
    Traceback (most recent call last):
    ...
    rigidmotion.errors.NonFiniteError: rtol must be finite, got nan
    """
    if norm not in _NORM_CODES:
        raise UnknownNameError(f"unknown error norm {norm!r}; valid names are {', '.join(_NORM_CODES)}")
    low, high = _options.step_limits(min_step, max_step)
    if controller is None:
        controller = IController() if adaptive else ConstantController()
    if isinstance(controller, ConstantController):
        betas = (0.0, 0.0, 0.0, 1.0, 1.0, 1.0, controller.reject_factor)
    elif isinstance(controller, Controller):
        c = controller
        betas = (c.beta1, c.beta2, c.beta3, c.safety, c.min_factor, c.max_factor, c.reject_max)
    else:
        raise InvalidTypeError(
            f"controller must be a rigidmotion Controller or ConstantController here, got {controller!r}"
        )
    return StepConfig(_tolerance(rtol, "rtol", n, False), _tolerance(atol, "atol", n, True),
                      _NORM_CODES[norm], float(error_order), low, high, *betas)  # fmt: skip


# -- error norm ----------------------------------------------------------------------------


def error_scale(y_old: np.ndarray, y_new: np.ndarray, config: StepConfig) -> np.ndarray:
    """Tolerance scale ``atol + rtol * max(|y_old|, |y_new|)`` per component (see :mod:`.norms`)."""
    return config.atol + config.rtol * np.maximum(np.abs(y_old), np.abs(y_new))


def weighted_norm(error: np.ndarray, scale: np.ndarray, norm: int) -> float:
    """RMS (``norm == NORM_RMS``) or maximum of ``error / scale``."""
    w = error / scale
    if norm == NORM_MAX:
        return float(np.max(np.abs(w)))
    return math.sqrt(float(np.dot(w, w)) / w.size)


def error_norm(error: np.ndarray, y_old: np.ndarray, y_new: np.ndarray, config: StepConfig,
               error_low: np.ndarray | None = None) -> float:  # fmt: skip
    """Normalized error of a step (accept when <= 1).

    ``error`` is the local error estimate ``h sum(b_error_i k_i)``. With ``error_low``
    (DOP853's third-order estimate ``h sum(b_error_low_i k_i)``) the two combine as
    ``e5^2 / sqrt(e5^2 + 0.01 e3^2)`` (Hairer's DOP853, also SciPy's), which keeps the
    eighth-order step safe where the fifth-order estimate alone is unreliable.
    A norm that overflows is ``inf`` (the caller rejects and shrinks).
    """
    scale = error_scale(y_old, y_new, config)
    err = weighted_norm(error, scale, config.norm)
    if error_low is not None:
        err_low = weighted_norm(error_low, scale, config.norm)
        denominator = err * err + _LOW_WEIGHT * err_low * err_low
        err = err * err / math.sqrt(denominator) if denominator > 0.0 else 0.0
    return err if math.isfinite(err) else math.inf


# -- step factors and the rules around them -----------------------------------------------


def accept_factor(err: float, err1: float, err2: float, config: StepConfig) -> float:
    """Factor for the step after an accepted one; ``err1``, ``err2`` the previous accepted errors."""
    return filter_factor(err, err1, err2, config.beta1, config.beta2, config.beta3, config.error_order + 1.0,
                         config.safety, config.min_factor, config.max_factor)  # fmt: skip


def reject_factor(err: float, config: StepConfig) -> float:
    """Factor for retrying a rejected step (elementary, at most ``reject_max``)."""
    return filter_factor(err, 1.0, 1.0, 1.0, 0.0, 0.0, config.error_order + 1.0, config.safety,
                         config.min_factor, config.reject_max)  # fmt: skip


def next_step(h: float, h_try: float, factor: float, rejected: int, config: StepConfig) -> float:
    """The signed step to try after an accepted attempt of ``h_try`` (proposed ``h``).

    After a rejection the step may not grow (Hairer, Norsett & Wanner, Sect. II.4);
    a step clipped at a bound (``h_try != h``) keeps the unclipped proposal ``h`` as
    a floor, so landing on an output time does not shrink the following steps.
    The result lies in ``[min_step, max_step]``.
    """
    if rejected:
        factor = min(factor, 1.0)
    h_abs = abs(h_try) * factor
    if h_try != h and not rejected:
        h_abs = max(h_abs, abs(h))
    return math.copysign(min(max(h_abs, config.min_step), config.max_step), h)


def retry_step(t: float, h_try: float, err: float, config: StepConfig) -> tuple[float, int]:
    """``(h_new, status)`` after the attempt ``h_try`` from ``t`` was rejected with error ``err``.

    ``status`` is :attr:`Status.OK`, :attr:`Status.MIN_STEP` (``h_try`` was already at
    ``min_step``) or :attr:`Status.UNDERFLOW` (the smaller step cannot be resolved
    at ``t``: below ``4 eps |t|``, or ``t + h_new == t``).
    """
    return retry_step_by(t, h_try, reject_factor(err, config), config)


def retry_step_by(t: float, h_try: float, factor: float, config: StepConfig) -> tuple[float, int]:
    """:func:`retry_step` with the step factor given (a user controller's ``reject()``)."""
    if abs(h_try) <= config.min_step:
        return h_try, Status.MIN_STEP
    h_new = h_try * factor
    if abs(h_new) < config.min_step:
        h_new = math.copysign(config.min_step, h_try)
    if abs(h_new) <= 4.0 * _EPS * abs(t) or t + h_new == t:
        return h_new, Status.UNDERFLOW
    return h_new, Status.OK


def clip_step(t: float, h: float, t_bound: float) -> tuple[float, float]:
    """``(h_try, t_new)``: the step ``h`` from ``t``, cut to land exactly on ``t_bound``.

    ``t_bound`` is ``+inf`` or ``-inf`` when there is no bound. The caller must refuse
    the step when ``t_new == t`` (:attr:`Status.STALLED`): it would not advance time.
    """
    t_new = t + h
    if (t_new - t_bound) * h >= 0.0:
        return t_bound - t, t_bound
    return h, t_new


# -- initial step (Hairer, Norsett & Wanner, Solving ODEs I, Sect. II.4) -------------------


def first_step_trial(y0: np.ndarray, f0: np.ndarray, config: StepConfig, max_step: float) -> float:
    """The explicit Euler trial step ``h0``; the caller evaluates ``f1 = f(t0 + h0, y0 + h0 f0)``.

    ``max_step`` is the smaller of the configured limit and the span to integrate.
    """
    scale = config.atol + np.abs(y0) * config.rtol
    d0 = weighted_norm(y0, scale, config.norm)
    d1 = weighted_norm(f0, scale, config.norm)
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    return min(h0, max_step)


def first_step(y0: np.ndarray, f0: np.ndarray, f1: np.ndarray, h0: float, config: StepConfig,
               max_step: float) -> float:  # fmt: skip
    """The initial step size (positive) from the trial ``h0`` and ``f1 = f(t0 + h0, y0 + h0 f0)``.

    The second derivative is estimated as ``|f1 - f0| / h0``; the step makes the
    leading error term ``0.01`` in the norm, at most ``100 h0`` and ``max_step``, and
    never below ``min_step``.
    """
    scale = config.atol + np.abs(y0) * config.rtol
    d1 = weighted_norm(f0, scale, config.norm)
    d2 = weighted_norm(f1 - f0, scale, config.norm) / h0
    if not math.isfinite(d2):
        d2 = 0.0  # the first step reports a non-finite derivative with its context
    d12 = max(d1, d2)
    h1 = max(1e-6, h0 * 1e-3) if d12 <= 1e-15 else (0.01 / d12) ** (1.0 / (config.error_order + 1.0))
    return max(min(100.0 * h0, h1, max_step), config.min_step, 1e-300)


# -- dense output --------------------------------------------------------------------------


def dense_coefficients(p_transposed: np.ndarray, stages: np.ndarray, h: float) -> np.ndarray:
    """``h P^T K``: the monomial coefficients ``Q_1 .. Q_d`` (shape ``(d, n)``) of a step's interpolant.

    ``p_transposed`` is the tableau's ``dense_p.T`` (contiguous, shape ``(d, s + m)``),
    ``stages`` the stage derivatives ``k_1 .. k_{s+m}`` (shape ``(s + m, n)``).
    """
    return h * np.dot(p_transposed, stages)


def dense_value(y_old: np.ndarray, coefficients: np.ndarray, theta: float) -> np.ndarray:
    """``y_old + sum_j theta**j Q_j`` by Horner's rule, ``theta = (t - t_old) / h`` (a new array)."""
    degree = coefficients.shape[0]
    acc = coefficients[degree - 1] * theta
    for j in range(degree - 2, -1, -1):
        acc = (acc + coefficients[j]) * theta
    return acc + y_old


# -- stiffness ------------------------------------------------------------------------------


def stiffness_estimate(h: float, f_new: np.ndarray, f_low: np.ndarray, y_new: np.ndarray,
                       y_low: np.ndarray) -> float:  # fmt: skip
    """``|h| ||f(y_new) - f(y_low)|| / ||y_new - y_low||``: the step times the dominant eigenvalue.

    ``y_low = y_new - error`` is the embedded solution of the step, and ``f_new``,
    ``f_low`` the derivatives at both (at the same time). Along the error vector,
    which the step control keeps at the tolerance, the ratio estimates the
    Jacobian's dominant eigenvalue (Shampine 1977, "Stiffness and nonstiff
    differential equation solvers II: detecting stiffness with Runge-Kutta
    methods", ACM TOMS 3(1); Hairer & Wanner, *Solving ODEs II*, Sect. IV.2, whose
    DOPRI5 test uses two stages at the same node instead). A step limited by
    stability rather than accuracy has this product near the method's
    :func:`stability_boundary`; an accuracy-limited step has it well below 1.
    Returns 0 when the two solutions coincide.
    """
    dy = 0.0
    df = 0.0
    for i in range(y_new.shape[0]):
        a = y_new[i] - y_low[i]
        b = f_new[i] - f_low[i]
        dy += a * a
        df += b * b
    if dy <= 0.0:
        return 0.0
    return abs(h) * math.sqrt(df / dy)


def stability_boundary(a: np.ndarray, b: np.ndarray) -> float:
    """Where the explicit method's stability interval ends on the negative real axis.

    The largest ``x`` with ``|R(-s)| <= 1`` for every ``s`` in ``(0, x]``, where
    ``R(z) = 1 + sum_k z^k b^T A^(k-1) 1`` is the stability polynomial (Hairer &
    Wanner, *Solving ODEs II*, Sect. IV.2): 2 for Euler, 2.785 for RK4, 3.307 for
    Dormand-Prince 5(4). Called once per method, not per step.

    >>> round(stability_boundary(np.array([[0.0]]), np.array([1.0])), 6)
    2.0
    """
    stages = b.shape[0]
    coefficients = np.empty(stages + 1)
    coefficients[0] = 1.0
    v = np.ones(stages)
    for k in range(1, stages + 1):
        coefficients[k] = np.dot(b, v)
        v = np.dot(a, v)
    x = np.linspace(0.0, 4.0 * stages + 4.0, 20001)[1:]
    values = np.abs(np.polynomial.polynomial.polyval(-x, coefficients))
    bad = np.flatnonzero(values > 1.0 + 1e-12)
    if bad.size == 0:
        return float(x[-1])
    lo, hi = (float(x[bad[0] - 1]) if bad[0] else 0.0), float(x[bad[0]])
    for _ in range(60):  # bisection on the first crossing of |R| = 1
        mid = 0.5 * (lo + hi)
        if abs(np.polynomial.polynomial.polyval(-mid, coefficients)) > 1.0 + 1e-12:
            hi = mid
        else:
            lo = mid
    return lo


# -- root bracketing for events (Brent's method, reverse communication) -----------------------


def brent_start(lo: float, g_lo: float, hi: float, g_hi: float) -> tuple[float, ...]:
    """State of Brent's method on ``[lo, hi]`` with ``g_lo``, ``g_hi`` nonzero and of opposite signs.

    The caller loops: ``state, done = brent_next(state, xtol, rtol)``; if not done,
    evaluates ``g`` at ``state[2]`` and passes it to :func:`brent_update`. The iterates
    are those of SciPy's ``brentq`` (Brent 1973, as in ``scipy/optimize/Zeros/brentq.c``),
    so the located time does not depend on which engine runs.

    >>> state, g = brent_start(1.0, -1.0, 2.0, 2.0), lambda t: t * t - 2.0
    >>> for _ in range(100):
    ...     state, done = brent_next(state, 4.0 * _EPS * 2.0, 4.0 * _EPS)
    ...     if done:
    ...         break
    ...     state = brent_update(state, g(state[2]))
    >>> state[2]
    1.414213562373095
    """
    return (lo, g_lo, hi, g_hi, 0.0, 0.0, 0.0, 0.0)


def brent_next(state: tuple[float, ...], xtol: float, rtol: float) -> tuple[tuple[float, ...], bool]:
    """One iteration: ``(state, True)`` when ``state[2]`` is the root to ``xtol + rtol |x|``, else the
    state whose ``state[2]`` is the next point to evaluate (see :func:`brent_start`)."""
    xpre, fpre, xcur, fcur, xblk, fblk, spre, scur = state
    if fpre != 0.0 and fcur != 0.0 and (fpre < 0.0) != (fcur < 0.0):
        xblk, fblk = xpre, fpre
        spre = scur = xcur - xpre
    if abs(fblk) < abs(fcur):
        xpre, xcur, xblk = xcur, xblk, xcur
        fpre, fcur, fblk = fcur, fblk, fcur
    delta = 0.5 * (xtol + rtol * abs(xcur))
    sbis = 0.5 * (xblk - xcur)
    if fcur == 0.0 or abs(sbis) < delta:
        return (xpre, fpre, xcur, fcur, xblk, fblk, spre, scur), True
    if abs(spre) > delta and abs(fcur) < abs(fpre):
        if xpre == xblk:
            stry = -fcur * (xcur - xpre) / (fcur - fpre)  # secant
        else:
            dpre = (fpre - fcur) / (xpre - xcur)
            dblk = (fblk - fcur) / (xblk - xcur)
            stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))  # inverse quadratic
        if 2.0 * abs(stry) < min(abs(spre), 3.0 * abs(sbis) - delta):
            spre, scur = scur, stry
        else:
            spre = scur = sbis
    else:
        spre = scur = sbis
    xpre, fpre = xcur, fcur
    xcur += scur if abs(scur) > delta else (delta if sbis > 0.0 else -delta)
    return (xpre, fpre, xcur, fcur, xblk, fblk, spre, scur), False


def brent_update(state: tuple[float, ...], g: float) -> tuple[float, ...]:
    """The state with ``g(state[2])`` filled in."""
    return (state[0], state[1], state[2], g, state[4], state[5], state[6], state[7])
