"""The standard compiled force model and its parameter vector.

A compiled model is a jitted function ``model(t, s, p, out)``:

``t``
    time, s;
``s``
    the physical state: 13 values ``r (3), v (3), q (4: w, x, y, z), w_body (3)``
    for 6-DoF, 6 values ``r, v`` for 3-DoF (global frame, SI);
``p``
    the body's float64 parameter vector (read-only by convention);
``out``
    float64 buffer of :data:`~rigidmotion.compiled.engine.MODEL_OUTPUTS` = 24 values
    to fill: ``out[0:3]`` the force (body axes for 6-DoF, global for 3-DoF),
    ``out[3:6]`` the moment about the CG (body axes), ``out[6:9]`` a global
    acceleration added to ``F/m`` (gravity), ``out[9]`` the mass, ``out[10:16]`` the
    tensor about the CG and ``out[16:22]`` its rate (6 unique entries
    ``xx, xy, xz, yy, yz, zz``), ``out[22]`` a fault code (0: none; nonzero stops the
    run with ``Status.MODEL_FAULT``, and the Python wrapper raises naming the code
    and ``t``; 1 means "outside an atmosphere or wind table whose policy is raise"),
    ``out[23]`` reserved. ``out`` is reused between calls: write every entry you use.

Probes are a jitted ``probes(t, s, p, values)`` filling ``values[0:n_probes]``
(evaluated at recorded samples and events only); :func:`no_probes` is the default.

:func:`standard_model` composes the blocks of :mod:`rigidmotion.compiled.blocks`
(gravity, atmosphere, drag, damping, thrust with mass depletion, wind), each
switched by its entry of ``p``; :class:`StandardModel` builds ``p``. Each switch reads
its kind on a line marked ``# @kind``: a batch runs a copy of this module with the
kinds its bodies share fixed (:mod:`rigidmotion.compiled.kinds`), which compiles and
runs only the blocks used.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validation import finite_array, positive_float
from ..bodies.kernels import rotate_inverse
from ..errors import InvalidValueError
from ..forcemodels.formulas import drag_force, lookup
from ._jit import njit
from .blocks import (
    atmosphere_table,
    damping_moments,
    drag_table,
    gravity_j2,
    gravity_point_mass,
    thrust_and_mass,
    wind_profile,
)

__all__ = ["StandardModel", "no_probes", "standard_model"]

# Header of the parameter vector (offsets are float-encoded integers).
_MASS, _J, _GKIND, _G = 0, 1, 7, 8  # mass, tensor (6), gravity kind, gravity values (3)
_AKIND, _RHO, _SOUND = 11, 12, 13  # atmosphere kind (0 constant, 1 table), constants
_DKIND, _AREA, _CD = 14, 15, 16  # drag kind (0 none, 1 constant, 2 Mach table), S, Cd
_LENGTH, _CLP, _CMQ, _CNR = 17, 18, 19, 20  # damping
_WKIND, _WIND = 21, 22  # wind kind (0 none, 1 constant, 2 profile), constant wind (3)
_IGNITION, _PROPELLANT = 25, 26  # thrust: ignition time, propellant mass (thrust table below)
_T_ATM, _T_CD, _T_THRUST, _T_WIND = 27, 29, 31, 33  # (offset, length) of each table
_HEADER = 35


@njit
def _table(p: Any, slot: int, column: int) -> Any:
    start = int(p[slot])
    n = int(p[slot + 1])
    return p[start + column * n : start + (column + 1) * n]


# The table look-ups live in their own functions, called only when a table is used:
# a jitted function that passes an array to another one pays an atomic reference
# count increment and decrement per call (~20 ns), so the constant cases are
# written inline in standard_model.
@njit
def _air_table(p: Any, z: float) -> tuple[float, float]:
    keys = _table(p, _T_ATM, 0)
    return lookup(keys, _table(p, _T_ATM, 1), z), lookup(keys, _table(p, _T_ATM, 2), z)


@njit
def _wind_table(p: Any, z: float) -> tuple[float, float, float]:
    return wind_profile(_table(p, _T_WIND, 0), _table(p, _T_WIND, 1), _table(p, _T_WIND, 2), z)


@njit
def _drag_table(
    p: Any, rho: float, sound: float, ux: float, uy: float, uz: float
) -> tuple[float, float, float]:
    return drag_table(rho, sound, ux, uy, uz, p[_AREA], _table(p, _T_CD, 0), _table(p, _T_CD, 1))


@njit
def _thrust_table(p: Any, t: float) -> tuple[float, float]:
    return thrust_and_mass(_table(p, _T_THRUST, 0), _table(p, _T_THRUST, 1), _table(p, _T_THRUST, 2),
                           t - p[_IGNITION], p[_MASS], p[_PROPELLANT])  # fmt: skip


@njit
def no_probes(t: float, s: Any, p: Any, values: Any) -> None:
    """The default probes: none."""


@njit
def standard_model(t: float, s: Any, p: Any, out: Any) -> None:
    """The composed model (6-DoF when ``s`` has 13 values, else 3-DoF); see the module docstring.

    6-DoF: drag along the body-axis air velocity, thrust along body +z (the
    rocket axis of the scenarios and of MAPLEAF: the nose points along body +z),
    damping moments about the body axes. 3-DoF: drag along the air velocity, thrust
    along the velocity.
    """
    # The kinds of the blocks: each line marked "@kind" is replaced by its value in a model
    # specialised to one set of kinds (rigidmotion.compiled.kinds), whose tests below numba then
    # resolves before typing, so that only the blocks used are compiled and run.
    six = s.shape[0] == 13  # @kind
    akind = p[_AKIND]  # @kind
    gkind = p[_GKIND]  # @kind
    wkind = p[_WKIND]  # @kind
    dkind = p[_DKIND]  # @kind
    thrusting = p[_T_THRUST + 1] != 0.0  # @kind
    z = s[2]
    if akind == 0.0:
        rho, sound = p[_RHO], p[_SOUND]
    else:
        rho, sound = _air_table(p, z)
    if gkind == 1.0:
        gx, gy, gz = p[_G], p[_G + 1], p[_G + 2]
    elif gkind == 2.0:
        gx, gy, gz = gravity_point_mass(p[_G], s[0], s[1], z)
    elif gkind == 3.0:
        gx, gy, gz = gravity_j2(p[_G], p[_G + 1], p[_G + 2], s[0], s[1], z)
    else:
        gx, gy, gz = 0.0, 0.0, 0.0
    if wkind == 0.0:
        wx, wy, wz = 0.0, 0.0, 0.0
    elif wkind == 1.0:
        wx, wy, wz = p[_WIND], p[_WIND + 1], p[_WIND + 2]
    else:
        wx, wy, wz = _wind_table(p, z)
    ux, uy, uz = wx - s[3], wy - s[4], wz - s[5]  # air relative to the body, global
    if thrusting:
        thrust, mass = _thrust_table(p, t)
    else:
        thrust, mass = 0.0, p[_MASS]
    cd_area = p[_CD] * p[_AREA]
    if six:
        bx, by, bz = rotate_inverse(s[6], s[7], s[8], s[9], ux, uy, uz)
        if dkind == 1.0:
            fx, fy, fz = drag_force(rho, bx, by, bz, cd_area)
        elif dkind == 2.0:
            fx, fy, fz = _drag_table(p, rho, sound, bx, by, bz)
        else:
            fx, fy, fz = 0.0, 0.0, 0.0
        speed = np.sqrt(bx * bx + by * by + bz * bz)
        mx, my, mz = damping_moments(rho, speed, p[_AREA], p[_LENGTH], p[_CLP], p[_CMQ], p[_CNR],
                                     s[10], s[11], s[12])  # fmt: skip
        fz += thrust
    else:
        if dkind == 1.0:
            fx, fy, fz = drag_force(rho, ux, uy, uz, cd_area)
        elif dkind == 2.0:
            fx, fy, fz = _drag_table(p, rho, sound, ux, uy, uz)
        else:
            fx, fy, fz = 0.0, 0.0, 0.0
        mx = my = mz = 0.0
        if thrust != 0.0:  # the speed (a square root) only when it is used
            v = np.sqrt(s[3] * s[3] + s[4] * s[4] + s[5] * s[5])
            if v > 0.0:
                fx += thrust * s[3] / v
                fy += thrust * s[4] / v
                fz += thrust * s[5] / v
    out[0], out[1], out[2] = fx, fy, fz
    out[3], out[4], out[5] = mx, my, mz
    out[6], out[7], out[8] = gx, gy, gz
    out[9] = mass
    for i in range(6):
        out[10 + i] = p[_J + i]
        out[16 + i] = 0.0
    out[22] = 0.0  # tables are held at their ends: no fault


_GRAVITY_KINDS = {"none": 0.0, "uniform": 1.0, "point_mass": 2.0, "j2": 3.0}


@dataclass
class StandardModel:
    """Parameters of :func:`standard_model`; :meth:`vector` packs them into ``p``.

    Parameters
    ----------
    mass : float
        Mass at ignition (or constant mass), kg.
    inertia : sequence of 6 floats
        Tensor about the CG ``xx, xy, xz, yy, yz, zz``, kg m^2 (constant).
    gravity : str
        ``"none"``, ``"uniform"`` (``gravity_values`` = g vector), ``"point_mass"``
        (``(mu, 0, 0)``) or ``"j2"`` (``(mu, radius, j2)``).
    atmosphere : str
        ``"constant"`` (``density``, ``speed_of_sound``) or ``"ussa76"`` (table of
        :func:`~rigidmotion.compiled.blocks.atmosphere_table`).
    cd : float or (mach, cd) pair of sequences or None
        Drag coefficient (constant or Mach table); None: no drag.
    area, length : float
        Reference area (m^2) and length (m).
    damping : (Clp, Cmq, Cnr)
        Damping derivatives per radian of ``w l / 2V`` (6-DoF).
    wind : None, 3 floats, or (altitudes, east, north)
        Constant wind or a profile, m/s.
    thrust : None or (times, thrusts)
        Thrust curve after ``ignition`` (s), N; the mass drops by ``propellant``
        (kg) in proportion to the impulse.

    Examples
    --------
    >>> p = StandardModel(mass=2.0, cd=0.5, area=0.01).vector()
    >>> float(p[0]), p.dtype.name
    (2.0, 'float64')
    """

    mass: float
    inertia: tuple[float, ...] = (1.0, 0.0, 0.0, 1.0, 0.0, 1.0)
    gravity: str = "uniform"
    gravity_values: tuple[float, float, float] = (0.0, 0.0, -9.80665)
    atmosphere: str = "constant"
    density: float = 1.225
    speed_of_sound: float = 340.294
    cd: Any = None
    area: float = 0.0
    length: float = 0.0
    damping: tuple[float, float, float] = (0.0, 0.0, 0.0)
    wind: Any = None
    thrust: Any = None
    ignition: float = 0.0
    propellant: float = 0.0
    _tables: list[np.ndarray] = field(default_factory=list, init=False, repr=False)

    def vector(self) -> np.ndarray:
        """The parameter vector ``p`` (header then tables)."""
        p = np.zeros(_HEADER)
        p[_MASS] = positive_float(self.mass, "mass")
        p[_J : _J + 6] = finite_array(self.inertia, "inertia", shape=(6,))
        if self.gravity not in _GRAVITY_KINDS:
            raise InvalidValueError(f"gravity must be one of {sorted(_GRAVITY_KINDS)}, got {self.gravity!r}")
        p[_GKIND] = _GRAVITY_KINDS[self.gravity]
        p[_G : _G + 3] = self.gravity_values
        p[_RHO], p[_SOUND] = self.density, self.speed_of_sound
        p[_AREA], p[_LENGTH] = self.area, self.length
        p[_CLP : _CLP + 3] = self.damping
        p[_IGNITION], p[_PROPELLANT] = self.ignition, self.propellant
        tables: list[np.ndarray] = []
        if self.atmosphere == "ussa76":
            p[_AKIND] = 1.0
            _add(p, tables, _T_ATM, atmosphere_table())
        elif self.atmosphere != "constant":
            raise InvalidValueError(f"atmosphere must be 'constant' or 'ussa76', got {self.atmosphere!r}")
        if self.cd is not None:
            if np.ndim(self.cd) == 0:
                p[_DKIND], p[_CD] = 1.0, self.cd
            else:
                p[_DKIND] = 2.0
                _add(p, tables, _T_CD, self.cd)
        if self.wind is not None:
            if np.ndim(self.wind[0]) == 0:
                p[_WKIND] = 1.0
                p[_WIND : _WIND + 3] = self.wind
            else:
                p[_WKIND] = 2.0
                _add(p, tables, _T_WIND, self.wind)
        if self.thrust is not None:
            times, thrusts = (np.asarray(c, dtype=np.float64) for c in self.thrust)
            cumulative = np.concatenate(
                ([0.0], np.cumsum(0.5 * np.diff(times) * (thrusts[1:] + thrusts[:-1])))
            )
            _add(p, tables, _T_THRUST, (times, thrusts, cumulative))
        return np.concatenate([p, *tables])


def _add(p: np.ndarray, tables: list[np.ndarray], slot: int, columns: Any) -> None:
    columns = [np.asarray(c, dtype=np.float64) for c in columns]
    n = columns[0].size
    if n < 2 or any(c.shape != (n,) for c in columns) or np.any(np.diff(columns[0]) <= 0.0):
        raise InvalidValueError(
            f"a table needs >= 2 strictly increasing keys and equal-length columns, got {n}"
        )
    p[slot] = _HEADER + sum(t.size for t in tables)
    p[slot + 1] = n
    tables.append(np.concatenate(columns))
