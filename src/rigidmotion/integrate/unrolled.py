"""Fixed steps of an explicit Runge-Kutta method on Python floats, in code generated from its tableau.

For a small state the generic stepper's NumPy rows cost more than the arithmetic
(a NumPy call is ~0.5 us whatever its length: five dot products, four row stores
and the conversions of an RK4 step take about a fifth of a 6-DoF body's step).
:func:`float_step` writes, once per tableau and state size, a Python function that
takes one step with every stage value a float local and every stage sum written
out, the coefficients taken from the tableau (zeros left out, each distinct
``h * a_ij`` computed once): the only calls in a step are those of the right-hand
side. The :class:`~rigidmotion.integrate.Integrator` uses it for fixed steps of a
method without an error estimate when it is given the right-hand side on floats
(its ``float_fun``; see :class:`FloatSteps`), and its NumPy stepper otherwise.

The arithmetic is the generic stepper's (:class:`~rigidmotion.integrate.stepper.RKStepper`):
stage arguments ``y + sum_j (h a_ij) k_j`` and ``y_new = y + sum_j (h b_j) k_j``
with the same products, summed left to right, as the compiled engine's stage sum
(:func:`~rigidmotion.compiled._template.combine_rows`), where NumPy's dot product may
sum in another order or fuse a multiply and an add; so the two agree to rounding
(``tests/integrate/test_unrolled.py`` derives the bound). Stages of equal weight are
not added before their product (``(h/6) (k1 + k4)`` for RK4 would save two operations
a component): that is another rounding than the compiled engine's, whose trajectories
then part from this path's beyond the published data's resolution (F-16 case 13.4).

>>> from rigidmotion.integrate import get_tableau
>>> step = float_step(get_tableau("RK4"), 1)
>>> y_new, stages, total = step(lambda t, y: (-y[0],), 0.0, 0.1, [1.0], None)
>>> round(y_new[0], 10), len(stages)  # exp(-0.1) = 0.9048374180...
(0.9048375, 4)
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from ..errors import CallbackError
from . import _limits
from .control import Status, clip_step
from .tableau import ButcherTableau

__all__ = ["MAX_FLOAT_SIZE", "FloatPath", "FloatSteps", "StepInfo", "float_step", "float_step_source"]

_new = tuple.__new__
_NAN = math.nan

#: Largest state the float path takes. Measured (RK4 on ``y' = -y``, the right-hand side a list
#: comprehension on floats against ``-y`` on the array; 2 cores under load ~12): a float step
#: costs ~0.8 us per component, a NumPy step ~20-24 us whatever the size up to 64 components
#: (7 against 21 us at 4 components, 12 against 24 at 13, 27 against 24 at 32, 50 against 23
#: at 64), so the two cross near 32 components. A right-hand side costing the same on both
#: paths (the bodies') moves the crossing up, never down.
MAX_FLOAT_SIZE = 32


def float_step_source(tableau: ButcherTableau, n: int) -> str:
    """Python source of ``step(fun, t, h, y, f) -> (y_new, stages, total)`` for ``tableau`` and size ``n``.

    ``y`` is a sequence of ``n`` floats, ``f`` the first stage ``fun(t, y)`` if known
    (else ``None``: it is evaluated). ``fun(t, y)`` receives a tuple of ``n`` floats and
    returns ``n`` floats. ``y_new`` is a new list, ``stages`` the tuple of the ``s``
    values ``fun`` returned (the first one ``f`` if given), ``total`` the sum of
    ``y_new`` and of every stage whose weight is zero: non-finite iff one of them is
    (or the sum overflows), and a stage with a non-zero weight that is not finite
    makes ``y_new`` non-finite. For an FSAL tableau ``y_new`` is the last stage's
    argument, so its last stage is ``fun(t + h, y_new)``.
    """
    a, b, c = tableau.a.tolist(), tableau.b.tolist(), tableau.c.tolist()
    s = tableau.stages
    lines = ["def step(fun, t, h, y, f):", "    " + _names("y", n) + " = y"]
    products: dict[float, str] = {}

    def times_h(value: float) -> str:  # the local holding h * value, one per distinct value
        if value == 1.0:
            return "h"
        if value not in products:
            products[value] = f"p{len(products)}"
            lines.append(f"    {products[value]} = h * {value!r}")
        return products[value]

    def combination(row: list[float]) -> list[str]:  # y + sum_j (h row_j) k_j, component by component
        terms = [(times_h(weight), j) for j, weight in enumerate(row) if weight != 0.0]
        return [f"y{i}" + "".join(f" + {p} * k{j}_{i}" for p, j in terms) for i in range(n)]

    lines.append(f"    r0 = fun(t, ({_names('y', n)})) if f is None else f")
    lines.append(f"    {_names('k0_', n)} = r0")
    for i in range(1, s):
        argument = ", ".join(combination(a[i][:i]))
        node = "t" if c[i] == 0.0 else f"t + {c[i]!r} * h"
        if tableau.fsal and i == s - 1:
            lines.append(f"    new = [{argument}]")
            lines.append(f"    r{i} = fun({node}, tuple(new))")
        else:
            lines.append(f"    r{i} = fun({node}, ({argument},))")
        lines.append(f"    {_names(f'k{i}_', n)} = r{i}")  # also checks the length of every stage
    if not tableau.fsal:
        lines.append(f"    new = [{', '.join(combination(b))}]")
    # The stages are returned as tuples: the tuple fun returned (immutable), else a tuple of the
    # unpacked locals, not the object fun returned: a fun that fills and returns one list of its own
    # would otherwise leave every stored stage (dense output, the FSAL derivative) holding its last
    # call's values.
    stage_tuples = [f"(r{i} if type(r{i}) is tuple else ({_names(f'k{i}_', n)}))" for i in range(s)]
    unweighted = [i for i in range(s) if b[i] == 0.0]
    total = "sum(new)" + "".join(f" + sum(({_names(f'k{i}_', n)}))" for i in unweighted)
    lines.append(f"    return new, ({', '.join(stage_tuples)},), {total}")
    return "\n".join(lines) + "\n"


def _names(prefix: str, n: int) -> str:
    """``"p0, p1, ..., "``: a target list that unpacks exactly ``n`` values (also for ``n = 1``)."""
    return "".join(f"{prefix}{i}, " for i in range(n)).rstrip()


@functools.lru_cache(maxsize=64)
def float_step(tableau: ButcherTableau, n: int) -> Callable[..., tuple[list[float], tuple[Any, ...], float]]:
    """The function :func:`float_step_source` writes, compiled once per ``(tableau, n)``."""
    namespace: dict[str, Any] = {}
    exec(compile(float_step_source(tableau, n), f"<float step {tableau.name}, n={n}>", "exec"), namespace)
    return namespace["step"]


class FloatSteps:
    """The state of an Integrator's float path: the right-hand side on floats, the state as floats.

    While :attr:`y` is not ``None`` the floats are the integrator's current state and
    its NumPy rows are stale; :meth:`~rigidmotion.integrate.Integrator` writes them back
    (with the last step's stages, for dense output) before anything reads the rows.

    Attributes
    ----------
    fun : callable
        ``fun(t, y)`` on a tuple of floats, returning ``n`` floats.
    y : list of float or None
        The current state, or ``None`` when the NumPy rows hold it.
    f : sequence of float or None
        The derivative at ``y`` if known (FSAL, or loaded from the rows).
    last : tuple or None
        ``(y_old, stages, t_old, t_new, h)`` of the last float step, for dense output.
    checked : bool
        Whether ``fun``'s values have been checked to be floats (once).
    """

    __slots__ = ("checked", "evaluations", "f", "fsal", "fun", "last", "n", "scratch", "step", "tableau", "y")

    def __init__(self, fun: Callable[[float, tuple[float, ...]], Any], tableau: ButcherTableau,
                 n: int) -> None:  # fmt: skip
        self.fun = fun
        self.tableau = tableau
        self.n = n
        self.step = float_step(tableau, n)
        self.fsal = tableau.fsal
        self.evaluations = tableau.stages
        self.scratch = [0.0] * n  # the derivative row a begin_step hook sees while f is unknown
        self.y: list[float] | None = None
        self.f: Any = None
        self.last: tuple[Any, ...] | None = None
        self.checked = False

    def __getstate__(self) -> dict[str, Any]:
        """Everything but the generated function (not picklable; rebuilt from the tableau)."""
        return {name: getattr(self, name) for name in self.__slots__ if name != "step"}

    def __setstate__(self, state: dict[str, Any]) -> None:
        for name, value in state.items():
            setattr(self, name, value)
        self.step = float_step(self.tableau, self.n)

    def clear(self) -> None:
        """Forget the float state (the NumPy rows hold the state again)."""
        self.y = self.f = self.last = None

    def check_values(self, stages: tuple[Any, ...], t: float, h: float) -> None:
        """Raise CallbackError unless every stage value is a Python float (or int); done once."""
        for stage, values in enumerate(stages):
            for value in values:
                if type(value) is not float and type(value) is not int:
                    raise CallbackError(
                        f"in the step from t={t!r} with h={h!r}, float_fun(t, y) returned {values!r} at "
                        f"stage {stage + 1}: it must return {self.n} Python floats, got a "
                        f"{type(value).__name__}"
                    )
        self.checked = True

    def return_error(self, exc: Exception, t: float, h: float) -> CallbackError | None:
        """A CallbackError if ``exc`` came from the generated step itself (a value of the wrong length
        or type), else None (an error raised inside ``fun`` is left to propagate unchanged)."""
        tb = exc.__traceback__
        while tb is not None and tb.tb_next is not None:
            tb = tb.tb_next
        if tb is None or tb.tb_frame.f_code is not self.step.__code__:
            return None
        return CallbackError(
            f"in the step from t={t!r} with h={h!r}, float_fun(t, y) returned a value that is not {self.n} "
            f"real numbers ({exc})"
        )


class StepInfo(NamedTuple):
    """What one call of :meth:`Integrator.advance` did: a ``StepResult`` without the state."""

    t_old: float  #: time at the start of the step
    t: float  #: time at the end of the step
    h: float  #: step taken (signed)
    error_norm: float  #: normalized error of the accepted step; NaN without an estimate
    h_next: float  #: suggested next step (signed)
    n_rejected: int  #: attempts discarded during this call


class FloatPath:
    """The :class:`~rigidmotion.integrate.Integrator`'s float path (a mixin: its methods on floats).

    :meth:`advance` on floats is the Integrator's fixed step (``_step_fixed``) with the stages
    computed by the generated step on the :class:`FloatSteps` state: the same checks
    (``h`` and ``t_bound``, the ``begin_step`` hook, ``max_steps``, clipping at the bound
    and a step that does not advance, the callback's values, non-finite stages named by
    stage and component) and the same counters. :meth:`_settle` writes the float state
    back to the NumPy rows, which the Integrator does before anything reads them.
    """

    __slots__ = ()

    def advance(self, h: float | None = None, t_bound: float | None = None) -> StepInfo:
        """:meth:`step` without the new state (a :class:`StepInfo`): on the float path, no array."""
        floats = self._floats
        if floats is None:
            t_old, t, h, _, error, h_next, rejected = self.step(h, t_bound)
            return _new(StepInfo, (t_old, t, h, error, h_next, rejected))
        # a fixed step on floats: Integrator._step_fixed with the generated step (see ``float_fun``)
        if t_bound is not None or type(h) is not float or h == 0.0 or h - h != 0.0:  # else a finite float h
            h, t_bound, _ = self._direction_and_h(h, t_bound)
        y = floats.y
        if y is None:  # the rows hold the state (after construction, reset or dense output): take it
            buf = self._bufs[self._which]
            y = floats.y = buf[0].tolist()
            floats.f = buf[1].tolist() if self._f_valid else None
        f = floats.f
        begin = self._begin  # slots holding functions are called from locals (no method lookup)
        if begin is not None and begin(y, floats.scratch if f is None else f, f is not None):
            floats.last = self._last = None
        if self._n_accepted >= self._max_steps:
            raise _limits.max_steps_error(self, h)
        t = self._t
        self._h_next = h
        if t_bound is None:  # clip_step(t, h, +-inf): never clipped
            t_new = t + h
        else:
            h, t_new = clip_step(t, h, t_bound)
        if t_new == t:
            self._settle()
            raise _limits.step_failure(self, Status.STALLED, t, h, h, math.nan, self._which, None)
        try:
            step = floats.step
            y_new, stages, total = step(floats.fun, t, h, y, f)
        except (TypeError, ValueError) as exc:
            error = floats.return_error(exc, t, h)
            if error is not None:
                raise error from exc
            raise
        self._nfev += floats.evaluations if f is None else floats.evaluations - 1
        if not floats.checked or type(total) is not float:  # a later complex or NumPy value: not a float sum
            floats.check_values(stages, t, h)
        if total - total != 0.0:  # inf or nan: name the stage and components (else an overflowing sum)
            buf = self._bufs[self._which]
            buf[0] = y
            buf[1 : 1 + len(stages)] = stages
            self._check_finite(t, h, self._which, np.array(y_new, dtype=np.float64))
        floats.last = (y, stages, t, t_new, h)
        floats.y = y_new
        floats.f = list(stages[-1]) if floats.fsal else None  # a list, as begin_step is documented to get
        self._t = t_new
        self._n_accepted += 1
        return _new(StepInfo, (t, t_new, h, _NAN, self._h_next, 0))

    def _settle(self) -> None:
        """Write the float path's state back to the NumPy rows: the current state and derivative in the
        current buffer, the last float step's start and stages in the other one (for dense output)."""
        floats = self._floats
        if floats is None or floats.y is None:
            return
        which = self._which
        if floats.last is not None:
            y_old, stages, t_old, t_new, h = floats.last
            old = self._bufs[1 - which]
            old[0] = y_old
            old[1 : 1 + len(stages)] = stages
            self._last = (t_old, t_new, h, 1 - which)
            self._last_extra = False
        buf = self._bufs[which]
        buf[0] = floats.y
        self._f_valid = floats.f is not None
        if self._f_valid:
            buf[1] = floats.f
        floats.clear()

