"""Rotation quaternions (Hamilton convention, scalar first).

An orientation ``q`` maps body-frame vectors to the global frame:
``q.rotate(v_body) == v_global``, and ``(q1 * q2).rotate(v) == q1.rotate(q2.rotate(v))``.
Euler angles are Tait-Bryan z-y-x: ``q = Rz(yaw) * Ry(pitch) * Rx(roll)``.
"""

from __future__ import annotations

import math
import sys
from numbers import Real
from operator import itemgetter
from typing import Any

import numpy as np

from ._validation import finite_float
from .errors import InvalidTypeError, InvalidValueError, NonFiniteError
from .vector import Vector, as_vector

__all__ = ["Quaternion", "quaternion_multiply", "quaternion_rotate", "quaternion_to_euler"]

_new = tuple.__new__
_sqrt = math.sqrt
_sin = math.sin
_cos = math.cos
_atan2 = math.atan2
_isfinite = math.isfinite
_number_types = (int, float)

# Tolerance for accepting a matrix as a rotation in from_matrix: a matrix built in
# double precision is orthonormal to ~1e-15; 1e-9 accepts rounded inputs (e.g. values
# printed with 10 significant digits) and still rejects anything that is not a rotation.
_ORTHONORMAL_TOLERANCE = 1e-9

# A quaternion normalized in double precision has | |q|^2 - 1 | <= 2 eps (the rounding
# of its four components and of the sum of their squares). Within 4 eps it is treated
# as already normalized, so that normalizing is idempotent: a state rebuilt from its own
# array is bit-identical, and rotations change by at most ~4 eps.
_UNIT_TOLERANCE = 4.0 * sys.float_info.epsilon

# to_euler: when cos(pitch) is this close to zero the sum (or difference) of roll and
# yaw is round-off noise; it is then set by the gimbal-lock convention (roll = 0), which
# changes the rotation by at most ~4 times this amount.
_GIMBAL_LOCK_TOLERANCE = 4.0 * sys.float_info.epsilon


def _is_scalar(value: Any) -> bool:
    return type(value) in _number_types or (isinstance(value, Real) and not isinstance(value, bool))


def _wrap_angle(angle: float) -> float:
    """``angle`` (in [-2 pi, 2 pi]) wrapped into (-pi, pi]."""
    if angle > math.pi:
        return angle - 2.0 * math.pi
    if angle <= -math.pi:
        return angle + 2.0 * math.pi
    return angle


def _sinc_half_and_cos_half(angle: float) -> tuple[float, float]:
    """Return ``(sin(angle/2)/angle, cos(angle/2))``, accurate for tiny angles."""
    half = 0.5 * angle
    if abs(half) < 1e-4:
        # Taylor series of sin(h)/(2h); the next term, h^4/240, is below 1e-18.
        h2 = half * half
        return 0.5 * (1.0 - h2 / 6.0), _cos(half)
    return _sin(half) / angle, _cos(half)



def quaternion_rotate(
    w: float, x: float, y: float, z: float, vx: float, vy: float, vz: float
) -> tuple[float, float, float]:
    """Rotate ``v`` by the rotation of ``q / |q|`` (plain floats; :meth:`Quaternion.rotate`).

    ``v' = v + k (w (u x v) + u x (u x v))`` with ``u = (x, y, z)`` and ``k = 2 / |q|^2``.
    """
    k = 2.0 / (w * w + x * x + y * y + z * z)
    cx = y * vz - z * vy
    cy = z * vx - x * vz
    cz = x * vy - y * vx
    return (
        vx + k * (w * cx + y * cz - z * cy),
        vy + k * (w * cy + z * cx - x * cz),
        vz + k * (w * cz + x * cy - y * cx),
    )


def quaternion_multiply(
    aw: float, ax: float, ay: float, az: float, bw: float, bx: float, by: float, bz: float
) -> tuple[float, float, float, float]:
    """The Hamilton product ``a * b`` (``b`` acts on vectors first), plain floats (``Quaternion.__mul__``)."""
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def quaternion_to_euler(w: float, x: float, y: float, z: float) -> tuple[float, float, float]:
    """``(roll, pitch, yaw)`` (rad) of ``q = Rz(yaw) Ry(pitch) Rx(roll)``, plain floats (the formula of
    :meth:`Quaternion.to_euler`).

    Pitch is in [-pi/2, pi/2], roll and yaw in (-pi, pi]. At gimbal lock (pitch = +-pi/2)
    roll is set to 0 and yaw carries the whole rotation about the vertical: within
    ``4 eps`` of it the sum (or difference) of roll and yaw is round-off noise, and
    setting roll to 0 changes the rotation by at most about 4 times that.

    ``q`` should be a unit quaternion; one with ``|q.q - 1| > 4 eps`` (beyond the
    rounding of a normalized one, see :meth:`Quaternion.unit`) is divided by
    ``sqrt(q.q)`` first. :meth:`Quaternion.to_euler` passes :meth:`Quaternion.unit`,
    which this leaves as it is; the zero quaternion is the caller's to refuse.

    The angles come from half-angle sums, which stay accurate to round-off next to
    gimbal lock (the rotation they rebuild matches ``q`` to a few ulps). With ``a, b, c``
    half the roll, pitch and yaw: ``w + y = (cos b + sin b) cos(a - c)``, ``x - z =
    (cos b + sin b) sin(a - c)``, ``w - y = (cos b - sin b) cos(a + c)`` and ``x + z =
    (cos b - sin b) sin(a + c)``; this is the z-y-x case of Bernardes & Viollet,
    "Quaternion to Euler angles conversion: a direct, general and computationally
    efficient method", PLoS ONE 17(11), 2022.

    >>> [round(a, 12) for a in quaternion_to_euler(2.0, 0.0, 0.0, 0.0)]
    [0.0, 0.0, 0.0]
    """
    n2 = w * w + x * x + y * y + z * z
    if abs(n2 - 1.0) > _UNIT_TOLERANCE:
        n = _sqrt(n2)
        w, x, y, z = w / n, x / n, y / n, z / n
    # hypot(a, b, 0.0) is CPython's hypot(a, b) to the bit (the zero adds nothing to its
    # compensated sum); compiled code runs its port (rigidmotion.compiled._jit), where numba's
    # own two-argument hypot is libm's, which differs in the last bit for ~0.6 % of inputs.
    plus = math.hypot(w + y, x - z, 0.0)  # cos b + sin b >= 0
    minus = math.hypot(w - y, x + z, 0.0)  # cos b - sin b >= 0
    pitch = _atan2(2.0 * (w * y - x * z), plus * minus)
    if minus <= _GIMBAL_LOCK_TOLERANCE:  # pitch = +pi/2: only yaw - roll is defined
        return 0.0, pitch, _wrap_angle(-2.0 * _atan2(x - z, w + y))
    if plus <= _GIMBAL_LOCK_TOLERANCE:  # pitch = -pi/2: only yaw + roll is defined
        return 0.0, pitch, _wrap_angle(2.0 * _atan2(x + z, w - y))
    half_sum = _atan2(x + z, w - y)
    half_difference = _atan2(x - z, w + y)
    return _wrap_angle(half_sum + half_difference), pitch, _wrap_angle(half_sum - half_difference)


class Quaternion(tuple):
    """An immutable quaternion ``w + x i + y j + z k`` (Hamilton, scalar first).

    A unit quaternion represents a rotation; general quaternions are allowed for the
    algebra (``log``, ``exp``, ``inverse``). Methods that interpret the quaternion as
    a rotation (:meth:`rotate`, :meth:`angle`, :meth:`to_euler`, ...) act on the
    normalized value without changing ``self``.

    Examples
    --------
    >>> q = Quaternion.from_axis_angle(Vector(0, 0, 1), math.pi / 2)
    >>> q.rotate(Vector(1, 0, 0))
    Vector(2.220446049250313e-16, 1.0, 0.0)
    >>> round((q * q).angle(), 15) == round(math.pi, 15)
    True
    >>> roll, pitch, yaw = Quaternion.from_euler(0.1, 0.2, 0.3).to_euler()
    >>> round(yaw, 12)
    0.3
    """

    __slots__ = ()

    w = property(itemgetter(0), doc="Scalar part.")
    x = property(itemgetter(1), doc="i component.")
    y = property(itemgetter(2), doc="j component.")
    z = property(itemgetter(3), doc="k component.")

    def __new__(cls, w: float = 1.0, x: float = 0.0, y: float = 0.0, z: float = 0.0) -> Quaternion:
        if (
            type(w) is float
            and type(x) is float
            and type(y) is float
            and type(z) is float
            and _isfinite(w)
            and _isfinite(x)
            and _isfinite(y)
            and _isfinite(z)
        ):
            return _new(cls, (w, x, y, z))
        return _new(
            cls,
            (
                finite_float(w, "Quaternion.w"),
                finite_float(x, "Quaternion.x"),
                finite_float(y, "Quaternion.y"),
                finite_float(z, "Quaternion.z"),
            ),
        )

    def __getnewargs__(self) -> tuple[float, float, float, float]:
        return (self[0], self[1], self[2], self[3])

    # ------------------------------------------------------------------ constructors
    @classmethod
    def identity(cls) -> Quaternion:
        """The identity rotation ``(1, 0, 0, 0)``."""
        return _new(cls, (1.0, 0.0, 0.0, 0.0))

    @classmethod
    def from_axis_angle(cls, axis: Vector, angle: float) -> Quaternion:
        """Rotation by ``angle`` radians about ``axis`` (right-hand rule).

        The axis may have any non-zero length; a zero axis is accepted only with a
        zero angle (giving the identity).

        >>> Quaternion.from_axis_angle(Vector(1, 0, 0), math.pi)
        Quaternion(6.123233995736766e-17, 1.0, 0.0, 0.0)
        """
        angle = finite_float(angle, "angle")
        axis = as_vector(axis, "axis")
        length = axis.norm()
        if length == 0.0:
            if angle == 0.0:
                return cls.identity()
            raise InvalidValueError(
                f"a rotation axis must be non-zero for a non-zero angle, got axis {axis!r} "
                f"with angle {angle!r}"
            )
        s = _sin(0.5 * angle) / length
        return _new(cls, (_cos(0.5 * angle), axis[0] * s, axis[1] * s, axis[2] * s))

    @classmethod
    def from_rotation_vector(cls, rotation: Vector) -> Quaternion:
        """The exponential map: rotation by ``|r|`` radians about ``r``.

        Accurate for tiny rotation vectors (no division by a small angle).

        >>> Quaternion.from_rotation_vector(Vector(0, 0, 0))
        Quaternion(1.0, 0.0, 0.0, 0.0)
        """
        rx, ry, rz = as_vector(rotation, "rotation")
        angle = math.hypot(rx, ry, rz)
        k, c = _sinc_half_and_cos_half(angle)
        return _new(cls, (c, rx * k, ry * k, rz * k))

    @classmethod
    def from_euler(cls, roll: float, pitch: float, yaw: float) -> Quaternion:
        """``Rz(yaw) * Ry(pitch) * Rx(roll)`` (Tait-Bryan z-y-x, radians).

        >>> Quaternion.from_euler(0.0, 0.0, math.pi / 2).rotate(Vector(1, 0, 0))
        Vector(2.220446049250313e-16, 1.0, 0.0)
        """
        roll = finite_float(roll, "roll")
        pitch = finite_float(pitch, "pitch")
        yaw = finite_float(yaw, "yaw")
        cr, sr = _cos(0.5 * roll), _sin(0.5 * roll)
        cp, sp = _cos(0.5 * pitch), _sin(0.5 * pitch)
        cy, sy = _cos(0.5 * yaw), _sin(0.5 * yaw)
        return _new(
            cls,
            (
                cr * cp * cy + sr * sp * sy,
                sr * cp * cy - cr * sp * sy,
                cr * sp * cy + sr * cp * sy,
                cr * cp * sy - sr * sp * cy,
            ),
        )

    @classmethod
    def from_matrix(cls, matrix: Any) -> Quaternion:
        """The quaternion (with ``w >= 0``) of a 3x3 rotation matrix.

        The matrix maps body components to global ones (``R @ v_body = v_global``).
        Uses Shepperd's method, which picks the best-conditioned pivot.

        >>> Quaternion.from_matrix([[0, -1, 0], [1, 0, 0], [0, 0, 1]]).angle() == math.pi / 2
        True
        """
        try:
            m = np.asarray(matrix, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise InvalidTypeError(
                f"a rotation matrix must be a 3x3 array of numbers, got {matrix!r}"
            ) from exc
        if m.shape != (3, 3):
            raise InvalidValueError(f"a rotation matrix must have shape (3, 3), got {m.shape}")
        if not np.all(np.isfinite(m)):
            raise NonFiniteError(f"a rotation matrix must be finite, got {m.tolist()}")
        deviation = float(np.max(np.abs(m.T @ m - np.eye(3))))
        det = float(np.linalg.det(m))
        if deviation > _ORTHONORMAL_TOLERANCE or det < 0.0:
            raise InvalidValueError(
                f"not a rotation matrix: |R^T R - I| = {deviation:.3g} (allowed "
                f"{_ORTHONORMAL_TOLERANCE:g}) and det(R) = {det:.6g} (expected +1)"
            )
        (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = m.tolist()
        trace = m00 + m11 + m22
        if trace >= max(m00, m11, m22):
            r = _sqrt(1.0 + trace)
            s = 0.5 / r
            q = (0.5 * r, (m21 - m12) * s, (m02 - m20) * s, (m10 - m01) * s)
        elif m00 >= m11 and m00 >= m22:
            r = _sqrt(1.0 + m00 - m11 - m22)
            s = 0.5 / r
            q = ((m21 - m12) * s, 0.5 * r, (m01 + m10) * s, (m02 + m20) * s)
        elif m11 >= m22:
            r = _sqrt(1.0 - m00 + m11 - m22)
            s = 0.5 / r
            q = ((m02 - m20) * s, (m01 + m10) * s, 0.5 * r, (m12 + m21) * s)
        else:
            r = _sqrt(1.0 - m00 - m11 + m22)
            s = 0.5 / r
            q = ((m10 - m01) * s, (m02 + m20) * s, (m12 + m21) * s, 0.5 * r)
        if q[0] < 0.0:
            q = (-q[0], -q[1], -q[2], -q[3])
        return _new(cls, q).unit()

    # ------------------------------------------------------------------ protocol
    def __repr__(self) -> str:
        return f"Quaternion({self[0]!r}, {self[1]!r}, {self[2]!r}, {self[3]!r})"

    def __format__(self, spec: str) -> str:
        if not spec:
            return repr(self)
        return "(" + ", ".join(format(c, spec) for c in self) + ")"

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Quaternion):
            return tuple.__eq__(self, other)
        return NotImplemented

    def __ne__(self, other: object) -> bool:
        if isinstance(other, Quaternion):
            return tuple.__ne__(self, other)
        return NotImplemented

    __hash__ = tuple.__hash__

    def __lt__(self, other: object) -> bool:
        return NotImplemented

    __le__ = __gt__ = __ge__ = __lt__

    # ------------------------------------------------------------------ algebra
    def __mul__(self, other: Quaternion | float) -> Quaternion:
        """Hamilton product ``self * other`` (``other`` acts on vectors first), or scaling."""
        if isinstance(other, Quaternion):
            aw, ax, ay, az = self
            bw, bx, by, bz = other
            return _new(Quaternion, quaternion_multiply(aw, ax, ay, az, bw, bx, by, bz))
        if _is_scalar(other):
            s = self._finite_scale(other)
            return _new(Quaternion, (self[0] * s, self[1] * s, self[2] * s, self[3] * s))
        return NotImplemented

    def __rmul__(self, other: float) -> Quaternion:
        if _is_scalar(other):
            return self.__mul__(other)
        return NotImplemented

    def _finite_scale(self, scale: Any) -> float:
        s = float(scale)
        if not _isfinite(s):
            raise NonFiniteError(f"cannot scale {self!r} by the non-finite number {s!r}")
        return s

    def __truediv__(self, other: float) -> Quaternion:
        if isinstance(other, Quaternion):
            raise InvalidTypeError(
                f"dividing {self!r} by a quaternion is ambiguous: use q * p.inverse() or p.inverse() * q"
            )
        if _is_scalar(other):
            s = self._finite_scale(other)
            if s == 0.0:
                raise InvalidValueError(f"cannot divide {self!r} by zero")
            return _new(Quaternion, (self[0] / s, self[1] / s, self[2] / s, self[3] / s))
        return NotImplemented

    def __add__(self, other: Quaternion) -> Quaternion:
        if isinstance(other, Quaternion):
            return _new(Quaternion, tuple(a + b for a, b in zip(self, other, strict=True)))
        return NotImplemented

    def __sub__(self, other: Quaternion) -> Quaternion:
        if isinstance(other, Quaternion):
            return _new(Quaternion, tuple(a - b for a, b in zip(self, other, strict=True)))
        return NotImplemented

    def __radd__(self, other: Any) -> Quaternion:
        # Only reached for a non-quaternion left operand (a number, or a tuple that would
        # otherwise be concatenated with this quaternion).
        raise InvalidTypeError(
            f"cannot add {other!r} ({type(other).__name__}) and {self!r}: both operands must be quaternions"
        )

    def __neg__(self) -> Quaternion:
        return _new(Quaternion, (-self[0], -self[1], -self[2], -self[3]))

    def __pos__(self) -> Quaternion:
        return self

    def conjugate(self) -> Quaternion:
        """``(w, -x, -y, -z)``: the inverse rotation for a unit quaternion."""
        return _new(Quaternion, (self[0], -self[1], -self[2], -self[3]))

    def norm(self) -> float:
        """Euclidean norm of the four components (not squared)."""
        return math.hypot(self[0], self[1], self[2], self[3])

    def dot(self, other: Quaternion) -> float:
        """Four-dimensional dot product."""
        try:
            return self[0] * other[0] + self[1] * other[1] + self[2] * other[2] + self[3] * other[3]
        except (TypeError, IndexError, KeyError):
            shown = repr(other) if len(repr(other)) <= 60 else repr(other)[:57] + "..."
            raise InvalidTypeError(
                f"dot needs a Quaternion (4 numbers), got {shown} ({type(other).__name__})"
            ) from None

    def inverse(self) -> Quaternion:
        """Multiplicative inverse ``conjugate / norm^2``; raises for zero."""
        n = self.norm()  # dividing twice by |q| avoids the underflow of |q|^2 for tiny q
        if n == 0.0:
            raise InvalidValueError("the zero quaternion has no inverse")
        return _new(Quaternion, (self[0] / n / n, -self[1] / n / n, -self[2] / n / n, -self[3] / n / n))

    def normalized(self) -> Quaternion:
        """A new unit quaternion; raises for the zero quaternion."""
        n = self.norm()
        if n == 0.0:
            raise InvalidValueError("cannot normalize the zero quaternion")
        return _new(Quaternion, (self[0] / n, self[1] / n, self[2] / n, self[3] / n))

    def unit(self) -> Quaternion:
        """``self`` if it is a unit quaternion to round-off, else :meth:`normalized`.

        "Unit to round-off" is ``|q.q - 1| <= 4 eps`` (a quaternion normalized in double
        precision is within 2 eps), so the result is the same object for a quaternion
        that is already normalized: normalizing is idempotent and a state rebuilt from
        its own values is bit-identical. Raises
        :class:`~rigidmotion.errors.InvalidValueError` for the zero quaternion.

        >>> q = Quaternion(1.0, 0.0, 0.0, 0.0)
        >>> q.unit() is q, Quaternion(2.0, 0.0, 0.0, 0.0).unit()
        (True, Quaternion(1.0, 0.0, 0.0, 0.0))
        """
        n2 = self.dot(self)
        if abs(n2 - 1.0) <= _UNIT_TOLERANCE:
            return self
        if n2 == 0.0:
            raise InvalidValueError("the zero quaternion does not represent a rotation")
        return self.normalized()

    # ------------------------------------------------------------------ rotations
    def rotate(self, vector: Vector) -> Vector:
        """Rotate ``vector`` (body to global for an orientation).

        The rotation is that of ``self / |self|``; ``self`` is not changed.
        """
        w, x, y, z = self
        try:
            vx, vy, vz = vector
            return _new(Vector, quaternion_rotate(w, x, y, z, vx, vy, vz))
        except ZeroDivisionError:
            raise InvalidValueError("the zero quaternion does not represent a rotation") from None
        except (TypeError, ValueError):
            shown = repr(vector) if len(repr(vector)) <= 60 else repr(vector)[:57] + "..."
            raise InvalidTypeError(
                f"rotate needs a Vector (3 numbers), got {shown} ({type(vector).__name__})"
            ) from None

    def rotate_inverse(self, vector: Vector) -> Vector:
        """Rotate ``vector`` by the inverse rotation (global to body for an orientation)."""
        return self.conjugate().rotate(vector)

    def angle(self) -> float:
        """Rotation angle of the shortest rotation, in [0, pi] radians."""
        w, x, y, z = self
        s = math.hypot(x, y, z)
        if s == 0.0 and w == 0.0:
            raise InvalidValueError("the zero quaternion does not represent a rotation")
        return 2.0 * _atan2(s, abs(w))

    def axis(self) -> Vector:
        """Unit axis of the shortest rotation (``Vector(1, 0, 0)`` for the identity)."""
        w, x, y, z = self
        s = math.hypot(x, y, z)
        if s == 0.0:
            if w == 0.0:
                raise InvalidValueError("the zero quaternion does not represent a rotation")
            return _new(Vector, (1.0, 0.0, 0.0))
        if w < 0.0:
            s = -s
        return _new(Vector, (x / s, y / s, z / s))

    def to_rotation_vector(self) -> Vector:
        """The shortest rotation as ``angle * axis`` (length in [0, pi]).

        >>> Quaternion.from_rotation_vector(Vector(0, 0, 1e-9)).to_rotation_vector()
        Vector(0.0, 0.0, 1e-09)
        """
        w, x, y, z = self
        s = math.hypot(x, y, z)
        if s == 0.0:
            if w == 0.0:
                raise InvalidValueError("the zero quaternion does not represent a rotation")
            return _new(Vector, (0.0, 0.0, 0.0))
        if w < 0.0:
            w, x, y, z = -w, -x, -y, -z
        angle = 2.0 * _atan2(s, w)
        # (x / s) * angle, not x * (angle / s): angle / s overflows for a tiny s.
        return _new(Vector, (x / s * angle, y / s * angle, z / s * angle))

    def to_matrix(self) -> np.ndarray:
        """The 3x3 rotation matrix ``R`` with ``R @ v == self.rotate(v)``."""
        w, x, y, z = self.unit()
        return np.array(
            [
                [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
                [2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)],
                [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)],
            ]
        )

    def to_euler(self) -> tuple[float, float, float]:
        """``(roll, pitch, yaw)`` in radians with ``self = Rz(yaw) Ry(pitch) Rx(roll)``.

        Pitch is in [-pi/2, pi/2], roll and yaw in (-pi, pi]; at gimbal lock roll is 0.
        The quaternion is normalized first (:meth:`unit`, without changing ``self``); the
        angles are :func:`quaternion_to_euler`'s (its notes give the method).

        >>> [round(math.degrees(a), 9) for a in Quaternion.from_euler(0.1, 0.2, 0.3).to_euler()]
        [5.729577951, 11.459155903, 17.188733854]
        """
        w, x, y, z = self.unit()
        return quaternion_to_euler(w, x, y, z)

    # ------------------------------------------------------------------ Lie group
    def log(self) -> Quaternion:
        """Principal natural logarithm ``(ln|q|, (phi/|u|) u)`` with phi in [0, pi]."""
        w, x, y, z = self
        s = math.hypot(x, y, z)
        n = math.hypot(w, s)
        if n == 0.0:
            raise InvalidValueError("the logarithm of the zero quaternion is undefined")
        phi = _atan2(s, w)
        if s == 0.0:
            # Real quaternion: for a negative real the axis is arbitrary; x is chosen.
            return _new(Quaternion, (math.log(n), phi, 0.0, 0.0))
        # (x / s) * phi, not x * (phi / s): phi / s overflows for a tiny s.
        return _new(Quaternion, (math.log(n), x / s * phi, y / s * phi, z / s * phi))

    def exp(self) -> Quaternion:
        """Quaternion exponential ``e^w (cos|u|, sin|u| u/|u|)``."""
        w, x, y, z = self
        s = math.hypot(x, y, z)
        scale = math.exp(w)
        k, c = _sinc_half_and_cos_half(2.0 * s)
        k *= 2.0 * scale
        return _new(Quaternion, (scale * c, x * k, y * k, z * k))

    def power(self, fraction: float) -> Quaternion:
        """The rotation scaled by ``fraction``: same axis, ``fraction`` times the angle.

        Acts on the shortest rotation (``q`` and ``-q`` give the same result) and
        returns a unit quaternion.
        """
        fraction = finite_float(fraction, "fraction")
        return Quaternion.from_rotation_vector(self.to_rotation_vector() * fraction)

    def slerp(self, other: Quaternion, fraction: float) -> Quaternion:
        """The attitude a ``fraction`` of the way from ``self`` to ``other``.

        Follows the shortest path at constant angular rate; ``fraction`` 0 gives
        ``self`` and 1 gives ``other`` (as a rotation: possibly ``-other``).

        >>> a = Quaternion.identity()
        >>> b = Quaternion.from_axis_angle(Vector(0, 0, 1), 1.5 * math.pi)
        >>> a.slerp(b, 0.5).to_rotation_vector()  # halfway on the short way round: -pi/4
        Vector(0.0, 0.0, -0.785398163397448...)
        """
        if not isinstance(other, Quaternion):
            raise InvalidTypeError(f"slerp needs a Quaternion, got {other!r}")
        start = self.unit()
        delta = start.conjugate() * other.unit()
        return start * delta.power(fraction)


def as_quaternion(value: Any, name: str = "value") -> Quaternion:
    """Return ``value`` as a :class:`Quaternion` (a Quaternion or 4 numbers)."""
    if isinstance(value, Quaternion):
        return value
    if isinstance(value, str):
        raise InvalidTypeError(f"{name} must be a Quaternion, got the string {value!r}")
    try:
        items = [float(v) for v in value]
    except (TypeError, ValueError) as exc:
        raise InvalidTypeError(f"{name} must be a Quaternion or 4 numbers, got {value!r}") from exc
    if len(items) != 4:
        raise InvalidValueError(f"{name} must have 4 components (w, x, y, z), got {len(items)}")
    return Quaternion(*items)
