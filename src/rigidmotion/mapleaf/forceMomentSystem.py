"""MAPLEAF's ``ForceMomentSystem``: a force at a location plus a moment.

Moving and adding systems (``getAt``, ``+``, ``-``) are done here on plain floats with
the core's formulas (:meth:`rigidmotion.forces.ForceMomentSystem.at`), for speed.

**The location at the body, as in MAPLEAF.** MAPLEAF's rigid bodies ignore
``location``: they take ``force`` and ``moment`` as acting at the CG. MAPLEAF's own
models rely on it: its rocket moves every component force to the CG itself, and its
launch rail then returns ``ForceMomentSystem(F)`` (at the origin) meaning "no moment".
:func:`coreAtCG` is the conversion the bodies use, and keeps that meaning by default;
``honourLocation=True`` is the corrected behaviour of the core (the system is moved
from ``location`` to the CG, ``M = moment + (location - CG) x F``).

>>> fms = ForceMomentSystem(Vector(0, 0, 10), location=Vector(1, 0, 0))
>>> fms.getAt(Vector(0, 0, 0)).moment
Vector(0.0, -10.0, 0.0)
"""

from __future__ import annotations

from typing import Any

from ..forces import ForceMomentSystem as _CoreForceMomentSystem
from ..vector import Vector as _CoreVector
from .vectors import Vector, core_vector

__all__ = ["ForceMomentSystem", "coreAtCG"]

_new_object = object.__new__
_new_tuple = tuple.__new__


def _compat_vector(value: Any, name: str) -> Vector:
    if type(value) is Vector or isinstance(value, Vector):
        return value
    return Vector._fromCore(core_vector(value, name))


def _zero() -> Vector:
    """A new zero :class:`Vector` (the default location and moment)."""
    result = _new_object(Vector)
    result.X = result.Y = result.Z = 0.0
    return result


def _make(force: Vector, location: Vector, moment: Vector) -> ForceMomentSystem:
    result = _new_object(ForceMomentSystem)
    result.force, result.location, result.moment = force, location, moment
    return result


class ForceMomentSystem:
    """A force (N) applied at ``location`` (m) plus a pure ``moment`` (N m), in one frame.

    Parameters
    ----------
    force : Vector
    location : Vector, optional
        Default: the origin.
    moment : Vector, optional
        Default: zero.

    Examples
    --------
    >>> a = ForceMomentSystem(Vector(1, 0, 0))
    >>> b = ForceMomentSystem(Vector(0, 1, 0), location=Vector(1, 0, 0))
    >>> print(a + b)
    Force=(1.0 1.0 0.0) At=(0.0 0.0 0.0) + Moment=(0.0 0.0 1.0)
    """

    __slots__ = ("force", "location", "moment")

    def __init__(self, force: Any, location: Any = None, moment: Any = None) -> None:
        # The given Vectors themselves are kept (not copies), as in MAPLEAF.
        self.force = force if type(force) is Vector else _compat_vector(force, "force")
        if location is None:
            self.location = _zero()
        else:
            self.location = location if type(location) is Vector else _compat_vector(location, "location")
        if moment is None:
            self.moment = _zero()
        else:
            self.moment = moment if type(moment) is Vector else _compat_vector(moment, "moment")

    def _core(self) -> _CoreForceMomentSystem:
        return _CoreForceMomentSystem(
            core_vector(self.force, "force"),
            core_vector(self.location, "location"),
            core_vector(self.moment, "moment"),
        )

    @classmethod
    def _fromCore(cls, core: _CoreForceMomentSystem) -> ForceMomentSystem:
        result = _new_object(cls)
        result.force, result.location, result.moment = (Vector._fromCore(v) for v in core)
        return result

    def _momentAt(self, point: Vector) -> Vector:
        """``moment + (location - point) x force`` (the core's ``at`` formula, on floats)."""
        force, location, moment = self.force, self.location, self.moment
        ax, ay, az = location.X - point.X, location.Y - point.Y, location.Z - point.Z
        fx, fy, fz = force.X, force.Y, force.Z
        result = _new_object(Vector)
        result.X = moment.X + (ay * fz - az * fy)
        result.Y = moment.Y + (az * fx - ax * fz)
        result.Z = moment.Z + (ax * fy - ay * fx)
        return result

    def getAt(self, newLocation: Any) -> ForceMomentSystem:
        """The equivalent system applied at ``newLocation``: same force, moment adjusted."""
        point = _compat_vector(newLocation, "newLocation")
        return _make(self.force, point, self._momentAt(point))

    def __add__(self, other: Any) -> Any:
        """The sum, expressed at ``self.location``.

        ``self.moment + other._momentAt(self.location)`` and ``self.force + other.force``,
        in one pass on the floats (the same operations in the same order).
        """
        if not isinstance(other, ForceMomentSystem):
            return NotImplemented
        location, force, moment = self.location, other.force, other.moment
        there = other.location
        ax, ay, az = there.X - location.X, there.Y - location.Y, there.Z - location.Z
        fx, fy, fz = force.X, force.Y, force.Z
        mine, own = self.moment, self.force
        total_moment = _new_object(Vector)
        total_moment.X = mine.X + (moment.X + (ay * fz - az * fy))
        total_moment.Y = mine.Y + (moment.Y + (az * fx - ax * fz))
        total_moment.Z = mine.Z + (moment.Z + (ax * fy - ay * fx))
        total_force = _new_object(type(own))
        total_force.X = own.X + fx
        total_force.Y = own.Y + fy
        total_force.Z = own.Z + fz
        return _make(total_force, location, total_moment)

    def __neg__(self) -> ForceMomentSystem:
        return _make(-self.force, self.location, -self.moment)

    def __sub__(self, other: Any) -> Any:
        if not isinstance(other, ForceMomentSystem):
            return NotImplemented
        return self + (-other)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ForceMomentSystem):
            return False
        return self.force == other.force and self.location == other.location and self.moment == other.moment

    def __ne__(self, other: object) -> bool:
        return not self == other

    __hash__ = None  # type: ignore[assignment]  # mutable, so unhashable

    def __str__(self) -> str:
        return f"Force=({self.force}) At=({self.location}) + Moment=({self.moment})"

    def __repr__(self) -> str:
        return f"ForceMomentSystem({self.force!r}, location={self.location!r}, moment={self.moment!r})"

    def __reduce__(self) -> tuple[Any, ...]:
        return (ForceMomentSystem, (self.force, self.location, self.moment))


def coreAtCG(value: Any, CG: Any, honourLocation: bool = False) -> _CoreForceMomentSystem:
    """The core system a 6-DoF body integrates, for a force callback's result ``value``.

    Parameters
    ----------
    value : ForceMomentSystem
        This layer's system (a core ``ForceMomentSystem`` is returned unchanged).
    CG : Vector
        The body's CG at this evaluation, body frame, m.
    honourLocation : bool
        False (default, MAPLEAF): ``force`` and ``moment`` act at the CG whatever
        ``location`` says, so ``ForceMomentSystem(F)`` has no moment. True: the
        system is moved from ``location`` to the CG (the core's behaviour).

    >>> rail = ForceMomentSystem(Vector(0, 0, 10))  # at the origin: "no moment" in MAPLEAF
    >>> coreAtCG(rail, Vector(0, 0, -1)).at(_CoreVector(0, 0, -1)).moment
    Vector(0.0, 0.0, 0.0)
    >>> coreAtCG(rail, Vector(1, 0, 0), honourLocation=True).at(_CoreVector(1, 0, 0)).moment
    Vector(0.0, 10.0, 0.0)
    """
    if isinstance(value, _CoreForceMomentSystem):
        return value
    force, moment = value.force, value.moment
    point = value.location if honourLocation else CG
    if type(point) is not _CoreVector:  # the bodies pass the core inertia's CG, a core Vector
        point = core_vector(point, "location" if honourLocation else "CG")
    fx, fy, fz, mx, my, mz = force.X, force.Y, force.Z, moment.X, moment.Y, moment.Z
    total = fx + fy + fz + mx + my + mz if type(fx) is float else None
    if (
        type(fy) is float and type(fz) is float and type(mx) is float and type(my) is float
        and type(mz) is float and total is not None and total - total == 0.0
    ):  # fmt: skip
        # Six finite floats: the core values' invariants hold, so they are built as the
        # tuples they are (the core Vector and ForceMomentSystem are tuples), without
        # their constructors' checks. Called once per stage of every step.
        return _new_tuple(
            _CoreForceMomentSystem,
            (_new_tuple(_CoreVector, (fx, fy, fz)), point, _new_tuple(_CoreVector, (mx, my, mz))),
        )
    return _CoreForceMomentSystem(_CoreVector(fx, fy, fz), point, _CoreVector(mx, my, mz))  # checked, named
