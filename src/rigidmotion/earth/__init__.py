"""Earth models, navigation frames and the NASA check-case reference data.

* :mod:`~rigidmotion.earth.constants` -- WGS-84 and check-case constants, exact
  English-unit factors (``FT``, ``SLUG``, ``SLUG_FT2``, ``LBF``);
* :mod:`~rigidmotion.earth.geodetic` -- :class:`Ellipsoid`, geodetic <-> ECEF;
* :mod:`~rigidmotion.earth.models` -- :class:`FlatEarth`, :class:`SphericalEarth`,
  :class:`EllipsoidalEarth` and ready-made instances (``WGS84_EARTH``, ``NESC_*``);
* :mod:`~rigidmotion.earth.frames` -- ECI <-> ECEF, local NED axes, Earth-relative
  velocity;
* :mod:`~rigidmotion.earth.navigation` -- NED velocity, Euler angles relative to NED,
  inertial and Earth-relative body rates, initial ECI states from geodetic ones;
* :mod:`~rigidmotion.earth.nesc_reference` -- the shipped reference tables of NASA
  check-cases 1-11 and 13.1-13.4.

See ``docs/earth.md``.

>>> from rigidmotion.earth import WGS84_EARTH
>>> g = WGS84_EARTH.geodetic(WGS84_EARTH.position(0.5, 1.0, 250.0))
>>> round(g.latitude, 12), round(g.longitude, 12), round(g.altitude, 6)
(0.5, 1.0, 250.0)
"""

from __future__ import annotations

from .._lazy import lazy_exports

#: Where each public name lives, imported on first access (see :mod:`rigidmotion._lazy`).
_EXPORTS = {
    ".constants": (
        "DEG", "FT", "LBF", "NESC_J2", "NESC_SPHERE_RADIUS", "SLUG", "SLUG_FT2", "WGS84_AUTHALIC_RADIUS",
        "WGS84_ECCENTRICITY_SQUARED", "WGS84_FLATTENING", "WGS84_INVERSE_FLATTENING", "WGS84_ROTATION_RATE",
        "WGS84_SEMI_MINOR_AXIS",
    ),
    ".frames": (
        "earth_relative_velocity", "earth_relative_velocity_array", "ecef_to_eci", "ecef_to_eci_array",
        "ecef_to_eci_quaternion", "eci_to_ecef", "eci_to_ecef_array", "inertial_velocity",
        "ned_to_ecef_matrix", "ned_to_ecef_quaternion",
    ),
    ".geodetic": ("WGS84_ELLIPSOID", "Ellipsoid", "Geodetic", "ecef_to_geodetic", "geodetic_to_ecef"),
    ".models": (
        "FLAT_EARTH", "NESC_ROTATING_SPHERICAL_EARTH", "NESC_SPHERICAL_EARTH", "NESC_WGS84_EARTH",
        "ROTATING_SPHERICAL_EARTH", "SPHERICAL_EARTH", "WGS84_EARTH", "EarthModel", "EllipsoidalEarth",
        "FlatEarth", "SphericalEarth",
    ),
    ".navigation": (
        "body_to_ned_quaternion", "earth_relative_body_rates", "eci_state_from_geodetic", "euler_angles_ned",
        "inertial_body_rates", "ned_to_eci_quaternion", "orientation_from_euler_ned", "velocity_ned",
        "velocity_ned_array",
    ),
    ".nesc_reference": (
        "NescReferenceTable", "ReferenceValue", "has_nesc_reference", "load_nesc_reference",
        "nesc_case_label", "nesc_file_label", "nesc_reference_cases",
    ),
}  # fmt: skip
#: Its modules, read as attributes on first access.
_SUBMODULES = (
    "constants", "frames", "geodetic", "models", "navigation", "nesc_reference",
)  # fmt: skip

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, _SUBMODULES)
__all__ = [
    "DEG",
    "FLAT_EARTH",
    "FT",
    "LBF",
    "NESC_J2",
    "NESC_ROTATING_SPHERICAL_EARTH",
    "NESC_SPHERE_RADIUS",
    "NESC_SPHERICAL_EARTH",
    "NESC_WGS84_EARTH",
    "ROTATING_SPHERICAL_EARTH",
    "SLUG",
    "SLUG_FT2",
    "SPHERICAL_EARTH",
    "WGS84_AUTHALIC_RADIUS",
    "WGS84_EARTH",
    "WGS84_ECCENTRICITY_SQUARED",
    "WGS84_ELLIPSOID",
    "WGS84_FLATTENING",
    "WGS84_INVERSE_FLATTENING",
    "WGS84_ROTATION_RATE",
    "WGS84_SEMI_MINOR_AXIS",
    "EarthModel",
    "Ellipsoid",
    "EllipsoidalEarth",
    "FlatEarth",
    "Geodetic",
    "NescReferenceTable",
    "ReferenceValue",
    "SphericalEarth",
    "body_to_ned_quaternion",
    "earth_relative_body_rates",
    "earth_relative_velocity",
    "earth_relative_velocity_array",
    "ecef_to_eci",
    "ecef_to_eci_array",
    "ecef_to_eci_quaternion",
    "ecef_to_geodetic",
    "eci_state_from_geodetic",
    "eci_to_ecef",
    "eci_to_ecef_array",
    "euler_angles_ned",
    "geodetic_to_ecef",
    "has_nesc_reference",
    "inertial_body_rates",
    "inertial_velocity",
    "load_nesc_reference",
    "ned_to_ecef_matrix",
    "ned_to_ecef_quaternion",
    "ned_to_eci_quaternion",
    "nesc_case_label",
    "nesc_file_label",
    "nesc_reference_cases",
    "orientation_from_euler_ned",
    "velocity_ned",
    "velocity_ned_array",
]
