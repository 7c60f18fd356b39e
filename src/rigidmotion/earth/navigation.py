"""Navigation quantities of a vehicle flown in ECI over an Earth model.

These functions translate between what a 6-DoF body integrated in the ECI frame
carries (position, velocity, body-to-ECI attitude ``q``, body rates relative to inertial
space) and what flight engineers state and read (geodetic position, velocity relative
to the Earth in local NED axes, 3-2-1 Euler angles relative to NED, body rates relative
to the Earth). Frames are those of :mod:`rigidmotion.earth.frames`; ``earth`` is any
:class:`~rigidmotion.earth.models.EarthModel` (its rotation rate and local NED axes).

* Attitude relative to NED: ``q_body_to_ned = conj(q_ned_to_ecef) * q_eci_to_ecef * q``;
  Euler angles are the library's z-y-x (yaw, pitch, roll) of that rotation.
* Body rates: ``w_inertial = w_relative + R_body<-eci omega_earth`` with
  ``omega_earth = (0, 0, rotation_rate)`` (the same in ECI and ECEF). "Relative" means
  relative to the Earth-fixed (ECEF) frame; the NED axes of a *moving* vehicle turn
  further (the transport rate, about v/R), which is not included.

Examples
--------
>>> import math
>>> from rigidmotion.earth.models import WGS84_EARTH
>>> r, v = eci_state_from_geodetic(WGS84_EARTH, 0.0, 0.0, 0.0, 1000.0, Vector(0, 0, 0))
>>> round(v.y, 6)  # at rest on the Earth: carried east by its rotation
465.174006
>>> q = orientation_from_euler_ned(WGS84_EARTH, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
>>> w = inertial_body_rates(WGS84_EARTH, q, AngularVelocity(0, 0, 0))  # body x points north
>>> [round(c, 15) + 0.0 for c in w]
[7.292115e-05, 0.0, 0.0]
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from .._validation import finite_float
from ..quaternion import Quaternion, as_quaternion
from ..vector import AngularVelocity, Vector, as_vector
from .frames import (
    earth_relative_velocity,
    earth_relative_velocity_array,
    ecef_to_eci_quaternion,
    eci_to_ecef,
    eci_to_ecef_array,
    inertial_velocity,
    ned_to_ecef_matrix,
)

if TYPE_CHECKING:
    from .models import EarthModel

__all__ = [
    "body_to_ned_quaternion",
    "earth_relative_body_rates",
    "eci_state_from_geodetic",
    "euler_angles_ned",
    "inertial_body_rates",
    "ned_to_eci_quaternion",
    "orientation_from_euler_ned",
    "rhumb_line_offset",
    "velocity_ned",
    "velocity_ned_array",
]

_new = tuple.__new__


def ned_to_eci_quaternion(earth: EarthModel, t: float, position_eci: Vector) -> Quaternion:
    """The rotation from the local NED axes at ``position_eci`` (m) to ECI axes, at time ``t``.

    >>> from rigidmotion.earth.models import WGS84_EARTH
    >>> q = ned_to_eci_quaternion(WGS84_EARTH, 0.0, Vector(6378137.0, 0, 0))
    >>> [round(c, 15) + 0.0 for c in q.rotate(Vector(0, 0, 1))]  # down = -x
    [-1.0, 0.0, 0.0]
    """
    ecef_to_eci = ecef_to_eci_quaternion(t, earth.rotation_rate)
    position_ecef = eci_to_ecef(position_eci, t, earth.rotation_rate)
    return ecef_to_eci * earth.ned_to_ecef_at(position_ecef)


def velocity_ned(earth: EarthModel, t: float, position_eci: Vector, velocity_eci: Vector) -> Vector:
    """Velocity relative to the Earth in local NED axes (m/s), from an ECI state.

    The study's ``feVelocity`` (north, east, down).

    >>> from rigidmotion.earth.models import WGS84_EARTH
    >>> r, v = eci_state_from_geodetic(WGS84_EARTH, 5.0, 0.3, 1.2, 100.0, Vector(10.0, -20.0, 30.0))
    >>> [round(c, 9) for c in velocity_ned(WGS84_EARTH, 5.0, r, v)]
    [10.0, -20.0, 30.0]
    """
    w = earth.rotation_rate
    position_ecef = eci_to_ecef(position_eci, t, w)
    v_ecef = earth_relative_velocity(position_eci, velocity_eci, t, w)
    return earth.ned_to_ecef_at(position_ecef).rotate_inverse(v_ecef)


def velocity_ned_array(earth: EarthModel, t: Any, positions_eci: Any, velocities_eci: Any) -> np.ndarray:
    """Vectorized :func:`velocity_ned`: arrays ``(..., 3)``, ``t`` broadcasting with ``(...)``.

    >>> from rigidmotion.earth.models import WGS84_EARTH
    >>> r, v = eci_state_from_geodetic(WGS84_EARTH, 0.0, 0.0, 0.0, 0.0, Vector(1.0, 2.0, 3.0))
    >>> velocity_ned_array(WGS84_EARTH, [0.0], [r], [v]).round(12).tolist()
    [[1.0, 2.0, 3.0]]
    """
    w = earth.rotation_rate
    positions_ecef = eci_to_ecef_array(positions_eci, t, w)
    v_ecef = earth_relative_velocity_array(positions_eci, velocities_eci, t, w)
    ellipsoid = getattr(earth, "ellipsoid", None)
    if ellipsoid is None:  # a flat Earth: the same NED axes everywhere
        matrices = earth.ned_to_ecef(0.0, 0.0).to_matrix()
    else:
        latitude, longitude, _ = ellipsoid.to_geodetic_array(positions_ecef)
        matrices = ned_to_ecef_matrix(latitude, longitude)
    return np.einsum("...ji,...j->...i", matrices, v_ecef)


def eci_state_from_geodetic(
    earth: EarthModel,
    t: float,
    latitude: float,
    longitude: float,
    altitude: float,
    velocity_ned: Vector,
) -> tuple[Vector, Vector]:
    """ECI position and inertial velocity from a geodetic position and an NED velocity.

    ``velocity_ned`` is relative to the Earth, in local NED axes (m/s). Returns
    ``(position_eci, velocity_eci)`` in m and m/s at time ``t``.

    >>> from rigidmotion.earth.models import SPHERICAL_EARTH
    >>> eci_state_from_geodetic(SPHERICAL_EARTH, 0.0, 0.0, 0.0, 0.0, Vector(0, 5.0, 0))
    (Vector(6371007.1809, 0.0, 0.0), Vector(0.0, 5.0, 0.0))
    """
    w = earth.rotation_rate
    position_ecef = earth.position(latitude, longitude, altitude)
    v_ned = as_vector(velocity_ned, "velocity_ned")
    v_ecef = earth.ned_to_ecef(latitude, longitude).rotate(v_ned)
    q = ecef_to_eci_quaternion(t, w)
    return q.rotate(position_ecef), inertial_velocity(position_ecef, v_ecef, t, w)


def body_to_ned_quaternion(
    earth: EarthModel, t: float, position_eci: Vector, orientation: Quaternion
) -> Quaternion:
    """The body attitude relative to local NED, from a body-to-ECI ``orientation``.

    >>> from rigidmotion.earth.models import WGS84_EARTH
    >>> r = Vector(6378137.0, 0, 0)
    >>> q = ned_to_eci_quaternion(WGS84_EARTH, 0.0, r)
    >>> body_to_ned_quaternion(WGS84_EARTH, 0.0, r, q).angle()
    0.0
    """
    q = as_quaternion(orientation, "orientation")
    return ned_to_eci_quaternion(earth, t, position_eci).conjugate() * q


def euler_angles_ned(
    earth: EarthModel, t: float, position_eci: Vector, orientation: Quaternion
) -> tuple[float, float, float]:
    """``(roll, pitch, yaw)`` (rad) of the body relative to local NED (3-2-1, z-y-x).

    ``orientation`` maps body to ECI axes. Angle ranges and the gimbal-lock convention
    are those of :meth:`~rigidmotion.quaternion.Quaternion.to_euler`.

    >>> from rigidmotion.earth.models import WGS84_EARTH
    >>> q = orientation_from_euler_ned(WGS84_EARTH, 12.0, 0.5, -1.0, 0.1, 0.2, 0.3)
    >>> r = WGS84_EARTH.position(0.5, -1.0, 2000.0)
    >>> from rigidmotion.earth.frames import ecef_to_eci
    >>> [round(a, 12) for a in euler_angles_ned(WGS84_EARTH, 12.0, ecef_to_eci(r, 12.0), q)]
    [0.1, 0.2, 0.3]
    """
    return body_to_ned_quaternion(earth, t, position_eci, orientation).to_euler()


def orientation_from_euler_ned(
    earth: EarthModel,
    t: float,
    latitude: float,
    longitude: float,
    roll: float,
    pitch: float,
    yaw: float,
) -> Quaternion:
    """The body-to-ECI quaternion of NED Euler angles (rad) at a geodetic position and time.

    >>> from rigidmotion.earth.models import WGS84_EARTH
    >>> q = orientation_from_euler_ned(WGS84_EARTH, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    >>> [round(c, 15) + 0.0 for c in q.rotate(Vector(1, 0, 0))]  # body x = north = ECI z
    [0.0, 0.0, 1.0]
    """
    body_to_ned = Quaternion.from_euler(roll, pitch, yaw)
    ned_to_ecef = earth.ned_to_ecef(latitude, longitude)
    return ecef_to_eci_quaternion(t, earth.rotation_rate) * ned_to_ecef * body_to_ned


def _earth_rate_in_body(earth: EarthModel, orientation: Quaternion) -> Vector:
    q = as_quaternion(orientation, "orientation")
    w = finite_float(earth.rotation_rate, "rotation_rate")
    return q.rotate_inverse(_new(Vector, (0.0, 0.0, w)))


def inertial_body_rates(
    earth: EarthModel, orientation: Quaternion, rates_relative: Vector
) -> AngularVelocity:
    """Body rates relative to inertial space from rates relative to the Earth (rad/s, body axes).

    ``w_inertial = w_relative + R_body<-eci (0, 0, omega)``; ``orientation`` is
    body-to-ECI (body-to-ECEF gives the same result: the two differ by a turn about z).

    >>> import math
    >>> from rigidmotion.earth.models import NESC_WGS84_EARTH
    >>> q = orientation_from_euler_ned(NESC_WGS84_EARTH, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    >>> w = earth_relative_body_rates(NESC_WGS84_EARTH, q, AngularVelocity(0, 0, 0))
    >>> round(math.degrees(w.x), 12)  # check-case 1: zero inertial rate is -omega in roll
    -0.004178074132
    """
    rel = as_vector(rates_relative, "rates_relative")
    e = _earth_rate_in_body(earth, orientation)
    return _new(AngularVelocity, (rel[0] + e[0], rel[1] + e[1], rel[2] + e[2]))


def earth_relative_body_rates(
    earth: EarthModel, orientation: Quaternion, rates_inertial: Vector
) -> AngularVelocity:
    """Body rates relative to the Earth from inertial ones (the inverse of :func:`inertial_body_rates`).

    >>> from rigidmotion.earth.models import FLAT_EARTH
    >>> earth_relative_body_rates(FLAT_EARTH, Quaternion.identity(), AngularVelocity(1, 2, 3))
    AngularVelocity(1.0, 2.0, 3.0)
    """
    inertial = as_vector(rates_inertial, "rates_inertial")
    e = _earth_rate_in_body(earth, orientation)
    return _new(AngularVelocity, (inertial[0] - e[0], inertial[1] - e[1], inertial[2] - e[2]))


def rhumb_line_offset(latitude_deg: float, longitude_deg: float, latitude0_deg: float, longitude0_deg: float,
                      meridian_radius: float, normal_radius: float, course: float) -> float:  # fmt: skip
    """Distance (m) right of the line of constant true ``course`` (rad) through ``(latitude0_deg,
    longitude0_deg)``, of the point ``(latitude_deg, longitude_deg)`` (geodetic, deg), plain floats.

    North and east offsets from the reference point are ``dlat M`` and ``dlon N cos(lat_mid)``
    (``meridian_radius`` M and ``normal_radius`` N the radii of curvature there, m, with the
    reference altitude added if wanted; ``lat_mid`` the mean of the two latitudes; ``dlon``
    wrapped into [-180, 180) deg, so the line may cross the date line), and the distance is
    ``-sin(course) north + cos(course) east``. A rhumb line is straight in these
    coordinates to third order in its length: the lateral deviation of
    :class:`~rigidmotion.verify.autopilot.CourseLine` (its notes say why a rhumb line).

    >>> round(rhumb_line_offset(0.0, 0.001, 0.0, 0.0, 6335439.0, 6378137.0, 0.0), 6)  # east of a line north
    111.319491
    """
    d_lon = (longitude_deg - longitude0_deg + 180.0) % 360.0 - 180.0
    mid = math.radians(0.5 * (latitude_deg + latitude0_deg))
    north = math.radians(latitude_deg - latitude0_deg) * meridian_radius
    east = math.radians(d_lon) * normal_radius * math.cos(mid)
    return -math.sin(course) * north + math.cos(course) * east
