"""The runs of a chunk with a dispersion plan: draws mapped to parameters, one batch call, rows.

See :mod:`rigidmotion.montecarlo.plan`. A worker compiles the nominal run once per
ensemble (kept under the plan's token) for the engine, its loop options and the
altitude model of the rows; each run then costs its draws, its checks and the
writes into a copy of the nominal parameter vector. The rows are those of the full
path: the same events (:func:`~rigidmotion.simulation.engines.compiled_events`) and
the same statistics (:func:`~rigidmotion.montecarlo.chunks.event_columns`). A run
whose compiled model reports a fault goes back to the full path, which diagnoses it
on the Python path as a single run does.

:func:`prepare_workers` does the per-process part once, in the process that is about
to fork its workers (or runs the chunks itself): the nominal run, and the batch
engine of the first chunk's runs (the model specialised to their kinds) as far as it
loads without starting numba's threads
(:func:`~rigidmotion.compiled.batch.engine_of_batch` with ``start_threads=False``),
which every forked worker then inherits instead of loading it again.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import ModelFaultError

__all__ = ["prepare_workers", "run_planned"]


@dataclass(frozen=True, kw_only=True)
class _Nominal:
    """What every planned run of an ensemble shares (built once per worker process)."""

    plan: Any  # the nominal CompiledPlan: model, probes, event names
    arguments: dict[str, Any]
    t_end: float
    altitude: Any
    data: dict[str, Any]  # the nominal scenario data and parameters it was built from
    params: np.ndarray

    def serves(self, task: Any) -> bool:
        """Whether this nominal run is ``task``'s: its data (the loop options, events, end)
        and its plan's parameters (the files read), not only a token that a caller chose."""
        return self.data == task.data and np.array_equal(self.params, task.plan.params)


_NOMINAL: dict[str, _Nominal] = {}


def _nominal(task: Any) -> _Nominal:
    from ..simulation.engines import compiled_arguments
    from .chunks import validated_scenario

    found = _NOMINAL.get(task.plan.token)
    if found is None or not found.serves(task):
        scenario = validated_scenario(task.data, task.source, list(task.dispersions))
        run = scenario.build()
        run.simulation.record_steps = False  # a row uses the located events and the end only
        _, plan = run.simulation.choose_engine()
        found = _Nominal(plan=plan, arguments=compiled_arguments(run.simulation, plan),
                         t_end=run.simulation.t_end, altitude=scenario.environment().altitude,
                         data=copy.deepcopy(task.data), params=task.plan.params.copy())  # fmt: skip
        _NOMINAL.clear()  # a worker serves one ensemble at a time
        _NOMINAL[task.plan.token] = found
    return found


def prepare_workers(task: Any) -> None:
    """Build the nominal run of ``task``'s ensemble and load the batch engine of ``task``'s chunk in
    this process, for the chunks it runs and for the workers it forks afterwards (which inherit both).

    The engine is the one the chunk's batch call runs on: a batch's model is specialised to
    the kinds its bodies share (:func:`~rigidmotion.compiled.kinds.specialised`), so the
    chunk's runs are drawn and mapped here as :func:`run_planned` maps them (about 0.5 ms
    each), and the engine is loaded for their parameters, not the nominal's. A later chunk
    whose runs have other kinds loads its engine in the worker that runs it. Starts no
    thread (see :func:`~rigidmotion.compiled.batch.engine_of_batch`), so the workers can
    still be forked. On the first run ever the entry point is not compiled here: a worker
    compiles it, on its first batch.
    """
    from ..compiled.batch import engine_of_batch

    nominal = _nominal(task)
    mapped, _ = _mapped(task, task.indices)
    states = np.array([run.state for _, _, run in mapped]) if mapped else np.array([nominal.plan.state])
    params = np.array([run.params for _, _, run in mapped]) if mapped else nominal.plan.params
    engine_of_batch(nominal.plan.model, states, params, nominal.t_end, start_threads=False,
                    **nominal.arguments)  # fmt: skip


def _mapped(task: Any, indices: Any) -> tuple[list[tuple[int, dict[str, float], Any]], list[int]]:
    """``(mapped, full)``: ``(index, drawn values, MappedRun)`` of each run of ``indices`` that the plan
    maps, in order, and the indices of the others (an invalid or out-of-bounds draw, a sampler that
    raised), for the full path, which draws them again and records why."""
    from .chunks import run_generator

    plan = task.plan
    mapped, full = [], []
    for index in indices:
        try:
            values = plan.draw(task.dispersions, run_generator(task, index))
        except Exception:
            full.append(index)
            continue
        run = plan.map(task.data, task.source, values)
        if run is None:
            full.append(index)
        else:
            mapped.append((index, values, run))
    return mapped, full


def run_planned(task: Any, rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Fill the ``rows`` of ``task`` (one per index, in order) that the plan maps; returns the
    others, for the full path (an invalid or out-of-bounds draw, a sampler that raised, a fault)."""
    from ..compiled import simulate_batch
    from ..compiled.api import raise_failure
    from ..scenario.build import build_environment
    from ..simulation.engines import compiled_events
    from .chunks import error_message, event_columns

    plan = task.plan
    nominal = _nominal(task)
    by_index = {row["run"]: row for row in rows}
    runs, skipped = _mapped(task, [row["run"] for row in rows])
    full = [by_index[index] for index in skipped]
    mapped = []
    for index, values, run in runs:
        row = by_index[index]
        row.update({f"value:{path}": value for path, value in values.items()})
        mapped.append((row, run))
    if not mapped:
        return full
    states = np.array([run.state for _, run in mapped])
    params = np.array([run.params for _, run in mapped])
    batch = simulate_batch(nominal.plan.model, states, params, nominal.t_end, **nominal.arguments)
    for (row, run), result, info in zip(mapped, batch.results, batch.info, strict=True):
        try:
            raise_failure(info, batch.options)
            events, reason = compiled_events(nominal.plan, result)
        except ModelFaultError:
            full.append(row)
            continue
        except Exception as exc:  # recorded in the row, as the full path records it
            row.update(status="failed", error=error_message(exc))
            continue
        altitude = nominal.altitude
        if plan.rebuild_environment:
            altitude = build_environment(run.data["environment"], run.resources).altitude
        row.update(event_columns(events, reason=reason, t_final=float(result.t[-1]),
                                 steps=int(result.n_accepted), data=run.data, altitude=altitude))  # fmt: skip
    return full
