"""Trajectories in the NASA check-cases' column names and English units, as CSV.

NASA/TM-2015-218675 publishes each simulator's time history as a CSV file whose columns
follow the study's naming convention (``reference/nesc/README.md``); we write ours the
same way, so that they can be overlaid on the published data and compared with the same
code. :data:`STUDY_COLUMNS` lists the columns, in the order of the most complete
published files (``Atmos_0N_sim_06.csv``):

==============================================  ===============================================
``time``                                        s
``eiPosition_ft_X/Y/Z``                         CG position, ECI, ft
``gePosition_ft_X/Y/Z``                         CG position, ECEF, ft
``eiVelocity_ft_s_X/Y/Z``                       inertial velocity, ECI axes, ft/s
``feVelocity_ft_s_X/Y/Z``                       velocity relative to the Earth, local NED axes, ft/s
``altitudeMsl_ft``                              height above the Earth model's surface, ft
``longitude_deg``, ``latitude_deg``             geodetic, deg
``localGravity_ft_s2``                          magnitude of the gravitational acceleration
``eulerAngle_deg_Yaw/Pitch/Roll``               3-2-1 Euler angles relative to local NED, deg
``bodyAngularRateWrtEi_deg_s_Roll/Pitch/Yaw``   inertial body rates p, q, r, deg/s
``altitudeRateWrtMsl_ft_min``                   ``-60 feVelocity_ft_s_Z``
``speedOfSound_ft_s``, ``airDensity_slug_ft3``, ``ambientPressure_lbf_ft2``, ``ambientTemperature_dgR``
``aero_bodyForce_lbf_X/Y/Z``                    aerodynamic force, body axes
``aero_bodyMoment_ftlbf_L/M/N``                 aerodynamic moment about the CG, body axes
``mach``, ``dynamicPressure_lbf_ft2``           with the true airspeed
``trueAirspeed_nmi_h``                          knots (1 nmi = 1852 m)
==============================================  ===============================================

Conversions use the exact factors of :mod:`rigidmotion.earth.constants` (0.3048 m/ft,
14.59390294 kg/slug, 0.45359237 x 9.80665 N/lbf) and 1.8 degrees Rankine per kelvin.
"""

from __future__ import annotations

import csv
import io
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from ..aero import airspeed, dynamic_pressure, mach_number
from ..earth.constants import FT, LBF, SLUG
from ..earth.frames import eci_to_ecef
from ..earth.navigation import euler_angles_ned, velocity_ned
from ..errors import TableError
from ..simulation._files import atomic_write
from .flight import EciFlight

__all__ = ["STUDY_COLUMNS", "read_study_csv", "study_columns", "write_study_csv"]

_XYZ = ("X", "Y", "Z")
STUDY_COLUMNS: tuple[str, ...] = (
    "time",
    *(f"eiPosition_ft_{a}" for a in _XYZ),
    *(f"gePosition_ft_{a}" for a in _XYZ),
    *(f"eiVelocity_ft_s_{a}" for a in _XYZ),
    *(f"feVelocity_ft_s_{a}" for a in _XYZ),
    "altitudeMsl_ft",
    "longitude_deg",
    "latitude_deg",
    "localGravity_ft_s2",
    "eulerAngle_deg_Yaw",
    "eulerAngle_deg_Pitch",
    "eulerAngle_deg_Roll",
    "bodyAngularRateWrtEi_deg_s_Roll",
    "bodyAngularRateWrtEi_deg_s_Pitch",
    "bodyAngularRateWrtEi_deg_s_Yaw",
    "altitudeRateWrtMsl_ft_min",
    "speedOfSound_ft_s",
    "airDensity_slug_ft3",
    "ambientPressure_lbf_ft2",
    "ambientTemperature_dgR",
    *(f"aero_bodyForce_lbf_{a}" for a in _XYZ),
    *(f"aero_bodyMoment_ftlbf_{a}" for a in "LMN"),
    "mach",
    "dynamicPressure_lbf_ft2",
    "trueAirspeed_nmi_h",
)
"""The columns written, in order (those of the study's most complete files)."""

_KNOT = 1852.0 / 3600.0  # m/s per knot (international nautical mile per hour, exact)
_RANKINE_PER_KELVIN = 1.8
_LBF_FT2 = LBF / (FT * FT)  # Pa per lbf/ft^2
_SLUG_FT3 = SLUG / FT**3  # kg/m^3 per slug/ft^3


def _row(flight: EciFlight, t: float, state: Any) -> list[float]:
    """One sample's values, in :data:`STUDY_COLUMNS` order."""
    earth = flight.earth
    r, v, w = state.position, state.velocity, state.angular_velocity
    r_ecef = eci_to_ecef(r, t, earth.rotation_rate)
    latitude, longitude, altitude = earth.geodetic(r_ecef)
    v_ned = velocity_ned(earth, t, r, v)
    roll, pitch, yaw = euler_angles_ned(earth, t, r, state.orientation)
    c = flight.forces.conditions(t, state)
    fms = flight.forces.aerodynamic_loads(t, state)
    return [
        t,
        *(x / FT for x in r),
        *(x / FT for x in r_ecef),
        *(x / FT for x in v),
        *(x / FT for x in v_ned),
        altitude / FT,
        math.degrees(longitude),
        math.degrees(latitude),
        c.gravity.norm() / FT,
        math.degrees(yaw),
        math.degrees(pitch),
        math.degrees(roll),
        *(math.degrees(x) for x in w),
        -60.0 * v_ned[2] / FT,
        c.speed_of_sound / FT,
        c.density / _SLUG_FT3,
        c.pressure / _LBF_FT2,
        c.temperature * _RANKINE_PER_KELVIN,
        *(x / LBF for x in fms.force),
        *(x / (LBF * FT) for x in fms.moment),
        mach_number(state, c),
        dynamic_pressure(state, c) / _LBF_FT2,
        airspeed(state, c) / _KNOT,
    ]


def study_columns(flight: EciFlight, trajectory: Any) -> dict[str, np.ndarray]:
    """The study's columns of an ECI ``trajectory`` flown by ``flight``.

    Returns a dict from the names of :data:`STUDY_COLUMNS` (in that order) to float64
    arrays, one value per sample. At a time that repeats (an event, or an F-16's command
    step: :meth:`F16Flight.run <rigidmotion.verify.aircraft.F16Flight.run>`) the first
    sample is the left limit, its loads those of the flight just before that time
    (:meth:`EciFlight.as_flown_before <rigidmotion.verify.flight.EciFlight.as_flown_before>`:
    the old command's), and the last the right limit (the new command's).
    """
    flight = flight.as_flown(trajectory)  # the controller it flew (a course line placed in flight)
    times = trajectory.t.tolist()
    rows = []
    for i, t in enumerate(times):
        left = i + 1 < len(times) and times[i + 1] == t  # not the last sample at a repeated time
        flown = flight.as_flown_before(t) if left else flight
        rows.append(_row(flown, t, trajectory.state_at(i)))
    table = np.array(rows, dtype=np.float64).reshape(len(rows), len(STUDY_COLUMNS))
    return {name: table[:, j].copy() for j, name in enumerate(STUDY_COLUMNS)}


def write_study_csv(path: str | os.PathLike[str], columns: dict[str, Any]) -> Path:
    """Write ``columns`` (name -> values) as CSV, atomically, full double precision.

    Floats are written with ``repr`` (the shortest text that reads back exactly).
    """
    names = list(columns)
    data = [np.asarray(columns[name], dtype=np.float64) for name in names]
    lengths = {len(d) for d in data}
    if len(lengths) > 1:
        raise TableError(f"the columns must have equal lengths, got {sorted(lengths)}")
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(names)
    for values in zip(*(d.tolist() for d in data), strict=True):
        writer.writerow([repr(v) for v in values])
    return atomic_write(path, buffer.getvalue())


def read_study_csv(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """Read a CSV file with the study's column names (ours, or a published simulator's).

    Returns name -> float64 array, in the file's column order. Raises
    :class:`~rigidmotion.errors.TableError` for a file that is empty, ragged or not numeric.
    """
    text = Path(path).read_text(encoding="utf-8")
    rows = [row for row in csv.reader(io.StringIO(text)) if row]
    if len(rows) < 2:
        raise TableError(f"{os.fspath(path)}: expected a header row and data rows")
    names = [name.strip() for name in rows[0]]
    ragged = [number for number, row in enumerate(rows[1:], start=2) if len(row) != len(names)]
    if ragged:
        raise TableError(f"{os.fspath(path)}: row {ragged[0]} does not have {len(names)} values")
    try:
        table = np.array([[float(v) for v in row] for row in rows[1:]], dtype=np.float64)
    except ValueError as exc:
        raise TableError(f"{os.fspath(path)}: non-numeric data ({exc})") from exc
    return {name: table[:, j].copy() for j, name in enumerate(names)}
