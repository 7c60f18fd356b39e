"""Limits: max_steps, steps that do not advance time, stiffness and hopeless spans (issue 13, item 4)."""

from __future__ import annotations

import numpy as np
import pytest

import rigidmotion.integrate as ri
from rigidmotion import RigidBody3DoF, RigidBodyState3DoF, Vector
from rigidmotion.errors import (
    InvalidTypeError,
    InvalidValueError,
    MaxStepsError,
    StepSizeError,
    StiffnessError,
)
from rigidmotion.integrate import control
from rigidmotion.simulation.runner import Simulation


def test_blow_up_ends_quickly_for_every_embedded_pair():
    # y' = y^2, y(0) = 1 blows up at t = 1; no method may run on or accept t + h == t.
    for method in ("RK12", "RK23", "RK45", "DOP853"):
        with pytest.raises((StepSizeError, MaxStepsError), match=r"t=(0\.9999|1\.0)"):
            ri.solve(lambda t, y: [y[0] ** 2], (0, 2), [1.0], method=method)


def test_rk12_blow_up_message_names_the_time_and_the_fix():
    with pytest.raises(
        MaxStepsError, match=r"cannot reach t_bound=2\.0 within max_steps=1000000.*singularity"
    ):
        ri.solve(lambda t, y: [y[0] ** 2], (0, 2), [1.0], method="RK12")


def test_van_der_pol_mu_1000_is_named_stiff():
    mu = 1000.0

    def vdp(t, y):
        return [y[1], mu * (1.0 - y[0] ** 2) * y[1] - y[0]]

    with pytest.raises(
        StiffnessError, match=r"appears stiff at t=.*RK45.*implicit method \(e\.g\. scipy's Radau/BDF"
    ):
        ri.solve(vdp, (0.0, 3000.0), [2.0, 0.0], method="RK45")


def test_stiff_linear_problem_is_named_stiff_in_a_simulation_too():
    # A point mass on a very stiff spring with strong damping over a long span.
    def forces(t, s):
        return Vector(-1e6 * s.position.x - 2e3 * s.velocity.x, 0.0, 0.0)

    ball = RigidBody3DoF(RigidBodyState3DoF(Vector(1.0, 0, 0)), forces, 1.0, method="RK45")
    with pytest.raises(StiffnessError, match="appears stiff"):
        Simulation(ball, 1e4, max_steps=100_000).run()


def test_discontinuous_rhs_ends_quickly():
    with pytest.raises(MaxStepsError, match=r"cannot reach t_bound=2\.0.*discontinuity"):
        ri.solve(lambda t, y: [-np.sign(y[0])], (0, 2), [1.0], method="RK45")


def test_max_steps_is_a_clear_error_for_solve_integrator_and_simulation():
    with pytest.raises(MaxStepsError, match=r"reached max_steps=5 at t=0\.5.*Raise max_steps"):
        ri.solve(lambda t, y: -y, (0.0, 1.0), [1.0], "RK4", step=0.1, max_steps=5)
    integ = ri.Integrator(lambda t, y: -y, 0.0, [1.0], "RK4", first_step=0.1, max_steps=2)
    integ.step()
    integ.step()
    with pytest.raises(MaxStepsError, match=r"max_steps=2 at t=0\.2"):
        integ.step()
    integ.max_steps = 3  # a runner moves the limit
    integ.step()
    ball = RigidBody3DoF(RigidBodyState3DoF(), lambda t, s: Vector(0, 0, 0), 1.0, method="RK4")
    with pytest.raises(MaxStepsError, match="reached max_steps"):
        Simulation(ball, 1.0, dt=0.01, max_steps=10).run()
    result = ri.solve(
        lambda t, y: -y, (0.0, 1.0), [1.0], "RK4", step=0.1, max_steps=3, raise_on_failure=False
    )
    assert result.status == -1 and "max_steps=3" in result.message


def test_bad_max_steps_is_refused():
    with pytest.raises(InvalidValueError, match="max_steps must be >= 1, got 0"):
        ri.Integrator(lambda t, y: -y, 0.0, [1.0], max_steps=0)
    with pytest.raises(InvalidTypeError, match="max_steps must be a positive integer"):
        ri.solve(lambda t, y: -y, (0.0, 1.0), [1.0], max_steps=1.5)


def test_a_step_that_does_not_advance_time_is_refused():
    integ = ri.Integrator(lambda t, y: -y, 1e20, [1.0], "RK4")
    with pytest.raises(StepSizeError, match=r"does not advance time \(t \+ h == t"):
        integ.step(1.0)
    assert integ.t == 1e20 and integ.n_accepted == 0
    assert control.clip_step(1e20, 1.0, np.inf)[1] == 1e20  # the core's rule the integrator applies


def test_limits_do_not_change_a_run_that_fits_its_budget():
    a = ri.solve(lambda t, y: -y, (0.0, 10.0), [1.0], "RK45", rtol=1e-9)
    b = ri.solve(lambda t, y: -y, (0.0, 10.0), [1.0], "RK45", rtol=1e-9, max_steps=10**9)
    assert a.nfev == b.nfev and np.array_equal(a.y, b.y)


def test_stability_boundaries_and_stiffness_estimate():
    assert control.stability_boundary(ri.get_tableau("RK4").a, ri.get_tableau("RK4").b) == pytest.approx(
        2.7853, abs=1e-4
    )
    rk45 = ri.get_tableau("RK45")
    assert control.stability_boundary(rk45.a, rk45.b) == pytest.approx(3.3066, abs=1e-4)
    y_new, y_low = np.array([1.0, 2.0]), np.array([1.0 + 1e-6, 2.0])
    lam = -500.0
    estimate = control.stiffness_estimate(0.01, lam * y_new, lam * y_low, y_new, y_low)
    assert estimate == pytest.approx(5.0)
    assert control.stiffness_estimate(0.01, y_new, y_new, y_new, y_new) == 0.0


def test_user_controller_is_used_through_its_methods():
    class Halving:
        calls = 0

        def initial_history(self):
            return (1.0, 1.0)

        def accept(self, err, history, q):
            Halving.calls += 1
            return 1.0, history

        def reject(self, err, q):
            return 0.5

    sol = ri.solve(lambda t, y: -y, (0.0, 1.0), [1.0], "RK45", first_step=0.5, controller=Halving())
    assert Halving.calls == sol.n_accepted and sol.n_rejected >= 1
