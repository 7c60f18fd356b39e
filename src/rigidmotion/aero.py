r"""Aerodynamic parameters from a state and the local conditions.

Every function here is pure: it reads ``state`` (anything with ``velocity``, global
frame, m/s, and for the body-axis quantities ``orientation``, a body-to-global
:class:`~rigidmotion.quaternion.Quaternion`) and ``conditions`` (a
:class:`~rigidmotion.environment.LocalConditions`, or anything with the same
fields), and returns a new float or an immutable Vector. There are no caches, so
nothing can go stale, and no result is shared. Zero airspeed gives zero angles,
never NaN. Angles are radians.

Air velocity
------------
``u = q^-1 (wind - v)`` is the velocity of the free-stream air relative to the body,
in body axes; flying nose-first into still air it points from the nose to the tail.
The airspeed is ``|v - wind|`` and the Mach number uses the conditions' own speed of
sound (that of the atmosphere's gas), never a hard-coded gamma or R.

Body axes and angles
--------------------
A :class:`BodyAxes` names three orthogonal body unit vectors: ``forward`` (the
nose), ``alpha_axis`` and ``beta_axis``. With ``f, p, s`` those vectors::

    total angle of attack  = angle between u and -f             in [0, pi]
    angle of attack        = atan2(u.p, -u.f)                    in (-pi, pi]
    sideslip angle         = atan2(u.s, -u.f)                    in (-pi, pi]
    aerodynamic roll angle = atan2(u.s, -u.p)  (mod 2 pi)        in [0, 2 pi)

The default, :data:`MAPLEAF_AXES`, is MAPLEAF's rocket convention: the nose is body
+z, ``p = +x`` and ``s = -y``, so the angle of attack is positive when the air
arrives with a +x component and the sideslip when it arrives with a -y component,
as in MAPLEAF's ``getAOA``/``getAOSS``; the roll angle is MAPLEAF's
``getRollAngle`` in radians instead of degrees, and 0 (not pi) when there is no
cross-flow::

                     +z_b  nose (forward)
                       ^
                      / \           u
                     |   |         /
          +x_b <-----|-o |        /      u = q^-1 (wind - v), the air relative to
          (alpha     |   |       /       the body; here u.x_b > 0 and u.z_b < 0,
           axis)     |   |      /        so AOA = atan2(u.x_b, -u.z_b) > 0
                     |   |    |/_
                     /___\
                       |
                      -z_b

        +y_b points out of the page (x, y, z right-handed); the sideslip is
        positive when u has a component along s = -y_b (into the page).

:data:`AIRCRAFT_AXES` is the usual aircraft convention (x forward, y right, z down):
``f = +x``, ``p = -z``, ``s = -y``, which gives ``alpha = atan2(w, u)`` and
``beta = atan2(v, u)`` for body velocity components ``(u, v, w)`` relative to the
air. (This sideslip is the planar angle; it equals ``asin(v/V)`` only at zero
angle of attack.) :func:`aircraft_angles` gives the aircraft data's own pair,
``alpha = atan2(w, u)`` and ``beta = asin(v / V)``, and :func:`equivalent_airspeed`
``V sqrt(rho / rho0)``: plain floats, for the F-16 of :mod:`rigidmotion.verify` on both
engines.

Registry
--------
:data:`AERO_PARAMETERS` maps the names ``Mach``, ``Altitude``, ``UnitReynolds``,
``TotalAOA``, ``AOA``, ``AOSS`` and ``RollAngle`` to functions of
``(state, conditions)`` for table look-ups; :func:`aero_parameter` returns one bound
to other axes.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

from ._validation import finite_float, non_negative_float, positive_float
from .errors import InvalidTypeError, InvalidValueError, UnknownNameError
from .vector import Vector, as_vector, vector_angle

__all__ = [
    "AERO_PARAMETERS",
    "AIRCRAFT_AXES",
    "MAPLEAF_AXES",
    "SEA_LEVEL_DENSITY",
    "BodyAxes",
    "aero_parameter",
    "aero_parameters",
    "air_speed",
    "air_velocity_body",
    "air_velocity_global",
    "aircraft_angles",
    "airspeed",
    "altitude",
    "angle_of_attack",
    "cross_flow_angle",
    "dynamic_pressure",
    "dynamic_pressure_of",
    "equivalent_airspeed",
    "mach_number",
    "plane_angle",
    "prandtl_glauert_factor",
    "reynolds_number",
    "roll_angle",
    "sideslip_angle",
    "total_angle",
    "total_angle_of_attack",
    "unit_reynolds_number",
]

_new = tuple.__new__
_atan2 = math.atan2
_sqrt = math.sqrt
_TAU = 2.0 * math.pi
# Orthogonality of the axes is checked to 1e-9: a frame typed with 10 significant
# digits passes, and any pair more than ~1e-9 rad from perpendicular is rejected.
_ORTHOGONALITY_TOLERANCE = 1e-9


@dataclass(frozen=True, slots=True)
class BodyAxes:
    """Which body axes the aerodynamic angles are measured from (see the module docs).

    Parameters
    ----------
    forward : Vector
        The nose direction, body frame.
    alpha_axis : Vector
        Positive angle of attack when the air relative to the body has a component
        along this axis.
    beta_axis : Vector
        Positive sideslip when the air relative to the body has a component along it.

    The three are normalized and must be mutually orthogonal.

    >>> BodyAxes(Vector(1, 0, 0), Vector(0, 0, -1), Vector(0, -1, 0)) == AIRCRAFT_AXES
    True
    """

    forward: Vector
    alpha_axis: Vector
    beta_axis: Vector

    def __post_init__(self) -> None:
        names = ("forward", "alpha_axis", "beta_axis")
        units = []
        for name in names:
            vector = as_vector(getattr(self, name), name)
            if vector.norm_squared() == 0.0:
                raise InvalidValueError(f"BodyAxes.{name} must be non-zero, got {vector!r}")
            units.append(vector.normalized())
            object.__setattr__(self, name, units[-1])
        for i, j in ((0, 1), (0, 2), (1, 2)):
            if abs(units[i].dot(units[j])) > _ORTHOGONALITY_TOLERANCE:
                raise InvalidValueError(
                    f"BodyAxes.{names[i]} {units[i]!r} and BodyAxes.{names[j]} {units[j]!r} must be "
                    f"orthogonal (|cos| = {abs(units[i].dot(units[j])):.3g})"
                )


SEA_LEVEL_DENSITY = 1.225
"""USSA76 sea-level density, kg/m^3 (the reference of the equivalent airspeed)."""

MAPLEAF_AXES = BodyAxes(Vector(0.0, 0.0, 1.0), Vector(1.0, 0.0, 0.0), Vector(0.0, -1.0, 0.0))
"""Rocket axes as in MAPLEAF: nose along body +z; AOA from +x, sideslip from -y."""

AIRCRAFT_AXES = BodyAxes(Vector(1.0, 0.0, 0.0), Vector(0.0, 0.0, -1.0), Vector(0.0, -1.0, 0.0))
"""Aircraft axes (x forward, y right, z down): ``alpha = atan2(w, u)``, ``beta = atan2(v, u)``."""


# ---------------------------------------------------------------------- velocities
def air_velocity_global(state: Any, conditions: Any) -> Vector:
    """Velocity of the air relative to the body, global frame: ``wind - v`` (m/s).

    >>> from rigidmotion.states import RigidBodyState3DoF
    >>> c = _calm(wind=Vector(5, 0, 0))
    >>> air_velocity_global(RigidBodyState3DoF(velocity=Vector(0, 0, 100)), c)
    Vector(5.0, 0.0, -100.0)
    """
    return conditions.wind - state.velocity


def air_velocity_body(state: Any, conditions: Any) -> Vector:
    """Velocity of the air relative to the body in body axes, ``q^-1 (wind - v)`` (m/s).

    Needs a state with an orientation (6-DoF).
    """
    try:
        orientation = state.orientation
    except AttributeError:
        raise InvalidTypeError(
            f"body-axis aerodynamic quantities need a state with an orientation, got {type(state).__name__}"
        ) from None
    return orientation.rotate_inverse(conditions.wind - state.velocity)


def airspeed(state: Any, conditions: Any) -> float:
    """True airspeed ``|v - wind|``, m/s (any state)."""
    v, w = state.velocity, conditions.wind
    return air_speed(v[0], v[1], v[2], w[0], w[1], w[2])


def mach_number(state: Any, conditions: Any) -> float:
    """Airspeed over the local speed of sound (that of the conditions' atmosphere).

    >>> from rigidmotion.states import RigidBodyState3DoF
    >>> mach_number(RigidBodyState3DoF(velocity=Vector(0, 0, 680.0)), _calm(speed_of_sound=340.0))
    2.0
    """
    return airspeed(state, conditions) / conditions.speed_of_sound


def dynamic_pressure(state: Any, conditions: Any) -> float:
    """``rho V^2 / 2`` with the airspeed V, Pa."""
    return dynamic_pressure_of(conditions.density, airspeed(state, conditions))


def unit_reynolds_number(state: Any, conditions: Any) -> float:
    """``rho V / mu``, 1/m: the Reynolds number per metre of reference length."""
    return conditions.density * airspeed(state, conditions) / conditions.dynamic_viscosity


def reynolds_number(state: Any, conditions: Any, length: float) -> float:
    """``rho V L / mu`` for a reference length ``L`` (m)."""
    return unit_reynolds_number(state, conditions) * positive_float(length, "length")


def altitude(state: Any, conditions: Any) -> float:
    """The conditions' altitude, m (the registry's ``Altitude``)."""
    return conditions.altitude


# ---------------------------------------------------------------------- plain-float formulas
def air_speed(vx: float, vy: float, vz: float, wx: float, wy: float, wz: float) -> float:
    """``|v - wind|``, m/s (plain floats; the formula of :func:`airspeed`)."""
    return math.hypot(vx - wx, vy - wy, vz - wz)


def dynamic_pressure_of(density: float, speed: float) -> float:
    """``rho V^2 / 2``, Pa (plain floats; the formula of :func:`dynamic_pressure`)."""
    return 0.5 * density * speed * speed


def aircraft_angles(u: float, v: float, w: float, speed: float) -> tuple[float, float]:
    """``(alpha, beta) = (atan2(w, u), asin(v / V))``, rad (plain floats), of the body's velocity
    ``(u, v, w)`` relative to the air in aircraft axes (x forward, y right, z down), ``V = speed``.

    Stevens & Lewis, *Aircraft Control and Simulation*, 2nd ed., eq. 2.3-6 (the angles of the
    F-16 data), AIAA S-119's ``angleOfSideslip``; ``v / V`` is clamped to [-1, 1] against the
    rounding of ``V``. Zero airspeed gives ``(0, 0)``, as every angle of this module.

    >>> [round(math.degrees(a), 12) for a in aircraft_angles(1.0, 1.0, 0.0, math.sqrt(2.0))]
    [0.0, 45.0]
    """
    if speed == 0.0:
        return 0.0, 0.0
    return _atan2(w, u), math.asin(max(-1.0, min(1.0, v / speed)))


def equivalent_airspeed(speed: float, density: float) -> float:
    """``V sqrt(rho / rho0)`` (m/s, plain floats) with USSA76's sea-level density ``rho0``
    (:data:`SEA_LEVEL_DENSITY`): the airspeed at sea level of the same dynamic pressure."""
    return speed * math.sqrt(density / SEA_LEVEL_DENSITY)


def plane_angle(u_forward: float, u_axis: float) -> float:
    """``atan2(u.a, -u.f)`` from the components of ``u`` along ``f`` and ``a`` (0 when both are 0).

    The angle of attack (``a = alpha_axis``) and the sideslip (``a = beta_axis``).
    """
    if u_forward == 0.0 and u_axis == 0.0:
        return 0.0
    return _atan2(u_axis, -u_forward)


def total_angle(ux: float, uy: float, uz: float, fx: float, fy: float, fz: float) -> float:
    """Angle between the body-axis air velocity ``u`` and ``-f``, in [0, pi] (0 when ``u = 0``)."""
    if ux * ux + uy * uy + uz * uz == 0.0:
        return 0.0
    return vector_angle(ux, uy, uz, -fx, -fy, -fz)


# ---------------------------------------------------------------------- angles
def _components(state: Any, conditions: Any, axes: BodyAxes) -> tuple[float, float, float]:
    """``(u.f, u.p, u.s)`` of the body-axis air velocity."""
    u = air_velocity_body(state, conditions)
    return axes.forward.dot(u), axes.alpha_axis.dot(u), axes.beta_axis.dot(u)


def total_angle_of_attack(state: Any, conditions: Any, axes: BodyAxes = MAPLEAF_AXES) -> float:
    """Angle between the air velocity and ``-forward``, radians in [0, pi] (0 at zero airspeed).

    >>> import math
    >>> from rigidmotion.states import RigidBodyState
    >>> s = RigidBodyState(velocity=Vector(0, 1, 1))  # nose +z, moving up and sideways
    >>> round(math.degrees(total_angle_of_attack(s, _calm())), 12)
    45.0
    """
    ux, uy, uz = air_velocity_body(state, conditions)
    fx, fy, fz = axes.forward
    return total_angle(ux, uy, uz, fx, fy, fz)


def angle_of_attack(state: Any, conditions: Any, axes: BodyAxes = MAPLEAF_AXES) -> float:
    """Pitch-plane angle ``atan2(u.p, -u.f)``, radians (0 at zero airspeed)."""
    uf, up, _ = _components(state, conditions, axes)
    return plane_angle(uf, up)


def sideslip_angle(state: Any, conditions: Any, axes: BodyAxes = MAPLEAF_AXES) -> float:
    """Yaw-plane angle ``atan2(u.s, -u.f)``, radians (0 at zero airspeed)."""
    uf, _, us = _components(state, conditions, axes)
    return plane_angle(uf, us)


def roll_angle(state: Any, conditions: Any, axes: BodyAxes = MAPLEAF_AXES) -> float:
    """Aerodynamic roll angle ``atan2(u.s, -u.p)`` wrapped to [0, 2 pi), radians.

    It is the direction of the cross-flow around the body axis; with no cross-flow
    (zero angle of attack, or zero airspeed) it is undefined and returned as 0.
    """
    _, up, us = _components(state, conditions, axes)
    return cross_flow_angle(up, us)


def cross_flow_angle(u_pitch: float, u_side: float) -> float:
    """``atan2(u.s, -u.p)`` wrapped to [0, 2 pi) (plain floats; the formula of :func:`roll_angle`).

    ``u_pitch`` and ``u_side`` are the body-axis air velocity's components along the
    axes' ``alpha_axis`` and ``beta_axis``; no cross-flow (both 0) gives 0.

    >>> round(cross_flow_angle(-1.0, 1.0), 12) == round(math.pi / 4, 12)
    True
    """
    if u_pitch == 0.0 and u_side == 0.0:
        return 0.0
    angle = _atan2(u_side, -u_pitch)
    if angle < 0.0:
        angle += _TAU
    return 0.0 if angle >= _TAU else angle


# ---------------------------------------------------------------------- compressibility
def prandtl_glauert_factor(
    mach: float, transonic: str = "blend", band: tuple[float, float] = (0.9, 1.1)
) -> float:
    """The Prandtl-Glauert factor ``beta = sqrt(|1 - M^2|)``, with an explicit transonic band.

    Parameters
    ----------
    mach : float
        Mach number, >= 0.
    transonic : {"blend", "clamp", "raise"}
        Inside ``band = (M_lo, M_hi)``, where ``beta`` goes to 0 at M = 1 and the
        linear theory does not hold: "blend" interpolates linearly in Mach between
        ``beta(M_lo)`` and ``beta(M_hi)`` (continuous, never zero); "clamp" holds
        ``beta(M_lo)`` for M < 1 and ``beta(M_hi)`` for M >= 1 (never zero, a jump at
        M = 1); "raise" raises InvalidValueError.
    band : (float, float)
        ``0 <= M_lo < 1 < M_hi``; default (0.9, 1.1).

    Examples
    --------
    >>> prandtl_glauert_factor(0.6), prandtl_glauert_factor(1.25)
    (0.8, 0.75)
    >>> round(prandtl_glauert_factor(1.0), 6)  # midway between sqrt(0.19) and sqrt(0.21)
    0.447074
    """
    m = non_negative_float(mach, "mach")
    lo, hi = finite_float(band[0], "band[0]"), finite_float(band[1], "band[1]")
    if not 0.0 <= lo < 1.0 < hi:
        raise InvalidValueError(f"band must satisfy 0 <= M_lo < 1 < M_hi, got {band!r}")
    if m <= lo or m >= hi:
        return _sqrt(abs(1.0 - m * m))
    beta_lo, beta_hi = _sqrt(1.0 - lo * lo), _sqrt(hi * hi - 1.0)
    if transonic == "blend":
        return beta_lo + (beta_hi - beta_lo) * (m - lo) / (hi - lo)
    if transonic == "clamp":
        return beta_lo if m < 1.0 else beta_hi
    if transonic == "raise":
        raise InvalidValueError(
            f"Mach {m!r} is inside the transonic band {band!r}, where the Prandtl-Glauert factor "
            "does not apply (transonic='raise'; use 'blend' or 'clamp' to get a value)"
        )
    raise UnknownNameError(f"transonic must be 'blend', 'clamp' or 'raise', got {transonic!r}")


# ---------------------------------------------------------------------- registry
AERO_PARAMETERS: MappingProxyType[str, Callable[[Any, Any], float]] = MappingProxyType(
    {
        "Mach": mach_number,
        "Altitude": altitude,
        "UnitReynolds": unit_reynolds_number,
        "TotalAOA": total_angle_of_attack,
        "AOA": angle_of_attack,
        "AOSS": sideslip_angle,
        "RollAngle": roll_angle,
    }
)
"""Read-only map from parameter name to ``f(state, conditions) -> float`` (default axes)."""

_AXIS_DEPENDENT = frozenset({"TotalAOA", "AOA", "AOSS", "RollAngle"})


def aero_parameter(name: str, axes: BodyAxes | None = None) -> Callable[[Any, Any], float]:
    """The registered function ``f(state, conditions)`` called ``name``, optionally for other axes.

    >>> aero_parameter("Mach") is mach_number
    True
    """
    try:
        function = AERO_PARAMETERS[name]
    except (KeyError, TypeError):
        raise UnknownNameError(
            f"unknown aerodynamic parameter {name!r}; known: {sorted(AERO_PARAMETERS)}"
        ) from None
    if axes is None or name not in _AXIS_DEPENDENT:
        return function
    if not isinstance(axes, BodyAxes):
        raise InvalidTypeError(f"axes must be a BodyAxes, got {axes!r}")
    return functools.partial(function, axes=axes)


def aero_parameters(
    names: Iterable[str], state: Any, conditions: Any, axes: BodyAxes | None = None
) -> tuple[float, ...]:
    """The values of several registered parameters, in order (a table look-up key).

    >>> from rigidmotion.states import RigidBodyState
    >>> aero_parameters(["Mach", "AOA"], RigidBodyState(velocity=Vector(0, 0, 170.0)), _calm())
    (0.5, 0.0)
    """
    return tuple(aero_parameter(name, axes)(state, conditions) for name in names)


def _calm(wind: Vector = Vector(0.0, 0.0, 0.0), speed_of_sound: float = 340.0) -> Any:
    """Sea-level-like conditions for the examples (private)."""
    from .environment.conditions import LocalConditions

    gravity = Vector(0.0, 0.0, -9.80665)
    return LocalConditions(0.0, 288.15, 101325.0, 1.225, 1.7894e-5, speed_of_sound, wind, gravity)
