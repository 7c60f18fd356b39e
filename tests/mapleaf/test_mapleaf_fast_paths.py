"""The layer's fast paths give the slow paths' results, and the inertia check is opt-in (issue 15).

- ``RigidBody._chartRates`` (what the layer's integrators step a 6-DoF body with) against
  the generic route: ``getRigidBodyStateDerivative`` and the 6-DoF layout's ``rate``.
- ``RigidBody.timeStep`` on the fused path against a body whose subclass overrides the
  derivative (which the integrators then call as MAPLEAF's ``f(time, state)``).
- ``IntegrationResult.derivativeEstimate`` built on first access equals the eager one.
- A diagonal inertia that violates the triangle inequality: MAPLEAF's behaviour by
  default (integrated), the core's check with ``physical=True``; the core seam
  ``rigidmotion.Inertia(..., physical=False)``.
"""

from __future__ import annotations

import math
import pickle
import sys

import pytest

import rigidmotion as rm
from rigidmotion.errors import CallbackError, InvalidTypeError, MassPropertiesError
from rigidmotion.mapleaf import (
    AngularVelocity,
    ForceMomentSystem,
    Inertia,
    IntegrationResult,
    Quaternion,
    RigidBody,
    RigidBodyState,
    Vector,
    integratorFactory,
)
from rigidmotion.mapleaf._layout import layout_for

EPS = sys.float_info.epsilon


def _state() -> RigidBodyState:
    attitude = Quaternion(axisOfRotation=Vector(1, 2, 0.5), angle=0.7)
    return RigidBodyState(Vector(1, 2, 30), Vector(5, -1, 20), attitude, AngularVelocity(0.3, -1.0, 4.0))


def _forces(t, state):
    # Depends on the state (so a wrong state at a stage would show) and acts off the CG.
    v = state.velocity
    force = Vector(0.1 * v.X, 0.2, 50.0 - 0.01 * v.Z)
    return ForceMomentSystem(force, location=Vector(0.05, 0.0, -1.0), moment=Vector(0.1, 0.0, 0.2))


def _inertia(t, state):
    return Inertia(Vector(2.0, 3.0, 1.5), Vector(0, 0, 0.2 - 0.01 * t), 4.0 - 0.1 * t)


class _GenericBody(RigidBody):
    """Overrides the derivative (unchanged), so the integrators take MAPLEAF's generic route."""

    def getRigidBodyStateDerivative(self, time, state):
        return super().getRigidBodyStateDerivative(time, state)


@pytest.mark.parametrize("theta", [(0.0, 0.0, 0.0), (0.02, -0.01, 0.03)])
def test_fused_chart_rates_equal_the_generic_route(theta):
    body = RigidBody(_state(), _forces, _inertia, "RK4")
    layout = layout_for(body.state)
    y: list[float] = []
    layout.flatten(body.state, y)
    y[6:9] = theta  # a stage inside the step: the attitude is q0 exp(theta)
    fused = body._chartRates(0.3, y, layout.q0)
    generic: list[float] = []
    layout.rate(body.getRigidBodyStateDerivative(0.3, layout.build(y, 0)), y, 0, generic)
    # The generic route rotates the body rates to the global frame and back: each
    # rotation computes a component with ~12 flops on terms bounded by 3 |w| (unit q),
    # so the round trip errs by <= 2 * 36 eps |w|; the other rates are the same floats.
    w = math.hypot(*y[9:12])
    for i, (a, b) in enumerate(zip(fused, generic, strict=True)):
        bound = 72 * EPS * max(w, abs(b)) if 6 <= i < 9 else 4 * EPS * abs(b)
        assert abs(a - b) <= bound, (i, a, b)


@pytest.mark.parametrize("method", ["RK4", "RK45Adaptive"])
def test_fused_time_step_equals_the_generic_route(method):
    fast = RigidBody(_state(), _forces, _inertia, method)
    slow = _GenericBody(_state(), _forces, _inertia, method)
    for body in (fast, slow):
        for _ in range(5):
            body.timeStep(0.01)  # small enough to be accepted as requested (adaptive too)
    assert fast.time == slow.time == pytest.approx(0.05, rel=8 * EPS)  # the same steps were taken
    # Every stage's rates agree to 72 eps |w| (above); 5 steps of h = 0.01 with the
    # Lipschitz constant of these rates (~|w| = 4 /s) amplify that by < e^(0.05 * 4) < 2,
    # and the states are of size <= 40 m, 40 m/s: 1e-12 relative is far above that and far
    # below any wrong rate (which would be O(h) = 1e-2 relative).
    for name in ("position", "velocity", "angularVelocity"):
        a, b = getattr(fast.state, name), getattr(slow.state, name)
        assert list(a) == pytest.approx(list(b), rel=1e-12, abs=1e-12)
    assert list(fast.state.orientation) == pytest.approx(list(slow.state.orientation), abs=1e-13)


def test_the_derivative_estimate_built_on_access_equals_the_eager_one():
    body = RigidBody(_state(), _forces, _inertia, "RK4")
    start = body.state
    result = body.timeStep(0.01)
    estimate = result.derivativeEstimate
    assert body.lastStateDerivative is estimate and result.derivativeEstimate is estimate
    # The eager definition: (new - old) / dt per component of the chart (velocity, acceleration).
    dt = result.dt
    expected_v = [(b - a) / dt for a, b in zip(start.position, result.newValue.position, strict=True)]
    assert list(estimate.velocity) == pytest.approx(expected_v, rel=8 * EPS)
    body.lastStateDerivative = "mine"
    assert body.lastStateDerivative == "mine"
    kept = IntegrationResult(1.0, 0.1, 2.0)
    assert kept.derivativeEstimate == 2.0


def test_a_subclass_derivative_is_what_the_body_steps_with():
    calls = []

    class Counting(RigidBody):
        def getRigidBodyStateDerivative(self, time, state):
            calls.append(time)
            return super().getRigidBodyStateDerivative(time, state)

    Counting(_state(), _forces, _inertia, "RK4").timeStep(0.1)
    assert calls == pytest.approx([0.0, 0.05, 0.05, 0.1], abs=1e-15)


def test_the_inertia_callback_is_called_once_per_evaluation_and_bad_results_are_refused():
    calls = []

    def inertia(t, state):
        calls.append(t)
        return Inertia(Vector(2.0, 3.0, 1.5), Vector(0, 0, 0), 4.0)

    RigidBody(_state(), _forces, inertia, "RK4").timeStep(0.1)
    assert len(calls) == 4
    body = RigidBody(_state(), _forces, lambda t, s: 4.0, "RK4")
    with pytest.raises(CallbackError, match="must return an Inertia"):
        body.timeStep(0.1)


# ---------------------------------------------------------------------- triangle inequality
def _spin_up(inertia):
    """A body at rest under a constant moment about z: w_z = M t / Izz (RK4 exact: linear)."""
    force = ForceMomentSystem(Vector(0, 0, 0), moment=Vector(0, 0, 2.0))
    body = RigidBody(RigidBodyState(), lambda t, s: force, lambda t, s: inertia, "RK4")
    for _ in range(10):
        body.timeStep(0.1)
    return body


def test_the_body_integrates_a_diagonal_inertia_that_violates_the_triangle_inequality():
    """MAPLEAF's behaviour by default: moments (1, 1, 5) have no mass distribution, yet are used."""
    body = _spin_up(Inertia(Vector(1, 1, 5), Vector(0, 0, 0), 2.0))
    # w_z(1 s) = 2 N m * 1 s / 5 kg m^2 = 0.4 rad/s; 10 RK4 steps of a linear rate: 10 roundings.
    spin = body.state.angularVelocity.Z
    assert spin == pytest.approx(0.4, rel=16 * EPS)
    assert list(body.state.angularVelocity)[:2] == [0.0, 0.0]


def test_the_physical_check_is_opt_in():
    physical = Inertia(Vector(1, 1, 5), Vector(0, 0, 0), 2.0, physical=True)
    with pytest.raises(MassPropertiesError, match="triangle inequality"):
        _spin_up(physical)
    combined = physical + Inertia(Vector(1, 1, 1), Vector(0, 0, 1), 1.0, physical=True)
    assert combined.physical is True
    assert (physical + Inertia(Vector(1, 1, 1), Vector(0, 0, 1), 1.0)).physical is False
    with pytest.raises(InvalidTypeError, match="physical must be True or False"):
        Inertia(Vector(1, 1, 1), Vector(0, 0, 0), 1.0, physical="yes")


def test_the_core_seam_skips_only_the_triangle_inequality():
    loose = rm.Inertia(2.0, rm.Vector(0, 0, 0), (1.0, 1.0, 5.0), physical=False)
    assert loose.physical is False and rm.Inertia(2.0).physical is True
    with pytest.raises(MassPropertiesError, match="triangle inequality"):
        rm.Inertia(2.0, rm.Vector(0, 0, 0), (1.0, 1.0, 5.0))
    with pytest.raises(MassPropertiesError, match="positive definite"):  # the equations need J^-1
        rm.Inertia(2.0, rm.Vector(0, 0, 0), (1.0, -1.0, 5.0), physical=False)
    again = pickle.loads(pickle.dumps(loose))
    assert again == loose and again.physical is False and "physical=False" in repr(loose)
    assert (loose + rm.Inertia(1.0)).physical is False
    assert (rm.Inertia(1.0) + rm.Inertia(1.0, rm.Vector(0, 0, 1))).physical is True
    assert Inertia._fromCore(loose).physical is False
    with pytest.raises(InvalidTypeError):
        rm.Inertia(1.0, physical=1)


def test_the_layer_default_matches_integrator_factory_bodies():
    # integratorFactory's integrators step a body built by hand the same way (no body-specific path).
    body = RigidBody(_state(), _forces, _inertia, "RK4")
    body.integrate = integratorFactory("RK4")
    other = RigidBody(_state(), _forces, _inertia, "RK4")
    body.timeStep(0.05)
    other.timeStep(0.05)
    assert list(body.state.position) == list(other.state.position)
