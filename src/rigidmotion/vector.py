"""Three-component vectors: :class:`Vector` and its rate type :class:`AngularVelocity`.

Both are immutable tuples of three Python floats. They are what user callbacks
receive and return, so they are built to be cheap: construction from numbers costs
a few hundred nanoseconds and arithmetic never goes through NumPy.
"""

from __future__ import annotations

import math
import re
from numbers import Real
from operator import itemgetter
from typing import Any

from ._validation import finite_float
from .errors import InvalidTypeError, InvalidValueError, NonFiniteError

__all__ = ["AngularVelocity", "Vector"]

_new = tuple.__new__
_sqrt = math.sqrt
_atan2 = math.atan2
_isfinite = math.isfinite
_number_types = (int, float)

# "(1, 2, 3)", "[1;2;3]", "{1 2 3}", "1, 2, 3", " (694.25,200,3) ": brackets are optional,
# separators are commas, semicolons or whitespace (a comma or semicolon may be padded).
_SEPARATOR = re.compile(r"\s*[,;]\s*|\s+")
_BRACKETS = {"(": ")", "[": "]", "{": "}"}


# angle_to works on components whose magnitudes lie in [2**-400, 2**400]: there the
# products, their Dekker error terms and the Veltkamp split neither overflow nor
# underflow. Vectors outside are first rescaled by an exact power of two.
_SAFE_LOW = 2.0**-400
_SAFE_HIGH = 2.0**400
# Veltkamp's splitting constant 2**27 + 1 for IEEE double precision (Dekker 1971).
_SPLITTER = 134217729.0


def _is_scalar(value: Any) -> bool:
    return type(value) in _number_types or (isinstance(value, Real) and not isinstance(value, bool))


def _finite_scale(scale: Any, vector: Vector) -> float:
    s = float(scale)
    if not _isfinite(s):
        raise NonFiniteError(f"cannot scale {vector!r} by the non-finite number {s!r}")
    return s


def _difference_of_products(a: float, b: float, c: float, d: float) -> float:
    """``a*b - c*d`` to a few ulps even under cancellation.

    Each product is split into its rounded value and exact error term (Dekker, "A
    floating-point technique for extending the available precision", Numer. Math.
    18, 1971); the rounded values cancel exactly (Sterbenz) when they are close.
    """
    p = a * b
    t = _SPLITTER * a
    ah = t - (t - a)
    al = a - ah
    t = _SPLITTER * b
    bh = t - (t - b)
    bl = b - bh
    e = ((ah * bh - p) + ah * bl + al * bh) + al * bl
    q = c * d
    t = _SPLITTER * c
    ch = t - (t - c)
    cl = c - ch
    t = _SPLITTER * d
    dh = t - (t - d)
    dl = d - dh
    f = ((ch * dh - q) + ch * dl + cl * dh) + cl * dl
    return (p - q) + (e - f)


def _rescaled(v: tuple[float, ...], largest: float) -> tuple[float, ...]:
    """``v`` times the power of two that brings its largest |component| into [0.5, 1)."""
    shift = -math.frexp(largest)[1]
    return (math.ldexp(v[0], shift), math.ldexp(v[1], shift), math.ldexp(v[2], shift))


def vector_angle(ax: float, ay: float, az: float, bx: float, by: float, bz: float) -> float:
    """Angle between two non-zero vectors ``a`` and ``b``, radians in [0, pi] (plain floats).

    ``atan2(|a x b|, a . b)``, with exact products near (anti)parallel; the formula of
    :meth:`Vector.angle_to` (which checks its arguments, then calls this).
    """
    size_a = max(abs(ax), abs(ay), abs(az))
    size_b = max(abs(bx), abs(by), abs(bz))
    if not (_SAFE_LOW < size_a < _SAFE_HIGH):
        ax, ay, az = _rescaled((ax, ay, az), size_a)
    if not (_SAFE_LOW < size_b < _SAFE_HIGH):
        bx, by, bz = _rescaled((bx, by, bz), size_b)
    dot = ax * bx + ay * by + az * bz
    sine = math.hypot(ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx)
    if sine < abs(dot):
        # Near (anti)parallel the plain cross product loses about log10(1/sin) digits.
        sine = math.hypot(
            _difference_of_products(ay, bz, az, by),
            _difference_of_products(az, bx, ax, bz),
            _difference_of_products(ax, by, ay, bx),
        )
    return _atan2(sine, dot)


def _bad_operand(operation: str, value: Any) -> InvalidTypeError:
    shown = repr(value)
    shown = shown if len(shown) <= 60 else shown[:57] + "..."
    return InvalidTypeError(f"{operation} needs a Vector (3 numbers), got {shown} ({type(value).__name__})")


class Vector(tuple):
    """An immutable 3-vector of floats, in SI units.

    Parameters
    ----------
    x, y, z : float
        Components. They must be finite real numbers.

    Notes
    -----
    ``+`` and ``-`` take another vector; ``*`` and ``/`` take a scalar (on either
    side for ``*``). The dot and cross products are the methods :meth:`dot` and
    :meth:`cross`. ``numpy.asarray(v)`` gives a float64 array of shape ``(3,)``.

    Arithmetic follows IEEE 754 and is not checked, to keep it cheap (a check costs
    about as much as the addition): a result beyond the largest float is ``inf``
    (``Vector(1e308, 0, 0) + Vector(1e308, 0, 0)``), although the constructor refuses
    ``inf``. Bodies check every state they integrate and raise
    :class:`~rigidmotion.errors.NonFiniteError` there; check
    ``all(map(math.isfinite, v))`` where a value of your own may overflow.

    Examples
    --------
    >>> v = Vector(1, 2, 3)
    >>> v + Vector(1, 0, 0)
    Vector(2.0, 2.0, 3.0)
    >>> 2 * v
    Vector(2.0, 4.0, 6.0)
    >>> Vector(1, 0, 0).cross(Vector(0, 1, 0))
    Vector(0.0, 0.0, 1.0)
    >>> x, y, z = v
    """

    __slots__ = ()

    x = property(itemgetter(0), doc="First component.")
    y = property(itemgetter(1), doc="Second component.")
    z = property(itemgetter(2), doc="Third component.")

    def __new__(cls, x: float = 0.0, y: float = 0.0, z: float = 0.0) -> Vector:
        if (
            type(x) is float
            and type(y) is float
            and type(z) is float
            and _isfinite(x)
            and _isfinite(y)
            and _isfinite(z)
        ):
            return _new(cls, (x, y, z))
        name = cls.__name__
        return _new(
            cls,
            (finite_float(x, f"{name}.x"), finite_float(y, f"{name}.y"), finite_float(z, f"{name}.z")),
        )

    def __getnewargs__(self) -> tuple[float, float, float]:
        return (self[0], self[1], self[2])

    # ------------------------------------------------------------------ constructors
    @classmethod
    def zero(cls) -> Vector:
        """The zero vector.

        >>> Vector.zero()
        Vector(0.0, 0.0, 0.0)
        """
        return _new(cls, (0.0, 0.0, 0.0))

    @classmethod
    def from_iterable(cls, values: Any) -> Vector:
        """Build from any iterable of exactly three numbers (list, tuple, array).

        >>> import numpy as np
        >>> Vector.from_iterable(np.array([1.0, 2.0, 3.0]))
        Vector(1.0, 2.0, 3.0)
        """
        if isinstance(values, str):
            return cls.parse(values)
        try:
            items = [float(v) for v in values]
        except (TypeError, ValueError) as exc:
            raise InvalidTypeError(f"{cls.__name__} needs an iterable of 3 numbers, got {values!r}") from exc
        if len(items) != 3:
            raise InvalidValueError(
                f"{cls.__name__} needs exactly 3 components, got {len(items)} in {values!r}"
            )
        return cls(*items)

    @classmethod
    def parse(cls, text: str) -> Vector:
        """Parse a vector from text.

        Brackets ``()``, ``[]`` or ``{}`` are optional; the separators may be commas,
        semicolons or whitespace.

        >>> Vector.parse("(1, 2, 3)")
        Vector(1.0, 2.0, 3.0)
        >>> Vector.parse(" [694.25;200;3] ")
        Vector(694.25, 200.0, 3.0)
        """
        if not isinstance(text, str):
            raise InvalidTypeError(f"Vector.parse needs a string, got {text!r}")
        body = text.strip()
        if body and body[0] in _BRACKETS:
            if body[-1] != _BRACKETS[body[0]]:
                raise InvalidValueError(
                    f"cannot parse a vector from {text!r}: opening {body[0]!r} "
                    f"has no closing {_BRACKETS[body[0]]!r}"
                )
            body = body[1:-1].strip()
        parts = _SEPARATOR.split(body) if body else []
        if len(parts) != 3 or not all(parts):
            raise InvalidValueError(
                f"cannot parse a vector from {text!r}: expected 3 numbers separated by "
                f"commas, semicolons or spaces, found {len(parts)} field(s), "
                f"{sum(1 for part in parts if not part)} of them empty"
            )
        try:
            values = [float(p) for p in parts]
        except ValueError as exc:
            raise InvalidValueError(f"cannot parse a vector from {text!r}: {exc}") from exc
        return cls(*values)

    # ------------------------------------------------------------------ protocol
    def __repr__(self) -> str:
        return f"{type(self).__name__}({self[0]!r}, {self[1]!r}, {self[2]!r})"

    def __format__(self, spec: str) -> str:
        if not spec:
            return repr(self)
        return "(" + ", ".join(format(c, spec) for c in self) + ")"

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Vector):
            return tuple.__eq__(self, other)
        return NotImplemented

    def __ne__(self, other: object) -> bool:
        if isinstance(other, Vector):
            return tuple.__ne__(self, other)
        return NotImplemented

    __hash__ = tuple.__hash__

    def __lt__(self, other: object) -> bool:
        return NotImplemented

    __le__ = __gt__ = __ge__ = __lt__

    # ------------------------------------------------------------------ arithmetic
    def __add__(self, other: Vector) -> Vector:
        if isinstance(other, Vector):
            return _new(type(self), (self[0] + other[0], self[1] + other[1], self[2] + other[2]))
        return NotImplemented

    def __sub__(self, other: Vector) -> Vector:
        if isinstance(other, Vector):
            return _new(type(self), (self[0] - other[0], self[1] - other[1], self[2] - other[2]))
        return NotImplemented

    def __neg__(self) -> Vector:
        return _new(type(self), (-self[0], -self[1], -self[2]))

    def __pos__(self) -> Vector:
        return self

    def __radd__(self, other: Any) -> Vector:
        # Only reached for a non-vector left operand (a number, or a tuple that would
        # otherwise be concatenated with this vector).
        raise InvalidTypeError(
            f"cannot add {other!r} ({type(other).__name__}) and {self!r}: both operands must be vectors"
        )

    def __rsub__(self, other: Any) -> Vector:
        raise InvalidTypeError(
            f"cannot subtract {self!r} from {other!r} ({type(other).__name__}): both operands must be vectors"
        )

    def __mul__(self, scale: float) -> Vector:
        if isinstance(scale, Vector):
            raise InvalidTypeError(
                f"cannot multiply two vectors {self!r} * {scale!r}: use a.dot(b) for the dot "
                "product or a.cross(b) for the cross product"
            )
        if not _is_scalar(scale):
            return NotImplemented
        s = _finite_scale(scale, self)
        return _new(type(self), (self[0] * s, self[1] * s, self[2] * s))

    __rmul__ = __mul__

    def __truediv__(self, scale: float) -> Vector:
        if isinstance(scale, Vector):
            raise InvalidTypeError(f"cannot divide {self!r} by the vector {scale!r}: divide by a number")
        if not _is_scalar(scale):
            return NotImplemented
        s = _finite_scale(scale, self)
        if s == 0.0:
            raise InvalidValueError(f"cannot divide {self!r} by zero")
        return _new(type(self), (self[0] / s, self[1] / s, self[2] / s))

    def __rtruediv__(self, other: Any) -> Vector:
        raise InvalidTypeError(f"cannot divide {other!r} ({type(other).__name__}) by the vector {self!r}")

    def __abs__(self) -> float:
        return self.norm()

    # ------------------------------------------------------------------ geometry
    def dot(self, other: Vector) -> float:
        """Dot product.

        >>> Vector(1, 2, 3).dot(Vector(4, 5, 6))
        32.0
        """
        try:  # no check on the fast path: a bad operand fails inside and is reported here
            return self[0] * other[0] + self[1] * other[1] + self[2] * other[2]
        except (TypeError, IndexError, KeyError):
            raise _bad_operand("dot", other) from None

    def cross(self, other: Vector) -> Vector:
        """Right-handed cross product ``self x other`` (always a plain :class:`Vector`).

        >>> Vector(0, 1, 0).cross(Vector(0, 0, 1))
        Vector(1.0, 0.0, 0.0)
        """
        ax, ay, az = self
        try:
            bx, by, bz = other
            return _new(Vector, (ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx))
        except (TypeError, ValueError):
            raise _bad_operand("cross", other) from None

    def norm(self) -> float:
        """Euclidean length (not squared).

        >>> Vector(3, 4, 0).norm()
        5.0
        """
        return math.hypot(self[0], self[1], self[2])

    def norm_squared(self) -> float:
        """Squared Euclidean length."""
        return self[0] * self[0] + self[1] * self[1] + self[2] * self[2]

    def normalized(self) -> Vector:
        """A new unit :class:`Vector` along this one; raises for the zero vector.

        >>> Vector(0, 0, 2).normalized()
        Vector(0.0, 0.0, 1.0)
        """
        length = self.norm()
        if length == 0.0:
            raise InvalidValueError(f"cannot normalize the zero-length vector {self!r}")
        return _new(Vector, (self[0] / length, self[1] / length, self[2] / length))

    def angle_to(self, other: Vector) -> float:
        """Angle between two vectors, in radians, in [0, pi].

        Computed as ``atan2(|a x b|, a . b)``, unlike ``acos`` of the normalized dot
        product accurate to a few ulps at every angle: when the vectors are within 45
        degrees of (anti)parallel the cross product is evaluated with exact products,
        so tiny angles and angles close to pi are exact to round-off. Any magnitudes
        are accepted (no overflow or underflow).

        >>> Vector(1, 0, 0).angle_to(Vector(-1, 0, 0)) == math.pi
        True
        >>> Vector(1, 0, 0).angle_to(Vector(1, 1e-9, 0))
        1e-09
        """
        if not isinstance(other, Vector):
            raise InvalidTypeError(f"angle_to needs a Vector, got {other!r}")
        a = tuple(self)
        b = tuple(other)
        if max(abs(a[0]), abs(a[1]), abs(a[2])) == 0.0 or max(abs(b[0]), abs(b[1]), abs(b[2])) == 0.0:
            raise InvalidValueError(
                f"the angle between {self!r} and {other!r} is undefined: a vector has zero length"
            )
        return vector_angle(a[0], a[1], a[2], b[0], b[1], b[2])


class AngularVelocity(Vector):
    """An angular velocity in rad/s: a :class:`Vector` whose arithmetic keeps the type.

    The direction is the rotation axis (right-hand rule) and the length the rate.

    Examples
    --------
    >>> w = AngularVelocity.from_axis_rate(Vector(0, 0, 2), math.pi)
    >>> w
    AngularVelocity(0.0, 0.0, 3.141592653589793)
    >>> w.to_quaternion(0.5).rotate(Vector(1, 0, 0))  # a quarter turn
    Vector(2.220446049250313e-16, 1.0, 0.0)
    """

    __slots__ = ()

    @classmethod
    def from_axis_rate(cls, axis: Vector, rate: float) -> AngularVelocity:
        """Rotation about ``axis`` (any length, not zero) at ``rate`` rad/s."""
        rate = finite_float(rate, "rate")
        axis = _as_vector(axis, "axis")
        if axis[0] == 0.0 and axis[1] == 0.0 and axis[2] == 0.0:
            if rate == 0.0:
                return _new(cls, (0.0, 0.0, 0.0))
            raise InvalidValueError(f"a zero axis {axis!r} cannot carry a non-zero rate {rate!r}")
        unit = axis.normalized()
        return _new(cls, (unit[0] * rate, unit[1] * rate, unit[2] * rate))

    def rate(self) -> float:
        """The rotation rate |w| in rad/s."""
        return self.norm()

    def axis(self) -> Vector:
        """The unit rotation axis; raises for a zero angular velocity."""
        if self[0] == 0.0 and self[1] == 0.0 and self[2] == 0.0:
            raise InvalidValueError(f"a zero angular velocity {self!r} has no rotation axis")
        return self.normalized()

    def to_quaternion(self, dt: float = 1.0):  # -> Quaternion
        """The exact rotation after rotating at this rate for ``dt`` seconds.

        That is ``Quaternion.from_rotation_vector(self * dt)``.
        """
        from .quaternion import Quaternion

        dt = finite_float(dt, "dt")
        return Quaternion.from_rotation_vector(_new(Vector, (self[0] * dt, self[1] * dt, self[2] * dt)))


def _as_vector(value: Any, name: str) -> Vector:
    if isinstance(value, Vector):
        return value
    if isinstance(value, str):
        raise InvalidTypeError(f"{name} must be a Vector, got the string {value!r}")
    try:
        return Vector.from_iterable(value)
    except InvalidTypeError as exc:
        raise InvalidTypeError(f"{name} must be a Vector or 3 numbers, got {value!r}") from exc


def as_vector(value: Any, name: str = "value") -> Vector:
    """Return ``value`` as a :class:`Vector` (it may be a Vector or 3 numbers)."""
    return _as_vector(value, name)


ZERO = Vector.zero()
