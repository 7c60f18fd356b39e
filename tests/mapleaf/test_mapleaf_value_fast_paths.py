"""The value types' construction fast paths keep the checked paths' results and errors (issue 15).

- ``Vector`` takes NumPy float64 components on its fast path: the stored components
  are plain floats equal to the given ones; non-finite ones still raise.
- ``ForceMomentSystem`` and ``Inertia`` keep the given Vectors themselves (MAPLEAF's
  aliasing, on which MAPLEAF's fins rely: ``aeroForce.force.X *= factor``) and build
  zero defaults as new objects.
- A combination's result, built without ``Inertia.__init__``, equals one built through
  it (same attributes, same core inertia), and still refuses non-finite and negative
  masses, also after MAPLEAF code assigned a mass in place (an int, or NaN).
- State equality compares every field.

The references are the checked construction paths themselves and hand sums (exact:
the masses and positions are dyadic, so every product and sum is exact in binary).
"""

from __future__ import annotations

import math
import operator

import numpy as np
import pytest

from rigidmotion.errors import MassPropertiesError, NonFiniteError
from rigidmotion.mapleaf import (
    AngularVelocity,
    ForceMomentSystem,
    Inertia,
    Quaternion,
    RigidBodyState,
    Vector,
    to_core,
)


def test_numpy_float64_components_are_stored_as_plain_floats():
    v = Vector(np.float64(1.5), 2.0, np.float64(-0.25))
    assert [type(c) for c in v] == [float, float, float] and list(v) == [1.5, 2.0, -0.25]
    w = AngularVelocity(np.float64(0.5), 0, 1)
    assert type(w) is AngularVelocity and [type(c) for c in w] == [float] * 3 and list(w) == [0.5, 0.0, 1.0]
    with pytest.raises(NonFiniteError, match=r"Vector\.Y"):
        Vector(1.0, np.float64("nan"), 0.0)
    with pytest.raises(NonFiniteError, match=r"Vector\.X"):
        Vector(np.float64("inf"), 0.0, 0.0)


def test_force_moment_system_keeps_the_given_vectors_and_new_zero_defaults():
    force, location = Vector(1.0, 2.0, 3.0), Vector(0.0, 0.0, -1.0)
    fms = ForceMomentSystem(force, location)
    assert fms.force is force and fms.location is location
    other = ForceMomentSystem(Vector(0, 0, 1))
    assert list(other.location) == [0.0, 0.0, 0.0] and list(other.moment) == [0.0, 0.0, 0.0]
    assert other.location is not other.moment  # mutating one default does not change the other
    other.moment.X = 5.0
    assert list(ForceMomentSystem(Vector(0, 0, 1)).moment) == [0.0, 0.0, 0.0]
    assert ForceMomentSystem(force, moment=(1, 2, 3)).moment == Vector(1, 2, 3)  # converted


def test_a_combination_equals_the_inertia_built_through_the_constructor():
    a = Inertia(Vector(1.0, 1.0, 0.5), Vector(0.0, 0.0, 1.0), 2.0)
    b = Inertia(Vector(0.5, 0.5, 0.25), Vector(0.5, 0.0, -1.0), 4.0)
    total = a.combineInertias([b])
    # Hand sums: mass 6, CG = (2 * (0,0,1) + 4 * (0.5,0,-1)) / 6 = (1/3, 0, -1/3).
    expected_cg = Vector(2.0 / 6.0, 0.0, -2.0 / 6.0)
    assert total.mass == 6.0 and list(total.CG) == list(expected_cg)
    rebuilt = Inertia(total.MOI, total.CG, total.mass)
    assert total == rebuilt and total.MOICentroidLocation is total.CG
    # The products of inertia of the offsets are kept: only the full tensor differs.
    assert to_core(total).tensor_tuple[1] == 0.0 and to_core(total).tensor_tuple[2] != 0.0
    about = a.combineInertiasAboutPoint([b], Vector(0.0, 0.0, 0.0))
    assert about.MOICentroidLocation == Vector(0.0, 0.0, 0.0) and about.CG == total.CG
    # Parallel axis about the origin, x axis: 1 + 0.5 + 2 * 1 + 4 * (0 + 1) = 7.5.
    assert about.MOI.X == 7.5 and type(about) is Inertia and about.physical is False


def test_a_combination_checks_masses_assigned_in_place():
    a = Inertia(Vector(1.0, 1.0, 0.5), Vector(0.0, 0.0, 1.0), 2.0)
    b = Inertia(Vector(0.5, 0.5, 0.25), Vector(0.0, 0.0, -1.0), 2.0)
    b.mass = 2  # MAPLEAF's massOverride may be an int
    assert (a + b).mass == 4.0 and type((a + b).mass) is float
    b.mass = math.nan
    with pytest.raises(NonFiniteError, match="mass"):
        a + b
    b.mass = -1.0
    with pytest.raises(MassPropertiesError, match="mass"):
        a + b


def test_state_equality_compares_every_field():
    def state():
        return RigidBodyState(
            Vector(1, 2, 3), Vector(4, 5, 6), Quaternion(Vector(0, 0, 1), 0.1), AngularVelocity(0, 0, 1)
        )

    assert operator.eq(state(), state()) is True and operator.ne(state(), state()) is False
    for name, value in [
        ("position", Vector(1, 2, 4)),
        ("velocity", Vector(4, 5, 7)),
        ("orientation", Quaternion(Vector(0, 0, 1), 0.2)),
        ("angularVelocity", AngularVelocity(0, 0, 2)),
    ]:
        changed = state()
        setattr(changed, name, value)
        assert operator.ne(changed, state()) is True and operator.eq(changed, state()) is False, name
    assert operator.ne(state(), "a state") is True and operator.eq(state(), 3) is False


def test_quaternion_components_keep_the_sign_of_zero():
    # MAPLEAF's Cython Quaternion stores the given C doubles: Quaternion(-0.0, -0.0, 1.0, -0.0)
    # keeps its negative zeros (checked on MAPLEAF 0.8.16); so do Vector's components here.
    q = Quaternion(-0.0, -0.0, 1.0, -0.0)
    assert [math.copysign(1.0, c) for c in (q.Q0, q.Q1, q.Q2, q.Q3)] == [-1.0, -1.0, 1.0, -1.0]
    assert math.copysign(1.0, Vector(-0.0, 1.0, 2.0).X) == -1.0
    ints = Quaternion(1, 0, 0, 0)  # ints become floats
    assert [type(c) for c in (ints.Q0, ints.Q1, ints.Q2, ints.Q3)] == [float] * 4
    with pytest.raises(NonFiniteError, match="Q0"):  # an int beyond the floats: named, not OverflowError
        Quaternion(10**400, 0, 0, 0)
