"""The writer lock of an unfinished ensemble (private).

The lock is a file created atomically (``O_CREAT | O_EXCL``) holding the writer's
pid, host and a random token. A second writer finds it and is refused. A lock
whose pid is not alive on this host is stale (its writer crashed or was killed):
it is taken over with a warning. A lock from another host cannot be checked and is
never taken over: the message says how to remove it by hand.

Taking over renames the stale lock to a unique name first and checks that the
renamed file is still the stale one, so two processes that find the same stale
lock cannot both take it.
"""

from __future__ import annotations

import contextlib
import json
import os
import socket
import uuid
import warnings
from pathlib import Path

from ..errors import InvalidValueError

__all__ = ["EnsembleLock", "EnsembleLockedError"]


class EnsembleLockedError(InvalidValueError):
    """Another process is writing this ensemble."""


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # exists, owned by someone else
        return True
    return True


class EnsembleLock:
    """An exclusive writer lock on ``path`` (use as a context manager)."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self.token = uuid.uuid4().hex
        self._held = False

    def _content(self) -> str:
        return json.dumps({"pid": os.getpid(), "host": socket.gethostname(), "token": self.token})

    def _create(self) -> bool:
        try:
            fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            return False
        with os.fdopen(fd, "w") as handle:
            handle.write(self._content())
        self._held = True
        return True

    def _holder(self) -> tuple[dict | None, str]:
        try:
            text = self.path.read_text()
        except FileNotFoundError:
            return None, ""
        try:
            holder = json.loads(text)
            int(holder["pid"]), str(holder["host"])
        except (ValueError, KeyError, TypeError):
            return {}, text
        return holder, text

    def acquire(self) -> None:
        """Take the lock, or raise :class:`EnsembleLockedError` naming the holder."""
        for _ in range(3):
            if self._create():
                return
            holder, text = self._holder()
            if holder is None:  # released meanwhile
                continue
            if not holder:
                raise EnsembleLockedError(
                    f"the lock file {self.path} is unreadable ({text[:40]!r}); if no other process is "
                    "writing this ensemble, delete it and rerun"
                )
            pid, host = int(holder["pid"]), str(holder["host"])
            if host != socket.gethostname() or _alive(pid):
                raise EnsembleLockedError(
                    f"another process (pid {pid} on host {host!r}) is writing this ensemble (lock file "
                    f"{self.path}); wait for it to finish, or, if it is gone, delete the lock file and rerun"
                )
            if self._take_over(text):
                warnings.warn(f"took over the stale lock {self.path} of pid {pid} (not running on {host})",
                              RuntimeWarning, stacklevel=3)  # fmt: skip
                return
        raise EnsembleLockedError(f"could not take the lock {self.path}: other processes compete for it")

    def _take_over(self, stale_text: str) -> bool:
        aside = self.path.with_name(f"{self.path.name}.stale-{uuid.uuid4().hex[:8]}")
        try:
            os.rename(self.path, aside)
        except FileNotFoundError:
            return self._create()
        if aside.read_text() != stale_text:  # someone else's fresh lock: put it back
            with contextlib.suppress(FileExistsError):
                os.link(aside, self.path)
            aside.unlink()
            return False
        aside.unlink()
        return self._create()

    def release(self) -> None:
        """Remove the lock if this object holds it (and it is still ours)."""
        if not self._held:
            return
        self._held = False
        holder, _ = self._holder()
        if holder and holder.get("token") == self.token:
            self.path.unlink(missing_ok=True)

    def __enter__(self) -> EnsembleLock:
        self.acquire()
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()
