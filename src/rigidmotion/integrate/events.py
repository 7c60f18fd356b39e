"""Event detection on dense output, reusable by any stepping loop.

An event is a function ``g(t, y) -> float`` whose zeros are wanted. As in SciPy,
it may carry two attributes:

``terminal``
    ``False`` (default) or ``True`` (stop at the first zero), or a positive integer
    ``k`` (stop at the ``k``-th zero in the allowed direction).
``direction``
    ``0`` (default) for any zero crossing, ``+1`` only for crossings from negative
    to positive, ``-1`` only for positive to negative.

After each accepted step, :meth:`EventDetector.check` compares the signs of ``g``
at the step ends. A crossing counts when ``g_old`` and ``g_new`` have opposite
signs, or ``g_new == 0`` and ``g_old != 0``: a zero exactly at the start of a step
belongs to the previous step (or, at the very start of the integration, is not an
event), so no event is reported twice. Each crossing is then located by Brent's
method on the step's interpolant (never by re-integrating), to a time tolerance of
a few ulps of ``t``. Events inside one step are reported in time order; a terminal
event cuts the step there, and later events in that step are dropped.

>>> import numpy as np
>>> from rigidmotion.integrate.dense import StepInterpolant
>>> def g(t, y):
...     return y[0] - 0.5
>>> detector = EventDetector([g], 0.0, np.array([0.0]))
>>> interp = StepInterpolant(0.0, 1.0, np.array([0.0]), np.array([[1.0]]))   # y = t
>>> [(o.index, o.t) for o in detector.check(1.0, np.array([1.0]), lambda: interp)]
[(0, 0.5)]
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import check_signature
from ..errors import EventError, InvalidTypeError, InvalidValueError

__all__ = ["EventDetector", "EventOccurrence", "EventSpec", "as_event_specs", "locate_event"]

_EPS = float(np.finfo(np.float64).eps)


@dataclass(frozen=True, slots=True)
class EventSpec:
    """A validated event: the function, its terminal count (0: never stops) and direction."""

    fun: Callable[[float, np.ndarray], float]
    terminal: int = 0
    direction: int = 0

    @classmethod
    def from_function(cls, fun: Any) -> EventSpec:
        """Read ``terminal`` and ``direction`` attributes of ``fun`` (SciPy style).

        >>> def hit(t, y): return y[0]
        >>> hit.terminal = True
        >>> EventSpec.from_function(hit).terminal
        1
        """
        if isinstance(fun, EventSpec):
            return fun
        if not callable(fun):
            raise InvalidTypeError(f"an event must be callable as g(t, y), got {fun!r}")
        check_signature(fun, "an event g", "t, y")
        terminal = getattr(fun, "terminal", False)
        if isinstance(terminal, bool) or (isinstance(terminal, int | np.integer) and terminal >= 0):
            count = int(terminal)
        else:
            raise InvalidValueError(f"event terminal must be a bool or a count >= 0, got {terminal!r}")
        direction = getattr(fun, "direction", 0)
        if direction not in (-1, 0, 1) or isinstance(direction, bool):
            raise InvalidValueError(f"event direction must be -1, 0 or 1, got {direction!r}")
        return cls(fun, count, int(direction))


def as_event_specs(events: Any) -> tuple[EventSpec, ...]:
    """Normalize ``None``, one event function or a sequence of them.

    >>> len(as_event_specs(None)), len(as_event_specs(lambda t, y: t))
    (0, 1)
    """
    if events is None:
        return ()
    if callable(events) or isinstance(events, EventSpec):
        events = [events]
    if not isinstance(events, list | tuple) and not hasattr(events, "__iter__"):
        raise InvalidTypeError(
            f"events must be an event function g(t, y) or a sequence of them, got {events!r}"
        )
    return tuple(EventSpec.from_function(e) for e in events)


@dataclass(frozen=True, slots=True)
class EventOccurrence:
    """One located event: which event, when, the state there, and whether it stops."""

    index: int
    t: float
    y: np.ndarray
    terminal: bool


def _evaluate(spec: EventSpec, index: int, t: float, y: np.ndarray) -> float:
    value = spec.fun(t, y)
    try:
        result = float(value)
    except (TypeError, ValueError) as exc:
        raise EventError(f"event {index} must return a real number, got {value!r} at t={t!r}") from exc
    if not math.isfinite(result):
        raise EventError(f"event {index} returned a non-finite value {result!r} at t={t!r}")
    return result


def locate_event(
    spec: EventSpec, index: int, interpolant: Callable, t_old: float, t_new: float, g_old: float, g_new: float
) -> float:
    """Time of the zero of ``g(t, interpolant(t))`` between ``t_old`` and ``t_new``.

    The bracket ``[g_old, g_new]`` must change sign (or ``g_new == 0``). Brent's method
    stops when the bracket is a few ulps of ``t`` wide.

    >>> spec = EventSpec(lambda t, y: y[0] ** 2 - 2.0)
    >>> locate_event(spec, 0, lambda t: np.array([t]), 1.0, 2.0, -1.0, 2.0)
    1.414213562373095
    """
    if g_new == 0.0:
        return t_new
    lo, hi = (t_old, t_new) if t_old < t_new else (t_new, t_old)
    g_lo, g_hi = (g_old, g_new) if t_old < t_new else (g_new, g_old)

    def g_of_t(t: float) -> float:
        if t == lo:
            return g_lo
        if t == hi:
            return g_hi
        return _evaluate(spec, index, t, interpolant(t))

    from scipy.optimize import brentq  # imported on first use: scipy.optimize takes ~0.5 s to import

    xtol = 4.0 * _EPS * max(abs(lo), abs(hi), 1e-300)
    return float(brentq(g_of_t, lo, hi, xtol=xtol, rtol=4.0 * _EPS, maxiter=200))


def _snapshot(y: Any) -> Any:
    """A copy of an array state (immutable state objects are returned as they are)."""
    return np.array(y, dtype=np.float64) if isinstance(y, np.ndarray) else y


def _crossing(direction: int, g_old: float, g_new: float) -> bool:
    if g_old == 0.0:
        return False
    up = g_old < 0.0 <= g_new
    down = g_old > 0.0 >= g_new
    return (up and direction >= 0) or (down and direction <= 0)


class EventDetector:
    """Tracks event signs along an integration and locates crossings in each step.

    Parameters
    ----------
    events : callable or sequence of callables or EventSpec
        The event functions (see the module docstring).
    t0 : float
        Start time.
    y0 : ndarray
        Start state.
    """

    __slots__ = ("_counts", "_g", "_specs", "_t_direction", "t")

    def __init__(self, events: Any, t0: float, y0: np.ndarray) -> None:
        self._specs = as_event_specs(events)
        self._counts = [0] * len(self._specs)
        self.reset(t0, y0)

    @property
    def specs(self) -> tuple[EventSpec, ...]:
        """The validated events."""
        return self._specs

    @property
    def counts(self) -> list[int]:
        """Number of crossings of each event so far."""
        return list(self._counts)

    def reset(self, t: float, y: np.ndarray, fired: Sequence[int] = ()) -> None:
        """Start tracking from ``(t, y)``; events in ``fired`` are treated as sitting on their zero
        there, so that restarting at an event does not report it again."""
        self.t = float(t)
        self._g = [_evaluate(spec, i, self.t, y) for i, spec in enumerate(self._specs)]
        for index in fired:
            self._g[index] = 0.0

    def check(
        self, t_new: float, y_new: np.ndarray, interpolant: Callable[[], Callable]
    ) -> list[EventOccurrence]:
        """Events in the step from the last time to ``t_new``, in time order.

        ``interpolant`` is called (at most once) to get the step's dense output only
        when some event changes sign. The last occurrence is terminal if an event's
        count is reached; the detector then stands at that event (call :meth:`reset`
        to continue from somewhere else).
        """
        t_old = self.t
        found = []
        g_values = []
        dense = None
        for index, spec in enumerate(self._specs):
            g_new = _evaluate(spec, index, t_new, y_new)
            g_values.append(g_new)
            if _crossing(spec.direction, self._g[index], g_new):
                if dense is None:
                    dense = interpolant()
                t_event = locate_event(spec, index, dense, t_old, t_new, self._g[index], g_new)
                found.append((abs(t_event - t_old), index, t_event))
        self._g = g_values
        self.t = float(t_new)
        found.sort()
        occurrences = []
        for _, index, t_event in found:
            self._counts[index] += 1
            spec = self._specs[index]
            terminal = spec.terminal > 0 and self._counts[index] >= spec.terminal
            y_event = _snapshot(y_new if t_event == t_new else dense(t_event))
            occurrences.append(EventOccurrence(index, t_event, y_event, terminal))
            if terminal:
                # Stand at the event: later crossings in this step never happened.
                self.reset(t_event, y_event, fired=[index])
                break
        return occurrences
