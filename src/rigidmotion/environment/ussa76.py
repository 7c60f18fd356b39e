"""The U.S. Standard Atmosphere 1976, from -5 km to 86 km geometric altitude.

Implemented from the model's definition in: NOAA, NASA and USAF, *U.S. Standard
Atmosphere, 1976*, NOAA-S/T 76-1562, U.S. Government Printing Office, Washington
D.C., October 1976 (part 1, sections 1.2-1.3):

* constants: R* = 8314.32 J/(kmol K), M0 = 28.9644 kg/kmol, g0 = 9.80665 m/s^2,
  r0 = 6 356 766 m, P0 = 101 325 Pa, T0 = 288.15 K, gamma = 1.40, Sutherland
  beta = 1.458e-6 kg/(s m K^0.5) and S = 110.4 K;
* geopotential altitude ``H = r0 z / (r0 + z)`` from geometric altitude ``z`` (eq. 18);
* the molecular-scale temperature ``T_M`` is linear in ``H`` in seven layers with
  base altitudes 0, 11, 20, 32, 47, 51, 71 km' and gradients -6.5, 0, +1.0, +2.8, 0,
  -2.8, -2.0 K/km' (Table 4), up to 84.852 km' (86 km geometric);
* pressure from the hydrostatic equation in each layer (eqs. 33a, 33b), density
  ``rho = P M0 / (R* T_M)`` (eq. 42), speed of sound ``sqrt(gamma R* T_M / M0)``
  (eq. 50);
* kinetic temperature ``T = T_M M / M0``, where ``M / M0`` is 1 below 80 km and
  follows Table 8 (0.5 km steps, linearly interpolated) from 80 to 86 km;
  dynamic viscosity by Sutherland's law of ``T`` (eq. 51).

Outside [-5000, 86000] m the policy chosen at construction applies ("raise" or
"clamp"). The model tables cite geometric altitude, as does this module.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from typing import Any

import numpy as np

from .atmosphere import (
    AIR_GAMMA,
    SUTHERLAND_BETA,
    SUTHERLAND_S,
    Atmosphere,
    sutherland_law,
)

__all__ = ["StandardAtmosphere1976", "geometric_altitude", "geopotential_altitude", "ussa76_properties"]

R_STAR = 8314.32  # J/(kmol K), USSA76 1.2
M0 = 28.9644  # kg/kmol, sea-level mean molecular weight
G0 = 9.80665  # m/s^2
R0 = 6356766.0  # m, effective Earth radius for the geopotential conversion
P0 = 101325.0  # Pa
T0 = 288.15  # K
_R_AIR = R_STAR / M0
_GMR = G0 * M0 / R_STAR  # hydrostatic constant g0 M0 / R*, K/m

# Table 4: layer base geopotential altitudes (m') and temperature gradients (K/m').
_H_BASE = (0.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0)
_H_TOP = 84852.0
_LAPSE = (-0.0065, 0.0, 0.001, 0.0028, 0.0, -0.0028, -0.002)

# Table 8: M/M0 from 80 km to 86 km geometric altitude, every 0.5 km.
_RATIO_Z0 = 80000.0
_RATIO_STEP = 500.0
_MOLECULAR_WEIGHT_RATIO = (
    1.000000, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870,
    0.999829, 0.999786, 0.999741, 0.999694, 0.999641, 0.999579,
)  # fmt: skip

_sqrt = math.sqrt
_exp = math.exp


def _layer_bases() -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Base molecular-scale temperatures and pressures of the layers (eqs. 23, 33)."""
    temperatures = [T0]
    pressures = [P0]
    for b in range(len(_H_BASE) - 1):
        dh = _H_BASE[b + 1] - _H_BASE[b]
        tb, pb, lapse = temperatures[b], pressures[b], _LAPSE[b]
        if lapse == 0.0:
            temperatures.append(tb)
            pressures.append(pb * _exp(-_GMR * dh / tb))
        else:
            t_next = tb + lapse * dh
            temperatures.append(t_next)
            pressures.append(pb * (tb / t_next) ** (_GMR / lapse))
    return tuple(temperatures), tuple(pressures)


_T_BASE, _P_BASE = _layer_bases()
_N_LAYERS = len(_H_BASE)


def geopotential_altitude(z: Any) -> Any:
    """Geopotential altitude (m') of a geometric altitude ``z`` (m), USSA76 eq. (18).

    >>> round(geopotential_altitude(11019.0), 1)
    10999.9
    """
    return R0 * z / (R0 + z)


def geometric_altitude(h: Any) -> Any:
    """Geometric altitude (m) of a geopotential altitude ``h`` (m'), the inverse of eq. (18).

    >>> round(geometric_altitude(84852.0))  # the 86 km top of the model
    86000
    """
    return R0 * h / (R0 - h)


def _layer(h: float) -> int:
    """Index of the layer whose base is at or below ``h`` (``bisect_right - 1``; compiled: a loop)."""
    return bisect_right(_H_BASE, h) - 1


def ussa76_properties(z: float) -> tuple[float, float, float, float, float]:
    """``(T, p, rho, a, mu)`` at geometric altitude ``z`` (m) in [-5000, 86000] (plain floats).

    The formula of :class:`StandardAtmosphere1976` (see the module docstring).
    """
    h = R0 * z / (R0 + z)
    b = _layer(h)
    if b < 0:
        b = 0
    lapse, tb, pb = _LAPSE[b], _T_BASE[b], _P_BASE[b]
    dh = h - _H_BASE[b]
    if lapse == 0.0:
        tm = tb
        p = pb * _exp(-_GMR * dh / tb)
    else:
        tm = tb + lapse * dh
        p = pb * (tb / tm) ** (_GMR / lapse)
    rho = p / (_R_AIR * tm)
    a = _sqrt(AIR_GAMMA * _R_AIR * tm)
    t = tm if z <= _RATIO_Z0 else tm * _molecular_weight_ratio(z)
    return t, p, rho, a, sutherland_law(t)


class StandardAtmosphere1976(Atmosphere):
    """U.S. Standard Atmosphere 1976, -5 km to 86 km geometric altitude.

    Parameters
    ----------
    outside : {"raise", "clamp"}
        Below -5000 m or above 86000 m: raise TableError (default) or hold the
        values at the nearest end of the range.

    Examples
    --------
    >>> air = StandardAtmosphere1976()
    >>> p = air.properties(0.0)
    >>> round(p.temperature, 3), round(p.pressure, 1), round(p.density, 4), round(p.speed_of_sound, 3)
    (288.15, 101325.0, 1.225, 340.294)
    >>> round(air.temperature(86000.0), 2)  # kinetic temperature, Table I: 186.87 K
    186.87
    >>> air.density([0.0, 11000.0]).round(4).tolist()
    [1.225, 0.3648]
    """

    __slots__ = ()

    def __init__(self, outside: str = "raise") -> None:
        super().__init__(_R_AIR, AIR_GAMMA, (-5000.0, 86000.0), outside)

    def __repr__(self) -> str:
        return f"StandardAtmosphere1976(outside={self._outside!r})"

    def _scalar(self, z: float) -> tuple[float, float, float, float, float]:
        return ussa76_properties(z)

    def _array(self, z: np.ndarray) -> tuple[np.ndarray, ...]:
        h = R0 * z / (R0 + z)
        b = np.clip(np.searchsorted(_H_BASE, h, side="right") - 1, 0, _N_LAYERS - 1)
        lapse = np.asarray(_LAPSE)[b]
        tb = np.asarray(_T_BASE)[b]
        pb = np.asarray(_P_BASE)[b]
        dh = h - np.asarray(_H_BASE)[b]
        isothermal = lapse == 0.0
        tm = tb + lapse * dh
        safe_lapse = np.where(isothermal, 1.0, lapse)
        with np.errstate(over="ignore", invalid="ignore"):
            p_gradient = pb * (tb / tm) ** (_GMR / safe_lapse)
        p = np.where(isothermal, pb * np.exp(-_GMR * dh / tb), p_gradient)
        rho = p / (_R_AIR * tm)
        a = np.sqrt(AIR_GAMMA * _R_AIR * tm)
        ratio = np.interp(
            z, _RATIO_Z0 + _RATIO_STEP * np.arange(len(_MOLECULAR_WEIGHT_RATIO)), _MOLECULAR_WEIGHT_RATIO
        )
        t = tm * ratio
        mu = SUTHERLAND_BETA * t * np.sqrt(t) / (t + SUTHERLAND_S)
        return t, p, rho, a, mu


def _molecular_weight_ratio(z: float) -> float:
    """M/M0 at geometric altitude ``z`` >= 80 km (Table 8, linear between 0.5 km steps)."""
    position = (z - _RATIO_Z0) / _RATIO_STEP
    i = int(position)
    last = len(_MOLECULAR_WEIGHT_RATIO) - 1
    if i >= last:
        return _MOLECULAR_WEIGHT_RATIO[last]
    f = position - i
    return _MOLECULAR_WEIGHT_RATIO[i] * (1.0 - f) + _MOLECULAR_WEIGHT_RATIO[i + 1] * f
