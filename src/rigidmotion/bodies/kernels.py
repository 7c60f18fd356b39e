"""Scalar kernels of the rigid-body equations of motion.

These are the single source of truth for the formulas the bodies integrate. They
take and return plain floats and tuples of floats (no Python objects), so the
compiled engine can ``numba.njit`` the very same functions.

Attitude chart
--------------
Within a step the attitude is ``q(t) = q0 * exp(theta(t))`` where ``q0`` is the
attitude at the start of the step and ``theta`` a body-frame rotation vector that
starts at zero. ``theta`` obeys ``d(theta)/dt = Jr(theta)^-1 omega_body`` with the
inverse right Jacobian of SO(3) (Munthe-Kaas Lie-group Runge-Kutta):

    Jr^-1(theta) w = w + (theta x w) / 2 + c(|theta|) theta x (theta x w),
    c(a) = (1 - (a/2) cot(a/2)) / a^2 = 1/12 + a^2/720 + a^4/30240 + ...

The chart is singular at ``|theta| = 2 pi``; a step should turn the body by less
than a full revolution unless the rotation axis is fixed (then ``theta x w = 0``
and the rate is exactly ``w`` at any angle).

Examples
--------
>>> chart_rate(0.0, 0.0, 0.5, 0.0, 0.0, 2.0)  # theta parallel to omega: exactly omega
(0.0, 0.0, 2.0)
"""

from __future__ import annotations

import math

__all__ = [
    "angular_acceleration",
    "chart_attitude",
    "chart_rate",
    "exp_rotation",
    "holding_moment",
    "inverse_symmetric",
    "principal_angular_acceleration",
    "principal_axes",
    "rail_acceleration",
    "rotate",
    "rotate_inverse",
]

# Below this squared angle |theta|^2 (|theta| < 0.063 rad) the chart's kernels use
# their Taylor series in a2 = |theta|^2, with no sqrt, sin, cos or division (a step
# of 1 ms turns a body by less than this up to 63 rad/s). The series are summed to
# a2^3; the first omitted terms, relative to the value at this bound (checked with
# mpmath), are 2.5e-17 for cos(a/2) (a2^4 / 10321920), 2.8e-18 for sin(a/2)/a
# (a2^4 / 92897280 of 1/2) and 6.4e-17 for c(a) (a2^4 / 47900160 of 1/12), all below
# half an ulp (eps/2 = 1.1e-16), so the series are the closed forms to rounding.
_SERIES_ANGLE2 = 4e-3
# theta x omega below this fraction of |theta||omega| is round-off: theta is parallel
# to omega and the exact rate is omega itself.
_PARALLEL_TOLERANCE = 1e-15


def exp_rotation(tx: float, ty: float, tz: float) -> tuple[float, float, float, float]:
    """Unit quaternion of the rotation vector ``theta`` (the exponential map): ``1 * exp(theta)``.

    The values are those of the formula in :func:`chart_attitude` (a product with the unit
    quaternion is exact; a zero component may lose its sign).
    """
    return chart_attitude(1.0, 0.0, 0.0, 0.0, tx, ty, tz)


def chart_attitude(
    qw: float, qx: float, qy: float, qz: float, tx: float, ty: float, tz: float
) -> tuple[float, float, float, float]:
    """``q0 * exp(theta)``: the attitude at chart coordinate ``theta``.

    ``exp(theta) = (cos(a/2), theta sin(a/2)/a)`` with ``a = |theta|``, written into the
    product (one call per attitude). Below ``a^2 = 4e-3`` both factors are their series
    in ``a^2`` (see ``_SERIES_ANGLE2``: exact to rounding there):
    ``cos(a/2) = 1 - a^2/8 + a^4/384 - a^6/46080`` and
    ``sin(a/2)/a = 1/2 - a^2/48 + a^4/3840 - a^6/645120``.

    >>> [round(c, 15) + 0.0 for c in chart_attitude(1.0, 0.0, 0.0, 0.0, 0.0, 0.0, math.pi)]  # half a turn
    [0.0, 0.0, 0.0, 1.0]
    """
    a2 = tx * tx + ty * ty + tz * tz
    if a2 < _SERIES_ANGLE2:
        ew = 1.0 - a2 * (0.125 - a2 * ((1.0 / 384.0) - a2 * (1.0 / 46080.0)))
        k = 0.5 - a2 * ((1.0 / 48.0) - a2 * ((1.0 / 3840.0) - a2 * (1.0 / 645120.0)))
    else:
        angle = math.sqrt(a2)
        ew = math.cos(0.5 * angle)
        k = math.sin(0.5 * angle) / angle
    ex, ey, ez = tx * k, ty * k, tz * k
    return (
        qw * ew - qx * ex - qy * ey - qz * ez,
        qw * ex + qx * ew + qy * ez - qz * ey,
        qw * ey - qx * ez + qy * ew + qz * ex,
        qw * ez + qx * ey - qy * ex + qz * ew,
    )


def chart_rate(
    tx: float, ty: float, tz: float, wx: float, wy: float, wz: float
) -> tuple[float, float, float]:
    """``d(theta)/dt = Jr(theta)^-1 omega`` (see the module docstring).

    Below ``a^2 = 4e-3`` (``_SERIES_ANGLE2``) ``c`` is its series to ``a^6``
    (``1/12 + a^2/720 + a^4/30240 + a^6/1209600``). There ``theta`` parallel to
    ``omega`` needs no test: ``theta x omega`` of round-off size (below ``1e-15 a |w|``)
    changes the rate by less than ``(0.5 + a/12) 1e-15 a |w| < 3.2e-17 |w|``, below
    half an ulp of ``|w|``, and an exact zero leaves ``w`` exact. Above, the round-off
    of ``theta x omega`` would be multiplied by a ``c`` that grows without bound towards
    ``a = 2 pi``, so a parallel ``theta`` (``_PARALLEL_TOLERANCE``) returns ``w`` itself.
    """
    ux = ty * wz - tz * wy
    uy = tz * wx - tx * wz
    uz = tx * wy - ty * wx
    a2 = tx * tx + ty * ty + tz * tz
    if a2 < _SERIES_ANGLE2:
        c = (1.0 / 12.0) + a2 * ((1.0 / 720.0) + a2 * ((1.0 / 30240.0) + a2 * (1.0 / 1209600.0)))
    else:
        w2 = wx * wx + wy * wy + wz * wz
        u2 = ux * ux + uy * uy + uz * uz
        if u2 <= (_PARALLEL_TOLERANCE * _PARALLEL_TOLERANCE) * a2 * w2:
            return wx, wy, wz
        half = 0.5 * math.sqrt(a2)
        c = (1.0 - half * math.cos(half) / math.sin(half)) / a2
    vx = ty * uz - tz * uy
    vy = tz * ux - tx * uz
    vz = tx * uy - ty * ux
    return wx + 0.5 * ux + c * vx, wy + 0.5 * uy + c * vy, wz + 0.5 * uz + c * vz


def rotate(
    qw: float, qx: float, qy: float, qz: float, vx: float, vy: float, vz: float
) -> tuple[float, float, float]:
    """Rotate ``v`` by the unit quaternion ``q`` (body to global for an orientation)."""
    cx = qy * vz - qz * vy
    cy = qz * vx - qx * vz
    cz = qx * vy - qy * vx
    return (
        vx + 2.0 * (qw * cx + qy * cz - qz * cy),
        vy + 2.0 * (qw * cy + qz * cx - qx * cz),
        vz + 2.0 * (qw * cz + qx * cy - qy * cx),
    )


def rotate_inverse(
    qw: float, qx: float, qy: float, qz: float, vx: float, vy: float, vz: float
) -> tuple[float, float, float]:
    """Rotate ``v`` by the inverse of the unit quaternion ``q`` (global to body)."""
    return rotate(qw, -qx, -qy, -qz, vx, vy, vz)


def inverse_symmetric(
    xx: float, xy: float, xz: float, yy: float, yz: float, zz: float
) -> tuple[float, float, float, float, float, float]:
    """Inverse of a symmetric positive-definite 3x3 matrix, as its 6 unique entries.

    Input and output order: ``(xx, xy, xz, yy, yz, zz)``.
    """
    cxx = yy * zz - yz * yz
    cxy = xz * yz - xy * zz
    cxz = xy * yz - xz * yy
    det = xx * cxx + xy * cxy + xz * cxz
    inv = 1.0 / det
    return (
        cxx * inv,
        cxy * inv,
        cxz * inv,
        (xx * zz - xz * xz) * inv,
        (xy * xz - xx * yz) * inv,
        (xx * yy - xy * xy) * inv,
    )


def angular_acceleration(
    j: tuple[float, float, float, float, float, float],
    j_inv: tuple[float, float, float, float, float, float],
    j_dot: tuple[float, float, float, float, float, float],
    wx: float,
    wy: float,
    wz: float,
    mx: float,
    my: float,
    mz: float,
) -> tuple[float, float, float]:
    """Body angular acceleration from ``J w' = M - w x (J w) - J' w``.

    ``j``, ``j_inv`` and ``j_dot`` are symmetric matrices given by their 6 unique
    entries ``(xx, xy, xz, yy, yz, zz)``; ``M`` is the moment about the CG, all in
    body axes.

    Principal axes with a constant tensor (``J`` diagonal, ``J' = 0``, the common
    case) take a short form with the same result: every dropped term is a product
    with an exact zero (the off-diagonals of ``J^-1`` are exact zeros too, see
    :func:`inverse_symmetric`), and adding a zero is exact in IEEE arithmetic (up
    to the sign of a zero result). It halves the operations of the Python path.
    """
    jxx, jxy, jxz, jyy, jyz, jzz = j
    dxx, dxy, dxz, dyy, dyz, dzz = j_dot
    ixx, ixy, ixz, iyy, iyz, izz = j_inv
    if principal_axes(j, j_dot):
        return principal_angular_acceleration((jxx, jyy, jzz), (ixx, iyy, izz), wx, wy, wz, mx, my, mz)
    hx = jxx * wx + jxy * wy + jxz * wz
    hy = jxy * wx + jyy * wy + jyz * wz
    hz = jxz * wx + jyz * wy + jzz * wz
    tx = mx - (wy * hz - wz * hy) - (dxx * wx + dxy * wy + dxz * wz)
    ty = my - (wz * hx - wx * hz) - (dxy * wx + dyy * wy + dyz * wz)
    tz = mz - (wx * hy - wy * hx) - (dxz * wx + dyz * wy + dzz * wz)
    return (
        ixx * tx + ixy * ty + ixz * tz,
        ixy * tx + iyy * ty + iyz * tz,
        ixz * tx + iyz * ty + izz * tz,
    )


def principal_axes(
    j: tuple[float, float, float, float, float, float], j_dot: tuple[float, float, float, float, float, float]
) -> bool:
    """Whether ``J`` is diagonal (principal axes) and ``J' = 0``: :func:`angular_acceleration`'s short form.

    ``j`` and ``j_dot`` are given by their 6 unique entries ``(xx, xy, xz, yy, yz, zz)``.
    """
    return (
        j[1] == 0.0 and j[2] == 0.0 and j[4] == 0.0 and j_dot[0] == 0.0 and j_dot[1] == 0.0
        and j_dot[2] == 0.0 and j_dot[3] == 0.0 and j_dot[4] == 0.0 and j_dot[5] == 0.0
    )  # fmt: skip


def principal_angular_acceleration(
    j_diagonal: tuple[float, float, float],
    j_inv_diagonal: tuple[float, float, float],
    wx: float,
    wy: float,
    wz: float,
    mx: float,
    my: float,
    mz: float,
) -> tuple[float, float, float]:
    """:func:`angular_acceleration` for principal axes with ``J' = 0`` (see :func:`principal_axes`).

    ``j_diagonal`` is ``(Jxx, Jyy, Jzz)`` and ``j_inv_diagonal`` the diagonal of ``J^-1``
    (``1 / Jxx, ...`` as :func:`inverse_symmetric` computes them). Bodies with a constant
    principal tensor call it directly (the test is made once).
    """
    jxx, jyy, jzz = j_diagonal
    ixx, iyy, izz = j_inv_diagonal
    hx, hy, hz = jxx * wx, jyy * wy, jzz * wz
    return (
        ixx * (mx - (wy * hz - wz * hy)),
        iyy * (my - (wz * hx - wx * hz)),
        izz * (mz - (wx * hy - wy * hx)),
    )


def holding_moment(
    j: tuple[float, float, float, float, float, float],
    j_dot: tuple[float, float, float, float, float, float],
    wx: float,
    wy: float,
    wz: float,
) -> tuple[float, float, float]:
    """The moment ``w x (J w) + J' w`` that keeps the body rates ``w`` constant (body axes).

    With it :func:`angular_acceleration` is zero (to round-off): the moment a rail's
    reaction supplies to hold the attitude's rate of a guided body (the rates are zero
    on a rail, where it is zero too).
    """
    jxx, jxy, jxz, jyy, jyz, jzz = j
    hx = jxx * wx + jxy * wy + jxz * wz
    hy = jxy * wx + jyy * wy + jyz * wz
    hz = jxz * wx + jyz * wy + jzz * wz
    dxx, dxy, dxz, dyy, dyz, dzz = j_dot
    return (
        (wy * hz - wz * hy) + (dxx * wx + dxy * wy + dxz * wz),
        (wz * hx - wx * hz) + (dxy * wx + dyy * wy + dyz * wz),
        (wx * hy - wy * hx) + (dxz * wx + dyz * wy + dzz * wz),
    )


def rail_acceleration(
    ax: float, ay: float, az: float, ux: float, uy: float, uz: float, speed: float, travel: float,
    friction: float,
) -> tuple[float, float, float]:
    """Acceleration of a body guided by a straight rail of unit direction ``u``.

    ``a`` is the acceleration the body would have if free (``F/m + g``, global),
    ``speed`` its velocity along the rail (``v . u``), ``travel`` the distance moved
    along the rail from its start (``(r - r0) . u``) and ``friction`` the Coulomb
    coefficient of the lugs on the rail. The rail takes every component of ``a``
    across it (the normal reaction, of magnitude ``m |a_n|``); friction
    ``friction |a_n|`` opposes the motion along the rail or, at rest, up to that
    limit, the push along it (so the acceleration is continuous when the push first
    exceeds the limit). The stop at the start holds a body at rest that is pushed
    backwards (``travel <= 0``: no sinking into the pad while thrust is below the
    weight's component along the rail). The result lies along ``u``.

    >>> rail_acceleration(0.0, 0.0, 5.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)   # up a vertical rail
    (0.0, 0.0, 5.0)
    >>> rail_acceleration(0.0, 0.0, -9.8, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)  # held by the stop
    (0.0, 0.0, 0.0)
    """
    along = ax * ux + ay * uy + az * uz
    nx, ny, nz = ax - along * ux, ay - along * uy, az - along * uz
    limit = friction * math.sqrt(nx * nx + ny * ny + nz * nz)
    if speed > 0.0:
        a = along - limit
    elif speed < 0.0:
        a = along + limit
    elif along > limit:
        a = along - limit
    elif along < -limit:
        a = along + limit
    else:
        a = 0.0
    if travel <= 0.0 and speed <= 0.0 and a < 0.0:
        a = 0.0
    return a * ux, a * uy, a * uz
