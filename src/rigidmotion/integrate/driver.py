"""The one driver loop: steps to an end time, with output times, events and recording.

:func:`solve` (plain arrays) and :class:`rigidmotion.simulation.Simulation` (bodies,
state objects) are thin adapters of :func:`drive`. The loop does, after every
accepted step from ``t_old`` to ``t_new``:

1. events: :meth:`EventDetector.check` on the step (the dense output is built at
   most once per step, and only when something needs it); a terminal event cuts
   the step at the event, ``t_stop``;
2. output times inside ``(t_old, t_stop]`` (in the direction of integration), from
   the step's dense output, handed to the sink in one chunk;
3. the step end ``(t_stop, y_stop)`` to the sink (which decides whether to keep it);
4. progress, then the end test: a terminal event, or ``t_new == t_end``.

What a sample is (an array or a state object), how it is stored and what is
evaluated with it is the sink's business; the loop never looks inside.

>>> import numpy as np
>>> from rigidmotion.integrate import Integrator
>>> integ = Integrator(lambda t, y: -y, 0.0, [1.0], "RK45")
>>> class Ends:
...     def __init__(self): self.t = []
...     def outputs(self, times, dense, t_stop, y_stop): pass
...     def event(self, occurrence): pass
...     def step_end(self, t, y, dense, final): self.t.append(t)
>>> def advance(h, t_bound):
...     res = integ.step(h, t_bound)
...     return res.t, res.y
>>> sink = Ends()
>>> outcome = drive(Stepping(advance, integ.dense_output), DriveOptions(0.0, 1.0), sink)
>>> int(outcome.status), sink.t[-1], outcome.steps == len(sink.t)
(0, 1.0, True)
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple, Protocol

import numpy as np

from .control import Status
from .events import EventDetector, EventOccurrence

__all__ = ["DriveOptions", "DriveOutcome", "LazyDense", "Sink", "Stepping", "drive"]


class Stepping(NamedTuple):
    """How the loop moves the integration: ``advance(h, t_bound) -> (t_new, y_new)`` and
    ``dense() -> interpolant`` of the last step (callable on a time)."""

    advance: Callable[[float | None, float], tuple[float, Any]]
    dense: Callable[[], Callable[[Any], Any]]


class DriveOptions(NamedTuple):
    """What the loop is asked to do.

    ``step_size(k)`` gives the step to try for the ``k``-th step (1-based; ``None``:
    the integrator's own choice); ``output_times`` lie in the direction of
    integration, excluding the start time; ``progress(t_old, t_new)`` is called
    after every step the run continues from.
    """

    t0: float
    t_end: float
    step_size: Callable[[int], float | None] | None = None
    detector: EventDetector | None = None
    output_times: np.ndarray | None = None
    progress: Callable[[float, float], Any] | None = None


class DriveOutcome(NamedTuple):
    """How the loop ended: ``status`` (Status.OK at ``t_end``, Status.EVENT at a terminal
    event), where (``t``, ``y``), the steps taken and the terminal occurrence, if any."""

    status: int
    t: float
    y: Any
    steps: int
    stop: EventOccurrence | None


class Sink(Protocol):
    """Receives what the loop produces (see the module docstring)."""

    def outputs(self, times: np.ndarray, dense: LazyDense, t_stop: float, y_stop: Any) -> None:
        """Record the output ``times`` (inside the step, up to ``t_stop``) from ``dense``."""

    def event(self, occurrence: EventOccurrence) -> None:
        """Record a located event."""

    def step_end(self, t: float, y: Any, dense: LazyDense, final: bool) -> None:
        """The step ends (or was cut) at ``(t, y)``; ``final`` if the run ends there."""


class LazyDense:
    """The last step's interpolant, built on first use (it may cost evaluations)."""

    __slots__ = ("_build", "_interpolant")

    def __init__(self, build: Callable[[], Callable[[Any], Any]]) -> None:
        self._build = build
        self._interpolant: Any = None

    def get(self) -> Any:
        """The interpolant (built now if not yet)."""
        if self._interpolant is None:
            self._interpolant = self._build()
        return self._interpolant

    def __call__(self, t: Any) -> Any:
        return self.get()(t)


def _due(times: np.ndarray, start: int, t_old: float, t_stop: float) -> int:
    """Index past the output times in ``(t_old, t_stop]`` from ``start`` (times in the run's direction)."""
    index = start
    size = times.size
    if t_stop > t_old:
        while index < size and times[index] <= t_stop:
            index += 1
    else:
        while index < size and times[index] >= t_stop:
            index += 1
    return index


def drive(stepping: Stepping, options: DriveOptions, sink: Sink) -> DriveOutcome:
    """Step from ``options.t0`` (the current time) to ``options.t_end`` or a terminal event.

    See the module docstring for what happens after each step.

    Failures of a step (:class:`~rigidmotion.errors.IntegrationError` and its
    subclasses, including the step limits) propagate; the sink keeps what was
    recorded before.
    """
    t_end = options.t_end
    detector = options.detector
    step_size = options.step_size
    progress = options.progress
    times = options.output_times if options.output_times is not None else np.empty(0)
    index = 0
    steps = 0
    t_new = options.t0
    while True:
        steps += 1
        h = step_size(steps) if step_size is not None else None
        t_old = t_new
        t_new, y_new = stepping.advance(h, t_end)
        dense = LazyDense(stepping.dense)
        t_stop, y_stop, stop = t_new, y_new, None
        if detector is not None:
            for occurrence in detector.check(t_new, y_new, dense.get):
                sink.event(occurrence)
                if occurrence.terminal:
                    t_stop, y_stop, stop = occurrence.t, occurrence.y, occurrence
        if index < times.size:
            end = _due(times, index, t_old, t_stop)
            if end > index:
                sink.outputs(times[index:end], dense, t_stop, y_stop)
                index = end
        final = stop is not None or t_new == t_end
        sink.step_end(t_stop, y_stop, dense, final)
        if stop is not None:
            return DriveOutcome(Status.EVENT, t_stop, y_stop, steps, stop)
        if progress is not None:
            progress(t_old, t_new)
        if t_new == t_end:
            return DriveOutcome(Status.OK, t_new, y_new, steps, None)
