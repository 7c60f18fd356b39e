"""Which engine runs a :class:`~rigidmotion.simulation.Simulation`, and the compiled run itself.

There is one integration engine with two ways of running it (see ``docs/simulation.md``):

``"python"``
    The body's own callbacks, stepped by the NumPy :class:`~rigidmotion.integrate.Integrator`.
``"compiled"``
    The same model rebuilt from the library's blocks as a compiled twin
    (:func:`rigidmotion.compiled.twin.compile_plan`) and flown by the jitted loop of
    :mod:`rigidmotion.compiled`, which runs the same step-control core
    (:mod:`rigidmotion.integrate.control`) and the same formulas.
``"auto"`` (the default)
    The compiled engine when numba is installed and every part of the model has a
    compiled twin; otherwise the Python path, and :attr:`EngineChoice.reason` says why
    in one line.

Both return the same :class:`~rigidmotion.simulation.Trajectory`: columns, probes,
events and metadata (``metadata["engine"]`` says which ran).
"""

from __future__ import annotations

import contextlib
import importlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InvalidValueError, ModelFaultError, NotCompilable, RigidMotionError

__all__ = [
    "ENGINES",
    "EngineChoice",
    "check_engine",
    "choose_engine",
    "compiled_arguments",
    "compiled_events",
    "compiled_result",
    "compiled_unavailable",
    "load_engine",
    "run_compiled",
    "select_engine",
]

#: The engine names ``Simulation(engine=...)``, scenarios and ``--engine`` accept.
ENGINES = ("auto", "python", "compiled")


@dataclass(frozen=True)
class EngineChoice:
    """The engine that runs (``"compiled"`` or ``"python"``) and why, in one line."""

    engine: str
    reason: str

    def describe(self) -> str:
        """One line for a log or the CLI, e.g. ``"compiled (numba)"``."""
        return f"{self.engine} ({self.reason})"


def check_engine(engine: Any) -> str:
    """``engine`` if it is one of :data:`ENGINES`, else an error naming the valid ones.

    >>> check_engine("auto")
    'auto'
    """
    if not isinstance(engine, str) or engine not in ENGINES:
        raise InvalidValueError(f"engine must be one of {', '.join(ENGINES)}, got {engine!r}")
    return engine


def compiled_unavailable() -> str | None:
    """Why the compiled engine cannot run in this installation, or ``None`` when it can.

    It needs numba, and the package as files on disk: numba caches compiled code beside
    real source files, so a package imported from a zip archive runs on the Python path.
    Nothing of :mod:`rigidmotion.compiled` is imported to find out.
    """
    try:
        importlib.import_module("numba")
    except ImportError as exc:  # not installed, or installed and broken
        return f"numba is not available ({exc}): pip install 'rigidmotion[compiled]'"
    if not Path(__file__).is_file():
        return "rigidmotion is imported from an archive, where numba cannot cache compiled code"
    return None


def choose_engine(engine: str, build: Callable[[], Any]) -> tuple[EngineChoice, Any]:
    """``(choice, plan)``: the engine for a run and, for the compiled one, what ``build()`` returned.

    The one engine choice of the library (:func:`select_engine` for a
    :class:`~rigidmotion.simulation.Simulation`, :meth:`F16Flight.run
    <rigidmotion.verify.aircraft.F16Flight.run>` for the F-16): ``build`` makes what the
    compiled engine runs, or raises :class:`~rigidmotion.errors.NotCompilable` saying why
    it cannot; it is called only when numba can run. ``engine="compiled"`` raises that error
    (or a :class:`~rigidmotion.errors.RigidMotionError` without numba) where ``"auto"``
    falls back to the Python path, :attr:`EngineChoice.reason` saying why in one line.
    """
    if check_engine(engine) == "python":
        return EngineChoice("python", "engine='python' was asked for"), None
    missing = compiled_unavailable()
    if missing is not None:
        if engine == "compiled":
            raise RigidMotionError(f"engine='compiled' cannot run: {missing}")
        return EngineChoice("python", missing), None
    try:
        plan = build()
    except NotCompilable as exc:
        if engine == "compiled":
            raise
        return EngineChoice("python", f"not compilable: {exc}"), None
    return EngineChoice("compiled", "numba"), plan


def select_engine(engine: str, body: Any, events: Any, probes: Any) -> tuple[EngineChoice, Any]:
    """``(choice, plan)``: the engine for a run of ``body`` and, for the compiled one, its plan
    (:func:`~rigidmotion.compiled.twin.compile_plan`; the choice is :func:`choose_engine`'s)."""

    def build() -> Any:
        from ..compiled.twin import compile_plan

        _check_integrator(getattr(body, "integrator", None))
        return compile_plan(body, events=events, probes=probes)

    return choose_engine(engine, build)


def load_engine(plan: Any, simulation: Any) -> None:
    """Load (and on the first run ever, compile) the engine that runs ``simulation`` with ``plan``
    now rather than inside the run: the engine of the features the run needs (step control,
    events, output times), which the run then finds loaded.

    The command line calls it before starting its clock, so that the printed run time
    measures the run.
    """
    from ..compiled import engine_of_run, simulate_compiled

    # One fixed step of a millisecond: the first call of a cached engine in a process loads its
    # machine code (~0.4 s); the run then measures the integration alone. A fault of the model
    # in that millisecond is left for the run itself to report.
    with contextlib.suppress(RigidMotionError):  # a bad option is the run's to report
        arguments = compiled_arguments(simulation, plan)
        engine_of_run(plan.model, plan.state, plan.params, simulation.t_end, **arguments)  # says it compiles
        simulate_compiled(plan.model, plan.state, plan.params, plan.t0 + 1e-3, probes=plan.probes_function,
                          n_probes=len(plan.probe_names), six_dof=plan.six_dof, t0=plan.t0, method="RK4",
                          dt=1e-3, progress=False)  # fmt: skip


def _check_integrator(integrator: Any) -> None:
    """Raise NotCompilable for integrator options that only the Python path can honour."""
    from ..integrate.controllers import ConstantController, Controller

    if integrator is None:
        return  # compile_plan names the unknown body
    if not isinstance(integrator.controller, Controller | ConstantController):
        raise NotCompilable(
            f"the controller {integrator.controller!r} is a user object, which only the Python path can call"
        )
    if integrator.on_reject is not None:
        raise NotCompilable("on_reject is a Python callback, which the compiled engine cannot call")


def compiled_arguments(simulation: Any, plan: Any) -> dict[str, Any]:
    """The keyword arguments of :func:`~rigidmotion.compiled.simulate_compiled` (and of
    :func:`~rigidmotion.compiled.simulate_batch`) that run ``simulation`` with ``plan``,
    after ``model, state, params, t_end``: the body's method, tolerances, step limits and
    controller, the simulation's events, output times, probes and limits."""
    integrator = simulation.body.integrator
    config = integrator.config
    return {
        "probes": plan.probes_function, "n_probes": len(plan.probe_names), "events": plan.event_table,
        "output_times": simulation.output_times, "record_steps": simulation.record_steps,
        "six_dof": plan.six_dof, "t0": plan.t0, "method": integrator.tableau.name,
        "dt": _first_step(simulation, integrator), "rtol": np.asarray(config.rtol),
        "atol": np.asarray(config.atol), "norm": ("rms", "max")[config.norm], "min_step": config.min_step,
        "max_step": config.max_step, "controller": integrator.controller, "max_steps": simulation.max_steps,
        "progress": simulation.progress is not False,
    }  # fmt: skip


def run_compiled(simulation: Any, plan: Any, choice: EngineChoice) -> Any:
    """Run ``simulation`` on the compiled engine with ``plan``; the same result as the Python path.

    The body is left at the run's end state and time, as after a Python run.
    """
    from ..compiled import simulate_compiled

    arguments = compiled_arguments(simulation, plan)
    result = simulate_compiled(plan.model, plan.state, plan.params, simulation.t_end, **arguments)
    return compiled_result(simulation, plan, choice, result)


def compiled_result(simulation: Any, plan: Any, choice: EngineChoice, result: Any) -> Any:
    """The :class:`~rigidmotion.simulation.runner.SimulationResult` of a compiled run of ``simulation``.

    ``result`` is the :class:`~rigidmotion.compiled.CompiledResult` (from a single or a
    batch run); the trajectory has the Python path's columns, probes, events and
    metadata, and the body is left at the run's end state and time.
    """
    from .runner import SimulationResult
    from .trajectory import Trajectory

    found, reason = compiled_events(plan, result)
    body = simulation.body
    integrator = body.integrator
    states = result.states
    # The plan's first columns are the simulation's probes, in order (then those the events need).
    probes = {name: result.probes[:, k] for k, name in enumerate(simulation.probes)}
    metadata = {
        **simulation.metadata,
        "method": integrator.tableau.name,
        "adaptive": bool(integrator.adaptive),
        "termination": reason,
        "steps": int(result.n_accepted),
        "rejected_steps": int(result.n_rejected),
        "nfev": int(result.nfev),
        "events": found,
        "engine": choice.engine,
    }
    if plan.six_dof:
        trajectory = Trajectory(result.t, states[:, 0:3], states[:, 3:6], states[:, 6:10], states[:, 10:13],
                                probes=probes, metadata=metadata)  # fmt: skip
    else:
        trajectory = Trajectory(result.t, states[:, 0:3], states[:, 3:6], probes=probes, metadata=metadata)
    body.reset(trajectory.state_at(len(trajectory) - 1), float(result.t[-1]))
    return SimulationResult(trajectory, reason, int(result.n_accepted), int(result.nfev), found, "compiled",
                            choice.reason)  # fmt: skip


def compiled_events(plan: Any, result: Any) -> tuple[list[dict[str, Any]], str]:
    """``(events, reason)`` of a compiled run: the located events as a run records them
    (:func:`~rigidmotion.simulation.runner.event_record`) and why it stopped
    (``"end_time"`` or the terminal event's name).

    Raises :class:`~rigidmotion.errors.ModelFaultError` where a recorded probe is not
    finite: the compiled probes write NaN where the Python path raises (a probe outside
    an atmosphere or wind table whose policy is "raise"), a fault diagnosed as one.
    """
    from .runner import event_record

    if result.probes.size and not np.all(np.isfinite(result.probes)):
        raise ModelFaultError("a compiled probe is not finite at a recorded sample (outside a table whose "
                              "policy is raise?)")  # fmt: skip
    found = [event_record(plan.event_names[index], t, _rigid_state(state))
             for (index, t), state in zip(result.events, result.event_states, strict=True)]  # fmt: skip
    reason = "end_time"
    if result.reason == "event":  # the last event found is the terminal one
        reason = plan.event_names[result.events[-1][0]]
    return found, reason


def _first_step(simulation: Any, integrator: Any) -> float | None:
    """The step of a fixed-step run (or the first trial step of an adaptive one), as on the Python path."""
    h = simulation.dt if simulation.dt is not None else integrator.h_next
    return None if h is None else abs(h)


def _rigid_state(values: np.ndarray) -> Any:
    from ..states import RigidBodyState, RigidBodyState3DoF

    flat = [float(v) for v in values]
    return tuple.__new__(RigidBodyState if len(flat) == 13 else RigidBodyState3DoF, flat)
