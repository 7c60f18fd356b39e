"""The one generic explicit Runge-Kutta stepper, and the automatic initial step.

:class:`RKStepper` consumes any :class:`~rigidmotion.integrate.tableau.ButcherTableau`.
Its work arrays are preallocated once. The stage buffer ``K`` holds the state in
row 0 and the stage derivatives ``k_1 .. k_{s+m}`` in rows ``1 .. s+m``; the
coefficients, scaled by ``h`` once per attempt, carry a leading 1 for the state, so
that every stage argument ``y + h sum_j a_ij k_j`` is one small dot product
(for 13 components a NumPy call costs ~0.5 us whatever its length, so one call per
stage is the cheapest form; measured in ``benchmarks/bench_solve.py``).

Two buffers alternate: an accepted step's stages stay intact in the "previous"
buffer for dense output while the next step is computed in the other one.

>>> import numpy as np
>>> from rigidmotion.integrate import get_tableau
>>> stepper = RKStepper(get_tableau("RK4"), 1)
>>> K = stepper.buffer(0)
>>> K[0] = [1.0]; K[1] = [-1.0]           # y and f(t, y) for y' = -y
>>> y_new = stepper.attempt(lambda t, y: -y, 0.0, 0.1, 0)
>>> bool(abs(y_new[0] - np.exp(-0.1)) < 1e-7)
True
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ..errors import InvalidTypeError
from .control import StepConfig, dense_coefficients, first_step, first_step_trial, make_config
from .norms import NORMS
from .tableau import ButcherTableau

__all__ = ["RKStepper", "initial_step", "select_initial_step"]

_dot = np.dot
_multiply = np.multiply


class RKStepper:
    """Preallocated work arrays and the stage loop for one tableau and state size ``n``.

    The caller owns the meaning of the buffers: before :meth:`attempt` the buffer
    ``which`` must hold ``y`` in row 0 and ``f(t, y)`` in row 1.
    """

    __slots__ = (
        "_base",
        "_bufs",
        "_c",
        "_coef",
        "_dense_coef",
        "_err_low_row",
        "_err_row",
        "_flat",
        "_h",
        "_heads",
        "_hvec",
        "_ones",
        "_p_t",
        "_rows",
        "_weights_row",
        "dense_stages",
        "fsal",
        "n",
        "stages",
        "tableau",
    )

    def __init__(self, tableau: ButcherTableau, n: int) -> None:
        self.tableau = tableau
        self.n = n
        s = tableau.stages
        self.stages = s
        self.fsal = tableau.fsal
        self.dense_stages = tableau.dense_stages
        total = s + tableau.dense_stages
        # Coefficient matrix: rows 0..s-1 stages, s weights, s+1 error, s+2 low error.
        m = np.zeros((s + 3, 1 + s))
        m[:s, 0] = 1.0
        m[:s, 1:] = tableau.a
        m[s, 0] = 1.0
        m[s, 1:] = tableau.b
        if tableau.b_error is not None:
            m[s + 1, 1:] = tableau.b_error
        if tableau.b_error_low is not None:
            m[s + 2, 1:] = tableau.b_error_low
        self._base = m.copy()
        self._coef = m
        # Column scale [1, h, h, ...]: one broadcast multiply per attempt scales every
        # coefficient by h and keeps the state's coefficient (1 or 0).
        self._hvec = np.ones(1 + s)
        self._h = math.nan  # the step the coefficients are currently scaled for
        self._rows = [m[i, : i + 1] for i in range(s)]
        self._weights_row = m[s]
        self._err_row = m[s + 1]
        self._err_low_row = m[s + 2]
        self._c = tableau.c.tolist()
        self._bind((np.zeros((1 + total, n)), np.zeros((1 + total, n))))
        self._ones = np.ones(s * n)
        dense = np.zeros((tableau.dense_stages, 1 + total))
        dense[:, 0] = 1.0
        dense[:, 1:] = tableau.dense_a
        self._dense_coef = dense
        self._p_t = tableau.dense_p.T

    def _bind(self, bufs: tuple[np.ndarray, np.ndarray]) -> None:
        """Use ``bufs`` as the stage buffers, with the views each stage reads into them."""
        s = self.stages
        self._bufs = bufs
        self._heads = tuple(tuple(buf[: i + 1] for i in range(s + 1)) for buf in bufs)
        self._flat = tuple(buf[1 : 1 + s].reshape(-1) for buf in bufs)

    def __getstate__(self) -> dict:
        # The views (stage heads, scaled coefficient rows) would be copied as independent
        # arrays and go stale: keep the data, rebuild the views. The buffers themselves go
        # through the copy's memo, so an owner holding them (the Integrator) still shares them.
        return {"tableau": self.tableau, "n": self.n, "bufs": self._bufs}

    def __setstate__(self, state: dict) -> None:
        self.__init__(state["tableau"], state["n"])
        self._bind(state["bufs"])

    @property
    def buffers(self) -> tuple[np.ndarray, np.ndarray]:
        """The two stage buffers (see :meth:`buffer`)."""
        return self._bufs

    def buffer(self, which: int) -> np.ndarray:
        """Stage buffer ``which`` (0 or 1): row 0 the state, rows 1.. the stages."""
        return self._bufs[which]

    def attempt(self, fun: Callable, t: float, h: float, which: int) -> np.ndarray:
        """Compute stages 2..s in buffer ``which`` and return ``y_new`` (a fresh array)."""
        if h != self._h:  # fixed steps (and repeated trials) reuse the scaled coefficients
            hvec = self._hvec
            hvec.fill(h)
            hvec[0] = 1.0
            _multiply(self._base, hvec, self._coef)
            self._h = h
        buf = self._bufs[which]
        heads = self._heads[which]
        rows = self._rows
        c = self._c
        yi = None
        for i in range(1, self.stages):
            yi = rows[i].dot(heads[i])
            buf[i + 1] = fun(t + c[i] * h, yi)
        if self.fsal:
            return yi
        return self._weights_row.dot(heads[self.stages])

    def stages_sum(self, which: int) -> float:
        """Sum of every stage value of the last attempt: non-finite iff a stage is (or overflows)."""
        return float(self._flat[which].dot(self._ones))

    def error_vector(self, which: int) -> np.ndarray:
        """``h * sum(b_error_i k_i)`` of the last attempt in buffer ``which``."""
        return self._err_row.dot(self._heads[which][self.stages])

    def error_vector_low(self, which: int) -> np.ndarray:
        """``h * sum(b_error_low_i k_i)`` (DOP853's third-order estimate)."""
        return self._err_low_row.dot(self._heads[which][self.stages])

    def dense_extra_stages(self, fun: Callable, t: float, h: float, which: int) -> int:
        """Evaluate the extra dense-output stages in buffer ``which``; returns their count."""
        buf = self._bufs[which]
        s = self.stages
        coef = self._dense_coef.copy()
        coef[:, 1:] *= h
        for j, node in enumerate(self.tableau.dense_c.tolist()):
            row = s + j
            yi = _dot(coef[j, : row + 1], buf[: row + 1])
            buf[row + 1] = fun(t + node * h, yi)
        return self.dense_stages

    def dense_coefficients(self, h: float, which: int) -> np.ndarray:
        """``h * P^T K``: the monomial coefficients (theta**1 .. theta**d) of the step's interpolant."""
        return dense_coefficients(self._p_t, self._bufs[which][1:], h)


def select_initial_step(
    fun: Callable,
    t0: float,
    y0: np.ndarray,
    f0: np.ndarray,
    direction: float,
    error_order: int,
    rtol: float | np.ndarray,
    atol: float | np.ndarray,
    norm: Callable,
    max_step: float = math.inf,
) -> tuple[float, int]:
    """Starting step size of Hairer, Norsett & Wanner (*Solving ODEs I*, Sect. II.4).

    Returns ``(h_abs, nfev)``: one derivative evaluation at a trial Euler step is
    used to estimate the second derivative. ``norm`` is
    :func:`~rigidmotion.integrate.norms.rms_norm` or ``max_norm``. A thin wrapper
    of :func:`initial_step` (the rules are :func:`~rigidmotion.integrate.control.first_step_trial`
    and :func:`~rigidmotion.integrate.control.first_step`).

    >>> import numpy as np
    >>> from rigidmotion.integrate.norms import rms_norm
    >>> y0 = np.array([1.0]); h, nfev = select_initial_step(
    ...     lambda t, y: -y, 0.0, y0, -y0, 1.0, 4, 1e-6, 1e-9, rms_norm)
    >>> nfev, round(h, 6)
    (1, 0.025124)
    """
    names = [name for name, function in NORMS.items() if function is norm]
    if not names:
        raise InvalidTypeError(f"norm must be one of rms_norm, max_norm, got {norm!r}")
    config = make_config(y0.size, rtol, atol, norm=names[0], error_order=float(error_order))
    return initial_step(fun, t0, y0, f0, direction, config, max_step)


def initial_step(fun: Callable, t0: float, y0: np.ndarray, f0: np.ndarray, direction: float,
                 config: StepConfig, max_step: float) -> tuple[float, int]:  # fmt: skip
    """``(h_abs, 1)``: the core's initial step around its one evaluation ``fun(t0 + h0, y0 + h0 f0)``."""
    h0 = first_step_trial(y0, f0, config, max_step)
    f1 = np.asarray(fun(t0 + h0 * direction, y0 + (h0 * direction) * f0), dtype=np.float64)
    return first_step(y0, f0, f1, h0, config, max_step), 1
