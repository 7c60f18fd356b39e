"""Mass models of burning vehicles: mass properties and their exact rates over time.

Propellant burns in proportion to the impulse its thrust curve has delivered:
``m_p(t) = m_p0 f(t)`` with the remaining fraction ``f = 1 - I(tau)/I_total`` and
``f' = -T(tau)/I_total`` (``tau = t - ignition_time``), both exact for the
piecewise-linear curve. Two models use it:

* :class:`BurningMassModel` -- dry structure plus propellant grains whose mass and
  tensor (about the grain's own, fixed CG) are scaled by ``f``. The total is found
  with the parallel-axis theorem about the moving CG; with ``S(d) = |d|^2 I - d d^T``::

      m   = m_d + sum f_i m_i          m c = m_d c_d + sum f_i m_i c_i
      J_O = J_d + m_d S(c_d) + sum f_i (J_i + m_i S(c_i))     (about the body origin)
      J   = J_O - m S(c)                                       (about the CG c)

  and the rates follow by differentiating these lines: ``m' = sum f_i' m_i``,
  ``c' = (sum f_i' m_i c_i - m' c) / m`` and
  ``J' = sum f_i' (J_i + m_i S(c_i)) - m' S(c) - m (2 (c.c') I - c' c^T - c c'^T)``.
* :class:`InterpolatedMassModel` -- mass, CG and tensor linear in the burnt fraction
  between a full and an empty :class:`~rigidmotion.Inertia` (for grains whose
  inertia is known at both ends but does not scale).

No derivative is estimated by finite differences. Both models are callables
``(t, state) -> (Inertia, InertiaRate)`` for :class:`~rigidmotion.RigidBody`'s
``inertia`` argument; :meth:`MassModel.point_mass` serves a 3-DoF body.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from .._validation import finite_float
from ..errors import InvalidTypeError, InvalidValueError
from ..inertia import Inertia
from ..inertia_rate import ZERO_RATE, InertiaRate
from ..vector import Vector
from .formulas import impulse_and_thrust, parallel_axis, parallel_axis_rate
from .thrust import ThrustCurve

__all__ = [
    "BurningMassModel",
    "InterpolatedMassModel",
    "MassModel",
    "Propellant",
    "about_cg",
    "add_grain",
    "interpolated_properties",
    "remaining_fraction",
]

_new = tuple.__new__
_ZERO6 = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)

#: ``(m, (cx, cy, cz), J6, m', (c'x, c'y, c'z), J'6)`` with tensors as 6 unique entries.
Properties = tuple[float, tuple[float, float, float], tuple[float, ...], float, tuple[float, float, float],
                   tuple[float, ...]]  # fmt: skip


def _unique6(tensor: tuple[float, ...]) -> tuple[float, ...]:
    return (tensor[0], tensor[1], tensor[2], tensor[4], tensor[5], tensor[8])


def _full9(j: tuple[float, ...]) -> tuple[float, ...]:
    xx, xy, xz, yy, yz, zz = j
    return (xx, xy, xz, xy, yy, yz, xz, yz, zz)


def _trusted_inertia(mass: float, cg: tuple[float, ...], j: tuple[float, ...]) -> Inertia:
    """An Inertia from values that are physical by construction (skips the NumPy checks).

    The tests compare it with the validating constructor.
    """
    inertia = object.__new__(Inertia)
    object.__setattr__(inertia, "_mass", mass)
    object.__setattr__(inertia, "_cg", _new(Vector, cg))
    object.__setattr__(inertia, "_tensor", _full9(j))
    object.__setattr__(inertia, "_physical", True)
    return inertia


def _trusted_rate(mass_rate: float, cg_velocity: tuple[float, ...], j_dot: tuple[float, ...]) -> InertiaRate:
    """An InertiaRate from a symmetric rate (skips the NumPy checks; compared in the tests)."""
    rate = object.__new__(InertiaRate)
    object.__setattr__(rate, "_mass_rate", mass_rate)
    object.__setattr__(rate, "_cg_velocity", _new(Vector, cg_velocity))
    object.__setattr__(rate, "_tensor_rate", _full9(j_dot))
    return rate


@dataclass(frozen=True, slots=True)
class Propellant:
    """A propellant grain: its mass properties at ignition and the curve that burns it.

    Parameters
    ----------
    inertia : Inertia
        Mass, CG (body frame) and tensor about that CG of the full grain.
    curve : ThrustCurve
        Its motor's thrust curve; mass burns in proportion to the impulse.
    ignition_time : float
        Simulation time of ignition, s.

    >>> p = Propellant(Inertia(4.0, Vector(0, 0, 0.5), (0.2, 0.2, 0.01)), ThrustCurve([0, 2], [100, 100]))
    >>> p.remaining(1.5)  # (fraction left, its rate in 1/s)
    (0.25, -0.5)
    """

    inertia: Inertia
    curve: ThrustCurve
    ignition_time: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.inertia, Inertia):
            raise InvalidTypeError(f"Propellant.inertia must be an Inertia, got {self.inertia!r}")
        if not isinstance(self.curve, ThrustCurve):
            raise InvalidTypeError(f"Propellant.curve must be a ThrustCurve, got {self.curve!r}")
        object.__setattr__(self, "ignition_time", finite_float(self.ignition_time, "ignition_time"))

    def remaining(self, t: float) -> tuple[float, float]:
        """``(f, f')``: the fraction of the grain left at time ``t`` and its rate, 1/s."""
        curve = self.curve
        return _remaining(curve._times, curve._thrusts, curve._cumulative, t - self.ignition_time)


def remaining_fraction(times: Any, thrusts: Any, cumulative: Any, tau: float) -> tuple[float, float]:
    """``(f, f')``: ``(1 - I/I_total, -T/I_total)`` at ``tau`` after ignition (plain floats)."""
    impulse, thrust = impulse_and_thrust(times, thrusts, cumulative, tau)
    total = cumulative[-1]
    f = 1.0 - impulse / total
    return (f if f > 0.0 else 0.0), -thrust / total


_remaining = remaining_fraction


def add_grain(acc: tuple[float, ...], f: float, g: float, grain: tuple[float, ...]) -> tuple[float, ...]:
    """Add a grain with remaining fraction ``f`` (rate ``g``) to the sums ``acc`` (plain floats).

    ``acc`` holds ``(m, m c (3), J_O (6), m', (m c)' (3), J_O' (6))`` (tensors about the
    body origin, 6 unique entries) and ``grain`` ``(m_i, m_i c_i (3), J_i + m_i S(c_i) (6))``.
    """
    m, sx, sy, sz, j0, j1, j2, j3, j4, j5, dm, dsx, dsy, dsz, d0, d1, d2, d3, d4, d5 = acc
    mass, mx, my, mz, o0, o1, o2, o3, o4, o5 = grain
    return (m + f * mass, sx + f * mx, sy + f * my, sz + f * mz,
            j0 + f * o0, j1 + f * o1, j2 + f * o2, j3 + f * o3, j4 + f * o4, j5 + f * o5,
            dm + g * mass, dsx + g * mx, dsy + g * my, dsz + g * mz,
            d0 + g * o0, d1 + g * o1, d2 + g * o2, d3 + g * o3, d4 + g * o4, d5 + g * o5)  # fmt: skip


def about_cg(acc: tuple[float, ...]) -> Properties:
    """The :data:`Properties` about the CG from the sums of :func:`add_grain` (module docs)."""
    m, sx, sy, sz, j0, j1, j2, j3, j4, j5, dm, dsx, dsy, dsz, d0, d1, d2, d3, d4, d5 = acc
    cx, cy, cz = sx / m, sy / m, sz / m
    vx, vy, vz = (dsx - dm * cx) / m, (dsy - dm * cy) / m, (dsz - dm * cz) / m
    p0, p1, p2, p3, p4, p5 = parallel_axis(m, cx, cy, cz)
    q0, q1, q2, q3, q4, q5 = parallel_axis_rate(m, dm, cx, cy, cz, vx, vy, vz)
    return (m, (cx, cy, cz), (j0 - p0, j1 - p1, j2 - p2, j3 - p3, j4 - p4, j5 - p5),
            dm, (vx, vy, vz), (d0 - q0, d1 - q1, d2 - q2, d3 - q3, d4 - q4, d5 - q5))  # fmt: skip


def interpolated_properties(
    start: tuple[float, ...], change: tuple[float, ...], burnt: float, rate: float
) -> Properties:
    """The :data:`Properties` linear in the burnt fraction (plain floats; :class:`InterpolatedMassModel`).

    ``start`` and ``change`` are ``(m, c (3), J (6))`` at ignition and its change to burnout.
    """
    a0, a1, a2, a3, a4, a5, a6, a7, a8, a9 = start
    c0, c1, c2, c3, c4, c5, c6, c7, c8, c9 = change
    return (a0 + burnt * c0, (a1 + burnt * c1, a2 + burnt * c2, a3 + burnt * c3),
            (a4 + burnt * c4, a5 + burnt * c5, a6 + burnt * c6, a7 + burnt * c7, a8 + burnt * c8,
             a9 + burnt * c9),
            rate * c0, (rate * c1, rate * c2, rate * c3),
            (rate * c4, rate * c5, rate * c6, rate * c7, rate * c8, rate * c9))  # fmt: skip


class MassModel(ABC):
    """Base class: mass properties over time from :meth:`properties` (plain floats)."""

    __slots__ = ()

    @abstractmethod
    def properties(self, t: float) -> Properties:
        """``(m, cg, J, m', cg', J')`` at ``t``; tensors as ``(xx, xy, xz, yy, yz, zz)``."""

    @abstractmethod
    def _constant(self, t: float) -> tuple[Inertia, InertiaRate] | None:
        """The precomputed pair when nothing burns at ``t`` (before ignition, after burnout), else None."""

    def __call__(self, t: float, state: Any = None) -> tuple[Inertia, InertiaRate]:
        """``(Inertia, InertiaRate)`` at ``t``: the ``inertia`` callback of a 6-DoF body."""
        constant = self._constant(t)
        if constant is not None:
            return constant
        m, cg, j, m_dot, cg_dot, j_dot = self.properties(t)
        return _trusted_inertia(m, cg, j), _trusted_rate(m_dot, cg_dot, j_dot)

    def inertia_at(self, t: float) -> Inertia:
        """The :class:`~rigidmotion.Inertia` at ``t``."""
        return self(t)[0]

    def rate_at(self, t: float) -> InertiaRate:
        """The :class:`~rigidmotion.InertiaRate` at ``t``."""
        return self(t)[1]

    def mass_at(self, t: float) -> float:
        """Mass at ``t``, kg."""
        return self.properties(t)[0]

    def cg_at(self, t: float) -> tuple[float, float, float]:
        """Body-frame CG at ``t`` as three floats, m."""
        return self.properties(t)[1]

    def point_mass(self, t: float, state: Any = None) -> float:
        """Mass at ``t`` (the ``mass`` callback of a 3-DoF body), kg."""
        return self.properties(t)[0]


class BurningMassModel(MassModel):
    """Dry structure plus propellant grains scaled by their remaining fraction (module docs).

    Parameters
    ----------
    dry : Inertia
        The vehicle without propellant.
    propellants : sequence of Propellant
        The grains (any number, each with its own curve and ignition time).

    Examples
    --------
    >>> curve = ThrustCurve([0.0, 2.0], [1000.0, 1000.0])
    >>> model = BurningMassModel(Inertia(10.0, Vector(0, 0, 1.0), (5.0, 5.0, 0.1)),
    ...                          [Propellant(Inertia(2.0, Vector(0, 0, 0.4), (0.1, 0.1, 0.02)), curve)])
    >>> inertia, rate = model(1.0)
    >>> inertia.mass, rate.mass_rate, inertia.cg.z
    (11.0, -1.0, 0.9454545454545454)
    """

    __slots__ = ("_dry", "_dry_acc", "_dry_terms", "_empty", "_full", "_grains", "_plain_grains",
                 "propellants")  # fmt: skip

    def __init__(self, dry: Inertia, propellants: Sequence[Propellant] = ()) -> None:
        if not isinstance(dry, Inertia):
            raise InvalidTypeError(f"dry must be an Inertia, got {dry!r}")
        grains = list(propellants)
        for grain in grains:
            if not isinstance(grain, Propellant):
                raise InvalidTypeError(f"propellants must be Propellant objects, got {grain!r}")
        set_ = object.__setattr__
        set_(self, "_dry", dry)
        set_(self, "propellants", tuple(grains))
        m, (cx, cy, cz) = dry.mass, dry.cg
        set_(self, "_dry_terms", (m, m * cx, m * cy, m * cz, *_about_origin(dry)))
        terms = []
        for g in grains:
            mass, (gx, gy, gz), curve = g.inertia.mass, g.inertia.cg, g.curve
            terms.append((curve._times, curve._thrusts, curve._cumulative, g.ignition_time,
                          mass, mass * gx, mass * gy, mass * gz, _about_origin(g.inertia)))  # fmt: skip
        set_(self, "_grains", tuple(terms))
        set_(self, "_dry_acc", (*self._dry_terms, *_ZERO6[:4], *_ZERO6))
        set_(self, "_plain_grains", tuple((g[0], g[1], g[2], g[3], (*g[4:8], *g[8])) for g in terms))
        set_(self, "_full", (Inertia.combine([dry, *(g.inertia for g in grains)]), ZERO_RATE))
        set_(self, "_empty", (dry, ZERO_RATE))

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"BurningMassModel is immutable; cannot set {name!r}")

    @property
    def dry(self) -> Inertia:
        """The dry mass properties."""
        return self._dry

    @property
    def full(self) -> Inertia:
        """The mass properties with every grain full."""
        return self._full[0]

    def __repr__(self) -> str:
        return f"BurningMassModel({self._dry!r}, {list(self.propellants)!r})"

    def _constant(self, t: float) -> tuple[Inertia, InertiaRate] | None:
        full = empty = True
        for times, thrusts, cumulative, ignition, *_ in self._grains:
            f, rate = _remaining(times, thrusts, cumulative, t - ignition)
            if rate != 0.0:
                return None
            full = full and f == 1.0
            empty = empty and f == 0.0
        return self._full if full else self._empty if empty else None

    def cg_at(self, t: float) -> tuple[float, float, float]:
        m, sx, sy, sz = self._dry_terms[0:4]
        for times, thrusts, cumulative, ignition, mass, mx, my, mz, _ in self._grains:
            f = _remaining(times, thrusts, cumulative, t - ignition)[0]
            m += f * mass
            sx += f * mx
            sy += f * my
            sz += f * mz
        return sx / m, sy / m, sz / m

    def properties(self, t: float) -> Properties:
        acc = self._dry_acc
        for times, thrusts, cumulative, ignition, grain in self._plain_grains:
            f, g = _remaining(times, thrusts, cumulative, t - ignition)
            acc = add_grain(acc, f, g, grain)
        return about_cg(acc)

    def compiled_parameters(self) -> tuple[Any, ...]:
        """``(dry sums, ((times, thrusts, cumulative, ignition, grain), ...), full, dry)``.

        The plain floats :meth:`properties` works on (see :func:`add_grain`), and the
        Inertia used before ignition and after burnout, for compiled twins.
        """
        return self._dry_acc, self._plain_grains, self._full[0], self._dry


def _about_origin(inertia: Inertia) -> tuple[float, ...]:
    """``J + m S(c)``: the tensor about the body origin, 6 unique entries."""
    j = _unique6(inertia.tensor_tuple)
    cx, cy, cz = inertia.cg
    shift = parallel_axis(inertia.mass, cx, cy, cz)
    return tuple(j[k] + shift[k] for k in range(6))


class InterpolatedMassModel(MassModel):
    """Mass, CG and tensor linear in the burnt fraction ``b = I/I_total`` between two states.

    Parameters
    ----------
    full, empty : Inertia
        The vehicle at ignition and at burnout (``empty.mass < full.mass``).
    curve : ThrustCurve
        The motor's thrust curve.
    ignition_time : float
        Simulation time of ignition, s.

    Examples
    --------
    >>> model = InterpolatedMassModel(Inertia(12.0, Vector(0, 0, 1), (6, 6, 0.2)),
    ...                               Inertia(10.0, Vector(0, 0, 1.2), (5, 5, 0.1)),
    ...                               ThrustCurve([0.0, 2.0], [500.0, 500.0]))
    >>> inertia, rate = model(0.5)
    >>> inertia.mass, round(inertia.cg.z, 12), rate.mass_rate, inertia.moments.x
    (11.5, 1.05, -1.0, 5.75)
    """

    __slots__ = ("_empty", "_ends", "_full", "curve", "ignition_time")

    def __init__(self, full: Inertia, empty: Inertia, curve: ThrustCurve, ignition_time: float = 0.0) -> None:
        if not isinstance(full, Inertia) or not isinstance(empty, Inertia):
            raise InvalidTypeError(f"full and empty must be Inertia objects, got {full!r} and {empty!r}")
        if not empty.mass < full.mass:
            raise InvalidValueError(
                f"the empty mass must be below the full mass, got {empty.mass!r} and {full.mass!r} kg"
            )
        if not isinstance(curve, ThrustCurve):
            raise InvalidTypeError(f"curve must be a ThrustCurve, got {curve!r}")
        object.__setattr__(self, "curve", curve)
        object.__setattr__(self, "ignition_time", finite_float(ignition_time, "ignition_time"))
        object.__setattr__(self, "_full", (full, ZERO_RATE))
        object.__setattr__(self, "_empty", (empty, ZERO_RATE))
        ends = [(full.mass, *full.cg, *_unique6(full.tensor_tuple)),
                (empty.mass, *empty.cg, *_unique6(empty.tensor_tuple))]  # fmt: skip
        object.__setattr__(self, "_ends", (ends[0], tuple(b - a for a, b in zip(*ends, strict=True))))

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"InterpolatedMassModel is immutable; cannot set {name!r}")

    def __repr__(self) -> str:
        return (
            f"InterpolatedMassModel({self._full[0]!r}, {self._empty[0]!r}, {self.curve!r}, "
            f"ignition_time={self.ignition_time!r})"
        )

    def _constant(self, t: float) -> tuple[Inertia, InertiaRate] | None:
        burnt, rate = self.curve.burnt_fraction_and_rate(t - self.ignition_time)
        if rate != 0.0:
            return None
        if burnt == 0.0:
            return self._full
        return self._empty if burnt == 1.0 else None

    def properties(self, t: float) -> Properties:
        burnt, rate = self.curve.burnt_fraction_and_rate(t - self.ignition_time)
        start, change = self._ends
        return interpolated_properties(start, change, burnt, rate)

    def compiled_parameters(self) -> tuple[Any, ...]:
        """``(start, change, full, empty)``: the plain floats of :func:`interpolated_properties`
        and the Inertia used before ignition and after burnout, for compiled twins."""
        return self._ends[0], self._ends[1], self._full[0], self._empty[0]
