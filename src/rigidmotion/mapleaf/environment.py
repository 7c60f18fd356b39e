"""MAPLEAF's ``EnvironmentalConditions`` record, built from the core :class:`LocalConditions`.

>>> from rigidmotion.environment import Environment
>>> from rigidmotion.mapleaf import RigidBodyState, Vector
>>> env = EnvironmentalConditions.fromEnvironment(Environment(), 0.0, RigidBodyState(Vector(0, 0, 1000)))
>>> env.ASLAltitude, round(env.Temp, 2), round(env.Density, 4)
(1000.0, 281.65, 1.1117)
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

from ..environment import ConstantAtmosphere, LocalConditions
from ..environment.atmosphere import speed_of_sound
from ..vector import Vector as _CoreVector
from .RigidBodyStates import core_state
from .vectors import Vector, core_vector

__all__ = ["EnvironmentalConditions", "localConditions"]

_new_tuple = tuple.__new__
_INF = math.inf
_ZERO = _CoreVector.zero()


class EnvironmentalConditions(NamedTuple):
    """The air at one point, with MAPLEAF's field names (SI units, temperature in K).

    The fields are MAPLEAF's ``ASLAltitude`` (m), ``Temp`` (K), ``Pressure`` (Pa),
    ``Density`` (kg/m^3), ``DynamicViscosity`` (Pa s), ``Wind`` (total wind, global
    frame, m/s), ``MeanWind`` and ``TurbWind`` (its mean and turbulent parts), plus
    ``SpeedOfSound`` (m/s), which the Mach number uses. Built by
    :meth:`fromLocalConditions`, ``MeanWind`` is the whole wind and ``TurbWind`` zero
    (the core conditions carry the total wind only). Built by hand without a speed
    of sound, the speed of sound of dry air at ``Temp`` is used (gamma = 1.4 and the
    gas constant of the U.S. Standard Atmosphere 1976, as in the core atmospheres).
    """

    ASLAltitude: float
    Temp: float
    Pressure: float
    Density: float
    DynamicViscosity: float
    Wind: Any
    MeanWind: Any = None
    TurbWind: Any = None
    SpeedOfSound: float | None = None

    @classmethod
    def fromLocalConditions(
        cls, conditions: LocalConditions, MeanWind: Any = None, TurbWind: Any = None
    ) -> EnvironmentalConditions:
        """The record of a core :class:`~rigidmotion.environment.LocalConditions`."""
        wind = Vector._fromCore(conditions.wind)
        return cls(
            conditions.altitude,
            conditions.temperature,
            conditions.pressure,
            conditions.density,
            conditions.dynamic_viscosity,
            wind,
            Vector._fromCore(conditions.wind) if MeanWind is None else MeanWind,
            Vector(0, 0, 0) if TurbWind is None else TurbWind,
            conditions.speed_of_sound,
        )

    @classmethod
    def fromEnvironment(cls, environment: Any, time: float, state: Any) -> EnvironmentalConditions:
        """The record of a core :class:`~rigidmotion.environment.Environment` at ``(time, state)``."""
        return cls.fromLocalConditions(environment.conditions(time, core_state(state)))

    def toLocalConditions(self) -> LocalConditions:
        """The core record (gravity is not part of MAPLEAF's record and is set to zero)."""
        return localConditions(self)


def localConditions(record: Any) -> LocalConditions:
    """:meth:`EnvironmentalConditions.toLocalConditions` of ``record`` (also MAPLEAF's own record).

    Without a speed of sound, a :class:`~rigidmotion.environment.ConstantAtmosphere` of
    the record's air gives it; when its temperature, pressure, density and viscosity
    are positive finite floats (the checks that atmosphere makes) the same
    ``sqrt(gamma R T)`` is taken directly, without building the atmosphere: MAPLEAF
    builds a new record for every force evaluation.
    """
    if not (isinstance(record, tuple) and 6 <= len(record) <= 9):
        record = EnvironmentalConditions(*record)  # MAPLEAF's fields, or the record's TypeError
    altitude, t, p, rho, mu, wind = record[:6]
    speed = record[8] if len(record) == 9 else None  # MAPLEAF's own record has no SpeedOfSound
    if speed is None:
        if (
            type(t) is float and type(p) is float and type(rho) is float and type(mu) is float
            and 0.0 < t < _INF and 0.0 < p < _INF and 0.0 < rho < _INF and 0.0 < mu < _INF
        ):  # fmt: skip
            speed = speed_of_sound(t)
        else:
            speed = ConstantAtmosphere(t, p, rho, None, mu).speed_of_sound(0.0)  # checks, names a bad one
    # tuple.__new__: the NamedTuple's own constructor, without its Python-level __new__
    return _new_tuple(LocalConditions, (altitude, t, p, rho, mu, speed, core_vector(wind, "Wind"), _ZERO))
