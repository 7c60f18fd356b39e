"""The compiled loop's error norm (``_loop.error_norm_into``) is the core's ``error_norm`` bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("numba")

from rigidmotion.compiled._jit import njit
from rigidmotion.compiled._loop import error_norm_into
from rigidmotion.integrate.control import error_norm, make_config


@njit
def _fast(error, y_old, y_new, config, error_low, has_low):
    n = error.shape[0]
    return error_norm_into(error, y_old, y_new, config, np.empty(n), np.empty(n), error_low, has_low)


@njit
def _core(error, y_old, y_new, config, error_low, has_low):
    if has_low:
        return error_norm(error, y_old, y_new, config, error_low)
    return error_norm(error, y_old, y_new, config)


def _cases(rng: np.random.Generator, n: int) -> list[tuple[np.ndarray, ...]]:
    cases = []
    for _ in range(300):
        scale = 10.0 ** rng.uniform(-12, 6, (4, n))
        cases.append(tuple(rng.normal(size=(4, n)) * scale))
    y = np.ones(n)
    special = [np.zeros(n), np.full(n, np.inf), np.full(n, np.nan), np.full(n, 1e300), -np.ones(n)]
    cases += [(e, y, y, e_low) for e in special for e_low in special]
    cases.append((np.ones(n), np.full(n, np.nan), np.ones(n), np.ones(n)))
    return cases


@pytest.mark.parametrize("n", [6, 12])
@pytest.mark.parametrize("norm", ["rms", "max"])
def test_error_norm_into_is_the_core_bit_for_bit(n: int, norm: str) -> None:
    rng = np.random.default_rng(n)
    rtol, atol = rng.uniform(0, 1e-3, n), 10.0 ** rng.uniform(-12, -3, n)
    configs = [make_config(n, rtol=1e-6, atol=1e-9, norm=norm), make_config(n, rtol, atol, norm=norm)]
    for config in configs:
        for error, y_old, y_new, error_low in _cases(rng, n):
            for has_low in (False, True):
                fast = _fast(error, y_old, y_new, config, error_low, has_low)
                core = _core(error, y_old, y_new, config, error_low, has_low)
                with np.errstate(over="ignore", invalid="ignore"):  # the 1e300 and inf cases
                    python = error_norm(error, y_old, y_new, config, error_low if has_low else None)
                # The same float operations in the same order: equal bits (NaN never: inf instead).
                assert fast.hex() == core.hex(), (fast, core)
                # The NumPy path's dot is NumPy's BLAS, the jitted core's SciPy's: the same
                # kernel here, but only a relative eps per term (n terms) is guaranteed.
                assert fast == python or abs(fast - python) <= n * 2.3e-16 * python
