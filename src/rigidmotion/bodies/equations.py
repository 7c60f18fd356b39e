"""Equations of motion of 6-DoF and 3-DoF bodies, evaluated on flat float layouts.

6-DoF, for a state ``(r, v, q, w)`` (see :mod:`rigidmotion.states`):

    dr/dt = v
    dv/dt = q.rotate(F) / m + g
    dq/dt = q * (0, w) / 2
    dw/dt = J^-1 (M - w x (J w) - J' w)

where ``F`` and ``M`` are the force and the moment about the CG, in body axes (the
force callback's ``ForceMomentSystem`` is moved from its ``location`` to the CG:
``M = moment + (location - cg) x F``), ``m``, ``J`` and ``J'`` are the mass, the
tensor about the CG and its rate from the inertia model, and ``g`` is the optional
gravity acceleration in the global frame. Nothing else is included: thrust, jet
damping and any other momentum-flux effects are forces and moments the force model
supplies. No derivative is estimated by finite differences.

3-DoF, for a state ``(r, v)``: ``dr/dt = v``, ``dv/dt = F / m + g``, with ``F``
global.
"""

from __future__ import annotations

import functools
import inspect
from typing import Any

from .._validation import check_signature, positive_float
from ..errors import CallbackError, InvalidTypeError
from ..forces import ForceMomentSystem
from ..inertia import Inertia
from ..inertia_rate import ZERO_RATE, InertiaRate
from ..states import RigidBodyState
from ..vector import Vector, as_vector
from ._base import callback_name, check_callback_result_finite
from .constraints import LaunchRail
from .inliner import inline_calls, inlined
from .kernels import (
    angular_acceleration,
    chart_attitude,
    chart_rate,
    holding_moment,
    inverse_symmetric,
    principal_angular_acceleration,
    principal_axes,
    rotate,
)

__all__ = ["FusedRates", "SixDoFEquations", "ThreeDoFEquations", "equations_of"]

_new = tuple.__new__

_ZERO6 = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
_ZERO3 = (0.0, 0.0, 0.0)


def _unique6(t: tuple[float, ...]) -> tuple[float, float, float, float, float, float]:
    """The 6 unique entries (xx, xy, xz, yy, yz, zz) of a symmetric row-major 9-tuple."""
    return (t[0], t[1], t[2], t[4], t[5], t[8])


def _mass_properties(inertia: Inertia, rate: InertiaRate) -> tuple[Any, ...]:
    j = _unique6(inertia.tensor_tuple)
    return inertia.mass, tuple(inertia.cg), j, inverse_symmetric(*j), _unique6(rate.tensor_rate_tuple)


class _GravityTerm:
    """Resolves the ``gravity`` option: None, a constant Vector, a model or a callable."""

    __slots__ = ("constant", "model", "source")

    def __init__(self, gravity: Any) -> None:
        self.source = gravity
        self.model = None
        self.constant = _ZERO3
        if gravity is None:
            return
        if hasattr(gravity, "acceleration") and callable(gravity.acceleration):
            self.model = gravity.acceleration
        elif callable(gravity):
            self.model = gravity
        else:
            self.constant = tuple(as_vector(gravity, "gravity"))

    def at(self, t: float, rx: float, ry: float, rz: float) -> tuple[float, float, float]:
        if self.model is None:
            return self.constant
        g = self.model(Vector(rx, ry, rz))
        if not isinstance(g, Vector):
            raise CallbackError(f"gravity {callback_name(self.model)} must return a Vector, got {g!r}")
        check_callback_result_finite(g, self.model, t, "gravity")
        return g


class SixDoFEquations:
    """Rates of a 6-DoF body (see the module docstring).

    Parameters
    ----------
    forces : callable
        ``forces(t, state) -> ForceMomentSystem`` in body axes.
    inertia : Inertia or callable
        Constant mass properties, or ``inertia(t, state)`` returning an ``Inertia``
        or an ``(Inertia, InertiaRate)`` pair.
    gravity : Vector, callable or model, optional
        Global-frame gravitational acceleration added to ``F/m``.
    constraint : LaunchRail, optional
        A rail guiding the body: ``dv/dt`` is its guided acceleration and the moment is
        the rail's holding moment, so ``dw/dt = 0`` (to round-off; exactly at the zero
        rates of a body on a rail; see :mod:`rigidmotion.bodies.constraints`).
    """

    __slots__ = ("_constant", "_constraint", "_forces", "_fused", "_gravity", "_inertia", "_source")

    def __init__(self, forces: Any, inertia: Any, gravity: Any = None, constraint: Any = None) -> None:
        self._forces = check_signature(forces, "forces", "t, state")
        self._constraint = _check_constraint(constraint)
        self._source = inertia
        self._gravity = _GravityTerm(gravity)
        if isinstance(inertia, Inertia):
            self._constant = _mass_properties(inertia, ZERO_RATE)
            self._inertia = None
        elif callable(inertia) and check_signature(inertia, "inertia", "t, state"):
            self._constant = None
            self._inertia = inertia
        else:
            raise InvalidTypeError(
                f"inertia must be an Inertia or a callable inertia(t, state), got {inertia!r}"
            )
        self._fused = FusedRates(self)

    def __getstate__(self) -> dict[str, Any]:
        """The slots less the fused rates (copies and unpickled objects rebuild their own)."""
        return {name: getattr(self, name) for name in self.__slots__ if name != "_fused"}

    def __setstate__(self, state: dict[str, Any]) -> None:
        for name, value in state.items():
            setattr(self, name, value)
        self._fused = FusedRates(self)

    @property
    def forces(self) -> Any:
        """The force callback."""
        return self._forces

    @property
    def inertia(self) -> Any:
        """The ``inertia`` argument: an Inertia or a callable."""
        return self._source

    @property
    def constraint(self) -> Any:
        """The rail guiding the body, or None."""
        return self._constraint

    @property
    def gravity(self) -> Any:
        """The ``gravity`` argument (None, a Vector, a model or a callable)."""
        return self._gravity.source

    def mass_properties(self, t: float, state: Any) -> tuple[Any, ...]:
        """``(mass, cg, J, J^-1, J')`` at ``t`` (cg as 3 floats, tensors as 6 unique entries)."""
        if self._constant is not None:
            return self._constant
        value = self._inertia(t, state)
        if isinstance(value, Inertia):
            return _mass_properties(value, ZERO_RATE)
        if (
            isinstance(value, tuple)
            and len(value) == 2
            and isinstance(value[0], Inertia)
            and isinstance(value[1], InertiaRate)
        ):
            return _mass_properties(value[0], value[1])
        raise CallbackError(
            f"inertia {callback_name(self._inertia)} must return an Inertia or an "
            f"(Inertia, InertiaRate) pair, got {value!r} ({type(value).__name__})"
        )

    def force_moment(self, t: float, state: Any) -> tuple[float, ...]:
        """The force callback's result as 9 floats: force, location, moment (body axes)."""
        fms = self._forces(t, state)
        if type(fms) is not ForceMomentSystem and not isinstance(fms, ForceMomentSystem):
            raise self._not_a_system(fms)
        values = (*fms[0], *fms[1], *fms[2])
        check_callback_result_finite(values, self._forces, t, "force-moment system")
        return values

    def _not_a_system(self, fms: Any) -> CallbackError:
        return CallbackError(
            f"forces {callback_name(self._forces)} must return a ForceMomentSystem "
            f"(body frame), got {fms!r} ({type(fms).__name__})"
        )

    def rates(self, t: float, s: tuple[float, ...], state: Any) -> tuple[float, ...]:
        """The 12 physical rates at flat state ``s`` (13 values); ``state`` goes to callbacks.

        Order: dr/dt (3), dv/dt (3), body rates w (3), dw/dt (3) (:meth:`FusedRates.rates`,
        as :attr:`FusedRates.specialized`).
        """
        return self._fused.specialized(t, s, state)

    @property
    def accelerations(self) -> Any:
        """``accelerations(t, s, state) -> (dv/dt, dw/dt)`` (6 floats) at flat state ``s`` (13 values).

        ``state`` goes to the callbacks (:meth:`FusedRates.accelerations`).
        """
        return self._fused.accelerations

    def chart_rates(self, centre: list[float]) -> Any:
        """``rates(t, y)``: the 12 rates of the integration array ``y`` on the chart centred at ``centre``.

        ``centre`` is the chart centre ``q0`` (a list of 4 floats the caller re-centres in
        place); see :meth:`FusedRates.rates` without a state. A bound method (copies and
        pickles of its owner rebuild it).
        """
        return FusedRates(self, centre).specialized


class ThreeDoFEquations:
    """Rates of a point mass (see the module docstring).

    Parameters
    ----------
    forces : callable
        ``forces(t, state) -> ForceMomentSystem or Vector``, global frame (only the
        force is used: a point mass has no attitude).
    mass : float or callable
        Constant mass, or ``mass(t, state)`` returning a number or an ``Inertia``.
    gravity : Vector, callable or model, optional
        Global-frame gravitational acceleration added to ``F/m``.
    constraint : LaunchRail, optional
        A rail guiding the point mass (see :class:`SixDoFEquations`).
    """

    __slots__ = ("_constraint", "_forces", "_gravity", "_mass", "_mass_fn")

    def __init__(self, forces: Any, mass: Any, gravity: Any = None, constraint: Any = None) -> None:
        self._forces = check_signature(forces, "forces", "t, state")
        self._constraint = _check_constraint(constraint)
        self._gravity = _GravityTerm(gravity)
        if callable(mass) and not isinstance(mass, Inertia) and check_signature(mass, "mass", "t, state"):
            self._mass, self._mass_fn = None, mass
        else:
            self._mass, self._mass_fn = _mass_value(mass, "mass"), None

    @property
    def forces(self) -> Any:
        """The force callback."""
        return self._forces

    @property
    def constraint(self) -> Any:
        """The rail guiding the point mass, or None."""
        return self._constraint

    @property
    def mass_source(self) -> Any:
        """The ``mass`` argument: a number, an Inertia or a callable."""
        return self._mass_fn if self._mass_fn is not None else self._mass

    @property
    def gravity(self) -> Any:
        """The ``gravity`` argument (None, a Vector, a model or a callable)."""
        return self._gravity.source

    def mass(self, t: float, state: Any) -> float:
        """The mass at ``t``, kg."""
        if self._mass_fn is None:
            return self._mass
        try:
            return _mass_value(self._mass_fn(t, state), "mass")
        except (InvalidTypeError, ValueError) as exc:
            raise CallbackError(
                f"mass {callback_name(self._mass_fn)} returned a bad value at t={t!r}: {exc}"
            ) from None

    def force(self, t: float, state: Any) -> tuple[float, float, float]:
        """The force callback's force as 3 floats (global frame)."""
        value = self._forces(t, state)
        if isinstance(value, ForceMomentSystem):
            value = value[0]
        elif not isinstance(value, Vector):
            raise CallbackError(
                f"forces {callback_name(self._forces)} must return a ForceMomentSystem or a Vector "
                f"(global frame), got {value!r} ({type(value).__name__})"
            )
        check_callback_result_finite(value, self._forces, t, "force")
        return value

    def rates(self, t: float, s: tuple[float, ...], state: Any) -> tuple[float, ...]:
        """The 6 rates at flat state ``s``: dr/dt (3), dv/dt (3)."""
        inv_m = 1.0 / self.mass(t, state)
        fx, fy, fz = self.force(t, state)
        gx, gy, gz = self._gravity.at(t, s[0], s[1], s[2])
        ax, ay, az = fx * inv_m + gx, fy * inv_m + gy, fz * inv_m + gz
        if self._constraint is not None:
            ax, ay, az = self._constraint.acceleration(ax, ay, az, s)
        return (s[3], s[4], s[5], ax, ay, az)


_RATE_KERNELS = (chart_attitude, chart_rate, rotate, principal_angular_acceleration, holding_moment,
                 angular_acceleration)  # fmt: skip

#: The options :meth:`FusedRates.rates` tests, whose values :attr:`FusedRates.specialized` is generated for.
_OPTIONS = ("constant", "short", "gravity_model", "rail")


@functools.cache  # at most 2 x 2 x 2 x 2 functions (fewer: short implies constant, no rail)
def _rates_for(options: tuple[bool, ...]) -> Any:
    original = inspect.unwrap(vars(FusedRates)["rates"])  # (not generating the general function)
    known = {f"self.{name}": value for name, value in zip(_OPTIONS, options, strict=True)}
    function = inline_calls(original, _RATE_KERNELS, known)
    if function is not original:  # (else no source: the original, which calls the kernels)
        # (a bound method pickles as its object and its function's name)
        function.__name__, function.__qualname__ = "specialized", "FusedRates.specialized"
    return function


class FusedRates:
    """The rates of a 6-DoF body in one function, :meth:`rates`, built once for its equations' options.

    Every right-hand side of a 6-DoF body calls it once per stage, so what does not
    change during a run is bound once, here: the force callback, the gravity term, the
    rail and constant mass properties (with ``1 / m`` and, for a principal tensor with
    ``J' = 0``, the choice of the short form of the angular acceleration:
    :func:`~.kernels.principal_axes`). The same operations on the same floats as
    evaluating every term per call, so the results are the same to the bit. The force
    callback's result is checked inline (what :meth:`SixDoFEquations.force_moment`
    checks, with its messages): a ForceMomentSystem whose force and moment, and its
    location unless it is the CG (then finite), sum to a finite number (a sum is
    non-finite iff an entry is, or the entries overflow; both are reported). The kernels
    are inlined into :meth:`rates` from their own source (:mod:`~.inliner`): no call
    of them is made, and the results are those of the calls to the bit.

    The bodies call :attr:`specialized`: :meth:`rates` generated for this object's
    options (``constant`` mass properties, the ``short`` form, a ``gravity_model``, a
    ``rail``; ``inline_calls``'s ``known``), so that the tests of them, and the branches
    they leave out (for the short form, the general angular acceleration and its locals),
    are not in the function that runs. The same source, so the same operations and
    results; one function per combination of options in a process, generated (10-30 ms)
    when the first object with them is made.

    Parameters
    ----------
    equations : SixDoFEquations
        The equations (callbacks and options) the rates are of.
    centre : list of 4 floats, optional
        The attitude chart's centre ``q0`` for :meth:`rates` without a ``state``: a
        body's list, which its chart re-centring updates in place (read at every call).

    A copied or unpickled object is rebuilt from its copied equations and centre, so it
    calls its own callbacks.
    """

    __slots__ = (
        "_equations", "centre", "cg", "constant", "constraint", "forces", "g_constant", "gravity_at",
        "gravity_model", "inv_m", "j", "j_diagonal", "j_dot", "j_inv", "j_inv_diagonal", "mass_properties",
        "not_a_system", "rail", "short", "specialized",
    )  # fmt: skip

    def __init__(self, equations: SixDoFEquations, centre: Any = None) -> None:
        self._equations = equations
        self.centre = centre
        self.forces = equations._forces
        self.mass_properties = equations.mass_properties
        self.not_a_system = equations._not_a_system
        self.constraint = equations._constraint
        self.rail = self.constraint is not None
        gravity = equations._gravity
        self.gravity_model = gravity.model is not None
        self.gravity_at = gravity.at if self.gravity_model else None
        self.g_constant = gravity.constant
        constant = equations._constant
        self.constant = constant is not None
        self.short = False  # the principal short form, chosen once (constant mass properties only)
        self.cg = None
        if constant is not None:
            _, self.cg, self.j, self.j_inv, self.j_dot = constant
            self.inv_m = 1.0 / constant[0]
            self.short = bool(principal_axes(self.j, self.j_dot)) and not self.rail
            self.j_diagonal = (self.j[0], self.j[3], self.j[5])
            self.j_inv_diagonal = (self.j_inv[0], self.j_inv[3], self.j_inv[5])
        self.specialized = _rates_for(tuple(getattr(self, name) for name in _OPTIONS)).__get__(self)

    def __getstate__(self) -> tuple[Any, Any]:
        return self._equations, self.centre

    def __setstate__(self, state: tuple[Any, Any]) -> None:
        self.__init__(*state)

    @inlined(*_RATE_KERNELS)
    def rates(self, t: float, y: Any, state: Any = None) -> tuple[float, ...]:
        """The 12 rates of a 6-DoF body: dr/dt (3), dv/dt (3), the attitude's rate (3), dw/dt (3).

        With ``state`` (what the callbacks get), ``y`` is the physical state (13 floats:
        r, v, q, w) and the attitude's rate is the body rate ``w``
        (:meth:`SixDoFEquations.rates`). Without, ``y`` is the integration array on the
        attitude chart (12 floats: r, v, theta, w; :mod:`~rigidmotion.bodies.layout`)
        centred at ``centre``: the attitude is ``q0 exp(theta)`` (``chart_attitude``),
        the callbacks get that ``RigidBodyState``, and the attitude's rate is the chart rate
        ``Jr(theta)^-1 w`` (``chart_rate``). At ``theta = 0`` (every step's first stage) the
        attitude is ``q0`` and the chart rate ``w`` itself, exactly (``chart_rate``'s parallel
        case: ``theta x w = 0``). One function for both, so that a body's float path makes
        one call per stage besides its callbacks and kernels.
        """
        if state is None:
            rx, ry, rz, vx, vy, vz, tx, ty, tz, wx, wy, wz = y
            qw, qx, qy, qz = self.centre
            if tx == 0.0 and ty == 0.0 and tz == 0.0:
                dtx, dty, dtz = wx, wy, wz
            else:
                qw, qx, qy, qz = chart_attitude(qw, qx, qy, qz, tx, ty, tz)
                dtx, dty, dtz = chart_rate(tx, ty, tz, wx, wy, wz)
            state = _new(RigidBodyState, (rx, ry, rz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz))
        else:
            rx, ry, rz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz = y  # one unpack: cheaper than subscripts
            dtx, dty, dtz = wx, wy, wz
        if self.constant:
            cg, inv_m = self.cg, self.inv_m  # cg: a tuple of 3 floats
        else:
            mass, cg, j, j_inv, j_dot = self.mass_properties(t, state)
            inv_m = 1.0 / mass
        forces = self.forces  # a slot holding a function: called from a local (no method lookup)
        fms = forces(t, state)
        if type(fms) is not ForceMomentSystem and not isinstance(fms, ForceMomentSystem):
            raise self.not_a_system(fms)
        (fx, fy, fz), (lx, ly, lz), (mx, my, mz) = fms
        total = fx + fy + fz + mx + my + mz
        cx, cy, cz = cg
        if lx != cx or ly != cy or lz != cz:  # the force acts off the CG (or at a non-finite location)
            total += lx + ly + lz  # a location equal to the (finite) CG is finite
            ax, ay, az = lx - cx, ly - cy, lz - cz
            mx += ay * fz - az * fy
            my += az * fx - ax * fz
            mz += ax * fy - ay * fx
        if total - total != 0.0:  # inf or nan (nothing computed above is used before this check)
            check_callback_result_finite((*fms[0], *fms[1], *fms[2]), self.forces, t, "force-moment system")
        gx, gy, gz = self.gravity_at(t, rx, ry, rz) if self.gravity_model else self.g_constant
        ax, ay, az = rotate(qw, qx, qy, qz, fx, fy, fz)
        ax, ay, az = ax * inv_m + gx, ay * inv_m + gy, az * inv_m + gz
        if self.short:
            dwx, dwy, dwz = principal_angular_acceleration(
                self.j_diagonal, self.j_inv_diagonal, wx, wy, wz, mx, my, mz
            )
            return vx, vy, vz, ax, ay, az, dtx, dty, dtz, dwx, dwy, dwz
        if self.constant:
            j, j_inv, j_dot = self.j, self.j_inv, self.j_dot
        if self.rail:  # the rail's reaction moment holds the rates (zero on a rail)
            mx, my, mz = holding_moment(j, j_dot, wx, wy, wz)
        dwx, dwy, dwz = angular_acceleration(j, j_inv, j_dot, wx, wy, wz, mx, my, mz)
        if self.rail:
            ax, ay, az = self.constraint.acceleration(ax, ay, az, y)
        return vx, vy, vz, ax, ay, az, dtx, dty, dtz, dwx, dwy, dwz

    def accelerations(self, t: float, s: Any, state: Any) -> tuple[float, float, float, float, float, float]:
        """``(dv/dt, dw/dt)`` (6 floats) at the physical state ``s`` (13 floats) (see :meth:`rates`)."""
        r = self.specialized(t, s, state)
        return r[3], r[4], r[5], r[9], r[10], r[11]


def _check_constraint(constraint: Any) -> Any:
    if constraint is not None and not isinstance(constraint, LaunchRail):
        raise InvalidTypeError(f"constraint must be a LaunchRail or None, got {constraint!r}")
    return constraint


def _mass_value(value: Any, name: str) -> float:
    if isinstance(value, Inertia):
        return value.mass
    return positive_float(value, name)


def equations_of(body: Any) -> SixDoFEquations | ThreeDoFEquations:
    """The equations of motion of a body of this package (what its callbacks are).

    Raises InvalidTypeError for anything else.
    """
    equations = getattr(body, "_equations", None)  # the bodies package's own attribute
    if not isinstance(equations, SixDoFEquations | ThreeDoFEquations):
        raise InvalidTypeError(f"expected a RigidBody or RigidBody3DoF, got {body!r}")
    return equations
