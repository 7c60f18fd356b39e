"""MAPLEAF's rigid bodies, on the core equations of motion and the core integrators.

The derivative functions delegate to the core bodies' equations
(:class:`rigidmotion.bodies.SixDoFEquations` and ``ThreeDoFEquations``, the ones
:class:`rigidmotion.RigidBody` integrates), and ``timeStep`` to ``self.integrate``
(an integrator of :func:`~rigidmotion.mapleaf.integratorFactory`, which runs on
:class:`rigidmotion.integrate.Integrator` with the core bodies' attitude chart).

Compared with MAPLEAF (see ``docs/migrating-from-mapleaf.md``): the force system acts
at the CG whatever its ``location`` says, as in MAPLEAF (``honourForceLocation=True``
moves it from its location instead, the core's rule); the inertia's
``MOICentroidLocation`` is honoured, the inertia
callback is called once per evaluation (no finite-difference CG velocity), full
inertia tensors (a core :class:`rigidmotion.Inertia`) are accepted, and every body
has a ``startTime``.

>>> from rigidmotion.mapleaf import ForceMomentSystem, RigidBodyState_3DoF, Vector
>>> body = RigidBody_3DoF(RigidBodyState_3DoF(Vector(0, 0, 0), Vector(0, 0, 0)),
...                       lambda t, s: ForceMomentSystem(Vector(0, 0, 2.0)), lambda t, s: 1.0,
...                       integrationMethod="RK4")
>>> for _ in range(10):
...     result = body.timeStep(0.1)
>>> round(body.time, 12), round(body.state.position.Z, 12)  # z = t**2 for a = 2 m/s^2
(1.0, 1.0)
"""

from __future__ import annotations

from typing import Any

from .._validation import finite_float
from ..bodies import SixDoFEquations, ThreeDoFEquations, callback_name
from ..bodies.kernels import chart_attitude, chart_rate, rotate
from ..errors import CallbackError, InvalidTypeError
from ..forces import ForceMomentSystem as _CoreForceMomentSystem
from ..inertia import Inertia as _CoreInertia
from ..inertia_rate import InertiaRate as _CoreInertiaRate
from ..states import RigidBodyState as _CoreState
from ..vector import Vector as _CoreVector
from ._statelist import StateList
from .forceMomentSystem import ForceMomentSystem, coreAtCG
from .inertia import Inertia
from .Integration import IntegrationResult, integratorFactory
from .quaternion import Quaternion
from .RigidBodyStates import (
    RigidBodyState,
    RigidBodyStateDerivative,
    RigidBodyStateDerivative_3DoF,
    core_state,
)
from .vectors import AngularVelocity, Vector

__all__ = ["RigidBody", "RigidBody_3DoF", "StatefulRigidBody"]


def _evaluate(function: Any, time: float, state: Any) -> Any:
    return function(time, state) if callable(function) else function


def _isInertiaPair(value: Any) -> bool:
    return (
        type(value) is tuple
        and len(value) == 2
        and isinstance(value[0], _CoreInertia)
        and isinstance(value[1], _CoreInertiaRate)
    )


def _flat6(state: Any) -> tuple[float, ...]:
    """The 13 flat values of a 6-DoF state (orientation normalized)."""
    p, v, q, w = state.position, state.velocity, state.orientation, state.angularVelocity
    if type(p) is Vector and type(v) is Vector and type(q) is Quaternion and isinstance(w, Vector):
        qw, qx, qy, qz = q._core().unit()
        return (p.X, p.Y, p.Z, v.X, v.Y, v.Z, qw, qx, qy, qz, w.X, w.Y, w.Z)
    core = core_state(state)
    if not isinstance(core, _CoreState):
        raise InvalidTypeError(f"a 6-DoF RigidBody needs a state with an orientation, got {state!r}")
    return tuple(core)


class RigidBody_3DoF:
    """A point mass: ``d(position)/dt = velocity``, ``d(velocity)/dt = force / mass`` (global frame).

    Parameters
    ----------
    rigidBodyState : RigidBodyState_3DoF
    forceParam : callable
        ``forceParam(time, state)`` returning a ForceMomentSystem (or a force Vector),
        global frame; only the force is used.
    inertiaParam : callable
        ``inertiaParam(time, state)`` returning the mass (a number) or an Inertia.
    startTime : float
    integrationMethod, discardedTimeStepCallback, simDefinition
        Passed to :func:`~rigidmotion.mapleaf.integratorFactory`.

    Attributes ``time``, ``state``, ``forceFunc``, ``inertiaFunc``, ``integrate`` and
    ``lastStateDerivative`` are MAPLEAF's and may be reassigned.
    """

    def __init__(
        self,
        rigidBodyState: Any,
        forceParam: Any,
        inertiaParam: Any,
        startTime: float = 0,
        integrationMethod: str = "Euler",
        discardedTimeStepCallback: Any = None,
        simDefinition: Any = None,
    ) -> None:
        self.time = finite_float(startTime, "startTime")
        self.state = rigidBodyState
        self.forceFunc = forceParam
        self.inertiaFunc = inertiaParam
        self.integrate = integratorFactory(integrationMethod, simDefinition, discardedTimeStepCallback)
        self.lastStateDerivative = self._initialDerivative(rigidBodyState)
        self._equations = self._makeEquations()

    # ------------------------------------------------------------------ callbacks
    def _initialDerivative(self, state: Any) -> Any:
        return RigidBodyStateDerivative_3DoF(state.velocity, Vector(0, 0, 0))

    def _makeEquations(self) -> Any:
        return ThreeDoFEquations(self._coreForce, self._coreMass)

    def _coreForce(self, time: float, state: Any) -> Any:
        value = _evaluate(self.forceFunc, time, state)
        if isinstance(value, ForceMomentSystem | Vector):
            return value._core()
        if isinstance(value, _CoreForceMomentSystem | _CoreVector):
            return value
        raise CallbackError(
            f"{callback_name(self.forceFunc)} must return a ForceMomentSystem, got {value!r} "
            f"({type(value).__name__})"
        )

    def _coreMass(self, time: float, state: Any) -> Any:
        value = _evaluate(self.inertiaFunc, time, state)
        return value.mass if isinstance(value, Inertia) else value

    # ------------------------------------------------------------------ MAPLEAF API
    def getRigidBodyStateDerivative(self, time: float, state: Any) -> RigidBodyStateDerivative_3DoF:
        """``RigidBodyStateDerivative_3DoF(velocity, force / mass)`` at ``(time, state)``."""
        flat = tuple(core_state(state))
        rates = self._equations.rates(time, flat, state)
        return RigidBodyStateDerivative_3DoF(Vector._fromCore(rates[0:3]), Vector._fromCore(rates[3:6]))

    def _derivativeFunction(self) -> Any:
        return self.getRigidBodyStateDerivative

    def timeStep(self, deltaT: float) -> Any:
        """Advance by ``deltaT`` (an adaptive method may take less); returns the IntegrationResult.

        With an adaptive method the caller chooses the next step, e.g.
        ``dt = result.dt * result.timeStepAdaptationFactor``.
        """
        result = self.integrate(self.state, self.time, self._derivativeFunction(), deltaT)
        self.time += result.dt
        self.state = result.newValue
        self._lastDerivative = result  # read on access: the layer's results build it lazily
        return result

    @property
    def lastStateDerivative(self) -> Any:
        """The last step's ``derivativeEstimate`` (or the one set; initially the state's rates)."""
        value = self._lastDerivative
        return value.derivativeEstimate if isinstance(value, IntegrationResult) else value

    @lastStateDerivative.setter
    def lastStateDerivative(self, value: Any) -> None:
        self._lastDerivative = value


class RigidBody(RigidBody_3DoF):
    """A 6-DoF rigid body (the main class).

    ``forceParam(time, state)`` returns a ForceMomentSystem in the body frame, acting at
    the CG as in MAPLEAF (MAPLEAF's own code builds ``ForceMomentSystem(F)`` at the origin
    meaning "no moment"); ``honourForceLocation=True`` moves it from its ``location`` to
    the CG instead. ``inertiaParam(time, state)`` returns an Inertia (or a
    core :class:`rigidmotion.Inertia`, which may have products of inertia). The state
    is a :class:`~rigidmotion.mapleaf.RigidBodyState` (body-frame angular velocity).

    >>> import math
    >>> from rigidmotion.mapleaf import ForceMomentSystem, Inertia, RigidBodyState
    >>> spin = RigidBodyState(angularVelocity=AngularVelocity(0, 0, math.pi))
    >>> body = RigidBody(spin, lambda t, s: ForceMomentSystem(Vector(0, 0, 0)),
    ...                  lambda t, s: Inertia(Vector(1, 1, 1), Vector(0, 0, 0), 1.0), "RK4")
    >>> _ = body.timeStep(0.5)
    >>> round(math.degrees(body.state.orientation.rotationAngle()), 9)
    90.0
    """

    def __init__(
        self,
        rigidBodyState: Any,
        forceParam: Any,
        inertiaParam: Any,
        integrationMethod: str = "Euler",
        discardedTimeStepCallback: Any = None,
        simDefinition: Any = None,
        startTime: float = 0,
        *,
        honourForceLocation: bool = False,
    ) -> None:
        self.honourForceLocation = bool(honourForceLocation)
        super().__init__(
            rigidBodyState, forceParam, inertiaParam, startTime, integrationMethod, discardedTimeStepCallback,
            simDefinition,
        )  # fmt: skip

    def _initialDerivative(self, state: Any) -> Any:
        omega_global = state.orientation.rotate(state.angularVelocity)
        return RigidBodyStateDerivative(
            state.velocity, Vector(0, 0, 0), AngularVelocity._fromCore(omega_global), AngularVelocity(0, 0, 0)
        )

    def _makeEquations(self) -> Any:
        body = self

        def forces(time: float, state: Any) -> Any:  # a plain function: its signature is checked in ~1 us
            function = body.forceFunc
            value = function(time, state) if callable(function) else function
            if type(value) is ForceMomentSystem:  # the common case of _coreSystem, inline
                return coreAtCG(value, body._lastCG, body.honourForceLocation)
            return body._coreSystem(value)

        self._forces = forces
        self._atInertia: tuple[Any, Any] = (None, None)
        self._lastCG: Any = _CoreVector(0.0, 0.0, 0.0)
        return None  # the equations depend on each evaluation's inertia: see _equationsAt

    def _coreSystem(self, value: Any) -> Any:
        """The core system for the force callback's result ``value`` (see :func:`coreAtCG`)."""
        if isinstance(value, ForceMomentSystem):
            # MAPLEAF's meaning: force and moment act at the CG whatever the location says
            # (its launch rail's ForceMomentSystem(F) "has no moment"). _equationsAt
            # evaluates the inertia, which records the CG, before the forces.
            return coreAtCG(value, self._lastCG, self.honourForceLocation)
        if isinstance(value, _CoreForceMomentSystem):
            return value
        raise CallbackError(
            f"{callback_name(self.forceFunc)} must return a ForceMomentSystem (body frame), got {value!r} "
            f"({type(value).__name__})"
        )

    def _equationsAt(self, time: float, state: Any) -> SixDoFEquations:
        """The core equations with this evaluation's mass properties as constants.

        Calls the inertia callback (once per evaluation, before the forces, whose CG it
        records). Converting and validating an inertia, and inverting its tensor, cost
        more than the rest of an evaluation, so the equations are reused while the mass
        properties stay the same (a layer Inertia's :meth:`~Inertia._cacheKey`, or the
        core value itself).
        """
        function = self.inertiaFunc
        value = function(time, state) if callable(function) else function
        if type(value) is Inertia or isinstance(value, Inertia):
            key = value._cacheKey()
        elif isinstance(value, _CoreInertia) or _isInertiaPair(value):
            key = value
        else:
            raise CallbackError(
                f"{callback_name(self.inertiaFunc)} must return an Inertia (or a rigidmotion Inertia, or an "
                f"(Inertia, InertiaRate) pair), got {value!r} ({type(value).__name__})"
            )
        last, equations = self._atInertia
        if equations is not None and (key is last or key == last):
            return equations
        core = value._core() if isinstance(value, Inertia) else value
        if isinstance(core, _CoreInertia):
            cg, constant = core.cg, core
        else:
            cg, constant = core[0].cg, lambda t, s: core
        equations = SixDoFEquations(self._forces, constant)
        self._atInertia, self._lastCG = (key, equations), cg
        return equations

    def getRigidBodyStateDerivative(self, time: float, state: Any) -> RigidBodyStateDerivative:
        """The derivative at ``(time, state)``; its ``angularVelocity`` is in the global frame."""
        flat = _flat6(state)
        rates = self._equationsAt(time, state).rates(time, flat, state)
        return RigidBodyStateDerivative(
            Vector._fromCore(rates[0:3]),
            Vector._fromCore(rates[3:6]),
            AngularVelocity._fromCore(rotate(*flat[6:10], *rates[6:9])),
            AngularVelocity._fromCore(rates[9:12]),
        )

    def _chartRates(self, time: float, y: Any, q0: Any) -> tuple[float, ...]:
        """The 12 rates of the attitude-chart array ``y`` (chart centre ``q0``), for the layer's integrators.

        What :meth:`getRigidBodyStateDerivative` and the 6-DoF layout of
        :mod:`rigidmotion.mapleaf._layout` compute together, without the derivative
        object in between (the core body's fast right-hand side, for this layer's
        callbacks): the attitude ``q0 exp(theta)`` (``chart_attitude``), the state the
        callbacks see, the core equations' accelerations (:meth:`_equationsAt`) and
        the chart rate ``Jr(theta)^-1 w`` (``chart_rate``; ``w`` itself at ``theta = 0``,
        every step's first stage, exactly).
        """
        rx, ry, rz, vx, vy, vz, tx, ty, tz, wx, wy, wz = y
        if tx == 0.0 and ty == 0.0 and tz == 0.0:
            qw, qx, qy, qz = q0
            dtx, dty, dtz = wx, wy, wz
        else:
            qw, qx, qy, qz = chart_attitude(q0[0], q0[1], q0[2], q0[3], tx, ty, tz)
            dtx, dty, dtz = chart_rate(tx, ty, tz, wx, wy, wz)
        s = (rx, ry, rz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz)
        state = RigidBodyState._fromFlat(s)
        ax, ay, az, dwx, dwy, dwz = self._equationsAt(time, state).accelerations(time, s, state)
        return (vx, vy, vz, ax, ay, az, dtx, dty, dtz, dwx, dwy, dwz)

    def _derivativeFunction(self) -> Any:
        if type(self).getRigidBodyStateDerivative is not RigidBody.getRigidBodyStateDerivative:
            return self.getRigidBodyStateDerivative  # a subclass's own derivative: used as it is
        return _BodyDerivative(self)


class _BodyDerivative:
    """``body.getRigidBodyStateDerivative`` that also offers the body's ``_chartRates``.

    Any MAPLEAF-style integrator calls it as ``f(time, state)``; this layer's
    integrators see ``_chartRates`` and integrate the 6-DoF chart array with it directly.
    """

    __slots__ = ("_chartRates", "body")

    def __init__(self, body: RigidBody) -> None:
        self.body = body
        self._chartRates = body._chartRates

    def __call__(self, time: float, state: Any) -> RigidBodyStateDerivative:
        return self.body.getRigidBodyStateDerivative(time, state)


class StatefulRigidBody(RigidBody):
    """A 6-DoF body whose state is a StateList: the rigid-body state plus extra variables.

    >>> import math
    >>> from rigidmotion.mapleaf import ForceMomentSystem, Inertia, RigidBodyState
    >>> body = StatefulRigidBody(RigidBodyState(), lambda t, s: ForceMomentSystem(Vector(0, 0, 0)),
    ...                          lambda t, s: Inertia(Vector(1, 1, 1), Vector(0, 0, 0), 1.0), "RK4")
    >>> body.addStateVariable("tankLevel", 1.0, lambda t, s: -0.1)
    >>> for _ in range(4):
    ...     _ = body.timeStep(0.5)
    >>> round(body.state.tankLevel, 12)
    0.8
    """

    def __init__(
        self,
        rigidBodyState: Any,
        forceParam: Any,
        inertiaParam: Any,
        integrationMethod: str = "Euler",
        discardedTimeStepCallback: Any = None,
        simDefinition: Any = None,
        startTime: float = 0,
    ) -> None:
        super().__init__(
            rigidBodyState, forceParam, inertiaParam, integrationMethod, discardedTimeStepCallback,
            simDefinition, startTime,
        )  # fmt: skip
        self.state = StateList([rigidBodyState])
        self.derivativeFuncs = [self.getRigidBodyStateDerivative]

    def addStateVariable(self, name: str, currentValue: Any, derivativeFunction: Any) -> None:
        """Add a variable with its rate ``derivativeFunction(time, stateList)``."""
        if not callable(derivativeFunction):
            raise InvalidTypeError(
                f"derivativeFunction of {name!r} must be callable as f(time, stateList), "
                f"got {derivativeFunction!r}"
            )
        self.state.addStateVariable(name, currentValue)
        self.derivativeFuncs.append(derivativeFunction)

    def getStateDerivative(self, time: float, state: Any) -> StateList:
        """The StateList of every variable's derivative at ``(time, state)``."""
        return StateList([f(time, state) for f in self.derivativeFuncs], _nameToIndexMap=state.nameToIndexMap)

    def _derivativeFunction(self) -> Any:
        return self.getStateDerivative
