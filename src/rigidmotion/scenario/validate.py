"""Checking a scenario against its schema, collecting every problem.

:func:`check_schema` walks the parsed TOML data along
:data:`~rigidmotion.scenario.schema.SCHEMA` and returns the normalized data (every
key present, defaults filled in) together with a list of :class:`Problem`\\ s: unknown
keys (with a "did you mean"), wrong types, missing required values, values out of
range and names not among the allowed ones. It never stops at the first problem.

>>> data, problems = check_schema({"body": {"kind": "3dof", "mas": 1.0}, "end": {"t_end": 10}})
>>> for problem in problems:
...     print(problem.format("demo.toml"))  # doctest: +ELLIPSIS
demo.toml: body.mas: unknown key 'mas'; did you mean 'mass'? (allowed: kind, mass, cg, ...)
demo.toml: body.mass: missing required value (a number, kg: mass without propellant)
"""

from __future__ import annotations

import copy
import datetime
import itertools
import math
import reprlib
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from .._validation import did_you_mean
from .schema import KINDS, SCHEMA, ArrayOf, Key, Table, Union

__all__ = [
    "EXCERPT_LENGTH", "Problem", "check_schema", "did_you_mean", "excerpt", "range_problem", "toml_type",
]  # fmt: skip


@dataclass(frozen=True)
class Problem:
    """One mistake in a scenario: the dotted key and what is wrong with it."""

    key: str
    message: str

    def format(self, source: str) -> str:
        """``"<source>: <key>: <message>"``."""
        return f"{source}: {self.key}: {self.message}" if self.key else f"{source}: {self.message}"


def toml_type(value: Any) -> str:
    """The TOML name of a parsed value's type ("string", "integer", "array", ...)."""
    if isinstance(value, bool):
        return "boolean"
    if isinstance(value, int):
        return "integer"
    names = {float: "float", str: "string", list: "array", dict: "table"}
    for kind, name in names.items():
        if isinstance(value, kind):
            return name
    if isinstance(value, datetime.date | datetime.time):
        return "date-time"
    return type(value).__name__


#: Longest excerpt of a value (or of a file's content) that a message quotes.
EXCERPT_LENGTH = 60
_REPR = reprlib.Repr()  # keyword arguments need Python 3.12
_REPR.maxlevel, _REPR.maxlist, _REPR.maxdict = 3, 6, 4
_REPR.maxstring = _REPR.maxother = EXCERPT_LENGTH
#: Largest magnitude of an integer that a float-valued key accepts (a float beyond it is inf).
_LARGEST_INTEGER = 2**1023


def excerpt(value: Any) -> str:
    """A short ``repr`` of ``value`` (at most about 60 characters, nesting cut off).

    >>> excerpt("x" * 100)
    "'xxxxxxxxxxxxxxxxxxxxxxxxxxx...xxxxxxxxxxxxxxxxxxxxxxxxxxxx'"
    >>> excerpt([[[[1]]]])
    '[[[[...]]]]'
    """
    text = _REPR.repr(value)
    return text if len(text) <= 2 * EXCERPT_LENGTH else text[: 2 * EXCERPT_LENGTH - 3] + "..."


def _show(value: Any) -> str:
    return f"{excerpt(value)} ({toml_type(value)})"


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _join(path: str, name: str) -> str:
    return f"{path}.{name}" if path else name


class _Walker:
    """Walks data along the schema, collecting problems (private)."""

    def __init__(self, body_kind: str | None) -> None:
        self.problems: list[Problem] = []
        self.body_kind = body_kind

    def add(self, key: str, message: str) -> None:
        self.problems.append(Problem(key, message))

    # ------------------------------------------------------------------ containers
    def node(self, value: Any, spec: Any, path: str) -> Any:
        if isinstance(spec, Key):
            return getattr(self, f"_{spec.kind}")(value, spec, path)
        if isinstance(spec, ArrayOf):
            return self.array(value, spec, path)
        if not isinstance(value, dict):
            self.add(path, f"expected a table, got {_show(value)}")
            return self.missing(spec)
        if isinstance(spec, Union):
            return self.union(value, spec, path)
        return self.table(value, spec, path)

    def missing(self, spec: Any) -> Any:
        """The normalized value of an absent table (its defaults)."""
        if isinstance(spec, ArrayOf):
            return []
        if isinstance(spec, Union):
            if spec.default is None:
                return None
            return {spec.tag: spec.default, **self.defaults(spec.variants[spec.default])}
        return self.defaults(spec)

    def defaults(self, spec: Table) -> dict[str, Any]:
        out = {}
        for name, child in spec.keys.items():
            out[name] = copy.deepcopy(child.default) if isinstance(child, Key) else self.missing(child)
        return out

    def table(self, data: Mapping[str, Any], spec: Table, path: str, skip: tuple[str, ...] = ()) -> dict:
        allowed = [*skip, *spec.keys]
        for name in data:
            if name not in allowed:
                hint = did_you_mean(name, allowed)
                listing = ", ".join(allowed) or "none"
                shown = excerpt(name)
                self.add(_join(path, shown[1:-1]), f"unknown key {shown};{hint} (allowed: {listing})"
                         if hint else f"unknown key {shown} (allowed: {listing})")  # fmt: skip
        out: dict[str, Any] = {}
        for name, child in spec.keys.items():
            key = _join(path, name)
            if name not in data:
                if getattr(child, "required", False) and self.applies(child):
                    self.add(key, f"missing required value ({_describe(child)})")
                out[name] = copy.deepcopy(child.default) if isinstance(child, Key) else self.missing(child)
                continue
            if not self.applies(child):
                self.add(key, f"applies only to a {child.only} body (body.kind = {self.body_kind!r})")
                out[name] = None
                continue
            out[name] = self.node(data[name], child, key)
        return out

    def applies(self, spec: Any) -> bool:
        only = getattr(spec, "only", None)
        return only is None or self.body_kind is None or only == self.body_kind

    def union(self, data: Mapping[str, Any], spec: Union, path: str) -> dict | None:
        tag_path = _join(path, spec.tag)
        tag = data.get(spec.tag, spec.default)
        if tag is None:
            self.add(tag_path, f"missing required value (one of {', '.join(spec.variants)})")
            return None
        if not isinstance(tag, str) or tag not in spec.variants:
            choices = list(spec.variants)
            self.add(tag_path, f"unknown {spec.tag} {_show(tag)};{did_you_mean(tag, choices)} "
                     f"allowed: {', '.join(choices)}")  # fmt: skip
            return None
        return {spec.tag: tag, **self.table(data, spec.variants[tag], path, skip=(spec.tag,))}

    def array(self, data: Any, spec: ArrayOf, path: str) -> list:
        if not isinstance(data, list):
            self.add(path, f"expected an array of tables ([[{path}]]), got {_show(data)}")
            return []
        out = []
        for i, item in enumerate(data):
            key = f"{path}[{i}]"
            if not isinstance(item, dict):
                self.add(key, f"expected a table, got {_show(item)}")
                continue
            entry = self.node(item, spec.item, key)
            if entry is not None:
                out.append(entry)
        return out

    # ------------------------------------------------------------------ values
    def _type(self, path: str, key: Key, value: Any) -> None:
        self.add(path, f"expected {KINDS[key.kind]}, got {_show(value)}")

    def _number(self, value: Any, key: Key, path: str) -> float | None:
        if not _is_number(value):
            self.add(path, f"expected a number, got {_show(value)}")
            return None
        if isinstance(value, int) and abs(value) >= _LARGEST_INTEGER:
            self.add(path, f"is too large for a float (more than 2^1023), got {excerpt(value)}")
            return None
        number = float(value)
        if not math.isfinite(number):
            self.add(path, f"must be finite, got {number!r}")
            return None
        bound = range_problem(number, key)
        if bound:
            self.add(path, f"{bound}, got {excerpt(value)}{_unit(key)}")
            return None
        return number

    def _integer(self, value: Any, key: Key, path: str) -> int | None:
        if not isinstance(value, int) or isinstance(value, bool):
            self._type(path, key, value)
            return None
        return int(value) if self._number(value, key, path) is not None else None

    def _string(self, value: Any, key: Key, path: str) -> str | None:
        if not isinstance(value, str) or not value.strip():
            self._type(path, key, value) if not isinstance(value, str) else self.add(
                path, "must not be empty"
            )
            return None
        return value

    _path = _string

    def _bool(self, value: Any, key: Key, path: str) -> bool | None:
        if not isinstance(value, bool):
            self._type(path, key, value)
            return None
        return value

    def _choice(self, value: Any, key: Key, path: str) -> str | None:
        if value not in key.choices or not isinstance(value, str):
            hint = did_you_mean(value, key.choices)
            self.add(path, f"unknown value {_show(value)};{hint} allowed: {', '.join(key.choices)}")
            return None
        return value

    def _strings(self, value: Any, key: Key, path: str) -> list[str] | None:
        if not isinstance(value, list):
            self._type(path, key, value)
            return None
        check = self._choice if key.choices else self._string  # no choices: any names
        items = [check(item, key, f"{path}[{i}]") for i, item in enumerate(value)]
        return None if None in items else items

    def _numbers(self, value: Any, key: Key, path: str, length: int | None = None) -> list[float] | None:
        if not isinstance(value, list) or (length is not None and len(value) != length) or not value:
            wanted = f"an array of {length} numbers" if length else "a non-empty array of numbers"
            self.add(path, f"expected {wanted}, got {_show(value)}")
            return None
        items = [self._number(item, key, f"{path}[{i}]") for i, item in enumerate(value)]
        return None if None in items else items

    def _vector(self, value: Any, key: Key, path: str) -> list[float] | None:
        return self._numbers(value, key, path, 3)

    def _quaternion(self, value: Any, key: Key, path: str) -> list[float] | None:
        q = self._numbers(value, key, path, 4)
        if q is not None and not any(q):
            self.add(path, "must be a non-zero quaternion, got [0, 0, 0, 0]")
            return None
        return q

    def _vectors(self, value: Any, key: Key, path: str) -> list[list[float]] | None:
        if not isinstance(value, list) or not value:
            self._type(path, key, value)
            return None
        rows = [self._vector(row, key, f"{path}[{i}]") for i, row in enumerate(value)]
        return None if None in rows else rows

    def _tensor(self, value: Any, key: Key, path: str) -> Any:
        if isinstance(value, list) and len(value) == 3 and all(isinstance(row, list) for row in value):
            rows = [self._vector(row, key, f"{path}[{i}]") for i, row in enumerate(value)]
            return None if None in rows else rows
        if isinstance(value, list) and len(value) == 3:
            return self._vector(value, key, path)
        self._type(path, key, value)
        return None

    def _coefficient(self, value: Any, key: Key, path: str) -> Any:
        if _is_number(value):
            return self._number(value, key, path)
        if not isinstance(value, dict):
            self._type(path, key, value)
            return None
        spec = Table({"mach": Key("numbers", "Mach numbers", required=True, minimum=0.0),
                      "values": Key("numbers", "coefficient at each Mach number", required=True,
                                    minimum=key.minimum, maximum=key.maximum)})  # fmt: skip
        table = self.table(value, spec, path)
        mach, values = table["mach"], table["values"]
        if mach is None or values is None:
            return None
        if len(mach) != len(values):
            self.add(path, f"mach and values must have the same length, got {len(mach)} and {len(values)}")
            return None
        steps = [(i, a, b) for i, (a, b) in enumerate(itertools.pairwise(mach)) if not b > a]
        if steps:
            i, a, b = steps[0]
            self.add(
                f"{path}.mach", f"must be strictly increasing, got {a!r} then {b!r} at entries {i}, {i + 1}"
            )
            return None
        return table


def range_problem(number: float, key: Key) -> str:
    """What is wrong with ``number`` for ``key``'s bounds (``above`` exclusive, ``minimum`` and
    ``maximum`` inclusive; NaN fails every bound), or "" when it is within them."""
    if key.above is not None and not number > key.above:
        return f"must be > {key.above:g}"
    if key.minimum is not None and not number >= key.minimum:
        return f"must be >= {key.minimum:g}"
    if key.maximum is not None and not number <= key.maximum:
        return f"must be <= {key.maximum:g}"
    return ""


def _unit(key: Key) -> str:
    return f" {key.unit}" if key.unit and key.unit != "-" else ""


def _describe(spec: Any) -> str:
    if isinstance(spec, Key):
        unit = f", {spec.unit}" if spec.unit and spec.unit != "-" else ""
        return f"{KINDS[spec.kind]}{unit}: {spec.doc}" if spec.doc else KINDS[spec.kind]
    return f"a table: {spec.doc}" if spec.doc else "a table"


def check_schema(data: Mapping[str, Any], schema: Table = SCHEMA) -> tuple[dict[str, Any], list[Problem]]:
    """Normalized data and every schema problem of parsed scenario ``data`` (see the module docs)."""
    body = data.get("body")
    kind = body.get("kind") if isinstance(body, dict) else None
    walker = _Walker(kind if kind in ("6dof", "3dof") else None)
    normalized = walker.table(data, schema, "")
    return normalized, walker.problems
