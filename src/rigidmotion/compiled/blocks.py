"""Compiled building blocks of force models: gravity, atmosphere, drag, damping, thrust, wind.

Every block is a jitted scalar function, callable from other jitted code (your own
model) and from Python. Aerodynamic formulas are those of
:mod:`rigidmotion.forcemodels.formulas` and gravity those of
:mod:`rigidmotion.environment.gravity` (jitted from their source).

Tables (``keys``, ``values``) are 1-D float64 arrays with strictly increasing keys,
interpolated linearly and held at the ends (:func:`rigidmotion.forcemodels.formulas.lookup`).

Examples
--------
>>> round(gravity_point_mass(3.986004418e14, 6378137.0, 0.0, 0.0)[0], 6)
-9.798285
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..environment.gravity import j2_acceleration, point_mass_acceleration
from ..forcemodels.formulas import damping_moment, drag_force, impulse_and_thrust, lookup
from ._jit import njit

__all__ = [
    "atmosphere_table",
    "damping_moments",
    "drag_table",
    "gravity_j2",
    "gravity_point_mass",
    "thrust_and_mass",
    "wind_profile",
]


@njit
def gravity_point_mass(mu: float, x: float, y: float, z: float) -> tuple[float, float, float]:
    """``g = -mu r / |r|^3`` (global frame, origin at the attracting centre).

    :func:`rigidmotion.environment.gravity.point_mass_acceleration`, jitted.
    """
    return point_mass_acceleration(mu, x, y, z)


@njit
def gravity_j2(
    mu: float, radius: float, j2: float, x: float, y: float, z: float
) -> tuple[float, float, float]:
    """Point mass plus the J2 zonal term: :func:`rigidmotion.environment.gravity.j2_acceleration`."""
    return j2_acceleration(mu, radius, j2, x, y, z)


@njit
def drag_table(rho: float, sound: float, ux: float, uy: float, uz: float, area: float,
               mach_keys: Any, cd_values: Any) -> tuple[float, float, float]:  # fmt: skip
    """Drag with a Mach-tabulated coefficient: ``Cd = lookup(mach_keys, cd_values, |u| / a)``."""
    mach = math.sqrt(ux * ux + uy * uy + uz * uz) / sound
    return drag_force(rho, ux, uy, uz, lookup(mach_keys, cd_values, mach) * area)


@njit
def damping_moments(rho: float, speed: float, area: float, length: float, clp: float, cmq: float,
                    cnr: float, p: float, q: float, r: float) -> tuple[float, float, float]:  # fmt: skip
    """Roll, pitch and yaw damping moments (body axes) from the derivatives Clp, Cmq, Cnr."""
    return (
        damping_moment(rho, speed, area, length, clp, p),
        damping_moment(rho, speed, area, length, cmq, q),
        damping_moment(rho, speed, area, length, cnr, r),
    )


@njit
def thrust_and_mass(times: Any, thrusts: Any, cumulative: Any, tau: float, mass_full: float,
                    propellant: float) -> tuple[float, float]:  # fmt: skip
    """``(T, m)``: thrust ``tau`` after ignition and the mass, depleted in proportion to the impulse.

    ``m = mass_full - propellant * I(tau) / I_total`` (the propellant burns at a rate
    proportional to the thrust, a constant effective exhaust velocity).
    """
    impulse, thrust = impulse_and_thrust(times, thrusts, cumulative, tau)
    total = cumulative[cumulative.shape[0] - 1]
    return thrust, mass_full - propellant * impulse / total


@njit
def wind_profile(altitudes: Any, east: Any, north: Any, z: float) -> tuple[float, float, float]:
    """Horizontal wind (east, north, 0), m/s, interpolated in altitude ``z``."""
    return lookup(altitudes, east, z), lookup(altitudes, north, z), 0.0


def atmosphere_table(z_max: float = 84000.0, dz: float = 100.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """USSA76 sampled every ``dz`` metres up to ``z_max``: ``(z, density, speed_of_sound)``.

    The geometric altitudes of the layer bases are added to the grid, so that no
    interval straddles a kink of the profile. Linear interpolation of this table is
    the compiled atmosphere; with ``dz = 100`` m its density error is below 5e-5
    relative (the curvature of an exponential of scale height >= 5.5 km over one
    interval, ``(dz / H)^2 / 8``).

    >>> z, rho, a = atmosphere_table(1000.0, 500.0)
    >>> round(float(rho[0]), 4), round(float(a[0]), 2)
    (1.225, 340.29)
    """
    from ..environment import StandardAtmosphere1976
    from ..environment.ussa76 import _H_BASE, geometric_altitude

    grid = np.arange(0.0, z_max + 0.5 * dz, dz)
    bases = [float(geometric_altitude(h)) for h in _H_BASE if 0.0 < geometric_altitude(h) < grid[-1]]
    z = np.unique(np.concatenate((grid, bases)))
    props = StandardAtmosphere1976().properties(z)
    return z, np.asarray(props.density, dtype=np.float64), np.asarray(props.speed_of_sound, dtype=np.float64)
