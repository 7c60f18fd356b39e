"""Derive the compact NASA check-case reference tables shipped in ``rigidmotion.earth``.

Run by hand (not by the tests) from the repository root::

    python scripts/make_nesc_tables.py [--source DIR] [--output DIR]

(defaults: ``../shared/reference/nesc`` beside the repository, and
``src/rigidmotion/earth/data``).

It reads every published simulator time history of the NASA 6-DoF check-cases
(NASA/TM-2015-218675), ``Atmos_NN_sim_KK.csv`` for cases 1 to 11 and 13.1 to 13.4
(``NN`` = ``01`` ... ``11``, ``13p1`` ... ``13p4``), and writes one gzip-compressed table
per case, ``nesc_case_NN.csv.gz``. The method is written into every table's header and
explained in ``data/README.md``:

* times: every 1 s (every tenth sample of the study's 0.1-s grid) from 0 s to the last
  time at least two simulators reach; each simulator's value is its own sample nearest
  that time, which must lie within 1e-5 s of it (``sim_05`` stamps its samples with
  float32 times, off the exact grid time by up to 7.6e-6 s at 240 s; the others by less
  than 1.4e-11 s): no interpolation;
* quantities: every study column that our trajectories also carry
  (:data:`rigidmotion.verify.STUDY_COLUMNS`) and that at least two simulators give; for
  each, the median across the simulators that give it, the minimum, the maximum, the
  spread (max - min) and the count;
* attitude: each simulator's 3-2-1 Euler angles (relative to local NED) become a
  body-to-NED quaternion ``Rz(yaw) Ry(pitch) Rx(roll)``, put in one hemisphere (positive
  dot product with the first simulator's); the reference is the normalized
  component-wise median; ``attitudeAngleFromReference_deg`` is each simulator's rotation
  angle away from it. Euler angles are tabulated too (unwrapped to within 180 deg of the
  first simulator's), informative only;
* vectors: for the ECI and ECEF positions and the ECI velocity, each simulator's distance to
  the farthest other simulator's vector (``*DistanceToFarthest_*``; the largest is the
  diameter of the simulators' vectors, the spread of a vector);
* time tube (13.1-13.4, :data:`UNPERTURBED`): the published simulators differ in when a
  command step takes effect by about half of a 0.01-s step (``docs/verification.md`` gives the
  fits), so for every judged row a ``timeTube_<row>`` row holds the envelope of each
  simulator's sample and of its *response to the commands* (its value minus its value in case
  11, the same flight without them; linear between its 0.1-s samples) moved by
  +-:data:`COMMAND_TIME_TOLERANCE`: the sample plus ``0.005 s x`` its forward and backward
  slope; for the attitude and the vectors the largest angle or distance over those ends. The
  tube starts at the case's first command step (:func:`first_command_time`): before it there
  is no step to be early or late for, and the autopilot's engagement at t = 0 is judged on the
  spread alone (``sim_02``'s engagement transient would otherwise widen t = 0 by its slope). The
  ends are rounded outward to :data:`TUBE_DIGITS` significant digits. At a step's own sample each
  simulator's value is kept as printed, whichever side of the jump in the loads it shows (they
  differ: ``rigidmotion.verify.compare``'s notes, which judge our two samples there by the nearer);
* a published value that is not the quantity the column names is converted to it where the
  conversion is exact (:data:`CONVERSIONS`: ``sim_02``'s F-16 moments, printed about the
  aerodynamic reference point, moved to the CG), else left out, by the rules of
  :data:`EXCLUSIONS` (each with its evidence); a quantity a simulator does not print but
  defines by columns it does print is derived from them (:data:`DERIVATIONS`: the true
  airspeed, Mach number times speed of sound); a file whose repeated column holds two
  different series is refused.
"""

from __future__ import annotations

import argparse
import bisect
import csv
import gzip
import hashlib
import io
import math
import statistics
import sys
from collections.abc import Callable
from dataclasses import dataclass
from decimal import ROUND_CEILING, ROUND_FLOOR, Decimal
from pathlib import Path

from rigidmotion.quaternion import Quaternion
from rigidmotion.verify.autopilot import Step
from rigidmotion.verify.columns import STUDY_COLUMNS
from rigidmotion.verify.f16cases import f16_check_case

CASES = ("1", "2", "3", "4", "5", "6", "7", "8", "9", "10", "11", "13.1", "13.2", "13.3", "13.4")
GRID_STEP = 1.0  # s; the tabulated times are the multiples of it (see the module notes)
TIME_TOLERANCE = 1e-5  # s; sim_05's float32 time stamps, off by at most 7.6e-6 s at 240 s
EULER = ("eulerAngle_deg_Roll", "eulerAngle_deg_Pitch", "eulerAngle_deg_Yaw")
QUATERNION = tuple(f"attitudeQuaternionWrtNed_{c}" for c in "WXYZ")
ANGLE = "attitudeAngleFromReference_deg"
# Vectors judged as vectors (rigidmotion.verify.compare): name -> (components, diameter row).
VECTORS = {
    "eiPosition_ft": (tuple(f"eiPosition_ft_{a}" for a in "XYZ"), "eiPositionDistanceToFarthest_ft"),
    "gePosition_ft": (tuple(f"gePosition_ft_{a}" for a in "XYZ"), "gePositionDistanceToFarthest_ft"),
    "eiVelocity_ft_s": (tuple(f"eiVelocity_ft_s_{a}" for a in "XYZ"), "eiVelocityDistanceToFarthest_ft_s"),
}
COLUMNS = ("time_s", "quantity", "count", "median", "min", "max", "spread", "simulators")
STUDY = (
    "NASA/TM-2015-218675, Check-Cases for Verification of 6-Degree-of-Freedom Flight Vehicle "
    "Simulations (NESC-RP-12-00770, 2015)"
)
_F16 = ("11", "13.1", "13.2", "13.3", "13.4")
# The time tube (module notes): the autopilot cases against the same flight without commands.
UNPERTURBED = {"13.1": "11", "13.2": "11", "13.3": "11", "13.4": "11"}
COMMAND_TIME_TOLERANCE = 0.005  # s; half the 0.01-s integration step (data/README.md: "time tube")
TUBE_SAMPLE_STEP = 0.1  # s; the published sampling of the F-16 cases, the tube's interpolation step
TUBE_PREFIX = "timeTube_"
TUBE_DIGITS = 12  # the tube's ends are rounded outward to 12 significant digits (below every floor)


@dataclass(frozen=True)
class Exclusion:
    """Published values left out of a table: not the quantity their column names."""

    cases: tuple[str, ...]
    simulator: str
    quantities: tuple[str, ...]
    """Column names; ``("*",)`` for every column of the file."""
    reason: str
    at_time: float | None = None
    """Only the sample at this time (s); None for every sample."""

    def applies(self, case: str, simulator: str, quantity: str, time: float) -> bool:
        return (
            case in self.cases
            and simulator == self.simulator
            and ("*" in self.quantities or quantity in self.quantities)
            and (self.at_time is None or abs(time - self.at_time) <= TIME_TOLERANCE)
        )


EXCLUSIONS = (
    Exclusion(
        ("4", "5"), "02", ("*",),
        "sim_02 did not fly cases 4-5 as specified: its gravity column is all zero; its initial "
        "downward acceleration is 32.0819 ft/s^2 (case 4) where sim_04, 05 and 06 agree on 32.12628 "
        "to 5e-7 ft/s^2; and its attitude of the torque-free sphere spinning at constant rates "
        "(an exact solution) is 2.4 deg from theirs, which agree to 1e-8 deg at 30 s",
    ),
    Exclusion(
        ("7", "8"), "06", ("trueAirspeed_nmi_h", "mach", "dynamicPressure_lbf_ft2"),
        "sim_06 prints 0 for airspeed, Mach and dynamic pressure at t = 0 although the wind blows "
        "(case 8: 41.5 kt at t = 0.1 s; its own later samples and the other simulators agree)",
        at_time=0.0,
    ),
)  # fmt: skip


# The F-16 package's moment reference point lies 0.1 mean aerodynamic chord aft of the CG:
# F16_aero.dml gives the moments about 35 % of cbar = 11.32 ft, F16_inertia.dml puts the CG
# at 25 % (rigidmotion.daveml.F16.mass_properties: cg_forward_of_mrc_ft = 1.132, nothing
# right or below).
F16_CG_FORWARD_OF_REFERENCE_FT = 0.1 * 11.32
FT_PER_NMI = 1852.0 / 0.3048  # the international nautical mile, exact in feet


@dataclass(frozen=True)
class Conversion:
    """Published values of a column turned into the quantity the column names, exactly."""

    cases: tuple[str, ...]
    simulator: str
    quantity: str
    inputs: tuple[str, ...]
    """Columns of the same file the converted value is made of (``quantity`` first)."""
    formula: Callable[..., float]
    reason: str

    def applies(self, case: str, simulator: str, quantity: str) -> bool:
        return case in self.cases and simulator == self.simulator and quantity == self.quantity


@dataclass(frozen=True)
class Derivation:
    """A quantity a simulator does not print, derived by its definition from columns it does print.

    Applied to every simulator of every case that lacks ``quantity`` and prints every input.
    """

    quantity: str
    inputs: tuple[str, ...]
    formula: Callable[..., float]
    reason: str


_D = F16_CG_FORWARD_OF_REFERENCE_FT
CONVERSIONS = (
    Conversion(
        _F16, "02", "aero_bodyMoment_ftlbf_M", ("aero_bodyMoment_ftlbf_M", "aero_bodyForce_lbf_Z"),
        lambda m, fz: m + _D * fz,
        "sim_02 prints the aerodynamic pitching moment about the reference point 1.132 ft (0.1 mean "
        "aerodynamic chord of 11.32 ft) aft of the CG: at t = 0 its M = -1.1320 ft x Fz, where the "
        "trimmed moments about the CG of sim_04 and sim_05 are within 0.4 ft lbf of zero; moved to "
        "the CG, M + 1.132 ft x Fz",
    ),
    Conversion(
        _F16, "02", "aero_bodyMoment_ftlbf_N", ("aero_bodyMoment_ftlbf_N", "aero_bodyForce_lbf_Y"),
        lambda n, fy: n - _D * fy,
        "sim_02 prints the aerodynamic yawing moment about the reference point 1.132 ft aft of the "
        "CG: at t = 0 its N = 1.1320 ft x Fy; moved to the CG, N - 1.132 ft x Fy",
    ),
)  # fmt: skip
DERIVATIONS = (
    Derivation(
        "trueAirspeed_nmi_h", ("mach", "speedOfSound_ft_s"),
        lambda mach, a: mach * a * 3600.0 / FT_PER_NMI,
        "true airspeed = Mach number x speed of sound (the definition of the Mach number; the files that "
        "print all three agree with it: sim_01, 02 and 05 to 1.6e-7 relative, print and float32 rounding, "
        "sim_06 to a constant 1.21e-5, its knot or Mach convention)",
    ),
)  # fmt: skip


def file_label(case: str) -> str:
    """``"1"`` -> ``"01"``, ``"13.1"`` -> ``"13p1"`` (the study's file names)."""
    major, _, minor = case.partition(".")
    return f"{int(major):02d}" + (f"p{minor}" if minor else "")


def read_simulator(path: Path) -> dict[str, list[float]]:
    """Columns of one simulator file as lists of floats (a repeated column must repeat its data)."""
    with path.open(newline="") as handle:
        rows = list(csv.reader(handle))
    header, body = [name.strip() for name in rows[0]], rows[1:]
    columns: dict[str, list[float]] = {}
    for i, name in enumerate(header):
        values = [float(row[i]) for row in body]
        if name in columns and columns[name] != values:
            raise SystemExit(f"{path.name}: the repeated column {name!r} holds different data")
        columns.setdefault(name, values)
    return columns


def read_header(path: Path) -> set[str]:
    """The column names of one simulator file."""
    with path.open(newline="") as handle:
        return {name.strip() for name in next(csv.reader(handle))}


def sample_index(times: list[float], t: float) -> int | None:
    """Index of the sample nearest ``t`` (None when none lies within the tolerance; times ascend)."""
    right = bisect.bisect_left(times, t)
    candidates = [i for i in (right - 1, right) if 0 <= i < len(times)]
    index = min(candidates, key=lambda i: abs(times[i] - t))
    return index if abs(times[index] - t) <= TIME_TOLERANCE else None


def summary(t: float, quantity: str, values: dict[str, float]) -> list[str]:
    data = list(values.values())
    low, high = min(data), max(data)
    return [repr(t), quantity, str(len(data)), repr(statistics.median(data)), repr(low), repr(high),
            repr(high - low), ";".join(values)]  # fmt: skip


def unwrap_deg(angle: float, anchor: float) -> float:
    return angle - 360.0 * round((angle - anchor) / 360.0)


def published_value(case: str, simulator: str, columns: dict[str, list[float]], quantity: str,
                    index: int) -> float | None:  # fmt: skip
    """The simulator's value of ``quantity`` at sample ``index``: printed, converted or derived."""
    if quantity in columns:
        for rule in CONVERSIONS:
            if rule.applies(case, simulator, quantity):
                return rule.formula(*(columns[name][index] for name in rule.inputs))
        return columns[quantity][index]
    for rule in DERIVATIONS:
        if rule.quantity == quantity and all(name in columns for name in rule.inputs):
            return rule.formula(*(columns[name][index] for name in rule.inputs))
    return None


def first_command_time(case: str) -> float:
    """The time of the first command step of F-16 check-case ``case`` (its :class:`Step` commands,
    track offset or airspeed step; :mod:`rigidmotion.verify.f16cases`)."""
    flight = f16_check_case(case)
    steps = [*flight.commands.values(), flight.track_offset_ft, flight.keas_step]
    times = [step.at for step in steps if isinstance(step, Step)]
    if not times:
        raise SystemExit(f"case {case} has a time tube but no command step")
    return min(times)


class CaseData:
    """The published simulators of one case, sampled with the exclusions applied."""

    def __init__(self, case: str, sims: dict[str, dict[str, list[float]]],
                 unperturbed: CaseData | None = None):  # fmt: skip
        self.case = case
        self.sims = sims
        self.unperturbed = unperturbed
        """The same flight without the case's commands (:data:`UNPERTURBED`), for the time tube."""
        self.first_command = first_command_time(case) if unperturbed is not None else math.inf
        """The time of the case's first command step: the tube starts there (module notes)."""
        ends = sorted((columns["time"][-1] for columns in sims.values()), reverse=True)
        if len(ends) < 2:
            raise SystemExit(f"case {case}: fewer than two simulators")
        last = math.floor(ends[1] / GRID_STEP + 1e-9)  # the last grid time two simulators reach
        self.times = tuple(k * GRID_STEP for k in range(last + 1))
        self._index = {(s, t): sample_index(c["time"], t) for s, c in sims.items() for t in self.times}

    def values(self, quantity: str, t: float) -> dict[str, float]:
        """Simulator -> its value of ``quantity`` at ``t`` (those that give it or define it)."""
        out = {}
        for s, columns in self.sims.items():
            index = self._index[(s, t)]
            if index is None or any(rule.applies(self.case, s, quantity, t) for rule in EXCLUSIONS):
                continue
            value = published_value(self.case, s, columns, quantity, index)
            if value is not None:
                out[s] = value
        return out

    def sample(self, simulator: str, quantity: str, t: float) -> float | None:
        """One simulator's value of ``quantity`` at its sample nearest ``t`` (any time), if any."""
        columns = self.sims.get(simulator)
        index = None if columns is None else sample_index(columns["time"], t)
        if index is None or any(rule.applies(self.case, simulator, quantity, t) for rule in EXCLUSIONS):
            return None
        return published_value(self.case, simulator, columns, quantity, index)

    def tube_offsets(self, simulator: str, quantity: str, t: float) -> list[float]:
        """Offsets from the sample at ``t`` to the ends of the simulator's tube (module notes).

        The response to the commands is the case minus its unperturbed flight; its
        piecewise-linear interpolant moved by +-:data:`COMMAND_TIME_TOLERANCE` gives the ends
        ``-dt x backward slope`` and ``+dt x forward slope``: always ``[0, forward, backward]``
        (0 is the sample itself), a direction without a neighbouring sample giving 0, so that
        scalars, vectors and the attitude use the same ends.
        """
        ends = [0.0, 0.0, 0.0]
        if self.unperturbed is None or t < self.first_command - 1e-9:
            return ends  # before the first command step the response has no step to be early or late for

        def response(u: float) -> float | None:
            ours, base = self.sample(simulator, quantity, u), self.unperturbed.sample(simulator, quantity, u)
            if ours is None or base is None:
                return None
            difference = ours - base
            return unwrap_deg(difference, 0.0) if quantity in EULER else difference

        now = response(t)
        if now is None:
            return ends
        for k, direction in ((1, 1.0), (2, -1.0)):
            u = t + direction * TUBE_SAMPLE_STEP
            neighbour = response(u) if u >= 0.0 else None
            if neighbour is not None:
                ends[k] = COMMAND_TIME_TOLERANCE * (neighbour - now) / TUBE_SAMPLE_STEP
        return ends

    def quantities(self) -> list[str]:
        """The study columns given by at least two simulators at every tabulated time."""
        return [q for q in STUDY_COLUMNS[1:] if all(len(self.values(q, t)) >= 2 for t in self.times)]


def attitude_rows(data: CaseData, t: float) -> list[list[str]]:
    euler = [data.values(e, t) for e in EULER]
    names = [s for s in euler[0] if all(s in e for e in euler)]
    if len(names) < 2:
        return []
    quaternions = {}
    for s in names:
        roll, pitch, yaw = (math.radians(e[s]) for e in euler)
        quaternions[s] = Quaternion.from_euler(roll, pitch, yaw)
    anchor = quaternions[names[0]]
    quaternions = {s: (q if q.dot(anchor) >= 0.0 else -q) for s, q in quaternions.items()}
    reference = Quaternion(*(statistics.median(q[i] for q in quaternions.values()) for i in range(4)))
    reference = reference.normalized()
    rows = []
    for i, quantity in enumerate(QUATERNION):
        row = summary(t, quantity, {s: q[i] for s, q in quaternions.items()})
        row[3] = repr(reference[i])  # the normalized component-wise median
        rows.append(row)
    angles = {s: math.degrees((reference.conjugate() * q).angle()) for s, q in quaternions.items()}
    rows.append(summary(t, ANGLE, angles))
    return rows


def vector_rows(data: CaseData, t: float, quantities: list[str]) -> list[list[str]]:
    """Per vector: each simulator's distance to the farthest other one (max = the set's diameter)."""
    rows = []
    for components, name in VECTORS.values():
        if not all(c in quantities for c in components):
            continue
        values = [data.values(c, t) for c in components]
        names = [s for s in values[0] if all(s in v for v in values)]
        if len(names) < 2:
            continue
        vectors = {s: [v[s] for v in values] for s in names}
        farthest = {s: max(math.dist(vectors[s], vectors[o]) for o in names if o != s) for s in names}
        rows.append(summary(t, name, farthest))
    return rows


def outward(x: float, up: bool) -> float:
    """``x`` rounded away from the band's inside to :data:`TUBE_DIGITS` significant digits."""
    if x == 0.0:
        return 0.0
    quantum = Decimal(1).scaleb(math.floor(math.log10(abs(x))) - TUBE_DIGITS + 1)
    rounded = float(Decimal(x).quantize(quantum, rounding=ROUND_CEILING if up else ROUND_FLOOR))
    if (rounded < x) if up else (rounded > x):  # the nearest double of the decimal fell inside
        rounded = math.nextafter(rounded, math.inf if up else -math.inf)
    return rounded


def tube_row(t: float, name: str, values: dict[str, float], lows: dict[str, float],
             highs: dict[str, float]) -> list[str]:  # fmt: skip
    """The time tube of one quantity: the median of the samples, the tube's ends and width."""
    low, high = outward(min(lows.values()), up=False), outward(max(highs.values()), up=True)
    median = statistics.median(values.values())
    return [repr(t), TUBE_PREFIX + name, str(len(values)), repr(median), repr(low), repr(high),
            repr(high - low), ";".join(values)]  # fmt: skip


def scalar_tube_rows(data: CaseData, t: float, quantities: list[str]) -> list[list[str]]:
    rows = []
    for quantity in quantities:
        if quantity in EULER:
            continue
        values = data.values(quantity, t)
        offsets = {s: data.tube_offsets(s, quantity, t) for s in values}
        lows = {s: v + min(offsets[s]) for s, v in values.items()}
        highs = {s: v + max(offsets[s]) for s, v in values.items()}
        rows.append(tube_row(t, quantity, values, lows, highs))
    return rows


def _ends(data: CaseData, simulator: str, components: tuple[str, ...], values: list[float],
          t: float) -> list[list[float]]:  # fmt: skip
    """The simulator's sample of a vector (or Euler triple) and its tube's two time ends (in that order)."""
    offsets = [data.tube_offsets(simulator, c, t) for c in components]
    return [[v + o[k] for v, o in zip(values, offsets, strict=True)] for k in (0, 1, 2)]


def vector_tube_rows(data: CaseData, t: float, quantities: list[str]) -> list[list[str]]:
    """Per vector: each simulator's largest distance from its tube's ends to another's (max = diameter)."""
    rows = []
    for components, name in VECTORS.values():
        if not all(c in quantities for c in components):
            continue
        values = [data.values(c, t) for c in components]
        names = [s for s in values[0] if all(s in v for v in values)]
        ends = {s: _ends(data, s, components, [v[s] for v in values], t) for s in names}
        farthest = {s: max(math.dist(a, b) for o in names if o != s for a in ends[s] for b in ends[o])
                    for s in names}  # fmt: skip
        rows.append(tube_row(t, name, farthest, farthest, farthest))
    return rows


def attitude_tube_rows(data: CaseData, t: float, reference: Quaternion) -> list[list[str]]:
    """Each simulator's largest angle from the reference attitude over its tube's ends."""
    euler = [data.values(e, t) for e in EULER]
    names = [s for s in euler[0] if all(s in e for e in euler)]
    angles = {}
    for s in names:
        ends = _ends(data, s, EULER, [e[s] for e in euler], t)
        quaternions = [Quaternion.from_euler(*(math.radians(a) for a in end)) for end in ends]
        angles[s] = max(math.degrees((reference.conjugate() * q).angle()) for q in quaternions)
    return [tube_row(t, ANGLE, angles, angles, angles)]


def case_rows(data: CaseData) -> list[list[str]]:
    rows = []
    quantities = data.quantities()
    for t in data.times:
        for quantity in quantities:
            values = data.values(quantity, t)
            if quantity in EULER:
                anchor = next(iter(values.values()))
                values = {s: unwrap_deg(v, anchor) for s, v in values.items()}
            rows.append(summary(t, quantity, values))
        attitude = attitude_rows(data, t)
        rows.extend(attitude)
        rows.extend(vector_rows(data, t, quantities))
        if data.unperturbed is not None:
            rows.extend(scalar_tube_rows(data, t, quantities))
            if attitude:
                reference = Quaternion(*(float(row[3]) for row in attitude[:4]))
                rows.extend(attitude_tube_rows(data, t, reference))
            rows.extend(vector_tube_rows(data, t, quantities))
    return rows


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def header_lines(case: str, files: list[Path]) -> list[str]:
    lines = [
        f"NASA 6-DoF atmospheric check-case {case}: reference values across the published simulators",
        f"study: {STUDY}",
        "units: the study's (ft, ft/s, deg, deg/s, lbf, slug, degrees Rankine, kt);",
        "  quaternion components are dimensionless",
        f"method: every {GRID_STEP:g} s (every tenth 0.1-s sample) up to the last time two simulators reach;",
        f"  each simulator's own sample nearest the time (within {TIME_TOLERANCE:g} s; no interpolation);",
        "  median, min, max, spread = max - min and count across the simulators giving the column;",
        "  attitudeQuaternionWrtNed_*: body-to-NED quaternions from each simulator's 3-2-1 Euler angles,",
        "  aligned to one hemisphere; median = normalized component-wise median (the reference attitude);",
        "  attitudeAngleFromReference_deg: each simulator's rotation angle from that reference;",
        "  eulerAngle_deg_*: unwrapped to within 180 deg of the first simulator (informative only);",
        "  *DistanceToFarthest_*: for the ECI and ECEF position and the ECI velocity, each simulator's",
        "  distance to the farthest other simulator's vector (their max is the diameter of the set)",
        "generated by: scripts/make_nesc_tables.py (see README.md beside this file)",
    ]
    if case in UNPERTURBED:
        step, dt, base = f"{TUBE_SAMPLE_STEP:g}", f"{COMMAND_TIME_TOLERANCE:g}", UNPERTURBED[case]
        lines += [
            "time tube: timeTube_* rows, for every judged row: the envelope of each simulator's sample",
            f"  and of its response to the commands (case {case} minus case {base}, linear between its",
            f"  {step}-s samples) moved by +-{dt} s (half a 0.01-s step: the simulators' timing of a",
            f"  command step); ends rounded outward to {TUBE_DIGITS} significant digits; attitude and",
            "  vectors: the largest angle or distance over the ends; from the first command step at",
            f"  {first_command_time(case):g} s on (before it, the samples alone)",
        ]
    lines += [f"source: {f.name} sha256={sha256(f)}" for f in files]
    for conversion in CONVERSIONS:
        if case in conversion.cases:
            lines.append(f"converted: sim_{conversion.simulator} {conversion.quantity}: {conversion.reason}")
    printed = {f.stem.rsplit("_", 1)[1]: read_header(f) for f in files}
    for derivation in DERIVATIONS:
        for sim, names in printed.items():
            if derivation.quantity not in names and all(name in names for name in derivation.inputs):
                lines.append(f"derived: sim_{sim} {derivation.quantity} from {','.join(derivation.inputs)}: "
                             f"{derivation.reason}")  # fmt: skip
    for rule in EXCLUSIONS:
        if case in rule.cases:
            when = "every sample" if rule.at_time is None else f"t = {rule.at_time:g} s"
            names = ",".join(rule.quantities)
            lines.append(f"excluded: sim_{rule.simulator} {names} at {when}: {rule.reason}")
    return lines


def table_text(header: list[str], rows: list[list[str]]) -> str:
    buffer = io.StringIO()
    for line in header:
        buffer.write(f"# {line}\n")
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(COLUMNS)
    writer.writerows(rows)
    return buffer.getvalue()


def published_files(source: Path, case: str) -> list[Path]:
    files = sorted(source.glob(f"Atmos_{file_label(case)}_sim_*.csv"))
    if not files:
        raise SystemExit(f"no Atmos_{file_label(case)}_sim_*.csv in {source}")
    return files


def case_data(source: Path, case: str) -> CaseData:
    """The published simulators of ``case`` (and of its unperturbed flight, if it has commands)."""
    sims = {f.stem.rsplit("_", 1)[1]: read_simulator(f) for f in published_files(source, case)}
    base = UNPERTURBED.get(case)
    return CaseData(case, sims, None if base is None else case_data(source, base))


def build_case(source: Path, case: str) -> tuple[str, str]:
    """(file name, table text) of one case from the published files in ``source``."""
    files = published_files(source, case)
    data = case_data(source, case)
    return f"nesc_case_{file_label(case)}.csv.gz", table_text(header_lines(case, files), case_rows(data))


def main(argv: list[str] | None = None) -> int:
    root = Path(__file__).resolve().parent.parent
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source", type=Path, default=root.parent / "shared" / "reference" / "nesc")
    parser.add_argument("--output", type=Path, default=root / "src" / "rigidmotion" / "earth" / "data")
    parser.add_argument("cases", nargs="*", default=list(CASES), help="cases to rebuild (default: all)")
    args = parser.parse_args(argv)
    args.output.mkdir(parents=True, exist_ok=True)
    for case in args.cases:
        name, text = build_case(args.source, case)
        out = args.output / name
        # mtime=0 and a fixed file name inside: the same sources give byte-identical files
        with out.open("wb") as raw, gzip.GzipFile(filename="", mode="wb", fileobj=raw, mtime=0) as handle:
            handle.write(text.encode("utf-8"))
        print(f"wrote {out} ({out.stat().st_size} bytes, {len(text)} uncompressed)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
