"""The formulas of the force models, in plain floats (one definition each).

Every function takes and returns Python floats or tuples of floats: no objects, no
NumPy, no branches on types. The force-model classes call these and nothing else
computes the same quantity, so a compiled engine can ``numba.njit`` the very same
functions. Frames are those of the caller (body axes for a 6-DoF body, the global
frame for a point mass); units are SI.

Examples
--------
>>> drag_force(1.2, -100.0, 0.0, 0.0, 0.5)   # 1/2 rho |u| u Cd S with Cd S = 0.5 m^2
(-3000.0, 0.0, 0.0)
>>> round(damping_moment(1.2, 100.0, 0.01, 0.1, -20.0, 2.0), 12)  # rho V S l^2 C w / 4
-0.12
"""

from __future__ import annotations

import math
from bisect import bisect_right

# The parallel-axis theorem is defined beside the inertia tensor, which uses it too (and which
# this package's modules import); its names are the force models' as well.
from ..parallel_axis import parallel_axis, parallel_axis_rate  # noqa: F401

__all__ = [
    "air_data",
    "arm_moment",
    "axis_damping",
    "damping_moment",
    "drag_force",
    "impulse_and_thrust",
    "lookup",
    "normal_force",
    "parachute_drag_area",
    "thrust_along_velocity",
]

_sqrt = math.sqrt


def drag_force(rho: float, ux: float, uy: float, uz: float, cd_area: float) -> tuple[float, float, float]:
    """Drag along the air velocity ``u`` (air relative to the body): ``1/2 rho |u| u Cd S``.

    Its magnitude is ``q Cd S`` with ``q = rho |u|^2 / 2``; it points along ``u``
    (backwards along the flight path in still air). ``cd_area`` is ``Cd S`` (m^2).
    """
    k = 0.5 * rho * cd_area * _sqrt(ux * ux + uy * uy + uz * uz)
    return k * ux, k * uy, k * uz


def normal_force(
    rho: float, ux: float, uy: float, uz: float, ax: float, ay: float, az: float, cn_area: float
) -> tuple[float, float, float]:
    """Normal force of a slender body with ``dCN/dalpha`` times ``S`` = ``cn_area`` (m^2).

    ``a`` is the unit axial (forward) direction. With the cross-flow
    ``u_n = u - (u.a) a`` the force is ``1/2 rho |u| u_n CNa S``: magnitude
    ``q S CNa sin(alpha_t)`` along the cross-flow, where ``alpha_t`` is the total
    angle of attack (linear in ``sin(alpha_t)``, exact for small angles).
    """
    axial = ux * ax + uy * ay + uz * az
    nx, ny, nz = ux - axial * ax, uy - axial * ay, uz - axial * az
    k = 0.5 * rho * cn_area * _sqrt(ux * ux + uy * uy + uz * uz)
    return k * nx, k * ny, k * nz


def damping_moment(
    rho: float, speed: float, area: float, length: float, coefficient: float, rate: float
) -> float:
    """One axis of an aerodynamic damping moment, ``q S l C (w l / 2V) = rho V S l^2 C w / 4``.

    ``rate`` is the body rate about the axis (rad/s), ``coefficient`` the damping
    derivative (Clp, Cmq or Cnr per radian of ``w l / 2V``; negative damps),
    ``length`` the reference length ``l`` (m) and ``area`` ``S`` (m^2). The product
    form has no ``1/V``, so it is 0 (not NaN) at zero airspeed.
    """
    return 0.25 * rho * speed * area * length * length * coefficient * rate


def arm_moment(
    rx: float, ry: float, rz: float, fx: float, fy: float, fz: float
) -> tuple[float, float, float]:
    """The moment ``r x F`` of a force ``F`` applied at arm ``r`` from the reference point."""
    return ry * fz - rz * fy, rz * fx - rx * fz, rx * fy - ry * fx


def _segment(keys: list[float], x: float) -> int:
    """Index ``i`` of the segment ``keys[i] <= x < keys[i + 1]`` (``bisect_right - 1``).

    Kept separate so that the compiled engine can substitute ``numpy.searchsorted``
    (same result) for ``bisect``, which numba cannot compile.
    """
    return bisect_right(keys, x) - 1


def lookup(keys: list[float], values: list[float], x: float) -> float:
    """Linear interpolation in a table with strictly increasing ``keys``, held at the ends.

    A NaN ``x`` gives NaN (it is neither below, above nor inside the keys: ``bisect`` and
    ``searchsorted`` would put it past the last segment, which compiled code would read
    out of bounds), so a non-finite state reaches the caller's finiteness check."""
    if x <= keys[0]:
        return values[0]
    if x >= keys[-1]:
        return values[-1]
    if x != x:
        return x
    i = _segment(keys, x)
    k0 = keys[i]
    return values[i] + (x - k0) / (keys[i + 1] - k0) * (values[i + 1] - values[i])


def impulse_and_thrust(
    times: list[float], thrusts: list[float], cumulative: list[float], tau: float
) -> tuple[float, float]:
    """``(I(tau), T(tau))`` of a piecewise-linear thrust curve, ``tau`` after ignition.

    ``T`` is linear between the samples ``(times[k], thrusts[k])`` and 0 outside them.
    ``I`` is the impulse since the first sample, exact for that curve:
    ``cumulative[k]`` is the impulse up to ``times[k]`` (trapezoids), and inside
    segment ``k`` it adds ``(tau - t_k) (T_k + T(tau)) / 2``.
    """
    if tau < times[0]:
        return 0.0, 0.0
    if tau >= times[-1]:
        return cumulative[-1], (thrusts[-1] if tau == times[-1] else 0.0)
    if tau != tau:  # NaN: see lookup
        return tau, tau
    i = _segment(times, tau)
    t0 = times[i]
    thrust = thrusts[i] + (tau - t0) / (times[i + 1] - t0) * (thrusts[i + 1] - thrusts[i])
    return cumulative[i] + 0.5 * (tau - t0) * (thrusts[i] + thrust), thrust


def air_data(ux: float, uy: float, uz: float, rho: float, sound: float) -> tuple[float, ...]:
    """``(ux, uy, uz, V, rho, M)``: the air velocity ``u`` relative to the body, its speed
    ``V = |u|``, the density and the Mach number ``V / sound`` (the force models' air data)."""
    speed = _sqrt(ux * ux + uy * uy + uz * uz)
    return ux, uy, uz, speed, rho, speed / sound


def axis_damping(
    rho: float, speed: float, area: float, length: float, coefficient: float,
    ax: float, ay: float, az: float, wx: float, wy: float, wz: float,
) -> tuple[float, float, float]:  # fmt: skip
    """The damping moment about the unit body axis ``a``: :func:`damping_moment` of ``w.a``, times ``a``."""
    m = damping_moment(rho, speed, area, length, coefficient, wx * ax + wy * ay + wz * az)
    return m * ax, m * ay, m * az


def thrust_along_velocity(
    thrust: float, vx: float, vy: float, vz: float, dx: float, dy: float, dz: float
) -> tuple[float, float, float]:
    """Thrust on a point mass: along the velocity ``v``, or along ``d`` while ``v = 0``."""
    speed = _sqrt(vx * vx + vy * vy + vz * vz)
    if speed == 0.0:
        return thrust * dx, thrust * dy, thrust * dz
    k = thrust / speed
    return k * vx, k * vy, k * vz


def parachute_drag_area(cd_area: float, elapsed: float, inflation_time: float, exponent: float) -> float:
    """Drag area ``Cd S`` (m^2) of a parachute ``elapsed`` seconds after its deployment.

    Zero before deployment; during inflation the power law
    ``Cd S (elapsed / inflation_time) ** exponent`` (the family of inflation curves of
    the Pflanz method, Knacke, *Parachute Recovery Systems Design Manual*, 1992,
    ch. 6); ``exponent = 2`` is a canopy whose projected diameter grows linearly with
    time. The full ``cd_area`` from ``elapsed >= inflation_time`` (at once when
    ``inflation_time`` is 0). The law is continuous, so the drag has no jump for the
    integrator to resolve except at an instantaneous opening.

    >>> parachute_drag_area(2.0, 0.5, 1.0, 2.0), parachute_drag_area(2.0, 3.0, 1.0, 2.0)
    (0.5, 2.0)
    """
    if elapsed < 0.0:
        return 0.0
    if elapsed >= inflation_time:
        return cd_area
    return cd_area * (elapsed / inflation_time) ** exponent
