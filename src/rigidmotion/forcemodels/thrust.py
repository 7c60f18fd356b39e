"""Thrust from a thrust curve, and the curve itself.

A :class:`ThrustCurve` is a piecewise-linear thrust ``T(tau)`` of the time since
ignition, zero before its first and after its last sample. Its impulse
``I(tau) = integral T`` is exact for that curve (trapezoids at the samples plus the
partial trapezoid of the current segment), and the propellant burnt is taken
proportional to it: ``m_prop(tau) = m_prop0 (1 - I(tau) / I_total)`` (see
:mod:`rigidmotion.forcemodels.mass`).
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

from .._csv import read_numeric_csv
from .._validation import finite_float
from ..errors import InvalidValueError, TableError
from ..interpolation import LinearTable
from ..vector import Vector, as_vector
from .base import AirData, BodyTerms, ForceModel, optional_location
from .formulas import impulse_and_thrust, thrust_along_velocity

__all__ = ["Thrust", "ThrustCurve", "burnt_fraction"]

_sqrt = math.sqrt


def burnt_fraction(times: Any, thrusts: Any, cumulative: Any, tau: float) -> tuple[float, float]:
    """``(I(tau) / I_total, T(tau) / I_total)`` of a thrust curve's samples (plain floats)."""
    impulse, thrust = impulse_and_thrust(times, thrusts, cumulative, tau)
    total = cumulative[-1]
    return impulse / total, thrust / total


class ThrustCurve:
    """Thrust (N) against time since ignition (s), linear between samples, 0 outside.

    Parameters
    ----------
    times : sequence of float
        Strictly increasing times since ignition, s (at least two, the first >= 0).
    thrusts : sequence of float
        Thrust at each time, N (>= 0, with a positive total impulse).

    Examples
    --------
    >>> curve = ThrustCurve([0.0, 0.1, 2.0, 2.2], [0.0, 1000.0, 800.0, 0.0])
    >>> curve.thrust(1.05), round(curve.total_impulse, 9)
    (900.0, 1840.0)
    >>> curve.impulse(0.1), curve.impulse(10.0) == curve.total_impulse
    (50.0, True)
    """

    __slots__ = ("_cumulative", "_thrusts", "_times")

    def __init__(self, times: Any, thrusts: Any) -> None:
        table = LinearTable(times, thrusts, outside="clamp")
        if len(table) < 2 or table.values.ndim != 1:
            raise TableError(
                f"a thrust curve needs at least two (time, thrust) samples, got {len(table)} "
                f"with values of shape {table.values.shape}"
            )
        t, f = table.keys.tolist(), table.values.tolist()
        if t[0] < 0.0:
            raise TableError(f"thrust curve times are times since ignition and must be >= 0, got {t[0]!r}")
        if min(f) < 0.0:
            raise TableError(f"thrust curve thrusts must be >= 0 N, got {min(f)!r}")
        cumulative = [0.0]
        for i in range(len(t) - 1):
            cumulative.append(cumulative[-1] + 0.5 * (t[i + 1] - t[i]) * (f[i] + f[i + 1]))
        if cumulative[-1] <= 0.0:
            raise TableError("a thrust curve must have a positive total impulse, got 0 N s")
        object.__setattr__(self, "_times", t)
        object.__setattr__(self, "_thrusts", f)
        object.__setattr__(self, "_cumulative", cumulative)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"ThrustCurve is immutable; cannot set {name!r}")

    def __reduce__(self) -> tuple[Any, tuple[list[float], list[float]]]:
        # Pickled as its samples (an ensemble ships its curves to worker processes):
        # rebuilding recomputes the cumulative impulse by the same sums, bit for bit.
        return (ThrustCurve, (self._times, self._thrusts))

    @classmethod
    def from_csv(cls, path: str | os.PathLike[str], *, contents: bytes | None = None) -> ThrustCurve:
        """Read a curve from a CSV file: two columns, time (s) and thrust (N).

        Blank lines and lines starting with ``#`` are skipped; a first row that is
        not numeric is taken as a header; a UTF-8 byte-order mark is allowed; any other
        row must hold finite numbers (:mod:`rigidmotion._csv`). Errors name the file
        and the line. ``contents``: the file's bytes, already read (``path`` then names it).
        """
        path = Path(path)
        table = read_numeric_csv(path, min_columns=2, expect="expected two numbers (time s, thrust N)",
                                 contents=contents)  # fmt: skip
        times, thrusts = table.column(0), table.column(1)
        try:
            return cls(times, thrusts)
        except TableError as exc:
            raise TableError(f"{path}: {exc}") from None

    @property
    def times(self) -> tuple[float, ...]:
        """Sample times since ignition, s."""
        return tuple(self._times)

    @property
    def thrusts(self) -> tuple[float, ...]:
        """Thrust at each sample, N."""
        return tuple(self._thrusts)

    @property
    def burn_time(self) -> float:
        """Time of the last sample, s (thrust is 0 afterwards)."""
        return self._times[-1]

    @property
    def total_impulse(self) -> float:
        """Total impulse, N s."""
        return self._cumulative[-1]

    def thrust(self, tau: float) -> float:
        """Thrust ``tau`` seconds after ignition, N."""
        return impulse_and_thrust(self._times, self._thrusts, self._cumulative, finite_float(tau, "tau"))[1]

    def impulse(self, tau: float) -> float:
        """Impulse delivered up to ``tau`` seconds after ignition, N s."""
        return impulse_and_thrust(self._times, self._thrusts, self._cumulative, finite_float(tau, "tau"))[0]

    @property
    def cumulative(self) -> tuple[float, ...]:
        """Impulse delivered up to each sample time, N s."""
        return tuple(self._cumulative)

    def burnt_fraction_and_rate(self, tau: float) -> tuple[float, float]:
        """``(I(tau) / I_total, T(tau) / I_total)``: the fraction of propellant burnt and its rate (1/s)."""
        return burnt_fraction(self._times, self._thrusts, self._cumulative, tau)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ThrustCurve):
            return NotImplemented
        return self._times == other._times and self._thrusts == other._thrusts

    def __hash__(self) -> int:
        return hash((tuple(self._times), tuple(self._thrusts)))

    def __repr__(self) -> str:
        return f"ThrustCurve({self._times!r}, {self._thrusts!r})"


class Thrust(ForceModel):
    """Thrust ``T(t - ignition_time)`` along a body axis, at a body-frame location.

    Parameters
    ----------
    curve : ThrustCurve
        The thrust against time since ignition.
    direction : Vector
        Body-frame direction of the thrust (normalized; default body +z, the nose of
        the rocket axes).
    location : Vector, optional
        Body-frame point of application, e.g. the nozzle exit, m (6-DoF). Default:
        through the CG. Off the axis through the CG it gives a moment.
    ignition_time : float
        Simulation time of ignition, s.

    Notes
    -----
    On a point mass (3-DoF) the thrust acts along the velocity (relative to the
    ground), or along ``direction`` taken as a global direction while the body is
    at rest. Jet damping and other momentum-flux terms are not included.

    Examples
    --------
    >>> from rigidmotion import RigidBodyState
    >>> thrust = Thrust(ThrustCurve([0.0, 1.0], [100.0, 100.0]), location=Vector(0, 0, -1))
    >>> thrust.contribution(0.5, RigidBodyState(), None)
    ForceMomentSystem(Vector(0.0, 0.0, 100.0), location=Vector(0.0, 0.0, -1.0), moment=Vector(0.0, 0.0, 0.0))
    """

    __slots__ = ("_cumulative", "_thrusts", "_times", "curve", "direction", "ignition_time", "location")
    kind = "thrust"

    def __init__(self, curve: ThrustCurve, direction: Vector = Vector(0.0, 0.0, 1.0),
                 location: Vector | None = None, ignition_time: float = 0.0) -> None:  # fmt: skip
        if not isinstance(curve, ThrustCurve):
            raise InvalidValueError(f"curve must be a ThrustCurve, got {curve!r}")
        d = as_vector(direction, "direction")
        if d.norm_squared() == 0.0:
            raise InvalidValueError("direction must be a non-zero vector, got Vector(0.0, 0.0, 0.0)")
        self._init(curve=curve, direction=d.normalized(), location=optional_location(location),
                   ignition_time=finite_float(ignition_time, "ignition_time"), _times=curve._times,
                   _thrusts=curve._thrusts, _cumulative=curve._cumulative)  # fmt: skip

    @property
    def needs_attitude(self) -> bool:  # type: ignore[override]
        return self.location is not None

    def __repr__(self) -> str:
        return (
            f"Thrust({self.curve!r}, direction={self.direction!r}, location={self.location!r}, "
            f"ignition_time={self.ignition_time!r})"
        )

    def magnitude(self, t: float) -> float:
        """Thrust at simulation time ``t``, N."""
        return impulse_and_thrust(self._times, self._thrusts, self._cumulative, t - self.ignition_time)[1]

    def body_terms(self, t: float, s: tuple[float, ...], c: Any, air: AirData | None) -> BodyTerms:
        thrust = impulse_and_thrust(self._times, self._thrusts, self._cumulative, t - self.ignition_time)[1]
        dx, dy, dz = self.direction
        return thrust * dx, thrust * dy, thrust * dz, self.location, 0.0, 0.0, 0.0

    def global_terms(
        self, t: float, s: tuple[float, ...], c: Any, air: AirData | None
    ) -> tuple[float, float, float]:
        if self.location is not None:
            return super().global_terms(t, s, c, air)
        thrust = impulse_and_thrust(self._times, self._thrusts, self._cumulative, t - self.ignition_time)[1]
        dx, dy, dz = self.direction
        return thrust_along_velocity(thrust, s[3], s[4], s[5], dx, dy, dz)
