"""The 6-DoF fast right-hand side agrees with the general one, bit for bit.

``RigidBody`` (no extra variables) integrates through a fused flat-float right-hand
side; ``StatefulRigidBody`` through the general one (state objects, ``StateList``
callbacks, ``physical_from_chart``). Both evaluate the same kernels on the same
floats in the same order, and at ``theta = 0`` ``chart_rate`` returns the body rate
itself exactly (its parallel case), so there is no rounding difference to allow
for: the integration arrays must be equal to the last bit, step after step.

One difference is not the right-hand side's: a ``StateList`` rebuilds its rigid-body
state through ``RigidBodyState._from_flat``, which re-normalizes the quaternion,
while ``RigidBody`` hands out ``q0 * exp(theta)`` as computed. So the force callback
here does not read the attitude (else its inputs would differ by that rounding),
and the states' attitudes are compared to the normalization's rounding bound.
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
    Quaternion,
    RigidBody,
    RigidBodyState,
    StatefulRigidBody,
    Vector,
)
from rigidmotion.bodies.equations import SixDoFEquations, equations_of
from rigidmotion.bodies.kernels import (
    angular_acceleration,
    inverse_symmetric,
    principal_angular_acceleration,
    principal_axes,
)

# A full (non-diagonal) tensor, an offset CG, a force applied away from it and a
# pure moment: every term of the 6-DoF equations is non-zero.
TENSOR = ((2.0, -0.1, 0.05), (-0.1, 3.0, -0.2), (0.05, -0.2, 4.0))
INERTIA = Inertia(12.0, Vector(0.1, -0.05, 0.3), TENSOR)


def start() -> RigidBodyState:
    return RigidBodyState(Vector(1, 2, 100), Vector(30, -4, 12), Quaternion.from_euler(0.3, -0.2, 1.1),
                          AngularVelocity(0.4, -1.3, 2.2))  # fmt: skip


def aero_like(t, state):
    """A force and moment that depend on time, position, velocity and rates."""
    v = state.velocity + state.position * 0.01
    w = state.angular_velocity
    force = Vector(-0.02 * v.x * abs(v.x), -0.5 * v.y + math.sin(3.0 * t), 40.0 - 0.3 * v.z)
    return ForceMomentSystem(force, Vector(0.5, 0.02, -0.1), Vector(-0.1 * w.x, 0.05 - 0.2 * w.y, -0.3 * w.z))


def burning(t, state):
    """A variable inertia with its rate (the J' w term of the equations)."""
    k = 1.0 - 0.05 * t
    inertia = Inertia(12.0 * k, Vector(0.1, -0.05, 0.3 * k), [[c * k for c in row] for row in TENSOR])
    rate = InertiaRate(-0.6, Vector(0.0, 0.0, -0.015), [[-0.05 * c for c in row] for row in TENSOR])
    return inertia, rate


def pair(method, inertia, **options):
    gravity = Vector(0.0, 0.0, -9.81)
    fast = RigidBody(start(), aero_like, inertia, method=method, gravity=gravity, **options)
    general = StatefulRigidBody(start(), aero_like, inertia, method=method, gravity=gravity, variables={},
                                **options)  # fmt: skip
    return fast, general


@pytest.mark.parametrize("method", ["RK4", "RK45", "DOP853"])
@pytest.mark.parametrize("inertia", [INERTIA, burning], ids=["constant", "variable"])
def test_fast_and_general_paths_agree_bit_for_bit(method, inertia):
    fast, general = pair(method, inertia, rtol=1e-9, atol=1e-9)
    for _ in range(40):
        a = fast.step(0.01)
        b = general.step(0.01)
        assert a == b  # times, steps taken, error norms, rejections
        assert fast.integrator.y.tolist() == general.integrator.y.tolist()
        assert_same_state(fast.state, general.state.rigid_body)
    assert fast.nfev == general.nfev
    t_mid = 0.5 * (a.t_old + a.t)
    assert fast.integrator.dense_output()(t_mid).tolist() == general.integrator.dense_output()(t_mid).tolist()
    assert_same_state(fast.dense_output()(t_mid), general.dense_output()(t_mid).rigid_body)
    # The physical rates (SixDoFEquations.rates, which both bodies' derivative() use) agree too.
    assert tuple(fast.derivative(a.t, fast.state)) == tuple(general.derivative(a.t, fast.state).rigid_body)


def assert_same_state(fast, general):
    """Equal, except the attitude to the rounding of one re-normalization: for a unit
    quaternion computed to a few ulp, ``|q|^2 = 1 + d`` with ``|d| <= 8 eps`` and
    ``q / |q|`` moves each component (<= 1) by ``|d| / 2`` plus one rounding: <= 5 eps."""
    fast, general = tuple(fast), tuple(general)
    assert fast[:6] == general[:6] and fast[10:] == general[10:]
    eps = 2.0**-52
    assert max(abs(p - q) for p, q in zip(fast[6:10], general[6:10], strict=True)) <= 5 * eps


def test_states_hold_python_floats():
    """The chart centre stays Python floats after re-centring on the NumPy state array,
    so callbacks and ``body.state`` never see NumPy scalars (which are slow, and not
    what the state types promise)."""
    seen = []

    def forces(t, state):
        seen.append(state)
        return aero_like(t, state)

    body = RigidBody(start(), forces, INERTIA, method="RK4")
    body.advance_to(0.05, dt=0.01)
    for state in (seen[-1], body.state):
        assert all(type(value) is float for value in state)


def test_non_finite_force_named_on_both_paths():
    def forces(t, state):
        return ForceMomentSystem(Vector(0.0, 1e308, 0.0) * 10.0)  # Vector() refuses inf; overflow makes it

    for body in (RigidBody(start(), forces, INERTIA, method="RK4"),
                 StatefulRigidBody(start(), forces, INERTIA, method="RK4", variables={})):  # fmt: skip
        with pytest.raises(CallbackError, match=r"forces.*non-finite force-moment system.*entries \[1\]"):
            body.step(0.01)


def test_wrong_force_type_named_on_the_fast_path():
    body = RigidBody(start(), lambda t, s: Vector(1.0, 0.0, 0.0), INERTIA, method="RK4")
    with pytest.raises(CallbackError, match=r"must return a ForceMomentSystem \(body frame\), got Vector"):
        body.step(0.01)


@pytest.mark.parametrize("seed", range(5))
def test_principal_axes_angular_acceleration_is_eulers_equations(seed):
    """The short form of ``angular_acceleration`` (diagonal J, J' = 0) against Euler's
    equations ``Ix wx' = Mx - (Iz - Iy) wy wz`` (and cyclic), evaluated independently.

    Bound: the kernel rounds ``1/Ix`` through ``inverse_symmetric`` (4 roundings) and
    the torque ``Mx - (wy Iz wz - wz Iy wy)`` (2 products, 2 differences); each rounding
    is at most eps/2 of a term no larger than ``|Mx| + |wy Iz wz| + |wz Iy wy|``, and
    the reference's own grouping rounds as often: 16 eps of that sum over ``Ix`` covers both.
    """
    rng = np.random.default_rng(seed)
    moments = rng.uniform(0.5, 5.0, 3)
    j = (moments[0], 0.0, 0.0, moments[1], 0.0, moments[2])
    w = rng.uniform(-3.0, 3.0, 3)
    m = rng.uniform(-2.0, 2.0, 3)
    got = angular_acceleration(j, inverse_symmetric(*j), (0.0,) * 6, *w, *m)
    eps = 2.0**-52
    for axis in range(3):
        b, c = (axis + 1) % 3, (axis + 2) % 3
        gyro = (moments[c] - moments[b]) * w[b] * w[c]
        expected = (m[axis] - gyro) / moments[axis]
        scale = abs(m[axis]) + abs(w[b] * moments[c] * w[c]) + abs(w[c] * moments[b] * w[b])
        assert abs(got[axis] - expected) <= 16 * eps * scale / moments[axis]
    # A product of inertia takes the full form, which the short one must not shadow. Reference:
    # np.linalg.solve. Perturbation bound: the torque is rounded to eps (|M| + |w| |J| |w|) and
    # J^-1 to cond(J) eps in norm, a few roundings each: 32 of each, times |J^-1|.
    tensor = np.diag(moments)
    tensor[0, 1] = tensor[1, 0] = 0.1
    torque = m - np.cross(w, tensor @ w)
    expected = np.linalg.solve(tensor, torque)
    j_full = (tensor[0, 0], 0.1, 0.0, tensor[1, 1], 0.0, tensor[2, 2])
    got = angular_acceleration(j_full, inverse_symmetric(*j_full), (0.0,) * 6, *w, *m)
    norm = np.linalg.norm
    bound = 32 * eps * norm(np.linalg.inv(tensor), 2) * (
        norm(m) + norm(w) ** 2 * norm(tensor, 2) + np.linalg.cond(tensor) * norm(torque)
    )
    assert norm(np.array(got) - expected) <= bound


PRINCIPAL = Inertia(12.0, Vector(0.1, -0.05, 0.3), ((2.0, 0.0, 0.0), (0.0, 3.0, 0.0), (0.0, 0.0, 4.0)))


@pytest.mark.parametrize("method", ["RK4", "RK45"])
def test_short_form_chosen_once_agrees_with_the_choice_per_call(method):
    """A constant principal tensor takes the short form of the angular acceleration, chosen once
    when the body is built; the same tensor from an inertia callback is tested per call
    (``angular_acceleration``). Same operations on the same floats: equal to the bit."""
    def force_reading_attitude(t, state):
        q = state.orientation
        return ForceMomentSystem(Vector(q.x, -q.y, 40.0 * q.w), Vector(0.5, 0.02, -0.1),
                                 Vector(q.z, 0.05, -0.3 * state.angular_velocity.z))  # fmt: skip

    gravity = Vector(0.0, 0.0, -9.81)
    once = RigidBody(start(), force_reading_attitude, PRINCIPAL, method=method, gravity=gravity)
    per_call = RigidBody(start(), force_reading_attitude, lambda t, s: PRINCIPAL, method=method,
                         gravity=gravity)  # fmt: skip
    for _ in range(40):
        assert once.step(0.01) == per_call.step(0.01)
        assert once.integrator.y.tolist() == per_call.integrator.y.tolist()


@pytest.mark.parametrize("seed", range(5))
def test_principal_short_form_is_the_full_form_to_the_bit(seed):
    """``principal_angular_acceleration`` drops only products with exact zeros from the full
    form ``J^-1 (M - w x (J w) - J' w)``; adding an exact zero is exact in IEEE arithmetic, so
    with non-zero results the two agree to the bit (the full form written out here)."""
    rng = np.random.default_rng(seed)
    jxx, jyy, jzz = rng.uniform(0.5, 5.0, 3)
    wx, wy, wz = rng.uniform(-3.0, 3.0, 3)
    mx, my, mz = rng.uniform(-2.0, 2.0, 3)
    ixx, _, _, iyy, _, izz = inverse_symmetric(jxx, 0.0, 0.0, jyy, 0.0, jzz)
    zero = 0.0
    hx = jxx * wx + zero * wy + zero * wz
    hy = zero * wx + jyy * wy + zero * wz
    hz = zero * wx + zero * wy + jzz * wz
    tx = mx - (wy * hz - wz * hy) - (zero * wx + zero * wy + zero * wz)
    ty = my - (wz * hx - wx * hz) - (zero * wx + zero * wy + zero * wz)
    tz = mz - (wx * hy - wy * hx) - (zero * wx + zero * wy + zero * wz)
    full = (
        ixx * tx + zero * ty + zero * tz,
        zero * tx + iyy * ty + zero * tz,
        zero * tx + zero * ty + izz * tz,
    )
    short = principal_angular_acceleration((jxx, jyy, jzz), (ixx, iyy, izz), wx, wy, wz, mx, my, mz)
    assert short == full
    j = (jxx, 0.0, 0.0, jyy, 0.0, jzz)
    assert angular_acceleration(j, inverse_symmetric(*j), (0.0,) * 6, wx, wy, wz, mx, my, mz) == full


def test_principal_axes_needs_a_diagonal_tensor_and_no_rate():
    diagonal, rate = (2.0, 0.0, 0.0, 3.0, 0.0, 4.0), (0.0,) * 6
    assert principal_axes(diagonal, rate)
    for k in (1, 2, 4):  # each product of inertia
        tensor = list(diagonal)
        tensor[k] = 0.1
        assert not principal_axes(tuple(tensor), rate)
    for k in range(6):  # each entry of J'
        changing = [0.0] * 6
        changing[k] = -0.01
        assert not principal_axes(diagonal, tuple(changing))


class CountingForces:
    """A force model with state of its own (a module-level class, so bodies using it pickle)."""

    def __init__(self) -> None:
        self.calls = 0

    def __call__(self, t, state):
        self.calls += 1
        return aero_like(t, state)


@pytest.mark.parametrize("clone", [copy.deepcopy, lambda value: pickle.loads(pickle.dumps(value))],
                         ids=["deepcopy", "pickle"])  # fmt: skip
def test_a_copied_body_calls_its_own_callbacks(clone):
    """The fused rates (``FusedRates``) hold the equations' callbacks: a copy (or an unpickled
    body or equations object) must rebuild them over its own callbacks, not keep calling the
    original's. Its rates are the original's, bit for bit."""
    equations = SixDoFEquations(CountingForces(), INERTIA, Vector(0.0, 0.0, -9.81))
    twin = clone(equations)
    state = start()
    assert twin.accelerations(0.3, state, state) == equations.accelerations(0.3, state, state)
    assert (twin.forces.calls, equations.forces.calls) == (1, 1)
    original = RigidBody(start(), CountingForces(), INERTIA, method="RK4")
    original.step(0.01)
    calls = original.integrator.nfev
    copied = clone(original)
    copied.step(0.01)  # 4 stages: the copy's force model only
    assert (equations_of(copied).forces.calls, equations_of(original).forces.calls) == (calls + 4, calls)


@pytest.mark.parametrize("clone", [copy.deepcopy, lambda value: pickle.loads(pickle.dumps(value))],
                         ids=["deepcopy", "pickle"])  # fmt: skip
def test_a_copied_body_integrates_on_its_own_chart_centre(clone):
    """The fused rates read the body's chart centre ``q0`` (re-centred in place every step): a
    copy's must read the copy's, so the copy and the original, stepped alike from the same
    state, stay equal to the bit, and stepping one leaves the other where it was."""
    original = RigidBody(start(), aero_like, INERTIA, method="RK4", gravity=Vector(0.0, 0.0, -9.81))
    for _ in range(3):
        original.step(0.01)
    copied = clone(original)
    before = original.state
    for _ in range(5):
        copied.step(0.01)
    assert original.state == before  # the copy's steps moved neither the original's state nor its centre
    for _ in range(5):
        original.step(0.01)
    assert tuple(copied.state) == tuple(original.state)
    assert copied.integrator.y.tolist() == original.integrator.y.tolist()
