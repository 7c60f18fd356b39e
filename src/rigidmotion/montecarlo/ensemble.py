"""Monte Carlo ensembles of a scenario: reproducible runs, streamed results, resume.

Run ``i`` of an ensemble with seed ``s`` draws its dispersions from
``numpy.random.default_rng(SeedSequence(s).spawn(n)[i])``, the same generator as
``SeedSequence(s, spawn_key=(i,))``: its result depends only on ``(scenario,
dispersions, s, i)``, never on the number of workers, the executor, the chunk size
or the order of completion, and :func:`run_one` re-runs it alone.

Each run is one row (see :data:`COLUMNS`): status ``"ok"``, ``"invalid"`` (the
dispersed scenario fails validation: the message says why) or ``"failed"`` (the
run raised), and the ensemble goes on.

>>> from rigidmotion.scenario import parse_scenario
>>> sc = parse_scenario('''
... [body]
... kind = "3dof"
... mass = 1.0
... [initial]
... velocity = [30.0, 0.0, 40.0]
... [end]
... t_end = 100.0
... ''')
>>> from rigidmotion.montecarlo import Normal
>>> row = run_one(sc, {"initial.velocity.2": Normal(1.0)}, seed=1, index=0)
>>> row["status"], row["reason"], round(row["value:initial.velocity.2"], 2)  # vz drawn around 40
('ok', 'ground_impact', 39.36)
>>> round(row["apogee_altitude_agl_m"], 3)  # vz^2 / 2g with vz = 39.36..., g = 9.80665
78.986
"""

from __future__ import annotations

import math
import os
import pickle
import sys
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InvalidTypeError, InvalidValueError, RigidMotionError
from ..scenario import Scenario
from .chunks import COLUMNS, ChunkTask, run_chunk, run_scenarios, validated_scenario
from .dispersions import Dispersion
from .executors import Executor, InProcessExecutor, get_executor
from .fingerprint import ensemble_fingerprint, scenario_files
from .frozen import frozen
from .plan import dispersion_plan
from .progress import EnsembleProgress

__all__ = ["COLUMNS", "run_ensemble", "run_one", "snapshot"]

#: Largest default chunk: on the Python path a run takes about a second, and Ctrl-C
#: drops the chunks in flight. With a dispersion plan a run takes milliseconds, and a
#: bigger batch spreads the cost of a task (sending it, one batch call) over more runs.
_DEFAULT_MAX_CHUNK = 8
_DEFAULT_MAX_PLANNED_CHUNK = 64


def _task(scenario: Scenario, dispersions: Mapping[str, Dispersion], seed: int, indices: Sequence[int],
          runner: Callable[..., list[Any]], plan: Any = None,
          data: dict[str, Any] | None = None) -> ChunkTask:  # fmt: skip
    """The task of the runs ``indices``; ``data`` is ``scenario.data`` (a deep copy at every access)
    when a caller making many tasks has it already."""
    return ChunkTask(data=scenario.data if data is None else data, source=scenario.source,
                     dispersions=dict(dispersions), seed=int(seed), indices=tuple(indices), runner=runner,
                     plan=plan)  # fmt: skip


def snapshot(scenario: Scenario, files: Mapping[str, Any]) -> Scenario:
    """``scenario`` with its data files read once, for every run of an ensemble.

    Dispersions change numbers only, never a file name, so every run reads the same
    files: they are read here, once, into the source's :attr:`~rigidmotion.scenario.checks.Source.files`,
    and shipped with each task, so that no run reads a file again (a file edited while
    the ensemble runs cannot give runs different contents). ``files`` are the digests
    the ensemble's fingerprint recorded; the bytes parsed here are hashed as they are
    read (not read again to be hashed), and a file whose bytes differ from the
    fingerprint's is refused.
    """
    source = replace(scenario.source, files={})
    nominal = validated_scenario(scenario.data, source)
    now = scenario_files(scenario.data, source)
    changed = sorted(key for key in files.keys() | now.keys() if files.get(key) != now.get(key))
    if changed:
        raise RigidMotionError(
            f"data file {changed[0]!r} of the scenario changed while the ensemble started; run it again"
        )
    return nominal


def run_one(
    scenario: Scenario, dispersions: Mapping[str, Dispersion], seed: int, index: int
) -> dict[str, Any]:
    """Run ``index`` of the ensemble with ``seed`` alone (the same row the ensemble records)."""
    _check(scenario, dispersions, seed)
    return run_chunk(_task(scenario, dispersions, seed, [int(index)], run_scenarios))[0]


def _check(scenario: Any, dispersions: Any, seed: Any) -> None:
    if not isinstance(scenario, Scenario):
        raise InvalidTypeError(f"scenario must be a Scenario (load_scenario(...)), got {scenario!r}")
    if not isinstance(dispersions, Mapping):
        raise InvalidTypeError(
            f"dispersions must map scenario paths to Dispersion objects, got {dispersions!r}"
        )
    for path, dispersion in dispersions.items():
        if not isinstance(dispersion, Dispersion):
            raise InvalidTypeError(f"dispersion of {path!r} must be a Dispersion, got {dispersion!r}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise InvalidValueError(f"seed must be a non-negative integer, got {seed!r}")


def _positive(value: Any, name: str, allow_none: bool = False) -> None:
    if value is None and allow_none:
        return
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise InvalidValueError(f"{name} must be a positive integer, got {value!r}")


def check_picklable(scenario: Scenario, dispersions: Mapping[str, Dispersion], runner: Any) -> None:
    """Raise at once if a task could not be sent to worker processes (instead of hanging)."""
    items = [(f"dispersion {path!r} ({d!r})", d) for path, d in dispersions.items()]
    items += [(f"the scenario {scenario.name!r}", (scenario.data, scenario.source)), ("the runner", runner)]
    for what, value in items:
        try:
            pickle.dumps(value)
        except Exception as exc:
            raise InvalidValueError(
                f"{what} cannot be sent to worker processes: {exc}; define samplers and runners at module "
                "level (not as lambdas or local functions), or use executor='inprocess'"
            ) from None


def _chunks(todo: list[int], size: int) -> list[list[int]]:
    return [todo[i : i + size] for i in range(0, len(todo), size)]


def _guided_chunks(todo: list[int], largest: int, width: int) -> list[list[int]]:
    """Chunks of at most ``largest`` runs, each a quarter of a worker's share of what is left once
    that is smaller (but at least ``_DEFAULT_MAX_CHUNK``): big batches while there is much to do,
    small ones at the end, so that the workers finish together."""
    out, start = [], 0
    while start < len(todo):
        size = max(_DEFAULT_MAX_CHUNK, min(largest, math.ceil((len(todo) - start) / (4 * width))))
        out.append(todo[start : start + size])
        start += size
    return out


def _progress(progress: Any, total: int, already: int) -> tuple[Callable[[dict], Any] | None, Any]:
    """(row callback, reporter to close) for the ``progress`` argument."""
    if callable(progress):
        return progress, None
    if progress is True or (progress is None and sys.stderr.isatty()):
        reporter = EnsembleProgress(total, already)
        return reporter.update, reporter
    if progress is None or progress is False:
        return None, None
    raise InvalidTypeError(f"progress must be None, True, False or a callable(row), got {progress!r}")


def run_ensemble(scenario: Scenario, dispersions: Mapping[str, Dispersion], runs: int, seed: int,
                 output: str | os.PathLike[str], *, executor: Executor | str | None = None,
                 workers: int | None = None, chunk_size: int | None = None, flush_every: int = 16,
                 progress: bool | Callable[[dict[str, Any]], Any] | None = None,
                 runner: Callable[[Sequence[Scenario]], list[Any]] = run_scenarios) -> Path:  # fmt: skip
    """Run (or resume) an ensemble of ``runs`` runs and write the results to the Parquet file ``output``.

    Finished runs are streamed to part files in ``<output>.parts/`` (at least every
    ``flush_every`` runs, and on interruption), each listed with its SHA-256 in the
    parts manifest; the folder records the ensemble's fingerprint and holds a writer
    lock. Calling this again resumes: recorded runs are not run again, and a change
    in anything that determines the results (scenario, data files, dispersions,
    seed, runs, versions) is refused, naming what changed. When every run is done
    the parts are merged, sorted by run, into ``output`` (byte-identical whatever
    the executor, chunk size or interruptions), with ``<output>.manifest.json``;
    calling it again then only verifies ``output``.

    Parameters
    ----------
    scenario : Scenario
        The nominal scenario.
    dispersions : mapping of str to Dispersion
        Dotted scenario paths and their distributions (drawn in this order).
    runs, seed : int
        Size of the ensemble and its master seed.
    output : path
        The results file (Parquet).
    executor : Executor, "inprocess", "processes" or None
        Where chunks execute (default: local processes, ``workers`` of them).
    chunk_size : int, optional
        Runs per executor task (default: up to 8, so that every worker gets several; with a
        dispersion plan, up to 64 and smaller towards the end).
    progress : bool or callable, optional
        True shows progress on standard error (a bar on a terminal, plain lines
        otherwise), False nothing, None a bar only on a terminal; a callable is
        called with every finished row instead (in completion order).
    runner : callable
        The batch runner of a chunk (see :mod:`rigidmotion.montecarlo.chunks`). With the
        default, the draws of a compiled-capable scenario are mapped straight to the
        compiled parameters (:mod:`rigidmotion.montecarlo.plan`), with the same rows.

    Returns
    -------
    pathlib.Path
        ``output``.
    """
    from ._storage import EnsembleStore

    _check(scenario, dispersions, seed)
    _positive(runs, "runs")
    _positive(chunk_size, "chunk_size", allow_none=True)
    _positive(flush_every, "flush_every")
    fingerprint = ensemble_fingerprint(scenario, dispersions, runs, seed)
    store = EnsembleStore(output, fingerprint)
    if store.complete() is not None:
        return store.output
    scenario = snapshot(scenario, fingerprint["files"])
    runner_obj = get_executor(executor, workers)
    if not isinstance(runner_obj, InProcessExecutor):
        check_picklable(scenario, dispersions, runner)
    store.open()
    try:
        done = store.done()
        todo = [i for i in range(runs) if i not in done]
        plan, why = None, ""
        if runner is run_scenarios and todo:  # a custom runner gets the dispersed scenarios themselves
            plan, why = dispersion_plan(scenario, dispersions, fingerprint["sha256"])
        if chunk_size is not None:
            chunks = _chunks(todo, chunk_size)
        elif plan is None:
            size = max(1, min(_DEFAULT_MAX_CHUNK, math.ceil(len(todo) / (4 * _width(runner_obj)))))
            chunks = _chunks(todo, size)
        else:
            chunks = _guided_chunks(todo, _DEFAULT_MAX_PLANNED_CHUNK, _width(runner_obj))
        data = frozen(scenario.data)  # one copy for every task, read-only: no task can change it
        tasks = (_task(scenario, dispersions, seed, chunk, runner, plan, data) for chunk in chunks)
        if plan is not None and chunks and runner_obj.inherits():
            from .planned import prepare_workers

            prepare_workers(_task(scenario, dispersions, seed, chunks[0], runner, plan, data))
        callback, reporter = _progress(progress, runs, runs - len(todo))
        if plan is None and why and reporter is not None:  # once, before the first progress line
            reporter.note(f"every run validated and built in full (no dispersion plan: {why})")
        try:
            _stream(runner_obj.imap_unordered(run_chunk, tasks), store, flush_every, callback)
        finally:
            if reporter is not None:
                reporter.close()
            if not isinstance(executor, Executor):
                runner_obj.close()
        return store.merge()
    finally:
        store.close()


def _width(executor: Executor) -> int:
    return int(getattr(executor, "workers", 1) or 1)


def _stream(results: Iterator[list[dict[str, Any]]], store: Any, flush_every: int,
            callback: Callable[[dict], Any] | None) -> None:  # fmt: skip
    """Write the rows of finished chunks to the store, keeping every finished run on interruption."""
    buffer: list[dict[str, Any]] = []
    try:
        for rows in results:
            buffer += rows
            if len(buffer) >= flush_every:
                store.write(buffer)
                buffer = []
            if callback is not None:
                for row in rows:
                    callback(row)
    finally:
        close = getattr(results, "close", None)
        if close is not None:
            close()  # cancel what is queued before anything else
        store.write(buffer)
