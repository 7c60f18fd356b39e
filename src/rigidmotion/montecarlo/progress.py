"""Progress of an ensemble: runs done, failed, rate and estimated time left.

On a terminal a tqdm bar (when tqdm is installed); otherwise plain lines, at most
one every 10 % of the runs or every 10 s, whichever comes first, and a last one at
the end. The rate and the estimate count only the runs of this session (a resumed
ensemble does not look faster than it is).

>>> import io
>>> out = io.StringIO()
>>> p = EnsembleProgress(total=4, already=2, stream=out, bar=False, clock=iter(range(100)).__next__)
>>> p.update({"status": "ok"}); p.update({"status": "failed"}); p.close()
>>> print(out.getvalue().strip().splitlines()[-1])
montecarlo: 4/4 runs (1 failed), 0.50 runs/s, done in 4 s
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import Any, TextIO

__all__ = ["EnsembleProgress"]


def _duration(seconds: float) -> str:
    seconds = max(0.0, seconds)
    if seconds < 60:
        return f"{seconds:.0f} s"
    if seconds < 3600:
        return f"{seconds // 60:.0f} min {seconds % 60:02.0f} s"
    return f"{seconds // 3600:.0f} h {seconds % 3600 // 60:02.0f} min"


class EnsembleProgress:
    """Shows the progress of ``total`` runs of which ``already`` were done before.

    Parameters
    ----------
    total, already : int
        Runs of the ensemble, and runs recorded before this session.
    stream : file, optional
        Where to write (default: standard error).
    bar : bool, optional
        A tqdm bar (default: when ``stream`` is a terminal and tqdm is installed).
    every_fraction, every_seconds : float
        Plain lines: at most one per this fraction of the runs or these seconds.
    clock : callable
        Seconds (monotonic); replaceable in tests.
    """

    def __init__(self, total: int, already: int = 0, stream: TextIO | None = None, bar: bool | None = None,
                 every_fraction: float = 0.1, every_seconds: float = 10.0,
                 clock: Callable[[], float] = time.monotonic) -> None:  # fmt: skip
        self.total, self.already = int(total), int(already)
        self.stream = stream if stream is not None else sys.stderr
        self.clock = clock
        self.done = self.failed = 0
        self.every_runs = max(1, round(every_fraction * max(total - already, 1)))
        self.every_seconds = every_seconds
        self.start = clock()
        self._last_time, self._last_done = self.start, 0
        self._bar = self._make_bar() if (bar if bar is not None else _is_terminal(self.stream)) else None

    def _make_bar(self) -> Any:
        try:
            from tqdm import tqdm
        except ImportError:
            return None
        return tqdm(total=self.total, initial=self.already, unit="run", desc="montecarlo", file=self.stream,
                    dynamic_ncols=True, smoothing=0.1)  # fmt: skip

    def line(self) -> str:
        """The current state as one line."""
        count = self.already + self.done
        elapsed = self.clock() - self.start
        rate = self.done / elapsed if elapsed > 0 else 0.0
        text = f"montecarlo: {count}/{self.total} runs ({self.failed} failed), {rate:.2f} runs/s"
        if count >= self.total:
            return f"{text}, done in {_duration(elapsed)}"
        eta = f"ETA {_duration((self.total - count) / rate)}" if rate > 0 else "ETA unknown"
        return f"{text}, {eta}"

    def update(self, row: dict[str, Any]) -> None:
        """Count one finished row."""
        self.done += 1
        self.failed += row.get("status") != "ok"
        if self._bar is not None:
            self._bar.update(1)
            self._bar.set_postfix(failed=self.failed, refresh=False)
            return
        now = self.clock()
        if self.done - self._last_done >= self.every_runs or now - self._last_time >= self.every_seconds:
            self._last_time, self._last_done = now, self.done
            if self.already + self.done < self.total:
                print(self.line(), file=self.stream, flush=True)

    def note(self, text: str) -> None:
        """One line about the ensemble (``montecarlo: <text>``), above the bar when there is one."""
        line = f"montecarlo: {text}"
        if self._bar is not None:
            self._bar.write(line, file=self.stream)
        else:
            print(line, file=self.stream, flush=True)

    def close(self) -> None:
        """Close the bar, or print the last line."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None
        elif self.done:
            print(self.line(), file=self.stream, flush=True)


def _is_terminal(stream: Any) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False
