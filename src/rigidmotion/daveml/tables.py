"""Multilinear look-up in N-D rectilinear tables, with DAVE-ML's extrapolation rules.

The two kernels, :func:`grid_lookup` (one point) and :func:`grid_lookup_many` (a
batch of points), are plain functions of ints, floats and float64/int64 arrays: no
objects inside the arithmetic, so that numba compiles the very same source (the
compiled engine registers this module with ``register_jitable``) and both paths give
bit-identical results. :class:`GriddedTable` is the validated, user-facing wrapper.

Table layout (flat, shared by both kernels):

- ``breakpoints``: the breakpoints of every dimension, concatenated; dimension ``d``
  holds ``breakpoints[offsets[d]:offsets[d + 1]]``, strictly increasing. A dimension
  may have a single breakpoint: the table is then constant along it.
- ``values``: the table in C order, the *last* dimension varying fastest (DAVE-ML's
  ``dataTable`` order: "last breakpoint changes most rapidly").
- ``extrapolation[d]``: DAVE-ML's ``extrapolate`` attribute, :data:`NEITHER` (hold the
  end values), :data:`MIN` (linear below the first breakpoint, hold above the last),
  :data:`MAX` (the reverse) or :data:`BOTH` (linear on both sides, from the end
  segments). The codes are bit flags: ``BOTH == MIN | MAX``.
- ``interpolation[d]``: :data:`LINEAR`, :data:`DISCRETE` (nearest breakpoint, an exact
  mid-point rounds up), :data:`FLOOR` (hold each breakpoint's value until the next
  breakpoint is reached) or :data:`CEILING` (take the next breakpoint's value as soon
  as a breakpoint is passed). The three discrete modes never extrapolate.

The interpolated value is ``sum_c w_c v_c`` over the ``2^n`` corners of the cell, with
``w_c`` the product of ``t_d`` or ``1 - t_d``: at a node every weight but one is
exactly 0 and the last exactly 1, so the table's values are reproduced bit for bit.

Examples
--------
>>> import numpy as np
>>> table = GriddedTable([[0.0, 1.0], [0.0, 10.0, 20.0]], [[0.0, 1.0, 2.0], [10.0, 11.0, 12.0]])
>>> table(0.5, 15.0)
6.5
>>> table(2.0, 15.0)                   # held at the last breakpoint of dimension 0
11.5
>>> GriddedTable([[0.0, 1.0]], [0.0, 1.0], extrapolate="both")(2.0)
2.0
>>> table(np.array([0.0, 1.0]), np.array([0.0, 20.0]))
array([ 0., 12.])
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..errors import TableError

__all__ = [
    "BOTH",
    "CEILING",
    "DISCRETE",
    "EXTRAPOLATE_CODES",
    "FLOOR",
    "INTERPOLATE_CODES",
    "LINEAR",
    "MAX",
    "MIN",
    "NEITHER",
    "GriddedTable",
    "grid_lookup",
    "grid_lookup_many",
]

NEITHER, MIN, MAX, BOTH = 0, 1, 2, 3
LINEAR, DISCRETE, FLOOR, CEILING = 0, 1, 2, 3
EXTRAPOLATE_CODES = {"neither": NEITHER, "min": MIN, "max": MAX, "both": BOTH}
INTERPOLATE_CODES = {"linear": LINEAR, "discrete": DISCRETE, "floor": FLOOR, "ceiling": CEILING}


def grid_lookup(
    breakpoints: np.ndarray,
    offsets: np.ndarray,
    values: np.ndarray,
    extrapolation: np.ndarray,
    interpolation: np.ndarray,
    x: np.ndarray,
) -> float:
    """Interpolate the table at one point ``x`` (1-D float64 array, one entry per dimension).

    See the module docstring for the layout and the rules. A NaN coordinate gives NaN.

    Examples
    --------
    >>> import numpy as np
    >>> bp, off = np.array([0.0, 2.0]), np.array([0, 2])
    >>> flags = np.array([0])
    >>> float(grid_lookup(bp, off, np.array([1.0, 3.0]), flags, flags, np.array([0.5])))
    1.5
    """
    ndim = len(offsets) - 1
    lower = np.empty(ndim, np.int64)
    step = np.empty(ndim, np.int64)
    frac = np.empty(ndim, np.float64)
    stride = 1
    for d in range(ndim - 1, -1, -1):
        lo = offsets[d]
        m = offsets[d + 1] - lo
        xd = x[d]
        if xd != xd:
            return xd
        step[d] = stride if m > 1 else 0
        if m == 1:
            lower[d] = 0
            frac[d] = 0.0
            continue
        mode = extrapolation[d]
        if xd < breakpoints[lo] and (mode & MIN) == 0:  # hold below unless MIN or BOTH
            xd = breakpoints[lo]
        if xd > breakpoints[lo + m - 1] and (mode & MAX) == 0:  # hold above unless MAX or BOTH
            xd = breakpoints[lo + m - 1]
        i = 0  # the largest i <= m - 2 with breakpoints[i] <= xd (0 below the table)
        j = m - 1
        while j - i > 1:
            k = (i + j) // 2
            if breakpoints[lo + k] <= xd:
                i = k
            else:
                j = k
        b_i = breakpoints[lo + i]
        t = (xd - b_i) / (breakpoints[lo + i + 1] - b_i)
        kind = interpolation[d]
        if kind == DISCRETE:
            t = 1.0 if t >= 0.5 else 0.0
        elif kind == FLOOR:
            t = 1.0 if t >= 1.0 else 0.0
        elif kind == CEILING:
            t = 0.0 if t <= 0.0 else 1.0
        lower[d] = i * stride
        frac[d] = t
        stride *= m
    total = 0.0
    for c in range(1 << ndim):
        w = 1.0
        idx = 0
        for d in range(ndim):
            if (c >> d) & 1:
                w *= frac[d]
                idx += lower[d] + step[d]
            else:
                w *= 1.0 - frac[d]
                idx += lower[d]
        total += w * values[idx]
    return total


def grid_lookup_many(
    breakpoints: np.ndarray,
    offsets: np.ndarray,
    values: np.ndarray,
    extrapolation: np.ndarray,
    interpolation: np.ndarray,
    points: np.ndarray,
) -> np.ndarray:
    """Interpolate the table at ``points[:, k]`` for every ``k`` (``points`` is ``(ndim, n)``).

    Element for element the same arithmetic as :func:`grid_lookup`, so the results are
    bit-identical to calling it point by point.

    Examples
    --------
    >>> import numpy as np
    >>> bp, off, flags = np.array([0.0, 2.0]), np.array([0, 2]), np.array([0])
    >>> grid_lookup_many(bp, off, np.array([1.0, 3.0]), flags, flags, np.array([[0.5, 9.0]]))
    array([1.5, 3. ])
    """
    ndim = offsets.shape[0] - 1
    n = points.shape[1]
    lower = np.zeros((ndim, n), np.int64)
    frac = np.zeros((ndim, n), np.float64)
    step = np.zeros(ndim, np.int64)
    missing = np.zeros(n, np.bool_)
    stride = 1
    for d in range(ndim - 1, -1, -1):
        lo = offsets[d]
        m = offsets[d + 1] - lo
        xd = points[d].astype(np.float64)
        missing |= xd != xd
        if m == 1:
            continue
        step[d] = stride
        bp = breakpoints[lo : lo + m]
        mode = extrapolation[d]
        if (mode & MIN) == 0:
            xd = np.where(xd < bp[0], bp[0], xd)
        if (mode & MAX) == 0:
            xd = np.where(xd > bp[m - 1], bp[m - 1], xd)
        i = np.minimum(np.maximum(np.searchsorted(bp, xd, side="right") - 1, 0), m - 2)
        b_i = bp[i]
        t = (xd - b_i) / (bp[i + 1] - b_i)
        kind = interpolation[d]
        if kind == DISCRETE:
            t = np.where(t >= 0.5, 1.0, 0.0)
        elif kind == FLOOR:
            t = np.where(t >= 1.0, 1.0, 0.0)
        elif kind == CEILING:
            t = np.where(t <= 0.0, 0.0, 1.0)
        lower[d] = i * stride
        frac[d] = t
        stride *= m
    total = np.zeros(n, np.float64)
    for c in range(1 << ndim):
        w = np.ones(n, np.float64)
        idx = np.zeros(n, np.int64)
        for d in range(ndim):
            if (c >> d) & 1:
                w = w * frac[d]
                idx = idx + lower[d] + step[d]
            else:
                w = w * (1.0 - frac[d])
                idx = idx + lower[d]
        total = total + w * values[idx]
    total[missing] = np.nan
    return total


def _code(value: str | int, codes: dict[str, int], what: str) -> int:
    if isinstance(value, str):
        if value not in codes:
            raise TableError(f"{what} must be one of {sorted(codes)}, got {value!r}")
        return codes[value]
    if int(value) not in codes.values():
        raise TableError(f"{what} code must be one of {sorted(codes.values())}, got {value!r}")
    return int(value)


def _per_dimension(value: object, ndim: int, codes: dict[str, int], what: str) -> np.ndarray:
    items = [value] * ndim if isinstance(value, str | int) else list(value)  # type: ignore[arg-type]
    if len(items) != ndim:
        raise TableError(f"{what} needs one entry per dimension ({ndim}), got {len(items)}")
    return np.array([_code(v, codes, what) for v in items], np.int64)


class GriddedTable:
    """A multilinear table on a rectilinear grid (read-only).

    Parameters
    ----------
    breakpoints : sequence of 1-D sequences of float
        The breakpoints of each dimension, strictly increasing (a single breakpoint
        makes the table constant along that dimension).
    values : array_like
        The table, of shape ``(len(b0), len(b1), ...)`` or flat in C order (last
        dimension fastest).
    extrapolate : str or sequence of str, default "neither"
        DAVE-ML's rule, one for all dimensions or one per dimension: "neither",
        "min", "max" or "both".
    interpolate : str or sequence of str, default "linear"
        "linear", "discrete", "floor" or "ceiling" (one or one per dimension).

    Raises
    ------
    rigidmotion.errors.TableError
        Non-finite or non-increasing breakpoints, a size mismatch, an unknown rule.
    """

    __slots__ = (
        "_breakpoints",
        "_extrapolation",
        "_interpolation",
        "_lists",
        "_offsets",
        "_shape",
        "_values",
    )

    def __init__(
        self,
        breakpoints: Sequence[Sequence[float]],
        values: object,
        extrapolate: str | Sequence[str] = "neither",
        interpolate: str | Sequence[str] = "linear",
    ) -> None:
        sets = [np.asarray(b, dtype=np.float64).ravel() for b in breakpoints]
        if not sets:
            raise TableError("a table needs at least one dimension, got no breakpoint sets")
        for d, b in enumerate(sets):
            if b.size == 0 or not np.all(np.isfinite(b)):
                raise TableError(f"breakpoints of dimension {d} must be finite and non-empty, got {b}")
            if np.any(np.diff(b) <= 0.0):
                raise TableError(f"breakpoints of dimension {d} must be strictly increasing, got {b}")
        shape = tuple(b.size for b in sets)
        flat = np.asarray(values, dtype=np.float64).ravel()
        if flat.size != int(np.prod(shape)):
            raise TableError(f"table of shape {shape} needs {int(np.prod(shape))} values, got {flat.size}")
        self._shape = shape
        self._breakpoints = np.concatenate(sets)
        self._offsets = np.concatenate([[0], np.cumsum(shape)]).astype(np.int64)
        self._values = flat.copy()
        self._extrapolation = _per_dimension(extrapolate, len(sets), EXTRAPOLATE_CODES, "extrapolate")
        self._interpolation = _per_dimension(interpolate, len(sets), INTERPOLATE_CODES, "interpolate")
        for array in (
            self._breakpoints,
            self._offsets,
            self._values,
            self._extrapolation,
            self._interpolation,
        ):
            array.flags.writeable = False
        # The same arrays as Python lists: the scalar kernel runs on them ~10x faster in
        # Python (plain-float arithmetic, identical IEEE results); numba gets the arrays.
        self._lists = tuple(a.tolist() for a in self.kernel_arrays())

    @property
    def shape(self) -> tuple[int, ...]:
        """Number of breakpoints per dimension."""
        return self._shape

    @property
    def ndim(self) -> int:
        """Number of dimensions (independent variables)."""
        return len(self._shape)

    def kernel_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(breakpoints, offsets, values, extrapolation, interpolation)`` for the kernels."""
        return (self._breakpoints, self._offsets, self._values, self._extrapolation, self._interpolation)

    def breakpoints(self, dimension: int) -> np.ndarray:
        """The (read-only) breakpoints of one dimension."""
        return self._breakpoints[self._offsets[dimension] : self._offsets[dimension + 1]]

    def __call__(self, *coordinates: object) -> float | np.ndarray:
        """Look the table up at one point (floats) or at many (arrays, broadcast together)."""
        if len(coordinates) != self.ndim:
            raise TableError(
                f"table of {self.ndim} dimensions needs {self.ndim} coordinates, got {len(coordinates)}"
            )
        if all(isinstance(c, float | int) for c in coordinates):
            return float(grid_lookup(*self._lists, [float(c) for c in coordinates]))
        arrays = np.broadcast_arrays(*[np.asarray(c, dtype=np.float64) for c in coordinates])
        if arrays[0].ndim == 0:
            return float(grid_lookup(*self._lists, [float(a) for a in arrays]))
        shape = arrays[0].shape
        points = np.stack([a.ravel() for a in arrays])
        return grid_lookup_many(*self.kernel_arrays(), points).reshape(shape)

    def __repr__(self) -> str:
        return f"GriddedTable(shape={self._shape})"
