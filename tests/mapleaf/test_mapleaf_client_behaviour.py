"""MAPLEAF's behaviours that MAPLEAF's own simulator depends on (issue 15), and the
float arithmetic of the value types checked bit for bit against the core."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rigidmotion import ForceMomentSystem as CoreForceMomentSystem
from rigidmotion import Quaternion as CoreQuaternion
from rigidmotion import Vector as CoreVector
from rigidmotion.errors import InvalidTypeError, NonFiniteError
from rigidmotion.mapleaf import (
    AeroParameters,
    EnvironmentalConditions,
    ForceMomentSystem,
    Inertia,
    NoNaNLinearNDInterpolator,
    Quaternion,
    RigidBodyState,
    Vector,
    calculateCubicInterpCoefficients,
    linInterp,
)
from rigidmotion.mapleaf.forceMomentSystem import coreAtCG
from rigidmotion.mapleaf.quaternion import QuaternionOperandError

finite = st.floats(-1e6, 1e6, allow_nan=False)
vectors = st.tuples(finite, finite, finite)
quaternions = st.tuples(finite, finite, finite, finite).filter(lambda q: math.hypot(*q) > 1e-3)


# ---------------------------------------------------------------------- the launch rail
def test_a_force_at_the_default_location_has_no_moment_at_the_body():
    """MAPLEAF's rail returns ForceMomentSystem(F) meaning "no moment" (its bodies ignore location)."""
    rail = ForceMomentSystem(Vector(0, 0, 10))
    core = coreAtCG(rail, Vector(0.3, 0, -1.5))
    assert core.at(CoreVector(0.3, 0, -1.5)).moment == CoreVector(0, 0, 0)
    assert core.force == CoreVector(0, 0, 10)


def test_the_moment_is_kept_and_the_location_ignored_by_default():
    fms = ForceMomentSystem(Vector(1, 0, 0), Vector(0, 0, 5), Vector(0, 2, 0))
    assert coreAtCG(fms, Vector(0, 0, 1)).at(CoreVector(0, 0, 1)).moment == CoreVector(0, 2, 0)


def test_honour_location_is_the_opt_in_core_behaviour():
    fms = ForceMomentSystem(Vector(0, 0, 10))
    core = coreAtCG(fms, Vector(1, 0, 0), honourLocation=True)
    assert core.at(CoreVector(1, 0, 0)).moment == CoreVector(0, 10, 0)  # (0 - CG) x F


def test_core_systems_pass_through():
    core = CoreForceMomentSystem(CoreVector(1, 2, 3))
    assert coreAtCG(core, Vector(0, 0, 1)) is core


@given(vectors, vectors, vectors, vectors)
def test_get_at_and_addition_equal_the_core(force, location, moment, point):
    fms = ForceMomentSystem(Vector(*force), Vector(*location), Vector(*moment))
    core = CoreForceMomentSystem(CoreVector(*force), CoreVector(*location), CoreVector(*moment))
    moved = fms.getAt(Vector(*point))
    assert tuple(moved.moment) == tuple(core.at(CoreVector(*point)).moment)
    other = ForceMomentSystem(Vector(*point), Vector(*moment), Vector(*force))
    core_other = CoreForceMomentSystem(CoreVector(*point), CoreVector(*moment), CoreVector(*force))
    total, core_total = fms + other, core + core_other
    assert (tuple(total.force), tuple(total.location), tuple(total.moment)) == (
        tuple(core_total.force), tuple(core_total.location), tuple(core_total.moment),
    )  # fmt: skip


# ---------------------------------------------------------------------- array components
def test_vector_accepts_one_element_arrays_as_components():
    """MAPLEAF's transonic drag passes entries of a 4x1 coefficient array."""
    c = calculateCubicInterpCoefficients(0.0, 2.0, 0.0, 8.0, 0.0, 12.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no NumPy deprecation warning either
        v = Vector(0, 0, -c[3])
    assert v == Vector(0, 0, -float(c[3, 0]))
    assert type(v.Z) is float


def test_vector_refuses_bigger_arrays_and_non_numbers():
    with pytest.raises(InvalidTypeError, match=r"Vector\.X must be a real number, got array"):
        Vector(np.array([1.0, 2.0]), 0, 0)
    with pytest.raises(InvalidTypeError, match=r"Vector\.Y must be a real number, got 'a'"):
        Vector(0, "a", 0)
    with pytest.raises(NonFiniteError, match=r"Vector\.Z must be finite, got nan"):
        Vector(0, 0, float("nan"))


def test_quaternion_accepts_one_element_arrays():
    assert Quaternion(np.array([1.0]), 0, 0, 0) == Quaternion(1, 0, 0, 0)


# ---------------------------------------------------------------------- duplicate points
def test_nd_interpolator_accepts_duplicate_points_like_scipy():
    from scipy.interpolate import LinearNDInterpolator

    keys = [[0, 0], [1, 0], [0, 1], [1, 1], [1, 0], [0.5, 0.5]]
    values = [0.0, 1.0, 1.0, 2.0, 1.0, 1.0]
    f = NoNaNLinearNDInterpolator(keys, values)
    reference = LinearNDInterpolator(keys, values)
    for point in ((0.25, 0.5), (0.9, 0.1), (0.5, 0.5)):
        assert float(f(*point)) == pytest.approx(float(reference(*point)), abs=1e-12)


# ---------------------------------------------------------------------- Quaternion + number
@pytest.mark.parametrize("expression", ["q + 33", "q - 33", "33 + q", "33 - q", "q + Vector(1, 2, 3)"])
def test_quaternion_plus_a_non_quaternion_raises_mapleafs_attribute_error(expression):
    q = Quaternion(1, 0, 0, 0)
    for kind in (AttributeError, TypeError, QuaternionOperandError):
        with pytest.raises(kind, match="quaternions add to and subtract from quaternions only"):
            eval(expression, {"q": q, "Vector": Vector})


# ---------------------------------------------------------------------- triangle inequality
def test_a_diagonal_inertia_violating_the_triangle_inequality_is_accepted():
    """MAPLEAF builds such inertias (e.g. rough component estimates) and accepts them."""
    inertia = Inertia(Vector(1, 1, 5), Vector(0, 0, 0), 2.0)
    total = inertia + Inertia(Vector(1, 1, 5), Vector(0, 0, 1), 2.0)
    assert tuple(total.MOI) == (3.0, 3.0, 10.0)


# ---------------------------------------------------------------------- AeroParameters caches
def _env(wind=(0.0, 0.0, 0.0)):
    return EnvironmentalConditions(0.0, 288.15, 101325.0, 1.225, 1.7894e-5, Vector(*wind), SpeedOfSound=340.0)


def test_aero_cache_is_invalidated_by_in_place_changes():
    state = RigidBodyState(velocity=Vector(0, 0, 170.0))
    env = _env()
    assert AeroParameters.getMachNumber(state, env) == 0.5
    state.velocity.Z = 340.0  # MAPLEAF's cache returned the stale 0.5 here
    assert AeroParameters.getMachNumber(state, env) == 1.0
    env.Wind.Z = 340.0
    assert AeroParameters.getMachNumber(state, env) == 0.0


def test_aero_results_are_never_shared():
    state = RigidBodyState(velocity=Vector(10, 0, 100.0))
    env = _env()
    first = AeroParameters.getLocalFrameAirVel(state, env)
    first.Y = 123.0
    AeroParameters.getAOA(state, env)
    again = AeroParameters.getLocalFrameAirVel(state, env)
    assert again is not first and again.Y == 0.0


def test_aero_cache_gives_the_uncached_values():
    state = RigidBodyState(velocity=Vector(3, -4, 120.0), orientation=Quaternion(Vector(1, 0, 0), 0.1))
    env = _env((2.0, 1.0, 0.0))
    names = ("getMachNumber", "getTotalAOA", "getAOA", "getAOSS", "getRollAngle", "getDynamicPressure")
    first = [getattr(AeroParameters, name)(state, env) for name in names]
    AeroParameters.getMachNumber(RigidBodyState(velocity=Vector(1, 1, 1)), env)  # another entry
    assert [getattr(AeroParameters, name)(state, env) for name in names] == first
    assert AeroParameters.getReynoldsNumber(state, env, 2.0) == 2 * AeroParameters.getReynoldsNumber(
        state, env, 1.0
    )


# ---------------------------------------------------------------------- linInterp key tables
def test_lin_interp_follows_changes_to_the_key_list():
    keys, values = [0.0, 1.0, 2.0], [Vector(0, 0, 0), Vector(10, 0, 0), Vector(20, 0, 0)]
    assert linInterp(keys, values, 0.5) == Vector(5, 0, 0)
    keys[1] = 1.5  # the cached table of this list must not be reused
    assert linInterp(keys, values, 1.5) == Vector(10, 0, 0)
    values[1] = Vector(0, 7, 0)
    assert linInterp(keys, values, 1.5) == Vector(0, 7, 0)


# ---------------------------------------------------------------------- bit for bit vs the core
@settings(max_examples=200)
@given(vectors, vectors, finite)
def test_vector_float_arithmetic_equals_the_core(a, b, k):
    va, vb, ca, cb = Vector(*a), Vector(*b), CoreVector(*a), CoreVector(*b)
    assert tuple(va + vb) == tuple(ca + cb)
    assert tuple(va - vb) == tuple(ca - cb)
    assert tuple(-va) == tuple(-ca)
    assert tuple(va * k) == tuple(ca * k) and tuple(k * va) == tuple(k * ca)
    assert va * vb == ca.dot(cb)
    assert tuple(va.crossProduct(vb)) == tuple(ca.cross(cb))
    assert va.length() == ca.norm()
    if ca.norm() > 0.0:
        assert tuple(va.normalize()) == tuple(ca.normalized())
    if k != 0.0:
        assert tuple(va / k) == tuple(ca / k)


@settings(max_examples=200)
@given(quaternions, quaternions, vectors)
def test_quaternion_float_arithmetic_equals_the_core(p, q, v):
    lp, lq, cp, cq = Quaternion(*p), Quaternion(*q), CoreQuaternion(*p), CoreQuaternion(*q)
    assert tuple(lp * lq) == tuple(cp * cq)
    assert tuple(lp + lq) == tuple(cp + cq)
    assert tuple(lp - lq) == tuple(cp - cq)
    assert tuple(lp.conjugate()) == tuple(cp.conjugate())
    assert tuple(lp.rotate(Vector(*v))) == tuple(cp.rotate(CoreVector(*v)))
    assert lp.norm() == cp.norm()
    assert tuple(Quaternion(*p).normalize()) == tuple(cp.normalized()) or cp.norm() == 1.0


@settings(max_examples=200)
@given(vectors.filter(lambda v: math.hypot(*v) > 1e-6), st.floats(-20.0, 20.0))
def test_axis_angle_construction_equals_the_core(axis, angle):
    q = Quaternion(axisOfRotation=Vector(*axis), angle=angle)
    assert tuple(q) == tuple(CoreQuaternion.from_axis_angle(CoreVector(*axis), angle))
