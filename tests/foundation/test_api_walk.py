"""Walk the public API with bad values: every failure is a library error naming the problem.

Every public class of ``rigidmotion.__all__`` that the value-type layer owns is built
once with good values; each public method (and the arithmetic operators) is then
called with each bad value. A call may succeed (duck typing: a list of 3 numbers is
a vector) or raise a :class:`~rigidmotion.RigidMotionError`; a bare ``TypeError``,
``ValueError``, ``IndexError``, ``AttributeError`` or NumPy error from inside the
library fails the test.
"""

from __future__ import annotations

import inspect
import math
import operator

import pytest

import rigidmotion as rm
from rigidmotion import AngularVelocity, ForceMomentSystem, Inertia, Quaternion, RigidMotionError, Vector

BAD = [None, "x", "abc", (1.0, 2.0), [[1.0, 2.0, 3.0]], math.nan, object(), {"x": 1}]
SAMPLES = {
    Vector: Vector(1.0, 2.0, 3.0),
    AngularVelocity: AngularVelocity(0.1, 0.2, 0.3),
    Quaternion: Quaternion(1.0, 0.0, 0.0, 0.0),
    Inertia: Inertia(2.0, Vector(0, 0, 0), (1.0, 1.0, 1.0)),
    ForceMomentSystem: ForceMomentSystem(Vector(1.0, 0.0, 0.0)),
}
TUPLE_PROTOCOL = {"count", "index"}  # inherited from tuple: builtin behaviour, not ours
OPERATORS = [operator.add, operator.sub, operator.mul, operator.truediv, operator.matmul]


def one_argument_methods(obj):
    for name, member in inspect.getmembers(type(obj)):
        if name.startswith("_") or name in TUPLE_PROTOCOL or not callable(member):
            continue
        try:
            signature = inspect.signature(getattr(obj, name))
        except (TypeError, ValueError):  # pragma: no cover - builtins without signatures
            continue
        required = [p for p in signature.parameters.values() if p.default is p.empty
                    and p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]  # fmt: skip
        if len(required) == 1:
            yield name


CASES = [(cls, name) for cls, obj in SAMPLES.items() for name in one_argument_methods(obj)]


def check(call) -> None:
    try:
        call()
    except RigidMotionError:
        pass
    except (TypeError, ValueError, IndexError, KeyError, AttributeError, ArithmeticError) as exc:
        pytest.fail(f"bare {type(exc).__name__} from the library: {exc}")


@pytest.mark.parametrize(("cls", "name"), CASES, ids=[f"{c.__name__}.{n}" for c, n in CASES])
def test_methods_raise_library_errors_for_bad_arguments(cls, name):
    method = getattr(SAMPLES[cls], name)
    for bad in BAD:
        check(lambda: method(bad))  # noqa: B023 - called at once


@pytest.mark.parametrize("cls", list(SAMPLES), ids=lambda c: c.__name__)
def test_operators_with_bad_operands_raise_library_or_operator_errors(cls):
    for op in OPERATORS:
        for bad in BAD:
            try:
                op(SAMPLES[cls], bad)
            except RigidMotionError:
                pass
            except TypeError as exc:
                # Python's own operator errors (NotImplemented on both sides, or str's
                # sequence repetition by a non-integer) are the language's, not ours.
                ours = "unsupported operand" not in str(exc) and "can't multiply sequence" not in str(exc)
                assert not ours, f"{op.__name__}({cls.__name__}, {bad!r}): {exc}"


@pytest.mark.parametrize("cls", list(SAMPLES), ids=lambda c: c.__name__)
def test_constructors_raise_library_errors(cls):
    for bad in BAD:
        check(lambda: cls(bad))  # noqa: B023
        check(lambda: cls(bad, bad, bad))  # noqa: B023


def test_the_reported_calls():
    with pytest.raises(rm.InvalidTypeError, match=r"dot needs a Vector \(3 numbers\), got None"):
        Vector(1, 2, 3).dot(None)
    with pytest.raises(rm.InvalidTypeError, match=r"rotate needs a Vector \(3 numbers\), got 'x' \(str\)"):
        Quaternion(1, 0, 0, 0).rotate("x")
    with pytest.raises(rm.InvalidTypeError, match=r"cross needs a Vector"):
        Vector(1, 2, 3).cross((1, 2))
    with pytest.raises(rm.InvalidTypeError, match=r"Inertia.combine needs an iterable of Inertia"):
        Inertia.combine(None)


def test_overflowing_arithmetic_is_ieee_and_documented():
    # Documented in Vector's docstring: arithmetic is unchecked; the constructor refuses inf.
    total = Vector(1e308, 0.0, 0.0) + Vector(1e308, 0.0, 0.0)
    assert total.x == math.inf
    assert "not checked" in Vector.__doc__
    with pytest.raises(rm.NonFiniteError):
        Vector(*total)
