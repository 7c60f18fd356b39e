"""The bodies users build simulations on: 6-DoF, 3-DoF and stateful rigid bodies.

One implementation (:class:`_ChartBody`) serves all three. It owns the flat
integration array ``y``::

    6-DoF: position (3), velocity (3), theta (3), body rates (3), extra variables...
    3-DoF: position (3), velocity (3), extra variables...

where ``theta`` is the attitude chart of the current step: the attitude is
``q0 * exp(theta)`` (see :mod:`rigidmotion.bodies.kernels`). ``theta`` is reset to
zero at the start of every step, so the integrator's error estimate for the
attitude is an angle in radians.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._validation import finite_float
from ..errors import CallbackError, InvalidTypeError, InvalidValueError
from ..quaternion import Quaternion
from ..states import (
    RigidBodyState,
    RigidBodyState3DoF,
    RigidBodyStateDerivative,
    RigidBodyStateDerivative3DoF,
    StateList,
    _size_of,
)
from ..vector import Vector
from ._base import _Body, callback_name, check_callback_result_finite
from .equations import SixDoFEquations, ThreeDoFEquations
from .inliner import inlined
from .kernels import chart_attitude, chart_rate
from .layout import (
    CHART_SIZE_SIX_DOF,
    GROUPS_SIX_DOF,
    GROUPS_THREE_DOF,
    PHYSICAL_SIZE_SIX_DOF,
    SIZE_THREE_DOF,
    begin_step,
    chart_from_physical,
    physical_from_chart,
)

__all__ = ["RigidBody", "RigidBody3DoF", "StatefulRigidBody"]

_new = tuple.__new__


class _ChartBody(_Body):
    """Shared implementation of the three public bodies (private)."""

    _six_dof: bool
    _variables: StateList | None

    def _setup(self, rigid: Any, equations: Any, method: str, t0: float, options: dict[str, Any]) -> None:
        self._equations = equations
        self._options = dict(options)
        self._method = method
        groups = list(GROUPS_SIX_DOF if self._six_dof else GROUPS_THREE_DOF)
        template = self._variables
        if template is not None:
            groups += [(name, _size_of(value)) for name, value in template.variables.items()]
        chart = self._chart_of(rigid, template)
        if self._six_dof and template is None:
            # the fused chart rates, centred at self._q0 (re-centred in place by every step)
            self._rhs_floats = equations.chart_rates(self._q0)  # type: ignore[method-assign]
            self._rhs = self._rhs_six_dof  # type: ignore[method-assign]
        else:
            self._rhs_floats = self._rhs  # type: ignore[method-assign]  (it takes any sequence of floats)
        recentre = self._recentre if self._six_dof else None
        self._init_integrator(chart, t0, method, groups, self._options, recentre)

    # ------------------------------------------------------------------ state objects
    def _flat_rigid(self, y: list[float], q0: Any = None) -> list[float]:
        """Flat rigid-body layout (13 or 6 values) from the chart layout."""
        if not self._six_dof:
            return y[0:SIZE_THREE_DOF]
        s = [0.0] * PHYSICAL_SIZE_SIX_DOF
        physical_from_chart(y, self._q0 if q0 is None else q0, s)
        return s

    def _callback_state(self, flat: list[float], y: list[float]) -> Any:
        rigid = _new(RigidBodyState if self._six_dof else RigidBodyState3DoF, flat)
        template = self._variables
        if template is None:
            return rigid
        n = CHART_SIZE_SIX_DOF if self._six_dof else SIZE_THREE_DOF
        result, _ = template._rebuild_from(flat + y[n:], 0)
        return result

    @property
    def state(self) -> Any:
        """The current state (a new object; assign to replace it)."""
        y = self._integrator.y_list()
        return self._callback_state(self._flat_rigid(y), y)

    @state.setter
    def state(self, value: Any) -> None:
        self.reset(value)

    def reset(self, state: Any, t: float | None = None) -> None:
        """Continue from ``state`` at time ``t`` (default: the current time).

        Use it for discontinuities the equations do not describe (a launch-rail
        constraint, staging, a restart at an event); derivative reuse (FSAL) is
        dropped, so the next step evaluates the callbacks afresh.
        """
        rigid, template = _split_state(state, self._six_dof)
        if (template is None) != (self._variables is None) or (
            template is not None and template.names != self._variables.names
        ):
            raise InvalidValueError(
                f"the new state must have the structure of the current state, got {state!r}"
            )
        if template is not None:
            self._variables = template
        chart = self._chart_of(rigid, template)
        self._integrator.reset(self.time if t is None else finite_float(t, "t"), chart)

    def _chart_of(self, rigid: Any, template: StateList | None) -> np.ndarray:
        """The integration array of a state, with the attitude chart centred on it (sets ``q0``)."""
        flat = list(rigid)
        if self._six_dof:
            chart = [0.0] * CHART_SIZE_SIX_DOF
            if getattr(self, "_q0", None) is None:  # one list for the body's life: its fused rates read it
                self._q0 = [0.0] * 4  # the chart centre, changed in place by every step's re-centring
            chart_from_physical(flat, chart, self._q0)
        else:
            chart = flat
        if template is not None:
            chart += template.to_list()[template.rigid_body.size :]
        return np.array(chart)

    # ------------------------------------------------------------------ right-hand side
    def _rhs_six_dof(self, t: float, y: np.ndarray) -> tuple[float, ...]:
        """The fused chart rates (``SixDoFEquations.chart_rates``) on the Integrator's array.

        The same formulas on the same floats as :meth:`_rhs` (``physical_from_chart``,
        ``SixDoFEquations.rates``, ``chart_rate``) without intermediate lists; a tuple, which
        NumPy stores faster than a list.
        """
        return self._rhs_floats(t, y.tolist())

    def _rhs(self, t: float, y: Any) -> list[float]:
        """The right-hand side on the integration array (or any sequence of floats)."""
        values = y.tolist() if isinstance(y, np.ndarray) else list(y)
        flat = self._flat_rigid(values)
        state = self._callback_state(flat, values)
        rates = self._equations.rates(t, flat, state)
        if self._six_dof:
            out = (
                list(rates[0:6])
                + list(chart_rate(values[6], values[7], values[8], *rates[6:9]))
                + list(rates[9:12])
            )
        else:
            out = list(rates)
        if self._variables is not None:
            out += self._variable_rates(t, state)
        return out

    def _variable_rates(self, t: float, state: StateList) -> list[float]:
        out: list[float] = []
        for name, template in self._variables.variables.items():
            value = self._derivatives[name](t, state)
            out.extend(_flatten_rate(name, template, value, self._derivatives[name], t))
        return out

    # ------------------------------------------------------------------ chart re-centring
    @inlined(begin_step, chart_attitude)
    def _recentre(self, y: np.ndarray, f: np.ndarray, f_valid: bool) -> bool:
        """The Integrator's ``begin_step`` hook: re-centre the chart in place (see ``layout.begin_step``;
        inlined with its kernel, once a step)."""
        return begin_step(y, self._q0, f, f_valid)

    def dense_output(self) -> Any:
        """Interpolant of the last step: a function of ``t`` in [t_old, t] returning states.

        It stays valid after later steps (it keeps the step's own attitude chart).
        """
        interpolant = self._integrator.dense_output()
        q0 = tuple(self._q0) if self._six_dof else None  # this step's chart (the centre moves on)

        def state_at(t: float) -> Any:
            y = np.asarray(interpolant(t), dtype=np.float64).tolist()
            return self._callback_state(self._flat_rigid(y, q0), y)

        return state_at

    def derivative(self, t: float, state: Any) -> Any:
        """The time derivative of ``state`` at ``t`` (a derivative object of matching kind)."""
        rigid, _template = _split_state(state, self._six_dof)
        flat = list(rigid)
        rates = self._equations.rates(float(t), flat, state)
        kind = RigidBodyStateDerivative if self._six_dof else RigidBodyStateDerivative3DoF
        derivative = _new(kind, rates)
        if self._variables is None:
            return derivative
        rates_of_variables = {}
        for name, template_value in self._variables.variables.items():
            value = self._derivatives[name](t, state)
            _flatten_rate(name, template_value, value, self._derivatives[name], t)
            rates_of_variables[name] = value
        return StateList(derivative, rates_of_variables)


def _split_state(value: Any, six_dof: bool) -> tuple[Any, StateList | None]:
    kind = RigidBodyState if six_dof else RigidBodyState3DoF
    if isinstance(value, StateList):
        rigid = value.rigid_body
        template: StateList | None = value
    else:
        rigid, template = value, None
    if type(rigid) is not kind:
        raise InvalidTypeError(f"expected a {kind.__name__} (or a StateList of one), got {value!r}")
    return rigid, template


def _flatten_rate(name: str, template: Any, value: Any, callback: Any, t: float) -> list[float]:
    """Flatten the derivative of an extra variable, checking it matches the variable's type."""
    if isinstance(template, float):
        out = [float(value)] if isinstance(value, int | float) and not isinstance(value, bool) else None
    elif isinstance(template, Quaternion):
        out = list(value) if isinstance(value, Quaternion) else None
    elif isinstance(template, Vector):
        out = list(value) if isinstance(value, Vector) else None
    elif isinstance(template, RigidBodyState3DoF):
        out = list(value) if isinstance(value, RigidBodyStateDerivative3DoF) else None
    else:
        out = None
    if out is None:
        raise CallbackError(
            f"derivative {callback_name(callback)} of state variable {name!r} must return the rate of a "
            f"{type(template).__name__}, got {value!r} ({type(value).__name__})"
        )
    check_callback_result_finite(out, callback, t, f"derivative of {name!r}")
    return out


class RigidBody(_ChartBody):
    """A 6-DoF rigid body.

    Parameters
    ----------
    state : RigidBodyState
        Initial state (position and velocity of the CG, global; attitude; body rates).
    forces : callable
        ``forces(t, state) -> ForceMomentSystem`` in body axes; its ``location`` is
        honoured (the body moves the system to the CG).
    inertia : Inertia or callable
        Constant mass properties, or ``inertia(t, state)`` returning an ``Inertia``
        or ``(Inertia, InertiaRate)``.
    method : str
        Integration method name (see :func:`rigidmotion.methods`); embedded pairs
        step adaptively.
    t0 : float
        Initial time, s.
    gravity : Vector, callable or model, optional
        Global-frame gravitational acceleration, added to ``F/m``.
    constraint : LaunchRail, optional
        A rail guiding the body (it starts on it with its velocity along the rail and no
        rotation; see :mod:`rigidmotion.bodies.constraints`).
    **options
        Integrator options: ``rtol``, ``atol`` (scalars or ``{group: value}`` with
        groups ``position``, ``velocity``, ``attitude`` (rad), ``angular_velocity``
        and ``default``), ``first_step``, ``min_step``, ``max_step``, ``controller``,
        ``norm``, ``on_reject``; and ``float_steps`` (default True: fixed steps of a method
        without an error estimate run on Python floats, see
        :mod:`rigidmotion.integrate.unrolled`; False: on the generic NumPy stepper).

    Examples
    --------
    >>> from rigidmotion import AngularVelocity, ForceMomentSystem, Inertia, RigidBodyState, Vector
    >>> spin = RigidBodyState(angular_velocity=AngularVelocity(0, 0, 3.141592653589793))
    >>> body = RigidBody(spin, lambda t, s: ForceMomentSystem(Vector(0, 0, 0)),
    ...                  Inertia(1.0, Vector(0, 0, 0), (1, 1, 1)), method="Euler")
    >>> _ = body.step(1.0)  # one step of 1 s at pi rad/s: exactly half a turn
    >>> round(body.state.orientation.angle(), 15) == round(3.141592653589793, 15)
    True
    """

    _six_dof = True
    _variables = None

    def __init__(self, state: RigidBodyState, forces: Any, inertia: Any, method: str = "RK45",
                 t0: float = 0.0, gravity: Any = None, constraint: Any = None,
                 **options: Any) -> None:  # fmt: skip
        if not isinstance(state, RigidBodyState):
            raise InvalidTypeError(f"RigidBody needs a RigidBodyState, got {state!r}")
        equations = SixDoFEquations(forces, inertia, gravity, constraint)
        if constraint is not None:
            constraint.check_start(state)
        self._setup(state, equations, method, t0, options)


class RigidBody3DoF(_ChartBody):
    """A point mass (3 degrees of freedom).

    Parameters
    ----------
    state : RigidBodyState3DoF
        Initial position and velocity, global frame.
    forces : callable
        ``forces(t, state)`` returning a ``ForceMomentSystem`` or a ``Vector`` force,
        global frame.
    mass : float or callable
        Constant mass, or ``mass(t, state)`` returning a number or an ``Inertia``.
    method, t0, gravity, constraint, **options
        As for :class:`RigidBody` (tolerance groups ``position``, ``velocity``).

    Examples
    --------
    >>> from rigidmotion import RigidBodyState3DoF, Vector
    >>> ball = RigidBody3DoF(RigidBodyState3DoF(velocity=Vector(10, 0, 10)),
    ...                      lambda t, s: Vector(0, 0, 0), 1.0, method="RK4", gravity=Vector(0, 0, -10))
    >>> _ = ball.advance_to(1.0, dt=0.1)
    >>> p = ball.state.position  # constant acceleration is exact for RK4, to round-off
    >>> round(p.x, 12), round(p.z, 12)
    (10.0, 5.0)
    """

    _six_dof = False
    _variables = None

    def __init__(self, state: RigidBodyState3DoF, forces: Any, mass: Any, method: str = "RK45",
                 t0: float = 0.0, gravity: Any = None, constraint: Any = None,
                 **options: Any) -> None:  # fmt: skip
        if not isinstance(state, RigidBodyState3DoF):
            raise InvalidTypeError(f"RigidBody3DoF needs a RigidBodyState3DoF, got {state!r}")
        equations = ThreeDoFEquations(forces, mass, gravity, constraint)
        if constraint is not None:
            constraint.check_start(state)
        self._setup(state, equations, method, t0, options)


class StatefulRigidBody(_ChartBody):
    """A rigid body (6-DoF or 3-DoF) plus named extra state variables.

    Extra variables (floats, Vectors, Quaternions, or 3-DoF states) are integrated
    together with the body under the same error control. Every callback receives a
    :class:`~rigidmotion.StateList`.

    Parameters
    ----------
    state : RigidBodyState or RigidBodyState3DoF
        Initial rigid-body state; its kind selects the equations.
    forces, inertia, method, t0, gravity, **options
        As for :class:`RigidBody` (or :class:`RigidBody3DoF`, where ``inertia`` is the
        mass). Tolerances may also be given per variable name.
    variables : dict, optional
        ``{name: (initial value, derivative)}`` with ``derivative(t, state)``
        returning the variable's rate.

    Examples
    --------
    >>> from rigidmotion import Inertia, RigidBodyState, ForceMomentSystem, Vector
    >>> body = StatefulRigidBody(RigidBodyState(), lambda t, s: ForceMomentSystem(Vector(0, 0, 0)),
    ...                          Inertia(1.0, Vector(0, 0, 0), (1, 1, 1)), method="RK4",
    ...                          variables={"tank": (1.0, lambda t, s: -0.1)})
    >>> _ = body.advance_to(2.0, dt=0.5)
    >>> round(body.state.tank, 12)
    0.8
    """

    def __init__(
        self,
        state: Any,
        forces: Any,
        inertia: Any,
        method: str = "RK45",
        t0: float = 0.0,
        gravity: Any = None,
        variables: dict[str, Any] | None = None,
        **options: Any,
    ) -> None:
        if isinstance(state, RigidBodyState):
            self._six_dof = True
            equations: Any = SixDoFEquations(forces, inertia, gravity)
        elif isinstance(state, RigidBodyState3DoF):
            self._six_dof = False
            equations = ThreeDoFEquations(forces, inertia, gravity)
        else:
            raise InvalidTypeError(
                f"StatefulRigidBody needs a RigidBodyState or RigidBodyState3DoF, got {state!r}"
            )
        self._rigid0 = state
        self._derivatives: dict[str, Any] = {}
        values = {}
        for name, spec in (variables or {}).items():
            if not (isinstance(spec, tuple) and len(spec) == 2 and callable(spec[1])):
                raise InvalidTypeError(
                    f"variables[{name!r}] must be (initial value, derivative callable), got {spec!r}"
                )
            values[name] = spec[0]
            self._derivatives[name] = spec[1]
        self._variables = StateList(state, values)
        self._setup(state, equations, method, t0, options)

    def add_state_variable(self, name: str, value: Any, derivative: Any) -> None:
        """Add a variable with initial ``value`` and rate ``derivative(t, state)``.

        The integration continues from the current time and state.
        """
        if not callable(derivative):
            raise InvalidTypeError(f"derivative of {name!r} must be callable as derivative(t, state)")
        if name in self._variables:
            raise InvalidValueError(f"state variable {name!r} already exists")
        current = self.state.with_variable(name, value)
        time, h = self.time, self._integrator.h_next
        self._derivatives[name] = derivative
        self._variables = current
        self._setup(current.rigid_body, self._equations, self._method, time, self._options)
        if h is not None and "first_step" not in self._options:
            self._integrator.reset(time, self._integrator.y, h=h)
