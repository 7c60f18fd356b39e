"""The flight environment: atmosphere + gravity + wind, and the local conditions
they give at a time and a state.

:class:`Environment` turns ``(t, state)`` -- any state with a ``position`` (global
frame, m) -- into an immutable :class:`LocalConditions` record. The altitude is
computed from the position by a pluggable function: :class:`FlatEarthAltitude`
(``position.z`` plus a launch-site elevation, the default) or
:class:`SphericalEarthAltitude` (``|position| - R`` in an Earth-centred frame); any
callable ``position -> altitude_m`` will do, e.g. a geodetic (ellipsoidal) one.

Keep the frames consistent: a flat-Earth altitude goes with :class:`UniformGravity`
and an East-North-Up global frame; a spherical altitude goes with point-mass or J2
gravity in an Earth-centred frame.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, NamedTuple

from .._validation import finite_float, positive_float
from ..errors import CallbackError, InvalidTypeError
from ..vector import Vector
from .atmosphere import Atmosphere
from .gravity import GravityModel, UniformGravity
from .ussa76 import StandardAtmosphere1976
from .wind import WindModel, as_wind_model

__all__ = [
    "Environment",
    "FlatEarthAltitude",
    "LocalConditions",
    "SphericalEarthAltitude",
    "flat_earth_altitude",
    "spherical_earth_altitude",
]

_isfinite = math.isfinite


class LocalConditions(NamedTuple):
    """The air and gravity at one point, at one time (immutable).

    MAPLEAF's ``EnvironmentalConditions`` carried the same information; here the
    temperature is always kelvin and every field has one unit.
    """

    altitude: float
    """Geometric altitude, m."""
    temperature: float
    """K."""
    pressure: float
    """Pa."""
    density: float
    """kg/m^3."""
    dynamic_viscosity: float
    """Pa s."""
    speed_of_sound: float
    """m/s, from the atmosphere's own gas constant and gamma."""
    wind: Vector
    """Velocity of the air, global frame, m/s."""
    gravity: Vector
    """Gravitational acceleration, global frame, m/s^2."""

    @property
    def kinematic_viscosity(self) -> float:
        """``dynamic_viscosity / density``, m^2/s."""
        return self.dynamic_viscosity / self.density


def flat_earth_altitude(z: float, elevation: float) -> float:
    """``z + elevation`` (plain floats; :class:`FlatEarthAltitude`)."""
    return z + elevation


def spherical_earth_altitude(x: float, y: float, z: float, radius: float) -> float:
    """``|r| - radius`` (plain floats; :class:`SphericalEarthAltitude`)."""
    return math.hypot(x, y, z) - radius


class FlatEarthAltitude:
    """Altitude of a flat-Earth global frame with z up: ``position.z + elevation``.

    Parameters
    ----------
    elevation : float
        Altitude of the frame origin (launch site) above the atmosphere's datum, m.

    >>> FlatEarthAltitude(1400.0)(Vector(0, 0, 100))
    1500.0
    """

    __slots__ = ("_elevation",)

    def __init__(self, elevation: float = 0.0) -> None:
        self._elevation = finite_float(elevation, "elevation")

    @property
    def elevation(self) -> float:
        """Launch-site elevation, m."""
        return self._elevation

    def __call__(self, position: Vector) -> float:
        return flat_earth_altitude(position[2], self._elevation)

    def __repr__(self) -> str:
        return f"FlatEarthAltitude({self._elevation!r})"


class SphericalEarthAltitude:
    """Altitude above a sphere centred on the frame origin: ``|position| - radius``.

    >>> SphericalEarthAltitude(6371000.0)(Vector(6372000.0, 0, 0))
    1000.0
    """

    __slots__ = ("_radius",)

    def __init__(self, radius: float = 6371008.8) -> None:
        # Default: the IUGG mean Earth radius R1 = 6 371 008.8 m
        # (Moritz 1980, Geodetic Reference System 1980).
        self._radius = positive_float(radius, "radius")

    @property
    def radius(self) -> float:
        """Sphere radius, m."""
        return self._radius

    def __call__(self, position: Vector) -> float:
        return spherical_earth_altitude(position[0], position[1], position[2], self._radius)

    def __repr__(self) -> str:
        return f"SphericalEarthAltitude({self._radius!r})"


class Environment:
    """Atmosphere, gravity and wind together.

    Parameters
    ----------
    atmosphere : Atmosphere, optional
        Default :class:`~rigidmotion.environment.ussa76.StandardAtmosphere1976`
        (which raises outside -5 km to 86 km).
    gravity : GravityModel, optional
        Default :class:`UniformGravity` ``(0, 0, -9.80665)``.
    wind : WindModel, Vector, callable ``(t, position) -> Vector`` or None
        Default: calm.
    altitude : callable ``position -> float``, optional
        Default :class:`FlatEarthAltitude` ``(0)``.

    Examples
    --------
    >>> from rigidmotion.states import RigidBodyState3DoF
    >>> env = Environment(wind=Vector(3, 0, 0))
    >>> c = env.conditions(0.0, RigidBodyState3DoF(Vector(0, 0, 1000), Vector(50, 0, 0)))
    >>> round(c.density, 4), c.wind, c.gravity
    (1.1117, Vector(3.0, 0.0, 0.0), Vector(0.0, 0.0, -9.80665))
    """

    __slots__ = ("_altitude", "_atmosphere", "_gravity", "_wind")

    def __init__(
        self,
        atmosphere: Atmosphere | None = None,
        gravity: GravityModel | None = None,
        wind: Any = None,
        altitude: Callable[[Vector], float] | None = None,
    ) -> None:
        atmosphere = StandardAtmosphere1976() if atmosphere is None else atmosphere
        gravity = UniformGravity() if gravity is None else gravity
        altitude = FlatEarthAltitude() if altitude is None else altitude
        if not isinstance(atmosphere, Atmosphere):
            raise InvalidTypeError(f"atmosphere must be an Atmosphere, got {atmosphere!r}")
        if not isinstance(gravity, GravityModel):
            raise InvalidTypeError(f"gravity must be a GravityModel, got {gravity!r}")
        if not callable(altitude):
            raise InvalidTypeError(f"altitude must be a callable position -> altitude (m), got {altitude!r}")
        self._atmosphere = atmosphere
        self._gravity = gravity
        self._wind: WindModel = as_wind_model(wind)
        self._altitude = altitude

    @property
    def atmosphere(self) -> Atmosphere:
        """The atmosphere model."""
        return self._atmosphere

    @property
    def gravity(self) -> GravityModel:
        """The gravity model."""
        return self._gravity

    @property
    def wind(self) -> WindModel:
        """The wind model."""
        return self._wind

    @property
    def altitude_function(self) -> Callable[[Vector], float]:
        """The position -> altitude function."""
        return self._altitude

    def altitude(self, position: Vector) -> float:
        """Altitude (m) of a global-frame position."""
        h = self._altitude(position)
        if type(h) is not float or not _isfinite(h):
            try:
                h = finite_float(h, "altitude")
            except (InvalidTypeError, ValueError) as exc:
                raise CallbackError(
                    f"the altitude function {self._altitude!r} must return a finite float (m), got {h!r}"
                ) from exc
        return h

    def conditions(self, t: float, state: Any) -> LocalConditions:
        """The :class:`LocalConditions` at time ``t`` and ``state.position``."""
        position = state.position
        h = self.altitude(position)
        temperature, pressure, density, speed_of_sound, viscosity = self._atmosphere.properties(h)
        return LocalConditions(
            h,
            temperature,
            pressure,
            density,
            viscosity,
            speed_of_sound,
            self._wind.velocity(t, position, h),
            self._gravity.acceleration(position),
        )

    __call__ = conditions

    def __repr__(self) -> str:
        return (
            f"Environment(atmosphere={self._atmosphere!r}, gravity={self._gravity!r}, "
            f"wind={self._wind!r}, altitude={self._altitude!r})"
        )
