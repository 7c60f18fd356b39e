"""Constraints on a body's motion: a launch rail (any straight guide).

A body on a :class:`LaunchRail` moves along the rail's axis only: the rail takes the
components of the applied force across it (its normal reaction), the lugs' Coulomb
friction acts along it, a stop at the start holds the body until the push along the
rail exceeds the weight's component and the friction, and the rail's reaction
moments hold the attitude (the body rates are zero on the rail and stay zero). The
formula is :func:`rigidmotion.bodies.kernels.rail_acceleration`, shared with the
compiled engine. The body leaves the rail when it has travelled ``length`` along it
(the aft rail lug clears the rail's upper end):
:class:`~rigidmotion.simulation.events.RailExit` is that event.
"""

from __future__ import annotations

from typing import Any

from .._validation import non_negative_float, positive_float
from ..errors import InvalidValueError
from ..vector import Vector, as_vector
from .kernels import rail_acceleration

__all__ = ["LaunchRail"]

_new = tuple.__new__


class LaunchRail:
    """A straight rail: direction, guided travel, start point and friction (immutable).

    Parameters
    ----------
    direction : Vector
        The rail's axis, global frame, pointing up the rail (normalized here; non-zero).
    length : float
        Guided travel, m: how far the body moves along the rail before its last (aft)
        lug clears the upper end (> 0).
    origin : Vector
        The body's CG position at the start of the rail, global frame, m.
    friction : float
        Coulomb friction coefficient of the lugs on the rail (>= 0).

    Examples
    --------
    >>> rail = LaunchRail(Vector(0, 0, 1), 2.0)
    >>> rail.acceleration(0.0, 0.0, -9.8, (0.0,) * 6)   # resting on the stop
    (0.0, 0.0, 0.0)
    """

    __slots__ = ("direction", "friction", "length", "origin")

    def __init__(self, direction: Any, length: float, origin: Any = Vector(0.0, 0.0, 0.0),
                 friction: float = 0.0) -> None:  # fmt: skip
        axis = as_vector(direction, "direction")
        if axis.norm() == 0.0:
            raise InvalidValueError("the rail direction must be a non-zero vector, got (0, 0, 0)")
        object.__setattr__(self, "direction", axis.normalized())
        object.__setattr__(self, "length", positive_float(length, "length"))
        object.__setattr__(self, "origin", as_vector(origin, "origin"))
        object.__setattr__(self, "friction", non_negative_float(friction, "friction"))

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"LaunchRail is immutable; cannot set {name!r}")

    def __repr__(self) -> str:
        return (f"LaunchRail({self.direction!r}, {self.length!r}, origin={self.origin!r}, "
                f"friction={self.friction!r})")  # fmt: skip

    def acceleration(self, ax: float, ay: float, az: float, s: Any) -> tuple[float, float, float]:
        """The guided acceleration for the free acceleration ``a`` at flat state ``s`` (global).

        Only ``s[0:6]``, position and velocity, may be read: the rest of ``s`` is the array
        being integrated, the physical state (quaternion, rates) or the attitude chart's
        (``theta``, rates), depending on the body's path (``FusedRates.rates``).
        """
        ux, uy, uz = self.direction
        ox, oy, oz = self.origin
        speed = s[3] * ux + s[4] * uy + s[5] * uz
        travel = (s[0] - ox) * ux + (s[1] - oy) * uy + (s[2] - oz) * uz
        return rail_acceleration(ax, ay, az, ux, uy, uz, speed, travel, self.friction)

    def check_start(self, state: Any) -> None:
        """Raise InvalidValueError unless ``state`` can start on the rail (velocity along it, no rotation)."""
        rigid = getattr(state, "rigid_body", state)
        v = rigid.velocity
        along = v.dot(self.direction)
        across = (v - self.direction * along).norm()
        if across > 1e-9 * max(1.0, v.norm()):  # round-off of a velocity given along the rail
            raise InvalidValueError(f"a body starting on the rail must move along it; its velocity {v!r} "
                                    f"has {across:.6g} m/s across the rail {self.direction!r}")  # fmt: skip
        w = getattr(rigid, "angular_velocity", None)
        if w is not None and any(c != 0.0 for c in w):
            raise InvalidValueError(
                f"a body on a rail cannot rotate; its angular velocity is {w!r}, not zero"
            )
