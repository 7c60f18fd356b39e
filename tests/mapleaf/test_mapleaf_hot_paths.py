"""The per-evaluation fast paths of issue 15 give the checked paths' values and errors.

Each fast path is compared with the path it short-cuts, on the same inputs, exactly
(the same formulas on the same floats, so bit equality is the right test; ``-0.0`` is
told from ``0.0`` with ``math.copysign``):

- ``Vector(0, 0, z)`` and int components give the floats ``Vector(0.0, 0.0, z)`` gives;
  a float ``-0.0`` keeps its sign; bad components are still library errors.
- ``Inertia(..., 0)`` (MAPLEAF's empty tank) stores the float 0.0.
- ``linInterp`` on a list equals the core :class:`~rigidmotion.interpolation.LinearTable`,
  also after the list is changed in place (its cached keys follow the list).
- A MAPLEAF record without a speed of sound gets the one of a
  :class:`~rigidmotion.environment.ConstantAtmosphere` of its air; bad air is refused.
- ``coreAtCG`` equals the core ``ForceMomentSystem`` built through its constructor, and
  non-finite or non-float components still take the checked path.
- ``NoNaNLinearNDInterpolator`` called with numbers equals its general (stacked) query.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
import pytest

import rigidmotion as rm
from rigidmotion.environment import ConstantAtmosphere
from rigidmotion.errors import InvalidValueError, NonFiniteError, TableError
from rigidmotion.interpolation import LinearTable
from rigidmotion.mapleaf import AngularVelocity, ForceMomentSystem, Inertia, Vector
from rigidmotion.mapleaf.environment import EnvironmentalConditions, localConditions
from rigidmotion.mapleaf.forceMomentSystem import coreAtCG
from rigidmotion.mapleaf.Interpolation import NoNaNLinearNDInterpolator, linInterp

MapleafRecord = namedtuple(
    "MapleafRecord", "ASLAltitude Temp Pressure Density DynamicViscosity Wind MeanWind TurbWind"
)


def _bits(values):
    """The values with the sign of each zero made visible."""
    return [(v, math.copysign(1.0, v)) for v in values]


@pytest.mark.parametrize("z", [2.5, -0.0, 0.0, -1e-300, 7, 0])
def test_int_components_give_the_float_components(z):
    fast = Vector(0, 0, z)
    checked = Vector(0.0, 0.0, float(z))
    assert [type(c) for c in fast] == [float] * 3
    assert _bits(fast) == _bits(checked)
    rate = AngularVelocity(0, 0, z)
    assert _bits(rate) == _bits(checked) and type(rate) is AngularVelocity
    assert _bits(Vector(1, -2, 3)) == _bits(Vector(1.0, -2.0, 3.0))
    assert _bits(Vector(-0.0, 1, 2)) == _bits([-0.0, 1.0, 2.0])  # the float -0.0 is kept
    assert _bits(Vector(np.float64(-0.0), 0, 1)) == _bits([-0.0, 0.0, 1.0])


def test_bad_components_are_still_library_errors():
    with pytest.raises(NonFiniteError, match=r"Vector\.Z"):
        Vector(0, 0, math.inf)
    with pytest.raises(NonFiniteError, match=r"Vector\.X"):
        Vector(10**400, 0, 0)  # an int beyond the float range
    with pytest.raises(rm.errors.InvalidTypeError, match=r"Vector\.Y"):
        Vector(0, "1", 0)


def test_an_int_zero_mass_is_the_float_zero():
    tank = Inertia(Vector(0, 0, 0), Vector(0, 0, 0), 0)
    assert type(tank.mass) is float and tank.mass == 0.0
    assert type(Inertia(Vector(1, 1, 1), Vector(0, 0, 0), 3).mass) is float
    with pytest.raises(NonFiniteError, match="mass"):
        Inertia(Vector(1, 1, 1), Vector(0, 0, 0), math.nan)


@pytest.mark.parametrize("x", [-1.0, 0.0, 0.05, 0.1, 0.7, 2.0, 2.5, 9.0])
def test_lin_interp_equals_the_core_table(x):
    keys = [0.0, 0.1, 0.5, 1.0, 2.0, 2.5]
    values = [0.0, 10.0, 50.0, 40.0, 5.0, 0.0]
    assert linInterp(keys, values, x) == LinearTable(keys, values)(x)
    vectors = [Vector(0.0, v, -v) for v in values]
    result = linInterp(keys, vectors, x)
    i_lo, w_lo, i_hi, w_hi = LinearTable(keys, values).weights(x)
    assert list(result) == list(vectors[i_lo] * w_lo + vectors[i_hi] * w_hi)


def test_lin_interp_follows_a_key_list_changed_in_place():
    keys, values = [0.0, 1.0, 2.0], [0.0, 10.0, 40.0]
    assert linInterp(keys, values, 1.5) == 25.0
    keys[1] = 1.5  # the same list object, other keys
    assert linInterp(keys, values, 1.5) == LinearTable(keys, values)(1.5) == 10.0
    keys[1] = 3.0  # no longer increasing: the core's error
    with pytest.raises(TableError):
        linInterp(keys, values, 1.5)


@pytest.mark.parametrize("x", [1, 1.0])  # an int takes the general path, a float the fast one
def test_lin_interp_of_empty_tables_is_a_library_error_on_both_paths(x):
    with pytest.raises(TableError):
        linInterp([], [], x)


def test_a_record_without_speed_of_sound_gets_the_constant_atmospheres():
    wind = Vector(1.0, -2.0, 0.0)
    record = MapleafRecord(150.0, 287.2, 99000.0, 1.2, 1.79e-5, wind, wind, Vector(0, 0, 0))
    conditions = localConditions(record)
    expected = ConstantAtmosphere(287.2, 99000.0, 1.2, None, 1.79e-5).speed_of_sound(0.0)
    assert conditions.speed_of_sound == expected
    assert list(conditions.wind) == [1.0, -2.0, 0.0] and list(conditions.gravity) == [0.0, 0.0, 0.0]
    given = EnvironmentalConditions(*record, SpeedOfSound=333.0)
    assert localConditions(given).speed_of_sound == 333.0 == given.toLocalConditions().speed_of_sound
    with pytest.raises(InvalidValueError, match="density"):
        localConditions(record._replace(Density=-1.0))
    with pytest.raises(InvalidValueError, match="temperature"):
        localConditions(record._replace(Temp=0))


def test_core_at_cg_equals_the_checked_core_system():
    cg = rm.Vector(0.0, 0.0, -1.0)
    fms = ForceMomentSystem(Vector(1.0, -2.0, 30.0), Vector(0.5, 0, 0), Vector(-0.0, 0.1, 0.0))
    expected = rm.ForceMomentSystem(rm.Vector(1.0, -2.0, 30.0), cg, rm.Vector(-0.0, 0.1, 0.0))
    result = coreAtCG(fms, cg)
    assert result == expected and type(result) is rm.ForceMomentSystem
    assert all(type(v) is rm.Vector for v in result)
    assert _bits(result.moment) == _bits(expected.moment)
    fms.force.Y = math.nan  # changed in place by a model: the checked path names it
    with pytest.raises(NonFiniteError):
        coreAtCG(fms, cg)
    fms.force.Y = 2  # an int: converted by the checked path
    assert coreAtCG(fms, cg).force == rm.Vector(1.0, 2.0, 30.0)


@pytest.mark.filterwarnings("ignore::rigidmotion.interpolation.OutsideTableWarning")
@pytest.mark.parametrize("point", [(0.25, 0.5), (0.9, 0.1), (1, 0), (3.0, -1.0)])
def test_nd_table_numbers_equal_the_stacked_query(point):
    keys = [[0, 0], [1, 0], [0, 1], [1, 1], [0.5, 0.5]]
    table = NoNaNLinearNDInterpolator(keys, [[0.0, 1.0], [1.0, 2.0], [1.0, 0.5], [2.0, 3.0], [0.7, 0.1]])
    fast = table(*point)  # Python numbers
    general = table(*(np.float64(k) for k in point))  # NumPy scalars: the general path
    assert fast.shape == general.shape == (2,) and fast.tolist() == general.tolist()
