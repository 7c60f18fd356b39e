"""Reference values of the NASA 6-DoF check-cases, shipped with the package.

NASA/TM-2015-218675 (*Check-Cases for Verification of 6-Degree-of-Freedom Flight
Vehicle Simulations*, NESC, 2015) had several independent simulators fly the same
cases; their agreement is the reference. ``rigidmotion/earth/data/nesc_case_NN.csv.gz``
(``NN`` = ``01`` ... ``11``, ``13p1`` ... ``13p4``, the study's file labels) condense the
published time histories of every simulator of cases 1-11 and 13.1-13.4 into, every
1 s and for each quantity the simulators share with our trajectories, the median across
the simulators, the minimum, the maximum, the spread (max - min), the number of
simulators and their labels. They were derived by ``scripts/make_nesc_tables.py``; the
method, the source files (with SHA-256 digests) and the published values left out (with
the evidence) are in each table's ``#`` header and in ``data/README.md``.

Cases are named by their study labels: ``1`` ... ``11`` (ints or strings) and ``"13.1"``
... ``"13.4"``. Quantities carry the study's names and English units
(``altitudeMsl_ft``, ``feVelocity_ft_s_X/Y/Z``, ``bodyAngularRateWrtEi_deg_s_Roll``, ...;
:data:`rigidmotion.verify.STUDY_COLUMNS`), plus ``attitudeQuaternionWrtNed_W/X/Y/Z``
(body-to-NED; the median is the normalized component-wise median, the reference
attitude) and ``attitudeAngleFromReference_deg`` (each simulator's angle from it), and
``eiPositionDistanceToFarthest_ft``, ``gePositionDistanceToFarthest_ft`` and
``eiVelocityDistanceToFarthest_ft_s`` (each simulator's distance to the farthest other one's
vector: their maximum is the diameter of the simulators' vectors).

Examples
--------
>>> table = load_nesc_reference(1)
>>> table.times[:3], table.times[-1]
((0.0, 1.0, 2.0), 30.0)
>>> ref = table.value("altitudeMsl_ft", 30.0)
>>> round(ref.median, 3), ref.count, round(ref.spread, 5)
(15598.904, 6, 0.00208)
>>> load_nesc_reference("13.1").simulators
('02', '04', '05')
"""

from __future__ import annotations

import csv
import gzip
import io
import math
from importlib import resources
from typing import NamedTuple

from .._validation import finite_float
from ..errors import InvalidTypeError, InvalidValueError, TableError, UnknownNameError
from ..quaternion import Quaternion

__all__ = [
    "NescReferenceTable",
    "ReferenceValue",
    "has_nesc_reference",
    "load_nesc_reference",
    "nesc_case_label",
    "nesc_file_label",
    "nesc_reference_cases",
]

_COLUMNS = ("time_s", "quantity", "count", "median", "min", "max", "spread", "simulators")
_CASES = ("1", "2", "3", "4", "5", "6", "7", "8", "9", "10", "11", "13.1", "13.2", "13.3", "13.4")
# The tables print times as exact decimals (0.0, 1.0, ...); a requested time matches
# within this tolerance, which absorbs a time reached by summing steps (e.g. 300 x 0.1 s).
_TIME_TOLERANCE = 1e-6


class ReferenceValue(NamedTuple):
    """One quantity at one time, across the published simulators."""

    median: float
    minimum: float
    maximum: float
    spread: float
    """``maximum - minimum``."""
    count: int
    """Number of simulators that provide the quantity."""
    simulators: tuple[str, ...]
    """Their anonymized labels, e.g. ``("01", "02", "04", "06")``."""


class NescReferenceTable:
    """The reference values of one check-case (read-only).

    Build it with :func:`load_nesc_reference`.
    """

    __slots__ = ("_case", "_header", "_quantities", "_times", "_values")

    def __init__(self, case: str, header: tuple[str, ...], values: dict[tuple[float, str], ReferenceValue]):
        self._case = case
        self._header = header
        self._values = dict(values)
        self._times = tuple(sorted({t for t, _ in values}))
        self._quantities = tuple(dict.fromkeys(q for _, q in values))

    @property
    def case(self) -> str:
        """The check-case label (``"1"`` ... ``"11"``, ``"13.1"`` ... ``"13.4"``)."""
        return self._case

    @property
    def simulators(self) -> tuple[str, ...]:
        """Every simulator that contributes to the table, sorted (e.g. ``("01", "02", "04")``)."""
        return tuple(sorted({s for ref in self._values.values() for s in ref.simulators}))

    @property
    def exclusions(self) -> tuple[str, ...]:
        """The published values left out of the table, each with its reason (header lines)."""
        return tuple(line for line in self._header if line.startswith("excluded: "))

    @property
    def header(self) -> tuple[str, ...]:
        """The provenance lines of the table (study, method, source files and digests)."""
        return self._header

    @property
    def times(self) -> tuple[float, ...]:
        """Tabulated times, s."""
        return self._times

    @property
    def quantities(self) -> tuple[str, ...]:
        """Tabulated quantity names, in table order."""
        return self._quantities

    def value(self, quantity: str, time: float) -> ReferenceValue:
        """The :class:`ReferenceValue` of ``quantity`` at ``time`` (s, a tabulated time)."""
        if quantity not in self._quantities:
            raise UnknownNameError(
                f"check-case {self._case} has no quantity {quantity!r}; "
                f"available: {', '.join(self._quantities)}"
            )
        t = finite_float(time, "time")
        for tabulated in self._times:
            if abs(tabulated - t) <= _TIME_TOLERANCE:
                return self._values[(tabulated, quantity)]
        raise InvalidValueError(
            f"check-case {self._case} has no reference at t = {t!r} s; tabulated times: {list(self._times)}"
        )

    def attitude(self, time: float) -> Quaternion:
        """The reference body-to-NED attitude at ``time`` (the normalized component-wise median)."""
        components = [self.value(f"attitudeQuaternionWrtNed_{c}", time).median for c in "WXYZ"]
        return Quaternion(*components).normalized()

    def __repr__(self) -> str:
        return f"load_nesc_reference({self._case!r})"


def nesc_case_label(case: int | float | str) -> str:
    """The study's label of a check-case: ``4`` -> ``"4"``, ``13.1`` -> ``"13.1"``; a string is stripped.

    >>> nesc_case_label(4), nesc_case_label(13.1), nesc_case_label(11.0), nesc_case_label(" 13.1")
    ('4', '13.1', '11', '13.1')
    """
    if isinstance(case, bool) or not isinstance(case, int | float | str):
        raise InvalidTypeError(
            f"a check-case is an int or a label such as '13.1', got {case!r} ({type(case).__name__})"
        )
    if isinstance(case, float):
        if not math.isfinite(case):
            raise InvalidValueError(f"a check-case number must be finite, got {case!r}")
        return str(int(case)) if case.is_integer() else repr(case)
    return str(case) if isinstance(case, int) else case.strip()


def nesc_file_label(case: int | float | str) -> str:
    """The case as the study's file names spell it: ``4`` -> ``"04"``, ``"13.1"`` -> ``"13p1"``.

    >>> nesc_file_label(4), nesc_file_label("13.1")
    ('04', '13p1')
    """
    label = nesc_case_label(case)
    major, dot, minor = label.partition(".")
    if not major.isdigit() or (dot and not minor.isdigit()):
        raise InvalidValueError(f"a check-case label is a number such as 4 or '13.1', got {case!r}")
    return f"{int(major):02d}" + (f"p{minor}" if dot else "")


def nesc_reference_cases() -> tuple[str, ...]:
    """The check-cases with shipped reference tables (their labels).

    >>> nesc_reference_cases()
    ('1', '2', '3', '4', '5', '6', '7', '8', '9', '10', '11', '13.1', '13.2', '13.3', '13.4')
    """
    return _CASES


def has_nesc_reference(case: int | float | str) -> bool:
    """Whether a reference table ships for ``case`` (an int or a label such as ``"13.1"``).

    >>> has_nesc_reference(11), has_nesc_reference("13.4"), has_nesc_reference(15)
    (True, True, False)
    """
    return nesc_case_label(case) in _CASES


def load_nesc_reference(case: int | float | str) -> NescReferenceTable:
    """Read the shipped reference table of NASA check-case ``case`` (1 ... 11, "13.1" ... "13.4")."""
    label = nesc_case_label(case)
    if label not in _CASES:
        raise UnknownNameError(
            f"no NASA check-case reference table for case {case!r}; available: {', '.join(_CASES)}"
        )
    name = f"nesc_case_{nesc_file_label(label)}.csv.gz"
    data = resources.files(__package__).joinpath("data", name).read_bytes()
    try:
        text = gzip.decompress(data).decode("utf-8")
    except (OSError, EOFError, UnicodeDecodeError) as exc:
        raise TableError(f"{name}: not a gzip-compressed UTF-8 table ({exc})") from exc
    return _parse(label, name, text)


def _parse(case: str, name: str, text: str) -> NescReferenceTable:
    lines = text.splitlines()
    header = tuple(line[1:].strip() for line in lines if line.startswith("#"))
    body = [line for line in lines if line and not line.startswith("#")]
    rows = list(csv.reader(io.StringIO("\n".join(body))))
    if not rows or tuple(rows[0]) != _COLUMNS:
        raise TableError(f"{name}: expected the columns {_COLUMNS}, got {rows[0] if rows else 'nothing'}")
    values: dict[tuple[float, str], ReferenceValue] = {}
    for number, row in enumerate(rows[1:], start=2):
        try:
            t, quantity, count = float(row[0]), row[1], int(row[2])
            median, low, high, spread = (float(v) for v in row[3:7])
            simulators = tuple(row[7].split(";"))
        except (IndexError, ValueError) as exc:
            raise TableError(f"{name}: cannot read data row {number}: {row!r}") from exc
        if (
            not all(math.isfinite(v) for v in (t, median, low, high, spread))
            or count != len(simulators)
            or spread != high - low
        ):
            raise TableError(f"{name}: inconsistent data row {number}: {row!r}")
        if (t, quantity) in values:
            raise TableError(f"{name}: duplicate row for {quantity!r} at t = {t!r} s")
        values[(t, quantity)] = ReferenceValue(median, low, high, spread, count, simulators)
    return NescReferenceTable(case, header, values)
