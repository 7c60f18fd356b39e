"""``python -m rigidmotion`` and the ``rigidmotion`` script: the command line (see :mod:`rigidmotion.cli`)."""

from __future__ import annotations

import atexit
import contextlib
import os
import sys
from collections.abc import Sequence

from . import cli

__all__ = ["main"]


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line (:func:`rigidmotion.cli.main`) and end the process with its exit code.

    The process ends without the interpreter's module teardown: once numba's compiler is
    loaded, tearing down its objects takes about 0.6 s, after the command has finished,
    written and closed every file (each written atomically, and closed before it is moved
    into place) and shut its worker pools down. What a normal exit does before the
    teardown still runs: the ``atexit`` handlers (logging's flush, ``weakref.finalize``
    clean-ups, coverage's data file; together well under 1 ms here), then standard output
    and error are flushed. This is how :mod:`multiprocessing` ends its children. An
    exception propagates as usual (with the normal interpreter exit).
    ``rigidmotion.cli.main`` returns instead, for callers in a Python process.
    """
    try:
        code = cli.main(argv)
    except BrokenPipeError:
        if not _stdout_is_closed():
            raise  # another pipe (a worker's, say): a real error
        # The reader of our output left (``rigidmotion methods | head``): what is left of it
        # goes nowhere, without a traceback (the Python documentation's recipe, "Note on SIGPIPE").
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        code = 1
    atexit._run_exitfuncs()  # the handlers a normal exit runs; os._exit would skip them
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(OSError, ValueError):  # a closed pipe: nothing more can be written
            stream.flush()
    os._exit(code)


def _stdout_is_closed() -> bool:
    """Whether standard output is a pipe whose reader has left.

    A failed write empties Python's buffer, so trying again proves nothing; the pipe
    itself says it: ``poll`` reports ``POLLERR`` on a pipe with no reader (POSIX). Where
    ``poll`` does not exist (Windows), a broken pipe is taken to be standard output's.
    """
    import select

    if not hasattr(select, "poll"):
        return True
    poller = select.poll()
    poller.register(sys.stdout.fileno(), select.POLLOUT)
    return any(events & select.POLLERR for _, events in poller.poll(0))

if __name__ == "__main__":
    sys.exit(main())
