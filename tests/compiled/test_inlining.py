"""The compiled loop's inlining of the model (``_loop.inlined``) and its stack buffers (``_loop.scratch``)."""

from __future__ import annotations

import numba
import numpy as np
import pytest

from rigidmotion.compiled._loop import inlined, scratch
from rigidmotion.compiled.models import no_probes, standard_model


def _body(x: float) -> float:
    return 1.0 / x


def test_a_model_with_the_engines_options_is_inlined() -> None:
    copy = inlined(standard_model)
    assert copy is not standard_model
    assert copy.targetoptions.get("inline") == "always"
    assert copy.py_func is standard_model.py_func  # the very source, not a second copy
    assert inlined(no_probes).targetoptions.get("inline") == "always"


@pytest.mark.parametrize(
    "options",
    [
        {},
        {"error_model": "python"},
        {"error_model": "numpy", "fastmath": True},
        {"error_model": "numpy", "parallel": True},
    ],
)
def test_a_model_compiled_otherwise_is_called_as_it_is(options: dict) -> None:
    # An inlined copy is compiled with the engine's options: numba's default error model
    # ("python") raises on x / 0 where the engine's gives inf, and fastmath reorders sums.
    function = numba.njit(**options)(_body)
    assert inlined(function) is function


@numba.njit
def _accumulate(x: float, times: int) -> tuple[float, float, int]:
    first = 0.0
    for i in range(times):
        buffer = scratch(4)
        if i == 0:
            first = buffer[0] + buffer[1] + buffer[2] + buffer[3]  # zeroed at the start
        for j in range(4):
            buffer[j] += x  # kept between the iterations of one call
    return first, buffer[3], buffer.shape[0]


def test_scratch_is_zeroed_once_per_call_and_kept_through_it() -> None:
    assert _accumulate(1.5, 3) == (0.0, 4.5, 4)
    assert _accumulate(2.0, 1) == (0.0, 2.0, 4)  # a new call: zeroed again


def test_scratch_needs_a_literal_size() -> None:
    @numba.njit
    def sized(n: int) -> float:
        return scratch(n)[0]

    with pytest.raises(numba.core.errors.TypingError):
        sized(np.int64(3))
