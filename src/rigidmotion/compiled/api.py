"""Running the compiled engine: :func:`simulate_compiled` and :class:`CompiledResult`.

>>> from rigidmotion.compiled import GROUND_IMPACT, StandardModel, simulate_compiled, standard_model
>>> p = StandardModel(mass=1.0).vector()               # uniform gravity, no drag
>>> res = simulate_compiled(standard_model, [0, 0, 0, 30, 0, 40], p, 100.0, six_dof=False,
...                         method="RK4", dt=0.01, events=[GROUND_IMPACT], progress=False)
>>> res.reason, round(float(res.t[-1]), 9)  # lands at t = 2 vz / g
('event', 8.157729704)
"""

from __future__ import annotations

import inspect
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import IntegrationError, InvalidTypeError, InvalidValueError, ModelFaultError, StepSizeError
from ._loop import Features
from ._options import RunOptions, prepare
from .engine import STATUS, make_engine

__all__ = ["GROUND_IMPACT", "CompiledResult", "apogee", "engine_for", "engine_of_run", "simulate_compiled"]

#: Event row: the altitude ``z`` (state component 2) falls through 0, terminal.
GROUND_IMPACT = (1.0, 2.0, 0.0, -1.0, 1.0)


def apogee(terminal: int = 0) -> tuple[float, float, float, float, float]:
    """Event row: the vertical velocity ``vz`` (component 5) changes from up to down.

    >>> apogee(terminal=1)
    (1.0, 5.0, 0.0, -1.0, 1.0)
    """
    return (1.0, 5.0, 0.0, -1.0, float(terminal))


def engine_for(model: Any, six_dof: bool, probes: Any = None, progress: bool = True) -> Any:
    """The engine module of ``model`` with every feature (its jitted ``integrate``), built once a process."""
    return make_engine(model, bool(six_dof), probes, progress=progress)


def bound_arguments(function: Any, caller: str, *args: Any, **options: Any) -> dict[str, Any]:
    """``function``'s arguments (name -> value, its defaults filled in) for a call with ``args`` and
    ``options``: what ``caller``, which takes ``function``'s arguments, runs on (an
    :class:`~rigidmotion.errors.InvalidTypeError` naming both for arguments it does not take)."""
    try:
        bound = inspect.signature(function).bind(*args, **options)
    except TypeError as exc:
        raise InvalidTypeError(f"{caller} takes the arguments of {function.__name__}: {exc}") from None
    bound.apply_defaults()
    return dict(bound.arguments)


def engine_of_run(model: Any, state: Any, params: Any, t_end: float, **options: Any) -> Any:
    """The engine module that ``simulate_compiled(model, state, params, t_end, **options)`` runs on,
    loaded (and compiled, on the first run ever) without running it.

    It has the features that run needs (see :class:`~rigidmotion.compiled.Features`),
    and later runs in this process that need no more use it too.
    """
    arguments = bound_arguments(simulate_compiled, "engine_of_run", model, state, params, t_end, **options)
    model, state, probes, progress = (arguments.pop(k) for k in ("model", "state", "probes", "progress"))
    _parameters(arguments.pop("params"))
    checked = prepare(state, arguments.pop("t_end"), **arguments)
    return make_engine(model, bool(checked.state.shape[-1] == 13), probes, progress=progress,
                       needs=Features.of(checked.spec))  # fmt: skip


@dataclass(frozen=True)
class CompiledResult:
    """One compiled run.

    ``t`` (n,) and ``states`` (n, 13 or 6) the recorded samples, ``probes`` (n, n_probes)
    the probe values there; ``events`` the events found as ``(index, time)`` in time
    order, ``event_states`` (m, 13 or 6) the states there and ``event_probes``
    (m, n_probes); ``reason`` ``"t_end"`` or ``"event"`` (a terminal event, the last of
    ``events``); counters of accepted and rejected steps and derivative evaluations.
    """

    t: np.ndarray
    states: np.ndarray
    probes: np.ndarray
    events: list[tuple[int, float]]
    event_states: np.ndarray
    event_probes: np.ndarray
    reason: str
    n_accepted: int
    n_rejected: int
    nfev: int

    def trajectory(self, metadata: dict[str, Any] | None = None) -> Any:
        """The run as a :class:`~rigidmotion.simulation.Trajectory`."""
        from ..simulation import Trajectory

        s = self.states
        meta = {"reason": self.reason, **(metadata or {})}
        if s.shape[1] == 13:
            return Trajectory(self.t, s[:, 0:3], s[:, 3:6], s[:, 6:10], s[:, 10:13], metadata=meta)
        return Trajectory(self.t, s[:, 0:3], s[:, 3:6], metadata=meta)


def result_of(rows: np.ndarray, events: np.ndarray, info: np.ndarray, n_state: int) -> CompiledResult:
    """A :class:`CompiledResult` from the engine's arrays (``info`` as returned by ``integrate``)."""
    found = [(int(e), float(t)) for e, t in events[:, 0:2]]
    return CompiledResult(rows[:, 0], rows[:, 1 : 1 + n_state], rows[:, 1 + n_state :], found,
                          events[:, 2 : 2 + n_state], events[:, 2 + n_state :], STATUS[int(info[0])],
                          int(info[1]), int(info[2]), int(info[3]))  # fmt: skip


def raise_failure(info: np.ndarray, options: RunOptions) -> None:
    """Raise the library error of a failed run (``info[0]`` not OK or EVENT); else return."""
    status, t = int(info[0]), float(info[4])
    if status <= 1:
        return
    if status == 2:
        raise IntegrationError(
            f"the run reached max_steps={options.max_steps} at t={t!r}; raise max_steps or look for what "
            "keeps the steps small (a stiff problem, a tolerance too tight, a discontinuity)"
        )
    if status in (3, 4):
        what = "at min_step" if status == 3 else "above the step size t can resolve (step size underflow)"
        raise StepSizeError(
            f"cannot meet the tolerance {what} at t={t!r} (rtol={options.rtol!r}, atol={options.atol!r}, "
            f"min_step={options.min_step!r}); loosen the tolerances, lower min_step, or look for a "
            "discontinuity or a non-finite value in the model"
        )
    if status == 5:
        raise IntegrationError(
            f"non-finite state or derivative in the step from t={t!r}: the solution overflows or the model "
            "returns a non-finite value there; check the model and its parameters, or reduce the step"
        )
    if status == 6:
        raise StepSizeError(
            f"the step from t={t!r} does not advance time (t + h == t); use a larger dt or start nearer 0"
        )
    code = info[5]
    meaning = " (outside a table whose policy is raise)" if code == 1.0 else ""
    message = f"the compiled model reported fault code {code:g}{meaning} at t={t!r}"
    raise ModelFaultError(message, code=float(code), t=t)


def simulate_compiled(model: Any, state: Any, params: Any, t_end: float, *, probes: Any = None,
                      n_probes: int = 0, events: Any = None, output_times: Any = None,
                      record_steps: bool = True, six_dof: bool = True, t0: float = 0.0, method: str = "RK45",
                      dt: float | None = None, rtol: Any = 1e-6, atol: Any = 1e-9, norm: str = "rms",
                      min_step: float = 0.0, max_step: float = math.inf, controller: Any = None,
                      max_steps: int = 1_000_000, progress: bool = True) -> CompiledResult:  # fmt: skip
    """Integrate one body with a compiled model from ``t0`` to ``t_end`` (either direction).

    Parameters
    ----------
    model : numba dispatcher
        ``model(t, s, p, out)`` defined at module level (see :mod:`rigidmotion.compiled.models`).
    state : array_like
        13 values ``r, v, q, w_body`` (6-DoF; ``q`` a unit quaternion) or 6 values ``r, v``.
    params : array_like
        The model's parameter vector ``p``.
    t_end : float
        End time (s), before or after ``t0``; a terminal event may stop the run earlier.
    probes : numba dispatcher, optional
        ``probes(t, s, p, values)`` filling ``values[0:n_probes]`` at every recorded sample.
    events : array_like, shape (n_events, 5), optional
        One row per event: ``kind`` (0 time, 1 physical state component, 2 probe column),
        ``index``, ``value``, ``direction`` (-1, 0, +1), ``terminal`` count (0 records
        only; k stops at the k-th occurrence); ``g = quantity - value``. Events are
        located on each step's dense output as on the Python path. See :data:`GROUND_IMPACT`
        and :func:`apogee`.
    output_times : array_like, optional
        Times inside the run to record from the dense output.
    record_steps : bool
        Record every accepted step (start and end are always recorded).
    method, dt, rtol, atol, norm, min_step, max_step, controller
        As for :class:`~rigidmotion.bodies.RigidBody`: ``rtol``/``atol`` scalars, arrays of
        12 (6-DoF: position, velocity, attitude angle, angular velocity) or 6 values, or
        ``{group: value}`` mappings; ``dt`` the step of fixed-step methods and the first
        trial step of adaptive ones (default: automatic).
    max_steps : int
        Limit on accepted steps; reaching it raises.
    progress : bool
        Say so on standard error when the engine compiles for the first time.

    Returns
    -------
    CompiledResult

    Raises
    ------
    InvalidValueError, InvalidTypeError
        A bad argument (checked before any compiled code runs).
    StepSizeError
        An adaptive step cannot meet the tolerance, or a step does not advance time.
    IntegrationError
        A non-finite state, or ``max_steps`` reached.
    ModelFaultError
        The model reported a fault (its code and ``t`` in the message).
    """
    options = prepare(state, t_end, six_dof=six_dof, n_probes=n_probes, events=events,
                      output_times=output_times, record_steps=record_steps, t0=t0, method=method, dt=dt,
                      rtol=rtol, atol=atol, norm=norm, min_step=min_step, max_step=max_step,
                      controller=controller, max_steps=max_steps)  # fmt: skip
    p = _parameters(params)
    engine = make_engine(model, bool(six_dof), probes, progress=progress, needs=Features.of(options.spec))
    rows, found, info = engine.integrate(options.state, p, options.spec, options.config, options.tableau)
    raise_failure(info, options)
    return result_of(rows, found, info, options.state.shape[-1])


def _parameters(params: Any) -> np.ndarray:
    fast = type(params) is np.ndarray and params.dtype == np.float64 and params.ndim == 1
    if fast and params.flags.c_contiguous:
        p = params
    else:
        try:
            p = np.ascontiguousarray(params, dtype=np.float64)
        except (TypeError, ValueError):
            raise InvalidTypeError(f"params must be an array of real numbers, got {params!r}") from None
        if p.ndim != 1:
            raise InvalidValueError(f"params must be one-dimensional, got shape {p.shape}")
    if not math.isfinite(p.sum()) and not np.all(np.isfinite(p)):
        bad = np.flatnonzero(~np.isfinite(p)).tolist()
        raise InvalidValueError(f"params must be finite, got non-finite entries at {bad}")
    return p

