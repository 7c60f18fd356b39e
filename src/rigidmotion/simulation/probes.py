"""Named probes: the quantities a scenario records beside the state.

A :class:`StandardProbe` is a callable ``probe(t, state) -> float`` with a name from
:data:`PROBE_NAMES`, built from the run's environment, mass model, thrust blocks and
body axes. It is what :mod:`rigidmotion.scenario` records, and, being a plain
object with readable parameters, what the compiled engine recognises and compiles.

Examples
--------
>>> from rigidmotion import RigidBodyState3DoF, Vector
>>> from rigidmotion.environment import Environment
>>> probe = StandardProbe("mach", Environment())
>>> round(probe(0.0, RigidBodyState3DoF(velocity=Vector(0.0, 0.0, 340.294))), 6)
1.0
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

from .. import aero
from ..environment import Environment
from ..errors import InvalidTypeError, UnknownNameError
from ..forcemodels import MassModel, Thrust

__all__ = ["PROBE_NAMES", "StandardProbe"]

#: The names a :class:`StandardProbe` knows, with their units.
PROBE_NAMES = {
    "altitude": "m", "airspeed": "m/s", "mach": "-", "dynamic_pressure": "Pa", "density": "kg/m^3",
    "total_angle_of_attack": "rad", "angle_of_attack": "rad", "sideslip": "rad", "mass": "kg", "thrust": "N",
    "radial_velocity": "m^2/s",
}  # fmt: skip

_AIR = {
    "airspeed": aero.airspeed,
    "mach": aero.mach_number,
    "dynamic_pressure": aero.dynamic_pressure,
    "density": lambda state, c: c.density,
}
_ANGLES = {
    "total_angle_of_attack": aero.total_angle_of_attack,
    "angle_of_attack": aero.angle_of_attack,
    "sideslip": aero.sideslip_angle,
}


class StandardProbe:
    """A named probe ``probe(t, state) -> float``.

    Parameters
    ----------
    name : str
        One of :data:`PROBE_NAMES`: ``altitude`` (the environment's altitude of the
        position, m), ``airspeed``, ``mach``, ``dynamic_pressure``, ``density`` (of the
        environment's local conditions), ``total_angle_of_attack``, ``angle_of_attack``,
        ``sideslip`` (rad, measured from ``axes``), ``mass`` (kg, of ``mass``),
        ``thrust`` (N, the sum of the ``thrusts``) or ``radial_velocity``
        (``r . v``, m^2/s: positive while climbing away from the frame origin).
    environment : Environment
        Gives the altitude and the local conditions.
    mass : Inertia, MassModel or float, optional
        For ``mass``.
    thrusts : iterable of Thrust
        For ``thrust``.
    axes : BodyAxes
        For the angles (default :data:`~rigidmotion.aero.MAPLEAF_AXES`).
    """

    __slots__ = ("_function", "axes", "environment", "mass", "name", "thrusts")

    def __init__(self, name: str, environment: Environment, mass: Any = None, thrusts: Iterable[Thrust] = (),
                 axes: aero.BodyAxes = aero.MAPLEAF_AXES) -> None:  # fmt: skip
        if name not in PROBE_NAMES:
            raise UnknownNameError(f"unknown probe {name!r}; known: {sorted(PROBE_NAMES)}")
        if not isinstance(environment, Environment):
            raise InvalidTypeError(f"environment must be an Environment, got {environment!r}")
        if not isinstance(axes, aero.BodyAxes):
            raise InvalidTypeError(f"axes must be a BodyAxes, got {axes!r}")
        thrusts = tuple(thrusts)
        if not all(isinstance(thrust, Thrust) for thrust in thrusts):
            raise InvalidTypeError(f"thrusts must be Thrust blocks, got {thrusts!r}")
        if name == "mass" and mass is None:
            raise InvalidTypeError("the 'mass' probe needs mass= (an Inertia, a MassModel or a number)")
        set_ = object.__setattr__
        set_(self, "name", name)
        set_(self, "environment", environment)
        set_(self, "mass", mass)
        set_(self, "thrusts", thrusts)
        set_(self, "axes", axes)
        set_(self, "_function", self._make())

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"StandardProbe is immutable; cannot set {name!r}")

    def _make(self) -> Any:
        env, name = self.environment, self.name
        if name in _AIR:
            function = _AIR[name]
            return lambda t, state: function(state, env.conditions(t, state))
        if name in _ANGLES:
            angle, axes = _ANGLES[name], self.axes
            return lambda t, state: angle(state, env.conditions(t, state), axes)
        if name == "altitude":
            return lambda t, state: env.altitude(state.position)
        if name == "thrust":
            thrusts = self.thrusts
            return lambda t, state: math.fsum(thrust.magnitude(t) for thrust in thrusts)
        if name == "radial_velocity":
            return lambda t, state: state.position.dot(state.velocity)
        mass = self.mass
        if isinstance(mass, MassModel):
            return lambda t, state: mass.point_mass(t)
        value = float(mass.mass) if hasattr(mass, "mass") else float(mass)
        return lambda t, state: value

    def __call__(self, t: float, state: Any) -> float:
        return self._function(t, state)

    def __repr__(self) -> str:
        return f"StandardProbe({self.name!r}, axes={self.axes!r})"
