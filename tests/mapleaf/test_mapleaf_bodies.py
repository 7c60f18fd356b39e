"""RigidBody_3DoF, RigidBody and StatefulRigidBody used as the seed documents them.

Seed interface: ``.state``, ``.time``, ``.forceFunc(time, state)``, ``.inertiaFunc(time,
state)``, ``.timeStep(deltaT)`` returning an IntegrationResult; for adaptive methods the
caller applies ``timeStepAdaptationFactor`` (as MAPLEAF's runner does).
"""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest

import rigidmotion as rm
from rigidmotion.errors import CallbackError
from rigidmotion.mapleaf import (
    AngularVelocity,
    ForceMomentSystem,
    Inertia,
    IntegrationResult,
    Quaternion,
    RigidBody,
    RigidBody_3DoF,
    RigidBodyState,
    RigidBodyState_3DoF,
    RigidBodyStateDerivative,
    StatefulRigidBody,
    StateList,
    Vector,
    to_core,
)

EPS = sys.float_info.epsilon
KEY = "SimControl.TimeStepAdaptation."


class SimDefinition:
    def __init__(self, **values: str) -> None:
        self.values = {KEY + k: v for k, v in values.items()}

    def getValue(self, key: str) -> str:
        return self.values[key]


def _initial() -> RigidBodyState:
    attitude = Quaternion(axisOfRotation=Vector(1, 1, 0), angle=0.3)
    return RigidBodyState(Vector(0, 0, 10), Vector(5, 0, 20), attitude, AngularVelocity(0.3, 1.0, 4.0))


def _forces(t, state):
    # A body-frame thrust acting behind the CG, plus a small couple.
    return ForceMomentSystem(
        Vector(0.2, 0.0, 50.0), location=Vector(0.05, 0.0, -1.0), moment=Vector(0.1, 0.0, 0.0)
    )


def _inertia(t, state):
    return Inertia(Vector(2.0, 3.0, 1.5), Vector(0, 0, 0.2), 4.0)


# ====================================================================== 3-DoF
@pytest.mark.parametrize(
    "mass", [lambda t, s: 2.0, lambda t, s: Inertia(Vector(1, 1, 1), Vector(0, 0, 0), 2.0)]
)
def test_three_dof_body_constant_force_is_exact_with_rk4(mass):
    """inertiaParam returns the mass (MAPLEAF) or an Inertia (its docstring; MAPLEAF raised)."""
    start = RigidBodyState_3DoF(Vector(0, 0, 0), Vector(1, 0, 0))
    body = RigidBody_3DoF(
        start, lambda t, s: ForceMomentSystem(Vector(0, 0, 4.0)), mass, integrationMethod="RK4"
    )
    for _ in range(10):
        result = body.timeStep(0.1)
    assert isinstance(result, IntegrationResult) and body.time == pytest.approx(1.0, rel=4 * EPS)
    # x = t, z = a t^2 / 2 with a = 2: RK4 is exact for polynomials of degree <= 4; 10 roundings.
    assert list(body.state.position) == pytest.approx([1.0, 0.0, 1.0], rel=16 * EPS)
    assert body.lastStateDerivative is result.derivativeEstimate


def test_three_dof_body_equals_the_core_body():
    def force(t, s):
        return ForceMomentSystem(Vector(-0.1 * s.velocity.X, 0.0, -9.81))

    body = RigidBody_3DoF(RigidBodyState_3DoF(Vector(0, 0, 0), Vector(30, 0, 30)), force, lambda t, s: 1.0,
                          startTime=2.0, integrationMethod="RK4")  # fmt: skip
    core_start = rm.RigidBodyState3DoF(rm.Vector(0, 0, 0), rm.Vector(30, 0, 30))
    core = rm.RigidBody3DoF(
        core_start, lambda t, s: rm.Vector(-0.1 * s.velocity.x, 0, -9.81), 1.0, method="RK4", t0=2.0
    )
    for _ in range(5):
        body.timeStep(0.2)
        core.step(0.2)
    # Both take their fixed steps on Python floats (integrate.unrolled, each component's
    # y + sum(h b_j k_j) summed left to right), on the same rates: equal to the bit.
    assert body.time == core.time
    assert list(to_core(body.state)) == list(core.state)


# ====================================================================== 6-DoF
def test_six_dof_body_equals_the_core_body():
    body = RigidBody(_initial(), _forces, _inertia, "RK4", honourForceLocation=True)
    core = rm.RigidBody(
        to_core(_initial()), lambda t, s: to_core(_forces(t, s)), to_core(_inertia(0, 0)), method="RK4"
    )
    for _ in range(10):
        body.timeStep(0.01)
        core.step(0.01)
    # Same equations, chart and tableau; the layer's derivative carries the angular velocity
    # in the global frame (MAPLEAF's convention), which the chart rotates back to the body
    # frame: a rotation round trip per stage rounds by a few EPS, so ~10 EPS per step.
    assert np.allclose(to_core(body.state), core.state, rtol=100 * EPS, atol=100 * EPS)
    assert body.time == pytest.approx(core.time, rel=4 * EPS)


def test_derivative_equals_the_core_body_derivative():
    body = RigidBody(_initial(), _forces, _inertia, honourForceLocation=True)
    core = rm.RigidBody(to_core(_initial()), lambda t, s: to_core(_forces(t, s)), to_core(_inertia(0, 0)))
    d = body.getRigidBodyStateDerivative(0.0, _initial())
    expected = core.derivative(0.0, to_core(_initial()))
    assert isinstance(d, RigidBodyStateDerivative)
    assert to_core(d.velocity) == expected.velocity and to_core(d.acceleration) == expected.acceleration
    assert to_core(d.angularAccel) == expected.angular_acceleration
    # MAPLEAF's derivative carries the global angular velocity (the core's unit-quaternion
    # rotation kernel and Quaternion.rotate round differently: a few EPS of |omega| ~ 4).
    omega_global = to_core(_initial().orientation).rotate(expected.angular_velocity)
    assert np.allclose(list(d.angularVelocity), list(omega_global), rtol=0, atol=16 * EPS)


def test_force_location_is_honoured_on_request():
    """MAPLEAF ignored ForceMomentSystem.location (section 12, item 15), and its own code
    relies on it (the launch rail's ForceMomentSystem(F) at the origin means "no moment"),
    so the layer keeps that by default; honourForceLocation=True moves a force F along z at
    r = (1, 0, 0) from the CG to the moment r x F = (0, -F, 0), the core's rule."""
    load = ForceMomentSystem(Vector(0, 0, 6.0), location=Vector(1, 0, 0))

    def body(**options):
        inertia = Inertia(Vector(2, 3, 4), Vector(0, 0, -1.0), 1.0)
        return RigidBody(RigidBodyState(), lambda t, s: load, lambda t, s: inertia, **options)

    d = body(honourForceLocation=True).getRigidBodyStateDerivative(0.0, RigidBodyState())
    assert list(d.angularAccel) == [0.0, -2.0, 0.0]  # r = (1, 0, 1) from the CG: -6 / Iyy, exact
    assert list(body().getRigidBodyStateDerivative(0.0, RigidBodyState()).angularAccel) == [0.0, 0.0, 0.0]


def test_moi_about_another_point_is_moved_to_the_cg():
    """MAPLEAF used MOI as the moments about the CG whatever MOICentroidLocation said."""
    about_tip = Inertia(Vector(13.0, 13.0, 1.0), Vector(0, 0, 0), 3.0, MOICentroidLocation=Vector(0, 0, 2.0))
    couple = ForceMomentSystem(Vector(0, 0, 0), moment=Vector(1.0, 0, 0))
    body = RigidBody(RigidBodyState(), lambda t, s: couple, lambda t, s: about_tip)
    d = body.getRigidBodyStateDerivative(0.0, RigidBodyState())
    # Ixx about the CG = 13 - m d^2 = 13 - 3 * 4 = 1, so the angular acceleration is 1 rad/s^2.
    assert list(d.angularAccel) == pytest.approx([1.0, 0.0, 0.0], rel=4 * EPS)


def test_inertia_callback_is_called_once_per_evaluation():
    """MAPLEAF called inertiaFunc twice per evaluation (8 times per RK4 step) to
    difference the CG position (section 12, item 15)."""
    calls = []

    def inertia(t, s):
        calls.append(t)
        return _inertia(t, s)

    RigidBody(_initial(), _forces, inertia, "RK4").timeStep(0.1)
    assert len(calls) == 4


def test_full_inertia_tensor_is_accepted():
    """MAPLEAF supported only a diagonal inertia; a core Inertia with products works."""
    tensor = rm.Inertia.from_products(2.0, rm.Vector(0, 0, 0), (2.0, 3.0, 4.0), (0.5, 0.0, 0.0))
    body = RigidBody(_initial(), _forces, lambda t, s: tensor, "RK4", honourForceLocation=True)
    core = rm.RigidBody(to_core(_initial()), lambda t, s: to_core(_forces(t, s)), tensor, method="RK4")
    body.timeStep(0.01)
    core.step(0.01)
    # One step; see test_six_dof_body_equals_the_core_body for the round-off bound.
    assert np.allclose(to_core(body.state), core.state, rtol=10 * EPS, atol=10 * EPS)


def test_start_time_and_settable_time():
    body = RigidBody(_initial(), _forces, _inertia, startTime=5.0)
    assert body.time == 5.0
    body.time = 0.0  # MAPLEAF sets .time by hand
    body.timeStep(0.1)
    assert body.time == 0.1


def test_bad_force_return_names_the_callback():
    def broken(t, s):
        return Vector(0, 0, 1)

    with pytest.raises(CallbackError, match=r"broken.*ForceMomentSystem"):
        RigidBody(_initial(), broken, _inertia).timeStep(0.1)


def test_adaptive_body_at_rest_does_not_crash():
    """Probe of section 12, item 3: RigidBody at rest with RK45Adaptive + elementary raised
    ZeroDivisionError."""
    body = RigidBody(RigidBodyState(), lambda t, s: ForceMomentSystem(Vector(0, 0, 0)),
                     lambda t, s: Inertia(Vector(1, 1, 1), Vector(0, 0, 0), 1.0), "RK45Adaptive",
                     simDefinition=SimDefinition(controller="elementary"))  # fmt: skip
    result = body.timeStep(0.1)
    assert result.dt == 0.1 and body.state == RigidBodyState()


def test_adaptive_body_with_the_caller_applying_the_factor():
    """A torque-free axisymmetric top: |L| and the kinetic energy are conserved and the
    attitude follows the closed form; the caller picks dt = result.dt * factor."""
    i, i3, w0 = 2.0, 1.0, (0.6, -0.3, 2.0)
    discarded = []
    body = RigidBody(
        RigidBodyState(angularVelocity=AngularVelocity(*w0)),
        lambda t, s: ForceMomentSystem(Vector(0, 0, 0)),
        lambda t, s: Inertia(Vector(i, i, i3), Vector(0, 0, 0), 1.0),
        "RK45Adaptive",
        discardedTimeStepCallback=discarded.append,
        simDefinition=SimDefinition(controller="PID", targetError="1e-9"),
    )
    dt, steps = 1.0, 0
    while body.time < 3.0:
        result = body.timeStep(min(dt, 3.0 - body.time))
        dt = result.dt * result.timeStepAdaptationFactor
        steps += 1
    assert body.time == pytest.approx(3.0, rel=4 * EPS) and steps > 3
    assert all(d is body.integrate for d in discarded)
    l_global = rm.Quaternion.identity().rotate(rm.Vector(i * w0[0], i * w0[1], i3 * w0[2]))
    spin = rm.Quaternion.from_rotation_vector(rm.Vector(0, 0, (i - i3) * w0[2] / i * body.time))
    exact = rm.Quaternion.from_rotation_vector(l_global * (body.time / i)) * spin
    # Per-step errors are held below targetError / 100 = 1e-11 rad for the attitude; over
    # ~10-100 steps they add up to well below 1e-8 rad.
    assert (exact.conjugate() * to_core(body.state.orientation)).angle() < 1e-8


# ====================================================================== stateful
def test_stateful_body_with_an_extra_variable():
    """Seed: 'Pass in the current value of a parameter which needs to be integrated, and a
    derivative function [of] the current time and StateList'."""
    burn_rate = 0.2

    def thrust(t, state):
        return ForceMomentSystem(Vector(0, 0, 10.0 if state.propellant > 0 else 0.0))

    mass = Inertia(Vector(1, 1, 1), Vector(0, 0, 0), 2.0)
    body = StatefulRigidBody(RigidBodyState(), thrust, lambda t, s: mass, "RK4")
    body.addStateVariable("propellant", 1.0, lambda t, s: -burn_rate)
    assert isinstance(body.state, StateList) and body.state.propellant == 1.0
    for _ in range(20):
        body.timeStep(0.1)
    # Linear in time: RK4 exact up to 20 roundings.
    assert body.state.propellant == pytest.approx(1.0 - burn_rate * 2.0, abs=32 * EPS)
    # a = 10 / 2 = 5 m/s^2 along body z (identity attitude): z = 5 t^2 / 2 = 10 m at t = 2.
    assert list(body.state.position) == pytest.approx([0.0, 0.0, 10.0], rel=64 * EPS)
    assert body.state.getLogHeader() == " StateVariable0 propellant"


def test_stateful_body_with_a_second_rigid_body_state():
    """As in MAPLEAF's tests: getRigidBodyStateDerivative as the derivative of a second
    RigidBodyState; it reads element 0 through the StateList, so both evolve alike."""
    body = StatefulRigidBody(_initial(), _forces, _inertia, "RK4")
    body.addStateVariable("secondBody", _initial(), body.getRigidBodyStateDerivative)
    for _ in range(5):
        body.timeStep(0.01)
    first, second = body.state[0], body.state.secondBody
    assert np.allclose(to_core(first), to_core(second), rtol=0, atol=0)


def test_stateful_body_equals_the_plain_body_for_its_rigid_part():
    stateful = StatefulRigidBody(_initial(), _forces, _inertia, "RK4")
    stateful.addStateVariable("x", 0.0, lambda t, s: 1.0)
    plain = RigidBody(_initial(), _forces, _inertia, "RK4")
    for _ in range(5):
        stateful.timeStep(0.02)
        plain.timeStep(0.02)
    assert to_core(stateful.state[0]) == to_core(plain.state)
    assert stateful.state.x == pytest.approx(0.1, rel=8 * EPS) and not math.isnan(stateful.state.x)


def test_inertia_rate_term_through_a_core_inertia_pair():
    """MAPLEAF had no dI/dt term (section 12, item 15). Returning (rigidmotion.Inertia,
    rigidmotion.InertiaRate) adds J' w: a spinning body whose axial moment shrinks as
    J(t) = J0 - k t spins up as w(t) = J0 w0 / J(t) (angular momentum J w is conserved)."""
    j0, k, w0 = 2.0, 0.5, 3.0

    def inertia(t, s):
        mass = rm.Inertia(1.0, rm.Vector(0, 0, 0), (2.0, 2.0, j0 - k * t))
        return mass, rm.InertiaRate(tensor_rate=(0.0, 0.0, -k))

    body = RigidBody(
        RigidBodyState(angularVelocity=AngularVelocity(0, 0, w0)),
        lambda t, s: ForceMomentSystem(Vector(0, 0, 0)),
        inertia,
        "RK4",
    )
    for _ in range(20):
        body.timeStep(0.1)
    # RK4 at h = 0.1 on w' = k w / (J0 - k t): local error ~ h^5 w^(5)/120 ~ 1e-7 per step.
    assert body.state.angularVelocity.angVel() == pytest.approx(j0 * w0 / (j0 - k * 2.0), rel=1e-6)
