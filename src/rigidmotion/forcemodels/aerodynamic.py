"""Aerodynamic force models: drag, normal force and damping moments.

All three work from the velocity of the air relative to the body,
``u = wind - v`` (global frame), taken into body axes with the attitude,
``u_b = q^-1 (wind - v)`` exactly as :func:`rigidmotion.aero.air_velocity_body`
does, and from the local density and speed of sound of the
:class:`~rigidmotion.environment.LocalConditions`. The airspeed is ``V = |u|``,
the dynamic pressure ``q = rho V^2 / 2`` and the Mach number ``V / a``.

Body axes are named by a :class:`~rigidmotion.aero.BodyAxes` ``(f, p, s)``, as in
:mod:`rigidmotion.aero` (default :data:`~rigidmotion.aero.MAPLEAF_AXES`: nose along
body +z). The damping moments act about

* the roll axis ``f`` (rate ``w.f``, coefficient ``Clp``),
* the pitch axis ``f x p``, normal to the plane of the angle of attack (``Cmq``),
* the yaw axis ``f x s``, normal to the plane of the sideslip (``Cnr``).

For the MAPLEAF axes these are body z, y and x; for aircraft axes x, y and -z.
Each axis enters twice (rate component and moment direction), so its sign does not
matter: ``M = sum_a rho V S l_a^2 C_a (w.a) a / 4``, which damps when ``C_a < 0``.
"""

from __future__ import annotations

from typing import Any

from .._validation import finite_float, non_negative_float, positive_float
from ..aero import MAPLEAF_AXES, BodyAxes
from ..errors import InvalidTypeError, TableError
from ..interpolation import LinearTable
from ..vector import Vector
from .base import AirData, BodyTerms, ForceModel, optional_location
from .formulas import axis_damping, drag_force, lookup, normal_force

__all__ = ["DampingMoments", "Drag", "MachCoefficient", "NormalForce"]


class MachCoefficient:
    """An aerodynamic coefficient: a constant, or a table against the Mach number.

    Parameters
    ----------
    value : float or (mach, values) pair or LinearTable
        A constant, or the Mach numbers (strictly increasing) and the coefficient at
        each; between them linear, beyond the ends held at the end values.
    name : str
        Name for error messages.

    Examples
    --------
    >>> cd = MachCoefficient(([0.0, 0.8, 1.2, 2.0], [0.40, 0.42, 0.62, 0.50]))
    >>> cd(1.0), cd(3.0), MachCoefficient(0.3)(5.0)
    (0.52, 0.5, 0.3)
    """

    __slots__ = ("_constant", "_keys", "_name", "_values")

    def __init__(self, value: Any, name: str = "coefficient") -> None:
        object.__setattr__(self, "_name", name)
        if isinstance(value, LinearTable):
            table = value
        elif isinstance(value, tuple | list) and len(value) == 2 and not _is_number(value[0]):
            table = LinearTable(value[0], value[1], outside="clamp")
        else:
            object.__setattr__(self, "_constant", finite_float(value, name))
            object.__setattr__(self, "_keys", None)
            object.__setattr__(self, "_values", None)
            return
        if table.values.ndim != 1:
            raise TableError(
                f"{name} table must have one value per Mach number, got shape {table.values.shape}"
            )
        if table.keys[0] < 0.0:
            raise TableError(f"{name} table Mach numbers must be >= 0, got {float(table.keys[0])!r}")
        object.__setattr__(self, "_constant", None)
        object.__setattr__(self, "_keys", table.keys.tolist())
        object.__setattr__(self, "_values", table.values.tolist())

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"MachCoefficient is immutable; cannot set {name!r}")

    @property
    def is_constant(self) -> bool:
        """Whether the coefficient does not depend on the Mach number."""
        return self._constant is not None

    @property
    def values(self) -> Any:
        """The constant, or the ``(mach, values)`` lists of the table."""
        if self._constant is not None:
            return self._constant
        return list(self._keys), list(self._values)

    def __call__(self, mach: float) -> float:
        if self._constant is not None:
            return self._constant
        return lookup(self._keys, self._values, finite_float(mach, "mach"))

    def __repr__(self) -> str:
        return f"MachCoefficient({self.values!r}, name={self._name!r})"


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def as_coefficient(value: Any, name: str) -> MachCoefficient:
    """A :class:`MachCoefficient` from a number, a ``(mach, values)`` pair or a coefficient."""
    if isinstance(value, MachCoefficient):
        return value
    return MachCoefficient(value, name)


def _value_at(coefficient: MachCoefficient, mach: float) -> float:
    """The coefficient at Mach number ``mach``."""
    value = coefficient._constant
    return lookup(coefficient._keys, coefficient._values, mach) if value is None else value


class Drag(ForceModel):
    """Drag along the air velocity relative to the body, ``|F| = q Cd S``.

    Parameters
    ----------
    cd : float, (mach, values) pair or MachCoefficient
        Drag coefficient, constant or tabulated against Mach (>= 0 everywhere).
    reference_area : float
        ``S``, m^2.
    location : Vector, optional
        Centre of pressure, body frame, m (6-DoF). Behind the CG it gives a
        restoring moment. Default: the CG (no moment; then it also works for 3-DoF).

    Examples
    --------
    >>> from rigidmotion import RigidBodyState3DoF
    >>> from rigidmotion.aero import _calm
    >>> f = Drag(0.5, 0.01).global_force(0.0, RigidBodyState3DoF(velocity=Vector(0, 0, 100)), _calm())
    >>> round(f.z, 9)  # q Cd S = 0.5 * 1.225 * 100^2 * 0.5 * 0.01, against the motion
    -30.625
    """

    __slots__ = ("cd", "location", "reference_area")
    kind = "drag"
    needs_conditions = True

    def __init__(self, cd: Any, reference_area: float, location: Vector | None = None) -> None:
        coefficient = as_coefficient(cd, "cd")
        _check_non_negative(coefficient, "cd")
        self._init(cd=coefficient, reference_area=positive_float(reference_area, "reference_area"),
                   location=optional_location(location))  # fmt: skip

    @property
    def needs_attitude(self) -> bool:  # type: ignore[override]
        return self.location is not None

    def __repr__(self) -> str:
        return f"Drag({self.cd.values!r}, {self.reference_area!r}, location={self.location!r})"

    def body_terms(self, t: float, s: tuple[float, ...], c: Any, air: AirData | None) -> BodyTerms:
        ux, uy, uz, _, rho, mach = air  # type: ignore[misc]
        fx, fy, fz = drag_force(rho, ux, uy, uz, _value_at(self.cd, mach) * self.reference_area)
        return fx, fy, fz, self.location, 0.0, 0.0, 0.0

    def global_terms(
        self, t: float, s: tuple[float, ...], c: Any, air: AirData | None
    ) -> tuple[float, float, float]:
        if self.location is not None:
            return super().global_terms(t, s, c, air)
        ux, uy, uz, _, rho, mach = air  # type: ignore[misc]
        return drag_force(rho, ux, uy, uz, _value_at(self.cd, mach) * self.reference_area)


class NormalForce(ForceModel):
    """Normal force of a slender body, ``|F| = q S CNa sin(alpha_t)``, along the cross-flow (6-DoF).

    Parameters
    ----------
    cn_alpha : float, (mach, values) pair or MachCoefficient
        Normal-force slope ``dCN/dalpha`` per radian (> 0 for a stable body).
    reference_area : float
        ``S``, m^2.
    location : Vector, optional
        Centre of pressure, body frame, m (default: the CG, no moment). Behind the
        CG it gives the restoring (weathercock) moment of a finned rocket.
    axes : BodyAxes
        Gives the axial direction ``axes.forward`` (default: nose along body +z).

    Examples
    --------
    >>> from rigidmotion import RigidBodyState
    >>> from rigidmotion.aero import _calm
    >>> side = RigidBodyState(velocity=Vector(-10, 0, 100))  # air from +x: alpha > 0
    >>> NormalForce(10.0, 0.01).contribution(0.0, side, _calm()).force  # 1/2 rho |u| u_n CNa S
    Vector(61.5554..., 0.0, 0.0)
    """

    __slots__ = ("axes", "cn_alpha", "location", "reference_area")
    needs_attitude = True
    kind = "normal_force"
    needs_conditions = True

    def __init__(self, cn_alpha: Any, reference_area: float, location: Vector | None = None,
                 axes: BodyAxes = MAPLEAF_AXES) -> None:  # fmt: skip
        if not isinstance(axes, BodyAxes):
            raise InvalidTypeError(f"axes must be a BodyAxes, got {axes!r}")
        self._init(cn_alpha=as_coefficient(cn_alpha, "cn_alpha"),
                   reference_area=positive_float(reference_area, "reference_area"),
                   location=optional_location(location), axes=axes)  # fmt: skip

    def __repr__(self) -> str:
        return (
            f"NormalForce({self.cn_alpha.values!r}, {self.reference_area!r}, location={self.location!r}, "
            f"axes={self.axes!r})"
        )

    def body_terms(self, t: float, s: tuple[float, ...], c: Any, air: AirData | None) -> BodyTerms:
        ux, uy, uz, _, rho, mach = air  # type: ignore[misc]
        ax, ay, az = self.axes.forward
        cn_area = _value_at(self.cn_alpha, mach) * self.reference_area
        fx, fy, fz = normal_force(rho, ux, uy, uz, ax, ay, az, cn_area)
        return fx, fy, fz, self.location, 0.0, 0.0, 0.0


class DampingMoments(ForceModel):
    """Roll, pitch and yaw damping moments ``q S l C (w l / 2V)`` (6-DoF; see the module docs).

    Parameters
    ----------
    reference_area : float
        ``S``, m^2.
    reference_length : float
        ``l`` for pitch and yaw (and roll unless ``roll_reference_length`` is given), m.
    clp, cmq, cnr : float
        Damping derivatives about the roll, pitch and yaw axes, per radian of
        ``w l / 2V`` (negative damps).
    roll_reference_length : float, optional
        ``l`` for roll, m.
    axes : BodyAxes
        Names the roll (``forward``), pitch and yaw axes (default: nose along +z).

    Examples
    --------
    >>> from rigidmotion import AngularVelocity, RigidBodyState
    >>> from rigidmotion.aero import _calm
    >>> s = RigidBodyState(velocity=Vector(0, 0, 100), angular_velocity=AngularVelocity(0, 2, 0))
    >>> DampingMoments(0.01, 0.1, cmq=-20.0).contribution(0.0, s, _calm()).moment  # pitch: body y
    Vector(0.0, -0.1225..., 0.0)
    """

    __slots__ = ("_axes3", "axes", "clp", "cmq", "cnr", "reference_area", "reference_length",
                 "roll_reference_length")  # fmt: skip
    needs_attitude = True
    kind = "damping"
    needs_conditions = True

    def __init__(self, reference_area: float, reference_length: float, clp: float = 0.0, cmq: float = 0.0,
                 cnr: float = 0.0, roll_reference_length: float | None = None,
                 axes: BodyAxes = MAPLEAF_AXES) -> None:  # fmt: skip
        if not isinstance(axes, BodyAxes):
            raise InvalidTypeError(f"axes must be a BodyAxes, got {axes!r}")
        length = positive_float(reference_length, "reference_length")
        roll_length = length if roll_reference_length is None else positive_float(
            roll_reference_length, "roll_reference_length"
        )  # fmt: skip
        clp, cmq, cnr = finite_float(clp, "clp"), finite_float(cmq, "cmq"), finite_float(cnr, "cnr")
        f = axes.forward
        pitch, yaw = f.cross(axes.alpha_axis).normalized(), f.cross(axes.beta_axis).normalized()
        axes3 = ((tuple(f), roll_length, clp), (tuple(pitch), length, cmq), (tuple(yaw), length, cnr))
        self._init(reference_area=positive_float(reference_area, "reference_area"), reference_length=length,
                   roll_reference_length=roll_length, clp=clp, cmq=cmq, cnr=cnr, axes=axes,
                   _axes3=axes3)  # fmt: skip

    def __repr__(self) -> str:
        return (
            f"DampingMoments({self.reference_area!r}, {self.reference_length!r}, clp={self.clp!r}, "
            f"cmq={self.cmq!r}, cnr={self.cnr!r}, roll_reference_length={self.roll_reference_length!r}, "
            f"axes={self.axes!r})"
        )

    @property
    def damping_axes(self) -> tuple[tuple[tuple[float, float, float], float, float], ...]:
        """``((axis, length, coefficient), ...)`` for roll, pitch and yaw (unit body axes)."""
        return self._axes3

    def body_terms(self, t: float, s: tuple[float, ...], c: Any, air: AirData | None) -> BodyTerms:
        speed, rho = air[3], air[4]  # type: ignore[index]
        area = self.reference_area
        wx, wy, wz = s[10], s[11], s[12]
        mx = my = mz = 0.0
        for (ax, ay, az), length, coefficient in self._axes3:
            dx, dy, dz = axis_damping(rho, speed, area, length, coefficient, ax, ay, az, wx, wy, wz)
            mx += dx
            my += dy
            mz += dz
        return 0.0, 0.0, 0.0, None, mx, my, mz


def _check_non_negative(coefficient: MachCoefficient, name: str) -> None:
    values = coefficient.values
    if coefficient.is_constant:
        non_negative_float(values, name)
    elif min(values[1]) < 0.0:
        raise TableError(f"{name} table values must be >= 0, got {min(values[1])!r}")
