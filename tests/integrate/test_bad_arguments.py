"""Bad arguments to solve(), bodies and Simulation raise library errors naming the argument."""

from __future__ import annotations

import pytest

from rigidmotion import (
    ForceMomentSystem,
    Inertia,
    RigidBody,
    RigidBody3DoF,
    RigidBodyState,
    RigidBodyState3DoF,
    Simulation,
    Vector,
)
from rigidmotion.errors import InvalidTypeError, InvalidValueError
from rigidmotion.integrate import Integrator, solve


def _ball(forces=lambda t, s: Vector(0, 0, 0)):
    return RigidBody3DoF(RigidBodyState3DoF(), forces, 1.0, method="RK4")


@pytest.mark.parametrize(
    ("call", "error", "message"),
    [
        (lambda: RigidBody(RigidBodyState(), lambda t, s: ForceMomentSystem(Vector(0, 0, 0)),
                           Inertia(1.0, Vector(0, 0, 0), (1, 1, 1)), rtol="tight"),
         InvalidTypeError, r"rtol must be a number or an array of 12 numbers, got 'tight'"),
        (lambda: solve(lambda t, y: -y, (0,), [1.0]), InvalidValueError, r"t_span must be a pair"),
        (lambda: solve(lambda t, y: -y, (0, 1), [1.0], events=5), InvalidTypeError, "events must be"),
        (lambda: solve(lambda t: -1, (0, 1), [1.0]), InvalidTypeError, r"fun\(t, y\); <lambda> takes \(t\)"),
        (lambda: Integrator(lambda: 0, 0.0, [1.0]), InvalidTypeError, r"fun must be callable as fun\(t, y\)"),
        (lambda: Simulation(_ball(), 1.0, events=5), InvalidTypeError, "events must be a sequence"),
        (lambda: _ball(lambda t: Vector(0, 0, 0)), InvalidTypeError,
         r"forces\(t, state\); <lambda> takes \(t\)"),
        (lambda: Simulation(_ball(), 1.0, probes={"p": lambda t: 0.0}), InvalidTypeError, "probe 'p' must"),
        (lambda: Simulation(_ball(), 1.0, events=[lambda t: 0.0]).run(), InvalidTypeError, "event"),
        (lambda: solve(lambda t, y: -y, (0, 1), [1.0], events=[lambda t: 0.0]), InvalidTypeError,
         r"an event g must be callable as an event g\(t, y\)"),
    ],
)  # fmt: skip
def test_bad_arguments_raise_library_errors(call, error, message):
    with pytest.raises(error, match=message):
        call()


def test_partials_and_callable_objects_pass():
    import functools

    class Decay:
        def __call__(self, t, y, rate=1.0):
            return -rate * y

    for fun in (Decay(), functools.partial(lambda t, y, k: -k * y, k=1.0)):
        assert solve(fun, (0.0, 1.0), [1.0], method="RK4", step=0.5).status == 0


def test_a_method_name_in_the_wrong_case_gets_a_suggestion():
    from rigidmotion.errors import UnknownNameError
    from rigidmotion.integrate import get_tableau

    with pytest.raises(UnknownNameError, match=r"unknown integration method 'rk4'; did you mean 'RK4'\?"):
        get_tableau("rk4")


def test_signature_check_fast_path_matches_inspect():
    from rigidmotion._validation import check_signature

    def needs_keyword(t, y, *, k):
        return 0.0

    class Wrong:
        def __call__(self, t):
            return 0.0

    for good in (lambda t, y: 0.0, lambda *a: 0.0, lambda t, y, z=1: 0.0, lambda t, *rest: 0.0):
        assert check_signature(good, "fun", "t, y") is good
    for bad in (needs_keyword, lambda t: 0.0, lambda t, y, z: 0.0, Wrong(), Wrong()):  # Wrong twice: no cache
        with pytest.raises(InvalidTypeError, match="fun must be callable as fun"):
            check_signature(bad, "fun", "t, y")
