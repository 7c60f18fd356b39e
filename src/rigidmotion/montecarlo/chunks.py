"""One executor task: a chunk of runs, from the draws to the result rows.

A task (:class:`ChunkTask`) names a chunk of run indices. :func:`run_chunk` draws
each run's dispersions from ``default_rng(SeedSequence(seed, spawn_key=(index,)))``,
validates each dispersed scenario like a file (schema bounds and physics), hands
the valid ones to the chunk's *batch runner* and turns every result into a row
(:data:`COLUMNS`). A row depends only on the scenario, the dispersions, the seed
and its index: never on the chunk size, the executor or the order of completion.

The batch runner is the seam for a batch engine (the compiled engine, later): a
module-level function ``runner(scenarios) -> results`` taking the list of dispersed
:class:`~rigidmotion.scenario.Scenario` objects of a chunk and returning, in the
same order, one :class:`~rigidmotion.simulation.runner.SimulationResult` (or the
exception that run raised) per scenario. :func:`run_scenarios` is the default,
running each on the Python path; the bookkeeping does not change with the runner.

Statistics come from each run's located events (``SimulationResult.events``), not
from the highest recorded sample; altitudes are named by their reference: ``asl``
is the environment's altitude (above the atmosphere's datum, as ``rigidmotion run``
prints it), ``agl`` is above the launch site (the frame origin's elevation on a
flat Earth, the altitude of the initial position on a spherical one).
"""

from __future__ import annotations

import traceback
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import RigidMotionError, ScenarioError
from ..scenario import Scenario, scenario_from_dict
from ..scenario.schema import SCHEMA, ArrayOf, Key, Union
from ..scenario.summary import position_at
from ..vector import Vector
from .batching import run_batched
from .dispersions import apply_dispersions, get_path

__all__ = ["COLUMNS", "ChunkTask", "error_message", "event_columns", "result_columns", "run_chunk",
           "run_generator", "run_scenarios", "validated_scenario"]  # fmt: skip

#: Columns of every row, before the drawn values (one ``"value:<path>"`` column each).
COLUMNS = (
    "run", "seed", "status", "error", "reason", "t_final_s", "steps", "apogee_time_s",
    "apogee_altitude_asl_m", "apogee_altitude_agl_m", "impact_time_s", "impact_x_m", "impact_y_m",
    "impact_speed_m_s",
)  # fmt: skip


def run_scenarios(scenarios: Sequence[Scenario]) -> list[Any]:
    """The default batch runner: the dispersed scenarios of a chunk on the engine each chooses.

    Compiled-capable runs (the default ``integrator.engine = "auto"`` with numba
    installed) go through the compiled batch engine together, each result
    bit-identical to running it alone; the others run one by one on the Python path
    (see :mod:`rigidmotion.montecarlo.batching`).

    Parameters
    ----------
    scenarios : sequence of Scenario
        The valid dispersed scenarios of one chunk, in run order.

    Returns
    -------
    list
        One item per scenario, in order: its ``SimulationResult``, or the exception
        its run raised (one failing run does not stop the others).
    """
    return run_batched(scenarios, record_steps=False)  # a row uses the located events and the end only


@dataclass(frozen=True, kw_only=True)
class ChunkTask:
    """A chunk of runs of one ensemble (picklable: sent to workers).

    ``data`` is the nominal scenario data, shared by every task of an ensemble and
    read-only (:func:`~rigidmotion.montecarlo.frozen.frozen`): a run changes a copy.
    """

    data: dict[str, Any]
    source: Any
    dispersions: Mapping[str, Any]
    seed: int
    indices: tuple[int, ...]
    runner: Callable[[Sequence[Scenario]], list[Any]] = field(default=run_scenarios)
    plan: Any = None  #: a DispersionPlan of the ensemble (default runner only), or None


def _as_input(value: Any, spec: Any, kind: str) -> Any:
    """Normalized scenario data back to what a file could hold: absent keys (None) and
    keys for the other body kind (normalized to their defaults) removed."""
    if isinstance(spec, Key) or value is None:
        return value
    if isinstance(spec, ArrayOf):
        return [_as_input(item, spec.item, kind) for item in value] if isinstance(value, list) else value
    if not isinstance(value, dict):
        return value
    prefix = {}
    if isinstance(spec, Union):
        prefix = {spec.tag: value.get(spec.tag)}
        spec = spec.variants.get(value.get(spec.tag))
        if spec is None:
            return value
    out = dict(prefix)
    for name, child in spec.keys.items():
        only = getattr(child, "only", None)
        if name in value and value[name] is not None and only in (None, kind):
            out[name] = _as_input(value[name], child, kind)
    return out


def validated_scenario(data: dict[str, Any], source: Any, paths: Sequence[str] = ()) -> Scenario:
    """The scenario of dispersed normalized ``data``, validated like a loaded file.

    Raises :class:`~rigidmotion.errors.ScenarioError` listing every problem (a
    negative drawn mass, a value out of the schema's bounds, non-physical inertia),
    or naming a dispersed ``paths`` entry that the scenario does not use. The data
    files are those of ``source.files`` when it holds them (an ensemble's snapshot).
    """
    kind = data.get("body", {}).get("kind") if isinstance(data.get("body"), dict) else None
    scenario = scenario_from_dict(_as_input(data, SCHEMA, kind), source.name, source.base, files=source.files)
    checked = scenario.data
    for path in paths:
        if get_path(checked, path) != get_path(data, path):
            raise ScenarioError(f"{source.name}: {path}: the drawn value is not used by a {kind} body")
    return scenario


def error_message(exc: BaseException) -> str:
    """The one-line message a row records for ``exc``."""
    return "".join(traceback.format_exception_only(type(exc), exc)).strip().replace("\n", "; ")


def _draw(task: ChunkTask, index: int, row: dict[str, Any]) -> Scenario | None:
    """Draw and validate run ``index``; on an invalid draw, mark ``row`` and return None."""
    rng = run_generator(task, index)
    try:
        dispersed, values = apply_dispersions(task.data, task.dispersions, rng)
        row.update({f"value:{path}": value for path, value in values.items()})
        return validated_scenario(dispersed, task.source, list(task.dispersions))
    except RigidMotionError as exc:
        row.update(status="invalid", error=f"invalid draw: {error_message(exc)}")
    except Exception as exc:  # a user sampler that raises
        row.update(status="failed", error=error_message(exc))
    return None


def _new_row(task: ChunkTask, index: int) -> dict[str, Any]:
    row: dict[str, Any] = dict.fromkeys(COLUMNS)
    row.update(run=int(index), seed=int(task.seed), status="ok", error="")
    row.update({f"value:{path}": None for path in task.dispersions})
    return row


def run_generator(task: ChunkTask, index: int) -> np.random.Generator:
    """The generator of run ``index``: ``default_rng(SeedSequence(seed, spawn_key=(index,)))``."""
    return np.random.default_rng(np.random.SeedSequence(task.seed, spawn_key=(index,)))


def run_chunk(task: ChunkTask) -> list[dict[str, Any]]:
    """The rows of every run of ``task``, in index order (module level: workers import it).

    With a :class:`~rigidmotion.montecarlo.plan.DispersionPlan` (``task.plan``) the draws
    are mapped to the compiled parameters and run in one batch; the runs it cannot map
    take the full path (validation, build, the batch runner), as every run does without one.
    """
    rows = [_new_row(task, index) for index in task.indices]
    if task.plan is not None:
        from .planned import run_planned

        _full_path(task, run_planned(task, rows))
    else:
        _full_path(task, rows)
    return rows


def _full_path(task: ChunkTask, rows: list[dict[str, Any]]) -> None:
    """Fill ``rows`` (new rows of runs of ``task``): each drawn, validated, built and run by the runner."""
    if not rows:
        return
    scenarios, pending = [], []
    for row in rows:
        scenario = _draw(task, row["run"], row)
        if scenario is not None:
            scenarios.append(scenario)
            pending.append(row)
    results = task.runner(scenarios) if scenarios else []
    if len(results) != len(scenarios):
        raise RigidMotionError(
            f"the batch runner {task.runner!r} returned {len(results)} results for "
            f"{len(scenarios)} scenarios (expected one per scenario, in order)"
        )
    for row, scenario, result in zip(pending, scenarios, results, strict=True):
        if isinstance(result, BaseException):
            row.update(status="failed", error=error_message(result))
        else:
            row.update(result_columns(result, scenario))


def _event(events: list[dict[str, Any]], name: str) -> dict[str, Any] | None:
    found = [e for e in events if e.get("name") == name]
    return found[0] if found else None


def _event_state(event: dict[str, Any], traj: Any) -> tuple[list[float], list[float] | None]:
    """Position and velocity (global, m and m/s) at a located event."""
    if event.get("position") is not None:
        return list(event["position"]), event.get("velocity")
    # FALLBACK, until SimulationResult events carry the located state ("position",
    # "velocity"): the state at the event time from the trajectory. At a terminal
    # event the last sample is the located state itself; elsewhere the position is
    # the cubic Hermite interpolant of the samples, the same function `rigidmotion
    # run`'s summary uses, so that both report the same apogee.
    t = float(event["time"])
    if float(traj.t[-1]) == t:
        return traj.position[-1].tolist(), traj.velocity[-1].tolist()
    return list(position_at(traj, t)), None


def _launch_site_altitude(data: dict[str, Any], altitude: Callable[[Vector], float]) -> float:
    x, y, z = data["initial"]["position"]
    if data["environment"]["gravity"]["model"] == "uniform":
        return float(altitude(Vector(x, y, 0.0)))  # the frame origin's elevation
    return float(altitude(Vector(x, y, z)))


def result_columns(result: Any, scenario: Scenario) -> dict[str, Any]:
    """The statistics columns of one run's ``SimulationResult``, from its located events."""
    traj = result.trajectory
    return event_columns(result.events, reason=result.reason, t_final=float(traj.t[-1]),
                         steps=int(result.steps), data=scenario.data,
                         altitude=scenario.environment().altitude, traj=traj)  # fmt: skip


def event_columns(events: list[dict[str, Any]], *, reason: str, t_final: float, steps: int,
                  data: dict[str, Any], altitude: Callable[[Vector], float],
                  traj: Any = None) -> dict[str, Any]:  # fmt: skip
    """The statistics columns of a run that stopped for ``reason`` at ``t_final`` after ``steps``
    steps, from its located ``events`` (with ``"position"`` and ``"velocity"``, or else read
    from the trajectory ``traj``), its scenario ``data`` and its environment's ``altitude``."""
    out: dict[str, Any] = {"reason": reason, "t_final_s": t_final, "steps": steps}
    apogee = _event(events, "apogee")
    if apogee is not None:
        position, _ = _event_state(apogee, traj)
        asl = float(altitude(Vector(*position)))
        out.update(apogee_time_s=float(apogee["time"]), apogee_altitude_asl_m=asl,
                   apogee_altitude_agl_m=asl - _launch_site_altitude(data, altitude))  # fmt: skip
    impact = _event(events, "ground_impact")
    if impact is not None:
        position, velocity = _event_state(impact, traj)
        speed = None if velocity is None else float(np.linalg.norm(velocity))
        out.update(impact_time_s=float(impact["time"]), impact_x_m=float(position[0]),
                   impact_y_m=float(position[1]), impact_speed_m_s=speed)  # fmt: skip
    return out
