"""integratorFactory, ClassicalIntegrator, AdaptiveIntegrator and IntegrationResult.

Written from the seed's signatures (``integratorFactory(integrationMethod, simDefinition,
discardedTimeStepCallback)``, integrators called as ``(initVal, initTime, derivativeFunc,
dt)``) and the defaults table of ../shared/reference/mapleaf-motion-behaviour.md, section 9.
"""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest

import rigidmotion as rm
from rigidmotion.errors import (
    CallbackError,
    InvalidTypeError,
    InvalidValueError,
    StepSizeError,
    UnknownNameError,
)
from rigidmotion.integrate import IController, Integrator, PIDController
from rigidmotion.mapleaf import (
    AdaptiveIntegrator,
    AngularVelocity,
    ClassicalIntegrator,
    IntegrationResult,
    Quaternion,
    RigidBodyState,
    RigidBodyState_3DoF,
    RigidBodyStateDerivative,
    RigidBodyStateDerivative_3DoF,
    StateList,
    Vector,
    integratorFactory,
    to_core,
)

EPS = sys.float_info.epsilon
KEY = "SimControl.TimeStepAdaptation."


class SimDefinition:
    """MAPLEAF's SimDefinition interface: getValue(key), KeyError for a missing key."""

    def __init__(self, values: dict[str, str]) -> None:
        self.values = {KEY + k: v for k, v in values.items()}
        self.asked: list[str] = []

    def getValue(self, key: str) -> str:
        self.asked.append(key)
        return self.values[key]


def decay(t, y):
    return -y


# ====================================================================== fixed step
@pytest.mark.parametrize("method", ["Euler", "RK2Midpoint", "RK2Heun", "RK4", "RK4_3/8"])
def test_classical_methods_equal_the_core_engine(method):
    integrator = integratorFactory(method)
    assert isinstance(integrator, ClassicalIntegrator) and integrator.method == method
    result = integrator(1.0, 0.0, decay, 0.1)
    # The layer's fixed steps run on the core's float path (float_fun), which sums the stages of
    # equal weight first: bit-equal to the core on that path (the NumPy stepper's order differs
    # by rounding).
    core = Integrator(lambda t, y: -y, 0.0, [1.0], method=method, adaptive=False,
                      float_fun=lambda t, y: (-y[0],)).step(0.1)  # fmt: skip
    assert isinstance(result, IntegrationResult)
    assert result.newValue == core.y[0] and result.dt == 0.1
    assert result.timeStepAdaptationFactor == 1.0 and result.errorMagEstimate == 0.0


def test_euler_derivative_estimate_is_the_initial_slope():
    """Seed: derivativeEstimate is the b-weighted slope; for Euler it is k1 = f(t0, y0)."""
    result = integratorFactory("Euler")(2.0, 0.0, decay, 0.25)
    # (y1 - y0) / dt with y1 = y0 + dt k1: one subtraction and one division round.
    assert result.derivativeEstimate == pytest.approx(-2.0, rel=4 * EPS)


def test_rk4_on_a_vector_value():
    """y' = A y for a Vector: a rotation about z at 1 rad/s, RK4's truncation error is h^5/120."""
    integrator = integratorFactory("RK4")
    value, t = Vector(1, 0, 0), 0.0
    for _ in range(10):
        result = integrator(value, t, lambda t, v: Vector(-v.Y, v.X, 0.0), 0.1)
        value, t = result.newValue, t + result.dt
    assert type(value) is Vector
    # Ten steps of local error h^5/120 ~ 8e-8 (fifth-order term of exp(ih)).
    assert list(value) == pytest.approx([math.cos(1.0), math.sin(1.0), 0.0], abs=1e-6)


def test_zero_step_returns_the_value_unchanged():
    """MAPLEAF's tableau methods divided by dt * a, so dt = 0 raised ZeroDivisionError (item 18)."""
    result = integratorFactory("RK4")(3.0, 1.0, decay, 0.0)
    assert result.newValue == 3.0 and result.dt == 0.0 and result.derivativeEstimate == -3.0


def test_backward_step():
    result = integratorFactory("RK4")(math.exp(-1.0), 1.0, decay, -1e-3)
    # RK4 local error ~ h^5/120 * y ~ 3e-18: round-off dominates.
    assert result.newValue == pytest.approx(math.exp(-1.0 + 1e-3), rel=8 * EPS) and result.dt == -1e-3


def test_unknown_method_names_the_valid_ones():
    with pytest.raises(UnknownNameError, match=r"unknown integration method 'RK5'.*RK45Adaptive"):
        integratorFactory("RK5")
    with pytest.raises(ValueError, match="no error estimate"):
        AdaptiveIntegrator("RK4")


# ====================================================================== settings
def test_adaptive_settings_from_a_getvalue_object_with_defaults():
    """Keys given by the object are used; missing ones take defaultConfigValues (section 9)."""
    sim = SimDefinition({"controller": "elementary", "targetError": "1e-5", "maxTimeStep": "5"})
    integrator = integratorFactory("RK45Adaptive", sim)
    assert isinstance(integrator, AdaptiveIntegrator)
    assert (integrator.controller, integrator.targetError, integrator.maxTimeStep) == (
        "elementary",
        1e-5,
        5.0,
    )
    assert (integrator.minFactor, integrator.maxFactor, integrator.minTimeStep) == (0.3, 1.5, 0.0001)
    assert integrator.safetyFactor == 0.9
    assert KEY + "PID.coefficients" in sim.asked and KEY + "Elementary.safetyFactor" in sim.asked


def test_adaptive_settings_of_the_mapleaf_test_file_from_a_mapping():
    """The AdaptTimeStep.mapleaf column of the table in section 9."""
    values = {"controller": "PID", "PID.coefficients": "-0.02 -0.002 0", "targetError": "0.001",
              "minFactor": "0.3", "maxFactor": "1.5", "minTimeStep": "0.001", "maxTimeStep": "5"}  # fmt: skip
    integrator = integratorFactory("RK23Adaptive", {KEY + k: v for k, v in values.items()})
    assert integrator.PIDCoeffs == (-0.02, -0.002, 0.0)
    assert (integrator.minTimeStep, integrator.maxTimeStep, integrator.targetError) == (0.001, 5.0, 0.001)


def test_adaptive_defaults_without_a_sim_definition():
    integrator = integratorFactory("RK45Adaptive")
    assert (
        integrator.controller == "PID" and integrator.targetError == 0.001 and integrator.maxTimeStep == 30.0
    )
    assert integrator.PIDCoeffs == (-0.01, -0.001, 0.0)


@pytest.mark.parametrize(
    "name", ["elementary", "Elementary", "PID", "pid", "constant", "Constant", "CONSTANT"]
)
def test_every_controller_works_in_any_case(name):
    """MAPLEAF: 'constant'/'Constant' crash in the factory, the class default 'constant'
    raises, and case matters (section 12, item 4)."""
    integrator = integratorFactory("RK45Adaptive", {KEY + "controller": name})
    result = integrator(1.0, 0.0, decay, 0.01)
    # RK45 at h = 0.01 on y' = -y: local error ~ h^6/720 ~ 1e-15, far below targetError.
    assert result.newValue == pytest.approx(math.exp(-0.01), abs=1e-12) and result.dt == 0.01
    assert AdaptiveIntegrator()(1.0, 0.0, decay, 0.01).dt == 0.01  # the class default controller


def test_constant_controller_keeps_the_step():
    """MAPLEAF's 'Constant' returned the safety factor, 0.9, so dt shrank by 10% per step."""
    integrator = integratorFactory("RK45Adaptive", {KEY + "controller": "constant"})
    assert integrator(1.0, 0.0, decay, 0.01).timeStepAdaptationFactor == 1.0


def test_bad_settings_name_the_setting():
    with pytest.raises(UnknownNameError, match=r"controller 'fuzzy'.*elementary"):
        integratorFactory("RK45Adaptive", {KEY + "controller": "fuzzy"})
    with pytest.raises(InvalidValueError, match="minFactor < 1 <= maxFactor"):
        integratorFactory("RK45Adaptive", {KEY + "maxFactor": "0.5"})
    with pytest.raises(InvalidValueError, match="targetError must be > 0"):
        integratorFactory("RK45Adaptive", {KEY + "targetError": "0"})
    with pytest.raises(InvalidValueError, match=r"PID\.coefficients must be three numbers"):
        integratorFactory("RK45Adaptive", {KEY + "PID.coefficients": "1 2"})
    with pytest.raises(InvalidTypeError, match="getValue"):
        integratorFactory("RK45Adaptive", 3.0)


# ====================================================================== adaptive stepping
def test_adaptive_step_equals_the_core_engine_with_the_documented_mapping():
    """targetError is the absolute tolerance of the max-norm (rtol = 0), the controller
    the core's I controller with MAPLEAF's factors."""
    sim = {KEY + "controller": "elementary", KEY + "targetError": "1e-6"}
    value = StateList([1.0, 2.0, -0.5])

    def rates(t, s):
        return StateList([-s[0], s[0] - s[1], math.sin(t)])

    result = integratorFactory("RK45Adaptive", sim)(value, 0.0, rates, 0.4)
    controller = IController(safety=0.9, min_factor=0.3, max_factor=1.5)
    core = Integrator(
        lambda t, y: [-y[0], y[0] - y[1], math.sin(t)], 0.0, list(value), method="RK45", rtol=0.0, atol=1e-6,
        norm="max", min_step=1e-4, max_step=30.0, controller=controller,
    )  # fmt: skip
    expected = core.step(0.4, t_bound=0.4)
    assert list(result.newValue) == expected.y.tolist() and result.dt == expected.h
    assert result.timeStepAdaptationFactor == expected.h_next / expected.h
    assert result.errorMagEstimate == expected.error_norm * 1e-6 <= 1e-6


def test_discarded_steps_call_the_callback_with_the_integrator():
    calls = []
    integrator = integratorFactory("RK45Adaptive", {KEY + "targetError": "1e-9"}, calls.append)
    result = integrator(1.0, 0.0, lambda t, y: -50.0 * y, 0.5)
    assert result.dt < 0.5 and len(calls) >= 1 and all(c is integrator for c in calls)
    controller = PIDController(safety=0.9, min_factor=0.3, max_factor=1.5)  # the default "PID"
    core = Integrator(lambda t, y: -50.0 * y, 0.0, [1.0], method="RK45", rtol=0.0, atol=1e-9, norm="max",
                      min_step=1e-4, max_step=30.0, controller=controller)  # fmt: skip
    assert len(calls) == core.step(0.5, t_bound=0.5).n_rejected  # once per discarded attempt
    # The accepted step meets the target (MAPLEAF accepted up to 20 x targetError).
    assert result.errorMagEstimate <= 1e-9


def test_no_derivative_is_reused_between_calls():
    """MAPLEAF's FSAL cache was reused whatever the new initVal: y' = -y from 5.0 right
    after a step from 1.0 gave 4.558 instead of 4.524 (section 12, item 5)."""
    integrator = integratorFactory("RK45Adaptive", {KEY + "controller": "constant"})
    integrator(1.0, 0.0, decay, 0.1)
    second = integrator(5.0, 0.1, decay, 0.1)
    fresh = integratorFactory("RK45Adaptive", {KEY + "controller": "constant"})(5.0, 0.1, decay, 0.1)
    assert second.newValue == fresh.newValue
    # RK45 local error at h = 0.1: ~ h^6/720 * 5 ~ 7e-9.
    assert second.newValue == pytest.approx(5.0 * math.exp(-0.1), abs=1e-7)


def test_huge_target_error_does_not_crash():
    """MAPLEAF: targetError >= 5e5 left the retry loop unentered (UnboundLocalError, item 6)."""
    result = integratorFactory("RK45Adaptive", {KEY + "targetError": "1e6"})(1.0, 0.0, decay, 0.1)
    assert result.dt == 0.1


def test_zero_error_estimate_does_not_crash_the_elementary_controller():
    """MAPLEAF's elementary controller divided by the error (ZeroDivisionError, item 3)."""
    integrator = integratorFactory("RK45Adaptive", {KEY + "controller": "elementary"})
    result = integrator(2.0, 0.0, lambda t, y: 0.0, 0.1)  # at rest: the error estimate is exactly 0
    assert result.newValue == 2.0 and result.errorMagEstimate == 0.0
    # The factor is maxFactor; h_next / h rounds once.
    assert result.timeStepAdaptationFactor == pytest.approx(1.5, rel=2 * EPS)


def test_a_step_below_min_time_step_is_taken_as_requested():
    """MAPLEAF raised a requested dt below minTimeStep to minTimeStep, overshooting end times."""
    integrator = integratorFactory("RK45Adaptive", {KEY + "minTimeStep": "0.01"})
    assert integrator(1.0, 0.0, decay, 0.001).dt == 0.001


def test_unreachable_target_raises_instead_of_accepting():
    """MAPLEAF accepted a step at minTimeStep whatever its error (section 12, item 6)."""
    sim = {KEY + "targetError": "1e-14", KEY + "minTimeStep": "0.5", KEY + "maxTimeStep": "0.5"}
    with pytest.raises(StepSizeError, match="cannot meet the tolerance"):
        integratorFactory("RK45Adaptive", sim)(1.0, 0.0, decay, 0.5)


def test_max_time_step_limits_the_suggested_step():
    """MAPLEAF takes a requested dt above maxTimeStep as its first attempt; maxTimeStep
    bounds the next step it suggests (see test_mapleaf_step_semantics.py)."""
    integrator = integratorFactory("RK45Adaptive", {KEY + "maxTimeStep": "0.05"})
    result = integrator(1.0, 0.0, decay, 0.2)  # local error ~h^6/720 ~ 1e-7 < targetError 1e-3
    assert result.dt == 0.2
    assert result.dt * result.timeStepAdaptationFactor <= 0.05 * (1 + 2 * EPS)  # one division rounds


# ====================================================================== state objects
def test_state_list_with_a_three_dof_state_and_a_variable():
    """Free fall from rest with a linearly draining tank: RK4 is exact for both (polynomials
    of degree <= 2), so only round-off remains."""
    state = StateList([RigidBodyState_3DoF(Vector(0, 0, 100), Vector(0, 0, 0)), 1.0],
                      variableNames=[None, "tank"])  # fmt: skip

    def rates(t, s):
        return StateList([RigidBodyStateDerivative_3DoF(s.velocity, Vector(0, 0, -9.81)), -0.1])

    integrator, t = integratorFactory("RK4"), 0.0
    for _ in range(20):
        result = integrator(state, t, rates, 0.1)
        state, t = result.newValue, t + result.dt
    assert isinstance(state, StateList) and state.tank == pytest.approx(0.8, abs=8 * EPS)
    # z = 100 - g t^2 / 2 at t = 2 s; 20 steps of rounding at |z| ~ 100.
    assert list(state.position) == pytest.approx([0.0, 0.0, 100 - 9.81 * 2.0], abs=1e-12)
    assert isinstance(result.derivativeEstimate, StateList)
    assert result.derivativeEstimate.tank == pytest.approx(-0.1, rel=1e-12)  # (new - old) / dt rounding


def _spin_rates(t, s):
    """A MAPLEAF-style derivative function: torque-free, no force; angularVelocity global."""
    return RigidBodyStateDerivative(
        s.velocity,
        Vector(0, 0, 0),
        AngularVelocity._fromCore(to_core(s.orientation).rotate(to_core(s.angularVelocity))),
        AngularVelocity(0, 0, 0),
    )


@pytest.mark.parametrize("method", ["RK45Adaptive", "RK23Adaptive", "RK78Adaptive", "RK4"])
def test_fast_spin_attitude_is_exact_at_any_step(method):
    """MAPLEAF: above ~2 pi rad/s every adaptive method gave wrong stage attitudes and
    errors of ~1e-2 whatever the dt (section 12, item 1)."""
    q0 = Quaternion(axisOfRotation=Vector(1, 2, 0), angle=0.4)
    state = RigidBodyState(Vector(0, 0, 0), Vector(1, 0, 0), q0, AngularVelocity(0, 0, 10.0))
    integrator = integratorFactory(method, {KEY + "targetError": "1e-9"})
    t = 0.0
    while t < 1.0:
        result = integrator(state, t, _spin_rates, 0.25)
        state, t = result.newValue, t + result.dt
    exact = to_core(q0) * rm.Quaternion.from_rotation_vector(rm.Vector(0, 0, 10.0 * t))
    # Constant body rate: the chart integrates it exactly; round-off grows ~EPS per step.
    assert abs(abs(to_core(state.orientation).dot(exact)) - 1.0) < 1e-13
    assert list(state.position) == pytest.approx([t, 0.0, 0.0], rel=1e-12)  # uniform motion at 1 m/s


def _symmetric_top(i, i3, q0, w0, t):
    """Closed-form torque-free axisymmetric body (symmetry axis body z), e.g. Landau &
    Lifshitz, Mechanics, sect. 33: q(t) = exp(|L|/I t L_hat) q0 exp((I - I3)/I w3 t e3)."""
    wx, wy, wz = w0
    l_global = q0.rotate(rm.Vector(i * wx, i * wy, i3 * wz))
    spin = rm.Quaternion.from_rotation_vector(rm.Vector(0, 0, (i - i3) * wz / i * t))
    return rm.Quaternion.from_rotation_vector(l_global * (t / i)) * q0 * spin


def _top_rates(i, i3):
    def rates(t, s):
        w = to_core(s.angularVelocity)
        dw = rm.Vector((i - i3) / i * w.y * w.z, (i3 - i) / i * w.z * w.x, 0.0)  # Euler's equations
        omega_global = to_core(s.orientation).rotate(w)
        zero = Vector(0, 0, 0)
        return RigidBodyStateDerivative(
            zero, zero, AngularVelocity._fromCore(omega_global), AngularVelocity._fromCore(dw)
        )

    return rates


def test_attitude_converges_at_the_methods_order():
    """MAPLEAF's attitude was 2nd order for every method (section 12, item 2); RK4 on the
    Lie-group chart gives order 4."""
    i, i3, q0, w0 = 2.0, 1.0, rm.Quaternion.from_euler(0.2, -0.1, 0.3), (0.6, -0.3, 2.0)
    errors = []
    for n in (20, 40):
        state = RigidBodyState(orientation=Quaternion._fromCore(q0), angularVelocity=AngularVelocity(*w0))
        integrator, dt = integratorFactory("RK4"), 2.0 / n
        for k in range(n):
            state = integrator(state, k * dt, _top_rates(i, i3), dt).newValue
        exact = _symmetric_top(i, i3, q0, w0, 2.0)
        errors.append((exact.conjugate() * to_core(state.orientation)).angle())  # radians
    order = math.log2(errors[0] / errors[1])
    # Asymptotic order 4; at these steps (errors ~6e-6 and ~4e-7 rad, far above round-off)
    # the observed slope is 4.00, so 0.1 of margin is ample; MAPLEAF's is 2.0.
    assert order > 3.9


# ====================================================================== errors
def test_bad_values_and_derivatives_raise_library_errors():
    integrator = integratorFactory("RK4")
    with pytest.raises(InvalidTypeError, match="derivativeFunc must be callable"):
        integrator(1.0, 0.0, 3.0, 0.1)
    with pytest.raises(InvalidTypeError, match="integrate numbers, Vectors"):
        integrator("a", 0.0, decay, 0.1)
    with pytest.raises(CallbackError, match="must return a RigidBodyStateDerivative"):
        integrator(RigidBodyState(), 0.0, lambda t, s: 1.0, 0.1)
    with pytest.raises(CallbackError, match="StateList of 2 derivatives"):
        integrator(StateList([1.0, 2.0]), 0.0, lambda t, s: StateList([1.0]), 0.1)
    with pytest.raises(rm.IntegrationError, match="non-finite derivative"):
        integrator(1.0, 0.0, lambda t, y: math.nan, 0.1)
    assert np.isfinite(integrator(1.0, 0.0, decay, 0.1).newValue)


def test_integrators_use_the_registrys_read_only_tableaus():
    """MAPLEAF replaced the zeros of its tableaus by 1e-16, in place (section 12, item 18)."""
    for name in ("RK4", "RK45Adaptive"):
        integrator = integratorFactory(name)
        assert integrator.tableau is rm.integrate.get_tableau(name)
        assert not integrator.tableau.a.flags.writeable
        assert integrator.tableau.a[0, 0] == 0.0


def test_main_api_values_are_pointed_to_from_core():
    with pytest.raises(InvalidTypeError, match=r"from_core\(value\)"):
        integratorFactory("RK4")(rm.RigidBodyState(), 0.0, decay, 0.1)


def test_changed_settings_take_effect_on_the_next_call():
    integrator = integratorFactory("RK45Adaptive", {KEY + "targetError": "1.0"})
    loose = integrator(1.0, 0.0, lambda t, y: -5.0 * y, 0.1)
    integrator.targetError = 1e-10
    tight = integrator(1.0, 0.0, lambda t, y: -5.0 * y, 0.1)  # local error ~(h lambda)^6/720 ~ 2e-5
    assert loose.dt == 0.1 and tight.dt < 0.1 and tight.errorMagEstimate <= 1e-10
    integrator.controller = "bogus"
    with pytest.raises(UnknownNameError, match="bogus"):
        integrator(1.0, 0.0, decay, 0.1)
