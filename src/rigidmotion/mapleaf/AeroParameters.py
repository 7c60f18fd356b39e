"""MAPLEAF's aerodynamic parameter functions, on :mod:`rigidmotion.aero`.

Every function takes ``(state, environment[, extra])``: a MAPLEAF-style state (or
StateList) and an :class:`~rigidmotion.mapleaf.environment.EnvironmentalConditions`
record (a core :class:`~rigidmotion.environment.LocalConditions` also works), or
MAPLEAF's own record of the same fields. Results are cached for the last inputs, as
in MAPLEAF, but the cache is keyed on the **values** the functions read (velocity,
orientation, wind, altitude, temperature, density, viscosity), not on the objects:
changing a state or the wind in place invalidates it, and every Vector returned is a
new object (MAPLEAF's shared results could be corrupted by ``getAOA``). Angles are
radians, except :func:`getRollAngle`, which keeps MAPLEAF's degrees (gain and force
tables keyed on ``RollAngle`` are in degrees).
The axes are MAPLEAF's rocket axes, :data:`rigidmotion.aero.MAPLEAF_AXES` (nose +z).

>>> from rigidmotion.mapleaf import RigidBodyState, Vector
>>> env = EnvironmentalConditions(0.0, 288.15, 101325.0, 1.225, 1.7894e-5, Vector(0, 0, 0),
...                               SpeedOfSound=340.0)
>>> getMachNumber(RigidBodyState(velocity=Vector(0, 0, 170.0)), env)
0.5
"""

from __future__ import annotations

import math
from typing import Any

from .. import aero
from .._validation import positive_float
from ..environment import LocalConditions
from ..quaternion import quaternion_rotate
from ..states import RigidBodyState as _CoreState
from ..vector import Vector as _CoreVector
from .environment import EnvironmentalConditions, localConditions
from .quaternion import core_quaternion
from .RigidBodyStates import core_state
from .vectors import Vector, core_vector

__all__ = [
    "EnvironmentalConditions",
    "getAOA",
    "getAOSS",
    "getAeroPropertiesList",
    "getAirVelRelativeToVehicle",
    "getAltitude",
    "getBeta",
    "getDynamicPressure",
    "getLocalFrameAirVel",
    "getMachNumber",
    "getNormalAeroForceDirection",
    "getReynoldsNumber",
    "getRollAngle",
    "getTotalAOA",
    "stringToAeroFunctionMap",
]

_X_AXIS = _CoreVector(1.0, 0.0, 0.0)
_INF = math.inf
_degrees = math.degrees
_new_object = object.__new__
_new_tuple = tuple.__new__


class _AeroState:
    """What the core aero functions read of a 6-DoF state: core ``velocity`` and unit ``orientation``.

    :mod:`rigidmotion.aero` takes "anything with ``velocity`` and ``orientation``";
    this record holds exactly the values :func:`~rigidmotion.mapleaf.core_state` would
    give (the orientation normalized with ``Quaternion.unit()``), without building a
    full core state (position, rates and their checks) that no aero function reads.
    """

    __slots__ = ("orientation", "velocity")


class _LastInputs:
    """The single-entry cache: the inputs' values, their core conversions and the results.

    ``environment`` is the environment record itself when the key was read on the fast
    path (see :func:`_entry`), else None.
    """

    __slots__ = ("conditions", "environment", "key", "results", "state")

    def __init__(self) -> None:
        self.key: Any = None
        self.environment: Any = None
        self.state: Any = None
        self.conditions: Any = None
        self.results: dict[Any, Any] = {}


_LAST = _LastInputs()


def _conditions(environment: Any) -> LocalConditions:
    if isinstance(environment, LocalConditions):
        return environment
    return localConditions(environment)  # this layer's record or MAPLEAF's own


def _key(state: Any, environment: Any) -> tuple[Any, ...]:
    """Every value of ``state`` and ``environment`` that a function of this module reads."""
    v = state.velocity
    if type(environment) is not LocalConditions:
        wind = environment[5]
        try:
            q = state.orientation
        except AttributeError:  # a 3-DoF state
            return (v.X, v.Y, v.Z, None, wind.X, wind.Y, wind.Z, *environment[:5], *environment[8:])
        return (
            v.X, v.Y, v.Z, q.Q0, q.Q1, q.Q2, q.Q3, wind.X, wind.Y, wind.Z, *environment[:5], *environment[8:]
        )  # fmt: skip
    try:
        q = tuple(state.orientation)
    except AttributeError:
        q = None
    return (v.X, v.Y, v.Z, q, environment)


def _aeroState(state: Any) -> Any:
    """The core values the aero functions read of ``state`` (see :class:`_AeroState`)."""
    try:
        velocity, orientation = state.velocity, state.orientation
    except AttributeError:
        return core_state(state)  # a 3-DoF state (or an unusual one: converted and checked there)
    if isinstance(state, _CoreState):
        return state
    inputs = _new_object(_AeroState)
    inputs.velocity = core_vector(velocity, "velocity")
    inputs.orientation = core_quaternion(orientation, "orientation").unit()
    return inputs


def _miss(key: Any, state: Any, environment: Any, record: Any) -> _LastInputs:
    """Convert the inputs; remember them unless they could not be keyed."""
    entry = _LAST if key is not None else _LastInputs()
    entry.key, entry.environment = key, record
    entry.state, entry.conditions = _aeroState(state), _conditions(environment)
    entry.results = {}
    return entry


def _cached(name: Any, compute: Any, state: Any, environment: Any) -> Any:
    """``compute(entry)``, from the cache while the inputs' values are the same.

    Fast path (a 6-DoF state and a MAPLEAF environment record, a tuple): the record is
    immutable except for the mutable ``Wind`` Vector, so the same record object with the
    same wind values has the same values; the key is then the state's velocity and
    orientation and the wind. Otherwise every value read is compared (:func:`_key`).
    """
    entry = _LAST
    try:
        if type(environment) is LocalConditions or not isinstance(environment, tuple):
            raise TypeError
        v, q, wind = state.velocity, state.orientation, environment[5]
        key = (v.X, v.Y, v.Z, q.Q0, q.Q1, q.Q2, q.Q3, wind.X, wind.Y, wind.Z)
        record = environment
    except (AttributeError, TypeError, IndexError):
        record = None
        try:
            key = _key(state, environment)
        except (AttributeError, TypeError, IndexError):
            key = None  # an unusual input: not cached, converted (and checked) by _miss
    if key is None or record is not entry.environment or key != entry.key:
        entry = _miss(key, state, environment, record)
    results = entry.results
    try:
        return results[name]
    except KeyError:
        value = results[name] = compute(entry)
        return value


def _cachedVector(name: Any, compute: Any, state: Any, environment: Any) -> Vector:
    """:func:`_cached` for a vector result: a new layer :class:`Vector` on every call."""
    x, y, z = _cached(name, compute, state, environment)
    result = _new_object(Vector)
    result.X = x
    result.Y = y
    result.Z = z
    return result


def _getter(name: str, compute: Any, public: str, doc: str, vector: bool = False) -> Any:
    """The getter ``f(state, environment, _=None)`` of ``compute`` through the cache.

    A hit on :func:`_cached`'s fast path (the same record object, the same ten values)
    is checked inline, without :func:`_cached`'s call and type tests: MAPLEAF's models
    call these getters some thirty times per force evaluation. Anything else goes
    through :func:`_cached`.
    """

    def get(state: Any, environment: Any, _: Any = None) -> Any:
        entry = _LAST
        if environment is entry.environment:  # None unless the last key was a fast-path key
            try:
                v, q, wind = state.velocity, state.orientation, environment[5]
                if entry.key == (v.X, v.Y, v.Z, q.Q0, q.Q1, q.Q2, q.Q3, wind.X, wind.Y, wind.Z):
                    results = entry.results
                    try:
                        value = results[name]
                    except KeyError:
                        value = results[name] = compute(entry)
                    if vector:
                        result = _new_object(Vector)
                        result.X, result.Y, result.Z = value
                        return result
                    return value
            except (AttributeError, TypeError, IndexError):
                pass  # not the fast path's inputs: _cached keys them (or converts and checks them)
        if vector:
            return _cachedVector(name, compute, state, environment)
        return _cached(name, compute, state, environment)

    get.__name__ = get.__qualname__ = public
    get.__doc__ = doc
    return get


def _core(function: Any) -> Any:
    """A compute function of an entry: the core ``function(state, conditions)``."""

    def compute(entry: _LastInputs) -> Any:
        return function(entry.state, entry.conditions)

    compute.__name__ = compute.__qualname__ = f"_{function.__name__}"
    return compute


def _air_body(entry: _LastInputs) -> _CoreVector:
    """:func:`rigidmotion.aero.air_velocity_body` of the entry, computed once and shared.

    Its formula on the entry's floats: ``wind - v`` (the core Vector's difference) rotated
    by the conjugate of the unit orientation (``Quaternion.rotate_inverse``, which is
    :func:`~rigidmotion.quaternion.quaternion_rotate` of the conjugate), without the
    intermediate core values.
    """
    results = entry.results
    try:
        return results["air_body"]
    except KeyError:
        state = entry.state
        try:
            w, x, y, z = state.orientation
        except AttributeError:
            u = aero.air_velocity_body(state, entry.conditions)  # a 3-DoF state: the core's error
        else:
            (vx, vy, vz), (ax, ay, az) = state.velocity, entry.conditions.wind
            u = _new_tuple(_CoreVector, quaternion_rotate(w, -x, -y, -z, ax - vx, ay - vy, az - vz))
        results["air_body"] = u
        return u


def _body_components(entry: _LastInputs) -> tuple[float, float, float]:
    """``(u.f, u.p, u.s)`` of the shared body-axis air velocity (the core aero functions' components)."""
    u = _air_body(entry)
    axes = aero.MAPLEAF_AXES
    return axes.forward.dot(u), axes.alpha_axis.dot(u), axes.beta_axis.dot(u)


def _aoa(entry: _LastInputs) -> float:
    """:func:`rigidmotion.aero.angle_of_attack` (its formula), from the shared air velocity."""
    uf, up, _ = _body_components(entry)
    return aero.plane_angle(uf, up)


def _aoss(entry: _LastInputs) -> float:
    """:func:`rigidmotion.aero.sideslip_angle` (its formula), from the shared air velocity."""
    uf, _, us = _body_components(entry)
    return aero.plane_angle(uf, us)


def _roll(entry: _LastInputs) -> float:
    """:func:`rigidmotion.aero.roll_angle` (its formula), from the shared air velocity."""
    _, up, us = _body_components(entry)
    return aero.cross_flow_angle(up, us)


def _total_aoa(entry: _LastInputs) -> float:
    """:func:`rigidmotion.aero.total_angle_of_attack` (its formula), from the shared air velocity."""
    ux, uy, uz = _air_body(entry)
    fx, fy, fz = aero.MAPLEAF_AXES.forward
    return aero.total_angle(ux, uy, uz, fx, fy, fz)


def _normal_direction(entry: _LastInputs) -> _CoreVector:
    u = _air_body(entry)
    cross_flow = _CoreVector(u[0], u[1], 0.0)
    if cross_flow == _CoreVector.zero():
        return _X_AXIS
    return cross_flow.normalized()


def _altitude(entry: _LastInputs) -> float:
    return entry.conditions.altitude


_air_global = _core(aero.air_velocity_global)
_mach = _core(aero.mach_number)
_dynamic_pressure = _core(aero.dynamic_pressure)
_unit_reynolds = _core(aero.unit_reynolds_number)


getLocalFrameAirVel = _getter(
    "air_body", _air_body, "getLocalFrameAirVel",
    "Velocity of the free-stream air relative to the vehicle, body frame: ``q^-1 (wind - v)``.",
    vector=True,
)  # fmt: skip
getAirVelRelativeToVehicle = _getter(
    "air_global", _air_global, "getAirVelRelativeToVehicle",
    "Velocity of the air relative to the vehicle, global frame: ``wind - v`` (any state).",
    vector=True,
)  # fmt: skip
getNormalAeroForceDirection = _getter(
    "normal", _normal_direction, "getNormalAeroForceDirection",
    "Unit body-frame direction of the cross-flow ``(u.x, u.y, 0)``; ``(1, 0, 0)`` without cross-flow.",
    vector=True,
)  # fmt: skip
getAltitude = _getter("altitude", _altitude, "getAltitude", "The environment's altitude above sea level, m.")
getMachNumber = _getter(
    "mach", _mach, "getMachNumber", "Airspeed over the environment's speed of sound (any state)."
)
_getUnitReynolds = _getter(
    "unit_reynolds", _unit_reynolds, "_getUnitReynolds", "``rho V / mu`` with the airspeed ``V``, 1/m."
)


def getReynoldsNumber(state: Any, environment: Any, length: float) -> float:
    """``rho V length / mu`` with the airspeed ``V`` (``length`` 1 m: the unit Reynolds number).

    :func:`rigidmotion.aero.reynolds_number`'s formula, ``unit Reynolds number * length``,
    with the unit Reynolds number cached.
    """
    if not (type(length) is float and 0.0 < length < _INF):  # not a positive finite float: checked
        length = positive_float(length, "length")
    return _getUnitReynolds(state, environment) * length


getTotalAOA = _getter(
    "total_aoa", _total_aoa, "getTotalAOA",
    "Angle between the air velocity and the body's -z axis, radians in [0, pi] (0 at zero airspeed).",
)  # fmt: skip
getAOA = _getter(
    "aoa", _aoa, "getAOA",
    "Pitch-plane angle of attack, radians, positive when the air has a body +x component.",
)  # fmt: skip
getAOSS = _getter(
    "aoss", _aoss, "getAOSS", "Sideslip angle, radians, positive when the air has a body -y component."
)
_getRollRadians = _getter("roll", _roll, "_getRollRadians", "Aerodynamic roll angle, radians in [0, 2 pi).")


def getRollAngle(state: Any, environment: Any, _: Any = None) -> float:
    """Aerodynamic roll angle (direction of the cross-flow), **degrees** in [0, 360); 0 without cross-flow."""
    return _degrees(_getRollRadians(state, environment))


def getAeroPropertiesList(fnList: Any, state: Any, environment: Any) -> list[float]:
    """``[fn(state, environment, 1) for fn in fnList]`` (table keys; Reynolds per metre)."""
    return [fn(state, environment, 1) for fn in fnList]


getDynamicPressure = _getter(
    "q", _dynamic_pressure, "getDynamicPressure", "``rho V^2 / 2`` with the airspeed V, Pa (any state)."
)


def getBeta(Mach: float) -> float:
    """The Prandtl-Glauert factor ``sqrt(|1 - M^2|)``; raises InvalidValueError for 0.9 < M < 1.1.

    >>> getBeta(0.6)
    0.8
    """
    return aero.prandtl_glauert_factor(Mach, transonic="raise")


stringToAeroFunctionMap = {
    "Mach": getMachNumber,
    "Altitude": getAltitude,
    "UnitReynolds": getReynoldsNumber,
    "TotalAOA": getTotalAOA,
    "RollAngle": getRollAngle,
    "AOA": getAOA,
    "AOSS": getAOSS,
}
"""Parameter name to function ``f(state, environment, extra)`` (table keys)."""
