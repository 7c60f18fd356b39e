"""Small input checks shared by the whole package (private).

They turn bad input into the library's own errors with messages that name the
value and what was expected, and they are cheap enough for constructors.
"""

from __future__ import annotations

import difflib
import inspect
import math
from functools import partial
from numbers import Real
from types import FunctionType, MethodType
from typing import Any

import numpy as np

from .errors import InvalidTypeError, InvalidValueError, NonFiniteError

_isfinite = math.isfinite


def finite_float(value: Any, name: str) -> float:
    """Return ``value`` as a finite Python float, or raise a library error.

    >>> finite_float(2, "mass")
    2.0
    """
    if type(value) is float and _isfinite(value):
        return value
    if isinstance(value, bool) or not isinstance(value, Real | np.floating | np.integer):
        raise InvalidTypeError(f"{name} must be a real number, got {value!r} ({type(value).__name__})")
    result = float(value)
    if not _isfinite(result):
        raise NonFiniteError(f"{name} must be finite, got {result!r}")
    return result


def positive_float(value: Any, name: str) -> float:
    """Return ``value`` as a finite float > 0, or raise a library error."""
    result = finite_float(value, name)
    if result <= 0.0:
        raise InvalidValueError(f"{name} must be > 0, got {result!r}")
    return result


def non_negative_float(value: Any, name: str) -> float:
    """Return ``value`` as a finite float >= 0, or raise a library error."""
    result = finite_float(value, name)
    if result < 0.0:
        raise InvalidValueError(f"{name} must be >= 0, got {result!r}")
    return result


def finite_array(value: Any, name: str, shape: tuple[int, ...] | None = None) -> np.ndarray:
    """Return ``value`` as a float64 array (a copy), checking shape and finiteness."""
    try:
        array = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidTypeError(f"{name} must be an array of real numbers, got {value!r}") from exc
    if shape is not None and array.shape != shape:
        raise InvalidValueError(f"{name} must have shape {shape}, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        bad = np.flatnonzero(~np.isfinite(array.ravel()))
        raise NonFiniteError(f"{name} must be finite, got non-finite entries at flat indices {bad.tolist()}")
    return array


_VARARGS = inspect.CO_VARARGS
# (class, argument count) pairs whose instances' __call__ accepted the call (instances share it).
_CHECKED_TYPES: set[tuple[type, int]] = set()


def check_signature(function: Any, name: str, arguments: str) -> Any:
    """``function`` if it is callable with the comma-separated positional ``arguments``, else an error.

    ``check_signature(f, "fun", "t, y")`` refuses ``lambda t: ...`` at once, with a message
    naming the callable and the call it must accept, instead of a bare TypeError from
    deep inside a run. Callables whose signature Python cannot inspect pass.

    >>> check_signature(lambda t, y: 0.0, "fun", "t, y") is not None
    True
    >>> check_signature(lambda t: 0.0, "fun", "t, y")
    Traceback (most recent call last):
    ...
    rigidmotion.errors.InvalidTypeError: fun must be callable as fun(t, y); <lambda> takes (t)
    """
    if not callable(function):
        raise InvalidTypeError(f"{name} must be callable as {name}({arguments}), got {function!r}")
    count = len(arguments.split(","))
    code = getattr(function, "__code__", None) if type(function) is FunctionType else None
    if code is not None and not code.co_kwonlyargcount:  # the common case, ~1 us instead of ~150 us
        required = code.co_argcount - len(function.__defaults__ or ())
        if required <= count <= code.co_argcount or (code.co_flags & _VARARGS and required <= count):
            return function
    elif (type(function), count) in _CHECKED_TYPES:  # callable objects of a class already checked
        return function
    try:
        signature = inspect.signature(function)
    except (TypeError, ValueError):  # builtins and some extension types
        return function
    try:
        signature.bind(*([None] * count))
        if code is None and not isinstance(function, type | MethodType | partial):
            _CHECKED_TYPES.add((type(function), count))
    except TypeError:
        label = getattr(function, "__qualname__", None) or repr(function)
        parameters = ", ".join(signature.parameters)
        raise InvalidTypeError(
            f"{name} must be callable as {name}({arguments}); {label.split('.')[-1]} takes ({parameters})"
        ) from None
    return function


def did_you_mean(name: Any, allowed: list[str] | tuple[str, ...]) -> str:
    """``" did you mean 'x'?"`` for the closest allowed name, or ``""`` (difflib)."""
    if not isinstance(name, str):
        return ""
    lowered = {a.lower(): a for a in allowed}
    if name.lower() in lowered:
        return f" did you mean {lowered[name.lower()]!r}?"
    close = difflib.get_close_matches(name.lower(), list(lowered), n=1, cutoff=0.6)
    return f" did you mean {lowered[close[0]]!r}?" if close else ""
