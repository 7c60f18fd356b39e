"""The float path (``integrate.unrolled``): fixed steps on Python floats, from code generated per tableau.

It must give the NumPy stepper's results to rounding, step by step, for every fixed-step
method (and an FSAL one), honour the Integrator's contract (bounds, direction, counters,
dense output, reset, copies, step limits) and report bad right-hand sides with library
errors.

Rounding bound used below (one step from the same state, the right-hand side evaluated
by the same float code on both paths): a stage argument or the new state is a sum of at
most ``m = s + 1`` terms ``y, (h c_j) k_j``; each path rounds at most ``m`` products and
``m - 1`` additions, every term through at most ``m`` roundings (NumPy's dot product may
sum in another order, or fuse), so each is
within ``m eps`` of the exact sum, relative to ``S = |y| + sum_j |h c_j| |k_j|``
(Higham, *Accuracy and Stability of Numerical Algorithms*, Sect. 3.1: ``gamma_m`` with
``u = eps/2``), and the two paths within ``2 m eps S``. A difference in a stage argument
reaches later stages through ``f`` with Lipschitz constant ``L`` times ``|h a_ij|``, so
over ``s`` stages by at most the factor ``(1 + |h| L)^s``; the problems below have
``|h| L <= 0.1``, so the factor is below 2: ``4 m eps S`` per component.
"""

from __future__ import annotations

import copy
import math
import pickle

import numpy as np
import pytest

from rigidmotion.errors import CallbackError, IntegrationError, MaxStepsError, StepSizeError
from rigidmotion.integrate import ButcherTableau, Integrator, get_tableau
from rigidmotion.integrate.unrolled import MAX_FLOAT_SIZE, float_step, float_step_source

EPS = float(np.finfo(np.float64).eps)
FIXED = ("Euler", "RK2Midpoint", "RK2Heun", "RK2Ralston", "RK3", "RK4", "RK4_3/8")

# A fixed-step FSAL method: the explicit midpoint rule with its last stage f(t + h, y_new)
# (last row of a equal to b, b[-1] = 0, c[-1] = 1), which the next step reuses.
MIDPOINT_FSAL = ButcherTableau(
    "TestMidpointFSAL", a=[[0, 0, 0], [0.5, 0, 0], [0, 1, 0]], b=[0, 1, 0], c=[0, 0.5, 1], order=2, fsal=True
)


def lorenz_floats(t, y):
    """Lorenz's system, with a time-dependent forcing (so the nodes t + c_i h matter).

    Near the point used here (|y| <= 30) its Jacobian has norm below 50, so h = 2e-3
    gives |h| L <= 0.1."""
    x, v, z = y
    return (10.0 * (v - x) + math.sin(t), x * (28.0 - z) - v, x * v - 8.0 / 3.0 * z)


def lorenz_rows(t, y):
    return lorenz_floats(t, y.tolist())


def pair(method, y0=(1.0, 2.0, 20.0)):
    """The Lorenz problem on the float path and on the NumPy stepper."""
    floats = Integrator(lorenz_rows, 0.3, list(y0), method=method, float_fun=lorenz_floats)
    rows = Integrator(lorenz_rows, 0.3, list(y0), method=method)
    assert floats.float_steps and not rows.float_steps
    return floats, rows


def bound(tableau, fun, t, h, y):
    """``4 m eps S`` per component for one step from ``y`` (see the module docstring)."""
    step = float_step(tableau, len(y))
    _, stages, _ = step(fun, t, h, list(y), None)
    k = np.abs(np.array(stages))  # (s, n)
    rows = [*tableau.a.tolist(), tableau.b.tolist()]
    scale = np.abs(np.array(y)) + np.max([np.abs(h * np.array(row)) @ k for row in rows], axis=0)
    return 4 * (tableau.stages + 1) * EPS * scale


@pytest.mark.parametrize("method", [*FIXED, MIDPOINT_FSAL], ids=lambda m: getattr(m, "name", m))
def test_each_step_agrees_with_the_numpy_stepper_to_rounding(method):
    floats, rows = pair(method)
    tableau = get_tableau(method)
    h = 2e-3
    for _ in range(30):
        t, y = floats.t, floats.y
        limit = bound(tableau, lorenz_floats, t, h, y)
        a, b = floats.step(h), rows.step(h)
        assert a.t == b.t and a.h == b.h and a.h_next == b.h_next and a.n_rejected == b.n_rejected == 0
        assert math.isnan(a.error_norm) and math.isnan(b.error_norm)
        assert np.all(np.abs(a.y - b.y) <= limit), (a.y - b.y, limit)
        assert floats.nfev == rows.nfev and floats.n_accepted == rows.n_accepted
        rows.reset(floats.t, floats.y, f=floats.f)  # the next step from the same state again


@pytest.mark.parametrize("method", FIXED)
def test_the_float_path_has_the_method_order(method):
    """Against the exact solution of y' = -y + cos t (y = (sin t + cos t)/2 + C e^-t): the global
    error of a method of order p falls by 2^p when h halves (observed slope within 0.15 of p,
    the usual margin for the asymptotic regime at these step sizes)."""
    order = get_tableau(method).order

    def fun(t, y):
        return (-y[0] + math.cos(t),)

    def exact(t):
        return 0.5 * (math.sin(t) + math.cos(t)) + 0.5 * math.exp(-t)

    errors = []
    for steps in (40, 80):
        integ = Integrator(lambda t, y: fun(t, y.tolist()), 0.0, [1.0], method=method, float_fun=fun)
        for _ in range(steps):
            integ.advance(1.0 / steps)
        errors.append(abs(integ.y[0] - exact(integ.t)))
    assert math.log2(errors[0] / errors[1]) == pytest.approx(order, abs=0.15)


def test_generated_source_follows_the_tableau():
    """Zero coefficients are left out and each distinct h * a_ij is computed once."""
    source = float_step_source(get_tableau("RK4"), 2)
    assert source.count(" = h * ") == 3  # 1/2, 1/6, 1/3 (a_43 = 1 is h itself)
    assert source.count("fun(") == 4
    assert "fun(t + 0.5 * h, (y0 + p0 * k1_0," in source  # stage 3 reads stage 2 only
    midpoint = float_step_source(get_tableau("RK2Midpoint"), 1)
    assert "+ sum((k0_0,))" in midpoint  # stage 1 has weight 0: its values are checked apart


def test_fsal_reuses_the_last_stage():
    floats, rows = pair(MIDPOINT_FSAL)
    for _ in range(4):
        floats.advance(2e-3)
        rows.step(2e-3)
    limit = bound(MIDPOINT_FSAL, lorenz_floats, floats.t, 2e-3, floats.y)
    floats.advance(2e-3)
    rows.step(2e-3)
    assert floats.nfev == rows.nfev == 3 + 4 * 2  # the first step 3 evaluations, then 2 each
    # f is f(t, y_new) of states within the per-step bound: at most L = 50 (see lorenz_floats) times it
    assert floats.f is not None and np.all(np.abs(floats.f - rows.f) <= 50 * np.max(limit))


def test_bounds_direction_and_limits():
    floats, _ = pair("RK4")
    res = floats.step(0.25, t_bound=0.31)  # clipped to land exactly
    assert res.t == 0.31 and res.h == pytest.approx(0.01, rel=1e-12) and res.h_next == 0.25
    back = floats.step(-1e-3)
    assert back.t == pytest.approx(0.309, rel=1e-15) and floats.t == back.t
    with pytest.raises(ValueError, match="points away from t_bound"):
        floats.step(1e-3, t_bound=0.0)
    floats.max_steps = floats.n_accepted
    with pytest.raises(MaxStepsError, match="reached max_steps"):
        floats.advance(1e-3)
    stalled = Integrator(lambda t, y: -y, 1e20, [1.0], method="RK4", float_fun=lambda t, y: (-y[0],))
    with pytest.raises(StepSizeError, match=r"not advance|does not advance|would not"):
        stalled.step(1.0)


def test_dense_output_reset_and_accessors():
    floats, rows = pair("RK3")
    for _ in range(3):
        floats.advance(2e-3)
        rows.step(2e-3)
    assert floats.y_list() == floats.y.tolist() and floats.f is None
    t_mid = floats.t - 1e-3
    # the Hermite end derivative is one evaluation of f at the end on both paths
    a, b = floats.dense_output()(t_mid), rows.dense_output()(t_mid)
    # the same weights on stages that differ by the per-step bound (<= 16 eps of |y| + |h| K for
    # RK3, with |h| K < |y|): 64 eps relative, twice the bound and the interpolant's own roundings
    assert np.all(np.abs(a - b) <= 64 * EPS * np.abs(b)) and floats.nfev == rows.nfev
    assert floats.f is not None  # the end derivative becomes the next step's first stage
    floats.advance(2e-3)
    rows.step(2e-3)
    assert floats.nfev == rows.nfev
    floats.reset(0.0, [1.0, 1.0, 1.0])
    assert floats.t == 0.0 and floats.y.tolist() == [1.0, 1.0, 1.0] and floats.f is None
    with pytest.raises(IntegrationError, match="no accepted step"):
        floats.dense_output()


def test_copies_continue_alike():
    floats, _ = pair("RK4")
    floats.advance(1e-3)
    clones = [copy.deepcopy(floats), pickle.loads(pickle.dumps(floats))]
    for _ in range(3):
        floats.advance(1e-3)
    for clone in clones:
        assert clone.float_steps
        for _ in range(3):
            clone.advance(1e-3)
        assert clone.y.tolist() == floats.y.tolist() and clone.t == floats.t


def test_where_the_float_path_applies():
    fun = lorenz_floats
    assert not Integrator(lambda t, y: y, 0.0, [1.0, 2.0, 3.0], method="RK45", float_fun=fun).float_steps
    fixed_estimate = Integrator(lambda t, y: y, 0.0, [1.0, 2.0, 3.0], method="RK45", adaptive=False,
                                float_fun=fun)  # fmt: skip
    assert not fixed_estimate.float_steps  # its error estimate is computed on the rows
    big = Integrator(lambda t, y: y, 0.0, np.ones(MAX_FLOAT_SIZE + 1), method="RK4", float_fun=fun)
    assert not big.float_steps
    assert not Integrator(lambda t, y: y, 0.0, [1.0], method="RK4").float_steps


def test_bad_values_are_library_errors():
    def short(t, y):
        return (1.0, 2.0)

    integ = Integrator(lambda t, y: -y, 0.0, [1.0, 2.0, 3.0], method="RK4", float_fun=short)
    with pytest.raises(CallbackError, match=r"float_fun\(t, y\) returned a value that is not 3 real numbers"):
        integ.step(0.1)

    def words(t, y):
        return ("a", "b")

    integ = Integrator(lambda t, y: -y, 0.0, [1.0, 2.0], method="RK4", float_fun=words)
    with pytest.raises(CallbackError, match="not 2 real numbers"):
        integ.step(0.1)

    def numpy_scalars(t, y):
        return tuple(np.float64(-v) for v in y)

    integ = Integrator(lambda t, y: -y, 0.0, [1.0], method="Euler", float_fun=numpy_scalars)
    with pytest.raises(CallbackError, match="must return 1 Python floats, got a float64"):
        integ.step(0.1)

    def raising(t, y):
        raise TypeError("the model's own error")

    integ = Integrator(lambda t, y: -y, 0.0, [1.0], method="RK4", float_fun=raising)
    with pytest.raises(TypeError, match="the model's own error"):  # not converted
        integ.step(0.1)


def test_a_fun_that_reuses_its_list_leaves_the_stored_stages_intact():
    """The stored stages (dense output) are the values, not the list fun returned: a fun that fills and
    returns one buffer of its own gave the dense output its last call's values (0.965279 for
    cos 0.25 = 0.968912, silently). Both paths interpolate the same stages; their states agree to the
    module's per-step bound, 4 m eps S with m = 5 and S <= 2 here (|y| <= 1, |h k| <= 0.2) over 3
    steps: 3 * 4 * 5 * 2 * eps < 3e-14, and the interpolant's weights are below 1 in sum."""
    buffer = [0.0, 0.0]

    def oscillator(t, y):  # y'' = -y into one list, returned every call
        buffer[0], buffer[1] = y[1], -y[0]
        return buffer

    floats = Integrator(lambda t, y: np.array([y[1], -y[0]]), 0.0, [1.0, 0.0], method="RK4",
                        float_fun=oscillator)  # fmt: skip
    rows = Integrator(lambda t, y: np.array([y[1], -y[0]]), 0.0, [1.0, 0.0], method="RK4")
    for _ in range(3):
        floats.advance(0.1)
        rows.step(0.1)
    assert floats.float_steps
    assert abs(floats.dense_output()(0.25)[0] - rows.dense_output()(0.25)[0]) <= 3e-14
    assert abs(floats.dense_output()(0.25)[0] - math.cos(0.25)) < 1e-5  # RK4's dense output, h = 0.1


def test_a_bad_value_after_the_first_step_is_a_library_error():
    calls = []

    def turns_complex(t, y):
        calls.append(t)
        return (complex(-y[0], 0.0),) if len(calls) > 4 else (-y[0],)

    integ = Integrator(lambda t, y: -y, 0.0, [1.0], method="RK4", float_fun=turns_complex)
    integ.advance(0.1)  # 4 calls of floats: checked once
    with pytest.raises(CallbackError, match="must return 1 Python floats, got a complex"):
        integ.advance(0.1)


def test_non_finite_stages_are_named():
    def blows_up(t, y):
        return (math.inf if t > 0.0 else 1.0,)

    integ = Integrator(lambda t, y: -y, 0.0, [1.0], method="RK4", float_fun=blows_up)
    with pytest.raises(IntegrationError, match="stage 2 of 4"):
        integ.step(0.1)
    assert integ.t == 0.0 and integ.y.tolist() == [1.0]  # nothing accepted

    def clipped(t, y):  # an infinite first stage that the midpoint rule's weights leave out
        return (math.inf,) if t == 0.0 else (min(y[0], 1.0),)

    integ = Integrator(lambda t, y: -y, 0.0, [1.0], method="RK2Midpoint", float_fun=clipped)
    with pytest.raises(IntegrationError, match="stage 1 of 2"):
        integ.step(0.1)
