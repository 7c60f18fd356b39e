"""Interpolation on scattered points (DAVE-ML's ``ungriddedTableDef``).

The standard leaves the interpolation of ungridded data "up to the implementor". The
choice made here:

- one independent variable: the points are sorted and interpolated linearly, exactly
  as a 1-D gridded table (so ``extrapolate`` and ``interpolate`` are honoured);
- two or more: linear (barycentric) interpolation on the Delaunay triangulation of
  the points (``scipy.interpolate.LinearNDInterpolator``) inside their convex hull,
  and the value of the nearest point outside it (no extrapolation: ``extrapolate``
  attributes other than "neither" are not applied to ungridded N-D tables).

Examples
--------
>>> table = UngriddedTable([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], [0.0, 1.0, 2.0])
>>> round(table(0.25, 0.25), 12), table(5.0, 0.0)
(0.75, 1.0)
"""

from __future__ import annotations

import numpy as np

from ..errors import TableError
from .tables import GriddedTable

__all__ = ["UngriddedTable"]


class UngriddedTable:
    """A function known at scattered points: ``points`` is ``(n, ndim)``, ``values`` ``(n,)``."""

    __slots__ = ("_grid", "_linear", "_nearest", "ndim")

    def __init__(
        self, points: object, values: object, extrapolate: str = "neither", interpolate: str = "linear"
    ) -> None:
        coordinates = np.atleast_2d(np.asarray(points, dtype=np.float64))
        data = np.asarray(values, dtype=np.float64).ravel()
        if coordinates.shape[0] != data.size:
            raise TableError(f"{coordinates.shape[0]} points but {data.size} values")
        if not (np.all(np.isfinite(coordinates)) and np.all(np.isfinite(data))):
            raise TableError("ungridded table points and values must be finite")
        if np.unique(coordinates, axis=0).shape[0] != coordinates.shape[0]:
            raise TableError("ungridded table has duplicate points")
        self.ndim = coordinates.shape[1]
        self._grid = self._linear = self._nearest = None
        if self.ndim == 1:
            order = np.argsort(coordinates[:, 0])
            self._grid = GriddedTable([coordinates[order, 0]], data[order], extrapolate, interpolate)
            return
        from scipy.interpolate import LinearNDInterpolator, NearestNDInterpolator
        from scipy.spatial import QhullError

        if coordinates.shape[0] < self.ndim + 1:
            raise TableError(
                f"{self.ndim}-D ungridded table needs at least {self.ndim + 1} points, "
                f"got {coordinates.shape[0]}"
            )
        try:
            self._linear = LinearNDInterpolator(coordinates, data)
        except QhullError as error:
            raise TableError(f"ungridded points cannot be triangulated (degenerate?): {error}") from None
        self._nearest = NearestNDInterpolator(coordinates, data)

    def __call__(self, *coordinates: object) -> float | np.ndarray:
        """Look up at one point (floats) or many (arrays, broadcast together)."""
        if len(coordinates) != self.ndim:
            raise TableError(
                f"table of {self.ndim} dimensions needs {self.ndim} coordinates, got {len(coordinates)}"
            )
        if self._grid is not None:
            return self._grid(*coordinates)
        arrays = np.broadcast_arrays(*[np.asarray(c, dtype=np.float64) for c in coordinates])
        points = np.stack([a.ravel() for a in arrays], axis=1)
        result = self._linear(points)
        outside = np.isnan(result) & ~np.any(np.isnan(points), axis=1)
        if np.any(outside):
            result[outside] = self._nearest(points[outside])
        if arrays[0].ndim == 0:
            return float(result[0])
        return result.reshape(arrays[0].shape)
