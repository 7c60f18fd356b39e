"""MAPLEAF's integrators, running on the core engine (:class:`rigidmotion.integrate.Integrator`).

An integrator is called as ``integrator(initVal, initTime, derivativeFunc, dt)`` on a
MAPLEAF-style value (a number, Vector, ``RigidBodyState``, ``RigidBodyState_3DoF`` or a
``StateList`` of them) and returns an :class:`IntegrationResult`. The value is
flattened to an array, stepped by the core Runge-Kutta engine and rebuilt; 6-DoF
attitudes use the core bodies' Lie-group chart (see :mod:`rigidmotion.mapleaf._layout`).
Every call starts afresh from the value it is given: no derivative is reused from
an earlier call.

Adaptive error control: a step is accepted when every component of the embedded
error estimate is at most ``targetError`` in its own units (metres, m/s, and the
number units of extra variables), and at most ``targetError / 100`` for attitude
(radians) and body rates (rad/s), which keeps MAPLEAF's weight of 100 on
rotation. That is the core engine's max-norm with ``rtol = 0`` and these
absolute tolerances. ``errorMagEstimate`` is that error in units of ``targetError``.

Methods are the core registry's (:func:`rigidmotion.integrate.get_tableau`), where
MAPLEAF's names are aliases of the same methods: ``RK12Adaptive`` is ``RK12Midpoint``
(the explicit midpoint rule with Euler's step as the error estimate, as in MAPLEAF),
``RK23Adaptive`` is ``RK23``, ``RK45Adaptive`` is ``RK45``, ``RK78Adaptive`` is ``RK78``.

The requested ``dt`` is the first attempt, even above ``maxTimeStep`` (as in MAPLEAF);
``maxTimeStep`` bounds the suggested next step, ``dt * timeStepAdaptationFactor``.

>>> f = integratorFactory("RK4")
>>> result = f(1.0, 0.0, lambda t, y: -y, 0.1)
>>> round(result.newValue, 12), result.dt  # RK4 on y' = -y: 1 - h + h^2/2 - h^3/6 + h^4/24
(0.9048375, 0.1)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._validation import finite_float
from ..errors import InvalidTypeError, InvalidValueError, UnknownNameError
from ..integrate import ConstantController, IController, Integrator, PIDController, get_tableau
from ._layout import _State6DoF, layout_for
from ._settings import PREFIX, read_adaptive_settings

__all__ = ["AdaptiveIntegrator", "ClassicalIntegrator", "IntegrationResult", "integratorFactory"]

# MAPLEAF's rotational error weight: rotation errors (rad, rad/s) count 100 times.
_ROTATION_WEIGHT = 100.0
# MAPLEAF retries a rejected step with a third of it; the constant controller does too.
_CONSTANT_REJECT_FACTOR = 1.0 / 3.0
# Largest factor for a step retried after a rejection (the core's default).
_REJECT_MAX = 0.9
_CONTROLLERS = ("elementary", "pid", "constant")


class IntegrationResult:
    """What one integrator call did (MAPLEAF's fields).

    Attributes
    ----------
    newValue
        The value at ``initTime + dt``.
    dt : float
        The step actually taken (an adaptive step may be smaller than requested).
    derivativeEstimate
        The mean rate over the step, ``(new - old) / dt`` per component; for the
        attitude, the mean angular velocity (global frame).
    timeStepAdaptationFactor : float
        Suggested next step divided by ``dt`` (1 for fixed steps).
    errorMagEstimate : float
        Error estimate of the accepted step in units of ``targetError`` (0 for fixed steps).
    """

    __slots__ = ("_derivative", "_pending", "dt", "errorMagEstimate", "newValue", "timeStepAdaptationFactor")

    def __init__(
        self,
        newValue: Any,
        dt: float,
        derivativeEstimate: Any,
        timeStepAdaptationFactor: float = 1.0,
        errorMagEstimate: float = 0.0,
    ) -> None:
        self.newValue = newValue
        self.dt = dt
        self._derivative = derivativeEstimate
        self._pending: Any = None
        self.timeStepAdaptationFactor = timeStepAdaptationFactor
        self.errorMagEstimate = errorMagEstimate

    @classmethod
    def _deferred(
        cls, newValue: Any, dt: float, derivative: Any, factors: tuple[float, float]
    ) -> IntegrationResult:
        """A result whose ``derivativeEstimate`` is ``derivative()``, built on first access.

        MAPLEAF's simulator never reads it, and building it costs as much as the rest of
        a step's bookkeeping.
        """
        result = cls(newValue, dt, None, *factors)
        result._pending = derivative
        return result

    @property
    def derivativeEstimate(self) -> Any:
        """The mean rate over the step (see the class docstring)."""
        pending = self._pending
        if pending is not None:
            self._derivative, self._pending = pending(), None
        return self._derivative

    @derivativeEstimate.setter
    def derivativeEstimate(self, value: Any) -> None:
        self._derivative, self._pending = value, None

    def __repr__(self) -> str:
        return (
            f"IntegrationResult(newValue={self.newValue!r}, dt={self.dt!r}, "
            f"derivativeEstimate={self.derivativeEstimate!r}, "
            f"timeStepAdaptationFactor={self.timeStepAdaptationFactor!r}, "
            f"errorMagEstimate={self.errorMagEstimate!r})"
        )


class _CompatIntegrator:
    """Shared call logic: flatten, step the core Integrator, rebuild (private base)."""

    _adaptive = False

    def __init__(self, method: str) -> None:
        if not isinstance(method, str):
            raise InvalidTypeError(f"the integration method must be a name, got {method!r}")
        self.method = method
        self.tableau = get_tableau(method)
        self._integrator: Integrator | None = None
        self._key: Any = None
        self._active: Any = None

    def _settings(self) -> tuple[Any, ...]:
        """Everything the engine options depend on (besides the layout)."""
        return ()

    def _engine_options(self, groups: tuple[str, ...]) -> dict[str, Any]:
        return {"adaptive": False}

    def _factors(self, result: Any) -> tuple[float, float]:
        return 1.0, 0.0

    def _engine(self, layout: Any, t0: float, y0: list[float], fused: bool) -> Integrator:
        """The core Integrator for this layout and these settings (reused while they stay)."""
        key = (layout.groups, fused, self._settings())
        if self._integrator is not None and key == self._key:
            self._integrator.reset(t0, np.array(y0))
            return self._integrator
        rhs = self._rhsFused if fused else self._rhs
        # Fixed steps run on floats where the Integrator takes them (the core bodies' float path).
        options = {"float_fun": self._rhsFusedFloats if fused else self._rhsFloats}
        options.update(self._engine_options(layout.groups))
        self._integrator = Integrator(rhs, t0, y0, self.tableau, **options)
        self._key = key
        return self._integrator

    def _rhs(self, t: float, y: np.ndarray) -> list[float]:
        layout, derivative_func = self._active
        values = y.tolist()
        derivative = derivative_func(t, layout.build(values, 0))
        out: list[float] = []
        layout.rate(derivative, values, 0, out)
        return out

    def _rhsFused(self, t: float, y: np.ndarray) -> Any:
        """The chart rates straight from a 6-DoF body's ``_chartRates`` (no derivative object)."""
        layout, chart_rates = self._active
        return chart_rates(t, y.tolist(), layout.q0)

    def _rhsFloats(self, t: float, y: tuple[float, ...]) -> list[float]:
        """:meth:`_rhs` on a tuple of floats (the core Integrator's ``float_fun``).

        The Integrator takes fixed steps of a method without an error estimate on
        floats with it (:mod:`rigidmotion.integrate.unrolled`), as the core bodies do:
        each component's arithmetic is the same whatever the other components, so a
        StatefulRigidBody's rigid part equals the plain body's to the bit. Adaptive
        steps (and states above its float size) stay on its NumPy rows.
        """
        layout, derivative_func = self._active
        values = list(y)
        derivative = derivative_func(t, layout.build(values, 0))
        out: list[float] = []
        layout.rate(derivative, values, 0, out)
        return out

    def _rhsFusedFloats(self, t: float, y: tuple[float, ...]) -> Any:
        """:meth:`_rhsFused` on a tuple of floats (see :meth:`_rhsFloats`)."""
        layout, chart_rates = self._active
        return chart_rates(t, y, layout.q0)

    def __call__(self, initVal: Any, initTime: float, derivativeFunc: Any, dt: float) -> IntegrationResult:
        """Advance ``initVal`` from ``initTime`` by ``dt`` with rates ``derivativeFunc(time, value)``."""
        if not callable(derivativeFunc):
            raise InvalidTypeError(
                f"derivativeFunc must be callable as f(time, value), got {derivativeFunc!r}"
            )
        t0 = finite_float(initTime, "initTime")
        step = finite_float(dt, "dt")
        layout = layout_for(initVal)
        y0: list[float] = []
        layout.flatten(initVal, y0)
        if step == 0.0:
            return IntegrationResult(layout.build(y0, 0), 0.0, derivativeFunc(t0, initVal))
        # A layer RigidBody's own derivative offers its chart rates: the 6-DoF chart array
        # is then integrated with them directly (the same rates, without the derivative
        # object and its round trip through the global frame).
        chart_rates = getattr(derivativeFunc, "_chartRates", None) if type(layout) is _State6DoF else None
        integrator = self._engine(layout, t0, y0, chart_rates is not None)
        self._active = (layout, derivativeFunc if chart_rates is None else chart_rates)
        try:
            result = integrator.step(step, t_bound=t0 + step if self._adaptive else None)
        finally:
            self._active = None
        y_new, h = result.y, result.h  # y: a fresh array, safe to keep

        def derivative() -> Any:
            return layout.derivative(((y_new - np.array(y0)) / h).tolist(), 0)

        new_value = layout.build(y_new.tolist(), 0)
        return IntegrationResult._deferred(new_value, h, derivative, self._factors(result))


class ClassicalIntegrator(_CompatIntegrator):
    """A fixed-step integrator: ``Euler``, ``RK2Midpoint``, ``RK2Heun``, ``RK4``, ``RK4_3/8``
    (or any method of :func:`rigidmotion.integrate.methods`, used with a fixed step).

    >>> ClassicalIntegrator("Euler")(1.0, 0.0, lambda t, y: 2.0, 0.5).newValue
    2.0
    """

    def __init__(self, method: str = "Euler") -> None:
        super().__init__(method)


class AdaptiveIntegrator(_CompatIntegrator):
    """An adaptive integrator (embedded pair) with MAPLEAF's settings.

    Parameters
    ----------
    method : str
        ``RK12Adaptive``, ``RK23Adaptive``, ``RK45Adaptive``, ``RK78Adaptive`` (or any
        embedded pair of :func:`rigidmotion.integrate.methods`).
    controller : {"elementary", "PID", "constant"}
        Case-insensitive. ``elementary``: the library's I controller; ``PID``: the
        library's PID filter controller (Soderlind's H312PID); ``constant``: keep the
        step, a rejected step is retried with a third of it.
    targetError : float
        Error bound per component (see the module docstring), > 0.
    maxMinSafetyFactors : (float, float, float or None)
        Largest and smallest step factor, and the safety factor (None: 0.9).
    PIDCoeffs : three floats
        Kept for reference (``self.PIDCoeffs``); the PID filter has its own gains.
    maxTimeStep, minTimeStep : float
        Step limits, s. A requested step above ``maxTimeStep`` is tried as it is (as in
        MAPLEAF); the suggested next step is kept within the limits. A step that cannot
        meet ``targetError`` at ``minTimeStep`` raises :class:`~rigidmotion.errors.StepSizeError`.
    discardedTimeStepCallback : callable, optional
        Called as ``callback(integrator)`` for every discarded attempt.

    Attributes can be changed between calls; they take effect on the next call.
    """

    _adaptive = True

    def __init__(
        self,
        method: str = "RK45Adaptive",
        controller: str = "constant",
        targetError: float = 0.001,
        maxMinSafetyFactors: Any = (1.5, 0.3, 0.9),
        PIDCoeffs: Any = (1.0, 0.1, 0.0),
        maxTimeStep: float = 5,
        minTimeStep: float = 0.0001,
        discardedTimeStepCallback: Any = None,
    ) -> None:
        super().__init__(method)
        if not self.tableau.adaptive:
            raise InvalidValueError(
                f"method {method!r} has no error estimate, so it cannot adapt its step; use RK12Adaptive, "
                "RK23Adaptive, RK45Adaptive or RK78Adaptive"
            )
        maxFactor, minFactor, safetyFactor = maxMinSafetyFactors
        self.controller = controller
        self.targetError = targetError
        self.maxFactor = maxFactor
        self.minFactor = minFactor
        self.safetyFactor = 0.9 if safetyFactor is None else safetyFactor
        self.PIDCoeffs = None if PIDCoeffs is None else tuple(PIDCoeffs)
        self.maxTimeStep = maxTimeStep
        self.minTimeStep = minTimeStep
        self.discardedTimeStepCallback = discardedTimeStepCallback
        self.firstSameAsLast = False  # MAPLEAF's flag; no derivative is ever reused across calls
        self._engine_options(())  # validate now

    def _settings(self) -> tuple[Any, ...]:
        return (
            self.controller, self.targetError, self.minFactor, self.maxFactor, self.safetyFactor,
            self.minTimeStep, self.maxTimeStep,
        )  # fmt: skip

    def _engine_options(self, groups: tuple[str, ...]) -> dict[str, Any]:
        name, target, low, high, safety, min_step, max_step = _checked(*self._settings())
        callback = self.discardedTimeStepCallback
        if callback is not None and not callable(callback):
            raise InvalidTypeError(f"discardedTimeStepCallback must be callable or None, got {callback!r}")
        self._maxStep = max_step  # bounds the suggested next step (_factors)
        atol = np.array([target / _ROTATION_WEIGHT if g == "rotation" else target for g in groups])
        options = {
            "adaptive": True,
            "rtol": 0.0,
            "atol": atol if atol.size else target,
            "norm": "max",
            "min_step": min_step,
            # MAPLEAF tries the requested step first, even above maxTimeStep, so the engine
            # has no upper limit; maxTimeStep bounds the suggested next step (_factors).
            "max_step": math.inf,
            "controller": _core_controller(name, safety, low, high),
            "on_reject": self._on_reject,
        }
        return options

    def _on_reject(self, t: float, h: float, error_norm: float) -> None:
        if self.discardedTimeStepCallback is not None:
            self.discardedTimeStepCallback(self)

    def _factors(self, result: Any) -> tuple[float, float]:
        h_next = math.copysign(min(abs(result.h_next), self._maxStep), result.h_next)
        return h_next / result.h, result.error_norm * self.targetError


def _positive(value: Any, name: str) -> float:
    number = finite_float(value, name)
    if number <= 0.0:
        raise InvalidValueError(f"{name} must be > 0, got {number!r}")
    return number


def _checked(
    controller: Any, target: Any, low: Any, high: Any, safety: Any, min_step: Any, max_step: Any
) -> tuple[Any, ...]:
    """Validate the adaptive settings (MAPLEAF's names in the messages)."""
    if not isinstance(controller, str) or controller.lower() not in _CONTROLLERS:
        raise UnknownNameError(
            f"unknown time step adaptation controller {controller!r} ({PREFIX}controller); valid names "
            "are 'elementary', 'PID' and 'constant' (any case)"
        )
    target = _positive(target, "targetError")
    low, high = _positive(low, "minFactor"), _positive(high, "maxFactor")
    if not low < 1.0 <= high:
        raise InvalidValueError(
            f"need 0 < minFactor < 1 <= maxFactor, got minFactor={low!r}, maxFactor={high!r}"
        )
    safety = _positive(safety, "safetyFactor")
    if safety > 1.0:
        raise InvalidValueError(f"safetyFactor must be in (0, 1], got {safety!r}")
    min_step = finite_float(min_step, "minTimeStep")
    max_step = _positive(max_step, "maxTimeStep")
    if min_step < 0.0 or max_step < min_step:
        raise InvalidValueError(
            f"need 0 <= minTimeStep <= maxTimeStep, got minTimeStep={min_step!r}, maxTimeStep={max_step!r}"
        )
    return controller.lower(), target, low, high, safety, min_step, max_step


def _core_controller(name: str, safety: float, low: float, high: float) -> Any:
    if name == "constant":
        return ConstantController(reject_factor=_CONSTANT_REJECT_FACTOR)
    limits = {"safety": safety, "min_factor": low, "max_factor": high, "reject_max": max(_REJECT_MAX, low)}
    return IController(**limits) if name == "elementary" else PIDController(**limits)


def integratorFactory(
    integrationMethod: str = "Euler", simDefinition: Any = None, discardedTimeStepCallback: Any = None
) -> Any:
    """A callable integrator: adaptive if ``"Adapt"`` is in the name, otherwise fixed-step.

    Parameters
    ----------
    integrationMethod : str
        E.g. ``"Euler"``, ``"RK4"``, ``"RK23Adaptive"``, ``"RK45Adaptive"``.
    simDefinition : object with getValue(key), mapping or None
        Adaptive settings under ``SimControl.TimeStepAdaptation.*`` (``controller``,
        ``targetError``, ``minFactor``, ``maxFactor``, ``minTimeStep``,
        ``maxTimeStep``, ``PID.coefficients``, ``Elementary.safetyFactor``); missing
        keys (or ``None``) take MAPLEAF's defaults.
    discardedTimeStepCallback : callable, optional
        Adaptive only: called with the integrator for every discarded attempt.

    Examples
    --------
    >>> class SimDefinition:
    ...     def getValue(self, key):
    ...         return {"SimControl.TimeStepAdaptation.controller": "elementary"}[key]
    >>> integ = integratorFactory("RK45Adaptive", SimDefinition())
    >>> integ.controller, integ.targetError, integ.maxTimeStep
    ('elementary', 0.001, 30.0)
    """
    if not isinstance(integrationMethod, str):
        raise InvalidTypeError(f"integrationMethod must be a method name, got {integrationMethod!r}")
    if "Adapt" not in integrationMethod:
        return ClassicalIntegrator(integrationMethod)
    s = read_adaptive_settings(simDefinition)
    return AdaptiveIntegrator(
        method=integrationMethod,
        controller=s.controller,
        targetError=s.targetError,
        maxMinSafetyFactors=(s.maxFactor, s.minFactor, s.safetyFactor),
        PIDCoeffs=s.PIDCoefficients,
        maxTimeStep=s.maxTimeStep,
        minTimeStep=s.minTimeStep,
        discardedTimeStepCallback=discardedTimeStepCallback,
    )
