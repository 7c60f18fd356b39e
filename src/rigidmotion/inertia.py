"""Mass properties: mass, centre of gravity and the full inertia tensor.

Conventions
-----------
``tensor`` is the inertia tensor ``J`` about the CG, in body axes, as a matrix:
``J = integral(|r|^2 I - r r^T) dm``. Its off-diagonal entries are therefore the
*negated* products of inertia: ``J[0, 1] = -integral(x y dm)``. Use
:meth:`Inertia.from_products` to give products of inertia in the positive
(``Ixy = integral(x y dm)``) convention that many data sheets use.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from ._validation import finite_float
from .errors import InvalidTypeError, InvalidValueError, MassPropertiesError, NonFiniteError
from .parallel_axis import parallel_axis
from .vector import Vector, as_vector

__all__ = ["Inertia"]

_new = tuple.__new__

# Relative tolerance for the physical-realizability checks: symmetry and the triangle
# inequalities are tested to 1e-12 of the tensor's scale (its trace), which absorbs the
# round-off of tensors computed in double precision (parallel-axis shifts, rotations)
# while rejecting any genuinely non-physical input.
_REALIZABILITY_TOLERANCE = 1e-12

# The closed-form eigenvalues (acos of a cubic's discriminant) lose up to half the
# digits when two eigenvalues nearly coincide, i.e. errors up to ~sqrt(eps) ~ 1.5e-8 of
# the trace. Within 1e-6 of the trace from the triangle-inequality boundary they are
# therefore re-checked with LAPACK.
_CLOSED_FORM_MARGIN = 1e-6


def _mass(value: Any, name: str) -> float:
    mass = finite_float(value, name)
    if mass <= 0.0:
        raise MassPropertiesError(f"{name} must be > 0, got {mass!r}")
    return mass


def _tensor_from(value: Any) -> tuple[float, ...]:
    """A 9-tuple (row major) from a 3x3 matrix or a 3-vector of principal moments."""
    if isinstance(value, str):
        raise InvalidTypeError(f"tensor must be a 3x3 matrix or 3 principal moments, got {value!r}")
    try:
        array = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidTypeError(f"tensor must be a 3x3 matrix or 3 principal moments, got {value!r}") from exc
    if array.shape == (3,):
        array = np.diag(array)
    if array.shape != (3, 3):
        raise InvalidValueError(
            f"tensor must be a 3x3 matrix or 3 principal moments, got shape {array.shape}"
        )
    if not np.all(np.isfinite(array)):
        raise NonFiniteError(f"tensor must be finite, got {array.tolist()}")
    return tuple(array.ravel().tolist())


def _check_realizable(t: tuple[float, ...], physical: bool = True) -> None:
    """Raise unless ``t`` is a symmetric, positive definite (and, if ``physical``, physical) tensor."""
    xx, xy, xz, yx, yy, yz, zx, zy, zz = t
    scale = abs(xx) + abs(yy) + abs(zz)
    tol = _REALIZABILITY_TOLERANCE * scale
    if abs(xy - yx) > tol or abs(xz - zx) > tol or abs(yz - zy) > tol:
        raise MassPropertiesError(
            f"the inertia tensor must be symmetric, got {[list(t[0:3]), list(t[3:6]), list(t[6:9])]}"
        )
    # Positive definite (Sylvester's criterion on the leading principal minors).
    m1 = xx
    m2 = xx * yy - xy * xy
    m3 = xx * (yy * zz - yz * yz) - xy * (xy * zz - yz * xz) + xz * (xy * yz - yy * xz)
    if not (m1 > 0.0 and m2 > 0.0 and m3 > 0.0):
        eig = np.linalg.eigvalsh(np.array(t).reshape(3, 3))
        raise MassPropertiesError(
            "the inertia tensor must be positive definite, got eigenvalues "
            f"({eig[0]:.6g}, {eig[1]:.6g}, {eig[2]:.6g})"
        )
    if not physical:
        return
    # Triangle inequalities: S = tr(J)/2 I - J = integral(r r^T dm) must be positive
    # semi-definite; in principal axes this is I1 + I2 >= I3 for every ordering.
    eig = _symmetric_eigenvalues(xx, yy, zz, xy, xz, yz)
    if eig[0] + eig[1] - eig[2] < _CLOSED_FORM_MARGIN * scale:
        # Near the boundary (flat bodies sit on it: I1 + I2 = I3) the closed form is
        # too coarse when two moments are close (it errs by up to ~sqrt(eps) * scale);
        # LAPACK's backward-stable solver decides to ~eps * scale.
        eig = tuple(np.linalg.eigvalsh(np.array(t).reshape(3, 3)).tolist())
    if eig[0] + eig[1] < eig[2] - tol:
        raise MassPropertiesError(
            "the principal moments of inertia violate the triangle inequality "
            f"I1 + I2 >= I3: ({eig[0]:.6g}, {eig[1]:.6g}, {eig[2]:.6g})"
        )


def _symmetric_eigenvalues(
    xx: float, yy: float, zz: float, xy: float, xz: float, yz: float
) -> tuple[float, float, float]:
    """Eigenvalues of a symmetric 3x3 matrix, ascending (closed-form, trigonometric)."""
    p1 = xy * xy + xz * xz + yz * yz
    if p1 == 0.0:
        a, b, c = sorted((xx, yy, zz))
        return a, b, c
    q = (xx + yy + zz) / 3.0
    p2 = (xx - q) ** 2 + (yy - q) ** 2 + (zz - q) ** 2 + 2.0 * p1
    p = math.sqrt(p2 / 6.0)
    bxx, byy, bzz = (xx - q) / p, (yy - q) / p, (zz - q) / p
    bxy, bxz, byz = xy / p, xz / p, yz / p
    det_b = bxx * (byy * bzz - byz * byz) - bxy * (bxy * bzz - byz * bxz) + bxz * (bxy * byz - byy * bxz)
    r = max(-1.0, min(1.0, 0.5 * det_b))
    phi = math.acos(r) / 3.0
    largest = q + 2.0 * p * math.cos(phi)
    smallest = q + 2.0 * p * math.cos(phi + 2.0 * math.pi / 3.0)
    middle = 3.0 * q - largest - smallest
    return smallest, middle, largest


def _shift_terms(mass: float, d: Vector) -> tuple[float, ...]:
    """Parallel-axis term ``m (|d|^2 I - d d^T)`` (:func:`~rigidmotion.parallel_axis.parallel_axis`)
    as a row-major 9-tuple."""
    xx, xy, xz, yy, yz, zz = parallel_axis(mass, *d)
    return xx, xy, xz, xy, yy, yz, xz, yz, zz


class Inertia:
    """Mass, CG (body frame) and the full 3x3 inertia tensor about the CG.

    Parameters
    ----------
    mass : float
        Mass in kg, > 0.
    cg : Vector
        Centre of gravity in body coordinates, m.
    tensor : array_like
        Either a 3x3 symmetric positive-definite matrix (kg m^2, about the CG, body
        axes; off-diagonals are negated products of inertia), or three principal
        moments ``(Ixx, Iyy, Izz)`` for a diagonal tensor.
    physical : bool, keyword-only
        True (default): the tensor must also be that of a real mass distribution, its
        principal moments obeying the triangle inequality ``I1 + I2 >= I3``. False
        skips that check only (for models that tabulate moments without a mass
        distribution, as MAPLEAF does); the tensor must still be symmetric positive
        definite, which the equations of motion need. Combinations are physical
        when every part is.

    Examples
    --------
    >>> a = Inertia(2.0, Vector(0, 0, 1), (1.0, 1.0, 0.5))
    >>> b = Inertia(2.0, Vector(0, 0, -1), (1.0, 1.0, 0.5))
    >>> total = a + b
    >>> total.mass, total.cg
    (4.0, Vector(0.0, 0.0, 0.0))
    >>> total.principal_moments()
    (1.0, 6.0, 6.0)
    """

    __slots__ = ("_cg", "_mass", "_physical", "_tensor")

    def __init__(
        self,
        mass: float,
        cg: Vector = Vector(0.0, 0.0, 0.0),
        tensor: Any = (1.0, 1.0, 1.0),
        *,
        physical: bool = True,
    ):
        if type(physical) is not bool:
            raise InvalidTypeError(f"physical must be True or False, got {physical!r}")
        t = _tensor_from(tensor)
        mass = _mass(mass, "mass")
        _check_realizable(t, physical)
        object.__setattr__(self, "_mass", mass)
        object.__setattr__(self, "_cg", as_vector(cg, "cg"))
        object.__setattr__(self, "_tensor", t)
        object.__setattr__(self, "_physical", physical)

    @classmethod
    def from_products(
        cls,
        mass: float,
        cg: Vector,
        moments: Sequence[float],
        products: Sequence[float] = (0.0, 0.0, 0.0),
    ) -> Inertia:
        """Build from moments ``(Ixx, Iyy, Izz)`` and products ``(Ixy, Ixz, Iyz)``.

        Products are in the positive convention ``Ixy = integral(x y dm)``, so the
        tensor is ``[[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]]``.

        >>> Inertia.from_products(1.0, Vector(0, 0, 0), (2, 2, 3), (0.5, 0, 0)).tensor[0, 1].item()
        -0.5
        """
        ixx, iyy, izz = (finite_float(v, "moment of inertia") for v in moments)
        ixy, ixz, iyz = (finite_float(v, "product of inertia") for v in products)
        return cls(mass, cg, [[ixx, -ixy, -ixz], [-ixy, iyy, -iyz], [-ixz, -iyz, izz]])

    @classmethod
    def from_point_masses(cls, masses: Iterable[float], positions: Iterable[Vector]) -> Inertia:
        """The inertia of rigidly joined point masses (at least three, not collinear).

        >>> square = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0)]
        >>> Inertia.from_point_masses([1, 1, 1, 1], square).tensor.diagonal()
        array([2., 2., 4.])
        """
        ms = [_mass(m, "point mass") for m in masses]
        ps = [as_vector(p, "position") for p in positions]
        if len(ms) != len(ps):
            raise InvalidValueError(f"got {len(ms)} masses but {len(ps)} positions")
        if not ms:
            raise InvalidValueError("from_point_masses needs at least one point mass")
        total = math.fsum(ms)
        cg = Vector(*(math.fsum(m * p[i] for m, p in zip(ms, ps, strict=True)) / total for i in range(3)))
        terms = [_shift_terms(m, p - cg) for m, p in zip(ms, ps, strict=True)]
        tensor = [math.fsum(column) for column in zip(*terms, strict=True)]
        return cls(total, cg, np.array(tensor).reshape(3, 3))

    # ------------------------------------------------------------------ access
    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"Inertia is immutable; cannot set {name!r}")

    def __delattr__(self, name: str) -> None:
        raise AttributeError(f"Inertia is immutable; cannot delete {name!r}")

    @property
    def mass(self) -> float:
        """Mass, kg."""
        return self._mass

    @property
    def cg(self) -> Vector:
        """Centre of gravity in body coordinates, m."""
        return self._cg

    @property
    def physical(self) -> bool:
        """Whether the triangle inequality was required (see the ``physical`` parameter)."""
        return self._physical

    @property
    def tensor(self) -> np.ndarray:
        """The 3x3 inertia tensor about the CG (a new array on every access)."""
        return np.array(self._tensor).reshape(3, 3)

    @property
    def tensor_tuple(self) -> tuple[float, ...]:
        """The tensor as a row-major tuple of 9 floats (cheap, for hot loops)."""
        return self._tensor

    @property
    def moments(self) -> Vector:
        """Diagonal ``(Ixx, Iyy, Izz)`` of the tensor about the CG."""
        t = self._tensor
        return Vector(t[0], t[4], t[8])

    def is_diagonal(self) -> bool:
        """Whether every product of inertia is exactly zero."""
        t = self._tensor
        return t[1] == 0.0 and t[2] == 0.0 and t[5] == 0.0

    def about(self, point: Vector) -> np.ndarray:
        """The inertia tensor about ``point`` (body frame), by the parallel-axis theorem.

        >>> Inertia(1.0, Vector(0, 0, 0), (1, 1, 1)).about(Vector(0, 0, 2)).diagonal()
        array([5., 5., 1.])
        """
        d = as_vector(point, "point") - self._cg
        shift = _shift_terms(self._mass, d)
        return np.array([a + b for a, b in zip(self._tensor, shift, strict=True)]).reshape(3, 3)

    def principal_moments(self) -> tuple[float, float, float]:
        """Principal moments of inertia, ascending, kg m^2."""
        return tuple(float(v) for v in np.linalg.eigvalsh(self.tensor))  # type: ignore[return-value]

    def principal_axes(self) -> np.ndarray:
        """Unit principal axes as the columns of a proper rotation matrix.

        Column ``i`` goes with ``principal_moments()[i]``; ``R^T J R`` is diagonal.
        """
        _, vectors = np.linalg.eigh(self.tensor)
        if np.linalg.det(vectors) < 0.0:
            vectors[:, 2] = -vectors[:, 2]
        return vectors

    # ------------------------------------------------------------------ combination
    @staticmethod
    def combine(inertias: Iterable[Inertia]) -> Inertia:
        """The inertia of several rigidly joined bodies, about their combined CG.

        Inputs are not modified, and equal operands all count.
        """
        try:
            parts = list(inertias)
        except TypeError:
            raise InvalidTypeError(
                f"Inertia.combine needs an iterable of Inertia objects, got {inertias!r}"
            ) from None
        if not parts:
            raise InvalidValueError("Inertia.combine needs at least one Inertia")
        for part in parts:
            if not isinstance(part, Inertia):
                raise InvalidTypeError(f"Inertia.combine needs Inertia objects, got {part!r}")
        mass = math.fsum(p._mass for p in parts)
        cg = Vector(*(math.fsum(p._mass * p._cg[i] for p in parts) / mass for i in range(3)))
        columns = zip(*(p.about(cg).ravel().tolist() for p in parts), strict=True)
        tensor = np.array([math.fsum(c) for c in columns]).reshape(3, 3)
        return Inertia(mass, cg, tensor, physical=all(p._physical for p in parts))

    def __add__(self, other: Inertia) -> Inertia:
        if not isinstance(other, Inertia):
            return NotImplemented
        return Inertia.combine((self, other))

    # ------------------------------------------------------------------ protocol
    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Inertia):
            return NotImplemented
        return self._mass == other._mass and self._cg == other._cg and self._tensor == other._tensor

    def __hash__(self) -> int:
        return hash((self._mass, self._cg, self._tensor))

    def __repr__(self) -> str:
        t = self._tensor
        if self.is_diagonal():
            tensor = f"({t[0]!r}, {t[4]!r}, {t[8]!r})"
        else:
            tensor = f"[{list(t[0:3])!r}, {list(t[3:6])!r}, {list(t[6:9])!r}]"
        flag = "" if self._physical else ", physical=False"
        return f"Inertia({self._mass!r}, {self._cg!r}, {tensor}{flag})"

    def __reduce__(self) -> tuple[Any, ...]:
        if self._physical:
            return (Inertia, (self._mass, self._cg, self.tensor.tolist()))
        return (_unchecked, (self._mass, self._cg, self.tensor.tolist()))


def _unchecked(mass: float, cg: Vector, tensor: Any) -> Inertia:
    """Unpickle an ``Inertia(..., physical=False)`` (``__reduce__`` passes no keywords)."""
    return Inertia(mass, cg, tensor, physical=False)
