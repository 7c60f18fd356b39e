"""``python -m rigidmotion`` and the ``rigidmotion`` script: the command line (see :mod:`rigidmotion.cli`)."""

from __future__ import annotations

import atexit
import contextlib
import os
import sys
import threading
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
    and error are flushed, a failure reported as a normal exit does (exit code 120). This is
    how :mod:`multiprocessing` ends its children. Where a thread that is not a daemon is
    still running (a caller's), the function returns the code instead, for a normal exit
    that waits for it. An exception propagates as usual (with the normal interpreter exit).
    ``rigidmotion.cli.main`` returns instead, for callers in a Python process.

    Output into a pipe whose reader has left (``rigidmotion methods | head``) ends with
    exit code 1 and no traceback (the Python documentation's "Note on SIGPIPE").
    """
    try:
        code = cli.main(argv)
    except BrokenPipeError:
        if not _stdout_is_closed():
            raise  # another pipe (a worker's, say): a real error
        _discard_stdout()
        code = 1
    if any(t.is_alive() and not t.daemon for t in threading.enumerate() if t is not threading.main_thread()):
        return code
    atexit._run_exitfuncs()  # the handlers a normal exit runs; os._exit would skip them
    os._exit(_flushed(code))


def _flushed(code: int) -> int:
    """Flush standard output and error; the exit code, as a normal exit would make it."""
    try:
        if sys.stdout is not None:  # None: started with standard output closed
            sys.stdout.flush()
    except BrokenPipeError:  # the reader left after the last write
        _discard_stdout()
        code = code or 1
    except OSError as exc:  # a full disk, say: reported, not a silent success
        with contextlib.suppress(OSError, ValueError, AttributeError):
            sys.stderr.write(f"rigidmotion: could not write the output: {exc}\n")
        code = 120
    with contextlib.suppress(OSError, ValueError, AttributeError):
        sys.stderr.flush()
    return code


def _discard_stdout() -> None:
    """Send what is left of standard output nowhere, so that no later flush fails."""
    os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())


def _stdout_is_closed() -> bool:
    """Whether standard output is a pipe whose reader has left.

    A failed write empties Python's buffer, so trying again proves nothing; the pipe
    itself says it: ``poll`` reports ``POLLERR`` on a pipe with no reader (POSIX). Where
    ``poll`` does not exist (Windows), a broken pipe is taken to be standard output's.
    """
    import select

    if sys.stdout is None:
        return False
    if not hasattr(select, "poll"):
        return True
    poller = select.poll()
    poller.register(sys.stdout.fileno(), select.POLLOUT)
    return any(events & select.POLLERR for _, events in poller.poll(0))

if __name__ == "__main__":
    sys.exit(main())
