"""The force-model protocol and the constant force and moment blocks.

A force model is a small immutable object that, given the time, the state and the
:class:`~rigidmotion.environment.LocalConditions` there, contributes

* for a 6-DoF body, a force and a couple in **body axes** and the body-frame point
  where the force acts (:meth:`ForceModel.body_terms`, or the object form
  :meth:`ForceModel.contribution`, a :class:`~rigidmotion.ForceMomentSystem`);
* for a 3-DoF body (a point mass), a force in the **global frame**
  (:meth:`ForceModel.global_terms`, or :meth:`ForceModel.global_force`).

:class:`~rigidmotion.forcemodels.CompositeForces` sums several of them into the
``forces(t, state)`` callback of a body. Gravity is *not* a force model: pass the
environment's gravity model as the body's ``gravity=`` option (see
``docs/scenarios.md``), so it is counted exactly once.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import Any, ClassVar

from ..bodies.kernels import rotate_inverse
from ..errors import InvalidTypeError, UnknownNameError
from ..forces import ForceMomentSystem
from ..states import RigidBodyState, RigidBodyState3DoF, StateList
from ..vector import ZERO, Vector, as_vector
from .formulas import air_data

__all__ = [
    "ConstantForce",
    "ConstantMoment",
    "ForceModel",
    "air_data_body",
    "air_data_global",
    "rigid_values",
]

_new = tuple.__new__
_sqrt = math.sqrt
_FRAMES = ("body", "global")

#: ``(fx, fy, fz, location, mx, my, mz)``: force, its point of application (a Vector,
#: or None for "at the CG") and a couple, body axes.
BodyTerms = tuple[float, float, float, Vector | None, float, float, float]
#: ``(ux, uy, uz, V, rho, M)``: the air velocity relative to the body (body axes for
#: 6-DoF terms, global frame for 3-DoF), the airspeed, the density and the Mach number.
AirData = tuple[float, float, float, float, float, float]


def air_data_body(s: tuple[float, ...], c: Any) -> AirData | None:
    """:data:`AirData` in body axes, ``u = q^-1 (wind - v)``, of a flat 6-DoF state (None without conditions).

    The same ``u`` as :func:`rigidmotion.aero.air_velocity_body`.
    """
    if c is None:
        return None
    w = c.wind
    ux, uy, uz = rotate_inverse(s[6], s[7], s[8], s[9], w[0] - s[3], w[1] - s[4], w[2] - s[5])
    return air_data(ux, uy, uz, c.density, c.speed_of_sound)


def air_data_global(s: tuple[float, ...], c: Any) -> AirData | None:
    """:data:`AirData` in the global frame, ``u = wind - v`` (None without conditions)."""
    if c is None:
        return None
    w = c.wind
    return air_data(w[0] - s[3], w[1] - s[4], w[2] - s[5], c.density, c.speed_of_sound)


def rigid_values(state: Any) -> tuple[float, ...]:
    """The flat values of the rigid-body part of ``state`` (13 for 6-DoF, 6 for 3-DoF).

    >>> tuple(rigid_values(RigidBodyState3DoF(velocity=Vector(1, 2, 3))))
    (0.0, 0.0, 0.0, 1.0, 2.0, 3.0)
    """
    if isinstance(state, RigidBodyState | RigidBodyState3DoF):
        return state
    if isinstance(state, StateList):
        return state.rigid_body
    raise InvalidTypeError(
        f"a force model needs a RigidBodyState, RigidBodyState3DoF or StateList, got {type(state).__name__}"
    )


def check_frame(frame: Any) -> str:
    """Validate a ``frame`` argument ("body" or "global")."""
    if frame not in _FRAMES:
        raise UnknownNameError(f"frame must be one of {list(_FRAMES)}, got {frame!r}")
    return frame


def optional_location(location: Any) -> Vector | None:
    """``None`` (at the CG) or a body-frame point as a Vector."""
    return None if location is None else as_vector(location, "location")


class ForceModel(ABC):
    """Base class of the force blocks (immutable; see the module docstring).

    Subclasses implement :meth:`body_terms` and, when they make sense for a point
    mass, :meth:`global_terms`. ``needs_attitude`` tells whether the block needs a
    6-DoF body (a body-frame quantity or a moment).
    """

    __slots__ = ()
    needs_attitude: ClassVar[bool] = False
    #: Whether the block reads the local conditions (air, wind); the composite skips
    #: computing them when no block does.
    needs_conditions: ClassVar[bool] = False
    #: Short name used for probes and messages.
    kind: ClassVar[str] = "force"

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable; cannot set {name!r}")

    def _init(self, **values: Any) -> None:
        for name, value in values.items():
            object.__setattr__(self, name, value)

    @abstractmethod
    def body_terms(self, t: float, s: tuple[float, ...], c: Any, air: AirData | None) -> BodyTerms:
        """``(fx, fy, fz, location, mx, my, mz)`` in body axes for the flat 6-DoF state ``s``.

        ``c`` are the local conditions and ``air`` the body-axis :data:`AirData` (both
        None when no block of the composite reads them). ``location`` is the
        body-frame point of application, or None for the CG.
        """

    def global_terms(
        self, t: float, s: tuple[float, ...], c: Any, air: AirData | None
    ) -> tuple[float, float, float]:
        """The global-frame force ``(fx, fy, fz)`` on a point mass with flat state ``s``.

        ``air`` is the global-frame :data:`AirData`.
        """
        raise InvalidTypeError(f"{self!r} needs a 6-DoF body (it acts in body axes or is a moment)")

    def contribution(self, t: float, state: Any, conditions: Any, cg: Vector = ZERO) -> ForceMomentSystem:
        """This block's body-frame :class:`~rigidmotion.ForceMomentSystem` (6-DoF state).

        A block acting at the CG is applied at ``cg`` (body frame).
        """
        s = rigid_values(state)
        if len(s) != RigidBodyState.size:
            raise InvalidTypeError(f"contribution() needs a 6-DoF state, got {type(state).__name__}")
        fx, fy, fz, location, mx, my, mz = self.body_terms(t, s, conditions, air_data_body(s, conditions))
        at = as_vector(cg, "cg") if location is None else location
        return ForceMomentSystem(_new(Vector, (fx, fy, fz)), location=at, moment=_new(Vector, (mx, my, mz)))

    def global_force(self, t: float, state: Any, conditions: Any) -> Vector:
        """This block's global-frame force on a point mass (3-DoF state), N."""
        s = rigid_values(state)
        return _new(Vector, self.global_terms(t, s, conditions, air_data_global(s, conditions)))


class ConstantForce(ForceModel):
    """A constant force, fixed in the body frame or in the global frame.

    Parameters
    ----------
    force : Vector
        N, in ``frame``.
    frame : {"body", "global"}
        ``"body"``: the force turns with the body (6-DoF only). ``"global"``: a fixed
        direction in the global frame, rotated into body axes for a 6-DoF body.
    location : Vector, optional
        Body-frame point of application, m (6-DoF); default the CG.

    Examples
    --------
    >>> from rigidmotion import RigidBodyState3DoF
    >>> ConstantForce(Vector(0, 0, 5), frame="global").global_force(0.0, RigidBodyState3DoF(), None)
    Vector(0.0, 0.0, 5.0)
    """

    __slots__ = ("force", "frame", "location")
    kind = "constant_force"

    def __init__(self, force: Vector, frame: str = "body", location: Vector | None = None) -> None:
        self._init(
            force=as_vector(force, "force"), frame=check_frame(frame), location=optional_location(location)
        )

    @property
    def needs_attitude(self) -> bool:  # type: ignore[override]
        return self.frame == "body" or self.location is not None

    def __repr__(self) -> str:
        return f"ConstantForce({self.force!r}, frame={self.frame!r}, location={self.location!r})"

    def body_terms(self, t: float, s: tuple[float, ...], c: Any, air: AirData | None) -> BodyTerms:
        fx, fy, fz = self.force
        if self.frame == "global":
            fx, fy, fz = _to_body(s, fx, fy, fz)
        return fx, fy, fz, self.location, 0.0, 0.0, 0.0

    def global_terms(
        self, t: float, s: tuple[float, ...], c: Any, air: AirData | None
    ) -> tuple[float, float, float]:
        if self.needs_attitude:
            return super().global_terms(t, s, c, air)
        return self.force


class ConstantMoment(ForceModel):
    """A constant couple (pure moment), fixed in the body frame or the global frame (6-DoF).

    Examples
    --------
    >>> from rigidmotion import RigidBodyState
    >>> ConstantMoment(Vector(0, 0, 2)).contribution(0.0, RigidBodyState(), None).moment
    Vector(0.0, 0.0, 2.0)
    """

    __slots__ = ("frame", "moment")
    needs_attitude = True
    kind = "constant_moment"

    def __init__(self, moment: Vector, frame: str = "body") -> None:
        self._init(moment=as_vector(moment, "moment"), frame=check_frame(frame))

    def __repr__(self) -> str:
        return f"ConstantMoment({self.moment!r}, frame={self.frame!r})"

    def body_terms(self, t: float, s: tuple[float, ...], c: Any, air: AirData | None) -> BodyTerms:
        mx, my, mz = self.moment
        if self.frame == "global":
            mx, my, mz = _to_body(s, mx, my, mz)
        return 0.0, 0.0, 0.0, None, mx, my, mz


def _to_body(s: tuple[float, ...], x: float, y: float, z: float) -> tuple[float, float, float]:
    """Global-frame components to body axes with the attitude ``s[6:10]`` of a flat state."""
    return rotate_inverse(s[6], s[7], s[8], s[9], x, y, z)
