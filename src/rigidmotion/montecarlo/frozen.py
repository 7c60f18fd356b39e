"""Read-only scenario data, shared by every task of an ensemble.

An ensemble's tasks share one copy of the nominal scenario data (one per task would
be copied thousands of times). :func:`frozen` makes that copy read-only all the way
down, so that a task which changed it (and with it every later run of the process)
fails at once instead: :class:`FrozenDict` and :class:`FrozenList` are a ``dict`` and
a ``list`` (every reader, ``isinstance`` test and ``json.dumps`` takes them as such)
whose every mutating method raises :class:`~rigidmotion.errors.InvalidValueError`.
NumPy arrays in it become read-only copies. A copy (``dict(d)``, ``list(l)``, ``copy.copy``,
``copy.deepcopy``) is an ordinary mutable one (``dict(d)`` and ``copy.copy`` are shallow: their
items are still the frozen ones), as :func:`~rigidmotion.montecarlo.dispersions.apply_dispersions` and
:func:`~rigidmotion.montecarlo.plan.with_values` make to change a run's values; they
pickle (to worker processes) as what they are.

>>> data = frozen({"body": {"mass": 2.0, "cg": [0.0, 0.0, 0.5]}})
>>> data["body"]["cg"][2] = 0.6  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
rigidmotion.errors.InvalidValueError: the ensemble's shared scenario data is read-only (list.__setitem__)...
>>> import copy
>>> changed = copy.deepcopy(data)
>>> changed["body"]["cg"][2] = 0.6
>>> changed == data, type(changed["body"]) is dict
(False, True)
"""

from __future__ import annotations

import copy
from typing import Any, NoReturn

from ..errors import InvalidValueError

__all__ = ["FrozenDict", "FrozenList", "frozen", "thawed"]


def _refuse(kind: str, method: str) -> Any:
    def refused(self: Any, *args: Any, **kwargs: Any) -> NoReturn:
        raise InvalidValueError(
            f"the ensemble's shared scenario data is read-only ({kind}.{method}); "
            "change a copy (copy.deepcopy(data))"
        )

    refused.__name__ = method
    return refused


class FrozenDict(dict):
    """A read-only ``dict`` (see the module docstring)."""

    __slots__ = ()

    def __reduce__(self) -> tuple[Any, ...]:
        return (FrozenDict, (dict(self),))

    def __copy__(self) -> dict[Any, Any]:
        return dict(self)

    def __deepcopy__(self, memo: dict[int, Any]) -> dict[Any, Any]:
        return thawed(self)


class FrozenList(list):
    """A read-only ``list`` (see the module docstring)."""

    __slots__ = ()

    def __reduce__(self) -> tuple[Any, ...]:
        return (FrozenList, (list(self),))

    def __copy__(self) -> list[Any]:
        return list(self)

    def __deepcopy__(self, memo: dict[int, Any]) -> list[Any]:
        return thawed(self)


_MUTATORS = {
    FrozenDict: ("__setitem__", "__delitem__", "__ior__", "clear", "pop", "popitem", "setdefault", "update"),
    FrozenList: ("__setitem__", "__delitem__", "__iadd__", "__imul__", "append", "extend", "insert", "pop",
                 "remove", "clear", "sort", "reverse"),
}  # fmt: skip
for _kind, _methods in _MUTATORS.items():
    for _method in _methods:
        setattr(_kind, _method, _refuse(_kind.__mro__[1].__name__, _method))
del _kind, _methods, _method


def frozen(value: Any) -> Any:
    """``value`` with every dict and list in it (at any depth) made read-only (new containers).

    The data is a tree, as a scenario file gives (no container holds itself). Inside tuples too;
    a NumPy array (data built in Python) becomes a read-only copy. Any other object is shared as
    it is: the values a scenario file can hold (numbers, strings, booleans, dates) are immutable.
    """
    if isinstance(value, dict):
        return FrozenDict({key: frozen(item) for key, item in value.items()})
    if isinstance(value, list):
        return FrozenList(frozen(item) for item in value)
    if type(value) is tuple:
        return tuple(frozen(item) for item in value)
    if type(value).__module__ == "numpy" and type(value).__name__ == "ndarray":
        array = value.copy()
        array.flags.writeable = False
        return array
    return value


def thawed(value: Any) -> Any:
    """A mutable deep copy of ``value`` (``copy.deepcopy``'s, with plain dicts and lists)."""
    if isinstance(value, dict):
        return {key: thawed(item) for key, item in value.items()}
    if isinstance(value, list):
        return [thawed(item) for item in value]
    return copy.deepcopy(value)
