"""The :class:`~rigidmotion.integrate.Integrator`'s checks of its arguments and its failure reports.

A mixin (its methods on the Integrator's slots, as :class:`~.unrolled.FloatPath`): the
step ``h`` and ``t_bound`` checked and turned into a signed step and a direction, a state
or derivative row checked for shape, the right-hand side's first value checked once for
shape and finiteness, and a non-finite stage or state, or a stage value of the wrong
shape, named by stage and component.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._validation import finite_float
from ..errors import CallbackError, IntegrationError, InvalidValueError
from .stepper import RKStepper

__all__ = ["StepChecks"]


class StepChecks:
    """The Integrator's argument checks and failure reports (a mixin; see the module docstring)."""

    __slots__ = ()

    @staticmethod
    def _check_h(h: Any, name: str = "h") -> float:
        if type(h) is float and h != 0.0 and h - h == 0.0:  # fast path: finite nonzero float
            return h
        value = finite_float(h, name)
        if value == 0.0:
            raise InvalidValueError(f"{name} must be nonzero, got 0.0")
        return value

    def _as_vector(self, value: Any, name: str) -> np.ndarray:
        array = np.asarray(value, dtype=np.float64)
        if array.shape != self._shape:
            raise InvalidValueError(f"{name} must have shape {self._shape}, got shape {array.shape}")
        return array

    def _first_stage(self) -> None:
        """Evaluate ``fun(t, y)`` into the current buffer's first stage, with full checks."""
        buf = self._bufs[self._which]
        value = self._fun(self._t, buf[0].copy())
        self._nfev += 1
        if self._checked:  # shape checked once; finiteness is checked with every step's stages
            buf[1] = value
            self._f_valid = True
            return
        try:
            array = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise CallbackError(
                f"fun(t={self._t!r}, y) must return {self._n} real numbers, got {value!r}"
            ) from exc
        if array.shape != self._shape:
            raise CallbackError(
                f"fun(t={self._t!r}, y) must return shape {self._shape}, got shape {array.shape}"
            )
        bad = np.flatnonzero(~np.isfinite(array))
        if bad.size:
            raise IntegrationError(
                f"non-finite derivative at t={self._t!r}: fun(t, y) returned {array[bad].tolist()} in "
                f"components {bad.tolist()}; check the right-hand side at this state"
            )
        buf[1] = array
        self._f_valid = True
        self._checked = True

    def _direction_and_h(self, h: Any, t_bound: float | None) -> tuple[float | None, float | None, float]:
        """Signed step to try first (``None``: choose automatically), checked ``t_bound``, direction."""
        direction = 0.0
        if t_bound is not None:
            if type(t_bound) is not float or t_bound - t_bound != 0.0:
                t_bound = finite_float(t_bound, "t_bound")
            if t_bound == self._t:
                raise InvalidValueError(f"t_bound={t_bound!r} equals the current time: nothing to step")
            direction = 1.0 if t_bound > self._t else -1.0
        if h is not None:
            h = self._check_h(h)
            if direction and (h > 0.0) != (direction > 0.0):
                raise InvalidValueError(f"h={h!r} points away from t_bound={t_bound!r} (t={self._t!r})")
            return h, t_bound, direction
        h = self._h_next
        if h is None and not self._adaptive:
            raise InvalidValueError("a fixed-step integrator needs h (or first_step) for its first step")
        if h is not None and direction and (h > 0.0) != (direction > 0.0):
            h = -h
        return h, t_bound, direction

    def _check_return(self, t: float, h: float, exc: Exception) -> None:
        """Raise CallbackError if ``exc`` came from storing a stage value of the wrong shape or type
        (an error raised inside ``fun`` itself is left to propagate unchanged)."""
        tb = exc.__traceback__
        while tb is not None and tb.tb_next is not None:
            tb = tb.tb_next
        if tb is not None and tb.tb_frame.f_code is RKStepper.attempt.__code__:
            raise CallbackError(
                f"in the step from t={t!r} with h={h!r}, fun(t, y) returned a value that is not {self._n} "
                f"real numbers ({exc})"
            ) from exc

    def _check_finite(self, t: float, h: float, which: int, y_new: np.ndarray) -> None:
        """Raise IntegrationError naming the first non-finite stage or state component, if any."""
        buf = self._bufs[which]
        c = self._tableau.c.tolist()
        for stage in range(self._stepper.stages):
            bad = np.flatnonzero(~np.isfinite(buf[stage + 1]))
            if bad.size:
                raise IntegrationError(
                    f"non-finite derivative in the step from t={t!r} with h={h!r}: stage {stage + 1} of "
                    f"{self._stepper.stages}, fun(t={t + c[stage] * h!r}, y) returned "
                    f"{buf[stage + 1][bad].tolist()} in components {bad.tolist()}; check the right-hand side "
                    "there (a smaller step or max_step may avoid the singular region)"
                )
        bad = np.flatnonzero(~np.isfinite(y_new))
        if bad.size:
            raise IntegrationError(
                f"the step from t={t!r} with h={h!r} gives a non-finite state in components {bad.tolist()}: "
                "the solution overflows; check the model or reduce the step"
            )
