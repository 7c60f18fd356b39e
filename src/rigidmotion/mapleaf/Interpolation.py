"""MAPLEAF's interpolation functions, on :mod:`rigidmotion.interpolation`.

>>> linInterp([0, 1, 2], [0, 10, 40], 1.5), linInterp([0, 1, 2], [0, 10, 40], 5.0)
(25.0, 40.0)
>>> tuple(linInterpWeights([0, 1, 2, 3], 0.75))
(0, 0.25, 1, 0.75)
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..interpolation import LinearNDTable, LinearTable, cubic_hermite, interpolation_weights, segment_weights
from .RigidBodyStates import interpolateRigidBodyStates
from .vectors import Vector, _is_number

__all__ = [
    "NoNaNLinearNDInterpolator",
    "calculateCubicInterpCoefficients",
    "cubicInterp",
    "interpolateRigidBodyStates",
    "linInterp",
    "linInterpWeights",
]


_KEY_TABLES: dict[int, tuple[list[Any], LinearTable, list[float]]] = {}
_KEY_TABLES_SIZE = 64


def _key_entry(X: list[Any]) -> tuple[list[Any], LinearTable, list[float]]:
    """``(copy of X, keys-only table, its validated keys as floats)``, reused while ``X`` is unchanged."""
    entry = _KEY_TABLES.get(id(X))
    if entry is not None and entry[0] == X:
        return entry
    table = LinearTable(X, [0.0] * len(X))
    if len(_KEY_TABLES) >= _KEY_TABLES_SIZE:
        _KEY_TABLES.clear()
    entry = _KEY_TABLES[id(X)] = (list(X), table, table.keys.tolist())
    return entry


def _key_table(X: Any) -> LinearTable:
    """A keys-only table for ``X``, reused while a list ``X`` holds the same keys."""
    if type(X) is not list:
        keys = np.asarray(X, dtype=np.float64)
        return LinearTable(keys, np.zeros_like(keys))
    return _key_entry(X)[1]


def linInterp(X: Any, Y: Any, desiredX: float) -> Any:
    """Linear interpolation in sorted ``X``, clamped to the end values outside (no extrapolation).

    ``Y`` holds numbers, Vectors (the result is a Vector) or rows of numbers (the
    result is an array). ``X`` must be strictly increasing. The weights are the core
    table's (:meth:`rigidmotion.interpolation.LinearTable.weights`); the table of a
    list ``X`` is kept while the list holds the same keys.

    >>> linInterp([0.0, 10.0], [Vector(0, 0, 0), Vector(10, 20, 0)], 2.5)
    Vector(2.5, 5.0, 0.0)
    """
    if type(X) is list and X and type(desiredX) is float and desiredX - desiredX == 0.0 and len(Y) == len(X):
        # The common case (MAPLEAF's motor and mass tables): the weights of the table's
        # clamped look-up, segment_weights on its validated keys, without the table call.
        first = Y[0]
        if type(first) is float or isinstance(first, Vector):
            i_lo, w_lo, i_hi, w_hi = segment_weights(_key_entry(X)[2], desiredX)
            return Y[i_lo] * w_lo + Y[i_hi] * w_hi
    first = Y[0] if len(Y) else None
    if isinstance(first, Vector) or _is_number(first):
        i_lo, w_lo, i_hi, w_hi = _key_table(X).weights(float(desiredX))
        if len(Y) != len(X):
            return LinearTable(X, list(Y))(float(desiredX))  # the core reports the mismatch
        return Y[i_lo] * w_lo + Y[i_hi] * w_hi  # the core table's combination
    return LinearTable(X, list(Y))(float(desiredX))


def linInterpWeights(X: Any, desiredX: float) -> Any:
    """``(smallYIndex, smallYWeight, largeYIndex, largeYWeight)`` with
    ``Y[i_lo] * w_lo + Y[i_hi] * w_hi`` the interpolated value; indices are never negative."""
    return interpolation_weights(X, desiredX)


def calculateCubicInterpCoefficients(
    X1: float, X2: float, Y1: float, Y2: float, dydx1: float, dydx2: float
) -> Any:
    """Coefficients ``[[c0], [c1], [c2], [c3]]`` (a 4x1 array) of ``c0 + c1 x + c2 x^2 + c3 x^3``,
    the cubic with values ``Y1, Y2`` and slopes ``dydx1, dydx2`` at ``X1, X2``.

    The cubic is the core's :func:`~rigidmotion.interpolation.cubic_hermite`; its power-basis
    coefficients are fitted exactly through four of its points.

    >>> c = calculateCubicInterpCoefficients(0.0, 2.0, 0.0, 8.0, 0.0, 12.0)  # y = x**3
    >>> c.shape, [abs(round(float(v), 12)) for v in c.ravel()]
    ((4, 1), [0.0, 0.0, 0.0, 1.0])
    """
    nodes = np.linspace(X1, X2, 4)
    values = cubic_hermite(nodes, X1, X2, Y1, Y2, dydx1, dydx2)
    return np.polynomial.polynomial.polyfit(nodes, values, 3).reshape(4, 1)


def cubicInterp(
    X: float, X1: float, X2: float, Y1: float, Y2: float, Y1_plusDx: float, Y2_plusDx: float, dx: float
) -> float:
    """The cubic through ``(X1, Y1)`` and ``(X2, Y2)`` at ``X``, with end slopes from the forward
    differences ``(Y(x + dx) - Y(x)) / dx``.

    >>> round(cubicInterp(1.0, 0.0, 2.0, 0.0, 2.0, 1e-3, 2.001, 1e-3), 12)  # y = x: slopes 1
    1.0
    """
    return float(cubic_hermite(X, X1, X2, Y1, Y2, (Y1_plusDx - Y1) / dx, (Y2_plusDx - Y2) / dx))


def _distinct_points(keys: Any, values: Any) -> tuple[np.ndarray, np.ndarray]:
    """The table without repeated points: the first occurrence of each point is kept.

    MAPLEAF's own data files repeat points (the Canards example's deflection table)
    and SciPy's Delaunay triangulation keeps the first of coincident points; the core
    table refuses them, so they are dropped here.
    """
    points = np.asarray(keys, dtype=np.float64)
    rows = np.asarray(values, dtype=np.float64)
    if points.ndim != 2 or points.shape[0] != rows.shape[0]:
        return points, rows  # the core table reports the bad shape
    _, first = np.unique(points, axis=0, return_index=True)
    if first.size == points.shape[0]:
        return points, rows
    keep = np.sort(first)
    return points[keep], rows[keep]


class NoNaNLinearNDInterpolator:
    """Linear interpolation on scattered points, the nearest point's value outside the hull.

    Called as ``f(*key)`` (or ``f(keyArray)``); returns NumPy arrays. A look-up outside
    the table issues one :class:`rigidmotion.interpolation.OutsideTableWarning` per
    table (MAPLEAF printed on every such call).

    >>> f = NoNaNLinearNDInterpolator([[0, 0], [1, 0], [0, 1], [1, 1]], [0.0, 1.0, 1.0, 2.0])
    >>> float(f(0.25, 0.5))
    0.75
    """

    def __init__(self, keys: Any, values: Any, tablePath: Any = None) -> None:
        self.tablePath = tablePath
        name = None if tablePath is None else f"table {tablePath}"
        points, rows = _distinct_points(keys, values)
        self._table = LinearNDTable(points, rows, outside="nearest", name=name)

    def __call__(self, *keyVector: Any) -> np.ndarray:
        if len(keyVector) > 1 and all(type(k) is float or type(k) is int for k in keyVector):
            # One point given as numbers (MAPLEAF's controllers, every control step): the
            # (1, d) query the general path stacks, built directly.
            result = np.asarray(self._table(np.array([keyVector], dtype=np.float64)))
            return result.reshape(result.shape[1:])
        if len(keyVector) == 1:
            point = np.atleast_1d(np.asarray(keyVector[0], dtype=np.float64))
        else:
            point = np.stack(
                np.broadcast_arrays(*(np.asarray(k, dtype=np.float64) for k in keyVector)), axis=-1
            )
        shape = point.shape[:-1]
        result = np.asarray(self._table(point.reshape(-1, point.shape[-1])))
        return result.reshape(shape + result.shape[1:])
