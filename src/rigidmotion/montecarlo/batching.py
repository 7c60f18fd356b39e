"""The runs of a chunk on the compiled batch engine (the default batch runner's engine).

A chunk's dispersed scenarios are built and their engines chosen as ``rigidmotion
run`` would (``integrator.engine``, default ``"auto"``). Runs whose compiled plans
share a model and every option of the loop (method, tolerances, steps, events,
output times, probes, end time) are integrated together by
:func:`~rigidmotion.compiled.simulate_batch`, which runs the very jitted function of
a single run for each body, so each result is bit-identical to running it alone;
the others (a Python-only model, ``engine = "python"``, a flight in phases, whose
segments each choose their engine) run one by one. A compiled
run whose model reports a fault is run again alone, so that its error is the
Python path's own diagnosis, exactly as for a single run.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..errors import ModelFaultError

__all__ = ["group_key", "run_batched"]


def _key_part(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return (value.shape, value.tobytes())
    if isinstance(value, float | int | str | bool) or value is None:
        return value
    return repr(value)  # controllers: frozen dataclasses with a faithful repr


def group_key(plan: Any, arguments: dict[str, Any], t_end: float) -> tuple:
    """Runs with equal keys can share one batch call (same model, probes and loop options)."""
    fixed = tuple((name, _key_part(value)) for name, value in sorted(arguments.items()))
    return (plan.model, plan.probes_function, plan.six_dof, float(t_end), fixed)


def _run_alone(run: Any) -> Any:
    try:
        return run.run()
    except Exception as exc:  # recorded in the row; the ensemble goes on
        return exc


def run_batched(scenarios: Sequence[Any], record_steps: bool | None = None) -> list[Any]:
    """One ``SimulationResult`` (or the exception its run raised) per scenario, in order.

    ``record_steps=False`` records only the start, the output times, the located events
    and the end (what an ensemble's rows use); the integration is the same. ``None``
    keeps each scenario's own setting.

    >>> from rigidmotion.examples import load_example
    >>> results = run_batched([load_example("ballistic")] * 2)
    >>> [r.engine for r in results], results[0].trajectory == results[1].trajectory
    (['compiled', 'compiled'], True)
    """
    from ..compiled import pad_parameters, simulate_batch
    from ..compiled.api import raise_failure
    from ..simulation.engines import compiled_arguments, compiled_result

    results: list[Any] = [None] * len(scenarios)
    groups: dict[tuple, list[tuple[int, Any, Any, Any, dict[str, Any]]]] = {}
    for i, scenario in enumerate(scenarios):
        try:
            run = scenario.build()
            if record_steps is not None:
                run.simulation.record_steps = bool(record_steps)
            if run.flight is not None:  # phases: one run of segments, each on the engine it chooses
                results[i] = _run_alone(run)
                continue
            choice, plan = run.simulation.choose_engine()
        except Exception as exc:
            results[i] = exc
            continue
        if plan is None:
            results[i] = _run_alone(run)
            continue
        arguments = compiled_arguments(run.simulation, plan)
        groups.setdefault(group_key(plan, arguments, run.simulation.t_end), []).append(
            (i, run, choice, plan, arguments)
        )
    for members in groups.values():
        _, first, _, plan, arguments = members[0]
        states = np.array([member[3].state for member in members])
        params = pad_parameters([member[3].params for member in members])
        batch = simulate_batch(plan.model, states, params, first.simulation.t_end, **arguments)
        for (i, run, choice, member_plan, _), result, info in zip(members, batch.results, batch.info,
                                                                    strict=True):  # fmt: skip
            try:
                raise_failure(info, batch.options)
                results[i] = compiled_result(run.simulation, member_plan, choice, result)
            except ModelFaultError:
                results[i] = _run_alone(run)  # diagnosed by the Python path, as a single run is
            except Exception as exc:
                results[i] = exc
    return results
