"""MAPLEAF's ``Vector`` and ``AngularVelocity``: mutable 3-vectors of plain floats.

The components ``X``, ``Y``, ``Z`` are plain mutable float attributes, as in MAPLEAF.
The frequent operations (construction, ``+``, ``-``, scaling, dot and cross products,
length, normalization) are done here directly on the floats, with the core's
formulas in the core's order, so they give the core :class:`rigidmotion.vector.Vector`'s
results bit for bit (``tests/mapleaf`` checks it) at MAPLEAF's cost; the rarer ones
(``angle``, parsing) call the core. :meth:`Vector._core` converts at the body boundary.

Examples
--------
>>> v = Vector("(1, 2, 3)")
>>> v.X = 4.0
>>> v * Vector(1, 0, 0), 2 * v
(4.0, Vector(8.0, 4.0, 6.0))
>>> Vector(1, 0, 0).crossProduct(Vector(0, 1, 0))
Vector(0.0, 0.0, 1.0)
"""

from __future__ import annotations

import math
from numbers import Real
from typing import Any

from ..errors import InvalidTypeError, InvalidValueError, NonFiniteError
from ..vector import AngularVelocity as _CoreAngularVelocity
from ..vector import Vector as _CoreVector
from ..vector import as_vector

__all__ = ["AngularVelocity", "Vector", "core_vector"]

_new_object = object.__new__
_hypot = math.hypot
_isfinite = math.isfinite


# CPython's one int 0: ``X is _INT_ZERO`` is a cheap test for it (another int 0 takes the general path).
_INT_ZERO = 0


def _is_number(value: Any) -> bool:
    kind = type(value)
    if kind is float or kind is int:
        return True
    return isinstance(value, Real) and kind is not bool


def _component(value: Any, name: str) -> float:
    """One component as a finite float: a number, or a 1-element array (as MAPLEAF's C doubles)."""
    if isinstance(value, float) or (isinstance(value, Real) and not isinstance(value, bool)):
        try:
            number = float(value)
        except OverflowError:
            raise NonFiniteError(f"{name} must be finite, got {value!r} (beyond the float range)") from None
    elif getattr(value, "size", None) == 1 and hasattr(value, "reshape"):
        # MAPLEAF's own models pass 1-element arrays (e.g. a 4x1 cubic's coefficient).
        try:
            number = float(value.reshape(-1)[0])
        except (TypeError, ValueError):
            raise InvalidTypeError(f"{name} must be a real number, got {value!r}") from None
    else:
        raise InvalidTypeError(f"{name} must be a real number, got {value!r} ({type(value).__name__})")
    if not _isfinite(number):
        raise NonFiniteError(f"{name} must be finite, got {number!r}")
    return number


def core_vector(value: Any, name: str = "vector") -> _CoreVector:
    """``value`` (a MAPLEAF-style Vector, a core Vector or 3 numbers) as a core Vector.

    >>> core_vector(Vector(1, 2, 3))
    Vector(1.0, 2.0, 3.0)
    """
    if isinstance(value, Vector):
        return value._core()
    return as_vector(value, name)


class Vector:
    """A mutable 3-vector with MAPLEAF's interface.

    Parameters
    ----------
    X, Y, Z : float
        The components (numbers, or 1-element arrays as MAPLEAF accepts); or a single
        string such as ``"(1, 2, 3)"``, ``"1 2 3"`` or ``"[1;2;3]"`` (brackets
        optional; commas, semicolons or spaces separate).

    Notes
    -----
    ``v * w`` is the dot product when both are vectors (any Vector subclass) and a
    scaling when one side is a number. ``v + number`` adds the number to every
    component (MAPLEAF's behaviour), from either side. Vectors are mutable, hence
    unhashable.

    Examples
    --------
    >>> Vector(" [694.25;200;3] ")
    Vector(694.25, 200.0, 3.0)
    >>> str(Vector(1, 2, 3)), format(Vector(1, 2, 3), ".1f")
    ('(1.0 2.0 3.0)', '1.0 2.0 3.0')
    """

    __slots__ = ("X", "Y", "Z")

    def __init__(self, X: Any, Y: Any = None, Z: Any = None) -> None:
        if type(X) is float and type(Y) is float and type(Z) is float:  # the fastest path
            total = X + Y + Z
            if total - total == 0.0:  # all finite
                self.X = X
                self.Y = Y
                self.Z = Z
                return
        elif X is _INT_ZERO and Y is _INT_ZERO and (type(Z) is float or Z is _INT_ZERO):
            if Z - Z == 0.0:  # MAPLEAF's Vector(0, 0, z) and Vector(0, 0, 0)
                self.X = 0.0
                self.Y = 0.0
                self.Z = Z * 1.0
                return
        else:
            try:  # other numbers: ``* 1.0`` turns ints into floats and keeps a float's -0.0
                x, y, z = X * 1.0, Y * 1.0, Z * 1.0
            except (TypeError, OverflowError):  # not numbers, or an int beyond the floats: named below
                x = None
            if not (type(x) is float and type(y) is float and type(z) is float):
                if isinstance(x, float) and isinstance(y, float) and isinstance(z, float):
                    x, y, z = float(x), float(y), float(z)  # float subclasses (NumPy's float64)
                else:
                    x = None
            if x is not None:
                total = x + y + z
                if total - total == 0.0:
                    self.X = x
                    self.Y = y
                    self.Z = z
                    return
        self._initSlow(X, Y, Z)  # 1-element arrays, strings; bad or non-finite components: named

    def _initSlow(self, X: Any, Y: Any, Z: Any) -> None:
        if Z is not None and Y is not None:
            name = type(self).__name__
            self.X = _component(X, f"{name}.X")
            self.Y = _component(Y, f"{name}.Y")
            self.Z = _component(Z, f"{name}.Z")
        elif Y is None and Z is None:
            if not isinstance(X, str):
                raise InvalidTypeError(
                    f"{type(self).__name__} needs three numbers or one string like '(1, 2, 3)', got {X!r}"
                )
            self.X, self.Y, self.Z = _CoreVector.parse(X)
        else:
            raise InvalidTypeError(f"{type(self).__name__} needs three components, got {(X, Y, Z)!r}")

    # ------------------------------------------------------------------ conversion
    def _core(self) -> _CoreVector:
        return _CoreVector(self.X, self.Y, self.Z)

    @classmethod
    def _fromCore(cls, core: Any) -> Any:
        result = _new_object(cls)
        result.X, result.Y, result.Z = core
        return result

    # ------------------------------------------------------------------ protocol
    def __getitem__(self, index: Any) -> Any:
        return (self.X, self.Y, self.Z)[index]

    def __len__(self) -> int:
        return 3

    def __iter__(self) -> Any:
        return iter((self.X, self.Y, self.Z))

    def __str__(self) -> str:
        return f"({self.X!r} {self.Y!r} {self.Z!r})"

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.X!r}, {self.Y!r}, {self.Z!r})"

    def __format__(self, spec: str) -> str:
        return " ".join(format(component, spec) for component in (self.X, self.Y, self.Z))

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), (self.X, self.Y, self.Z))

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Vector):
            return self.X == other.X and self.Y == other.Y and self.Z == other.Z
        return False

    def __ne__(self, other: object) -> bool:
        return not self == other

    __hash__ = None  # type: ignore[assignment]  # mutable, so unhashable (as in MAPLEAF)

    # ------------------------------------------------------------------ arithmetic
    def __add__(self, other: Any) -> Any:
        if isinstance(other, Vector):
            result = _new_object(type(self))
            result.X = self.X + other.X
            result.Y = self.Y + other.Y
            result.Z = self.Z + other.Z
            return result
        if not _is_number(other):
            return NotImplemented
        k = float(other)
        result = _new_object(type(self))
        result.X, result.Y, result.Z = self.X + k, self.Y + k, self.Z + k
        return result

    def __radd__(self, other: Any) -> Any:
        if not _is_number(other):
            return NotImplemented
        k = float(other)
        result = _new_object(type(self))
        result.X, result.Y, result.Z = k + self.X, k + self.Y, k + self.Z
        return result

    def __sub__(self, other: Any) -> Any:
        if isinstance(other, Vector):
            result = _new_object(type(self))
            result.X = self.X - other.X
            result.Y = self.Y - other.Y
            result.Z = self.Z - other.Z
            return result
        if not _is_number(other):
            return NotImplemented
        k = float(other)
        result = _new_object(type(self))
        result.X, result.Y, result.Z = self.X - k, self.Y - k, self.Z - k
        return result

    def __rsub__(self, other: Any) -> Any:
        if not _is_number(other):
            return NotImplemented
        k = float(other)
        result = _new_object(type(self))
        result.X, result.Y, result.Z = k - self.X, k - self.Y, k - self.Z
        return result

    def __neg__(self) -> Any:
        result = _new_object(type(self))
        result.X = -self.X
        result.Y = -self.Y
        result.Z = -self.Z
        return result

    def __mul__(self, other: Any) -> Any:
        if type(other) is float:  # the common case: a scaling by a float
            result = _new_object(type(self))
            result.X = self.X * other
            result.Y = self.Y * other
            result.Z = self.Z * other
            return result
        if isinstance(other, Vector):
            return self.X * other.X + self.Y * other.Y + self.Z * other.Z
        if not _is_number(other):
            return NotImplemented
        k = float(other)
        result = _new_object(type(self))
        result.X, result.Y, result.Z = self.X * k, self.Y * k, self.Z * k
        return result

    def __rmul__(self, other: Any) -> Any:
        if type(other) is float:
            k = other
        elif _is_number(other):
            k = float(other)
        else:
            return NotImplemented
        result = _new_object(type(self))
        result.X = self.X * k
        result.Y = self.Y * k
        result.Z = self.Z * k
        return result

    def __truediv__(self, other: Any) -> Any:
        if isinstance(other, Vector):
            raise InvalidTypeError(f"cannot divide {self!r} by the vector {other!r}: divide by a number")
        if not _is_number(other):
            return NotImplemented
        k = float(other)
        if k == 0.0:
            raise InvalidValueError(f"cannot divide {self!r} by zero")
        result = _new_object(type(self))
        result.X, result.Y, result.Z = self.X / k, self.Y / k, self.Z / k
        return result

    def __rtruediv__(self, other: Any) -> Any:
        raise InvalidTypeError(f"cannot divide {other!r} by the vector {self!r}")

    # ------------------------------------------------------------------ geometry
    def length(self) -> float:
        """Euclidean length.

        >>> Vector(3, 4, 0).length()
        5.0
        """
        return _hypot(self.X, self.Y, self.Z)

    def normalize(self) -> Vector:
        """A new unit :class:`Vector` along this one; the zero vector gives ``(0, 0, 0)``.

        >>> Vector(0, 0, 2).normalize()
        Vector(0.0, 0.0, 1.0)
        """
        x, y, z = self.X, self.Y, self.Z
        length = _hypot(x, y, z)
        result = _new_object(Vector)
        if length == 0.0:
            result.X, result.Y, result.Z = 0.0, 0.0, 0.0
        else:
            result.X, result.Y, result.Z = x / length, y / length, z / length
        return result

    def crossProduct(self, other: Vector) -> Vector:
        """Right-handed cross product ``self x other`` (a plain :class:`Vector`).

        >>> Vector(0, 1, 0).crossProduct(Vector(0, 0, 1))
        Vector(1.0, 0.0, 0.0)
        """
        try:
            bx = other.X
            by = other.Y
            bz = other.Z
        except AttributeError:
            if not isinstance(other, _CoreVector):
                raise InvalidTypeError(
                    f"crossProduct needs a Vector, got {other!r} ({type(other).__name__})"
                ) from None
            bx, by, bz = other
        ax = self.X
        ay = self.Y
        az = self.Z
        result = _new_object(Vector)
        result.X = ay * bz - az * by
        result.Y = az * bx - ax * bz
        result.Z = ax * by - ay * bx
        return result

    def angle(self, other: Vector) -> float:
        """Angle between the two vectors, radians in [0, pi] (accurate at every angle).

        >>> Vector(1, 0, 0).angle(Vector(-1, 0, 0))
        3.141592653589793
        """
        if not isinstance(other, Vector | _CoreVector):
            raise InvalidTypeError(f"angle needs a Vector, got {other!r} ({type(other).__name__})")
        return self._core().angle_to(core_vector(other))


_vectorInit = Vector.__init__


class AngularVelocity(Vector):
    """A rate vector in rad/s: its direction is the axis, its length the rate.

    Parameters
    ----------
    axisOfRotation, angularVel, rotationVector
        Three numbers (the components, positionally); or ``axisOfRotation`` (a
        vector) with ``angularVel`` (rad/s); or ``rotationVector`` (a vector whose
        components are copied); or one string of three numbers.

    Examples
    --------
    >>> AngularVelocity(axisOfRotation=Vector(0, 0, 2), angularVel=3)
    AngularVelocity(0.0, 0.0, 3.0)
    >>> AngularVelocity(1, 2, 2).angVel()
    3.0
    """

    __slots__ = ()

    def __init__(
        self, axisOfRotation: Any = None, angularVel: Any = None, rotationVector: Any = None
    ) -> None:
        x, y, z = axisOfRotation, angularVel, rotationVector
        if type(x) is float and type(y) is float and type(z) is float:  # three floats: Vector's fastest path
            total = x + y + z
            if total - total == 0.0:
                self.X = x
                self.Y = y
                self.Z = z
                return
        if z is not None and y is not None and x is not None:
            _vectorInit(self, x, y, z)  # three components
            return
        given = (axisOfRotation is not None, angularVel is not None, rotationVector is not None)
        if given == (True, True, False):
            core = _CoreAngularVelocity.from_axis_rate(
                core_vector(axisOfRotation, "axisOfRotation"), angularVel
            )
        elif given == (False, False, True):
            core = core_vector(rotationVector, "rotationVector")
        elif given == (True, False, False) and isinstance(axisOfRotation, str):
            core = _CoreVector.parse(axisOfRotation)
        else:
            raise InvalidValueError(
                "AngularVelocity needs three components, axisOfRotation= with angularVel=, or "
                f"rotationVector=; got axisOfRotation={axisOfRotation!r}, angularVel={angularVel!r}, "
                f"rotationVector={rotationVector!r}"
            )
        self.X, self.Y, self.Z = core

    def toQuaternion(self) -> Any:
        """The rotation by this rotation vector (``omega * dt`` after scaling by a step).

        >>> AngularVelocity(0, 0, 3.141592653589793).toQuaternion().rotate(Vector(1, 0, 0))
        Vector(-1.0, 1.2246467991473532e-16, 0.0)
        """
        from .quaternion import Quaternion

        return Quaternion._fromCore(_CoreAngularVelocity(self.X, self.Y, self.Z).to_quaternion(1.0))

    def angVel(self) -> float:
        """The rate ``|omega|``, rad/s."""
        return self.length()

    def rotationAxis(self) -> Vector:
        """The unit axis (``(0, 0, 0)`` for a zero rate)."""
        return self.normalize()
