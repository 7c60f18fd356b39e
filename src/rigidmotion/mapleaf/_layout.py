"""Flat-array layouts of MAPLEAF-style states, for the compatible integrators (private).

A layout turns a MAPLEAF-style value (a number, a Vector, a 3-DoF or 6-DoF state,
or a StateList of those) into a flat list of floats, rebuilds values from such a
list, and flattens the derivative objects that MAPLEAF derivative functions return.

6-DoF states use the core bodies' layout and attitude chart (:mod:`rigidmotion.bodies.layout`):
the orientation is ``q0 * exp(theta)`` with ``q0`` the orientation at the start of
the step and ``theta`` a body-frame rotation vector that starts at zero, integrated
with ``d(theta)/dt = Jr(theta)^-1 omega_body``. The derivative's ``angularVelocity``
(MAPLEAF: global frame) is rotated into the body frame first. The flat layout of a
6-DoF state is position (3), velocity (3), theta (3), body rates (3).
"""

from __future__ import annotations

from numbers import Real
from typing import Any

from ..bodies.kernels import chart_rate, rotate, rotate_inverse
from ..bodies.layout import (
    CHART_SIZE_SIX_DOF,
    PHYSICAL_SIZE_SIX_DOF,
    SIZE_THREE_DOF,
    chart_from_physical,
    physical_from_chart,
)
from ..errors import CallbackError, InvalidTypeError
from ..quaternion import Quaternion as _CoreQuaternion
from ._statelist import StateList
from .quaternion import Quaternion
from .RigidBodyStates import (
    RigidBodyState,
    RigidBodyState_3DoF,
    RigidBodyStateDerivative,
    RigidBodyStateDerivative_3DoF,
)
from .vectors import AngularVelocity, Vector, core_vector

__all__ = ["layout_for"]

_new_object = object.__new__


def _xyz(value: Any, what: str) -> tuple[float, float, float]:
    """Three floats of a vector-like derivative field, or a CallbackError."""
    try:
        return value.X, value.Y, value.Z
    except AttributeError:
        try:
            x, y, z = value
        except (TypeError, ValueError):
            raise CallbackError(f"the derivative's {what} must be a Vector, got {value!r}") from None
        return x, y, z


def _compat(kind: type, values: Any) -> Any:
    result = _new_object(kind)
    result.X, result.Y, result.Z = values
    return result


def _field(derivative: Any, name: str, kind: str) -> Any:
    try:
        return getattr(derivative, name)
    except AttributeError:
        raise CallbackError(
            f"the derivative function must return a {kind} (with .{name}) for this state variable, got "
            f"{derivative!r} ({type(derivative).__name__})"
        ) from None


class _Number:
    """A number: one value."""

    size = 1
    groups = ("default",)

    def flatten(self, value: Any, out: list[float]) -> None:
        out.append(float(value))

    def build(self, y: list[float], i: int) -> float:
        return y[i]

    def rate(self, derivative: Any, y: list[float], i: int, out: list[float]) -> None:
        if not isinstance(derivative, Real) or isinstance(derivative, bool):
            raise CallbackError(f"the derivative of a number must be a number, got {derivative!r}")
        out.append(float(derivative))

    def derivative(self, average: list[float], i: int) -> float:
        return average[i]


class _Vector:
    """A Vector (or AngularVelocity): three values."""

    size = 3
    groups = ("default",) * 3

    def __init__(self, kind: type) -> None:
        self.kind = kind

    def flatten(self, value: Any, out: list[float]) -> None:
        out.extend(core_vector(value, "state variable"))

    def build(self, y: list[float], i: int) -> Any:
        return _compat(self.kind, y[i : i + 3])

    def rate(self, derivative: Any, y: list[float], i: int, out: list[float]) -> None:
        out.extend(_xyz(derivative, "value"))

    def derivative(self, average: list[float], i: int) -> Any:
        return _compat(self.kind, average[i : i + 3])


class _State3DoF:
    """A RigidBodyState_3DoF: position, velocity."""

    size = SIZE_THREE_DOF
    groups = ("default",) * SIZE_THREE_DOF

    def flatten(self, value: Any, out: list[float]) -> None:
        out.extend(core_vector(value.position, "position"))
        out.extend(core_vector(value.velocity, "velocity"))

    def build(self, y: list[float], i: int) -> RigidBodyState_3DoF:
        result = _new_object(RigidBodyState_3DoF)
        result.position = _compat(Vector, y[i : i + 3])
        result.velocity = _compat(Vector, y[i + 3 : i + 6])
        return result

    def rate(self, derivative: Any, y: list[float], i: int, out: list[float]) -> None:
        out.extend(_xyz(_field(derivative, "velocity", "RigidBodyStateDerivative_3DoF"), "velocity"))
        out.extend(_xyz(_field(derivative, "acceleration", "RigidBodyStateDerivative_3DoF"), "acceleration"))

    def derivative(self, average: list[float], i: int) -> RigidBodyStateDerivative_3DoF:
        return RigidBodyStateDerivative_3DoF(
            _compat(Vector, average[i : i + 3]), _compat(Vector, average[i + 3 : i + 6])
        )


class _State6DoF:
    """A RigidBodyState on the attitude chart of the current step (see the module docstring)."""

    size = CHART_SIZE_SIX_DOF
    groups = ("default",) * 6 + ("rotation",) * 6

    def __init__(self) -> None:
        self.q0 = [1.0, 0.0, 0.0, 0.0]

    def flatten(self, value: Any, out: list[float]) -> None:
        p, v, orientation, w = value.position, value.velocity, value.orientation, value.angularVelocity
        if type(p) is type(v) is Vector and type(orientation) is Quaternion and isinstance(w, Vector):
            # the common case: this layer's values (finite floats), read directly
            physical = [p.X, p.Y, p.Z, v.X, v.Y, v.Z, *orientation._core().unit(), w.X, w.Y, w.Z]
            chart = [0.0] * CHART_SIZE_SIX_DOF
            chart_from_physical(physical, chart, self.q0)
            out.extend(chart)
            return
        if isinstance(orientation, Quaternion):
            orientation = orientation._core()
        if not isinstance(orientation, _CoreQuaternion):
            raise InvalidTypeError(
                f"a RigidBodyState's orientation must be a Quaternion, got {orientation!r}"
            )
        physical = [
            *core_vector(value.position, "position"), *core_vector(value.velocity, "velocity"),
            *orientation.unit(), *core_vector(value.angularVelocity, "angularVelocity"),
        ]  # fmt: skip
        chart = [0.0] * CHART_SIZE_SIX_DOF
        chart_from_physical(physical, chart, self.q0)
        out.extend(chart)

    def _physical(self, y: list[float], i: int) -> list[float]:
        s = [0.0] * PHYSICAL_SIZE_SIX_DOF
        physical_from_chart(y[i : i + CHART_SIZE_SIX_DOF], self.q0, s)
        return s

    def build(self, y: list[float], i: int) -> RigidBodyState:
        s = self._physical(y, i)
        result = _new_object(RigidBodyState)
        result.position = _compat(Vector, s[0:3])
        result.velocity = _compat(Vector, s[3:6])
        result.orientation = Quaternion._fromCore(tuple(s[6:10]))
        result.angularVelocity = _compat(AngularVelocity, s[10:13])
        return result

    def rate(self, derivative: Any, y: list[float], i: int, out: list[float]) -> None:
        kind = "RigidBodyStateDerivative"
        out.extend(_xyz(_field(derivative, "velocity", kind), "velocity"))
        out.extend(_xyz(_field(derivative, "acceleration", kind), "acceleration"))
        omega_global = _xyz(_field(derivative, "angularVelocity", kind), "angularVelocity")
        q = self._physical(y, i)[6:10]
        out.extend(chart_rate(*y[i + 6 : i + 9], *rotate_inverse(*q, *omega_global)))
        out.extend(_xyz(_field(derivative, "angularAccel", kind), "angularAccel"))

    def derivative(self, average: list[float], i: int) -> RigidBodyStateDerivative:
        """The mean rate over the step; the chart's mean rate is rotated to the global frame."""
        return RigidBodyStateDerivative(
            _compat(Vector, average[i : i + 3]),
            _compat(Vector, average[i + 3 : i + 6]),
            _compat(AngularVelocity, rotate(*self.q0, *average[i + 6 : i + 9])),
            _compat(AngularVelocity, average[i + 9 : i + 12]),
        )


class _List:
    """A StateList of any of the above."""

    def __init__(self, value: StateList) -> None:
        self.items = [layout_for(item) for item in value]
        self.names = dict(value.nameToIndexMap)
        self.size = sum(item.size for item in self.items)
        self.groups = tuple(group for item in self.items for group in item.groups)

    def flatten(self, value: Any, out: list[float]) -> None:
        for layout, item in zip(self.items, value, strict=True):
            layout.flatten(item, out)

    def build(self, y: list[float], i: int) -> StateList:
        values = []
        for layout in self.items:
            values.append(layout.build(y, i))
            i += layout.size
        return StateList(values, _nameToIndexMap=self.names)

    def rate(self, derivative: Any, y: list[float], i: int, out: list[float]) -> None:
        try:
            count = len(derivative)
        except TypeError:
            count = None
        if count != len(self.items):
            raise CallbackError(
                f"the derivative of a StateList of {len(self.items)} variables must be a StateList of "
                f"{len(self.items)} derivatives, got {derivative!r}"
            )
        for layout, item in zip(self.items, derivative, strict=True):
            layout.rate(item, y, i, out)
            i += layout.size

    def derivative(self, average: list[float], i: int) -> StateList:
        values = []
        for layout in self.items:
            values.append(layout.derivative(average, i))
            i += layout.size
        return StateList(values, _nameToIndexMap=self.names)


def layout_for(value: Any) -> Any:
    """The layout of a MAPLEAF-style value (raises InvalidTypeError for unsupported kinds)."""
    if isinstance(value, StateList):
        return _List(value)
    if isinstance(value, RigidBodyState):
        return _State6DoF()
    if isinstance(value, RigidBodyState_3DoF):
        return _State3DoF()
    if isinstance(value, Vector):
        return _Vector(type(value))
    if isinstance(value, Real) and not isinstance(value, bool):
        return _Number()
    if type(value).__module__.startswith("rigidmotion.") and not type(value).__module__.startswith(
        "rigidmotion.mapleaf"
    ):
        raise InvalidTypeError(
            f"got a main-API {type(value).__name__}; the MAPLEAF-compatible integrators take this layer's "
            "values: convert it with rigidmotion.mapleaf.from_core(value)"
        )
    raise InvalidTypeError(
        "the MAPLEAF-compatible integrators integrate numbers, Vectors, RigidBodyState, "
        f"RigidBodyState_3DoF and StateLists of them, got {value!r} ({type(value).__name__})"
    )
