"""Reading numeric CSV files (thrust curves, atmosphere tables): one set of rules (private).

The rules, the same for every CSV file the library reads:

- the file is UTF-8, with or without a byte-order mark (``encoding="utf-8-sig"``);
- blank lines (only whitespace or empty cells) and lines whose first cell starts with
  ``#`` are skipped, explicitly;
- the first remaining row is a header when one of its cells is not a number (``inf``
  and ``nan`` are numbers: a first row holding them is data, and refused below);
- every other row must hold as many cells as the first row, each a finite number;
  anything else is refused with a :class:`~rigidmotion.errors.TableError` naming the
  file, the line number and a short excerpt of the line. No row is ever dropped.

>>> import pathlib, tempfile
>>> path = pathlib.Path(tempfile.mkdtemp()) / "motor.csv"
>>> _ = path.write_text("\\ufefftime,thrust\\n\\n0,100\\n1.5,0\\n", encoding="utf-8")
>>> table = read_numeric_csv(path)
>>> table.header, table.rows, table.lines
(('time', 'thrust'), [[0.0, 100.0], [1.5, 0.0]], [3, 4])
"""

from __future__ import annotations

import csv
import io
import math
import os
from dataclasses import dataclass
from pathlib import Path

from .errors import TableError

__all__ = ["EXCERPT_LENGTH", "NumericTable", "excerpt", "read_numeric_csv"]

#: Longest excerpt of a file's line that an error message quotes.
EXCERPT_LENGTH = 60


def excerpt(text: str, limit: int = EXCERPT_LENGTH) -> str:
    """``repr`` of the first ``limit`` characters of ``text`` (``...`` marks a cut).

    >>> excerpt("a" * 100, 5)
    "'aaaaa'..."
    """
    return repr(text[:limit]) + ("..." if len(text) > limit else "")


@dataclass(frozen=True)
class NumericTable:
    """The content of a numeric CSV file.

    Attributes
    ----------
    path : pathlib.Path
        The file read.
    header : tuple of str or None
        The header's cells (stripped), or None when the first row is data.
    rows : list of list of float
        The data rows, all of the same length, every value finite.
    lines : list of int
        The 1-based line number of each data row in the file.
    """

    path: Path
    header: tuple[str, ...] | None
    rows: list[list[float]]
    lines: list[int]

    def column(self, index: int) -> list[float]:
        """The values of column ``index`` (0-based)."""
        return [row[index] for row in self.rows]


def _number(cell: str) -> float | None:
    try:
        return float(cell)
    except ValueError:
        return None


def _refuse(path: Path, line: int, text: str, problem: str) -> TableError:
    return TableError(f"{path}:{line}: {problem} (line {excerpt(text)})")


def read_numeric_csv(
    path: str | os.PathLike[str], *, header: bool | None = None, min_columns: int = 1, expect: str = "",
    contents: bytes | None = None,
) -> NumericTable:
    """Read a numeric CSV file by the rules of this module.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    header : bool or None, optional
        True: the first row must be a header; False: there is none (a non-numeric first
        row is refused); None (default): a header when the first row is not numeric.
    min_columns : int, optional
        Fewest columns a row must have.
    expect : str, optional
        What a row should hold, for messages (e.g. ``"expected two numbers (time s,
        thrust N)"``).
    contents : bytes, optional
        The file's bytes, already read (then ``path`` only names it in messages): what a
        caller that hashes the bytes it read parses, so that the digest is of the data.

    Returns
    -------
    NumericTable

    Raises
    ------
    TableError
        The file cannot be read or decoded, or a row breaks the rules; the message
        names the file, the line number and quotes at most 60 characters of the line.
    """
    path = Path(path)
    try:
        opened = (open(path, newline="", encoding="utf-8-sig") if contents is None  # noqa: SIM115
                  else io.TextIOWrapper(io.BytesIO(contents), newline="", encoding="utf-8-sig"))  # fmt: skip
        with opened as handle:
            raw = _rows(handle)
    except UnicodeDecodeError as exc:
        raise TableError(f"{path}: not a UTF-8 text file (byte {exc.start}: {exc.reason})") from None
    except (OSError, csv.Error) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise TableError(f"{path}: cannot read the file: {reason}") from None
    names: tuple[str, ...] | None = None
    if raw and (header or (header is None and None in map(_number, raw[0][1]))):
        names = tuple(raw[0][1])
        raw = raw[1:]
    elif header:
        raise TableError(f"{path}: no header row found")
    width = len(names) if names is not None else (len(raw[0][1]) if raw else 0)
    if raw and width < min_columns:
        line, cells = raw[0]
        raise _refuse(path, line, ",".join(cells), f"expected at least {min_columns} columns, got {width}")
    rows, lines = [], []
    lead = f"{expect}: " if expect else ""
    for line, cells in raw:
        text = ",".join(cells)
        if len(cells) != width:
            raise _refuse(path, line, text, f"{lead}expected {width} values, got {len(cells)}")
        values = [_number(cell) for cell in cells]
        if None in values:
            j = values.index(None)
            where = f"column {names[j]!r} has a missing or non-numeric entry: " if names else ""
            raise _refuse(path, line, text, f"{lead}{where}value {excerpt(cells[j], 20)} is not a number")
        if not all(math.isfinite(v) for v in values):  # type: ignore[arg-type]
            raise _refuse(path, line, text, f"{lead}values must be finite (no inf or nan)")
        rows.append(values)
        lines.append(line)
    return NumericTable(path, names, rows, lines)  # type: ignore[arg-type]


def _rows(handle: object) -> list[tuple[int, list[str]]]:
    """``(line number, stripped cells)`` of each row that is not blank or a comment."""
    reader = csv.reader(handle)  # type: ignore[call-overload]
    out = []
    start = 1
    for row in reader:
        cells = [cell.strip() for cell in row]
        if any(cells) and not cells[0].startswith("#"):
            out.append((start, cells))
        start = reader.line_num + 1
    return out
