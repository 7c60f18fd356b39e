"""The simulation runner: a body from its start time to an end time or an event.

:class:`Simulation` steps a body (any of the three kinds), records the state at
every accepted step and/or at requested output times (from each step's dense
output), evaluates user probes at each recorded sample only (never on discarded
attempts), locates events on the dense output, and returns a
:class:`~rigidmotion.simulation.Trajectory`. The stepping loop is the library's one
driver loop (:func:`rigidmotion.integrate.driver.drive`, shared with
:func:`~rigidmotion.integrate.solve`); this module only turns its samples into
state objects, probe values and a trajectory.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import check_signature, finite_float
from ..errors import InvalidTypeError, InvalidValueError, ModelFaultError
from ..integrate.driver import DriveOptions, LazyDense, Stepping, drive
from ..integrate.events import EventDetector, EventOccurrence, EventSpec
from ..integrate.integrator import check_max_steps
from .engines import EngineChoice, check_engine, run_compiled, select_engine
from .events import Event
from .trajectory import Trajectory

__all__ = ["Simulation", "SimulationResult", "event_record"]


class _Recorder:
    """Samples of one run: times, states and probe values (a sink of the driver loop; private)."""

    def __init__(self, probes: Mapping[str, Callable[[float, Any], Any]], names: list[str],
                 keep_steps: bool) -> None:  # fmt: skip
        self.probes = probes
        self.names = names
        self.keep_steps = keep_steps
        self.times: list[float] = []
        self.states: list[Any] = []
        self.values: dict[str, list[Any]] = {}
        self.found: list[dict[str, Any]] = []

    def add(self, t: float, state: Any) -> None:
        self.times.append(t)
        self.states.append(state)
        for name, probe in self.probes.items():
            self.values.setdefault(name, []).append(_probe_value(name, probe, t, state))

    def outputs(self, times: np.ndarray, dense: LazyDense, t_stop: float, y_stop: Any) -> None:
        for t in times.tolist():
            self.add(t, dense(t))

    def event(self, occurrence: EventOccurrence) -> None:
        self.found.append(event_record(self.names[occurrence.index], occurrence.t, occurrence.y))

    def step_end(self, t: float, state: Any, dense: LazyDense, final: bool) -> None:
        if (self.keep_steps or final) and self.times[-1] != t:
            self.add(t, state)


def _probe_value(name: str, probe: Callable[[float, Any], Any], t: float, state: Any) -> Any:
    value = probe(t, state)
    if isinstance(value, int | float) and not isinstance(value, bool):
        return float(value)
    if isinstance(value, tuple) and len(value) == 3:
        return tuple(float(v) for v in value)
    raise InvalidTypeError(f"probe {name!r} must return a float or a 3-vector, got {value!r} at t={t!r}")


def event_record(name: str, t: float, state: Any) -> dict[str, Any]:
    """What a run records of a located event: its name, time, and the position and velocity there.

    >>> from rigidmotion import RigidBodyState3DoF, Vector
    >>> event_record("apogee", 2.0, RigidBodyState3DoF(Vector(1, 2, 3)))["position"]
    [1.0, 2.0, 3.0]
    """
    rigid = getattr(state, "rigid_body", state)
    return {"name": name, "time": float(t), "position": [float(v) for v in rigid.position],
            "velocity": [float(v) for v in rigid.velocity]}  # fmt: skip


@dataclass(frozen=True)
class SimulationResult:
    """Why a run stopped, with its counters (also stored in the trajectory's metadata).

    ``events`` lists the located events (:func:`event_record`), ``engine`` the engine
    that ran (``"python"`` or ``"compiled"``) and ``engine_reason`` why it was chosen.
    """

    trajectory: Trajectory
    reason: str
    steps: int
    nfev: int
    events: list[dict[str, Any]]
    engine: str = "python"
    engine_reason: str = ""


class Simulation:
    """Run a body until ``t_end`` or a terminal event.

    Parameters
    ----------
    body : RigidBody, RigidBody3DoF or StatefulRigidBody
        The body, at its start time and state.
    t_end : float
        End time, s (the run lands on it exactly unless an event stops it first).
    events : sequence of Event, optional
        Events to locate (:class:`GroundImpact`, :class:`Apogee`, :class:`Condition`
        or any :class:`Event`); terminal ones stop the run exactly at the event.
    probes : mapping of str to callable, optional
        ``probe(t, state) -> float or Vector``, recorded with every sample.
    output_times : array_like, optional
        Times at which to record states from the dense output.
    record_steps : bool
        Record every accepted step (default True; with ``output_times`` and
        ``record_steps=False`` only the requested times, plus start and end, are kept).
    dt : float, optional
        Step size: the fixed step for fixed-step methods, the first trial step for
        adaptive ones.
    max_steps : int
        Limit on the steps of this run (default 1,000,000, as scenarios use): the run
        stops with :class:`~rigidmotion.errors.MaxStepsError` naming ``t`` and the
        step, or earlier with :class:`~rigidmotion.errors.StiffnessError` when the
        problem appears stiff and cannot finish within it (see
        :class:`~rigidmotion.integrate.Integrator`).
    progress : bool, optional
        Show a progress bar (tqdm). Default: only when standard error is a terminal;
        the bar appears only for runs longer than a second.
    metadata : mapping, optional
        Extra JSON-serialisable entries for the trajectory's metadata.
    engine : {"auto", "python", "compiled"}
        ``"auto"`` (default): the compiled engine when numba is installed and the body
        and every event and probe have compiled twins (bodies built from the library's
        force models, mass models and environment; :class:`StandardProbe` probes;
        ground impact, apogee and :class:`Threshold` events), else the Python path.
        ``"python"`` or ``"compiled"`` choose one (``"compiled"`` raises
        :class:`~rigidmotion.errors.NotCompilable` naming what does not compile). Both
        give the same trajectory to round-off and the integration error; see
        :mod:`rigidmotion.simulation.engines`.

    Examples
    --------
    >>> from rigidmotion import RigidBody3DoF, RigidBodyState3DoF, Vector
    >>> from rigidmotion.simulation.events import GroundImpact
    >>> ball = RigidBody3DoF(RigidBodyState3DoF(velocity=Vector(10.0, 0.0, 20.0)),
    ...                      lambda t, s: Vector(0, 0, 0), 1.0, gravity=Vector(0, 0, -10.0))
    >>> trajectory = Simulation(ball, 100.0, events=[GroundImpact()]).run()
    >>> float(round(trajectory.t[-1], 12)), float(round(trajectory.position[-1, 0], 9))  # t = 2 vz / g
    (4.0, 40.0)
    """

    def __init__(
        self,
        body: Any,
        t_end: float,
        *,
        events: Iterable[Event] = (),
        probes: Mapping[str, Callable[[float, Any], Any]] | None = None,
        output_times: Any = None,
        record_steps: bool = True,
        dt: float | None = None,
        max_steps: int = 1_000_000,
        progress: bool | None = None,
        metadata: Mapping[str, Any] | None = None,
        engine: str = "auto",
    ) -> None:
        for name in ("step", "dense_output", "reset", "state", "time"):
            if not hasattr(body, name):
                raise InvalidTypeError(f"Simulation needs a rigidmotion body, got {body!r} (no {name!r})")
        self.body = body
        self.t_end = finite_float(t_end, "t_end")
        if self.t_end == body.time:
            raise InvalidValueError(f"t_end must differ from the body's start time {body.time!r}")
        if isinstance(events, Event) or callable(events) or not hasattr(events, "__iter__"):
            raise InvalidTypeError(f"events must be a sequence of Event objects (or g(t, state) callables), "
                                   f"got {events!r}")  # fmt: skip
        self.events = [_as_event(e) for e in events]
        self.probes = dict(probes or {})
        for name, probe in self.probes.items():
            check_signature(probe, f"probe {name!r}", "t, state")
        self.output_times = self._check_output_times(output_times)
        self.record_steps = bool(record_steps)
        self.dt = None if dt is None else finite_float(dt, "dt")
        self.max_steps = check_max_steps(max_steps)
        self.progress = progress
        self.metadata = dict(metadata or {})
        self.engine = check_engine(engine)
        self._choice: tuple[Any, tuple[EngineChoice, Any]] | None = None

    def _check_output_times(self, output_times: Any) -> np.ndarray:
        if output_times is None:
            return np.empty(0)
        times = np.asarray(output_times, dtype=np.float64).ravel()
        if not np.all(np.isfinite(times)):
            raise InvalidValueError("output_times must be finite")
        forward = self.t_end > self.body.time
        lo, hi = sorted((self.body.time, self.t_end))
        outside = times[(times < lo) | (times > hi)]
        if outside.size:
            raise InvalidValueError(f"output_times {outside[:5].tolist()} lie outside the run [{lo}, {hi}]")
        return np.sort(times) if forward else np.sort(times)[::-1]

    # ------------------------------------------------------------------ running
    def run(self) -> Trajectory:
        """Run and return the :class:`Trajectory` (see :meth:`run_detailed` for counters)."""
        return self.run_detailed().trajectory

    def choose_engine(self) -> tuple[EngineChoice, Any]:
        """``(choice, plan)``: the engine this run will use, why, and the compiled plan if any.

        The answer is kept while the engine setting and the body's time and state are
        unchanged, so asking before :meth:`run` costs nothing twice.
        """
        key = (self.engine, self.body.time, tuple(self.body.state) if self.engine != "python" else None)
        if self._choice is None or self._choice[0] != key:
            self._choice = (key, select_engine(self.engine, self.body, self.events, self.probes))
        return self._choice[1]

    def run_detailed(self) -> SimulationResult:
        """Run and return the trajectory with the reason the run stopped and its counters."""
        choice, plan = self.choose_engine()
        if plan is None:
            return self._run_python(choice)
        try:
            return run_compiled(self, plan, choice)
        except ModelFaultError as fault:
            # The compiled model reports only a fault code; the Python path's own error names
            # the table, the value and its range (and stops at the same place).
            self._run_python(EngineChoice("python", f"rerun to diagnose: {fault}"))
            raise ModelFaultError(
                f"{fault}, but the Python path ran through: the engines disagree here, which is a "
                "defect; please report it with the scenario"
            ) from fault

    def _run_python(self, choice: EngineChoice) -> SimulationResult:
        body = self.body
        t0 = body.time
        recorder = _Recorder(self.probes, [e.name for e in self.events], self.record_steps)
        recorder.add(t0, body.state)
        detector = EventDetector([_spec(e) for e in self.events], t0, body.state) if self.events else None
        integrator = body.integrator
        steps0, nfev0 = integrator.n_accepted, body.nfev
        integrator.max_steps = steps0 + self.max_steps  # this run's budget
        dt, adaptive = self.dt, integrator.adaptive

        def step_size(k: int) -> float | None:  # fixed methods take dt; adaptive ones only try it first
            return dt if k == 1 or not adaptive else None

        def advance(h: float | None, t_bound: float) -> tuple[float, Any]:
            body.step(h, t_bound=t_bound)
            return body.time, body.state

        bar = _progress_bar(self.progress, t0, self.t_end)
        progress = None if bar is None else (lambda t_old, t_new: bar.update(abs(t_new - t_old)))
        pending = self.output_times[self.output_times != t0]
        options = DriveOptions(t0, self.t_end, step_size, detector, pending, progress)
        try:
            outcome = drive(Stepping(advance, body.dense_output), options, recorder)
        finally:
            if bar is not None:
                bar.close()
        reason = "end_time"
        if outcome.stop is not None:
            body.reset(outcome.y, outcome.t)
            reason = self.events[outcome.stop.index].name
        steps = integrator.n_accepted - steps0
        metadata = {**self.metadata, **_run_metadata(body, reason, steps, recorder.found), "engine": "python"}
        trajectory = _trajectory(recorder, metadata, t0 > self.t_end)
        return SimulationResult(trajectory, reason, steps, body.nfev - nfev0, recorder.found, "python",
                                choice.reason)  # fmt: skip


def _as_event(event: Any) -> Event:
    if isinstance(event, Event):
        return event
    if callable(event):
        return Event(
            event, terminal=getattr(event, "terminal", False), direction=getattr(event, "direction", 0)
        )
    raise InvalidTypeError(f"events must be Event objects or callables g(t, state), got {event!r}")


def _spec(event: Event) -> EventSpec:
    check_signature(event.function, f"event {event.name!r}", "t, state")
    return EventSpec(event.function, terminal=event.terminal, direction=event.direction)


def _run_metadata(body: Any, reason: str, steps: int, found: list[dict[str, Any]]) -> dict[str, Any]:
    integrator = body.integrator
    return {
        "method": integrator.tableau.name,
        "adaptive": bool(integrator.adaptive),
        "termination": reason,
        "steps": steps,
        "rejected_steps": int(integrator.n_rejected),
        "nfev": int(body.nfev),
        "events": found,
    }


def _trajectory(recorder: _Recorder, metadata: dict[str, Any], backwards: bool) -> Trajectory:
    times, states, values = recorder.times, recorder.states, recorder.values
    order = sorted(range(len(times)), key=lambda i: (times[i], i))
    if backwards:
        order = sorted(range(len(times)), key=lambda i: (times[i], -i))
    probes = {name: [v[i] for i in order] for name, v in values.items()}
    return Trajectory.from_states([times[i] for i in order], [states[i] for i in order], probes=probes,
                                  metadata=metadata)  # fmt: skip


def _progress_bar(progress: bool | None, t0: float, t_end: float) -> Any:
    show = progress if progress is not None else sys.stderr.isatty()
    if not show:
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm(total=abs(t_end - t0), unit="s", delay=1.0, leave=False, desc="simulating",
                bar_format="{l_bar}{bar}| {n:.3g}/{total:.3g} s [{elapsed}<{remaining}]")  # fmt: skip
