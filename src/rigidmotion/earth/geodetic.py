"""Geodetic latitude, longitude and altitude on an ellipsoid, to and from ECEF.

An :class:`Ellipsoid` (semi-major axis ``a``, flattening ``f``; ``f = 0`` is a sphere)
converts between Earth-centred Earth-fixed (ECEF) Cartesian coordinates and geodetic
coordinates: latitude (angle between the ellipsoid normal and the equatorial plane,
north positive), longitude (east positive, from the ECEF x axis, in (-pi, pi]) and
altitude (height along the normal above the ellipsoid). Angles are radians, lengths
metres. On a sphere the geodetic latitude is the geocentric one.

Forward (geodetic to ECEF), with ``N = a / sqrt(1 - e^2 sin^2(lat))`` the radius of
curvature in the prime vertical::

    x = (N + h) cos(lat) cos(lon)
    y = (N + h) cos(lat) sin(lon)
    z = (N (1 - e^2) + h) sin(lat)

(NIMA TR8350.2, eq. 4-14; IOGP Geomatics Guidance Note 7-2, method EPSG 9602.)

Inverse (ECEF to geodetic): the closed form of H. Vermeille, "Direct transformation
from geocentric coordinates to geodetic coordinates", *Journal of Geodesy* 76 (2002)
451-454, implemented here from the paper's formulas. With ``p = (x^2 + y^2)/a^2``,
``q = (1 - e^2) z^2/a^2`` and ``r = (p + q - e^4)/6``::

    s = e^4 p q / (4 r^3),  t = cbrt(1 + s + sqrt(s (2 + s))),  u = r (1 + t + 1/t)
    v = sqrt(u^2 + e^4 q),  w = e^2 (u + v - q) / (2 v),  k = sqrt(u + v + w^2) - w
    D = k sqrt(x^2 + y^2) / (k + e^2)
    lat = 2 atan(z / (D + sqrt(D^2 + z^2))),  h = (k + e^2 - 1) / k * sqrt(D^2 + z^2)

It needs no iteration; its round-trip error is a few ulps of ``max(|r|, a)`` (about
4 nm at the Earth's surface, 0.2 um at lunar distance). Points on the polar axis and
in the equatorial plane take their exact closed forms (``lat = +-pi/2``,
``h = |z| - b``; ``lat = 0``, ``h = sqrt(x^2 + y^2) - a``), to which the general
formulas reduce. It is defined where ``r > 0``, i.e. everywhere except within about
``a e^2`` (43 km for the Earth) of the centre, where a
:class:`~rigidmotion.errors.InvalidValueError` is raised.

Scalar methods take and return :class:`~rigidmotion.vector.Vector` and
:class:`Geodetic`; the ``*_array`` methods take NumPy arrays (positions of shape
``(..., 3)``) and broadcast.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from .._validation import finite_array, finite_float, positive_float
from ..errors import InvalidValueError
from ..vector import Vector, as_vector
from .constants import WGS84_FLATTENING, WGS84_SEMI_MAJOR_AXIS

__all__ = [
    "WGS84_ELLIPSOID", "Ellipsoid", "Geodetic", "ecef_to_geodetic", "geodetic_to_ecef", "latitude_altitude",
    "vermeille",
]  # fmt: skip

_new = tuple.__new__
_sqrt = math.sqrt
_sin = math.sin
_cos = math.cos
_atan2 = math.atan2
_cbrt = math.cbrt
_HALF_PI = 0.5 * math.pi


class Geodetic(NamedTuple):
    """Geodetic coordinates: latitude and longitude in radians, altitude in metres."""

    latitude: float
    """Geodetic latitude, rad, north positive, in [-pi/2, pi/2]."""
    longitude: float
    """Longitude, rad, east positive, in (-pi, pi]."""
    altitude: float
    """Height above the ellipsoid along its normal, m."""


def vermeille(rho2: Any, z: Any, a: float, e2: float, sqrt: Any, cbrt: Any, atan2: Any) -> tuple[Any, Any]:
    """(latitude, altitude) from ``rho^2 = x^2 + y^2`` and ``z`` (floats or arrays).

    The one implementation of Vermeille's formulas, for both the scalar (``math``)
    and the array (``numpy``) paths. The caller has checked ``r > 0``.
    """
    e4 = e2 * e2
    p = rho2 / (a * a)
    q = (1.0 - e2) * z * z / (a * a)
    r = (p + q - e4) / 6.0
    s = e4 * p * q / (4.0 * r * r * r)
    t = cbrt(1.0 + s + sqrt(s * (2.0 + s)))
    u = r * (1.0 + t + 1.0 / t)
    v = sqrt(u * u + e4 * q)
    w = e2 * (u + v - q) / (2.0 * v)
    k = sqrt(u + v + w * w) - w
    d = k * sqrt(rho2) / (k + e2)
    dz = sqrt(d * d + z * z)
    latitude = 2.0 * atan2(z, d + dz)
    altitude = (k + e2 - 1.0) / k * dz
    return latitude, altitude


def latitude_altitude(x: float, y: float, z: float, a: float, e2: float, b: float) -> tuple[float, float]:
    """(geodetic latitude, altitude) of the ECEF point ``(x, y, z)`` (m) on the ellipsoid ``a``,
    ``e2``, ``b`` (semi-major axis, eccentricity squared, semi-minor axis), plain floats.

    :meth:`Ellipsoid.to_geodetic`'s formula, one definition for the Python path and compiled
    code: the sphere (``e2 = 0``: ``atan2(z, rho)``, ``|r| - a``), the polar axis and the
    equatorial plane in their exact closed forms, else :func:`vermeille`. Within ``a e^2``
    of the centre, where the closed form is not defined (module notes), the result is
    ``(nan, nan)`` (:class:`Ellipsoid` raises there; a compiled model reports a fault).
    The longitude is ``atan2(y, x)``. Angles in rad, lengths in m.

    >>> latitude_altitude(6378237.0, 0.0, 0.0, 6378137.0, 0.0066943799901413165, 6356752.314245179)
    (0.0, 100.0)
    """
    rho2 = x * x + y * y
    if e2 == 0.0:  # a sphere
        return _atan2(z, _sqrt(rho2)), math.hypot(x, y, z) - a
    if rho2 == 0.0 and z != 0.0:  # on the polar axis: exact
        return math.copysign(_HALF_PI, z), abs(z) - b
    if z == 0.0 and rho2 > (a * e2) ** 2:  # in the equatorial plane: exact
        return 0.0, _sqrt(rho2) - a
    if rho2 + (1.0 - e2) * z * z <= (a * e2) ** 2:
        return math.nan, math.nan
    return vermeille(rho2, z, a, e2, _sqrt, _cbrt, _atan2)


@dataclass(frozen=True)
class Ellipsoid:
    """An ellipsoid of revolution about the z axis (``flattening = 0``: a sphere).

    Parameters
    ----------
    semi_major_axis : float
        Equatorial radius ``a``, m.
    flattening : float
        ``f = (a - b) / a``, in [0, 1).

    Examples
    --------
    >>> e = Ellipsoid(6378137.0, 1 / 298.257223563)
    >>> round(e.semi_minor_axis, 4)
    6356752.3142
    >>> e.to_ecef(0.0, 0.0, 100.0)
    Vector(6378237.0, 0.0, 0.0)
    >>> e.to_geodetic(Vector(0.0, 0.0, 6356852.314245179))
    Geodetic(latitude=1.5707963267948966, longitude=0.0, altitude=100.0)
    """

    semi_major_axis: float
    flattening: float = 0.0
    eccentricity_squared: float = field(init=False, repr=False, compare=False)
    semi_minor_axis: float = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        a = positive_float(self.semi_major_axis, "semi_major_axis")
        f = finite_float(self.flattening, "flattening")
        if not 0.0 <= f < 1.0:
            raise InvalidValueError(f"flattening must be in [0, 1), got {f!r}")
        object.__setattr__(self, "semi_major_axis", a)
        object.__setattr__(self, "flattening", f)
        object.__setattr__(self, "eccentricity_squared", f * (2.0 - f))
        object.__setattr__(self, "semi_minor_axis", a * (1.0 - f))

    # ------------------------------------------------------------------ scalar
    def to_ecef(self, latitude: float, longitude: float, altitude: float) -> Vector:
        """ECEF position (m) of geodetic ``latitude``, ``longitude`` (rad), ``altitude`` (m)."""
        lat = _latitude(finite_float(latitude, "latitude"))
        lon = finite_float(longitude, "longitude")
        h = finite_float(altitude, "altitude")
        a, e2 = self.semi_major_axis, self.eccentricity_squared
        s, c = _sin(lat), _cos(lat)
        n = a / _sqrt(1.0 - e2 * s * s)
        horizontal = (n + h) * c
        return _new(Vector, (horizontal * _cos(lon), horizontal * _sin(lon), (n * (1.0 - e2) + h) * s))

    def to_geodetic(self, position: Vector) -> Geodetic:
        """Geodetic coordinates of an ECEF ``position`` (m)."""
        x, y, z = position if type(position) is Vector else as_vector(position, "position")
        latitude, altitude = self._latitude_altitude(x, y, z)
        return Geodetic(latitude, _atan2(y, x), altitude)

    def altitude(self, position: Vector) -> float:
        """Height (m) of an ECEF ``position`` above the ellipsoid.

        Fast enough to be an :class:`~rigidmotion.environment.Environment` altitude
        function; the result is the same in ECI, since it does not depend on longitude.
        """
        x, y, z = position if type(position) is Vector else as_vector(position, "position")
        return self._latitude_altitude(x, y, z)[1]

    __call__ = altitude

    def _latitude_altitude(self, x: float, y: float, z: float) -> tuple[float, float]:
        a, e2 = self.semi_major_axis, self.eccentricity_squared
        latitude, altitude = latitude_altitude(x, y, z, a, e2, self.semi_minor_axis)
        if altitude != altitude:  # NaN: the inputs are finite, so the point is too near the centre
            raise InvalidValueError(
                f"position ({x!r}, {y!r}, {z!r}) m is within a e^2 = {a * e2:.6g} m of the centre of "
                f"{self!r}, where the closed-form geodetic conversion is not defined"
            )
        return latitude, altitude

    # ------------------------------------------------------------------ arrays
    def to_ecef_array(self, latitude: Any, longitude: Any, altitude: Any) -> np.ndarray:
        """ECEF positions, shape ``broadcast_shape + (3,)``, from geodetic arrays (rad, m).

        >>> WGS84_ELLIPSOID.to_ecef_array([0.0, 0.0], [0.0, math.pi / 2], 0.0).round(6).tolist()
        [[6378137.0, 0.0, 0.0], [0.0, 6378137.0, 0.0]]
        """
        lat = finite_array(latitude, "latitude")
        lon = finite_array(longitude, "longitude")
        h = finite_array(altitude, "altitude")
        if np.any(np.abs(lat) > _HALF_PI):
            raise InvalidValueError(
                f"latitude must be in [-pi/2, pi/2] rad, got {lat[np.abs(lat) > _HALF_PI]}"
            )
        a, e2 = self.semi_major_axis, self.eccentricity_squared
        s, c = np.sin(lat), np.cos(lat)
        n = a / np.sqrt(1.0 - e2 * s * s)
        horizontal = (n + h) * c
        x, y, z = np.broadcast_arrays(
            horizontal * np.cos(lon), horizontal * np.sin(lon), (n * (1.0 - e2) + h) * s
        )
        return np.stack((x, y, z), axis=-1)

    def to_geodetic_array(self, positions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(latitude, longitude, altitude)`` arrays (rad, rad, m) of ECEF positions ``(..., 3)``.

        >>> lat, lon, h = WGS84_ELLIPSOID.to_geodetic_array([[6378237.0, 0.0, 0.0]])
        >>> lat.tolist(), lon.tolist(), h.tolist()
        ([0.0], [0.0], [100.0])
        """
        r = finite_array(positions, "positions")
        if r.ndim == 0 or r.shape[-1] != 3:
            raise InvalidValueError(f"positions must have shape (..., 3), got shape {r.shape}")
        x, y, z = r[..., 0], r[..., 1], r[..., 2]
        rho2 = x * x + y * y
        longitude = np.arctan2(y, x)
        if self.flattening == 0.0:
            return np.arctan2(z, np.sqrt(rho2)), longitude, np.sqrt(rho2 + z * z) - self.semi_major_axis
        a, e2 = self.semi_major_axis, self.eccentricity_squared
        inside = rho2 + (1.0 - e2) * z * z <= (a * e2) ** 2
        if np.any(inside):
            first = tuple(int(i) for i in np.argwhere(inside)[0])
            raise InvalidValueError(
                f"positions{list(first)} = {r[first].tolist()} m is within a e^2 = {a * e2:.6g} m of the "
                f"centre of {self!r}, where the closed-form geodetic conversion is not defined"
            )
        latitude, altitude = vermeille(rho2, z, a, e2, np.sqrt, np.cbrt, np.arctan2)
        # The polar axis and the equatorial plane exactly, as in the scalar path.
        polar = rho2 == 0.0
        equatorial = z == 0.0
        latitude = np.where(polar, np.copysign(_HALF_PI, z), np.where(equatorial, 0.0, latitude))
        altitude = np.where(
            polar, np.abs(z) - self.semi_minor_axis, np.where(equatorial, np.sqrt(rho2) - a, altitude)
        )
        return latitude, longitude, altitude


def _latitude(lat: float) -> float:
    if not -_HALF_PI <= lat <= _HALF_PI:
        raise InvalidValueError(f"latitude must be in [-pi/2, pi/2] rad, got {lat!r}")
    return lat


WGS84_ELLIPSOID = Ellipsoid(WGS84_SEMI_MAJOR_AXIS, WGS84_FLATTENING)
"""The WGS-84 ellipsoid (NIMA TR8350.2 Table 3.1)."""


def geodetic_to_ecef(
    latitude: float, longitude: float, altitude: float, ellipsoid: Ellipsoid = WGS84_ELLIPSOID
) -> Vector:
    """ECEF position (m) of a geodetic position (rad, rad, m); WGS-84 by default.

    >>> geodetic_to_ecef(0.0, math.pi / 2, 0.0)
    Vector(3.905482530786651e-10, 6378137.0, 0.0)
    """
    return ellipsoid.to_ecef(latitude, longitude, altitude)


def ecef_to_geodetic(position: Vector, ellipsoid: Ellipsoid = WGS84_ELLIPSOID) -> Geodetic:
    """Geodetic coordinates (rad, rad, m) of an ECEF position (m); WGS-84 by default.

    >>> ecef_to_geodetic(Vector(6378137.0, 0.0, 0.0))
    Geodetic(latitude=0.0, longitude=0.0, altitude=0.0)
    """
    return ellipsoid.to_geodetic(position)
