"""Which engine a batch runs on, loading it before a fork, and the read-only results of a batch."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("numba")

from rigidmotion.compiled import (
    ALL_FEATURES,
    Features,
    StandardModel,
    make_engine,
    pad_parameters,
    simulate_batch,
    standard_model,
)
from rigidmotion.compiled.batch import LANES, engine_of_batch
from rigidmotion.compiled.engine import forget_engines

#: Longest wall time one engine's cold compile took on this machine class: about 9 minutes at a
#: load average of 7-8 on 2 cores (the session notes; 15-70 s of CPU time, a quarter of a core).
COLD_COMPILE_WALL_S = 540.0


def child_environment() -> dict[str, str]:
    """This process's environment for a child Python, with the rigidmotion under test first on its
    path (absolute: a relative entry would name another folder from the child's working directory,
    and an installed copy would be imported instead)."""
    import rigidmotion

    package_root = str(Path(rigidmotion.__file__).resolve().parents[1])
    inherited = [str(Path(p).resolve()) for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    return {**os.environ, "PYTHONPATH": os.pathsep.join([package_root, *inherited])}


def _bodies(n: int) -> tuple[np.ndarray, np.ndarray]:
    """3-DoF bodies thrown at different speeds, with drag constant or tabulated in Mach."""
    states = np.array([[0.0, 0.0, 1.0, 30.0 + i, 0.0, 20.0 + 3.0 * i] for i in range(n)])
    params = [StandardModel(mass=1.0 + 0.1 * i, cd=0.3 if i % 2 else ([0.0, 1.0], [0.3, 0.5]),
                            area=0.01).vector() for i in range(n)]  # fmt: skip
    return states, pad_parameters(params)


@pytest.mark.parametrize(("method", "dt", "needs", "entry"), [
    ("RK4", 0.02, Features(False, False, False), "integrate_lanes"),
    ("RK45", None, Features(True, False, False), "integrate_batch"),
])  # fmt: skip
def test_a_batch_runs_on_the_engine_of_its_features_with_the_full_engines_results(
    method: str, dt: float | None, needs: Features, entry: str
) -> None:
    forget_engines()  # no engine with more parts loaded, which a batch would take (it covers the run)
    states, params = _bodies(LANES + 3)
    options = {"six_dof": False, "method": method, "dt": dt, "progress": False}
    batch = simulate_batch(standard_model, states, params, 4.0, **options)
    engine = engine_of_batch(standard_model, states, params, 4.0, start_threads=False, **options)
    assert engine is make_engine(standard_model, False, needs=needs, progress=False)
    assert engine.__name__.split("_")[-2] == "3" + needs.code()
    # The engine of every part runs the same float operations on these runs (a part that is off
    # is one the run never enters): the very same arrays, bit for bit.
    full = make_engine(standard_model, False, needs=ALL_FEATURES, entry=entry, progress=False)
    assert full is not engine
    o = batch.options
    arguments = (o.state, params, o.spec, o.config, o.tableau)
    arguments += (LANES,) if entry == "integrate_lanes" else ()
    rows, row_starts, events, event_starts, info = getattr(full, entry)(*arguments)
    for mine, theirs in zip((batch.rows, batch.row_starts, batch.event_rows, batch.event_starts, batch.info),
                            (rows, row_starts, events, event_starts, info), strict=True):  # fmt: skip
        np.testing.assert_array_equal(mine, theirs)


def test_batch_results_are_read_only_and_a_write_corrupts_nothing() -> None:
    states, params = _bodies(4)
    batch = simulate_batch(standard_model, states, params, 3.0, six_dof=False, method="RK4", dt=0.05,
                           progress=False)  # fmt: skip
    before = batch.rows.copy()
    first, second = batch.result(0), batch.result(1)
    other_states = second.states.copy()
    for array in (first.states, first.t, first.probes, first.event_states, batch.rows, batch.info):
        with pytest.raises(ValueError, match="read-only"):
            array[...] = 0.0
    np.testing.assert_array_equal(batch.rows, before)
    np.testing.assert_array_equal(batch.result(1).states, other_states)
    # Arrays computed on request are the caller's own, as is a copy of a view.
    mine = np.array(first.states)
    mine[0, 0] = 123.0
    finals = batch.final_states
    finals[:] = -1.0
    np.testing.assert_array_equal(batch.rows, before)
    assert first.trajectory().t.shape == first.t.shape  # a Trajectory takes the read-only views


def test_loading_a_batch_engine_before_a_fork_starts_no_thread_and_the_fork_inherits_it(tmp_path) -> None:
    # A fresh process: in this one, numba's threads may already run (other tests ran batches).
    code = textwrap.dedent("""
        import multiprocessing, sys
        import numba, numpy as np
        from rigidmotion.compiled import StandardModel, make_engine, simulate_batch, standard_model
        from rigidmotion.compiled.batch import engine_of_batch
        from rigidmotion.compiled.kinds import specialised
        from rigidmotion.montecarlo.executors import ProcessExecutor

        states = np.array([[0.0, 0.0, 1.0, 30.0, 0.0, 20.0 + k] for k in range(3)])
        p = StandardModel(mass=1.0, cd=0.3, area=0.01).vector()
        options = dict(six_dof=False, method="RK4", dt=0.02, progress=False)
        registries = "numba.np.linalg"  # imported by numba's target registries, not by importing numba
        assert registries not in sys.modules
        engine = engine_of_batch(standard_model, states, p, 4.0, start_threads=False, **options)
        assert registries in sys.modules  # numba's compiler is initialized: the fork inherits it
        try:
            numba.threading_layer()
            sys.exit("numba's threads were started: forking is unsafe")
        except ValueError:
            pass  # not started
        assert ProcessExecutor(2).inherits(), "the executor would not fork from this process"

        def child(queue):
            # The module is the parent's (memoized), and the batch runs in the child. A batch
            # runs the model specialised to its bodies' kinds (rigidmotion.compiled.kinds).
            model = specialised(standard_model, p, False)
            queue.put((make_engine(model, False, needs=engine_features, progress=False) is engine,
                       simulate_batch(standard_model, states, p, 4.0, **options).rows.tolist()))

        from rigidmotion.compiled import Features
        engine_features = Features(False, False, False)
        context = multiprocessing.get_context("fork")
        queue = context.Queue()
        worker = context.Process(target=child, args=(queue,))
        worker.start()
        same, rows = queue.get(timeout=%(timeout)r)
        worker.join()
        assert same and worker.exitcode == 0
        assert rows == simulate_batch(standard_model, states, p, 4.0, **options).rows.tolist()
        print("ok")
    """) % {"timeout": COLD_COMPILE_WALL_S}
    # The child may compile the engine's entry cold, then its fork runs it: one compile at most.
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path,
                            env=child_environment(), timeout=COLD_COMPILE_WALL_S + 60.0)  # fmt: skip
    assert result.returncode == 0 and result.stdout.strip() == "ok", result.stderr


def test_engine_of_batch_takes_the_arguments_of_simulate_batch() -> None:
    from rigidmotion.errors import InvalidTypeError

    states, params = _bodies(2)
    with pytest.raises(InvalidTypeError, match="engine_of_batch takes the arguments of simulate_batch"):
        engine_of_batch(standard_model, states, params, 1.0, six_dof=False, method="RK4", dt=0.1, step=3)
