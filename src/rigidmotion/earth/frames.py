"""Reference frames: Earth-centred inertial (ECI), Earth-centred Earth-fixed (ECEF), NED.

Conventions
-----------
* ECI and ECEF share their origin (the Earth's centre) and z axis (the rotation axis,
  north positive). ECEF turns about z at ``rotation_rate`` (rad/s) relative to ECI,
  and the two coincide at ``t = 0``: the ECEF axes at time ``t`` are the ECI axes
  turned by ``theta = rotation_rate * t`` about z. So the ECEF x axis (latitude 0,
  longitude 0) is the ECI x axis at t = 0, as in the NASA check-cases
  (NASA/TM-2015-218675).
* Rotations follow the library's convention (Hamilton quaternions, scalar first):
  the quaternion "A to B" maps components in A to components in B,
  ``q_a_to_b.rotate(v_a) == v_b``. :func:`ecef_to_eci_quaternion` is ``Rz(theta)``.
* The local north-east-down (NED) axes at geodetic latitude ``lat`` and longitude
  ``lon`` are, in ECEF components::

      north = (-sin(lat) cos(lon), -sin(lat) sin(lon),  cos(lat))
      east  = (-sin(lon),           cos(lon),           0       )
      down  = (-cos(lat) cos(lon), -cos(lat) sin(lon), -sin(lat))

  (down is along the inward ellipsoid normal; at lat 0, lon 0: north = +z, east = +y,
  down = -x). As a rotation, NED to ECEF is ``Rz(lon) * Ry(-lat - pi/2)``.
* Velocity relative to the Earth is ``v_rel = v_eci - omega x r_eci`` (here in ECEF
  components: the ECEF time derivative of the ECEF position); ``omega x r`` of a point is
  :func:`earth_rotation_velocity`.

The scalar functions take and return :class:`~rigidmotion.vector.Vector` and
:class:`~rigidmotion.quaternion.Quaternion`; the ``*_array`` functions take NumPy
arrays of shape ``(..., 3)`` (and ``t`` broadcasting against ``(...)``). Their formulas
are the plain-float functions :func:`ecef_to_eci_rotation`, :func:`rotate_eci_to_ecef`,
:func:`rotate_ecef_to_eci`, :func:`ned_to_ecef_rotation` and :func:`earth_rotation_velocity`
(floats in, tuples of floats out, no validation), one definition each, which compiled code calls too
(:mod:`rigidmotion.compiled`, the compiled F-16 of :mod:`rigidmotion.verify.compiled_f16`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._validation import finite_array, finite_float
from ..errors import InvalidValueError
from ..quaternion import Quaternion
from ..vector import Vector, as_vector
from .constants import WGS84_ROTATION_RATE

__all__ = [
    "earth_relative_velocity",
    "earth_relative_velocity_array",
    "earth_rotation_velocity",
    "ecef_to_eci",
    "ecef_to_eci_array",
    "ecef_to_eci_quaternion",
    "ecef_to_eci_rotation",
    "eci_to_ecef",
    "eci_to_ecef_array",
    "inertial_velocity",
    "ned_to_ecef_matrix",
    "ned_to_ecef_quaternion",
    "ned_to_ecef_rotation",
    "rotate_ecef_to_eci",
    "rotate_eci_to_ecef",
]

_new = tuple.__new__
_sin = math.sin
_cos = math.cos
_HALF_PI = 0.5 * math.pi


def ecef_to_eci_rotation(angle: float) -> tuple[float, float, float, float]:
    """The quaternion ``Rz(angle)`` (ECEF -> ECI when ``angle = rotation_rate * t``), plain floats."""
    half = 0.5 * angle
    return _cos(half), 0.0, 0.0, _sin(half)


def rotate_eci_to_ecef(angle: float, x: float, y: float, z: float) -> tuple[float, float, float]:
    """ECEF components of the ECI vector ``(x, y, z)``, ``Rz(-angle)``, plain floats."""
    c, s = _cos(angle), _sin(angle)
    return c * x + s * y, c * y - s * x, z


def rotate_ecef_to_eci(angle: float, x: float, y: float, z: float) -> tuple[float, float, float]:
    """ECI components of the ECEF vector ``(x, y, z)``, ``Rz(angle)``, plain floats."""
    c, s = _cos(angle), _sin(angle)
    return c * x - s * y, s * x + c * y, z


def earth_rotation_velocity(rotation_rate: float, x: float, y: float) -> tuple[float, float, float]:
    """``omega x r`` with ``omega = (0, 0, rotation_rate)``: the velocity (m/s) that the Earth's
    rotation gives a point at ``r = (x, y, z)`` (m, ECI or ECEF components: both share the axis),
    such as the still air turning with the Earth; ``z`` does not enter. Plain floats, one
    definition for :class:`~rigidmotion.verify.flight.AirMassVelocity` and the compiled F-16
    (:mod:`rigidmotion.verify.compiled_f16`).

    >>> earth_rotation_velocity(1e-4, 7.0e6, 0.0)
    (-0.0, 700.0, 0.0)
    """
    return (-rotation_rate * y, rotation_rate * x, 0.0)


def ned_to_ecef_rotation(latitude: float, longitude: float) -> tuple[float, float, float, float]:
    """The quaternion NED -> ECEF at geodetic ``latitude``, ``longitude`` (rad), plain floats.

    ``Rz(longitude) * Ry(-latitude - pi/2)`` multiplied out: with ``b = -latitude/2 - pi/4``
    and ``c = longitude/2``, ``(cos c, 0, 0, sin c) * (cos b, 0, sin b, 0) = (cos c cos b,
    -sin c sin b, cos c sin b, sin c cos b)``. The latitude is not checked (the caller's).
    """
    half_pitch = -0.5 * latitude - 0.25 * math.pi
    cy, sy = _cos(half_pitch), _sin(half_pitch)
    cz, sz = _cos(0.5 * longitude), _sin(0.5 * longitude)
    return cz * cy, -sz * sy, cz * sy, sz * cy


def _angle(t: float, rotation_rate: float) -> float:
    return finite_float(rotation_rate, "rotation_rate") * finite_float(t, "t")


def ecef_to_eci_quaternion(t: float, rotation_rate: float = WGS84_ROTATION_RATE) -> Quaternion:
    """The rotation ECEF -> ECI at time ``t`` (s): ``Rz(rotation_rate * t)``.

    Its conjugate is ECI -> ECEF.

    >>> q = ecef_to_eci_quaternion(21600.0, math.pi / 43200.0)  # a quarter day at 1 turn/day
    >>> [round(c, 12) + 0.0 for c in q.rotate(Vector(1, 0, 0))]
    [0.0, 1.0, 0.0]
    """
    return _new(Quaternion, ecef_to_eci_rotation(_angle(t, rotation_rate)))


def eci_to_ecef(vector: Vector, t: float, rotation_rate: float = WGS84_ROTATION_RATE) -> Vector:
    """ECEF components of a vector given in ECI components, at time ``t`` (s).

    For a position this is the position conversion; for a velocity it only rotates
    the components (see :func:`earth_relative_velocity` for the Earth-relative velocity).

    >>> eci_to_ecef(Vector(0.0, 1.0, 5.0), 1.0, math.pi / 2)
    Vector(1.0, 6.123233995736766e-17, 5.0)
    """
    theta = _angle(t, rotation_rate)
    x, y, z = vector if type(vector) is Vector else as_vector(vector, "vector")
    return _new(Vector, rotate_eci_to_ecef(theta, x, y, z))


def ecef_to_eci(vector: Vector, t: float, rotation_rate: float = WGS84_ROTATION_RATE) -> Vector:
    """ECI components of a vector given in ECEF components, at time ``t`` (s).

    >>> ecef_to_eci(Vector(1.0, 0.0, 5.0), 1.0, math.pi / 2)
    Vector(6.123233995736766e-17, 1.0, 5.0)
    """
    theta = _angle(t, rotation_rate)
    x, y, z = vector if type(vector) is Vector else as_vector(vector, "vector")
    return _new(Vector, rotate_ecef_to_eci(theta, x, y, z))


def _rotate_z_array(vectors: Any, t: Any, rotation_rate: float, sign: float) -> np.ndarray:
    v = finite_array(vectors, "vectors")
    if v.ndim == 0 or v.shape[-1] != 3:
        raise InvalidValueError(f"vectors must have shape (..., 3), got shape {v.shape}")
    theta = finite_float(rotation_rate, "rotation_rate") * finite_array(t, "t")
    c, s = np.cos(theta), sign * np.sin(theta)
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    return np.stack(np.broadcast_arrays(c * x - s * y, s * x + c * y, z), axis=-1)


def eci_to_ecef_array(vectors: Any, t: Any, rotation_rate: float = WGS84_ROTATION_RATE) -> np.ndarray:
    """Vectorized :func:`eci_to_ecef`: ``vectors`` ``(..., 3)``, ``t`` broadcasting with ``(...)``.

    >>> eci_to_ecef_array([[0.0, 1.0, 5.0], [0.0, 1.0, 5.0]], [0.0, 1.0], math.pi / 2).round(12).tolist()
    [[0.0, 1.0, 5.0], [1.0, 0.0, 5.0]]
    """
    return _rotate_z_array(vectors, t, rotation_rate, -1.0)


def ecef_to_eci_array(vectors: Any, t: Any, rotation_rate: float = WGS84_ROTATION_RATE) -> np.ndarray:
    """Vectorized :func:`ecef_to_eci`.

    >>> ecef_to_eci_array([1.0, 0.0, 5.0], 1.0, math.pi / 2).round(12).tolist()
    [0.0, 1.0, 5.0]
    """
    return _rotate_z_array(vectors, t, rotation_rate, 1.0)


def ned_to_ecef_quaternion(latitude: float, longitude: float) -> Quaternion:
    """The rotation from local NED axes to ECEF axes at geodetic ``latitude``, ``longitude`` (rad).

    ``Rz(longitude) * Ry(-latitude - pi/2)``. On a sphere the geodetic latitude is the
    geocentric one, so the same function serves both.

    >>> q = ned_to_ecef_quaternion(0.0, 0.0)
    >>> north, east, down = Vector(1, 0, 0), Vector(0, 1, 0), Vector(0, 0, 1)
    >>> [[round(c, 15) + 0.0 for c in q.rotate(v)] for v in (north, east, down)]
    [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]
    """
    lat = finite_float(latitude, "latitude")
    lon = finite_float(longitude, "longitude")
    if not -_HALF_PI <= lat <= _HALF_PI:
        raise InvalidValueError(f"latitude must be in [-pi/2, pi/2] rad, got {lat!r}")
    return _new(Quaternion, ned_to_ecef_rotation(lat, lon))


def ned_to_ecef_matrix(latitude: Any, longitude: Any) -> np.ndarray:
    """Rotation matrices NED -> ECEF, shape ``broadcast_shape + (3, 3)``; columns north, east, down.

    >>> (ned_to_ecef_matrix(0.0, 0.0).round(15) + 0.0).tolist()
    [[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]
    """
    lat = finite_array(latitude, "latitude")
    lon = finite_array(longitude, "longitude")
    if np.any(np.abs(lat) > _HALF_PI):
        raise InvalidValueError(f"latitude must be in [-pi/2, pi/2] rad, got {lat[np.abs(lat) > _HALF_PI]}")
    sl, cl = np.sin(lat), np.cos(lat)
    so, co = np.sin(lon), np.cos(lon)
    sl, cl, so, co = np.broadcast_arrays(sl, cl, so, co)
    zero = np.zeros_like(sl)
    rows = (
        (-sl * co, -so, -cl * co),
        (-sl * so, co, -cl * so),
        (cl, zero, -sl),
    )
    return np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)


def earth_relative_velocity(
    position_eci: Vector, velocity_eci: Vector, t: float, rotation_rate: float = WGS84_ROTATION_RATE
) -> Vector:
    """Velocity relative to the rotating Earth, in ECEF components (m/s).

    ``v_rel = R_ecef<-eci (v_eci - omega x r_eci)`` with ``omega = (0, 0, rotation_rate)``.

    >>> earth_relative_velocity(Vector(7.0e6, 0, 0), Vector(0, 7.0e6 * 7.292115e-5, 0), 0.0)
    Vector(0.0, 0.0, 0.0)
    """
    w = finite_float(rotation_rate, "rotation_rate")
    x, y, _ = position_eci if type(position_eci) is Vector else as_vector(position_eci, "position_eci")
    vx, vy, vz = velocity_eci if type(velocity_eci) is Vector else as_vector(velocity_eci, "velocity_eci")
    return eci_to_ecef(_new(Vector, (vx + w * y, vy - w * x, vz)), t, w)


def inertial_velocity(
    position_ecef: Vector, velocity_ecef: Vector, t: float, rotation_rate: float = WGS84_ROTATION_RATE
) -> Vector:
    """Inertial velocity in ECI components from an Earth-relative one (the inverse).

    ``v_eci = R_eci<-ecef (v_rel + omega x r_ecef)``.

    >>> inertial_velocity(Vector(7.0e6, 0, 0), Vector(0, 0, 0), 0.0, 1e-4)
    Vector(0.0, 700.0, 0.0)
    """
    w = finite_float(rotation_rate, "rotation_rate")
    x, y, _ = position_ecef if type(position_ecef) is Vector else as_vector(position_ecef, "position_ecef")
    vx, vy, vz = velocity_ecef if type(velocity_ecef) is Vector else as_vector(velocity_ecef, "velocity_ecef")
    return ecef_to_eci(_new(Vector, (vx - w * y, vy + w * x, vz)), t, w)


def earth_relative_velocity_array(
    positions_eci: Any, velocities_eci: Any, t: Any, rotation_rate: float = WGS84_ROTATION_RATE
) -> np.ndarray:
    """Vectorized :func:`earth_relative_velocity` (ECEF components), arrays ``(..., 3)``.

    >>> earth_relative_velocity_array([[1.0, 0, 0]], [[0, 2.0, 0]], 0.0, 2.0).tolist()
    [[0.0, 0.0, 0.0]]
    """
    r = finite_array(positions_eci, "positions_eci")
    v = finite_array(velocities_eci, "velocities_eci")
    if r.ndim == 0 or r.shape[-1] != 3 or v.ndim == 0 or v.shape[-1] != 3:
        raise InvalidValueError(
            f"positions_eci and velocities_eci must have shape (..., 3), got {r.shape} and {v.shape}"
        )
    w = finite_float(rotation_rate, "rotation_rate")
    relative = np.stack(
        np.broadcast_arrays(v[..., 0] + w * r[..., 1], v[..., 1] - w * r[..., 0], v[..., 2]), axis=-1
    )
    return eci_to_ecef_array(relative, t, w)
