"""MAPLEAF's ``Quaternion``: a mutable wrapper over :class:`rigidmotion.quaternion.Quaternion`.

Hamilton product, scalar first ``(Q0, Q1, Q2, Q3) = (w, x, y, z)``; ``q.rotate(v_body)``
gives global components and ``(q1 * q2).rotate(v) == q1.rotate(q2.rotate(v))``. The
frequent operations (construction, products, ``rotate``, ``conjugate``, ``normalize``)
are done here on plain floats with the core's formulas in the core's order (the same
results bit for bit); the rest calls the core quaternion. Only
:meth:`Quaternion.normalize` changes ``self`` (MAPLEAF's documented in-place API).

Examples
--------
>>> import math
>>> q = Quaternion(axisOfRotation=Vector(0, 0, 1), angle=math.pi / 2)
>>> q.rotate(Vector(1, 0, 0))
Vector(2.220446049250313e-16, 1.0, 0.0)
>>> Quaternion(1, 0, 0, 0) * q == q
True
"""

from __future__ import annotations

import math
from typing import Any

from ..errors import InvalidTypeError, InvalidValueError
from ..quaternion import Quaternion as _CoreQuaternion
from ..quaternion import as_quaternion, quaternion_rotate
from .vectors import AngularVelocity, Vector, _component, _is_number, core_vector

__all__ = ["Quaternion", "QuaternionOperandError", "core_quaternion"]

_new_object = object.__new__
_hypot = math.hypot
_sin = math.sin
_cos = math.cos
_isfinite = math.isfinite
_UNIT_AXES = ((1, 0, 0), (0, 1, 0), (0, 0, 1))


def core_quaternion(value: Any, name: str = "quaternion") -> _CoreQuaternion:
    """``value`` (a MAPLEAF-style Quaternion, a core Quaternion or 4 numbers) as a core one.

    >>> core_quaternion(Quaternion(1, 0, 0, 0))
    Quaternion(1.0, 0.0, 0.0, 0.0)
    """
    if isinstance(value, Quaternion):
        return value._core()
    return as_quaternion(value, name)


def _make(w: float, x: float, y: float, z: float) -> Quaternion:
    result = _new_object(Quaternion)
    result.Q0, result.Q1, result.Q2, result.Q3 = w, x, y, z
    return result


def _refuse(operator: str, left: Any, right: Any) -> None:
    """MAPLEAF raised AttributeError for ``q + x`` / ``q - x`` with a non-quaternion ``x``."""
    raise QuaternionOperandError(
        f"unsupported operand for {operator}: {left!r} ({type(left).__name__}) and {right!r} "
        f"({type(right).__name__}); quaternions add to and subtract from quaternions only"
    )


class QuaternionOperandError(InvalidTypeError, AttributeError):
    """``Quaternion + x`` with a non-quaternion ``x``: a TypeError that is also MAPLEAF's AttributeError."""


class Quaternion:
    """A mutable quaternion with MAPLEAF's interface (unit norm is not enforced).

    Parameters
    ----------
    axisOfRotation, angle, components, Q3
        ``Quaternion(w, x, y, z)`` (four components, the fastest form);
        ``Quaternion(axisOfRotation=v, angle=a)`` (rotation by ``a`` radians about
        ``v``, right-hand rule); or ``Quaternion(components=[w, x, y, z])``.

    Notes
    -----
    Rotation queries (:meth:`rotate`, :meth:`rotationAngle`, :meth:`toEulerAngles`,
    ...) use the normalized quaternion without changing ``self``. Angles and axes
    are those of the shortest rotation (angle in [0, pi]).

    Examples
    --------
    >>> Quaternion(components=[1, 0, 0, 0])
    Quaternion(1.0, 0.0, 0.0, 0.0)
    >>> str(Quaternion(1, 0, 0, 0))
    '<1.0, 0.0, 0.0, 0.0>'
    """

    __slots__ = ("Q0", "Q1", "Q2", "Q3")

    def __init__(
        self, axisOfRotation: Any = None, angle: Any = None, components: Any = None, Q3: Any = None
    ) -> None:
        if Q3 is not None:
            try:  # the fast path: four numbers (``* 1.0`` turns ints into floats and keeps -0.0)
                w, x, y, z = axisOfRotation * 1.0, angle * 1.0, components * 1.0, Q3 * 1.0
            except (TypeError, OverflowError):  # not numbers, or an int beyond the floats: checked below
                w = None
            if type(w) is float and type(x) is float and type(y) is float and type(z) is float:
                total = w + x + y + z
                if total - total == 0.0:  # all finite (else checked one by one below)
                    self.Q0, self.Q1, self.Q2, self.Q3 = w, x, y, z
                    return
            self.Q0 = _component(axisOfRotation, "Quaternion.Q0")
            self.Q1 = _component(angle, "Quaternion.Q1")
            self.Q2 = _component(components, "Quaternion.Q2")
            self.Q3 = _component(Q3, "Quaternion.Q3")
            return
        if axisOfRotation is not None and angle is not None and components is None:
            if type(axisOfRotation) is Vector and type(angle) is float and _isfinite(angle):
                ax, ay, az = axisOfRotation.X, axisOfRotation.Y, axisOfRotation.Z
                length = _hypot(ax, ay, az)
                if length != 0.0:  # the core's from_axis_angle, on floats
                    k = _sin(0.5 * angle) / length
                    self.Q0, self.Q1, self.Q2, self.Q3 = _cos(0.5 * angle), ax * k, ay * k, az * k
                    return
            core = _CoreQuaternion.from_axis_angle(core_vector(axisOfRotation, "axisOfRotation"), angle)
        elif components is not None and axisOfRotation is None and angle is None:
            core = as_quaternion(components, "components")
        else:
            raise InvalidValueError(
                "Quaternion needs four components Quaternion(w, x, y, z), axisOfRotation= with angle=, "
                f"or components=[w, x, y, z]; got axisOfRotation={axisOfRotation!r}, angle={angle!r}, "
                f"components={components!r}, Q3={Q3!r}"
            )
        self.Q0, self.Q1, self.Q2, self.Q3 = core

    # ------------------------------------------------------------------ conversion
    def _core(self) -> _CoreQuaternion:
        return _CoreQuaternion(self.Q0, self.Q1, self.Q2, self.Q3)

    @classmethod
    def _fromCore(cls, core: Any) -> Quaternion:
        result = _new_object(cls)
        result.Q0, result.Q1, result.Q2, result.Q3 = core
        return result

    def _normalized(self) -> Quaternion:
        """A normalized copy (``self`` unchanged)."""
        return Quaternion._fromCore(self._core().normalized())

    # ------------------------------------------------------------------ protocol
    def __getitem__(self, index: Any) -> Any:
        return (self.Q0, self.Q1, self.Q2, self.Q3)[index]

    def __len__(self) -> int:
        return 4

    def __iter__(self) -> Any:
        return iter((self.Q0, self.Q1, self.Q2, self.Q3))

    def __str__(self) -> str:
        return f"<{self.Q0!r}, {self.Q1!r}, {self.Q2!r}, {self.Q3!r}>"

    def __repr__(self) -> str:
        return f"Quaternion({self.Q0!r}, {self.Q1!r}, {self.Q2!r}, {self.Q3!r})"

    def __format__(self, spec: str) -> str:
        return " ".join(format(c, spec) for c in (self.Q0, self.Q1, self.Q2, self.Q3))

    def __reduce__(self) -> tuple[Any, ...]:
        return (Quaternion, (self.Q0, self.Q1, self.Q2, self.Q3))

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Quaternion):
            return tuple(self) == tuple(other)
        return False

    def __ne__(self, other: object) -> bool:
        return not self == other

    __hash__ = None  # type: ignore[assignment]  # mutable, so unhashable

    # ------------------------------------------------------------------ algebra
    def __add__(self, other: Any) -> Any:
        if not isinstance(other, Quaternion):
            _refuse("+", self, other)
        return _make(self.Q0 + other.Q0, self.Q1 + other.Q1, self.Q2 + other.Q2, self.Q3 + other.Q3)

    def __radd__(self, other: Any) -> Any:
        _refuse("+", other, self)

    def __sub__(self, other: Any) -> Any:
        if not isinstance(other, Quaternion):
            _refuse("-", self, other)
        return _make(self.Q0 - other.Q0, self.Q1 - other.Q1, self.Q2 - other.Q2, self.Q3 - other.Q3)

    def __rsub__(self, other: Any) -> Any:
        _refuse("-", other, self)

    def __neg__(self) -> Quaternion:
        result = _new_object(Quaternion)
        result.Q0, result.Q1, result.Q2, result.Q3 = -self.Q0, -self.Q1, -self.Q2, -self.Q3
        return result

    def __mul__(self, other: Any) -> Any:
        """Hamilton product (``other`` acts first), an AngularVelocity read as a rotation
        vector (``q * w == q * w.toQuaternion()``), or a scaling by a number."""
        if isinstance(other, Quaternion):
            aw, ax, ay, az = self.Q0, self.Q1, self.Q2, self.Q3
            bw, bx, by, bz = other.Q0, other.Q1, other.Q2, other.Q3
            result = _new_object(Quaternion)
            result.Q0 = aw * bw - ax * bx - ay * by - az * bz
            result.Q1 = aw * bx + ax * bw + ay * bz - az * by
            result.Q2 = aw * by - ax * bz + ay * bw + az * bx
            result.Q3 = aw * bz + ax * by - ay * bx + az * bw
            return result
        if isinstance(other, AngularVelocity):
            return self * other.toQuaternion()
        if _is_number(other):
            k = float(other)
            return _make(self.Q0 * k, self.Q1 * k, self.Q2 * k, self.Q3 * k)
        return NotImplemented

    def __rmul__(self, other: Any) -> Any:
        if isinstance(other, AngularVelocity):  # av * q == av.toQuaternion() * q
            return other.toQuaternion() * self
        if _is_number(other):
            k = float(other)
            return _make(self.Q0 * k, self.Q1 * k, self.Q2 * k, self.Q3 * k)
        return NotImplemented

    def __truediv__(self, other: Any) -> Any:
        """``q / s`` scales; ``q / p`` is MAPLEAF's left division ``p.inverse() * q``."""
        if isinstance(other, Quaternion):
            return other.inverse() * self
        if _is_number(other):
            return Quaternion._fromCore(self._core() / other)
        return NotImplemented

    def norm(self) -> float:
        """Euclidean norm of the four components (not squared)."""
        return _hypot(self.Q0, self.Q1, self.Q2, self.Q3)

    def dotProduct(self, other: Quaternion) -> float:
        """Four-dimensional dot product."""
        return self._core().dot(core_quaternion(other))

    def normalize(self) -> Quaternion:
        """Normalize **in place** (MAPLEAF's API) and return ``self``.

        >>> q = Quaternion(2, 0, 0, 0)
        >>> q.normalize() is q, q
        (True, Quaternion(1.0, 0.0, 0.0, 0.0))
        """
        n = _hypot(self.Q0, self.Q1, self.Q2, self.Q3)
        if n != 1.0:
            if n == 0.0:
                raise InvalidValueError("cannot normalize the zero quaternion")
            self.Q0, self.Q1, self.Q2, self.Q3 = self.Q0 / n, self.Q1 / n, self.Q2 / n, self.Q3 / n
        return self

    def conjugate(self) -> Quaternion:
        """``(w, -x, -y, -z)``, a new object: the inverse rotation of a unit quaternion."""
        result = _new_object(Quaternion)
        result.Q0, result.Q1, result.Q2, result.Q3 = self.Q0, -self.Q1, -self.Q2, -self.Q3
        return result

    def inverse(self) -> Quaternion:
        """The multiplicative inverse ``conjugate / norm**2``."""
        return Quaternion._fromCore(self._core().inverse())

    # ------------------------------------------------------------------ rotations
    def rotate(self, vector: Any) -> Vector:
        """Rotate ``vector`` (body to global for an orientation); ``self`` is not changed."""
        if not isinstance(vector, Vector):
            vector = Vector._fromCore(core_vector(vector))
        result = _new_object(Vector)
        try:
            result.X, result.Y, result.Z = quaternion_rotate(
                self.Q0, self.Q1, self.Q2, self.Q3, vector.X, vector.Y, vector.Z
            )
        except ZeroDivisionError:
            raise InvalidValueError("the zero quaternion does not represent a rotation") from None
        return result

    def rotationAngle(self) -> float:
        """Angle of the shortest rotation, radians in [0, pi]."""
        return self._core().angle()

    def rotationAxis(self) -> Vector:
        """Unit axis of the shortest rotation (``(1, 0, 0)`` for the identity)."""
        return Vector._fromCore(self._core().axis())

    def toRotationVector(self) -> Vector:
        """The shortest rotation as ``angle * axis``."""
        return Vector._fromCore(self._core().to_rotation_vector())

    def scaleRotation(self, scalingFactor: float) -> Quaternion:
        """A new unit quaternion: same axis, ``scalingFactor`` times the (shortest) angle."""
        return Quaternion._fromCore(self._core().power(scalingFactor))

    def slerp(self, quat2: Quaternion, fraction: float) -> Quaternion:
        """The relative rotation ``d = self^-1 * quat2`` scaled by ``fraction`` (MAPLEAF's API).

        Compose it as ``self * self.slerp(quat2, f)`` for the attitude a ``fraction`` of
        the way from ``self`` (0) to ``quat2`` (1) along the shortest path.

        >>> import math
        >>> q = Quaternion(axisOfRotation=Vector(0, 0, 1), angle=1.5 * math.pi)
        >>> round(Quaternion(1, 0, 0, 0).slerp(q, 1.0).toRotationVector().Z, 12)  # the short way: -pi/2
        -1.570796326795
        """
        start = self._core().normalized()
        end = core_quaternion(quat2, "quat2").normalized()
        return Quaternion._fromCore((start.conjugate() * end).power(fraction))

    def toEulerAngles(self) -> Vector:
        """``Vector(roll, pitch, yaw)``, radians, with ``q = Rz(yaw) Ry(pitch) Rx(roll)``.

        >>> import math
        >>> q = Quaternion(axisOfRotation=Vector(0, 1, 0), angle=math.radians(20))
        >>> [round(math.degrees(a), 12) for a in q.toEulerAngles()]
        [0.0, 20.0, 0.0]
        """
        return Vector._fromCore(self._core().to_euler())

    def plotRotation(self, showPlot: bool = True) -> Any:
        """Draw the reference axes (faint) and the rotated axes in a matplotlib 3-D plot.

        Needs matplotlib (the ``plot`` extra). Returns ``(figure, axes)``.
        """
        try:
            import matplotlib.pyplot as plt
        except ImportError as exc:  # pragma: no cover - depends on the installation
            raise ImportError("plotRotation needs matplotlib: pip install 'rigidmotion[plot]'") from exc
        figure = plt.figure()
        axes = figure.add_subplot(projection="3d")
        for axis, colour in zip(_UNIT_AXES, ("tab:red", "tab:green", "tab:blue"), strict=True):
            rotated = self.rotate(axis)
            axes.quiver(0, 0, 0, *axis, color=colour, alpha=0.3)
            axes.quiver(0, 0, 0, *rotated, color=colour)
        axes.set_xlim(-1, 1)
        axes.set_ylim(-1, 1)
        axes.set_zlim(-1, 1)
        axes.set_xlabel("x")
        axes.set_ylabel("y")
        axes.set_zlabel("z")
        if showPlot:
            plt.show()
        return figure, axes
