"""Earth constants and exact English-unit factors.

Everything is SI (m, kg, s, rad). English quantities are converted with the named
factors below: ``30000 * FT`` is 30,000 ft in metres, ``x_m / FT`` is back in feet.

Sources
-------
* **WGS-84**: NIMA TR8350.2, *Department of Defense World Geodetic System 1984, Its
  Definition and Relationships with Local Geodetic Systems*, 3rd edition, amendment 1
  (2000). Defining parameters (Table 3.1): a = 6 378 137.0 m, 1/f = 298.257223563,
  GM = 3 986 004.418e8 m^3/s^2, omega = 7 292 115.0e-11 rad/s. Derived (Table 3.3):
  b = 6 356 752.3142 m, e^2 = 6.69437999014e-3, radius of the sphere of equal area
  R2 = 6 371 007.1809 m. GM, a and J2 are those of
  :mod:`rigidmotion.environment.gravity` (one source of truth); J2 there is the
  EGM96 value -sqrt(5) C20 = 1.08262982131e-3 (TR8350.2 Table 5.3).
* **NASA check-cases**: NASA/TM-2015-218675, *Check-Cases for Verification of
  6-Degree-of-Freedom Flight Vehicle Simulations* (NESC-RP-12-00770, 2015), Vol. II,
  Table 73 "Atmospheric check-cases": the same a, 1/f, GM and omega as WGS-84, but
  J2 = 0.00108262982 (truncated; :data:`NESC_J2`). The spherical Earth of
  check-cases 4 and 5 has R = 20,902,254.5305 ft (:data:`NESC_SPHERE_RADIUS`): the WGS-84
  equal-area radius R2 = 6 371 007.1809 m of Table 73, and where every published
  simulator starts (20,932,254.5305 ft from the centre at 30,000 ft). The workbook's
  20,902,255.199 ft is the same metric radius converted with 3.28084 ft/m instead of
  the exact 0.3048 m/ft (see ``docs/earth.md``).
* **Units**: the international foot is exactly 0.3048 m (1959 agreement; NIST SP 811,
  Appendix B). The slug is 1 lbf s^2/ft = 0.45359237 kg x 9.80665 / 0.3048
  = 14.593902937... kg; :data:`SLUG` is 14.59390294 kg, the factor given with the
  check-case reference data (``reference/nesc/README.md``); it differs from the
  definition by 2e-10 relative.

Examples
--------
>>> round(30000 * FT, 3)
9144.0
>>> SLUG_FT2 == SLUG * FT * FT
True
>>> round(1.0 / WGS84_FLATTENING, 9)
298.257223563
"""

from __future__ import annotations

import math

from ..environment.gravity import STANDARD_GRAVITY, WGS84_GM, WGS84_J2, WGS84_SEMI_MAJOR_AXIS

__all__ = [
    "DEG",
    "FT",
    "LBF",
    "NESC_J2",
    "NESC_SPHERE_RADIUS",
    "SLUG",
    "SLUG_FT2",
    "STANDARD_GRAVITY",
    "WGS84_AUTHALIC_RADIUS",
    "WGS84_ECCENTRICITY_SQUARED",
    "WGS84_FLATTENING",
    "WGS84_GM",
    "WGS84_INVERSE_FLATTENING",
    "WGS84_J2",
    "WGS84_ROTATION_RATE",
    "WGS84_SEMI_MAJOR_AXIS",
    "WGS84_SEMI_MINOR_AXIS",
]

# ---------------------------------------------------------------- units
FT = 0.3048
"""Metres per international foot (exact)."""
SLUG = 14.59390294
"""Kilograms per slug, 14.59390294 (see the module notes)."""
SLUG_FT2 = SLUG * FT * FT
"""kg m^2 per slug ft^2 (moment of inertia)."""
LBF = 0.45359237 * STANDARD_GRAVITY
"""Newtons per pound-force (exact: avoirdupois pound x standard gravity)."""
DEG = math.pi / 180.0
"""Radians per degree."""

# ---------------------------------------------------------------- WGS-84 (NIMA TR8350.2)
WGS84_INVERSE_FLATTENING = 298.257223563
WGS84_FLATTENING = 1.0 / WGS84_INVERSE_FLATTENING
WGS84_ROTATION_RATE = 7.292115e-5
"""Earth rotation rate, rad/s (about the ECEF/ECI z axis)."""
WGS84_SEMI_MINOR_AXIS = WGS84_SEMI_MAJOR_AXIS * (1.0 - WGS84_FLATTENING)
WGS84_ECCENTRICITY_SQUARED = WGS84_FLATTENING * (2.0 - WGS84_FLATTENING)
WGS84_AUTHALIC_RADIUS = 6371007.1809
"""Radius of the sphere with the WGS-84 ellipsoid's surface area (R2, TR8350.2 Table 3.3), m."""

# ---------------------------------------------------------------- NASA check-cases
NESC_J2 = 0.00108262982
"""J2 of the check-cases' WGS-84 Earth (NASA/TM-2015-218675 Vol. II, Table 73)."""
NESC_SPHERE_RADIUS = 20902254.5305 * FT
"""Radius of the check-cases' spherical Earth (cases 4 and 5), 20,902,254.5305 ft = 6,371,007.1809 m."""
