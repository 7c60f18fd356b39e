"""AeroParameters' value-keyed cache gives exactly the uncached core values (issue 15).

The cache converts a state once per set of input values (a light record of the core
velocity and unit orientation, and one body-axis air velocity shared by the getters
that need it). Each getter is compared, bit for bit, with the core function of
:mod:`rigidmotion.aero` evaluated on a fresh conversion (``to_core``), before and
after the state, the wind and the record change in place, with MAPLEAF's own record
type (a plain named tuple of 8 fields, no speed of sound) and the layer's record.
Exact equality is the right test: the same formulas on the same floats.
"""

from __future__ import annotations

import math
from collections import namedtuple

import pytest

from rigidmotion import aero
from rigidmotion.errors import InvalidValueError
from rigidmotion.mapleaf import AeroParameters as AP
from rigidmotion.mapleaf import EnvironmentalConditions, Quaternion, RigidBodyState, Vector, to_core

# MAPLEAF.ENV's record: the 8 fields, in MAPLEAF's order, and no speed of sound.
MapleafRecord = namedtuple(
    "MapleafRecord", "ASLAltitude Temp Pressure Density DynamicViscosity Wind MeanWind TurbWind"
)


def _uncached(state, environment):
    """Every getter's value from the core functions on freshly converted inputs."""
    core_state = to_core(state)
    conditions = EnvironmentalConditions(*environment).toLocalConditions()
    u = aero.air_velocity_body(core_state, conditions)
    cross = (u[0], u[1], 0.0)
    length = math.hypot(*cross)
    normal = [1.0, 0.0, 0.0] if length == 0.0 else [c / length for c in cross]
    return {
        "getMachNumber": aero.mach_number(core_state, conditions),
        "getDynamicPressure": aero.dynamic_pressure(core_state, conditions),
        "getTotalAOA": aero.total_angle_of_attack(core_state, conditions),
        "getAOA": aero.angle_of_attack(core_state, conditions),
        "getAOSS": aero.sideslip_angle(core_state, conditions),
        "getRollAngle": math.degrees(aero.roll_angle(core_state, conditions)),
        "getAltitude": conditions.altitude,
        "getLocalFrameAirVel": list(u),
        "getAirVelRelativeToVehicle": list(aero.air_velocity_global(core_state, conditions)),
        "getNormalAeroForceDirection": normal,
        "reynolds 1": aero.reynolds_number(core_state, conditions, 1.0),
        "reynolds 0.3": aero.reynolds_number(core_state, conditions, 0.3),
    }


def _cached(state, environment):
    values = {}
    # Twice, in different orders, so that hits and first evaluations are both compared.
    for names in (sorted(_uncached(state, environment)), sorted(_uncached(state, environment), reverse=True)):
        for name in names:
            if name.startswith("reynolds"):
                value = AP.getReynoldsNumber(state, environment, float(name.split()[1]))
            else:
                value = getattr(AP, name)(state, environment)
            value = list(value) if isinstance(value, Vector) else value
            assert values.setdefault(name, value) == value, name
    return values


@pytest.mark.parametrize("record", [MapleafRecord, EnvironmentalConditions])
def test_cached_getters_equal_the_uncached_core_values_after_in_place_changes(record):
    state = RigidBodyState(
        Vector(0, 0, 100), Vector(3.0, -4.0, 120.0), Quaternion(Vector(1, 0.2, 0), 0.1), Vector(0, 0, 1)
    )
    wind = Vector(2.0, 1.0, 0.0)
    env = record(150.0, 287.2, 99000.0, 1.2, 1.79e-5, wind, Vector(2.0, 1.0, 0.0), Vector(0, 0, 0))
    steps = [
        lambda: None,
        lambda: setattr(state.velocity, "X", -7.5),  # in place: the same Vector object
        lambda: setattr(state.orientation, "Q1", state.orientation.Q1 * 0.5),  # not unit any more
        lambda: setattr(state, "orientation", Quaternion(Vector(0, 1, 0), -0.3)),
        lambda: setattr(wind, "Y", -6.0),
        lambda: setattr(state, "velocity", Vector(0.0, 0.0, 0.0)),  # zero airspeed: angles 0
        lambda: setattr(wind, "Y", 0.0),
        lambda: setattr(wind, "X", 0.0),  # zero air velocity: no cross-flow
    ]
    for step in steps:
        step()
        assert _cached(state, env) == _uncached(state, env)
    # A new record with other values (MAPLEAF builds one per evaluation).
    env = env._replace(Temp=250.0, Density=0.9) if record is MapleafRecord else env._replace(Temp=250.0)
    state.velocity = Vector(10.0, 0.0, 300.0)
    assert _cached(state, env) == _uncached(state, env)


def test_reynolds_number_checks_its_length():
    state = RigidBodyState(Vector(0, 0, 0), Vector(0, 0, 50.0))
    env = MapleafRecord(
        0.0, 288.15, 101325.0, 1.225, 1.79e-5, Vector(0, 0, 0), Vector(0, 0, 0), Vector(0, 0, 0)
    )
    AP.getReynoldsNumber(state, env, 1.0)  # cached now
    with pytest.raises(InvalidValueError, match="length"):
        AP.getReynoldsNumber(state, env, 0.0)
    with pytest.raises(InvalidValueError, match="length"):
        AP.getReynoldsNumber(state, env, -1.0)
