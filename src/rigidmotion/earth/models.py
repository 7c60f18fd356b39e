"""Earth models: the shape, gravity and rotation a vehicle flies over.

Each model is a small immutable object giving

* :attr:`~EarthModel.gravity` -- a :class:`~rigidmotion.environment.gravity.GravityModel`
  whose ``acceleration(position)`` is the *gravitational* acceleration (no centrifugal
  term): the right force for equations of motion written in an inertial frame. The
  point-mass and J2 fields are symmetric about the rotation axis, so they can be
  evaluated with ECI or ECEF positions alike;
* :attr:`~EarthModel.rotation_rate` -- rad/s about the ECEF/ECI z axis (ECI and ECEF
  coincide at t = 0, see :mod:`rigidmotion.earth.frames`);
* :meth:`~EarthModel.altitude`, :meth:`~EarthModel.geodetic` and
  :meth:`~EarthModel.position` -- conversions between Earth-fixed positions and
  (geodetic latitude, longitude, altitude); altitude and latitude do not depend on
  longitude, so :meth:`~EarthModel.altitude` accepts an ECI position as well;
* :meth:`~EarthModel.ned_to_ecef` -- the local north-east-down frame.

The models:

* :class:`FlatEarth` -- constant gravity, no rotation; its Earth-fixed frame is a
  launch-site East-North-Up frame (z up, like the defaults of
  :class:`~rigidmotion.environment.UniformGravity` and
  :class:`~rigidmotion.environment.FlatEarthAltitude`); it has no latitude or longitude;
* :class:`SphericalEarth` -- inverse-square gravity, rotating or not;
* :class:`EllipsoidalEarth` -- an ellipsoid with J2 gravity (WGS-84 by default).

Ready-made instances: :data:`FLAT_EARTH`, :data:`SPHERICAL_EARTH`,
:data:`ROTATING_SPHERICAL_EARTH`, :data:`WGS84_EARTH`, and the NASA check-case Earths
:data:`NESC_SPHERICAL_EARTH`, :data:`NESC_ROTATING_SPHERICAL_EARTH` and
:data:`NESC_WGS84_EARTH` (constants in :mod:`rigidmotion.earth.constants`).

Examples
--------
>>> from rigidmotion.earth.constants import FT
>>> p = WGS84_EARTH.position(0.0, 0.0, 30000 * FT)
>>> round(p.x / FT, 5)  # NASA check-case 1 initial ECEF x, ft
20955646.32546
>>> round(WGS84_EARTH.altitude(p) / FT, 9)
30000.0
>>> round(NESC_WGS84_EARTH.gravity.acceleration(p).norm() / FT, 8)  # the study's localGravity
32.10653595
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass, field

from .._validation import finite_float, non_negative_float, positive_float
from ..environment.gravity import GravityModel, J2Gravity, PointMassGravity, UniformGravity
from ..errors import InvalidValueError
from ..quaternion import Quaternion
from ..vector import Vector, as_vector
from .constants import (
    NESC_J2,
    NESC_SPHERE_RADIUS,
    STANDARD_GRAVITY,
    WGS84_AUTHALIC_RADIUS,
    WGS84_FLATTENING,
    WGS84_GM,
    WGS84_J2,
    WGS84_ROTATION_RATE,
    WGS84_SEMI_MAJOR_AXIS,
)
from .frames import ned_to_ecef_quaternion
from .geodetic import Ellipsoid, Geodetic

__all__ = [
    "FLAT_EARTH",
    "NESC_ROTATING_SPHERICAL_EARTH",
    "NESC_SPHERICAL_EARTH",
    "NESC_WGS84_EARTH",
    "ROTATING_SPHERICAL_EARTH",
    "SPHERICAL_EARTH",
    "WGS84_EARTH",
    "EarthModel",
    "EllipsoidalEarth",
    "FlatEarth",
    "SphericalEarth",
]

_new = tuple.__new__
# NED -> ENU: north = +y, east = +x, down = -z; a half turn about (1, 1, 0)/sqrt(2).
_NED_TO_ENU = _new(Quaternion, (0.0, math.sqrt(0.5), math.sqrt(0.5), 0.0))


class EarthModel(ABC):
    """Base class of the Earth models (see the module notes for the contract)."""

    __slots__ = ()

    @property
    @abstractmethod
    def gravity(self) -> GravityModel:
        """The gravitational field (no centrifugal term)."""

    @property
    @abstractmethod
    def rotation_rate(self) -> float:
        """Rotation rate about the z axis, rad/s."""

    @property
    def angular_velocity(self) -> Vector:
        """The Earth's angular velocity ``(0, 0, rotation_rate)``, rad/s, ECI = ECEF components."""
        return _new(Vector, (0.0, 0.0, self.rotation_rate))

    @abstractmethod
    def altitude(self, position: Vector) -> float:
        """Altitude (m) of an Earth-fixed (or, for round Earths, ECI) position."""

    @abstractmethod
    def geodetic(self, position: Vector) -> Geodetic:
        """Geodetic latitude, longitude (rad) and altitude (m) of an ECEF position."""

    @abstractmethod
    def position(self, latitude: float, longitude: float, altitude: float) -> Vector:
        """ECEF position (m) of a geodetic latitude, longitude (rad) and altitude (m)."""

    @abstractmethod
    def ned_to_ecef(self, latitude: float, longitude: float) -> Quaternion:
        """Rotation from the local NED axes at (latitude, longitude) to Earth-fixed axes."""

    def ned_to_ecef_at(self, position: Vector) -> Quaternion:
        """Rotation from the local NED axes at an Earth-fixed ``position`` to Earth-fixed axes."""
        latitude, longitude, _ = self.geodetic(position)
        return self.ned_to_ecef(latitude, longitude)


@dataclass(frozen=True)
class FlatEarth(EarthModel):
    """A flat, non-rotating Earth with constant gravity.

    The Earth-fixed (and inertial) frame is East-North-Up with its origin at the
    launch site, ``elevation`` metres above the datum: altitude is ``z + elevation``,
    gravity is ``(0, 0, -g)`` and the local NED axes are the same everywhere.

    Parameters
    ----------
    gravity_magnitude : float
        g, m/s^2 (default standard gravity 9.80665).
    elevation : float
        Altitude of the frame origin, m.

    Examples
    --------
    >>> FlatEarth(elevation=1400.0).altitude(Vector(5.0, 0.0, 100.0))
    1500.0
    >>> FlatEarth().ned_to_ecef(0.0, 0.0).rotate(Vector(1, 0, 0))  # north is +y
    Vector(0.0, 1.0, 0.0)
    """

    gravity_magnitude: float = STANDARD_GRAVITY
    elevation: float = 0.0
    _gravity: UniformGravity = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        g = non_negative_float(self.gravity_magnitude, "gravity_magnitude")
        object.__setattr__(self, "gravity_magnitude", g)
        object.__setattr__(self, "elevation", finite_float(self.elevation, "elevation"))
        object.__setattr__(self, "_gravity", UniformGravity(Vector(0.0, 0.0, -g)))

    @property
    def gravity(self) -> UniformGravity:
        return self._gravity

    @property
    def rotation_rate(self) -> float:
        return 0.0

    def altitude(self, position: Vector) -> float:
        return position[2] + self.elevation

    def geodetic(self, position: Vector) -> Geodetic:
        raise _no_geodetic()

    def position(self, latitude: float, longitude: float, altitude: float) -> Vector:
        raise _no_geodetic()

    def ned_to_ecef(self, latitude: float, longitude: float) -> Quaternion:
        """The fixed NED -> East-North-Up rotation (the arguments are not used)."""
        return _NED_TO_ENU

    def ned_to_ecef_at(self, position: Vector) -> Quaternion:
        return _NED_TO_ENU


def _no_geodetic() -> InvalidValueError:
    return InvalidValueError(
        "a FlatEarth has no latitude or longitude: its positions are East-North-Up metres from the "
        "launch site; use SphericalEarth or EllipsoidalEarth for geodetic coordinates"
    )


class _RoundEarth(EarthModel):
    """Shared code of the spherical and ellipsoidal models (an :class:`Ellipsoid` inside)."""

    __slots__ = ()
    ellipsoid: Ellipsoid

    def altitude(self, position: Vector) -> float:
        return self.ellipsoid.altitude(position)

    def geodetic(self, position: Vector) -> Geodetic:
        return self.ellipsoid.to_geodetic(position)

    def position(self, latitude: float, longitude: float, altitude: float) -> Vector:
        return self.ellipsoid.to_ecef(latitude, longitude, altitude)

    def ned_to_ecef(self, latitude: float, longitude: float) -> Quaternion:
        return ned_to_ecef_quaternion(latitude, longitude)


@dataclass(frozen=True)
class SphericalEarth(_RoundEarth):
    """A spherical Earth with inverse-square gravity, rotating or not.

    Parameters
    ----------
    radius : float
        m; default the WGS-84 equal-area radius R2 = 6 371 007.1809 m.
    mu : float
        GM, m^3/s^2; default WGS-84.
    rotation_rate : float
        rad/s about z; default 0 (use :data:`~rigidmotion.earth.constants.WGS84_ROTATION_RATE`
        for a rotating sphere).

    Examples
    --------
    >>> earth = SphericalEarth(radius=6.0e6)
    >>> earth.altitude(Vector(0.0, 3.6e6, 4.8e6 + 800.0)) > 0, earth.rotation_rate
    (True, 0.0)
    """

    radius: float = WGS84_AUTHALIC_RADIUS
    mu: float = WGS84_GM
    rotation_rate: float = 0.0  # type: ignore[assignment]
    ellipsoid: Ellipsoid = field(init=False, repr=False, compare=False)
    _gravity: PointMassGravity = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", positive_float(self.radius, "radius"))
        object.__setattr__(self, "mu", positive_float(self.mu, "mu"))
        object.__setattr__(self, "rotation_rate", finite_float(self.rotation_rate, "rotation_rate"))
        object.__setattr__(self, "ellipsoid", Ellipsoid(self.radius, 0.0))
        object.__setattr__(self, "_gravity", PointMassGravity(self.mu))

    @property
    def gravity(self) -> PointMassGravity:
        return self._gravity

    def altitude(self, position: Vector) -> float:
        x, y, z = position if type(position) is Vector else as_vector(position, "position")
        return math.hypot(x, y, z) - self.radius


@dataclass(frozen=True)
class EllipsoidalEarth(_RoundEarth):
    """An oblate Earth: an ellipsoid of revolution with J2 gravity (WGS-84 by default).

    Parameters
    ----------
    semi_major_axis : float
        m (default WGS-84 6 378 137 m); also the J2 reference radius.
    flattening : float
        (default WGS-84 1/298.257223563).
    mu : float
        GM, m^3/s^2 (default WGS-84).
    j2 : float
        Unnormalized J2 (default WGS-84/EGM96 1.08262982131e-3; the check-cases use
        :data:`~rigidmotion.earth.constants.NESC_J2`).
    rotation_rate : float
        rad/s (default WGS-84 7.292115e-5).

    Examples
    --------
    >>> g = WGS84_EARTH.geodetic(Vector(3771793.968, 140253.342, 5124304.349))
    >>> round(math.degrees(g.latitude), 7), round(g.altitude, 3)
    (53.8093944, 73.0)
    """

    semi_major_axis: float = WGS84_SEMI_MAJOR_AXIS
    flattening: float = WGS84_FLATTENING
    mu: float = WGS84_GM
    j2: float = WGS84_J2
    rotation_rate: float = WGS84_ROTATION_RATE  # type: ignore[assignment]
    ellipsoid: Ellipsoid = field(init=False, repr=False, compare=False)
    _gravity: J2Gravity = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        ellipsoid = Ellipsoid(self.semi_major_axis, self.flattening)
        object.__setattr__(self, "semi_major_axis", ellipsoid.semi_major_axis)
        object.__setattr__(self, "flattening", ellipsoid.flattening)
        object.__setattr__(self, "mu", positive_float(self.mu, "mu"))
        object.__setattr__(self, "j2", finite_float(self.j2, "j2"))
        object.__setattr__(self, "rotation_rate", finite_float(self.rotation_rate, "rotation_rate"))
        object.__setattr__(self, "ellipsoid", ellipsoid)
        object.__setattr__(self, "_gravity", J2Gravity(self.mu, self.semi_major_axis, self.j2))

    @property
    def gravity(self) -> J2Gravity:
        return self._gravity


FLAT_EARTH = FlatEarth()
"""Flat, non-rotating, g = 9.80665 m/s^2."""
SPHERICAL_EARTH = SphericalEarth()
"""Non-rotating sphere of radius R2 (WGS-84 equal area) with WGS-84 GM."""
ROTATING_SPHERICAL_EARTH = SphericalEarth(rotation_rate=WGS84_ROTATION_RATE)
"""As :data:`SPHERICAL_EARTH`, rotating at the WGS-84 rate."""
WGS84_EARTH = EllipsoidalEarth()
"""The rotating WGS-84 ellipsoid with EGM96 J2 gravity."""

NESC_SPHERICAL_EARTH = SphericalEarth(radius=NESC_SPHERE_RADIUS, mu=WGS84_GM, rotation_rate=0.0)
"""NASA check-case 4: non-rotating sphere, R = 20,902,254.5305 ft, inverse-square gravity."""
NESC_ROTATING_SPHERICAL_EARTH = SphericalEarth(
    radius=NESC_SPHERE_RADIUS, mu=WGS84_GM, rotation_rate=WGS84_ROTATION_RATE
)
"""NASA check-case 5: as case 4, rotating at 7.292115e-5 rad/s."""
NESC_WGS84_EARTH = EllipsoidalEarth(j2=NESC_J2)
"""NASA check-cases 1-3 and 6-10: rotating WGS-84 ellipsoid, J2 = 0.00108262982."""
