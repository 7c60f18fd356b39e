"""Batch integration: many independent bodies in one call, in parallel over the cores.

Every body has its own initial state, parameter vector, adaptive steps, events and
output, in parallel over the cores (one thread per core; set ``NUMBA_NUM_THREADS`` or
``numba.set_num_threads`` to change it). Every body's result is bit-identical to running
it alone through :func:`~rigidmotion.compiled.simulate_compiled`:

- an adaptive run goes through the very loop of ``simulate_compiled``, one body per
  ``prange`` iteration;
- a fixed-step run (all bodies share their steps) advances blocks of :data:`LANES`
  bodies in lockstep, stage by stage, so that a thread interleaves the dependent chains
  of a block's bodies (one body's step alone keeps the core waiting on latencies); each
  body's stage, record and event search is the single-body loop's own code on that
  body's rows, so it computes the same float operations in the same order.

>>> from rigidmotion.compiled import GROUND_IMPACT, StandardModel, simulate_batch, standard_model
>>> p = StandardModel(mass=1.0).vector()
>>> states = [[0, 0, 0, 30, 0, vz] for vz in (10.0, 20.0, 40.0)]
>>> res = simulate_batch(standard_model, states, p, 100.0, six_dof=False, method="RK4", dt=0.01,
...                      events=[GROUND_IMPACT], record_steps=False, progress=False)
>>> [round(float(t), 6) for t in res.end_times]          # 2 vz / g
[2.039432, 4.078865, 8.15773]
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from ..errors import InvalidTypeError, InvalidValueError
from ._loop import Features
from ._options import RunOptions, prepare
from .api import CompiledResult, bound_arguments, raise_failure, result_of
from .engine import STATUS, make_engine
from .kinds import specialised

__all__ = ["LANES", "BatchResult", "engine_of_batch", "pad_parameters", "simulate_batch"]

#: Bodies a thread advances in lockstep in a fixed-step batch. The speed-up over one body at
#: a time comes from the core overlapping the bodies' independent chains, and from the stage
#: sums running over the whole block's row (longer rows, fewer passes per body);
#: ``benchmarks/bench_batch.py --lanes`` measures the choices (RK4 point masses, 1 thread, CPU
#: time per body-step: 16 lanes 39-41 ns, 8 lanes 44-47 ns, 32 lanes 40-43 ns, 4 lanes 54-58 ns).
LANES = 16


@dataclass(frozen=True)
class BatchResult:
    """Outputs of a batch: one :class:`~rigidmotion.compiled.CompiledResult` per body.

    The engine returns every body's rows stacked in one array (``rows``; body ``i``'s are
    ``rows[row_starts[i]:row_starts[i + 1]]``, columns ``t, state, probes``) and likewise
    its events (``event_rows``, ``event_starts``); a body's :class:`CompiledResult` is made
    from views of them when asked for, and ``final_states`` and ``end_times`` are read from
    them directly, so a batch of N bodies costs no N Python objects unless you ask for them.

    A body whose integration fails does not stop the others: its ``reasons`` entry
    names the failure (``"min_step"``, ``"non_finite"``, ``"max_steps"`` ...) and its
    result ends where it stopped; :meth:`raise_failures` raises the first one.

    The arrays are read-only, and so are the views of them in every body's
    :class:`CompiledResult`: the bodies share the buffers, so a write into one body's
    ``states`` would change what the batch and every other holder of that result read
    (NumPy raises ``ValueError: assignment destination is read-only``). Take a copy
    (``np.array(result.states)``) to own one; ``final_states``, ``end_times`` and
    ``status`` are new arrays already.
    """

    rows: np.ndarray
    row_starts: np.ndarray
    event_rows: np.ndarray
    event_starts: np.ndarray
    info: np.ndarray
    options: RunOptions

    def __len__(self) -> int:
        return self.info.shape[0]

    def __getitem__(self, i: int) -> CompiledResult:
        return self.results[i]

    @property
    def status(self) -> np.ndarray:
        """The :class:`~rigidmotion.integrate.control.Status` code each run ended with, shape (N,)."""
        return self.info[:, 0].astype(np.int64)

    @property
    def reasons(self) -> list[str]:
        """Why each run stopped (``"t_end"``, ``"event"``, ``"max_steps"`` ...)."""
        return [STATUS[int(s)] for s in self.status]

    @property
    def _n_state(self) -> int:
        return self.options.state.shape[1]

    @property
    def end_times(self) -> np.ndarray:
        """The last recorded time of every run, shape (N,)."""
        return self.rows[self.row_starts[1:] - 1, 0]

    @property
    def final_states(self) -> np.ndarray:
        """The last recorded state of every run, shape (N, 13 or 6)."""
        return self.rows[self.row_starts[1:] - 1, 1 : 1 + self._n_state]

    @cached_property
    def results(self) -> list[CompiledResult]:
        """Every run as a :class:`~rigidmotion.compiled.CompiledResult` (made once, on first use)."""
        return [self._make(i) for i in range(len(self))]

    def _make(self, i: int) -> CompiledResult:
        rows = self.rows[self.row_starts[i] : self.row_starts[i + 1]]
        events = self.event_rows[self.event_starts[i] : self.event_starts[i + 1]]
        return result_of(rows, events, self.info[i], self._n_state)

    def result(self, i: int) -> CompiledResult:
        """Run ``i`` as a :class:`~rigidmotion.compiled.CompiledResult`."""
        return self.results[i]

    def raise_failures(self) -> None:
        """Raise the library error of the first failed body, as :func:`simulate_compiled` would."""
        for row in self.info:
            raise_failure(row, self.options)

    def trajectory(self, i: int) -> Any:
        """Run ``i`` as a :class:`~rigidmotion.simulation.Trajectory`."""
        return self.results[i].trajectory()

    def trajectories(self) -> list[Any]:
        """Every run as a :class:`~rigidmotion.simulation.Trajectory`."""
        return [r.trajectory() for r in self.results]


def pad_parameters(vectors: Any) -> np.ndarray:
    """Stack parameter vectors of different lengths into one (N, P) array, zero-padded.

    >>> pad_parameters([[1.0], [2.0, 3.0]]).tolist()
    [[1.0, 0.0], [2.0, 3.0]]
    """
    rows = [np.asarray(v, dtype=np.float64).ravel() for v in vectors]
    out = np.zeros((len(rows), max(r.size for r in rows)))
    for i, r in enumerate(rows):
        out[i, : r.size] = r
    return out


def _batch_parameters(params: Any, n: int) -> np.ndarray:
    try:
        p = np.asarray(params, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidTypeError(f"params must be an array of real numbers, got {params!r}") from None
    if p.ndim == 1:
        p = np.broadcast_to(p, (n, p.size))
    if p.ndim != 2 or p.shape[0] != n:
        raise InvalidValueError(f"params must have shape (P,) or ({n}, P), got shape {p.shape}")
    if not np.all(np.isfinite(p)):
        raise InvalidValueError("params must be finite")
    return np.ascontiguousarray(p)


def simulate_batch(model: Any, states: Any, params: Any, t_end: float, *, probes: Any = None,
                   n_probes: int = 0, events: Any = None, output_times: Any = None,
                   record_steps: bool = True, six_dof: bool = True, t0: float = 0.0, method: str = "RK45",
                   dt: float | None = None, rtol: Any = 1e-6, atol: Any = 1e-9, norm: str = "rms",
                   min_step: float = 0.0, max_step: float = math.inf, controller: Any = None,
                   max_steps: int = 1_000_000, progress: bool = True) -> BatchResult:  # fmt: skip
    """Integrate N bodies with the compiled ``model``, in parallel.

    Parameters
    ----------
    states : array_like, shape (N, 13) or (N, 6)
        Initial states (see :func:`~rigidmotion.compiled.simulate_compiled`).
    params : array_like, shape (P,) or (N, P)
        One parameter vector for all bodies, or one row per body (use
        :func:`pad_parameters` for vectors of different lengths).
    t_end, probes, n_probes, events, output_times, record_steps, six_dof, t0, method, dt, rtol, atol, \
norm, min_step, max_step, controller, max_steps, progress
        As for :func:`~rigidmotion.compiled.simulate_compiled` (the same for every body).
        ``record_steps=False`` keeps only the start, the output times, the events and the end.
        A fixed-step ``method`` runs the bodies in lockstep blocks (see the module docstring).

    Returns
    -------
    BatchResult
        Failures are reported per body (see :class:`BatchResult`), not raised.

    The engine is the one of the parts of the loop the run needs (step control, events,
    output times: :class:`~rigidmotion.compiled.Features`), or one already loaded that
    covers them, as for :func:`~rigidmotion.compiled.simulate_compiled`.
    """
    options = prepare(states, t_end, six_dof=six_dof, n_probes=n_probes, events=events,
                      output_times=output_times, record_steps=record_steps, t0=t0, method=method, dt=dt,
                      rtol=rtol, atol=atol, norm=norm, min_step=min_step, max_step=max_step,
                      controller=controller, max_steps=max_steps, batch=True)  # fmt: skip
    p = _batch_parameters(params, options.state.shape[0])
    _, dispatcher, arguments = _entry(model, probes, options, p, progress)
    out = dispatcher(*arguments)
    for array in out:
        array.flags.writeable = False  # the engine's own new arrays, shared by the bodies' results
    return BatchResult(*out, options)


def _entry(model: Any, probes: Any, options: RunOptions, p: np.ndarray,
           progress: bool) -> tuple[Any, Any, tuple[Any, ...]]:  # fmt: skip
    """``(engine, entry point, arguments)``: the engine module and jitted batch entry that run
    ``options`` (with the parameters ``p``), and the arguments of the call."""
    spec = options.spec
    six_dof = bool(options.state.shape[1] == 13)
    model = specialised(model, p, six_dof)  # the bodies share their kinds: the model with them fixed
    probes = None if probes is None else specialised(probes, p, six_dof)
    lockstep = not spec.adaptive  # a fixed step: every body steps from t0 by dt
    entry = "integrate_lanes" if lockstep else "integrate_batch"
    engine = make_engine(model, six_dof, probes, progress=progress, entry=entry, needs=Features.of(spec))
    arguments = (options.state, p, spec, options.config, options.tableau)
    return engine, getattr(engine, entry), (*arguments, LANES) if lockstep else arguments


def engine_of_batch(model: Any, states: Any, params: Any, t_end: float, *, start_threads: bool = True,
                    **options: Any) -> Any:  # fmt: skip
    """The engine module that ``simulate_batch(model, states, params, t_end, **options)`` runs on,
    loaded without running it.

    ``start_threads=True``: with the machine code of its batch entry point loaded (compiled,
    on the first run ever); loading parallel code starts numba's worker threads, as a batch
    does. ``start_threads=False``: everything of a first batch in a process that starts no
    thread: the engine module imported and numba's compiler initialized (its typing and
    target registries: about 0.4 s of CPU, most of a first batch's load time); the entry
    point's code (about 0.05 s) is loaded, or compiled on the first run ever, by the first
    batch. For a process about to fork workers, which inherit what it loaded: a process
    whose numba threads run cannot fork safely (see :mod:`rigidmotion.montecarlo.executors`).

    >>> from rigidmotion.compiled import StandardModel, standard_model
    >>> engine = engine_of_batch(standard_model, [[0, 0, 0, 30, 0, 40]], StandardModel(mass=1.0).vector(),
    ...                          10.0, six_dof=False, method="RK4", dt=0.01, progress=False)
    >>> bool(engine.integrate_lanes.signatures)  # a fixed-step batch's entry point is loaded
    True
    """
    arguments = bound_arguments(simulate_batch, "engine_of_batch", model, states, params, t_end, **options)
    names = ("model", "states", "params", "probes", "progress")
    model, states, params, probes, progress = (arguments.pop(k) for k in names)
    checked = prepare(states, arguments.pop("t_end"), **arguments, batch=True)
    p = _batch_parameters(params, checked.state.shape[0])
    engine, dispatcher, entry_arguments = _entry(model, probes, checked, p, progress)
    if start_threads:  # the signature a call with these arguments compiles, or loads from the disk cache
        dispatcher.compile(tuple(dispatcher.typeof_pyval(a) for a in entry_arguments))
    else:  # what loading any compiled function does first, once per process (numba's own contexts)
        dispatcher.typingctx.refresh()
        dispatcher.targetctx.refresh()
    return engine
