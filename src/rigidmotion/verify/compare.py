"""Comparing a trajectory with the published simulators of a check-case.

The reference (:func:`rigidmotion.earth.load_nesc_reference`, cases 1-11 and 13.1-13.4)
gives, every 1 s and for each quantity, the median of every published simulator of the
case and their spread (max - min). A quantity **passes** at a time when

    |ours - median| <= allowed = spread + floor + relative floor x |median|

and a case passes when every compared quantity passes at every tabulated time. The
compared quantities are all the study columns the table and our trajectory share
(:data:`COMPARED_QUANTITIES`: positions, velocities, altitude, latitude, longitude,
gravity, inertial body rates, the altitude rate, the atmosphere, the aerodynamic force
and moment, Mach, dynamic pressure and true airspeed), and the attitude. The margin of a
comparison is ``|ours - median| / allowed``: at most 1 to pass.

In the autopilot cases 13.1-13.4 the spread is that of the table's *time tube* (rows
``timeTube_<quantity>``, :data:`TIME_TUBE_PREFIX`): the published simulators differ in when a
command step takes effect, by half of a 0.01-s integration step (``sim_05`` and ``sim_02`` lead
the exact step by about 5 ms), so each simulator's response to the commands (its value minus
its value in case 11, the same flight without them) may move in time by 0.005 s; the tube is the
envelope of the samples and of those moved responses (``scripts/make_nesc_tables.py``,
``docs/verification.md``). Cases without commands have no tube: their band is the spread.

The attitude is compared as a rotation, not through Euler angles: our body-to-NED
quaternion (from our 3-2-1 Euler angles, as the reference tables made the simulators')
against the reference attitude (the normalized component-wise median); the "spread" is
the largest angle between a published simulator's attitude and that reference, so the
test is "our attitude lies in the smallest ball about the reference that holds every
published simulator". Euler angles themselves are tabulated but not judged (they are the
attitude again, and amplify small differences near a pole of the angles).

The ECI and ECEF positions and the ECI velocity are compared as vectors
(:data:`VECTOR_QUANTITIES`): the deviation is the distance ``|ours - median|`` from the
component-wise median vector, and the "spread" is the diameter of the published
simulators' vectors (the largest distance between two of them; the table's
``*DistanceToFarthest_*`` rows). For a scalar that is exactly max - min, so the rule is the
scalar rule, but it no longer depends on the axes the vector happens to be printed in:
judged per component, a simulator pair that agrees along one ECI axis by chance (case 11:
``sim_04`` and ``sim_05``, the only two that print ECI columns, are 4e-4 ft apart along z at
155 s and 3.3 ft apart in all) leaves no room along that axis, for a position that
rotates with the Earth through every axis of the inertial frame. NED velocities, body-axis
loads and rates keep their per-component rules: their axes have a physical meaning (down,
roll ...). The floor of a vector's distance is that of its components (a print resolution
of r in each gives at most sqrt(3) r in the distance, below the floors given).

Floors (:data:`FLOORS`) add the resolution of the published values to their spread,
which matters where the spread is zero or set by print precision
(latitude stays 0, within 1e-17 deg, in cases 1-8; the north velocity is 0 by symmetry; the
dragless cases have no aerodynamic force; ``sim_02`` prints ten significant digits,
``sim_01`` and ``sim_04`` twelve). Each floor is the resolution of ten significant
digits at the quantity's largest magnitude in the check-cases, or of twelve digits for
the positions (which only ``sim_01``, ``03``, ``04``, ``05`` and ``06`` print):

=====================  ====================  ==============================================
quantity               floor                 reasoning
=====================  ====================  ==============================================
ECI/ECEF position      1e-4 ft               twelve digits of 2.1e7 ft is 2e-5 ft
altitude               1e-5 ft               ten digits of 30,000 ft is 3e-6 ft
velocities             1e-7 ft/s             ten digits of ~1500 ft/s is 1.5e-7 ft/s
lat/lon                1e-9 deg              0.11 mm on the Earth's surface
gravity                1e-8 ft/s^2           ten digits of 32.2 ft/s^2 is 3e-9 ft/s^2
body rates             1e-8 deg/s            ten digits of 30 deg/s is 3e-9 deg/s
altitude rate          1e-5 ft/min           60 x the velocity floor
speed of sound         1e-7 ft/s             ten digits of 1117 ft/s
density                1e-12 slug/ft^3       ten digits of 2.4e-3 slug/ft^3 is 2.4e-13
pressure               1e-6 lbf/ft^2         ten digits of 2116 lbf/ft^2 is 2e-7
temperature            1e-7 degR             ten digits of 519 degR is 5e-8
aerodynamic force      1e-5 lbf              sim_02 prints the F-16's Fz as -20423.73475
aerodynamic moment     1e-5 ft lbf           sim_02 prints the F-16's M as 23119.66776
Mach                   1e-10                 ten digits of 0.9
dynamic pressure       1e-7 lbf/ft^2         ten digits of 680 lbf/ft^2
true airspeed          1e-7 kt               ten digits of 570 kt
attitude               1e-6 deg              quaternions from Euler angles printed to ~10 digits
=====================  ====================  ==============================================

The floor is added to the spread, not compared with it, because our deviation is taken
from a median of printed values and the spread between printed values: both carry the
print resolution. (The northward cannonball, case 10, needs it: its Euler angles split
the simulators into those whose local vertical follows the geodetic latitude, ``sim_04``
and ``sim_05``, and those that follow the geocentric one, 0.7% slower in pitch; the
median lies with the second group and we sit with the first, 3e-9 deg beyond ``sim_04``
at 10 s, that is on the boundary of the published ball.)

**A command step's sample is two-valued.** The loads, and every output computed from the
controls, jump at a command step (the state, an integral, does not): at such a time our
trajectory has two rows, the left limit (the old command's loads) and the right limit (the new
one's; :meth:`F16Flight.run <rigidmotion.verify.aircraft.F16Flight.run>`), and a reference
sample there is compared with the **nearer** of the two (:func:`values_at`), because the
published simulators print either side, and not the same side in every case (their
``aero_bodyForce_lbf_Y``, ``aero_bodyMoment_ftlbf_L`` and ``_N`` at the step):

* 13.1 and 13.2 (step at 5.0 s, Z force and pitching moment): ``sim_04`` and ``sim_05`` print
  the new command's loads at 5.0 s (right limit), ``sim_02`` the old ones (left limit);
* 13.3 (15.0 s): ``sim_04`` and ``sim_05`` the right limit, ``sim_02`` the left;
* 13.4 (20.0 s): ``sim_02`` and ``sim_05`` the left limit (the old command's trim loads);
  ``sim_04`` neither (L = -46,256 ft lbf, of the opposite sign to its 20.1-s value).

Everywhere else (one row per time, the usual case) nothing changes: the rule chooses between
our two values of one instant, never between instants, and the reference tables hold the
published samples as printed (``scripts/make_nesc_tables.py``).

Relative floors (:data:`RELATIVE_FLOORS`) cover the one model constant the simulators do
not share: the gas constant of air. At t = 0 of case 1 all six see the same temperature,
and their ``speedOfSound^2 / (1.4 T)`` ranges from 287.05242 to 287.05516 J/(kg K), 9.5e-6
relative (we, and ``sim_03``, use USSA76's R*/M0 = 287.05307). So density and dynamic
pressure (proportional to 1/R at a given pressure) get a relative floor of 9.5e-6, the
speed of sound and Mach (sqrt R) 4.8e-6, in every case: in cases 4-5 only ``sim_04``,
``05`` and ``06`` ran, whose gas constants span 1.4e-6 relative, all below the standard's.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import finite_float
from ..earth.nesc_reference import NescReferenceTable, ReferenceValue, load_nesc_reference
from ..errors import InvalidValueError, TableError
from ..quaternion import Quaternion

__all__ = [
    "ATTITUDE",
    "COMPARED_QUANTITIES",
    "FLOORS",
    "GAS_CONSTANT_SPREAD",
    "RELATIVE_FLOORS",
    "TIME_TUBE_PREFIX",
    "VECTOR_QUANTITIES",
    "CaseComparison",
    "Deviation",
    "QuantityComparison",
    "compare_with_reference",
    "value_at",
    "values_at",
]

ATTITUDE = "attitude"
"""Name of the attitude comparison (quaternion angle from the reference, deg)."""

_XYZ = ("X", "Y", "Z")
# quantity -> (unit, floor); the floors are explained in the module notes.
_QUANTITIES: dict[str, tuple[str, float]] = {
    "altitudeMsl_ft": ("ft", 1e-5),
    **{f"feVelocity_ft_s_{a}": ("ft/s", 1e-7) for a in _XYZ},
    "latitude_deg": ("deg", 1e-9),
    "longitude_deg": ("deg", 1e-9),
    **{f"bodyAngularRateWrtEi_deg_s_{a}": ("deg/s", 1e-8) for a in ("Roll", "Pitch", "Yaw")},
    ATTITUDE: ("deg", 1e-6),
    "eiPosition_ft": ("ft", 1e-4),
    "gePosition_ft": ("ft", 1e-4),
    "eiVelocity_ft_s": ("ft/s", 1e-7),
    "localGravity_ft_s2": ("ft/s^2", 1e-8),
    "altitudeRateWrtMsl_ft_min": ("ft/min", 1e-5),
    "speedOfSound_ft_s": ("ft/s", 1e-7),
    "airDensity_slug_ft3": ("slug/ft^3", 1e-12),
    "ambientPressure_lbf_ft2": ("lbf/ft^2", 1e-6),
    "ambientTemperature_dgR": ("degR", 1e-7),
    **{f"aero_bodyForce_lbf_{a}": ("lbf", 1e-5) for a in _XYZ},
    **{f"aero_bodyMoment_ftlbf_{a}": ("ft lbf", 1e-5) for a in "LMN"},
    "mach": ("-", 1e-10),
    "dynamicPressure_lbf_ft2": ("lbf/ft^2", 1e-7),
    "trueAirspeed_nmi_h": ("kt", 1e-7),
}
COMPARED_QUANTITIES: tuple[str, ...] = tuple(_QUANTITIES)
"""Every quantity a comparison may judge, in report order (the study's column names, and
``attitude``); a case judges those its reference table holds."""
FLOORS: dict[str, float] = {name: floor for name, (_, floor) in _QUANTITIES.items()}
"""Absolute floor added to the allowed deviation, per quantity (study units)."""
GAS_CONSTANT_SPREAD = 9.5e-6
"""Relative range of the published simulators' gas constants of air (module notes)."""
RELATIVE_FLOORS: dict[str, float] = {
    "airDensity_slug_ft3": GAS_CONSTANT_SPREAD,
    "dynamicPressure_lbf_ft2": GAS_CONSTANT_SPREAD,
    "speedOfSound_ft_s": GAS_CONSTANT_SPREAD / 2.0,
    "mach": GAS_CONSTANT_SPREAD / 2.0,
}
"""Floor added to the allowed deviation in proportion to ``|median|``, per quantity."""
TIME_TUBE_PREFIX = "timeTube_"
"""Prefix of a table's time-tube rows (``timeTube_mach`` ...): the band used instead of the spread."""
_QUATERNION = "attitudeQuaternionWrtNed_W"
VECTOR_QUANTITIES: dict[str, tuple[str, str, str]] = {
    name: tuple(f"{name}_{a}" for a in _XYZ) for name in ("eiPosition_ft", "gePosition_ft", "eiVelocity_ft_s")
}  # type: ignore[misc]
"""The vectors judged as vectors: name -> their three component columns (module notes)."""
_DIAMETER = {
    "eiPosition_ft": "eiPositionDistanceToFarthest_ft",
    "gePosition_ft": "gePositionDistanceToFarthest_ft",
    "eiVelocity_ft_s": "eiVelocityDistanceToFarthest_ft_s",
}
_EULER = ("eulerAngle_deg_Roll", "eulerAngle_deg_Pitch", "eulerAngle_deg_Yaw")
# A sample is "at" a compared time when within 1e-6 s of it (output times are exact
# decimals; published files print times such as 9.999999999999897).
_TIME_TOLERANCE = 1e-6


@dataclass(frozen=True)
class Deviation:
    """One quantity at one time: ours against the published simulators."""

    time: float
    ours: float
    median: float
    deviation: float
    """``|ours - median|`` (for the attitude: our angle from the reference attitude)."""
    spread: float
    """max - min of the simulators (attitude: their largest angle from the reference)."""
    allowed: float
    """``spread + floor + relative floor x |median|``."""

    @property
    def passed(self) -> bool:
        """Whether ``deviation <= allowed``."""
        return self.deviation <= self.allowed

    @property
    def margin(self) -> float:
        """``deviation / allowed``: at most 1 to pass."""
        return self.deviation / self.allowed


@dataclass(frozen=True)
class QuantityComparison:
    """One quantity at every compared time."""

    quantity: str
    unit: str
    floor: float
    points: tuple[Deviation, ...]

    @property
    def passed(self) -> bool:
        """Whether the quantity passes at every time."""
        return all(point.passed for point in self.points)

    @property
    def worst(self) -> Deviation:
        """The time with the largest ratio of deviation to allowed deviation."""
        return max(self.points, key=lambda p: p.margin)


@dataclass(frozen=True)
class CaseComparison:
    """All compared quantities of one check-case."""

    case: str
    """The case label (``"1"`` ... ``"11"``, ``"13.1"`` ...)."""
    simulators: tuple[str, ...]
    """Every published simulator in the reference."""
    quantities: tuple[QuantityComparison, ...]
    missing: tuple[str, ...] = ()
    """Quantities of the reference that the trajectory lacks (not compared)."""

    @property
    def worst(self) -> tuple[str, Deviation] | None:
        """The quantity and point with the largest margin (None when nothing was compared)."""
        points = [(q.quantity, q.worst) for q in self.quantities if q.points]
        return max(points, key=lambda item: item[1].margin) if points else None

    @property
    def times(self) -> tuple[float, ...]:
        """The compared times, s."""
        return tuple(p.time for p in self.quantities[0].points) if self.quantities else ()

    @property
    def passed(self) -> bool:
        """Whether every quantity passes (False when nothing was compared: no verdict is a pass)."""
        return bool(self.quantities) and all(q.passed for q in self.quantities)

    @property
    def failures(self) -> tuple[str, ...]:
        """Names of the quantities that fail."""
        return tuple(q.quantity for q in self.quantities if not q.passed)


def _rows_at(columns: Mapping[str, Any], name: str, time: float) -> tuple[np.ndarray, np.ndarray]:
    """The values of column ``name`` and the indices of the rows within 1e-6 s of ``time``."""
    t = finite_float(time, "time")
    if name not in columns:
        raise TableError(f"the trajectory has no column {name!r}")
    times = np.asarray(columns["time"], dtype=np.float64)
    hits = np.flatnonzero(np.abs(times - t) <= _TIME_TOLERANCE)
    if hits.size == 0:
        raise InvalidValueError(
            f"the trajectory has no sample at t = {t!r} s (it covers {float(times[0])!r} to "
            f"{float(times[-1])!r} s)"
        )
    return np.asarray(columns[name], dtype=np.float64), hits


def values_at(columns: Mapping[str, Any], name: str, time: float) -> tuple[float, ...]:
    """Every value of column ``name`` at ``time`` (s): one, or at a command step (a time that
    repeats) the left and the right limit, in row order (the module notes).

    >>> values_at({"time": [4.9, 5.0, 5.0, 5.1], "x": [0.0, 0.0, 7.0, 7.0]}, "x", 5.0)
    (0.0, 7.0)
    """
    values, hits = _rows_at(columns, name, time)
    return tuple(float(values[i]) for i in hits)


def value_at(columns: Mapping[str, Any], name: str, time: float) -> float:
    """The value of column ``name`` at the sample within 1e-6 s of ``time`` (s); at a repeated
    time the last (the right limit: right-continuous, as :meth:`Trajectory.at
    <rigidmotion.simulation.Trajectory.at>`).

    >>> value_at({"time": [0.0, 0.1], "x": [1.0, 2.0]}, "x", 0.1)
    2.0
    """
    values, hits = _rows_at(columns, name, time)
    return float(values[hits[-1]])


def _band(reference: NescReferenceTable, name: str, t: float) -> ReferenceValue:
    """The published band of row ``name`` at ``t``: its time tube where the table has one."""
    tube = TIME_TUBE_PREFIX + name
    return reference.value(tube if tube in reference.quantities else name, t)


def _column(columns: Mapping[str, Any], name: str, row: int) -> float:
    return float(np.asarray(columns[name], dtype=np.float64)[row])


def _attitude_point(reference: NescReferenceTable, columns: Mapping[str, Any], t: float,
                    row: int) -> Deviation:  # fmt: skip
    roll, pitch, yaw = (math.radians(_column(columns, name, row)) for name in _EULER)
    ours = Quaternion.from_euler(roll, pitch, yaw)
    angle = math.degrees((reference.attitude(t).conjugate() * ours).angle())
    spread = _band(reference, "attitudeAngleFromReference_deg", t).maximum
    return Deviation(t, angle, 0.0, angle, spread, spread + FLOORS[ATTITUDE])


def _vector_point(reference: NescReferenceTable, columns: Mapping[str, Any], name: str, t: float,
                  row: int) -> Deviation:  # fmt: skip
    components = VECTOR_QUANTITIES[name]
    ours = [_column(columns, c, row) for c in components]
    median = [reference.value(c, t).median for c in components]
    distance = math.dist(ours, median)
    spread = _band(reference, _DIAMETER[name], t).maximum
    return Deviation(t, distance, 0.0, distance, spread, spread + FLOORS[name])


def _row_point(reference: NescReferenceTable, columns: Mapping[str, Any], name: str, t: float,
               row: int) -> Deviation:  # fmt: skip
    if name == ATTITUDE:
        return _attitude_point(reference, columns, t, row)
    if name in VECTOR_QUANTITIES:
        return _vector_point(reference, columns, name, t, row)
    ours = _column(columns, name, row)
    ref = _band(reference, name, t)
    allowed = ref.spread + FLOORS[name] + RELATIVE_FLOORS.get(name, 0.0) * abs(ref.median)
    return Deviation(t, ours, ref.median, abs(ours - ref.median), ref.spread, allowed)


def _point(reference: NescReferenceTable, columns: Mapping[str, Any], name: str, t: float) -> Deviation:
    """``name`` at ``t``: of our rows at ``t`` (two at a command step), the one nearer the
    reference (module notes)."""
    _, rows = _rows_at(columns, "time", t)
    points = [_row_point(reference, columns, name, t, int(row)) for row in rows]
    return min(points, key=lambda point: point.deviation)


def _available(columns: Mapping[str, Any], name: str) -> bool:
    needed = _EULER if name == ATTITUDE else VECTOR_QUANTITIES.get(name, (name,))
    return all(column in columns for column in needed)


def _tabulated(reference: NescReferenceTable, name: str) -> bool:
    return (_QUATERNION if name == ATTITUDE else _DIAMETER.get(name, name)) in reference.quantities


def compare_with_reference(
    case: int | str | NescReferenceTable,
    columns: Mapping[str, Any],
    times: Iterable[float] | None = None,
    require_all: bool = True,
) -> CaseComparison:
    """Compare a trajectory (study columns) with the published simulators of ``case``.

    Parameters
    ----------
    case : int, str or NescReferenceTable
        A check-case with a shipped reference table (1 ... 11, "13.1" ... "13.4"), or the
        table itself (:func:`~rigidmotion.earth.load_nesc_reference`'s, or one built from other data).
    columns : mapping
        Column name -> values, with ``time`` and the study's names
        (:func:`~rigidmotion.verify.columns.study_columns`, or
        :func:`~rigidmotion.verify.columns.read_study_csv` of any file in that format).
    times : iterable of float, optional
        Compared times, s (tabulated reference times: whole seconds). Default: every
        tabulated time; the trajectory must have a sample at each (two at a command step:
        the nearer one is judged, per quantity; module notes).
    require_all : bool
        Raise :class:`~rigidmotion.errors.TableError` if a quantity of the reference has no
        column in the trajectory (default); False lists such quantities in
        :attr:`CaseComparison.missing` and compares the others.

    Examples
    --------
    >>> result = compare_with_reference(1, {"time": [30.0], "altitudeMsl_ft": [15598.9044]}, [30.0],
    ...                                 require_all=False)
    >>> [q.quantity for q in result.quantities], result.passed
    (['altitudeMsl_ft'], True)
    """
    reference = case if isinstance(case, NescReferenceTable) else load_nesc_reference(case)
    times = reference.times if times is None else tuple(finite_float(t, "time") for t in times)
    results, missing = [], []
    for name in COMPARED_QUANTITIES:
        if not _tabulated(reference, name):
            continue
        if not _available(columns, name):
            if require_all:
                raise TableError(
                    f"the trajectory of check-case {reference.case} has no column(s) for {name!r}"
                )
            missing.append(name)
            continue
        unit = _QUANTITIES[name][0]
        points = tuple(_point(reference, columns, name, t) for t in times)
        results.append(QuantityComparison(name, unit, FLOORS[name], points))
    return CaseComparison(reference.case, reference.simulators, tuple(results), tuple(missing))
