"""Bodies on the float path (fixed steps on Python floats) against the NumPy stepper.

A body with a fixed-step method takes its steps on floats (``integrate.unrolled``)
unless built with ``float_steps=False``; the two must agree to rounding for every
fixed-step method and every kind of body (6-DoF and 3-DoF, constant and variable
mass properties, extra state variables), with the same chart semantics (the same
chart centre, ``theta`` re-centred every step) and the same errors.

Bound, per step from the same state (see ``tests/integrate/test_unrolled.py`` for the
derivation): ``4 (s + 1) eps S`` per component with ``S = |y| + |h| K``, ``K`` bounding
the stage rates. The rates are taken at both ends of the step and doubled: within a step
of 0.01 s these smooth models change their rates by a few percent, far below that factor.
``|h| L <= 0.1`` holds (rates of at most ~3 rad/s, accelerations varying by ~1 /s per m/s).
"""

from __future__ import annotations

import copy
import math
import pickle

import numpy as np
import pytest

from rigidmotion import (
    AngularVelocity,
    CallbackError,
    ForceMomentSystem,
    Inertia,
    InertiaRate,
    InvalidTypeError,
    Quaternion,
    RigidBody,
    RigidBody3DoF,
    RigidBodyState,
    RigidBodyState3DoF,
    StatefulRigidBody,
    StateList,
    Vector,
)
from rigidmotion.integrate import get_tableau

EPS = 2.0**-52
METHODS = ("Euler", "RK2Midpoint", "RK2Heun", "RK3", "RK4", "RK4_3/8")
TENSOR = ((2.0, -0.1, 0.05), (-0.1, 3.0, -0.2), (0.05, -0.2, 4.0))
INERTIA = Inertia(12.0, Vector(0.1, -0.05, 0.3), TENSOR)
GRAVITY = Vector(0.0, 0.0, -9.81)


def start() -> RigidBodyState:
    return RigidBodyState(Vector(1, 2, 100), Vector(30, -4, 12), Quaternion.from_euler(0.3, -0.2, 1.1),
                          AngularVelocity(0.4, -1.3, 2.2))  # fmt: skip


def aero_like(t, state):
    """Force and moment depending on time, position, velocity, attitude and rates."""
    v = state.velocity + state.position * 0.01
    w, q = state.angular_velocity, state.orientation
    force = Vector(-0.02 * v.x * abs(v.x), -0.5 * v.y + math.sin(3.0 * t), 40.0 * q.w - 0.3 * v.z)
    moment = Vector(-0.1 * w.x + q.x, 0.05 - 0.2 * w.y, -0.3 * w.z)
    return ForceMomentSystem(force, Vector(0.5, 0.02, -0.1), moment)


def burning(t, state):
    k = 1.0 - 0.05 * t
    inertia = Inertia(12.0 * k, Vector(0.1, -0.05, 0.3 * k), [[c * k for c in row] for row in TENSOR])
    rate = InertiaRate(-0.6, Vector(0.0, 0.0, -0.015), [[-0.05 * c for c in row] for row in TENSOR])
    return inertia, rate


def drag(t, state):
    v = state.velocity
    return Vector(-0.01 * v.x * abs(v.x), -0.3 * v.y, -0.05 * v.z + math.cos(t))


def build(kind, method, **options):
    if kind == "6dof":
        return RigidBody(start(), aero_like, INERTIA, method=method, gravity=GRAVITY, **options)
    if kind == "6dof-burning":
        return RigidBody(start(), aero_like, burning, method=method, gravity=GRAVITY, **options)
    ball = RigidBodyState3DoF(Vector(0, 0, 10), Vector(30, 5, 20))
    if kind == "3dof":
        return RigidBody3DoF(ball, drag, 2.0, method=method, gravity=GRAVITY, **options)
    if kind == "3dof-burning":
        mass = lambda t, s: 2.0 - 0.1 * t  # noqa: E731
        return RigidBody3DoF(ball, drag, mass, method=method, gravity=GRAVITY, **options)
    variables = {"tank": (1.0, lambda t, s: -0.1 * s.tank),
                 "wind": (Vector(1, 2, 3), lambda t, s: s.rigid_body.velocity)}  # fmt: skip
    return StatefulRigidBody(start(), aero_like, INERTIA, method=method, gravity=GRAVITY, variables=variables,
                             **options)  # fmt: skip


KINDS = ("6dof", "6dof-burning", "3dof", "3dof-burning", "stateful")


def rates(body):
    value = body.derivative(body.time, body.state)
    return np.abs(np.array(value.to_list() if isinstance(value, StateList) else list(value)))


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("kind", KINDS)
def test_each_step_agrees_with_the_numpy_stepper(kind, method):
    floats, rows = build(kind, method), build(kind, method, float_steps=False)
    assert floats.integrator.float_steps and not rows.integrator.float_steps
    factor = 4 * (get_tableau(method).stages + 1) * EPS
    h = 0.01
    for _ in range(20):
        y, k_start = floats.integrator.y, rates(floats)
        a, b = floats.step(h), rows.step(h)
        assert a == b  # times, steps, (NaN-free) counters; error norms are NaN on both
        k = 2.0 * np.maximum(k_start, rates(floats))
        limit = factor * (np.abs(y) + h * k)
        got, want = floats.integrator.y, rows.integrator.y
        assert np.all(np.abs(got - want) <= limit), (got - want) / limit
        rows.reset(floats.state)  # the next step from the same state (and chart centre) again
    assert floats.nfev == rows.nfev


@pytest.mark.parametrize("kind", KINDS)
def test_runs_agree_and_keep_the_chart(kind):
    """50 RK4 steps without re-synchronizing: the per-step bound 50 times over, amplified by at
    most exp(L T) <= exp(3 * 0.5) < 5 (L <= 3 /s as above, T = 0.5 s)."""
    floats, rows = build(kind, "RK4"), build(kind, "RK4", float_steps=False)
    worst = np.zeros_like(floats.integrator.y)
    for _ in range(50):
        worst = np.maximum(worst, 20 * EPS * (np.abs(floats.integrator.y) + 0.01 * 2.0 * rates(floats)))
        floats.step(0.01)
        rows.step(0.01)
    assert np.all(np.abs(floats.integrator.y - rows.integrator.y) <= 50 * 5 * worst)
    state = floats.state
    if kind.startswith("6dof"):
        # The chart's attitude q0 exp(theta), re-centred every step: a unit quaternion to the
        # rounding of 50 products (each ~4 eps): 50 * 4 eps < 1e-13 from unit norm.
        assert all(type(v) is float for v in state)
        assert abs(state.orientation.norm() - 1.0) <= 1e-13


def test_dense_output_bounds_and_copies():
    floats, rows = build("6dof", "RK4"), build("6dof", "RK4", float_steps=False)
    floats.advance_to(0.105, dt=0.01)
    rows.advance_to(0.105, dt=0.01)
    assert floats.time == rows.time == 0.105  # the last step clipped to land exactly
    t_mid = 0.1025
    a, b = floats.dense_output()(t_mid), rows.dense_output()(t_mid)
    # The interpolant combines the step's start and its 4 stages plus the end derivative with
    # the same weights on both paths; those differ by the per-step bound above (20 eps of |y|
    # + |h| K, with |h| K < |y| here) and the weights' sums are O(1): 64 eps relative covers
    # the 6 terms' own roundings (6 eps) twice over.
    assert list(a) == pytest.approx(list(b), rel=64 * EPS, abs=64 * EPS)
    assert floats.nfev == rows.nfev  # the Hermite end derivative: one evaluation on both
    clones = [copy.deepcopy(floats), pickle.loads(pickle.dumps(floats))]
    floats.advance_to(0.2, dt=0.01)
    for clone in clones:
        assert clone.integrator.float_steps
        clone.advance_to(0.2, dt=0.01)
        assert clone.integrator.y.tolist() == floats.integrator.y.tolist() and clone.time == floats.time


def test_where_bodies_take_the_float_path():
    assert build("6dof", "RK4").integrator.float_steps
    assert not build("6dof", "RK45").integrator.float_steps  # adaptive: the NumPy stepper
    assert not build("6dof", "RK45", adaptive=False, first_step=0.01).integrator.float_steps  # an estimate
    assert not build("3dof", "RK4", float_steps=False).integrator.float_steps
    with pytest.raises(InvalidTypeError, match="float_steps must be True or False, got 'no'"):
        build("3dof", "RK4", float_steps="no")


def test_bad_callback_values_name_the_callback():
    body = RigidBody3DoF(RigidBodyState3DoF(), lambda t, s: "thrust", 1.0, method="RK4")
    with pytest.raises(CallbackError, match="must return a ForceMomentSystem or a Vector"):
        body.step(0.01)
    stateful = StatefulRigidBody(start(), aero_like, INERTIA, method="RK4",
                                 variables={"tank": (1.0, lambda t, s: Vector(1, 0, 0))})  # fmt: skip
    with pytest.raises(CallbackError, match="state variable 'tank' must return the rate of a float"):
        stateful.step(0.01)
    nan_force = RigidBody(start(), lambda t, s: ForceMomentSystem(Vector(0.0, 1e308, 0.0) * 10.0), INERTIA,
                          method="RK3")  # fmt: skip
    with pytest.raises(CallbackError, match="non-finite force-moment system"):
        nan_force.step(0.01)
