"""The table kernels compiled by numba give bit-identical results to the Python source."""

from __future__ import annotations

import numpy as np
import pytest

from rigidmotion.daveml.tables import GriddedTable, grid_lookup, grid_lookup_many

numba = pytest.importorskip("numba")

# The very same functions, compiled (cached like the engine's kernels).
grid_lookup_jit = numba.njit(cache=True)(grid_lookup)
grid_lookup_many_jit = numba.njit(cache=True)(grid_lookup_many)


@pytest.mark.parametrize("ndim", [1, 2, 3, 5])
def test_compiled_kernels_are_bit_identical(ndim: int) -> None:
    rng = np.random.default_rng(100 + ndim)
    sets = [np.cumsum(rng.uniform(0.1, 2.0, rng.integers(1, 6))) for _ in range(ndim)]
    values = rng.normal(size=[s.size for s in sets])
    rules = ["neither", "min", "max", "both", "both"][:ndim]
    kinds = ["linear", "discrete", "linear", "floor", "ceiling"][:ndim]
    arrays = GriddedTable(sets, values, extrapolate=rules, interpolate=kinds).kernel_arrays()
    points = np.vstack([rng.uniform(s[0] - 2.0, s[-1] + 2.0, 500) for s in sets])
    points[:, 0] = [s[0] for s in sets]  # a node
    points[0, 1] = np.nan
    python_batch = grid_lookup_many(*arrays, points)
    compiled_batch = grid_lookup_many_jit(*arrays, points)
    compiled_single = np.array(
        [grid_lookup_jit(*arrays, points[:, k].copy()) for k in range(points.shape[1])]
    )
    np.testing.assert_array_equal(compiled_batch, python_batch)
    np.testing.assert_array_equal(compiled_single, python_batch)
