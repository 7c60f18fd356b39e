"""Records and model-independent helpers of the compiled loop (private).

The generated engine modules (see :mod:`rigidmotion.compiled._template`) receive a
run as three small records instead of long argument lists: the core's
:class:`~rigidmotion.integrate.control.StepConfig`, a :class:`TableauRecord` (the
method's arrays) and a :class:`RunSpec` (times, limits, output times, events).
The helpers here know nothing of the model, so they are compiled once and shared
by every engine.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..integrate.control import _LOW_WEIGHT, NORM_MAX
from ._jit import HAVE_NUMBA, njit

if HAVE_NUMBA:
    from llvmlite import ir
    from numba import carray, types
    from numba.core import cgutils
    from numba.extending import intrinsic
    from numba.np.arrayobj import populate_array

__all__ = [
    "ALL_FEATURES",
    "EVENT_COLUMNS",
    "INFO_SIZE",
    "Features",
    "RunSpec",
    "TableauRecord",
    "borrowed",
    "bracket",
    "crossing",
    "error_norm_into",
    "grow",
    "inlined",
    "keep_alive",
    "part",
    "scratch",
]

#: Columns of an event table row: kind, index, value, direction, terminal count.
EVENT_COLUMNS = 5
#: Entries of a run's info vector: status, accepted, rejected, nfev, t_stop, fault code.
INFO_SIZE = 6
_EPS = float(np.finfo(np.float64).eps)


class TableauRecord(NamedTuple):
    """A tableau's arrays for the jitted loop (writable C-contiguous float64 copies).

    ``a``, ``c`` cover the ``stages`` stages of a step followed by the continuous
    extension's extra stages (``total_stages`` in all); ``dense_pt`` is ``dense_p.T``;
    ``end_stage`` is the index of a stage that is exactly ``f(t + h, y_new)`` (-1: none).
    """

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    e: np.ndarray
    e_low: np.ndarray
    dense_pt: np.ndarray
    stages: int
    total_stages: int
    fsal: bool
    has_low: bool
    end_stage: int


class RunSpec(NamedTuple):
    """What one run does, besides step control.

    ``first_step`` > 0 is the fixed step (fixed-step methods) or the first trial
    step (adaptive ones); 0 asks for the automatic first step. ``output_times`` are
    sorted in the direction of integration and exclude ``t0``; ``events`` is the
    ``(n_events, 5)`` table (see :func:`~rigidmotion.compiled.simulate_compiled`).
    """

    t0: float
    t_end: float
    first_step: float
    adaptive: bool
    max_steps: int
    record_steps: bool
    output_times: np.ndarray
    events: np.ndarray
    n_probes: int


class Features(NamedTuple):
    """The optional parts of the loop an engine module is compiled with.

    Each is a constant of the generated module (see :mod:`rigidmotion.compiled._template`),
    so numba's dead-branch pruning removes the code of a part that is off before type
    inference: an engine without ``events`` never compiles the event search, one without
    ``adaptive`` never compiles the error norm, controller and first-step guess. An
    engine runs any run whose needs (:meth:`of`) it :meth:`covers`, with the same
    results as the engine of every part (``ALL_FEATURES``): a part that is off is one the
    run would not have entered.

    ``adaptive``: step-size control (error estimate and norm, accept/reject, automatic
    first step); ``events``: event values, crossings and their location on the dense
    output; ``output_times``: samples of the dense output at requested times.
    """

    adaptive: bool = True
    events: bool = True
    output_times: bool = True

    @classmethod
    def of(cls, spec: RunSpec) -> Features:
        """The parts a run needs."""
        return cls(bool(spec.adaptive), spec.events.shape[0] > 0, spec.output_times.shape[0] > 0)

    def covers(self, other: Features) -> bool:
        """Whether an engine with these parts runs everything ``other`` needs."""
        return all(mine or not theirs for mine, theirs in zip(self, other, strict=True))

    def code(self) -> str:
        """A short name for file names: one letter per part that is on (``a``, ``e``, ``o``), ``-`` if off."""
        return "".join(letter if on else "-" for letter, on in zip("aeo", self, strict=True))

    def line(self) -> str:
        """The template's ``# @features`` line with these parts."""
        values = ", ".join(str(bool(on)) for on in self)
        return f"ADAPTIVE, EVENTS, OUTPUT_TIMES = {values}"


#: An engine with every part (what :func:`~rigidmotion.compiled.simulate_batch` compiles).
ALL_FEATURES = Features()


@njit
def grow(rows, n):
    """``rows`` with room for row ``n`` (doubled when full)."""
    if n < rows.shape[0]:
        return rows
    bigger = np.empty((max(2 * rows.shape[0], 4), rows.shape[1]))
    for i in range(rows.shape[0]):
        for j in range(rows.shape[1]):
            bigger[i, j] = rows[i, j]
    return bigger


@njit
def crossing(direction, g_old, g_new):
    """Whether ``g`` crosses zero in the step, as :mod:`rigidmotion.integrate.events` rules.

    A zero at the step start belongs to the previous step; ``direction`` filters.
    """
    if g_old == 0.0:
        return False
    up = g_old < 0.0 <= g_new
    down = g_old > 0.0 >= g_new
    return (up and direction >= 0.0) or (down and direction <= 0.0)


@njit
def bracket(t_old, t_new, g_old, g_new):
    """``(lo, hi, g_lo, g_hi, xtol)``: the crossing's bracket in increasing time and Brent's tolerance."""
    if t_old < t_new:
        lo, hi, g_lo, g_hi = t_old, t_new, g_old, g_new
    else:
        lo, hi, g_lo, g_hi = t_new, t_old, g_new, g_old
    return lo, hi, g_lo, g_hi, 4.0 * _EPS * max(abs(lo), abs(hi), 1e-300)


@njit(inline="always")
def _weighted_into(error, scale, w, norm):
    """:func:`~rigidmotion.integrate.control.weighted_norm` with ``w = error / scale`` in a buffer."""
    n = error.shape[0]
    for i in range(n):
        w[i] = error[i] / scale[i]
    if norm == NORM_MAX:  # np.max(np.abs(w)): NaN propagates
        m = abs(w[0])
        for i in range(1, n):
            v = abs(w[i])
            if v > m or v != v:
                m = v
        return m
    return math.sqrt(np.dot(w, w) / n)  # the core's very BLAS dot, so the sum is the same


@njit(inline="always")
def error_norm_into(error, y_old, y_new, config, scale, w, error_low, has_low):
    """The core's :func:`~rigidmotion.integrate.control.error_norm` (and ``error_scale``) written
    for speed: the same rule and the same float operations in the same order, into the
    buffers ``scale`` and ``w`` instead of five temporary arrays per step.

    ``error_low`` is used when ``has_low`` (DOP853). ``tests/compiled/test_error_norm.py``
    checks that both agree bit for bit; change them together.
    """
    for i in range(error.shape[0]):
        a, b = abs(y_old[i]), abs(y_new[i])
        m = a if (a > b or a != a) else b  # np.maximum: NaN propagates
        scale[i] = config.atol[i] + config.rtol[i] * m
    err = _weighted_into(error, scale, w, config.norm)
    if has_low:
        err_low = _weighted_into(error_low, scale, w, config.norm)
        denominator = err * err + _LOW_WEIGHT * err_low * err_low
        err = err * err / math.sqrt(denominator) if denominator > 0.0 else 0.0
    return err if math.isfinite(err) else math.inf


# -- arrays without a reference count ---------------------------------------------------------
#
# Numba counts references to an array's memory with atomic increments and decrements, and
# it emits them wherever an array is passed to a function or taken from a record; in the
# step loop they cost more than the arithmetic (measured: two thirds of its time, and worse
# in a parallel batch, where the threads' counts on shared arrays contend). A *borrowed*
# view has no reference count (its meminfo is NULL, which numba's increments skip): the
# loop works on borrowed views of arrays whose owners outlive it, the caller's arguments
# or buffers that :func:`keep_alive` holds until the loop ends.

if HAVE_NUMBA:

    @intrinsic
    def _data_pointer(typingctx, array, offset):
        """Pointer to element ``offset`` of the C-contiguous ``array``'s data."""
        sig = types.CPointer(array.dtype)(array, offset)

        def codegen(context, builder, signature, args):
            data = context.make_array(signature.args[0])(context, builder, args[0]).data
            return builder.gep(data, [args[1]])

        return sig, codegen

    @njit(inline="always")
    def borrowed(array):
        """A view of the C-contiguous ``array`` without a reference count (see above)."""
        return carray(_data_pointer(array, 0), array.shape)

    @njit(inline="always")
    def part(store, offset, shape):
        """A borrowed C-contiguous view of ``shape`` into the flat ``store`` from ``offset``."""
        return carray(_data_pointer(store, offset), shape)

    @intrinsic
    def scratch(typingctx, size):
        """A zeroed float64 array of the literal ``size`` on the stack of the function it is
        used in (which must not return it): a buffer the compiler can keep in registers.

        Numba has no stack arrays; this one is an LLVM ``alloca`` in the entry block of the
        function that calls it (once per call site, zeroed there once, like ``np.zeros``),
        wrapped as an array without a reference count. When every access to it has a
        constant index, as in the stage loop once the model is inlined and its loops
        unrolled, LLVM turns its entries into registers: the state the model reads and the
        outputs it writes no longer go through memory.
        """
        if not isinstance(size, types.IntegerLiteral):
            return None
        n = size.literal_value
        array_type = types.Array(types.float64, 1, "C")

        def codegen(context, builder, signature, args):
            element = context.get_value_type(types.float64)
            storage = cgutils.alloca_once(builder, ir.ArrayType(element, n))  # zeroed at the entry
            array = context.make_array(array_type)(context, builder)
            intp = context.get_value_type(types.intp)
            populate_array(array, data=builder.bitcast(storage, element.as_pointer()),
                           shape=[ir.Constant(intp, n)], strides=[ir.Constant(intp, 8)],
                           itemsize=ir.Constant(intp, 8), meminfo=None)  # fmt: skip
            return array._getvalue()

        return array_type(size), codegen


@njit
def keep_alive(owner):
    """Uses ``owner``, so that it lives (and its borrowed views stay valid) up to this call."""
    return owner.shape[0]


# Options of a jitted function under which its inlined copy computes what its own compiled
# code computes: numba's IR inlining compiles the copy with the caller's options (nopython,
# error_model "numpy", no fastmath, bounds checks as NUMBA_BOUNDSCHECK says: off by default),
# so a function compiled otherwise is called, not inlined. Any nogil (it only releases the GIL
# in the Python entry wrapper, which an inlined body has none of) and boundscheck False (no
# checks, as the caller's default) are safe; boundscheck True is not (the copy would not check).
_INLINE_SAFE = {"nopython": True, "error_model": "numpy", "boundscheck": None, "cache": True}
_INLINE_ANY = ("inline", "nogil")


def inlined(function):
    """``function`` (a numba dispatcher) as a copy that numba inlines into its callers.

    A jitted call passes every array as a struct and increments and decrements its
    reference count on entry and exit (~20 ns per call with three arrays, measured in
    the step loop); inlined into the stage loop, the model's body is part of the loop
    and those counts cancel. Numba's ``inline="always"`` inlines the Python source at
    the call site and compiles it with the caller's options, so a function whose own
    options differ (``fastmath``, ``parallel``, another ``error_model``, ``boundscheck=True``)
    is returned as it is and called; ``nogil`` and ``boundscheck=False`` change nothing an
    inlined copy computes.
    """
    options = dict(getattr(function, "targetoptions", {"parallel": True}))
    for key in _INLINE_ANY:
        options.pop(key, None)
    if options.get("boundscheck") is False:
        options["boundscheck"] = None
    unsafe = options.get("error_model") != "numpy"  # numba's default is "python" (raises on x / 0)
    if unsafe or any(_INLINE_SAFE.get(key, "unsafe") != value for key, value in options.items()):
        return function
    return njit(inline="always", cache=False)(function.py_func)
