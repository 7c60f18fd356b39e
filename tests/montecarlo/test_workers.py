"""What an ensemble loads once before its workers start, and which executors inherit it."""

from __future__ import annotations

import pytest

pytest.importorskip("pyarrow")

from rigidmotion.examples import load_example
from rigidmotion.montecarlo import Normal, read_results, run_ensemble
from rigidmotion.montecarlo import planned as planned_module
from rigidmotion.montecarlo.executors import Executor, InProcessExecutor, ProcessExecutor
from rigidmotion.simulation.engines import compiled_unavailable

pytestmark = pytest.mark.skipif(compiled_unavailable() is not None, reason="a plan needs the compiled engine")

DISPERSIONS = {"body.mass": Normal(0.2), "environment.wind.velocities.2.0": Normal(2.0)}


class Recording(InProcessExecutor):
    """Runs the chunks in process and records what was prepared before the first one."""

    def __init__(self, inherits: bool) -> None:
        self._inherits = inherits
        self.prepared_before_first_chunk: list = []
        self.calls: list = []

    def inherits(self) -> bool:
        return self._inherits

    def imap_unordered(self, function, items):
        self.prepared_before_first_chunk = list(self.calls)
        yield from super().imap_unordered(function, items)


@pytest.mark.parametrize("inherits", [True, False])
def test_the_ensemble_prepares_its_workers_once_before_the_first_chunk_only_if_they_inherit_it(
    tmp_path, monkeypatch, inherits: bool
) -> None:
    executor = Recording(inherits)
    prepare = planned_module.prepare_workers

    def spy(task):
        executor.calls.append(task)
        return prepare(task)

    monkeypatch.setattr(planned_module, "prepare_workers", spy)
    out = run_ensemble(load_example("sounding-rocket"), DISPERSIONS, 10, 3, tmp_path / "mc.parquet",
                       executor=executor, chunk_size=4, progress=False)  # fmt: skip
    if inherits:
        [task] = executor.prepared_before_first_chunk
        assert task.plan is not None and task.indices == (0, 1, 2, 3)  # the first chunk's, with the plan
        assert executor.calls == [task]  # once for the ensemble, not per chunk
    else:
        assert executor.calls == []
    rows = read_results(out)
    assert list(rows["status"]) == ["ok"] * 10


def test_the_engine_loaded_before_the_fork_is_the_first_chunks_batch_engine(tmp_path, monkeypatch) -> None:
    # A batch's model is specialised to the kinds its bodies share: the engine loaded before
    # the fork must be that of the first chunk's batch call (its bodies' states and parameters),
    # not that of the nominal run alone.
    import numpy as np

    import rigidmotion.compiled
    import rigidmotion.compiled.batch as batch_module

    loaded, batches = [], []
    load, run = batch_module.engine_of_batch, rigidmotion.compiled.simulate_batch

    def load_spy(model, states, params, t_end, **options):
        loaded.append((model, np.array(states), np.array(params), t_end, options))
        return load(model, states, params, t_end, **options)

    def run_spy(model, states, params, t_end, **options):
        batches.append((model, np.array(states), np.array(params), t_end, options))
        return run(model, states, params, t_end, **options)

    monkeypatch.setattr(batch_module, "engine_of_batch", load_spy)
    monkeypatch.setattr(rigidmotion.compiled, "simulate_batch", run_spy)
    run_ensemble(load_example("sounding-rocket"), DISPERSIONS, 6, 3, tmp_path / "mc.parquet",
                 executor=Recording(True), chunk_size=4, progress=False)  # fmt: skip
    [(model, states, params, t_end, options)] = loaded
    first = batches[0]
    assert model is first[0] and t_end == first[3]
    assert states.shape == (4, first[1].shape[1]) and np.array_equal(states, first[1])
    assert np.array_equal(params, first[2])  # the drawn runs' parameters, not the nominal's
    assert options.pop("start_threads") is False and options == first[4]


def test_prepared_and_unprepared_ensembles_give_the_same_file(tmp_path) -> None:
    files = []
    for inherits in (True, False):
        out = tmp_path / f"{inherits}.parquet"
        run_ensemble(load_example("sounding-rocket"), DISPERSIONS, 6, 3, out, executor=Recording(inherits),
                     chunk_size=4, progress=False)  # fmt: skip
        files.append(out.read_bytes())
    assert files[0] == files[1]


def test_which_executors_inherit_what_this_process_loads() -> None:
    assert InProcessExecutor().inherits()
    assert not Executor().inherits()  # workers elsewhere (Dask, a custom pool): nothing reaches them
    import multiprocessing

    import numba

    try:
        numba.threading_layer()
        threads = True  # this process ran parallel code: its pool starts workers by forkserver
    except ValueError:
        threads = False
    pool = ProcessExecutor(1)
    forks = "fork" in multiprocessing.get_all_start_methods() and not threads
    assert pool.inherits() == forks  # forkserver and spawn workers start afresh
    try:
        assert list(pool.imap_unordered(abs, [-2])) == [2]
        assert not pool.inherits()  # its workers are running: what this process loads now stays here
    finally:
        pool.close()
