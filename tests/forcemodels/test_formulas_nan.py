"""A NaN argument of the table formulas gives NaN, in Python and compiled (tests/forcemodels).

Before, ``bisect_right`` put NaN past the last segment: Python raised ``IndexError`` and the
compiled engine (``searchsorted``, no bounds check) read one element past the table."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

import rigidmotion
from rigidmotion.forcemodels.formulas import impulse_and_thrust, lookup

KEYS = [0.0, 0.5, 1.2, 2.0]
VALUES = [0.3, 0.4, 0.9, 0.5]
TIMES = [0.0, 0.1, 1.5, 2.0]
THRUSTS = [0.0, 900.0, 800.0, 0.0]
CUMULATIVE = [0.0, 45.0, 1235.0, 1435.0]  # trapezoids of THRUSTS over TIMES


def test_python_forms_give_nan_for_nan() -> None:
    assert math.isnan(lookup(KEYS, VALUES, math.nan))
    impulse, thrust = impulse_and_thrust(TIMES, THRUSTS, CUMULATIVE, math.nan)
    assert math.isnan(impulse) and math.isnan(thrust)
    # finite arguments are unchanged: the held ends and an interior point (exact decimals)
    assert lookup(KEYS, VALUES, -1.0) == 0.3 and lookup(KEYS, VALUES, 5.0) == 0.5
    assert lookup(KEYS, VALUES, 0.25) == pytest.approx(0.35, rel=1e-15)


_COMPILED = """
import math, sys
import numpy as np
from rigidmotion.compiled._jit import njit
from rigidmotion.forcemodels.formulas import impulse_and_thrust, lookup

@njit(cache=False)
def compiled(keys, values, times, thrusts, cumulative, x):
    impulse, thrust = impulse_and_thrust(times, thrusts, cumulative, x)
    return lookup(keys, values, x), impulse, thrust

tables = [np.array(row) for row in eval(sys.argv[1])]
print(repr(compiled(*tables, math.nan)), repr(compiled(*tables, 0.25)))
"""


def test_compiled_forms_give_nan_for_nan() -> None:
    """In a process with numba's bounds checks on (NUMBA_BOUNDSCHECK=1, which reaches the
    registered plain-float functions too): the old code raised IndexError there, reading
    one element past the table; without the checks it read the memory beyond and, NaN
    being absorbing, returned NaN by accident."""
    pytest.importorskip("numba")
    env = {**os.environ, "NUMBA_BOUNDSCHECK": "1", "NUMBA_DISABLE_CACHE": "1"}
    source = str(Path(rigidmotion.__file__).parents[1])  # this checkout's package, not an installed one
    env["PYTHONPATH"] = os.pathsep.join([source, env.get("PYTHONPATH", "")])
    tables = repr([KEYS, VALUES, TIMES, THRUSTS, CUMULATIVE])
    done = subprocess.run([sys.executable, "-c", _COMPILED, tables], env=env, capture_output=True,
                          text=True, timeout=600)  # fmt: skip
    assert done.returncode == 0, done.stderr[-2000:]
    nan_case, finite_case = done.stdout.split(") (")
    assert nan_case.count("nan") == 3
    expected = (lookup(KEYS, VALUES, 0.25), *impulse_and_thrust(TIMES, THRUSTS, CUMULATIVE, 0.25))
    assert eval("(" + finite_case) == expected  # the same bits as the Python forms
