"""What every body shares: integrator set-up, stepping, landing on times (private).

A body owns a flat float64 array ``y`` (the integrator's state) and turns it into
state objects for the user's callbacks. Bodies with an attitude re-centre a local
attitude chart at the start of every step (see :mod:`rigidmotion.bodies.layout`),
through the Integrator's ``begin_step`` hook, in place.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, NamedTuple

import numpy as np

from .._validation import finite_float
from ..errors import CallbackError, InvalidTypeError, InvalidValueError, NonFiniteError
from ..integrate import Integrator

__all__ = ["BodyStep", "callback_name", "check_callback_result_finite"]

_new = tuple.__new__


class BodyStep(NamedTuple):
    """What one call of ``body.step()`` did.

    Attributes
    ----------
    t_old, t : float
        Time before and after the step, s.
    dt : float
        The step taken, s (negative when integrating backwards).
    dt_next : float
        The step the controller suggests next (the same ``dt`` for fixed steps).
    error_norm : float
        Normalized error estimate of the accepted step (<= 1 for adaptive steps;
        NaN when the method has no error estimate).
    n_rejected : int
        Attempts discarded before this step was accepted.
    """

    t_old: float
    t: float
    dt: float
    dt_next: float
    error_norm: float
    n_rejected: int


def check_callback_result_finite(values: Any, callback: Any, t: float, what: str) -> None:
    """Raise a CallbackError naming ``callback`` if any value is not finite."""
    total = 0.0
    for v in values:
        total += v
    if not math.isfinite(total):
        bad = [i for i, v in enumerate(values) if not math.isfinite(v)]
        raise CallbackError(
            f"{callback_name(callback)} returned a non-finite {what} at t={t!r}: "
            f"{list(values)!r} (non-finite entries {bad})"
        )


def callback_name(callback: Any) -> str:
    """A readable name for a user callback, for error messages."""
    name = getattr(callback, "__qualname__", None) or getattr(callback, "__name__", None)
    return f"callback {name!r}" if name else f"callback {callback!r}"


def tolerance_array(value: Any, groups: list[tuple[str, int]], name: str) -> float | np.ndarray:
    """A scalar tolerance, or a per-component array from a ``{group: tolerance}`` mapping.

    Groups not named in the mapping get the mapping's ``"default"`` entry (if any),
    else ``None`` is an error.
    """
    if not isinstance(value, Mapping):
        return value  # the integrator checks scalars (rtol >= 0, atol > 0) with its own messages
    known = {group for group, _ in groups}
    unknown = set(value) - known - {"default"}
    if unknown:
        raise InvalidValueError(
            f"{name} names unknown state group(s) {sorted(unknown)}; groups are {sorted(known)}"
        )
    parts = []
    for group, size in groups:
        if group not in value and "default" not in value:
            raise InvalidValueError(f"{name} has no entry for {group!r} and no 'default'")
        parts.append(
            np.full(size, _non_negative(value.get(group, value.get("default")), f"{name}[{group!r}]"))
        )
    return np.concatenate(parts)


def _non_negative(value: Any, name: str) -> float:
    result = finite_float(value, name)
    if result < 0.0:
        raise InvalidValueError(f"{name} must be >= 0, got {result!r}")
    return result


class _Body:
    """Integration bookkeeping shared by every body (private base class)."""

    def _init_integrator(
        self, y0: np.ndarray, t0: float, method: str, groups: list[tuple[str, int]], options: dict[str, Any],
        begin_step: Any = None,
    ) -> None:
        if not isinstance(method, str):
            raise InvalidTypeError(f"method must be a method name, got {method!r}")
        options = dict(options)
        options.setdefault("rtol", 1e-6)
        options.setdefault("atol", 1e-9)
        options["rtol"] = tolerance_array(options["rtol"], groups, "rtol")
        options["atol"] = tolerance_array(options["atol"], groups, "atol")
        self._groups = groups
        float_steps = options.pop("float_steps", True)
        if not isinstance(float_steps, bool):
            raise InvalidTypeError(f"float_steps must be True or False, got {float_steps!r}")
        float_fun = self._rhs_floats if float_steps else None  # fixed steps on floats where they apply
        self._integrator = Integrator(self._rhs, finite_float(t0, "t0"), y0, method=method,
                                      begin_step=begin_step, float_fun=float_fun, **options)  # fmt: skip
        self._fixed_dt = options.get("first_step")

    def _rhs(self, t: float, y: Any) -> Any:  # pragma: no cover - abstract
        raise NotImplementedError

    def _rhs_floats(self, t: float, y: Any) -> Any:  # pragma: no cover - abstract
        """:meth:`_rhs` on a tuple of floats, returning floats (the Integrator's ``float_fun``)."""
        raise NotImplementedError

    # ------------------------------------------------------------------ public
    @property
    def time(self) -> float:
        """Current time, s."""
        return self._integrator.t

    @property
    def integrator(self) -> Integrator:
        """The underlying :class:`~rigidmotion.integrate.Integrator` (read it, do not step it)."""
        return self._integrator

    @property
    def nfev(self) -> int:
        """Number of right-hand-side evaluations so far."""
        return self._integrator.nfev

    def step(self, dt: float | None = None, t_bound: float | None = None) -> BodyStep:
        """Take one step.

        Parameters
        ----------
        dt : float, optional
            Fixed-step methods take exactly ``dt`` (default: the last one, or the
            ``first_step`` option). Adaptive methods try ``dt`` first (default:
            the controller's suggestion) and shrink it until the error is met.
        t_bound : float, optional
            Never step past this time; the step is clipped to land on it exactly.
        """
        if dt is not None and (type(dt) is not float or dt - dt != 0.0 or dt == 0.0):  # else finite, non-zero
            dt = finite_float(dt, "dt")
            if dt == 0.0:
                raise InvalidValueError("dt must be non-zero")
        t_old, t, h, error, h_next, rejected = self._integrator.advance(dt, t_bound)
        return _new(BodyStep, (t_old, t, h, h_next, error, rejected))

    def advance_to(self, t: float, dt: float | None = None) -> list[BodyStep]:
        """Step until the body's time is exactly ``t`` (forwards or backwards).

        ``dt`` is the step for fixed-step methods (default: the last step or the
        ``first_step`` option) and the first trial step for adaptive ones.
        Returns the steps taken.
        """
        target = finite_float(t, "t")
        steps = []
        direction = 1.0 if target >= self.time else -1.0
        trial = dt
        while self.time != target:
            if trial is None and not self._integrator.adaptive and self._integrator.h_next is None:
                raise InvalidValueError("a fixed-step method needs dt (or the first_step option) to advance")
            if trial is not None:
                trial = math.copysign(abs(trial), direction)
            steps.append(self.step(trial, t_bound=target))
            trial = dt if not self._integrator.adaptive else None
        return steps


def as_callable(value: Any, name: str) -> Any:
    """Check that ``value`` is callable, with a clear error otherwise."""
    if not callable(value):
        raise InvalidTypeError(f"{name} must be callable as {name}(t, state), got {value!r}")
    return value


def require_finite_state(values: list[float], name: str) -> None:
    """Raise NonFiniteError naming the entries of an initial state that are not finite."""
    bad = [i for i, v in enumerate(values) if not math.isfinite(v)]
    if bad:
        raise NonFiniteError(f"{name} has non-finite entries at flat indices {bad}")
