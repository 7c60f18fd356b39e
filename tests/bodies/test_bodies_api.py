"""Body interface: stepping, landing on times, backwards integration, callbacks."""

from __future__ import annotations

import math

import pytest

from rigidmotion import (
    AngularVelocity,
    CallbackError,
    ForceMomentSystem,
    Inertia,
    InvalidTypeError,
    InvalidValueError,
    Quaternion,
    RigidBody,
    RigidBody3DoF,
    RigidBodyState,
    RigidBodyState3DoF,
    StatefulRigidBody,
    StateList,
    Vector,
)

from .conftest import no_forces

INERTIA = Inertia(1.5, Vector(0, 0, 0), (1.0, 2.0, 3.0))


def tumbling():
    return RigidBodyState(
        Vector(0, 0, 10),
        Vector(1, 2, 3),
        Quaternion.from_euler(0.1, 0.2, 0.3),
        AngularVelocity(0.5, 1.0, -0.7),
    )


def test_step_reports_what_it_did():
    body = RigidBody(tumbling(), no_forces, INERTIA, rtol=1e-8)
    result = body.step(0.01)
    assert result.t_old == 0.0 and result.t == body.time == result.dt
    assert 0.0 <= result.error_norm <= 1.0
    assert result.dt_next > 0.0


def test_advance_to_lands_exactly_forwards_and_backwards():
    body = RigidBody(tumbling(), no_forces, INERTIA, rtol=1e-9, atol=1e-12)
    start = body.state
    body.advance_to(1.2345)
    assert body.time == 1.2345
    body.advance_to(0.0)
    assert body.time == 0.0
    # Backwards integration retraces the motion to the accumulated tolerance.
    assert (body.state.angular_velocity - start.angular_velocity).norm() < 1e-7
    assert (body.state.orientation.conjugate() * start.orientation).angle() < 1e-7


def test_fixed_step_advance_clips_the_last_step():
    body = RigidBody3DoF(
        RigidBodyState3DoF(velocity=Vector(1, 0, 0)), lambda t, s: Vector(0, 0, 0), 1.0, method="RK4"
    )
    steps = body.advance_to(1.05, dt=0.1)
    assert body.time == 1.05
    assert [s.dt for s in steps][-1] == pytest.approx(0.05, rel=1e-12)


def test_attitude_stays_unit_without_renormalization():
    body = RigidBody(tumbling(), no_forces, INERTIA, method="RK4", adaptive=False)
    body.advance_to(200.0, dt=0.01)
    # 2e4 products of unit quaternions: the norm random-walks by ~sqrt(n) ulp.
    assert abs(body.state.orientation.norm() - 1.0) < 1e-12


def test_callbacks_receive_state_objects():
    seen = []

    def forces(t, state):
        seen.append(type(state))
        return ForceMomentSystem(Vector(0, 0, 0))

    RigidBody(tumbling(), forces, INERTIA, method="RK4").step(0.1)
    assert set(seen) == {RigidBodyState}


def test_force_callback_returning_the_wrong_type_is_named():
    def thrust(t, state):
        return (0.0, 0.0, 1.0)

    body = RigidBody(tumbling(), thrust, INERTIA)
    with pytest.raises(CallbackError, match=r"thrust.*ForceMomentSystem"):
        body.step(0.1)


def test_force_callback_returning_nan_is_named():
    def drag(t, state):
        # Vector() refuses NaN, but arithmetic can overflow: 1e308 * 10 = inf.
        return ForceMomentSystem(Vector(1e308, 0.0, 0.0) * 10.0)

    body = RigidBody(tumbling(), drag, INERTIA)
    with pytest.raises(CallbackError, match=r"drag.*non-finite"):
        body.step(0.1)


def test_wrong_initial_state_type_is_rejected():
    with pytest.raises(InvalidTypeError, match="RigidBodyState"):
        RigidBody(RigidBodyState3DoF(), no_forces, INERTIA)


def test_replacing_the_state_restarts_cleanly():
    body = RigidBody3DoF(
        RigidBodyState3DoF(velocity=Vector(1, 0, 0)), lambda t, s: Vector(0, 0, 0), 1.0, method="RK45"
    )
    body.advance_to(1.0)
    body.state = RigidBodyState3DoF(Vector(0, 0, 0), Vector(0, 5, 0))  # e.g. a launch-rail constraint
    body.advance_to(2.0)
    assert body.state.position == pytest.approx(Vector(0.0, 5.0, 0.0), abs=1e-12)


def test_stateful_body_integrates_extra_variables_with_the_body():
    def x_rate(t, state):  # d(copy)/dt = velocity.x: the copy must track position.x
        return state.velocity.x

    body = StatefulRigidBody(
        RigidBodyState(velocity=Vector(2.0, 0, 0), angular_velocity=AngularVelocity(0, 0, 1)),
        lambda t, s: ForceMomentSystem(Vector(math.cos(t), 0, 0)),
        INERTIA,
        variables={"copy": (0.0, x_rate), "tank": (1.0, lambda t, s: -0.05)},
        rtol=1e-10,
        atol=1e-12,
    )
    body.advance_to(3.0)
    state = body.state
    assert isinstance(state, StateList)
    assert state.copy == pytest.approx(state.position.x, abs=1e-9)
    assert state.tank == pytest.approx(0.85, abs=1e-12)


def test_stateful_body_add_variable_mid_run_and_vector_variables():
    body = StatefulRigidBody(
        RigidBodyState3DoF(velocity=Vector(1, 0, 0)),
        lambda t, s: Vector(0, 0, 0),
        2.0,
        method="RK4",
        first_step=0.1,
    )
    body.advance_to(1.0)
    body.add_state_variable("drift", Vector(0, 0, 0), lambda t, s: Vector(0, 1, 0))
    body.advance_to(2.0)
    assert body.state.drift == pytest.approx(Vector(0, 1, 0), abs=1e-12)
    assert body.state.position.x == pytest.approx(2.0, abs=1e-12)


def test_stateful_derivative_of_the_wrong_type_is_named():
    def level_rate(t, state):
        return Vector(0, 0, 0)

    body = StatefulRigidBody(RigidBodyState(), no_forces, INERTIA, variables={"level": (1.0, level_rate)})
    with pytest.raises(CallbackError, match=r"level_rate.*'level'"):
        body.step(0.1)


def test_tolerances_by_state_group():
    body = RigidBody(tumbling(), no_forces, INERTIA, rtol=0.0, atol={"default": 1e-6, "attitude": 1e-12})
    atol = body.integrator.config.atol  # per-component array in the chart layout
    assert list(atol[6:9]) == [1e-12] * 3 and list(atol[0:6]) == [1e-6] * 6
    with pytest.raises(InvalidValueError, match=r"unknown state group\(s\) \['atitude'\]"):
        RigidBody(tumbling(), no_forces, INERTIA, atol={"atitude": 1e-9, "default": 1e-9})
    with pytest.raises(InvalidValueError, match="no entry for 'position'"):
        RigidBody(tumbling(), no_forces, INERTIA, atol={"attitude": 1e-9})
