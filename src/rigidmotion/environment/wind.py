"""Wind models.

Wind is the velocity of the air relative to the global frame, in global-frame
components, m/s (for a flat-Earth East-North-Up frame, a wind *towards* the east is
``Vector(+u, 0, 0)``). A model is asked for ``velocity(t, position, altitude)``;
the :class:`~rigidmotion.environment.conditions.Environment` passes the altitude it
computed from the position, so a profile wind and the atmosphere agree on what
"altitude" means.

* :class:`ConstantWind` -- the same wind everywhere, always.
* :class:`ProfileWind` -- a table of wind vectors at altitude levels, linearly
  interpolated between levels (clamped or strict outside them).
* :class:`CallableWind` -- a user function ``(t, position) -> Vector``.

:func:`as_wind_model` turns ``None``, a Vector, a 3-sequence or a callable into a
model.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import Any

import numpy as np

from ..errors import CallbackError, InvalidTypeError, TableError
from ..interpolation import LinearTable, segment_weights
from ..vector import Vector, as_vector

__all__ = ["CallableWind", "ConstantWind", "ProfileWind", "WindModel", "as_wind_model", "profile_wind"]

_new = tuple.__new__


def profile_wind(
    altitudes: Any, east: Any, north: Any, up: Any, altitude: float
) -> tuple[float, float, float]:
    """Wind of a :class:`ProfileWind` at ``altitude``, clamped outside the levels (plain floats)."""
    i, wi, j, wj = segment_weights(altitudes, altitude)
    return east[i] * wi + east[j] * wj, north[i] * wi + north[j] * wj, up[i] * wi + up[j] * wj


class WindModel(ABC):
    """Base class: :meth:`velocity` of the air in the global frame, m/s."""

    __slots__ = ()

    @abstractmethod
    def velocity(self, t: float, position: Vector, altitude: float) -> Vector:
        """Wind at time ``t`` (s), ``position`` (m, global) and ``altitude`` (m)."""


class ConstantWind(WindModel):
    """A uniform, steady wind.

    >>> ConstantWind(Vector(5, 0, 0)).velocity(0.0, Vector(0, 0, 100), 100.0)
    Vector(5.0, 0.0, 0.0)
    """

    __slots__ = ("_wind",)

    def __init__(self, velocity: Vector = Vector(0.0, 0.0, 0.0)) -> None:
        self._wind = as_vector(velocity, "velocity")

    @property
    def vector(self) -> Vector:
        """The wind, global frame, m/s."""
        return self._wind

    def velocity(self, t: float, position: Vector, altitude: float) -> Vector:
        return self._wind

    def __repr__(self) -> str:
        return f"ConstantWind({self._wind!r})"


class ProfileWind(WindModel):
    """Wind vectors at altitude levels, linear in altitude between them.

    Parameters
    ----------
    altitudes : array_like, shape (n,)
        Strictly increasing altitudes, m.
    velocities : array_like, shape (n, 3)
        Wind at each level, global frame, m/s.
    outside : {"clamp", "raise"}
        Below the lowest or above the highest level: hold the end wind (default),
        or raise TableError.

    Examples
    --------
    >>> w = ProfileWind([0.0, 1000.0], [(0, 0, 0), (10, -4, 0)])
    >>> w.velocity(0.0, Vector(0, 0, 250), 250.0)
    Vector(2.5, -1.0, 0.0)
    """

    __slots__ = ("_columns", "_table")

    def __init__(self, altitudes: Any, velocities: Any, outside: str = "clamp") -> None:
        self._table = LinearTable(altitudes, velocities, outside)
        values = self._table.values
        if values.ndim != 2 or values.shape[1] != 3:
            raise TableError(f"velocities must have shape (n, 3), got shape {values.shape}")
        self._columns = (self._table.keys.tolist(), *(values[:, k].tolist() for k in range(3)))

    @property
    def altitudes(self) -> np.ndarray:
        """Levels, m (read-only array)."""
        return self._table.keys

    @property
    def outside(self) -> str:
        """Out-of-range policy, "clamp" or "raise"."""
        return self._table.outside

    @property
    def columns(self) -> tuple[list[float], list[float], list[float], list[float]]:
        """``(altitudes, east, north, up)`` as lists, for compiled twins."""
        return tuple(list(c) for c in self._columns)  # type: ignore[return-value]

    def velocity(self, t: float, position: Vector, altitude: float) -> Vector:
        lo, hi = self._table.bounds
        if not lo <= altitude <= hi:
            self._table.weights(altitude)  # raises for NaN, or outside under outside="raise"
        return _new(Vector, profile_wind(*self._columns, altitude))

    def __repr__(self) -> str:
        lo, hi = self._table.bounds
        levels = f"{len(self._columns[0])} levels from {lo!r} to {hi!r} m"
        return f"ProfileWind(<{levels}>, outside={self._table.outside!r})"


class CallableWind(WindModel):
    """A user function ``wind(t, position) -> Vector`` (global frame, m/s).

    The result is checked: anything that is not a Vector or 3 finite numbers
    raises :class:`~rigidmotion.errors.CallbackError`.

    >>> CallableWind(lambda t, p: Vector(0.1 * t, 0, 0)).velocity(20.0, Vector(0, 0, 0), 0.0)
    Vector(2.0, 0.0, 0.0)
    """

    __slots__ = ("_function",)

    def __init__(self, function: Callable[[float, Vector], Vector]) -> None:
        if not callable(function):
            raise InvalidTypeError(f"CallableWind needs a callable (t, position) -> Vector, got {function!r}")
        self._function = function

    def velocity(self, t: float, position: Vector, altitude: float) -> Vector:
        result = self._function(t, position)
        if type(result) is Vector:
            return result
        try:
            return as_vector(result, "wind")
        except (InvalidTypeError, ValueError) as exc:
            raise CallbackError(
                f"the wind function {self._function!r} must return a Vector of 3 finite numbers (m/s), "
                f"got {result!r} at t = {t!r}"
            ) from exc

    def __repr__(self) -> str:
        return f"CallableWind({self._function!r})"


def as_wind_model(wind: Any) -> WindModel:
    """A :class:`WindModel` from a model, ``None`` (calm), a Vector/3-sequence or a callable.

    >>> as_wind_model(None).velocity(0.0, Vector(0, 0, 0), 0.0)
    Vector(0.0, 0.0, 0.0)
    """
    if isinstance(wind, WindModel):
        return wind
    if wind is None:
        return ConstantWind()
    if callable(wind):
        return CallableWind(wind)
    try:
        return ConstantWind(as_vector(wind, "wind"))
    except (InvalidTypeError, ValueError) as exc:
        raise InvalidTypeError(
            f"wind must be a WindModel, None, a Vector or a callable (t, position) -> Vector, got {wind!r}"
        ) from exc
