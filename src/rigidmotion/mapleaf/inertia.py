"""MAPLEAF's ``Inertia``: principal moments ``MOI`` about a point, CG and mass.

MAPLEAF's attributes are plain and mutable. :meth:`Inertia._core` turns one into a
:class:`rigidmotion.inertia.Inertia` (full tensor about the CG, validated), which is
what the bodies integrate with; a ``MOI`` given about a point other than the CG is
moved to the CG there (MAPLEAF ignored ``MOICentroidLocation``).

Combination keeps every operand (MAPLEAF dropped one equal to ``self``) and never
changes the list it is given. Its parallel-axis terms ``m (|d|^2 I - d d^T)`` are the
core's (:func:`rigidmotion.forcemodels.formulas.parallel_axis`); the products of
inertia that offsets produce are kept with the result and used by the bodies, though
``MOI`` shows only the diagonal, as in MAPLEAF. The sums are done here rather than by
:meth:`rigidmotion.inertia.Inertia.combine` because MAPLEAF models contain point
masses (zero ``MOI``) and massless parts, which a core ``Inertia`` cannot represent.

>>> a = Inertia(Vector(1, 1, 1), Vector(0, 0, 1), 2.0)
>>> b = Inertia(Vector(1, 1, 1), Vector(0, 0, -1), 2.0)
>>> total = a + b
>>> total.mass, total.CG, total.MOI
(4.0, Vector(0.0, 0.0, 0.0), Vector(6.0, 6.0, 2.0))
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._validation import finite_float
from ..errors import InvalidTypeError, InvalidValueError, MassPropertiesError
from ..forcemodels.formulas import parallel_axis
from ..inertia import Inertia as _CoreInertia
from .vectors import Vector, core_vector

__all__ = ["Inertia"]

_new_object = object.__new__


def _compat_vector(value: Any, name: str) -> Vector:
    if isinstance(value, Vector):
        return value
    return Vector._fromCore(core_vector(value, name))


# The 6 unique entries of a symmetric tensor in the core's order (that of
# rigidmotion.forcemodels.formulas.parallel_axis): xx, xy, xz, yy, yz, zz.
_Tensor = tuple[float, float, float, float, float, float]


def _matrix(t: _Tensor) -> np.ndarray:
    xx, xy, xz, yy, yz, zz = t
    return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


class Inertia:
    """Mass properties as in MAPLEAF.

    Parameters
    ----------
    MOI : Vector
        Principal moments ``(Ixx, Iyy, Izz)`` about body axes through
        ``MOICentroidLocation``, kg m^2.
    CG : Vector
        Centre of gravity, body frame, m.
    mass : float
        kg.
    MOICentroidLocation : Vector, optional
        The point the moments are about (default: the CG, the same object).
    physical : bool, keyword-only
        False (default, MAPLEAF's behaviour): any positive-definite tensor is accepted,
        also moments that violate the triangle inequality ``I1 + I2 >= I3`` (no real
        mass distribution has them). True: the core's check of a real mass
        distribution applies when the inertia is used (a
        :class:`~rigidmotion.errors.MassPropertiesError` otherwise). A combination is
        physical when every part is.

    Examples
    --------
    >>> i = Inertia(Vector(2, 2, 1), Vector(0, 0, 0), 5.0)
    >>> print(i)
    MOI=(2.0 2.0 1.0) calculated about CG=(0.0 0.0 0.0); Mass=5.0
    """

    def __init__(
        self, MOI: Any, CG: Any, mass: float, MOICentroidLocation: Any = None, *, physical: bool = False
    ) -> None:
        if physical is not False and physical is not True:
            raise InvalidTypeError(f"physical must be True or False, got {physical!r}")
        self.physical = physical
        # The given Vectors themselves are kept (not copies), as in MAPLEAF.
        self.MOI = MOI if type(MOI) is Vector else _compat_vector(MOI, "MOI")
        self.CG = CG if type(CG) is Vector else _compat_vector(CG, "CG")
        if not (type(mass) is float and mass - mass == 0.0):  # checked, but for the int 0 of MAPLEAF's motors
            mass = 0.0 if type(mass) is int and mass == 0 else finite_float(mass, "mass")
        self.mass = mass
        if MOICentroidLocation is None:
            self.MOICentroidLocation = self.CG
        elif type(MOICentroidLocation) is Vector:
            self.MOICentroidLocation = MOICentroidLocation
        else:
            self.MOICentroidLocation = _compat_vector(MOICentroidLocation, "MOICentroidLocation")
        self._full: tuple[Any, _Tensor] | None = None

    # ------------------------------------------------------------------ conversion
    def _snapshot(self) -> tuple[Any, ...]:
        """The values of the (mutable) attributes, flat: equal snapshots, equal mass properties."""
        moi, cg, point = self.MOI, self.CG, self.MOICentroidLocation
        try:
            return (moi.X, moi.Y, moi.Z, cg.X, cg.Y, cg.Z, self.mass, point.X, point.Y, point.Z)
        except AttributeError:  # an attribute replaced by a non-Vector (converted when used)
            return (*moi, *cg, self.mass, *point)

    def _tensorAboutCentroid(self) -> _Tensor:
        """The tensor about ``MOICentroidLocation`` (diagonal unless from a combination)."""
        full = self._full
        if full is not None and full[0] == self._snapshot():
            return full[1]
        moi = self.MOI
        return (float(moi[0]), 0.0, 0.0, float(moi[1]), 0.0, float(moi[2]))

    def _cacheKey(self) -> tuple[Any, ...]:
        """Everything :meth:`_core` depends on (equal keys give equal core inertias)."""
        full = self._full
        snapshot = self._snapshot()
        if full is not None and full[0] == snapshot:
            return (*snapshot, self.physical, full[1])
        return (*snapshot, self.physical)

    def _core(self) -> _CoreInertia:
        """The core :class:`~rigidmotion.inertia.Inertia` (tensor moved to the CG, validated)."""
        cg = core_vector(self.CG, "CG")
        point = core_vector(self.MOICentroidLocation, "MOICentroidLocation")
        full = self._full
        physical = self.physical
        if point == cg and (full is None or full[0] != self._snapshot()):
            return _CoreInertia(self.mass, cg, tuple(core_vector(self.MOI, "MOI")), physical=physical)
        tensor = self._tensorAboutCentroid()
        if point != cg:
            shift = parallel_axis(self.mass, *(point - cg))
            tensor = tuple(a - b for a, b in zip(tensor, shift, strict=True))
        return _CoreInertia(self.mass, cg, _matrix(tensor), physical=physical)

    @classmethod
    def _fromCore(cls, core: _CoreInertia) -> Inertia:
        moments, cg = Vector._fromCore(core.moments), Vector._fromCore(core.cg)
        result = cls(moments, cg, core.mass, physical=core.physical)
        t = core.tensor_tuple
        result._full = (result._snapshot(), (t[0], t[1], t[2], t[4], t[5], t[8]))
        return result

    # ------------------------------------------------------------------ combination
    def checkDefinedAboutCG(self, inertiasList: Any) -> None:
        """Raise a ValueError if an inertia in the list has its MOI about a point other than its CG."""
        for inertia in inertiasList:
            if inertia.MOICentroidLocation != inertia.CG:
                raise InvalidValueError(
                    f"At least one of the inertias to be added has an MOI not defined about its CG: {inertia}"
                )

    def _operands(self, inertiasList: Any) -> list[Inertia]:
        """The list plus ``self`` unless ``self`` itself (not an equal object) is in it."""
        parts = list(inertiasList)
        for part in parts:
            if not isinstance(part, Inertia):
                raise InvalidTypeError(f"can only combine Inertia objects, got {part!r}")
        if not any(part is self for part in parts):
            parts.append(self)
        self.checkDefinedAboutCG(parts)
        return parts

    def combineInertiasAboutPoint(self, inertiasList: Any, Point: Any) -> Inertia:
        """``self`` and the inertias in the list combined, with the MOI about ``Point``.

        The list is not changed.

        >>> a = Inertia(Vector(1, 1, 1), Vector(0, 0, 0), 1.0)
        >>> a.combineInertiasAboutPoint([], Vector(0, 0, 2)).MOI
        Vector(5.0, 5.0, 1.0)
        """
        return _combined(self._operands(inertiasList), _compat_vector(Point, "Point"))

    def combineInertias(self, inertiasList: Any) -> Inertia:
        """``self`` and the inertias in the list combined about their common CG.

        The list is not changed; operands equal to ``self`` all count.
        """
        return _combined(self._operands(inertiasList), None)

    def __add__(self, other: Any) -> Any:
        if not isinstance(other, Inertia):
            return NotImplemented
        parts = [self, other]
        self.checkDefinedAboutCG(parts)
        return _combined(parts, None)

    # ------------------------------------------------------------------ protocol
    def __str__(self) -> str:
        if self.MOICentroidLocation == self.CG:
            return f"MOI=({self.MOI}) calculated about CG=({self.CG}); Mass={self.mass}"
        return (
            f"MOI=({self.MOI}) calculated about non-CG Point=({self.MOICentroidLocation}); "
            f"CG=({self.CG}); Mass={self.mass}"
        )

    def __repr__(self) -> str:
        flag = ", physical=True" if self.physical else ""
        return (
            f"Inertia({self.MOI!r}, {self.CG!r}, {self.mass!r}, "
            f"MOICentroidLocation={self.MOICentroidLocation!r}{flag})"
        )

    def __eq__(self, other: object) -> bool:
        try:
            return (
                self.MOI == other.MOI  # type: ignore[attr-defined]
                and self.MOICentroidLocation == other.MOICentroidLocation  # type: ignore[attr-defined]
                and self.mass == other.mass  # type: ignore[attr-defined]
                and self.CG == other.CG  # type: ignore[attr-defined]
            )
        except AttributeError:
            return False

    __hash__ = None  # type: ignore[assignment]  # mutable, so unhashable


def _combined(parts: list[Inertia], point: Vector | None) -> Inertia:
    """Total mass, CG and tensor of ``parts`` (each about its CG), about ``point`` or the CG."""
    total = mx = my = mz = 0.0
    centres = []
    for part in parts:
        mass = part.mass
        if not (type(mass) is float and mass - mass == 0.0):  # not a finite float: checked
            mass = finite_float(mass, "mass")
        if mass < 0.0:
            raise MassPropertiesError(f"every mass must be >= 0, got {mass!r} in {part}")
        cg = part.CG
        if type(cg) is not Vector:
            cg = _compat_vector(cg, "CG")
        cx, cy, cz = cg.X, cg.Y, cg.Z
        centres.append((part, mass, cx, cy, cz))
        total += mass
        mx, my, mz = mx + cx * mass, my + cy * mass, mz + cz * mass
    cg = _new_object(Vector)
    if total > 0.0:
        cg.X, cg.Y, cg.Z = mx / total, my / total, mz / total
    else:
        cg.X = cg.Y = cg.Z = 0.0
    about = cg if point is None else _compat_vector(point, "Point")
    px, py, pz = about.X, about.Y, about.Z
    txx = txy = txz = tyy = tyz = tzz = 0.0
    physical = True
    for part, mass, cx, cy, cz in centres:
        if part._full is None:  # plain principal moments (the common case): no snapshot to check
            moi = part.MOI
            oxx, oxy, oxz, oyy, oyz, ozz = float(moi[0]), 0.0, 0.0, float(moi[1]), 0.0, float(moi[2])
        else:
            oxx, oxy, oxz, oyy, oyz, ozz = part._tensorAboutCentroid()
        sxx, sxy, sxz, syy, syz, szz = parallel_axis(mass, px - cx, py - cy, pz - cz)
        txx += oxx + sxx
        txy += oxy + sxy
        txz += oxz + sxz
        tyy += oyy + syy
        tyz += oyz + syz
        tzz += ozz + szz
        physical = physical and part.physical
    # Built directly: every value is a finite float computed above (Inertia.__init__'s checks hold).
    moments = _new_object(Vector)
    moments.X, moments.Y, moments.Z = txx, tyy, tzz
    result = _new_object(Inertia)
    result.physical = physical
    result.MOI, result.CG, result.mass = moments, cg, total
    result.MOICentroidLocation = cg if point is None else about
    result._full = (result._snapshot(), (txx, txy, txz, tyy, tyz, tzz))
    return result
