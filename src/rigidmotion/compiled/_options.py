"""Validation of a compiled run's options and the records the jitted loop receives (private).

Every option is checked here, before any compiled code runs, with the Python path's
rules and messages (:func:`~rigidmotion.integrate.control.make_config` for the
tolerances, steps and controller). The records that do not depend on the run's
data (the tableau record per method, the step configuration per scalar option set)
are cached, so that a warm call costs a few microseconds.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any, NamedTuple

import numpy as np

from ..bodies._base import tolerance_array
from ..bodies.layout import GROUPS_SIX_DOF, GROUPS_THREE_DOF
from ..errors import InvalidTypeError, InvalidValueError
from ..integrate.control import StepConfig, make_config
from ..integrate.registry import get_tableau
from ._loop import EVENT_COLUMNS, RunSpec, TableauRecord

__all__ = ["RunOptions", "check_states", "prepare", "tableau_record"]

# |q|^2 may differ from 1 by this much (a quaternion normalized in float64 is within a
# few eps; 0.7071 for sqrt(1/2) is not a unit quaternion).
_UNIT_TOLERANCE = 1e-12
_NO_TIMES = np.empty(0)
_NO_EVENTS = np.empty((0, EVENT_COLUMNS))


class RunOptions(NamedTuple):
    """The checked options of a run: the records for the engine, and values for messages."""

    state: np.ndarray
    spec: RunSpec
    config: StepConfig
    tableau: TableauRecord
    max_steps: int
    rtol: Any
    atol: Any
    min_step: float


@lru_cache(maxsize=64)
def tableau_record(method: str) -> TableauRecord:
    """The :class:`TableauRecord` of a registered method (cached)."""
    tab = get_tableau(method)
    s, m = tab.stages, tab.dense_stages
    e = np.zeros(s) if tab.b_error is None else np.array(tab.b_error)
    e_low = np.zeros(s) if tab.b_error_low is None else np.array(tab.b_error_low)
    c = np.concatenate((tab.c, tab.dense_c))
    end = -1 if tab.dense_end_stage is None else int(tab.dense_end_stage)
    return TableauRecord(np.ascontiguousarray(tab.extended_a()), np.array(tab.b), c, e, e_low,
                         np.ascontiguousarray(tab.dense_p.T), s, s + m, bool(tab.fsal),
                         tab.b_error_low is not None, end)  # fmt: skip


@lru_cache(maxsize=256)
def _config(n: int, rtol: Any, atol: Any, norm: str, order: float, min_step: float, max_step: float,
            controller: Any, adaptive: bool) -> StepConfig:  # fmt: skip
    return make_config(n, rtol, atol, norm=norm, error_order=order, min_step=min_step, max_step=max_step,
                       controller=controller, adaptive=adaptive)  # fmt: skip


def _step_config(n: int, groups: Any, rtol: Any, atol: Any, options: dict[str, Any]) -> StepConfig:
    rtol, atol = tolerance_array(rtol, groups, "rtol"), tolerance_array(atol, groups, "atol")
    try:
        return _config(n, rtol, atol, **options)
    except TypeError:  # arrays (unhashable): not cached
        return make_config(n, rtol, atol, error_order=options.pop("order"), **options)


def _unit_quaternions(q: np.ndarray, name: str) -> None:
    if q.ndim == 1:  # one state: plain floats are several times faster than NumPy reductions
        w, x, y, z = q.tolist()
        n2 = w * w + x * x + y * y + z * z
        if abs(n2 - 1.0) <= _UNIT_TOLERANCE:
            return
    n2 = np.sum(q * q, axis=-1)
    bad = np.abs(n2 - 1.0) > _UNIT_TOLERANCE
    if np.any(bad):
        raise InvalidValueError(
            f"{name} must hold a unit quaternion (w, x, y, z) in entries 6:10, got |q|^2 = "
            f"{np.atleast_1d(n2)[np.atleast_1d(bad)][0]!r}; normalize it (Quaternion(...).normalized())"
        )


def check_states(states: Any, name: str, n_state: int, batch: bool) -> np.ndarray:
    """States as a finite C-contiguous float64 array of shape ``(n_state,)`` or ``(N, n_state)``."""
    try:
        array = np.ascontiguousarray(states, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidTypeError(f"{name} must be an array of real numbers, got {states!r}") from None
    shape = f"(N, {n_state})" if batch else f"({n_state},)"
    if array.shape[-1:] != (n_state,) or array.ndim != (2 if batch else 1):
        raise InvalidValueError(f"{name} must have shape {shape}, got shape {array.shape}")
    # A finite sum means finite entries (the full check runs only when the sum is not finite).
    if not math.isfinite(array.sum()) and not np.all(np.isfinite(array)):
        raise InvalidValueError(f"{name} must be finite, got non-finite values")
    if n_state == 13:
        _unit_quaternions(array[..., 6:10], name)
    return array


def _output_times(output_times: Any, t0: float, t_end: float) -> np.ndarray:
    if output_times is None:
        return _NO_TIMES
    try:
        times = np.array(output_times, dtype=np.float64).ravel()
    except (TypeError, ValueError):
        raise InvalidTypeError(f"output_times must be real numbers, got {output_times!r}") from None
    if not np.all(np.isfinite(times)):
        raise InvalidValueError("output_times must be finite")
    lo, hi = sorted((t0, t_end))
    outside = times[(times < lo) | (times > hi)]
    if outside.size:
        raise InvalidValueError(f"output_times {outside[:5].tolist()} lie outside the run [{lo}, {hi}]")
    times = np.sort(times[times != t0])
    return times if t_end > t0 else times[::-1].copy()


def _events(events: Any, n_state: int, n_probes: int) -> np.ndarray:
    if events is None:
        return _NO_EVENTS
    try:
        table = np.array(events, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidTypeError(f"events must be a table of numbers (n_events, 5), got {events!r}") from None
    if table.ndim == 1 and table.size == EVENT_COLUMNS:
        table = table[None, :]
    if table.ndim != 2 or table.shape[1] != EVENT_COLUMNS or not np.all(np.isfinite(table)):
        raise InvalidValueError(f"events must be a finite (n_events, 5) table, got shape {table.shape}")
    for row, (kind, index, _, direction, terminal) in enumerate(table.tolist()):
        size = {0.0: 1, 1.0: n_state, 2.0: n_probes}.get(kind)
        if size is None:
            raise InvalidValueError(
                f"event {row}: kind must be 0 (time), 1 (state) or 2 (probe), got {kind!r}"
            )
        if index != int(index) or not 0 <= index < size:
            raise InvalidValueError(f"event {row}: index must be an integer in [0, {size}), got {index!r}")
        if direction not in (-1.0, 0.0, 1.0):
            raise InvalidValueError(f"event {row}: direction must be -1, 0 or 1, got {direction!r}")
        if terminal != int(terminal) or terminal < 0:
            raise InvalidValueError(f"event {row}: terminal must be a count >= 0, got {terminal!r}")
    return np.ascontiguousarray(table)


def _count(value: Any, name: str, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < low:
        raise InvalidValueError(f"{name} must be an integer >= {low}, got {value!r}")
    return int(value)


def _time(value: Any, name: str) -> float:
    if type(value) is not float:
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise InvalidTypeError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(value):
        raise InvalidValueError(f"{name} must be finite, got {value!r}")
    return value


def prepare(states: Any, t_end: Any, *, six_dof: bool, n_probes: Any, events: Any, output_times: Any,
            record_steps: bool, t0: Any, method: Any, dt: Any, rtol: Any, atol: Any, norm: str,
            min_step: Any, max_step: Any, controller: Any, max_steps: Any,
            batch: bool = False) -> RunOptions:  # fmt: skip
    """Check every option of a run and build its records (see ``simulate_compiled``)."""
    n_state = 13 if six_dof else 6
    state = check_states(states, "states" if batch else "state", n_state, batch)
    t0, t_end = _time(t0, "t0"), _time(t_end, "t_end")
    if t_end == t0:
        raise InvalidValueError(f"t_end must differ from t0={t0!r}, got {t_end!r}")
    tableau = get_tableau(method)
    adaptive = tableau.adaptive
    if dt is None:
        if not adaptive:
            raise InvalidValueError(f"the fixed-step method {tableau.name!r} needs dt")
        first = 0.0
    else:
        first = _time(dt, "dt")
        if not first > 0.0:
            raise InvalidValueError(f"dt must be > 0 (its sign follows t_end - t0), got {dt!r}")
    n_probes = _count(n_probes, "n_probes", 0)
    order = float(tableau.error_order if adaptive else tableau.order)
    groups = GROUPS_SIX_DOF if six_dof else GROUPS_THREE_DOF
    options = {"norm": norm, "order": order, "min_step": min_step, "max_step": max_step,
               "controller": controller, "adaptive": adaptive}  # fmt: skip
    config = _step_config(12 if six_dof else 6, groups, rtol, atol, options)
    max_steps = _count(max_steps, "max_steps", 1)
    times = _output_times(output_times, t0, t_end)
    table = _events(events, n_state, n_probes)
    spec = RunSpec(t0, t_end, first, adaptive, max_steps, bool(record_steps), times, table, n_probes)
    record = tableau_record(tableau.name)
    return RunOptions(state, spec, config, record, max_steps, rtol, atol, config.min_step)
