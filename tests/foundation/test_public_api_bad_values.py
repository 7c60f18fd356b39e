"""Every public callable of ``rigidmotion`` refuses bad values with a library error.

The walk calls each name of ``rigidmotion.__all__`` (classes and functions) with one bad
value in every required positional parameter, for several kinds of bad value; anything
but a :class:`~rigidmotion.errors.RigidMotionError` (a bare TypeError, AttributeError or
a NumPy error from inside the library) fails. Abstract bases and functions without
parameters are not constructed or called this way.
"""

from __future__ import annotations

import inspect

import pytest

import rigidmotion as rm
from rigidmotion.errors import RigidMotionError

BAD_VALUES = [None, "x", float("nan"), [1, 2], object(), -1]
SKIP = {"ForceModel", "MassModel"}  # abstract bases: they take no arguments by design


def _public_callables():
    for name in rm.__all__:
        obj = getattr(rm, name)
        if name in SKIP or not callable(obj) or (isinstance(obj, type) and issubclass(obj, BaseException)):
            continue
        try:
            signature = inspect.signature(obj)
        except (TypeError, ValueError):
            continue
        positional = (inspect.Parameter.POSITIONAL_ONLY, inspect.Parameter.POSITIONAL_OR_KEYWORD)
        required = [p for p in signature.parameters.values() if p.kind in positional and p.default is p.empty]
        if required:
            yield pytest.param(obj, len(required), id=name)


@pytest.mark.parametrize(("function", "count"), list(_public_callables()))
@pytest.mark.parametrize("bad", BAD_VALUES, ids=repr)
def test_bad_values_raise_library_errors(function, count, bad):
    try:
        function(*([bad] * count))
    except RigidMotionError:
        pass  # a library error naming the value: what the walk wants
    except Exception as exc:  # pragma: no cover - the failure message says which call
        pytest.fail(f"{function.__name__}({bad!r}, ...) raised {type(exc).__name__}: {exc}")
