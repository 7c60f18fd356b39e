"""MAPLEAF's rigid-body states and their derivatives, with MAPLEAF's state arithmetic.

The states keep MAPLEAF's "treat a state like a scalar" convention, a deliberate
API choice kept in this layer only: ``derivative * dt`` is a state *increment*
(the orientation part is the rotation ``(omega_global * dt).toQuaternion()``), and
``state + increment`` adds vectors and applies the rotation on the left (global
frame). Every operation goes through the MAPLEAF-style value classes, which
delegate to the core. Nothing is changed in place, and there is no ``abs()``: the
integrators measure errors with the library's weighted norm instead.

>>> s = RigidBodyState(Vector(0, 0, 0), Vector(1, 0, 0))
>>> d = RigidBodyStateDerivative(Vector(1, 0, 0), Vector(0, 0, 0), AngularVelocity(0, 0, 0),
...                              AngularVelocity(0, 0, 0))
>>> (s + d * 2.0).position
Vector(2.0, 0.0, 0.0)
"""

from __future__ import annotations

from typing import Any

from .._validation import finite_float
from ..errors import InvalidTypeError
from ..states import RigidBodyState as _CoreState
from ..states import RigidBodyState3DoF as _CoreState3DoF
from ..states import interpolate_states
from ._statelist import StateList
from .quaternion import Quaternion, core_quaternion
from .vectors import AngularVelocity, Vector, core_vector

__all__ = [
    "RigidBodyState",
    "RigidBodyStateDerivative",
    "RigidBodyStateDerivative_3DoF",
    "RigidBodyState_3DoF",
    "StateList",
    "core_state",
    "from_core_state",
    "interpolateRigidBodyStates",
]

_new_object = object.__new__


def _vector(value: Any, name: str, kind: type = Vector) -> Any:
    if type(value) is kind:
        return value
    return kind._fromCore(core_vector(value, name))


def _quaternion(value: Any, name: str) -> Quaternion:
    if isinstance(value, Quaternion):
        return value
    return Quaternion._fromCore(core_quaternion(value, name))


class _Fields:
    """Protocol shared by the states and derivatives: fields named by ``_names`` (private)."""

    __slots__ = ()
    _names: tuple[str, ...] = ()

    def __eq__(self, other: object) -> bool:
        try:
            for name in self._names:  # a loop, not all(<generator>): MAPLEAF's caches compare states
                if not getattr(self, name) == getattr(other, name):
                    return False
        except AttributeError:
            return False
        return True

    def __ne__(self, other: object) -> bool:
        return not self == other

    __hash__ = None  # type: ignore[assignment]  # mutable, so unhashable

    def __abs__(self) -> float:
        raise InvalidTypeError(
            f"abs() of a {type(self).__name__} is not defined here: MAPLEAF's error norm mixed units; the "
            "integrators use the library's weighted error norm (see docs/migrating-from-mapleaf.md)"
        )

    def __repr__(self) -> str:
        return f"{type(self).__name__}({', '.join(repr(getattr(self, name)) for name in self._names)})"

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), tuple(getattr(self, name) for name in self._names))


class RigidBodyState(_Fields):
    """A 6-DoF state: position and velocity (global), orientation (body to global),
    angular velocity (body frame).

    Defaults: zero vectors and the identity orientation. ``s + ds`` adds the vectors
    and gives the orientation ``ds.orientation * s.orientation`` (normalized); ``s * k``
    scales the vectors and the rotation; ``-s`` negates them (conjugate orientation).
    """

    __slots__ = ("angularVelocity", "orientation", "position", "velocity")
    _names = ("position", "velocity", "orientation", "angularVelocity")

    def __init__(
        self, position: Any = None, velocity: Any = None, orientation: Any = None, angularVelocity: Any = None
    ) -> None:
        self.position = Vector(0, 0, 0) if position is None else _vector(position, "position")
        self.velocity = Vector(0, 0, 0) if velocity is None else _vector(velocity, "velocity")
        self.orientation = (
            Quaternion(1, 0, 0, 0) if orientation is None else _quaternion(orientation, "orientation")
        )
        self.angularVelocity = (
            AngularVelocity(0, 0, 0)
            if angularVelocity is None
            else _vector(angularVelocity, "angularVelocity", AngularVelocity)
        )

    @classmethod
    def _fromFlat(cls, s: Any) -> RigidBodyState:
        """The state of 13 floats ``(r, v, q, w)`` (the core's flat layout), without checks.

        For the layer's own integration path, whose floats come from a checked state.
        """
        result = _new_object(cls)
        position = result.position = _new_object(Vector)
        position.X, position.Y, position.Z = s[0], s[1], s[2]
        velocity = result.velocity = _new_object(Vector)
        velocity.X, velocity.Y, velocity.Z = s[3], s[4], s[5]
        orientation = result.orientation = _new_object(Quaternion)
        orientation.Q0, orientation.Q1, orientation.Q2, orientation.Q3 = s[6], s[7], s[8], s[9]
        rates = result.angularVelocity = _new_object(AngularVelocity)
        rates.X, rates.Y, rates.Z = s[10], s[11], s[12]
        return result

    def __add__(self, other: Any) -> RigidBodyState:
        """``state + increment`` (the increment's rotation is applied on the left)."""
        if not isinstance(other, RigidBodyState):
            return NotImplemented
        orientation = (other.orientation * self.orientation._normalized())._normalized()
        return RigidBodyState(
            self.position + other.position,
            self.velocity + other.velocity,
            orientation,
            self.angularVelocity + other.angularVelocity,
        )

    def __mul__(self, scalar: Any) -> RigidBodyState:
        k = float(scalar)
        return RigidBodyState(
            self.position * k, self.velocity * k, self.orientation.scaleRotation(k), self.angularVelocity * k
        )

    def __neg__(self) -> RigidBodyState:
        return RigidBodyState(
            -self.position, -self.velocity, self.orientation.conjugate(), -self.angularVelocity
        )

    def __str__(self) -> str:
        return (
            f" {self.position:>10.3f} {self.velocity:>10.4f} {self.orientation:>11.7f} "
            f"{self.angularVelocity:>9.4f}"
        )


class RigidBodyStateDerivative(_Fields):
    """Rate of a :class:`RigidBodyState`.

    ``velocity`` and ``acceleration`` are global; ``angularVelocity`` is the **global**
    angular velocity (it drives the orientation); ``angularAccel`` is the body-frame
    rate of the body angular velocity. ``d * dt`` gives a :class:`RigidBodyState`
    increment; ``d + d``, ``d / k`` and ``dt * d`` work as in MAPLEAF.
    """

    __slots__ = ("acceleration", "angularAccel", "angularVelocity", "velocity")
    _names = ("velocity", "acceleration", "angularVelocity", "angularAccel")

    def __init__(self, velocity: Any, acceleration: Any, angularVelocity: Any, angularAccel: Any) -> None:
        self.velocity = _vector(velocity, "velocity")
        self.acceleration = _vector(acceleration, "acceleration")
        self.angularVelocity = _vector(angularVelocity, "angularVelocity", AngularVelocity)
        self.angularAccel = _vector(angularAccel, "angularAccel", AngularVelocity)

    def __add__(self, other: Any) -> RigidBodyStateDerivative:
        if not isinstance(other, RigidBodyStateDerivative):
            return NotImplemented
        return RigidBodyStateDerivative(*(getattr(self, name) + getattr(other, name) for name in self._names))

    def __mul__(self, timeStep: Any) -> RigidBodyState:
        """The increment over ``timeStep``: a :class:`RigidBodyState`."""
        dt = float(timeStep)
        return RigidBodyState(
            self.velocity * dt,
            self.acceleration * dt,
            (self.angularVelocity * dt).toQuaternion(),
            self.angularAccel * dt,
        )

    __rmul__ = __mul__

    def __truediv__(self, scalar: Any) -> RigidBodyStateDerivative:
        k = float(scalar)
        return RigidBodyStateDerivative(*(getattr(self, name) / k for name in self._names))


class RigidBodyState_3DoF(_Fields):
    """A point-mass state: position and velocity, global frame.

    >>> s = RigidBodyState_3DoF(Vector(0, 0, 0), Vector(1, 2, 3))
    >>> (s * 2).velocity, (-s).velocity
    (Vector(2.0, 4.0, 6.0), Vector(-1.0, -2.0, -3.0))
    """

    __slots__ = ("position", "velocity")
    _names = ("position", "velocity")

    def __init__(self, position: Any, velocity: Any) -> None:
        self.position = _vector(position, "position")
        self.velocity = _vector(velocity, "velocity")

    def __add__(self, other: Any) -> RigidBodyState_3DoF:
        if not isinstance(other, RigidBodyState_3DoF):
            return NotImplemented
        return RigidBodyState_3DoF(self.position + other.position, self.velocity + other.velocity)

    def __mul__(self, scalar: Any) -> RigidBodyState_3DoF:
        k = float(scalar)
        return RigidBodyState_3DoF(self.position * k, self.velocity * k)

    def __neg__(self) -> RigidBodyState_3DoF:
        return RigidBodyState_3DoF(-self.position, -self.velocity)

    def __str__(self) -> str:
        return f" {self.position:>10.3f} {self.velocity:>10.4f}"


class RigidBodyStateDerivative_3DoF(_Fields):
    """Rate of a :class:`RigidBodyState_3DoF` (global frame); ``d * dt`` is a state increment."""

    __slots__ = ("acceleration", "velocity")
    _names = ("velocity", "acceleration")

    def __init__(self, velocity: Any, acceleration: Any) -> None:
        self.velocity = _vector(velocity, "velocity")
        self.acceleration = _vector(acceleration, "acceleration")

    def __add__(self, other: Any) -> RigidBodyStateDerivative_3DoF:
        if not isinstance(other, RigidBodyStateDerivative_3DoF):
            return NotImplemented
        return RigidBodyStateDerivative_3DoF(
            self.velocity + other.velocity, self.acceleration + other.acceleration
        )

    def __mul__(self, timeStep: Any) -> RigidBodyState_3DoF:
        dt = float(timeStep)
        return RigidBodyState_3DoF(self.velocity * dt, self.acceleration * dt)

    __rmul__ = __mul__

    def __truediv__(self, scalar: Any) -> RigidBodyStateDerivative_3DoF:
        k = float(scalar)
        return RigidBodyStateDerivative_3DoF(self.velocity / k, self.acceleration / k)


# ---------------------------------------------------------------------- core states
def core_state(state: Any) -> Any:
    """The core state of a MAPLEAF-style state (or of anything with the same attributes).

    A state with an ``orientation`` gives a :class:`rigidmotion.states.RigidBodyState`
    (orientation normalized), otherwise a :class:`rigidmotion.states.RigidBodyState3DoF`.

    >>> core_state(RigidBodyState_3DoF(Vector(0, 0, 1), Vector(2, 0, 0)))
    RigidBodyState3DoF(position=Vector(0.0, 0.0, 1.0), velocity=Vector(2.0, 0.0, 0.0))
    """
    if isinstance(state, _CoreState | _CoreState3DoF):
        return state
    position = core_vector(state.position, "position")
    velocity = core_vector(state.velocity, "velocity")
    try:
        orientation = state.orientation
    except AttributeError:
        return _CoreState3DoF(position, velocity)
    return _CoreState(
        position,
        velocity,
        core_quaternion(orientation, "orientation"),
        core_vector(state.angularVelocity, "angularVelocity"),
    )


def from_core_state(state: Any) -> Any:
    """The MAPLEAF-style state of a core rigid-body state.

    >>> from_core_state(_CoreState3DoF())
    RigidBodyState_3DoF(Vector(0.0, 0.0, 0.0), Vector(0.0, 0.0, 0.0))
    """
    if isinstance(state, _CoreState):
        return RigidBodyState(
            Vector._fromCore(state.position),
            Vector._fromCore(state.velocity),
            Quaternion._fromCore(state.orientation),
            AngularVelocity._fromCore(state.angular_velocity),
        )
    if isinstance(state, _CoreState3DoF):
        return RigidBodyState_3DoF(Vector._fromCore(state.position), Vector._fromCore(state.velocity))
    raise InvalidTypeError(f"expected a rigidmotion RigidBodyState or RigidBodyState3DoF, got {state!r}")


def interpolateRigidBodyStates(state1: Any, state2: Any, state1Weight: float) -> Any:
    """The state between ``state1`` (weight 1) and ``state2`` (weight 0).

    Vectors are weighted ``w * s1 + (1 - w) * s2``; the orientation is interpolated
    along the shortest rotation with the **same** weight (MAPLEAF reversed it for the
    orientation). States without an orientation give a :class:`RigidBodyState_3DoF`.

    >>> import math
    >>> a = RigidBodyState(Vector(0, 0, 0))
    >>> b = RigidBodyState(Vector(4, 0, 0), orientation=Quaternion(axisOfRotation=Vector(0, 0, 1), angle=1.0))
    >>> mid = interpolateRigidBodyStates(a, b, 0.75)
    >>> mid.position.X, round(mid.orientation.rotationAngle(), 12)
    (1.0, 0.25)
    """
    weight = finite_float(state1Weight, "state1Weight")
    return from_core_state(interpolate_states(core_state(state1), core_state(state2), 1.0 - weight))
