"""NASA's F-16 check-cases 11, 13.1-13.4, 15 and 16 (NASA/TM-2015-218675) as built-in cases.

Every case flies the NASA F-16 package (``F16_aero``, ``F16_prop``, ``F16_inertia``, with
``F16_control`` or ``F16_gnc``; shipped in ``rigidmotion/daveml/data/F16``) over the rotating
WGS-84 ellipsoid with J2 gravity (:data:`~rigidmotion.earth.NESC_WGS84_EARTH`; the published
``localGravity_ft_s2`` at t = 0, 32.18858 ft/s^2, is its J2 value) and USSA76, with the CG at
25 % MAC (the package README), from a level trim solved at the start point
(:func:`~rigidmotion.verify.trim.trim_level_flight`).

Initial conditions of 11 and 13.x, from the published time histories at t = 0
(``Atmos_11_sim_0{2,4,5}.csv``, ``Atmos_13p*_sim_*.csv``): geodetic latitude 36.0191667 deg
(36 deg 01' 09" N), longitude -75.6744444 deg (75 deg 40' 28" W), 10,013 ft, velocity
relative to the Earth (400, 400, 0) ft/s NED (565.685 ft/s true airspeed, 335.16 KTAS,
true course and heading 45 deg), wings level; the body turns with the local level frame
(sim_05's inertial rates at t = 0, 0.002533, -0.003939, -0.003139 deg/s, are the Earth's
rate plus that transport rate).

Commands (the package README, timings read from the published histories, where the
responses begin):

* 11: trimmed flight, 180 s, stability augmentation and autopilot off (the trim's stick
  and throttle through ``F16_control.dml``);
* 13.1: autopilot on; altitude command 10,013 ft, +100 ft at t = 5 s; 20 s;
* 13.2: autopilot on; equivalent-airspeed command -5 kt at t = 5 s; 20 s (the package README
  says "a speed reduction of 10 knots"; the published ``sim_04`` and ``sim_05`` settle at Mach
  0.51583 / 0.51593, which -5 kt reproduces to 2e-6, ``sim_02`` at 0.50502, the -10 kt step);
* 13.3: autopilot on; course command 45 deg, +15 deg at t = 15 s; 30 s;
* 13.4: autopilot on; course 45 deg held, the desired track moved 2,000 ft to the right
  at t = 20 s (``latOffset`` steps from 0 to -2,000 ft, then follows the distance right of the
  45-deg line of constant course through the start point minus 2,000 ft; zero before the step,
  as the published histories show); 60 s.

The autopilot's airspeed reference before any step is the trim's own equivalent
airspeed, its altitude reference the start altitude, its course 45 deg.

Cases 15 and 16 (no published data; the package README's examples): ``F16_gnc.dml`` with
the autopilot on, 360 s, circling counter-clockwise at 3 nm

* 15: around the North Pole, from 89.95 deg N, 0 deg E, heading 100 deg;
* 16: around the equator / date-line intersection, from 0 deg N, 179.95 deg W, heading 45 deg;

both at 10,013 ft and 565.685 ft/s, trimmed there for straight flight along the great circle
(``level_frame="great_circle"``: near the pole the local NED axes turn at 0.1 rad/s, and a
body turning with them would be in a hard turn, not trimmed).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from ..daveml.f16 import F16, PACKAGE_DIR
from ..daveml.model import DaveModel, load_model
from ..earth.constants import FT
from ..earth.models import NESC_WGS84_EARTH, EarthModel
from ..earth.nesc_reference import has_nesc_reference
from ..errors import InvalidTypeError, UnknownNameError
from .aircraft import F16Flight
from .autopilot import CourseLine, F16ControlLaw, Step
from .trim import F16Trim, trim_level_flight

__all__ = ["F16_CASE_LABELS", "F16CheckCase", "f16_check_case", "packaged_f16", "packaged_f16_control_law"]

_LATITUDE, _LONGITUDE = 36.01916666666667, -75.67444444444444
_ALTITUDE_FT, _SPEED_FT_S = 10013.0, 400.0 * math.sqrt(2.0)


@functools.cache
def packaged_f16() -> F16:
    """The shipped F-16 aero, propulsion and inertia models (loaded once)."""
    return F16.packaged()


@functools.cache
def packaged_f16_control_law(name: str) -> DaveModel:
    """``F16_control.dml`` (``"control"``) or ``F16_gnc.dml`` (``"gnc"``), loaded once."""
    if name not in ("control", "gnc"):
        raise UnknownNameError(f"the F-16 control laws are 'control' and 'gnc', got {name!r}")
    return load_model(PACKAGE_DIR / f"F16_{name}.dml")


@dataclass(frozen=True)
class F16CheckCase:
    """One F-16 check-case: where it starts, which control law, which commands, how long.

    Attributes
    ----------
    number : str
        The study's label: ``"11"``, ``"13.1"`` ... ``"16"``.
    title : str
    latitude_deg, longitude_deg, altitude_ft, speed_ft_s, course_deg : float
        Start point and trimmed level flight (geodetic; speed relative to the Earth).
    control_law : {"control", "gnc"}
    commands : mapping
        Control-law inputs (constants or :class:`~rigidmotion.verify.autopilot.Step`);
        ``"<trim KEAS>"`` offsets are resolved by :meth:`controller`.
    duration : float
        s.
    track_offset_ft : float | Step | None
        Lateral offset of the desired track (case 13.4), else None.
    keas_step : Step | None
        A step of the airspeed command relative to the trim's KEAS (case 13.2).
    """

    number: str
    title: str
    duration: float
    control_law: str = "control"
    commands: Mapping[str, Any] = field(default_factory=dict)
    latitude_deg: float = _LATITUDE
    longitude_deg: float = _LONGITUDE
    altitude_ft: float = _ALTITUDE_FT
    speed_ft_s: float = _SPEED_FT_S
    course_deg: float = 45.0
    track_offset_ft: float | Step | None = None
    keas_step: Step | None = None
    earth: EarthModel = NESC_WGS84_EARTH
    design_point: str = "trim"
    level_frame: str = "ned"

    @property
    def has_reference(self) -> bool:
        """Whether reference values of the published simulators ship with the package."""
        return has_nesc_reference(self.number)

    @property
    def has_published_data(self) -> bool:
        """Whether the study published time histories of this case (11 and 13.x; not 15, 16)."""
        return self.number in ("11", "13.1", "13.2", "13.3", "13.4")

    def trim(self) -> F16Trim:
        """The level trim at the start point (solved once per case)."""
        return _trim(self)

    def controller(self, trim: F16Trim | None = None) -> F16ControlLaw:
        """The control law with this case's commands and the trim's stick, throttle and KEAS."""
        trim = self.trim() if trim is None else trim
        keas = _trim_keas(self, trim)
        model = packaged_f16_control_law(self.control_law)
        if self.design_point == "trim":
            model = model.with_constants(
                {"trimmedAlpha": trim.alpha_deg, "trimmedTheta": trim.alpha_deg, "trimmedKEAS": keas}
            )
        defaults = {"keasCmd": keas, "altCmd": self.altitude_ft, "baseChiCmd": self.course_deg,
                    "latOffset": 0.0}  # fmt: skip
        commands: dict[str, Any] = {
            **_PILOT_HANDS_OFF,
            **{name: value for name, value in defaults.items() if name in model.inputs},
            "throttleTrim": trim.throttle,
            "longStkTrim": trim.long_stick,
            **self.commands,
        }
        if self.keas_step is not None:
            step = self.keas_step
            commands["keasCmd"] = Step(step.at, keas + step.before, keas + step.after)
        if self.track_offset_ft is not None:
            del commands["latOffset"]
        line = None
        if self.track_offset_ft is not None:
            engaged = self.track_offset_ft.at if isinstance(self.track_offset_ft, Step) else None
            line = CourseLine(self.earth, self.latitude_deg, self.longitude_deg, self.course_deg,
                              self.track_offset_ft, engaged,
                              placed_at_engagement=engaged is not None)  # fmt: skip
        return F16ControlLaw(model, commands, line)

    def flight(self, damping_rates: str = "air", **options: Any) -> F16Flight:
        """The :class:`~rigidmotion.verify.aircraft.F16Flight` of this case (``damping_rates`` unused).

        Its loads recorded at t = 0 are the trim's, as the published simulators print them
        (``initial_controls``: :class:`~rigidmotion.verify.aircraft.F16Forces`).
        """
        trim = self.trim()
        return F16Flight(self.earth, packaged_f16(), trim.initial, self.controller(trim),
                         initial_controls=trim.controls, **options)  # fmt: skip


_TRIMS: dict[tuple[Any, ...], F16Trim] = {}


def _trim(case: F16CheckCase) -> F16Trim:
    key = (case.earth, case.latitude_deg, case.longitude_deg, case.altitude_ft, case.speed_ft_s,
           case.course_deg, case.level_frame)  # fmt: skip
    if key not in _TRIMS:
        _TRIMS[key] = _solve_trim(case)
    return _TRIMS[key]


def _solve_trim(case: F16CheckCase) -> F16Trim:
    return trim_level_flight(
        packaged_f16(), case.earth, latitude=math.radians(case.latitude_deg),
        longitude=math.radians(case.longitude_deg), altitude=case.altitude_ft * FT,
        speed=case.speed_ft_s * FT, course=math.radians(case.course_deg), level_frame=case.level_frame,
    )  # fmt: skip


def _trim_keas(case: F16CheckCase, trim: F16Trim) -> float:
    flight = F16Flight(case.earth, packaged_f16(), trim.initial, _Fixed(trim))
    return flight.forces.condition(0.0, flight.initial_state()).keas_kt  # type: ignore[attr-defined]


@dataclass(frozen=True)
class _Fixed:
    trim: F16Trim

    def controls(self, t: float, condition: Any) -> Any:
        return self.trim.controls


_PILOT_HANDS_OFF = {"throttle": 0.0, "longStk": 0.0, "latStk": 0.0, "pedal": 0.0}
_OPEN_LOOP = {"sasOn": 0.0, "apOn": 0.0}
_AUTOPILOT = {"sasOn": 1.0, "apOn": 1.0}
_CASES = {
    case.number: case
    for case in (
        F16CheckCase("11", "F-16 trimmed straight and level flight, 10,013 ft, 335 KTAS, course 45", 180.0,
                     commands={**_OPEN_LOOP}),
        F16CheckCase("13.1", "F-16 autopilot altitude step, +100 ft at 5 s", 20.0,
                     commands={**_AUTOPILOT, "altCmd": Step(5.0, _ALTITUDE_FT, _ALTITUDE_FT + 100.0)}),
        F16CheckCase("13.2", "F-16 autopilot airspeed step, -5 KEAS at 5 s", 20.0,
                     commands={**_AUTOPILOT},
                     keas_step=Step(5.0, 0.0, -5.0)),
        F16CheckCase("13.3", "F-16 autopilot heading step, +15 deg at 15 s", 30.0,
                     commands={**_AUTOPILOT, "baseChiCmd": Step(15.0, 45.0, 60.0)}),
        F16CheckCase("13.4", "F-16 autopilot lateral step: desired track 2,000 ft to the right at 20 s", 60.0,
                     commands={**_AUTOPILOT}, track_offset_ft=Step(20.0, 0.0, 2000.0)),
        F16CheckCase("15", "F-16 3-nm counter-clockwise circle around the North Pole (F16_gnc)", 360.0,
                     control_law="gnc", commands={**_AUTOPILOT, "circlePoleSW": 1.0},
                     latitude_deg=89.95, longitude_deg=0.0, course_deg=100.0, level_frame="great_circle"),
        F16CheckCase("16", "F-16 3-nm circle around the equator / date-line intersection (F16_gnc)", 360.0,
                     control_law="gnc", commands={**_AUTOPILOT, "circlePoleSW": 0.0},
                     latitude_deg=0.0, longitude_deg=-179.95, course_deg=45.0, level_frame="great_circle"),
    )
}  # fmt: skip

F16_CASE_LABELS: tuple[str, ...] = tuple(_CASES)
"""The F-16 check-cases: ``("11", "13.1", "13.2", "13.3", "13.4", "15", "16")``."""


def f16_check_case(label: str) -> F16CheckCase:
    """The F-16 check-case ``label`` (``"11"``, ``"13.1"`` ... ``"16"``; an int 11, 15, 16 works too).

    >>> f16_check_case("13.3").commands["baseChiCmd"]
    Step(at=15.0, before=45.0, after=60.0)
    """
    if isinstance(label, bool) or not isinstance(label, (str, int)):
        raise InvalidTypeError(f"an F-16 check-case is a label such as '13.1', got {label!r}")
    try:
        return _CASES[str(label)]
    except KeyError:
        raise UnknownNameError(f"there is no F-16 check-case {label!r}; available: {list(_CASES)}") from None
