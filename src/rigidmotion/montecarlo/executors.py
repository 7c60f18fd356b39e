"""Executors: where the runs of an ensemble execute, behind one small interface.

An executor has one method, ``imap_unordered(function, items)``, which calls the
module-level ``function`` on every item and yields the results as they finish (in
any order), and ``close()``. Results never depend on the executor: every run carries
its own seed. Three are provided; another engine (Ray, MPI ...) needs only this
method.

>>> list(InProcessExecutor().imap_unordered(abs, [-1, -2]))
[1, 2]
"""

from __future__ import annotations

import importlib.util
import multiprocessing
import os
import signal
import sys
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import Any

from ..errors import InvalidTypeError, InvalidValueError

__all__ = ["DaskExecutor", "Executor", "InProcessExecutor", "ProcessExecutor", "get_executor"]


class Executor:
    """Interface of an executor (see the module docstring)."""

    def imap_unordered(self, function: Callable[[Any], Any], items: Iterable[Any]) -> Iterator[Any]:
        raise NotImplementedError  # pragma: no cover - abstract

    def close(self) -> None:
        """Release workers (no-op by default)."""

    def inherits(self) -> bool:
        """Whether the next ``imap_unordered`` runs in workers that inherit what this process has
        loaded by then (this process itself, or workers it has yet to fork): worth loading what
        every task needs first. False by default (workers elsewhere, or already running)."""
        return False

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class InProcessExecutor(Executor):
    """Runs every item in the calling process, in order (debugging, small ensembles)."""

    def imap_unordered(self, function: Callable[[Any], Any], items: Iterable[Any]) -> Iterator[Any]:
        for item in items:
            yield function(item)

    def inherits(self) -> bool:
        return True


def _ignore_interrupts() -> None:
    """Worker initializer: Ctrl-C is for the parent, which saves the finished runs."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _start_method() -> str:
    """``"fork"`` (workers inherit the parent: a script needs no ``__main__`` guard), unless this
    process already started numba's worker threads (it ran a compiled batch itself): forking a
    process that holds OpenMP threads is unsafe (GNU OpenMP terminates the child), so then
    ``"forkserver"``, whose workers re-import ``__main__`` (a script needs the guard)."""
    methods = multiprocessing.get_all_start_methods()
    numba = sys.modules.get("numba")
    if numba is not None and "forkserver" in methods:
        try:
            numba.threading_layer()  # raises ValueError while no parallel code has run
            return "forkserver"
        except ValueError:
            pass
    return "fork" if "fork" in methods else "spawn"


def _init_worker() -> None:
    """Process-worker initializer: ignore Ctrl-C, and one compiled-engine thread per process.

    The processes are the parallelism: a batch inside a worker runs its bodies on one
    thread, so ``workers`` processes use ``workers`` cores (not ``workers`` squared threads).
    """
    _ignore_interrupts()
    if importlib.util.find_spec("numba") is not None:
        import numba

        numba.set_num_threads(1)


class ProcessExecutor(Executor):
    """A pool of local worker processes (the default); ``workers`` defaults to the CPU count.

    At most ``2 * workers`` items are in flight, so a long ensemble does not queue
    every task at once and an interruption loses little. Workers ignore Ctrl-C
    (SIGINT): the parent handles it, cancels the queued items and does not wait
    for the running ones.
    """

    def __init__(self, workers: int | None = None) -> None:
        if workers is not None and (not isinstance(workers, int) or workers < 1):
            raise InvalidValueError(f"workers must be a positive integer, got {workers!r}")
        self.workers = workers or os.cpu_count() or 1
        self._pool: ProcessPoolExecutor | None = None

    def inherits(self) -> bool:
        """True until the pool starts, if it will fork its workers from this process."""
        return self._pool is None and _start_method() == "fork"

    def imap_unordered(self, function: Callable[[Any], Any], items: Iterable[Any]) -> Iterator[Any]:
        if self._pool is None:
            context = multiprocessing.get_context(_start_method())
            self._pool = ProcessPoolExecutor(self.workers, mp_context=context, initializer=_init_worker)
        try:
            yield from _bounded(self._pool.submit, function, items, 2 * self.workers)
        except BaseException:
            self._pool.shutdown(wait=False, cancel_futures=True)
            self._pool = None
            raise

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None


def _bounded(submit: Callable[..., Any], function: Callable[[Any], Any], items: Iterable[Any],
             limit: int) -> Iterator[Any]:  # fmt: skip
    pending: set[Any] = set()
    iterator = iter(items)
    try:
        for item in iterator:
            pending.add(submit(function, item))
            if len(pending) >= limit:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    yield future.result()
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                yield future.result()
    finally:
        for future in pending:
            future.cancel()


class DaskExecutor(Executor):
    """Runs items on a Dask cluster through a ``dask.distributed.Client``.

    Parameters
    ----------
    client : dask.distributed.Client or str
        A connected client, or a scheduler address such as ``"tcp://host:8786"``
        (then this executor opens and closes its own client).
    batch : int
        Items in flight per worker thread (default 2).
    """

    def __init__(self, client: Any, batch: int = 2) -> None:
        from dask.distributed import Client

        self._own = isinstance(client, str)
        if self._own:
            client = Client(client)
        if not isinstance(client, Client):
            raise InvalidTypeError(f"client must be a dask.distributed.Client or an address, got {client!r}")
        self.client = client
        self.batch = batch

    def imap_unordered(self, function: Callable[[Any], Any], items: Iterable[Any]) -> Iterator[Any]:
        from dask.distributed import as_completed

        threads = max(1, sum(self.client.nthreads().values()))
        limit = self.batch * threads
        iterator = iter(items)
        queue = as_completed()
        for item in iterator:
            queue.add(self.client.submit(function, item, pure=False))
            if queue.count() >= limit:
                break
        for future in queue:
            yield future.result()
            future.release()
            item = next(iterator, _END)
            if item is not _END:
                queue.add(self.client.submit(function, item, pure=False))

    def close(self) -> None:
        if self._own:
            self.client.close()


_END = object()


def get_executor(executor: Any = None, workers: int | None = None) -> Executor:
    """An executor from a name (``"inprocess"``, ``"processes"``, ``"dask"``), an Executor or None.

    None means local processes. ``"dask"`` needs a client: pass a ``DaskExecutor``.

    >>> type(get_executor("inprocess")).__name__
    'InProcessExecutor'
    """
    if executor is None or executor == "processes":
        return ProcessExecutor(workers)
    if executor == "inprocess":
        return InProcessExecutor()
    if isinstance(executor, Executor):
        return executor
    raise InvalidValueError(
        f"executor must be 'inprocess', 'processes', an Executor or a DaskExecutor(client), got {executor!r}"
    )
