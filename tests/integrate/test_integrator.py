"""The Integrator contract: stepping modes, FSAL and reset, failures, controllers, inputs."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rigidmotion.integrate as ri
from rigidmotion.errors import (
    CallbackError,
    IntegrationError,
    InvalidTypeError,
    InvalidValueError,
    NonFiniteError,
    StepSizeError,
    UnknownNameError,
)
from rigidmotion.integrate.controllers import filter_factor


def decay(t, y):
    return -y


def stability_function(tableau: ri.ButcherTableau, z: float) -> float:
    """R(z) = 1 + z b^T (I - z A)^-1 1: one step of the method on y' = lambda y, h lambda = z."""
    s = tableau.stages
    return 1.0 + z * float(tableau.b @ np.linalg.solve(np.eye(s) - z * tableau.a, np.ones(s)))


# -- FSAL reuse and reset -------------------------------------------------------------------


def test_fsal_is_invalidated_by_reset_mapleaf_defect():
    # MAPLEAF reused the cached derivative of the previous state: integrating y' = -y from
    # 5.0 right after a step from 1.0 gave 4.558 instead of 4.524. Here the result must be
    # exactly one RK45 step from 5.0: 5 R(-0.1), R the method's stability function.
    integ = ri.Integrator(decay, 0.0, [1.0], "RK45")
    integ.step(0.1)
    integ.reset(0.1, [5.0])
    assert integ.f is None
    res = integ.step(0.1)
    fresh = ri.Integrator(decay, 0.1, [5.0], "RK45").step(0.1)
    assert res.y[0] == fresh.y[0]
    expected = 5.0 * stability_function(ri.get_tableau("RK45"), -0.1)
    assert abs(res.y[0] - expected) < 1e-14  # the two evaluations of R differ by round-off only
    assert abs(res.y[0] - 5.0 * math.exp(-0.1)) < 1e-8  # RK45 local error at h = 0.1: ~1e-9


def test_fsal_stage_is_reused_and_reset_f_is_used():
    integ = ri.Integrator(decay, 0.0, [1.0], "RK45")
    integ.step(0.1)
    assert integ.nfev == 7
    np.testing.assert_array_equal(integ.f, -integ.y)  # FSAL stage is f(t, y) at the new point
    integ.step(0.1)
    assert integ.nfev == 13  # 6 new evaluations with FSAL reuse
    y, t = integ.y, integ.t
    integ.reset(t, y, f=-y)
    integ.step(0.1)
    assert integ.nfev == 19  # the given f is the first stage: no extra evaluation
    # A deliberately wrong f changes the result: proof that it is used as given.
    a = ri.Integrator(decay, 0.0, [1.0], "RK45")
    a.reset(0.0, [1.0], f=[0.0])
    b = ri.Integrator(decay, 0.0, [1.0], "RK45")
    assert a.step(0.1).y[0] != b.step(0.1).y[0]


def test_hermite_end_derivative_is_reused_as_next_first_stage():
    integ = ri.Integrator(decay, 0.0, [1.0], "RK4", first_step=0.1)
    integ.step()
    assert integ.f is None and integ.nfev == 4
    interp = integ.dense_output()
    assert integ.nfev == 5
    np.testing.assert_array_equal(integ.f, -integ.y)
    integ.step()
    assert integ.nfev == 8  # stage 1 came from the dense-output evaluation
    assert interp(0.05)[0] == pytest.approx(math.exp(-0.05), abs=1e-6)  # cubic Hermite, h = 0.1


def test_reset_keeps_controller_history_and_sets_the_next_step():
    integ = ri.Integrator(decay, 0.0, [1.0], "RK45")
    integ.step(0.01)
    integ.reset(1.0, [2.0], h=0.05)
    assert integ.h_next == 0.05 and integ.t == 1.0
    res = integ.step()
    assert res.t_old == 1.0 and res.h == 0.05
    with pytest.raises(IntegrationError, match="no accepted step to interpolate"):
        integ.reset(2.0, [1.0])
        integ.dense_output()


# -- step semantics ---------------------------------------------------------------------------


def test_fixed_mode_takes_exactly_h_and_lands_on_t_bound():
    integ = ri.Integrator(decay, 0.0, [1.0], "RK4")
    res = integ.step(0.3)
    assert (res.t_old, res.t, res.h, res.n_rejected) == (0.0, 0.3, 0.3, 0)
    assert math.isnan(res.error_norm)
    res = integ.step()  # the last h again
    assert res.h == 0.3 and res.t == 0.3 + 0.3
    res = integ.step(t_bound=1.0)
    assert res.t == 0.6 + 0.3
    res = integ.step(t_bound=1.0)
    assert res.t == 1.0 and res.h == pytest.approx(0.1)  # clipped to land exactly on t_bound
    assert res.h_next == 0.3
    with pytest.raises(InvalidValueError, match="equals the current time"):
        integ.step(t_bound=1.0)


def test_adaptive_mode_counts_rejections_and_calls_on_reject():
    calls = []
    integ = ri.Integrator(
        decay,
        0.0,
        [1.0],
        "RK45",
        rtol=1e-10,
        atol=1e-12,
        on_reject=lambda t, h, err: calls.append((t, h, err)),
    )
    res = integ.step(1.0)  # far too large for 1e-10: rejected, retried smaller
    assert res.n_rejected == len(calls) == integ.n_rejected >= 1
    assert all(t == 0.0 and err > 1.0 for t, h, err in calls)
    assert next(h for _, h, _ in calls) == 1.0 and res.h < calls[-1][1]
    assert res.error_norm <= 1.0
    assert 0 < res.h_next <= 10 * res.h  # max factor 10
    assert integ.n_accepted == 1


def test_adaptive_steps_never_pass_t_bound_and_go_backwards():
    integ = ri.Integrator(decay, 1.0, [1.0], "DOP853", rtol=1e-9)
    while integ.t > 0.0:
        res = integ.step(t_bound=0.0)
        assert res.h < 0 and res.t >= 0.0
    assert integ.t == 0.0
    assert abs(integ.y[0] - math.e) < 1e-8  # y(0) = e * y(1); rtol 1e-9 over one time unit


def test_integ_y_and_res_y_are_copies():
    integ = ri.Integrator(decay, 0.0, [1.0, 2.0], "RK45")
    res = integ.step(0.1)
    res.y[0] = 99.0
    y = integ.y
    y[1] = 99.0
    assert integ.y[0] != 99.0 and integ.y[1] != 99.0


def test_fun_receives_fresh_arrays():
    seen = []

    def fun(t, y):
        seen.append(y)
        return -y

    ri.Integrator(fun, 0.0, [1.0], "RK4").step(0.1)
    assert len({id(y) for y in seen}) == len(seen) == 4
    assert len({float(y[0]) for y in seen}) == 4  # each kept array still holds its own stage


# -- failures -------------------------------------------------------------------------------


def test_min_step_failure_names_t_h_and_worst_components():
    def fun(t, y):  # component 2 varies fast, 0 and 1 are trivial
        return np.array([0.0, 1.0, 50.0 * math.cos(50.0 * t)])

    integ = ri.Integrator(
        fun, 0.0, [0.0, 0.0, 0.0], "RK45", rtol=1e-12, atol=1e-12, min_step=0.05, first_step=0.5
    )
    with pytest.raises(
        StepSizeError,
        match=r"at t=0.0: the step h=0.05 is at min_step=0.05.*worst components "
        r"\(index, weighted error\): \[2\] ",
    ):
        integ.step()


def test_step_size_underflow_is_an_error():
    # y' = 1 / (1 - t)^... : a derivative that grows without bound before t = 1 (but stays
    # finite) forces ever smaller steps until t cannot resolve them.
    def fun(t, y):
        return np.array([1.0 / max(1.0 - t, 1e-300) ** 3])

    integ = ri.Integrator(fun, 0.0, [0.0], "RK45", rtol=1e-6, atol=1e-6)
    with pytest.raises(IntegrationError, match=r"t=0\.99"):
        while True:
            integ.step(t_bound=2.0)


def test_non_finite_derivative_names_t_h_stage_and_components():
    def fun(t, y):
        return np.array([1.0, 1.0, math.nan if t > 0.25 else 1.0])

    integ = ri.Integrator(fun, 0.0, [0.0, 0.0, 0.0], "RK4")
    integ.step(0.2)
    with pytest.raises(
        IntegrationError,
        match=r"non-finite derivative in the step from t=0.2 with h=0.2: stage 2 "
        r"of 4, fun\(t=0.30000000000000004, y\) returned \[nan\] in "
        r"components \[2\]",
    ):
        integ.step(0.2)


def test_non_finite_first_derivative_and_wrong_shape():
    with pytest.raises(IntegrationError, match=r"non-finite derivative at t=0.0.*components \[1\]"):
        ri.Integrator(lambda t, y: [0.0, math.inf], 0.0, [0.0, 0.0], "RK45").step(0.1)
    with pytest.raises(CallbackError, match=r"must return shape \(2,\), got shape \(3,\)"):
        ri.Integrator(lambda t, y: [0.0, 0.0, 0.0], 0.0, [0.0, 0.0], "RK45").step(0.1)
    # A later stage with the wrong shape is caught too.
    calls = []

    def changing(t, y):
        calls.append(t)
        return [0.0, 0.0] if len(calls) == 1 else [0.0, 0.0, 0.0]

    with pytest.raises(
        CallbackError, match=r"from t=0.0 with h=0.1, fun\(t, y\) returned a value that is not 2"
    ):
        ri.Integrator(changing, 0.0, [0.0, 0.0], "RK4").step(0.1)


@pytest.mark.parametrize(
    "kwargs, error, message",
    [
        ({"rtol": -1.0}, InvalidValueError, "rtol must be >= 0"),
        ({"atol": 0.0}, InvalidValueError, "atol must be > 0"),
        ({"atol": [1e-9, 1e-9]}, InvalidValueError, r"atol must be a scalar or have shape \(1,\)"),
        ({"method": "RK4", "adaptive": True}, InvalidValueError, "has no error estimate"),
        ({"norm": "l2"}, UnknownNameError, "unknown error norm 'l2'; valid names are max, rms"),
        ({"controller": object()}, InvalidTypeError, "controller must provide accept"),
        ({"max_step": -1.0}, InvalidValueError, "min_step <= max_step and max_step > 0"),
        ({"first_step": 0.0}, InvalidValueError, "first_step must be nonzero"),
        ({"method": "RK99"}, UnknownNameError, "unknown integration method 'RK99'"),
    ],
)
def test_invalid_arguments(kwargs, error, message):
    kwargs.setdefault("method", "RK45")
    with pytest.raises(error, match=message):
        ri.Integrator(decay, 0.0, [1.0], **kwargs)


def test_invalid_states():
    with pytest.raises(NonFiniteError, match=r"y0 must be finite, got non-finite components \[1\]"):
        ri.Integrator(decay, 0.0, [1.0, math.nan])
    integ = ri.Integrator(decay, 0.0, [1.0, 2.0])
    with pytest.raises(InvalidValueError, match=r"y must have shape \(2,\), got shape \(3,\)"):
        integ.reset(0.0, [1.0, 2.0, 3.0])
    with pytest.raises(NonFiniteError, match=r"non-finite components \[0\]"):
        integ.reset(0.0, [math.inf, 2.0])
    with pytest.raises(InvalidValueError, match="fixed-step integrator needs h"):
        integ.step()
    with pytest.raises(InvalidValueError, match="points away from t_bound"):
        integ.reset(0.0, [1.0, 2.0])
        integ.step(0.1, t_bound=-1.0)


# -- norms, tolerances, controllers ---------------------------------------------------------


def test_max_norm_is_at_least_the_rms_norm_and_per_component_atol_is_used():
    y0 = [1.0, 1e-3]
    rms = ri.Integrator(decay, 0.0, y0, "RK45", adaptive=False).step(0.2).error_norm
    mx = ri.Integrator(decay, 0.0, y0, "RK45", adaptive=False, norm="max").step(0.2).error_norm
    assert mx >= rms > 0
    # A huge atol on component 1 removes it from the max norm: the result is component 0's
    # alone. rel=1e-6: the estimate is a cancelling sum (sum(b_error) = 0) whose rounding,
    # ~eps |h k| / |err| ~ 1e-16 / 1e-9, depends on how the dot product is blocked for n.
    loose = ri.Integrator(decay, 0.0, y0, "RK45", adaptive=False, atol=[1e-9, 1e3], norm="max").step(0.2)
    alone = ri.Integrator(decay, 0.0, [1.0], "RK45", adaptive=False, norm="max").step(0.2)
    assert loose.error_norm == pytest.approx(alone.error_norm, rel=1e-6)


def test_filter_factor_properties():
    # err = 1 gives the safety factor; err = 0 gives the maximum factor (no division by zero).
    assert filter_factor(1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 5.0, 0.9, 0.2, 10.0) == 0.9
    assert filter_factor(0.0, 1.0, 1.0, 1.0, 0.0, 0.0, 5.0, 0.9, 0.2, 10.0) == 10.0
    assert filter_factor(1e12, 1.0, 1.0, 1.0, 0.0, 0.0, 5.0, 0.9, 0.2, 10.0) == 0.2
    # Elementary controller: factor = 0.9 * err^(-1/5) for q = 4.
    assert filter_factor(0.5, 1.0, 1.0, 1.0, 0.0, 0.0, 5.0, 0.9, 0.2, 10.0) == pytest.approx(0.9 * 0.5**-0.2)
    # PI: the previous error enters with exponent -beta2/k.
    value = filter_factor(0.5, 0.25, 1.0, 0.7, -0.4, 0.0, 5.0, 0.9, 0.2, 10.0)
    assert value == pytest.approx(0.9 * 0.5 ** (-0.7 / 5) * 0.25 ** (0.4 / 5))


def test_controllers_history_and_rejection():
    ctrl = ri.PIDController()
    _factor, history = ctrl.accept(0.3, ctrl.initial_history(), 4)
    assert history == (0.3, 1.0)
    _, history = ctrl.accept(0.2, history, 4)
    assert history == (0.2, 0.3)
    assert ctrl.reject(4.0, 4) == pytest.approx(0.9 * 4.0**-0.2)
    assert ctrl.reject(1e9, 4) == ctrl.min_factor
    assert ri.ConstantController().reject(5.0, 4) == 0.5
    with pytest.raises(InvalidValueError, match=r"safety must be in \(0, 1\]"):
        ri.IController(safety=1.5)
    with pytest.raises(InvalidValueError, match="need 0 < min_factor <= 1 <= max_factor"):
        ri.PIController(max_factor=0.5)
    with pytest.raises(UnknownNameError, match="unknown controller preset 'PI99'"):
        ri.Controller.from_preset("PI99")


def test_constant_controller_keeps_the_step():
    integ = ri.Integrator(decay, 0.0, [1.0], "RK45", controller=ri.ConstantController(), first_step=0.01)
    for _ in range(5):
        res = integ.step()
        assert res.h == 0.01 and res.h_next == 0.01


def test_initial_step_follows_hairer_wanner():
    # y' = -y, y0 = 1, rtol = 1e-6, atol = 1e-9, q = 4 (RK45): d0 = d1 = 1/sc, h0 = 0.01,
    # d2 = |f(h0) - f0| / sc / h0 = 0.01 / sc / 0.01, h1 = (0.01 / d1)^(1/5); h = min(100 h0, h1).
    sc = 1e-9 + 1e-6
    h1 = (0.01 * sc) ** 0.2
    integ = ri.Integrator(decay, 0.0, [1.0], "RK45")
    res = integ.step()
    assert integ.nfev == 1 + 1 + 6 + 6 * res.n_rejected
    assert res.n_rejected == 0 and res.h == pytest.approx(min(1.0, h1), rel=1e-12)
