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
    "options", [{"nogil": True}, {"boundscheck": False}, {"nogil": False, "boundscheck": False}]
)
def test_nogil_and_unchecked_models_are_inlined(options: dict) -> None:
    # nogil acts only in the Python entry wrapper, which an inlined body has none of, and
    # boundscheck=False is the inlined copy's own default: the copy computes the same.
    function = numba.njit(error_model="numpy", **options)(_body)
    copy = inlined(function)
    assert copy is not function and copy.targetoptions.get("inline") == "always"

    @numba.njit(error_model="numpy")
    def caller(x: float) -> float:
        return copy(x)

    assert caller(4.0) == function(4.0) == 0.25
    assert caller(0.0) == function(0.0) == np.inf  # the error model "numpy" of both


def _read(values: np.ndarray, i: int) -> float:
    return values[i]


def test_a_bounds_checked_model_is_called_so_its_checks_stay() -> None:
    # An inlined copy is compiled with the caller's bounds checking (off): the model's own
    # boundscheck=True would be lost, so it is called as it is and its IndexError reaches us.
    function = numba.njit(error_model="numpy", boundscheck=True)(_read)
    assert inlined(function) is function

    @numba.njit(error_model="numpy")
    def caller(values: np.ndarray, i: int) -> float:
        return inlined_read(values, i)

    inlined_read = inlined(function)
    with pytest.raises(IndexError):
        caller(np.zeros(3), 3)


@pytest.mark.parametrize(
    "options",
    [
        {},
        {"error_model": "python"},
        {"error_model": "numpy", "boundscheck": True},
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


def test_the_public_njit_of_the_docs_makes_models_the_engine_inlines() -> None:
    from rigidmotion.compiled import njit

    function = njit(cache=False)(_body)  # as docs/compiled.md writes a model, less the disk cache
    assert inlined(function).targetoptions.get("inline") == "always"
    plain = numba.njit(_body)  # numba's default error model "python": called, not inlined
    assert inlined(plain) is plain
