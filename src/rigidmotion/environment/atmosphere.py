"""Atmosphere models: the common interface, a constant-property atmosphere and a
table-driven one.

Every atmosphere maps a geometric altitude (m) to an :class:`AtmosphereProperties`
record (temperature K, pressure Pa, density kg/m^3, speed of sound m/s, dynamic
viscosity Pa s) and exposes the ``gas_constant`` (J/(kg K)) and ``gamma`` it uses,
so a Mach number computed from it uses that atmosphere's own speed of sound.

A float altitude takes a pure-Python path (no NumPy) that is cheap enough to call
from a force callback on every step; an array of altitudes is vectorized and gives
arrays. Outside the model's altitude range the policy chosen at construction
applies: ``"raise"`` (:class:`~rigidmotion.errors.TableError`, the default) or
``"clamp"`` (the properties at the nearest end of the range).

The U.S. Standard Atmosphere 1976 is in :mod:`rigidmotion.environment.ussa76`.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Mapping
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from .._csv import read_numeric_csv
from .._validation import positive_float
from ..errors import InvalidTypeError, NonFiniteError, TableError, UnknownNameError
from ..interpolation import LinearTable, _sorted_keys, segment_weights

__all__ = [
    "AIR_GAMMA",
    "AIR_GAS_CONSTANT",
    "SUTHERLAND_BETA",
    "SUTHERLAND_S",
    "Atmosphere",
    "AtmosphereProperties",
    "ConstantAtmosphere",
    "TableAtmosphere",
    "speed_of_sound",
    "sutherland_law",
    "sutherland_viscosity",
    "table_atmosphere_properties",
]

# U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), section 1.2 and eq. (51):
# R* = 8314.32 J/(kmol K), M0 = 28.9644 kg/kmol, so R = R*/M0 for dry air;
# gamma = 1.40; Sutherland's law mu = beta T^1.5 / (T + S), beta = 1.458e-6 kg/(s m K^0.5), S = 110.4 K.
AIR_GAS_CONSTANT = 8314.32 / 28.9644
AIR_GAMMA = 1.4
SUTHERLAND_BETA = 1.458e-6
SUTHERLAND_S = 110.4

_sqrt = math.sqrt
_exp = math.exp
_isfinite = math.isfinite
_POLICIES = ("raise", "clamp")


class AtmosphereProperties(NamedTuple):
    """Air properties at one altitude (floats) or at many (arrays of one shape)."""

    temperature: Any
    """Kinetic temperature, K."""
    pressure: Any
    """Static pressure, Pa."""
    density: Any
    """Density, kg/m^3."""
    speed_of_sound: Any
    """Speed of sound, m/s."""
    dynamic_viscosity: Any
    """Dynamic viscosity, Pa s."""


def speed_of_sound(
    temperature: float, gas_constant: float = AIR_GAS_CONSTANT, gamma: float = AIR_GAMMA
) -> float:
    """``sqrt(gamma R T)`` for a float temperature (plain floats, unchecked), m/s: an ideal gas's.

    >>> round(speed_of_sound(288.15), 3)
    340.294
    """
    return _sqrt(gamma * gas_constant * temperature)


_speed_of_sound = speed_of_sound  # for ConstantAtmosphere, whose parameter has the same name


def sutherland_law(temperature: float, beta: float = SUTHERLAND_BETA, s: float = SUTHERLAND_S) -> float:
    """Sutherland's law ``beta T^1.5 / (T + S)`` for a float temperature (plain floats), Pa s."""
    return beta * temperature * _sqrt(temperature) / (temperature + s)


def table_atmosphere_properties(
    keys: Any, temperature: Any, log_pressure: Any, log_density: Any, speed_of_sound: Any,
    viscosity: Any, gas_constant: float, gamma: float, h: float,
) -> tuple[float, float, float, float, float]:  # fmt: skip
    """``(T, p, rho, a, mu)`` of a :class:`TableAtmosphere` at ``h`` (plain floats).

    Columns are lists or 1-D float64 arrays over ``keys``; pressure and density are
    their logarithms. An empty density, speed-of-sound or viscosity column is derived
    from T and p (``p / (R T)``, ``sqrt(gamma R T)``, Sutherland's law).
    """
    i, wi, j, wj = segment_weights(keys, h)
    t = temperature[i] * wi + temperature[j] * wj
    p = _exp(log_pressure[i] * wi + log_pressure[j] * wj)
    rho = _exp(log_density[i] * wi + log_density[j] * wj) if len(log_density) else p / (gas_constant * t)
    a = (speed_of_sound[i] * wi + speed_of_sound[j] * wj if len(speed_of_sound)
         else _sqrt(gamma * gas_constant * t))  # fmt: skip
    mu = viscosity[i] * wi + viscosity[j] * wj if len(viscosity) else sutherland_law(t)
    return t, p, rho, a, mu


def sutherland_viscosity(temperature: Any, beta: float = SUTHERLAND_BETA, s: float = SUTHERLAND_S) -> Any:
    """Dynamic viscosity by Sutherland's law, ``beta T^1.5 / (T + S)`` (Pa s).

    >>> round(sutherland_viscosity(288.15), 10)  # USSA76 sea level, Table I: 1.7894E-05
    1.78938e-05
    """
    if type(temperature) is float:
        return sutherland_law(temperature, beta, s)
    t = np.asarray(temperature, dtype=np.float64)
    return beta * t * np.sqrt(t) / (t + s)


def _check_policy(outside: Any) -> str:
    if outside not in _POLICIES:
        raise UnknownNameError(f"outside must be one of {list(_POLICIES)}, got {outside!r}")
    return outside


class Atmosphere(ABC):
    """Base class of the atmosphere models.

    Subclasses implement :meth:`_scalar` (a float altitude already checked against
    the range) and :meth:`_array` (a float64 array, likewise), and call
    ``Atmosphere.__init__``.
    """

    __slots__ = ("_gamma", "_gas_constant", "_hi", "_lo", "_outside")

    def __init__(
        self, gas_constant: float, gamma: float, altitude_range: tuple[float, float], outside: str
    ) -> None:
        self._gas_constant = positive_float(gas_constant, "gas_constant")
        self._gamma = positive_float(gamma, "gamma")
        lo, hi = altitude_range
        self._lo, self._hi = float(lo), float(hi)
        self._outside = _check_policy(outside)

    @property
    def gas_constant(self) -> float:
        """Specific gas constant R used by this atmosphere, J/(kg K)."""
        return self._gas_constant

    @property
    def gamma(self) -> float:
        """Ratio of specific heats used by this atmosphere."""
        return self._gamma

    @property
    def outside(self) -> str:
        """Out-of-range policy: "raise" or "clamp"."""
        return self._outside

    @property
    def altitude_range(self) -> tuple[float, float]:
        """``(lowest, highest)`` geometric altitude the model covers, m."""
        return self._lo, self._hi

    def properties(self, altitude: Any) -> AtmosphereProperties:
        """Properties at a geometric ``altitude`` (m): a float, or an array of them.

        Raises :class:`~rigidmotion.errors.TableError` outside :attr:`altitude_range`
        under ``outside="raise"``, and NonFiniteError for NaN or infinite altitudes.
        """
        kind = type(altitude)
        if kind is float or kind is int or kind is np.float64:
            h = float(altitude)
            if not (self._lo <= h <= self._hi):
                h = self._outside_scalar(h)
            return AtmosphereProperties(*self._scalar(h))
        return AtmosphereProperties(*self._array(self._checked_array(altitude)))

    __call__ = properties

    def _outside_scalar(self, h: float) -> float:
        if not _isfinite(h):
            raise NonFiniteError(f"altitude must be finite, got {h!r}")
        if self._outside == "raise":
            raise TableError(
                f"altitude {h!r} m is outside the range [{self._lo!r}, {self._hi!r}] m of "
                f"{type(self).__name__} (outside='raise'; pass outside='clamp' to hold the end values)"
            )
        return min(max(h, self._lo), self._hi)

    def _checked_array(self, altitude: Any) -> np.ndarray:
        try:
            h = np.array(altitude, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise InvalidTypeError(
                f"altitude must be a number or an array of numbers, got {altitude!r}"
            ) from exc
        if not np.all(np.isfinite(h)):
            raise NonFiniteError(f"altitude must be finite, got {h[~np.isfinite(h)].ravel()[0]!r}")
        out = (h < self._lo) | (h > self._hi)
        if np.any(out):
            if self._outside == "raise":
                self._outside_scalar(float(h[out].ravel()[0]))
            h = np.clip(h, self._lo, self._hi)
        return h

    def temperature(self, altitude: Any) -> Any:
        """Kinetic temperature, K."""
        return self.properties(altitude)[0]

    def pressure(self, altitude: Any) -> Any:
        """Static pressure, Pa."""
        return self.properties(altitude)[1]

    def density(self, altitude: Any) -> Any:
        """Density, kg/m^3."""
        return self.properties(altitude)[2]

    def speed_of_sound(self, altitude: Any) -> Any:
        """Speed of sound, m/s."""
        return self.properties(altitude)[3]

    def dynamic_viscosity(self, altitude: Any) -> Any:
        """Dynamic viscosity, Pa s."""
        return self.properties(altitude)[4]

    @abstractmethod
    def _scalar(self, h: float) -> tuple[float, float, float, float, float]:
        """(T, p, rho, a, mu) at an in-range float altitude."""

    @abstractmethod
    def _array(self, h: np.ndarray) -> tuple[np.ndarray, ...]:
        """(T, p, rho, a, mu) arrays at in-range altitudes."""


class ConstantAtmosphere(Atmosphere):
    """The same air at every altitude.

    Parameters
    ----------
    temperature : float
        K (default: 288.15, USSA76 sea level).
    pressure : float
        Pa (default: 101325).
    density, speed_of_sound, dynamic_viscosity : float, optional
        Given values override the ones derived from the gas laws:
        ``p / (R T)``, ``sqrt(gamma R T)`` and Sutherland's law.
    gas_constant, gamma : float
        The gas (default: dry air as in USSA76).

    Examples
    --------
    >>> air = ConstantAtmosphere()
    >>> round(air.density(1000.0), 4), round(air.speed_of_sound(0.0), 3)
    (1.225, 340.294)
    """

    __slots__ = ("_values",)

    def __init__(
        self,
        temperature: float = 288.15,
        pressure: float = 101325.0,
        density: float | None = None,
        speed_of_sound: float | None = None,
        dynamic_viscosity: float | None = None,
        gas_constant: float = AIR_GAS_CONSTANT,
        gamma: float = AIR_GAMMA,
    ) -> None:
        super().__init__(gas_constant, gamma, (-math.inf, math.inf), "clamp")
        t = positive_float(temperature, "temperature")
        p = positive_float(pressure, "pressure")
        r, g = self._gas_constant, self._gamma
        rho = p / (r * t) if density is None else positive_float(density, "density")
        a = (
            _speed_of_sound(t, r, g)
            if speed_of_sound is None
            else positive_float(speed_of_sound, "speed_of_sound")
        )
        mu = (
            sutherland_viscosity(t)
            if dynamic_viscosity is None
            else positive_float(dynamic_viscosity, "dynamic_viscosity")
        )
        self._values = (t, p, rho, a, mu)

    def __repr__(self) -> str:
        t, p, rho, a, mu = self._values
        return (
            f"ConstantAtmosphere(temperature={t!r}, pressure={p!r}, density={rho!r}, "
            f"speed_of_sound={a!r}, dynamic_viscosity={mu!r}, gas_constant={self._gas_constant!r}, "
            f"gamma={self._gamma!r})"
        )

    def _scalar(self, h: float) -> tuple[float, float, float, float, float]:
        return self._values

    def _array(self, h: np.ndarray) -> tuple[np.ndarray, ...]:
        return tuple(np.full(h.shape, v) for v in self._values)


_COLUMNS = ("altitude", "temperature", "pressure", "density", "speed_of_sound", "dynamic_viscosity")


class TableAtmosphere(Atmosphere):
    """An atmosphere interpolated from an altitude profile.

    Parameters
    ----------
    altitude : array_like, shape (n,)
        Strictly increasing geometric altitudes, m.
    temperature, pressure : array_like, shape (n,)
        K and Pa, all positive.
    density, speed_of_sound, dynamic_viscosity : array_like, shape (n,), optional
        Tabulated values; when absent they are derived at each altitude from the
        interpolated T and p: ``p / (R T)``, ``sqrt(gamma R T)``, Sutherland's law.
    gas_constant, gamma : float
        The gas (default: dry air as in USSA76).
    outside : {"raise", "clamp"}
        Below the first or above the last altitude.

    Notes
    -----
    Temperature, speed of sound and viscosity are interpolated linearly in altitude;
    pressure and density log-linearly (exponentially), which is exact in an
    isothermal layer and far closer than linear interpolation between widely spaced
    levels.

    Examples
    --------
    >>> air = TableAtmosphere([0.0, 1000.0], [288.15, 281.65], [101325.0, 89874.6])
    >>> round(air.temperature(500.0), 3)
    284.9
    """

    __slots__ = ("_column_lists", "_columns", "_keys", "_log_columns", "_plain")

    def __init__(
        self,
        altitude: Any,
        temperature: Any,
        pressure: Any,
        density: Any = None,
        speed_of_sound: Any = None,
        dynamic_viscosity: Any = None,
        gas_constant: float = AIR_GAS_CONSTANT,
        gamma: float = AIR_GAMMA,
        outside: str = "raise",
    ) -> None:
        given = {"temperature": temperature, "pressure": pressure, "density": density}
        given |= {"speed_of_sound": speed_of_sound, "dynamic_viscosity": dynamic_viscosity}
        keys = LinearTable(_sorted_keys(altitude, "altitude"), np.zeros(np.shape(altitude)), "raise")
        lo, hi = keys.bounds
        super().__init__(gas_constant, gamma, (lo, hi), outside)
        self._keys = keys
        columns: dict[str, np.ndarray] = {}
        for name, value in given.items():
            if value is None:
                continue
            try:
                column = np.array(LinearTable(keys.keys, value).values)
            except TableError as exc:
                raise TableError(f"{name}: {exc}") from None
            if column.ndim != 1:
                raise TableError(f"{name} must be one value per altitude, got shape {column.shape}")
            if np.any(column <= 0.0):
                raise TableError(f"{name} must be positive, got {float(column[column <= 0.0][0])!r}")
            columns[name] = column
        self._log_columns = {n for n in ("pressure", "density") if n in columns}
        self._columns = {n: (np.log(c) if n in self._log_columns else c) for n, c in columns.items()}
        self._column_lists = {n: c.tolist() for n, c in self._columns.items()}
        self._plain = (keys.keys.tolist(), *(self._column_lists.get(n, []) for n in _COLUMNS[1:]))

    @classmethod
    def from_csv(
        cls, path: str | Path, columns: Mapping[str, str] | None = None, *, contents: bytes | None = None,
        **options: Any,
    ) -> TableAtmosphere:
        """Read a profile from a CSV file with a header row (``#`` lines are comments).

        ``columns`` maps our names (``altitude``, ``temperature``, ``pressure``,
        ``density``, ``speed_of_sound``, ``dynamic_viscosity``) to the file's header
        names where they differ; values must be in SI units. ``contents``: the file's
        bytes, already read (``path`` then names it). Other keyword arguments go to the
        constructor.
        """
        names = {name: name for name in _COLUMNS} | dict(columns or {})
        unknown = set(names) - set(_COLUMNS)
        if unknown:
            raise UnknownNameError(f"unknown column(s) {sorted(unknown)}; known: {list(_COLUMNS)}")
        table = read_numeric_csv(path, header=True, contents=contents)  # the rules of rigidmotion._csv
        header, rows = list(table.header or ()), table.rows
        data: dict[str, list[float]] = {}
        for ours, theirs in names.items():
            if theirs not in header:
                if ours in _COLUMNS[:3]:
                    raise TableError(f"{path}: missing required column {theirs!r}; header is {header}")
                continue
            j = header.index(theirs)
            try:
                data[ours] = [float(row[j]) for row in rows]
            except (ValueError, IndexError) as exc:
                raise TableError(f"{path}: column {theirs!r} has a missing or non-numeric entry") from exc
        return cls(**data, **options)

    def _scalar(self, h: float) -> tuple[float, float, float, float, float]:
        return table_atmosphere_properties(*self._plain, self._gas_constant, self._gamma, h)

    @property
    def columns(self) -> tuple[list[float], ...]:
        """``(keys, T, log p, log rho, a, mu)`` as lists (empty: derived), for compiled twins."""
        return tuple(list(c) for c in self._plain)

    def _array(self, h: np.ndarray) -> tuple[np.ndarray, ...]:
        keys = self._keys.keys
        values = {}
        for name, column in self._columns.items():
            v = np.interp(h, keys, column)
            values[name] = np.exp(v) if name in self._log_columns else v
        return self._complete(values)

    def _complete(self, values: dict[str, Any]) -> tuple[Any, ...]:
        t, p = values["temperature"], values["pressure"]
        r, g = self._gas_constant, self._gamma
        sqrt = _sqrt if type(t) is float else np.sqrt
        if "density" not in values:
            values["density"] = p / (r * t)
        if "speed_of_sound" not in values:
            values["speed_of_sound"] = sqrt(g * r * t)
        if "dynamic_viscosity" not in values:
            values["dynamic_viscosity"] = sutherland_viscosity(t)
        return tuple(values[name] for name in _COLUMNS[1:])

    def __repr__(self) -> str:
        lo, hi = self.altitude_range
        levels = f"{len(self._keys)} levels from {lo!r} to {hi!r} m"
        return f"TableAtmosphere(<{levels}>, outside={self._outside!r})"
