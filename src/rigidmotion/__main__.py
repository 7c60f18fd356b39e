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
    code = cli.main(argv)
    atexit._run_exitfuncs()  # the handlers a normal exit runs; os._exit would skip them
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(OSError, ValueError):  # a closed pipe: nothing more can be written
            stream.flush()
    os._exit(code)


if __name__ == "__main__":
    sys.exit(main())
