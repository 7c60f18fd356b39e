"""The F-16 package's control laws as controllers: ``F16_control.dml`` and ``F16_gnc.dml``.

Both files are *stateless* (no integrator, no filter: "perfect state feedback ... the
control system has no integrated states", the package README), so the controller is a
function of the time and the flight condition, evaluated at every force evaluation of
the integrator: a continuous-time feedback law, the DAVE-ML model read by
:class:`~rigidmotion.daveml.DaveModel` as the single source of its equations.

:class:`F16ControlLaw` feeds the model:

* **commands and switches** (``sasOn``, ``apOn``, ``keasCmd``, ``altCmd``, ``baseChiCmd``,
  ``circlePoleSW``, the pilot and trim inputs ...), each a constant or a :class:`Step`;
* **feedback** from the :class:`~rigidmotion.verify.aircraft.F16Condition`: ``altMsl``
  (ft), ``Vequiv`` (KEAS), ``alpha``, ``beta``, ``phi``, ``theta``, ``psi`` (deg, psi
  relative to true north), ``pb``, ``qb``, ``rb`` (rad/s, relative to the air mass) and,
  for ``F16_gnc.dml``, the navigation inputs ``ownshipN_deg`` / ``ownshipE_deg``
  (geodetic latitude and longitude, longitude in (-180, 180]);
* for ``F16_control.dml`` with a :class:`CourseLine`, the lateral deviation ``latOffset``
  (ft, + right of the desired track): the distance right of the line of constant course
  through a reference point, minus the line's offset (a :class:`Step` in check-case 13.4,
  whose reference point is the aircraft's position at the step: ``placed_at_engagement``).

The outputs ``el``, ``ail``, ``rdr`` (deg) and ``PWR`` (%) are the
:class:`~rigidmotion.verify.aircraft.F16Controls`, with the limits the file declares.

About ``F16_gnc.dml``'s equator/date-line navigator: the base course is
``-atan2(ownshipN_ft, ownshipE_ft) * 180 / pi`` (MathML ``atan2(y, x)`` with y the
northing); the file's comments call it ``atan2(E, N)``. The code is the right one for a
counter-clockwise circle: at a point of polar angle ``theta = atan2(N, E)`` (counter-
clockwise from east) the CCW tangent points at ``theta + 90 deg`` from east, which is the
true course ``-theta`` (due north east of the target, due west north of it);
``atan2(E, N)`` (the bearing of the aircraft from the target) would give a course
perpendicular to that. Only the comments are wrong; we evaluate the file as written.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace

from .._validation import finite_float
from ..daveml.codegen import scalar_function, use_jit
from ..daveml.model import DaveModel
from ..earth.constants import FT
from ..earth.models import EarthModel
from ..earth.navigation import rhumb_line_offset
from ..errors import InvalidTypeError, InvalidValueError, UnknownNameError
from .aircraft import F16Condition, F16Controls

__all__ = ["FEEDBACK_INPUTS", "NAVIGATION_INPUTS", "CourseLine", "F16ControlLaw", "Step"]

FEEDBACK_INPUTS = ("altMsl", "Vequiv", "alpha", "beta", "phi", "theta", "psi", "pb", "qb", "rb")
"""The control laws' inputs fed back from the flight condition (module notes)."""
NAVIGATION_INPUTS = ("ownshipN_deg", "ownshipE_deg")
"""``F16_gnc.dml``'s navigation inputs: geodetic latitude and longitude, deg."""


@dataclass(frozen=True)
class Step:
    """A command that changes at ``at`` (s): ``before`` until ``at``, ``after`` from ``at`` on.

    Right-continuous: :meth:`value` at ``at`` is the new command (check-case 13.1 at 5.0 s:
    ``sim_04`` and ``sim_05`` print a pitching moment of 175,000 ft lbf, against 0 at
    4.9 s), while the state, an integral, has not moved yet. The loads at ``at`` are
    two-valued, and the published simulators print either side (``sim_02`` the old command's
    at every step, ``sim_05`` too in 13.4), so a flight records both: two samples at ``at``,
    the left limit first (:meth:`F16Flight.run <rigidmotion.verify.aircraft.F16Flight.run>`).
    A flight integrates the commands piecewise: :meth:`F16ControlLaw.switch_times` are segment
    boundaries, and each segment is flown with the commands it holds inside
    (:meth:`F16ControlLaw.during`), so that no Runge-Kutta stage of a step ending at ``at``
    sees the new command and every stage of the step starting there does.

    >>> Step(5.0, 10013.0, 10113.0).value(4.99), Step(5.0, 10013.0, 10113.0).value(5.0)
    (10013.0, 10113.0)
    """

    at: float
    before: float
    after: float

    def __post_init__(self) -> None:
        for name in ("at", "before", "after"):
            object.__setattr__(self, name, finite_float(getattr(self, name), name))

    def value(self, t: float) -> float:
        """The command at time ``t``."""
        return self.before if t < self.at else self.after


def _value(command: float | Step, t: float) -> float:
    return command.value(t) if isinstance(command, Step) else command


@dataclass(frozen=True)
class CourseLine:
    """A desired track of constant true course through a reference point, for the lateral deviation.

    The deviation of a position is its distance right of the rhumb line through
    ``(latitude_deg, longitude_deg)`` along ``course_deg`` (true), minus ``offset_ft`` (a
    constant or a :class:`Step`; positive moves the desired track to the right):
    :func:`~rigidmotion.earth.navigation.rhumb_line_offset` with the radii of curvature M, N
    at the reference point, in whose north and east offsets a rhumb line is straight to
    third order in its length. A rhumb line because the autopilot holds a constant
    course, and the distance right of a *great circle* would grow as ``d^2 tan(lat) / 4R``
    (2 ft after the 20 s of check-case 13.4 before its step, which its -10 deg/deg bank gain
    would turn into a 0.2-deg bank that the published simulators do not show).

    ``engaged_at`` (s), when given, feeds no deviation (0) before that time: in check-case
    13.4 the published simulators fly the first 20 s exactly as in 13.3 (roll rates equal to
    1e-7 deg/s), so their deviation signal was zero before the step, where the distance from
    the line would already have banked the aircraft by a tenth of a degree (the trim's
    Coriolis drift, about a foot).

    ``placed_at_engagement`` (check-case 13.4): the reference point is the aircraft's
    position at ``engaged_at``, not ``(latitude_deg, longitude_deg)``, so the deviation at
    the step is exactly ``-offset_ft``: the package README's 13.4 run, whose
    ``lateralDeviationError`` "is driven by the step (initially in the amount -2,000 ft ...)",
    and the published data, which fit a track 2,000 ft right of the aircraft's position at
    20 s and not of the line through the start point (2.56 ft apart then: the trim's drift;
    ``docs/verification.md``). The flight places the line at that segment boundary
    (:meth:`F16ControlLaw.placed`); an unplaced line refuses to give a deviation after
    ``engaged_at`` rather than use the wrong reference.
    """

    earth: EarthModel
    latitude_deg: float
    longitude_deg: float
    course_deg: float
    offset_ft: float | Step = 0.0
    engaged_at: float | None = None
    placed_at_engagement: bool = False
    _radii: tuple[float, float] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.placed_at_engagement and (self.engaged_at is None or not self.engaged_at > 0.0):
            raise InvalidValueError(
                f"a course line placed at engagement needs engaged_at > 0 s, got {self.engaged_at!r} "
                "(to start on the line at t = 0, give the start point as the reference point)"
            )
        lat = math.radians(self.latitude_deg)
        a, f = self.earth.ellipsoid.semi_major_axis, self.earth.ellipsoid.flattening  # type: ignore[attr-defined]
        e2 = f * (2.0 - f)
        w = 1.0 - e2 * math.sin(lat) ** 2
        object.__setattr__(self, "_radii", (a * (1.0 - e2) / (w * math.sqrt(w)), a / math.sqrt(w)))

    def deviation_ft(self, t: float, latitude_deg: float, longitude_deg: float) -> float:
        """``latOffset``: ft right of the (offset) desired track, at time ``t``."""
        if self.engaged_at is not None and t < self.engaged_at:
            return 0.0
        if self.placed_at_engagement:
            raise InvalidValueError(
                f"the course line engaged at t = {self.engaged_at!r} s has not been placed at the "
                "aircraft's position there (F16ControlLaw.placed, done by F16Flight.run)"
            )
        m, n = self._radii
        right = rhumb_line_offset(latitude_deg, longitude_deg, self.latitude_deg, self.longitude_deg, m, n,
                                  math.radians(self.course_deg)) / FT  # fmt: skip
        return right - _value(self.offset_ft, t)

    def through(self, latitude_deg: float, longitude_deg: float) -> CourseLine:
        """This line through the reference point ``(latitude_deg, longitude_deg)`` (deg), placed."""
        return replace(self, latitude_deg=finite_float(latitude_deg, "latitude_deg"),
                       longitude_deg=finite_float(longitude_deg, "longitude_deg"),
                       placed_at_engagement=False)  # fmt: skip

    @property
    def radii(self) -> tuple[float, float]:
        """The meridian and prime-vertical radii of curvature at the reference point, m."""
        return self._radii

    def switch_times(self) -> tuple[float, ...]:
        """The times at which the line's offset or engagement changes (s)."""
        steps = [self.offset_ft.at] if isinstance(self.offset_ft, Step) else []
        return tuple(steps + ([] if self.engaged_at is None else [self.engaged_at]))

    def during(self, start: float, end: float) -> CourseLine:
        """This line with the offset and engagement it has inside ``(start, end)``, held constant."""
        mid = 0.5 * (start + end)
        engaged = self.engaged_at is None or mid >= self.engaged_at
        if engaged and self.placed_at_engagement:
            self.deviation_ft(mid, self.latitude_deg, self.longitude_deg)  # raises: not placed
        return replace(self, offset_ft=_value(self.offset_ft, mid), engaged_at=None if engaged else math.inf)


class F16ControlLaw:
    """``F16_control.dml`` or ``F16_gnc.dml`` as an F-16 controller (see the module notes).

    Parameters
    ----------
    model : DaveModel
        The control-law model.
    commands : mapping
        Input name (varID) -> constant or :class:`Step`, for every input that is not
        feedback. Inputs left out keep the file's value (its ``initialValue``).
    course_line : CourseLine, optional
        Source of ``latOffset`` (``F16_control.dml`` only).
    jit : bool, optional
        Run the law's generated code compiled by numba (default: when numba is installed;
        :func:`~rigidmotion.daveml.codegen.use_jit`).
    """

    def __init__(self, model: DaveModel, commands: Mapping[str, float | Step],
                 course_line: CourseLine | None = None, *, jit: bool | None = None) -> None:  # fmt: skip
        if not isinstance(model, DaveModel):
            raise InvalidTypeError(f"model must be a DaveModel, got {model!r}")
        inputs = set(model.inputs)
        missing = [name for name in FEEDBACK_INPUTS if name not in inputs]
        if missing:
            raise UnknownNameError(f"{model.name!r} is not an F-16 control law: it has no inputs {missing}")
        fed = set(FEEDBACK_INPUTS) | set(NAVIGATION_INPUTS)
        fed |= {"latOffset"} if course_line is not None else set()
        for name, command in commands.items():
            if name not in inputs:
                raise UnknownNameError(f"{model.name!r} has no input {name!r}; its inputs: {sorted(inputs)}")
            if name in fed:
                raise UnknownNameError(f"input {name!r} is fed back from the flight condition, not commanded")
            if not isinstance(command, Step):
                finite_float(command, name)
        if course_line is not None and "latOffset" not in inputs:
            raise UnknownNameError(f"{model.name!r} has no latOffset input for a course line")
        given = set(commands) | fed
        missing = [n for n in model.inputs if n not in given and model.variables[n].initial_value is None]
        if missing:
            raise UnknownNameError(f"{model.name!r}: give the inputs {missing} (they have no initialValue)")
        self.model = model
        self.commands = dict(commands)
        self._defaults = {n: model.variables[n].initial_value for n in model.inputs if n not in given}
        self._order = model.inputs
        # The generated code of the control law (daveml.codegen): evaluate()'s values, faster. Its
        # constants (the design point trimmedAlpha, trimmedTheta, trimmedKEAS among them) are
        # arguments, not literals: one generated module (one numba compile) serves every trim.
        self._constants = tuple(v for v in model.order if model.kind(v) == "constant")
        self._constant_values = tuple(float(model.variables[c].initial_value) for c in self._constants)  # type: ignore[arg-type]
        self._law = scalar_function(model, (*self._order, *self._constants), ("el", "ail", "rdr", "PWR"),
                                    jit=use_jit(jit))  # fmt: skip
        self.course_line = course_line
        self._navigates = all(name in inputs for name in NAVIGATION_INPUTS)

    @property
    def argument_names(self) -> tuple[str, ...]:
        """The law's inputs in the order its generated function takes them (the model's inputs)."""
        return tuple(self._order)

    @property
    def constant_names(self) -> tuple[str, ...]:
        """The law's constants, the arguments of its generated function after :attr:`argument_names`."""
        return self._constants

    @property
    def constant_values(self) -> tuple[float, ...]:
        """The values of :attr:`constant_names` (the model's ``initialValue``)."""
        return self._constant_values

    def fed_back(self) -> frozenset[str]:
        """The inputs this law takes from the flight condition (feedback, navigation, ``latOffset``)."""
        fed = set(FEEDBACK_INPUTS) | (set(NAVIGATION_INPUTS) if self._navigates else set())
        return frozenset(fed | ({"latOffset"} if self.course_line is not None else set()))

    def held_inputs(self) -> dict[str, float | Step]:
        """The inputs that are not fed back: the commands and the file's initial values."""
        return {**self._defaults, **self.commands}

    def switch_times(self) -> tuple[float, ...]:
        """Every time at which a command steps (s, sorted, each once): the segment boundaries of a flight."""
        times = [c.at for c in self.commands.values() if isinstance(c, Step)]
        if self.course_line is not None:
            times += self.course_line.switch_times()
        return tuple(sorted(set(times)))

    def during(self, start: float, end: float) -> F16ControlLaw:
        """This law with the commands it holds inside ``(start, end)`` as constants.

        ``start`` and ``end`` are consecutive segment boundaries (:meth:`switch_times`), so
        no command changes inside; the constant is the command's value at the midpoint.
        """
        mid = 0.5 * (start + end)
        law = copy.copy(self)
        law.commands = {name: _value(command, mid) for name, command in self.commands.items()}
        law.course_line = None if self.course_line is None else self.course_line.during(start, end)
        return law

    def placed(self, t: float, latitude_deg: float, longitude_deg: float) -> F16ControlLaw:
        """This law with its course line placed at the aircraft's position (deg) at ``t`` (s).

        The line moves only when it is :attr:`CourseLine.placed_at_engagement` and ``t`` is its
        ``engaged_at`` (a segment boundary of the flight); otherwise the law is returned as is.
        """
        line = self.course_line
        if line is None or not line.placed_at_engagement or t != line.engaged_at:
            return self
        law = copy.copy(self)
        law.course_line = line.through(latitude_deg, longitude_deg)
        return law

    def inputs(self, t: float, k: F16Condition) -> dict[str, float]:
        """Every input given to the model at ``(t, condition)``."""
        values = {name: _value(command, t) for name, command in self.commands.items()}
        values.update(altMsl=k.altitude_ft, Vequiv=k.keas_kt, alpha=k.alpha_deg, beta=k.beta_deg,
                      phi=k.roll_deg, theta=k.pitch_deg, psi=k.yaw_deg, pb=k.p_rad_s, qb=k.q_rad_s,
                      rb=k.r_rad_s)  # fmt: skip
        if self._navigates:
            values["ownshipN_deg"], values["ownshipE_deg"] = k.latitude_deg, k.longitude_deg
        if self.course_line is not None:
            values["latOffset"] = self.course_line.deviation_ft(t, k.latitude_deg, k.longitude_deg)
        return values

    def controls(self, t: float, condition: F16Condition) -> F16Controls:
        values = {**self._defaults, **self.inputs(t, condition)}
        el, ail, rdr, pwr = self._law(*(values[n] for n in self._order), *self._constant_values)
        return F16Controls(elevator_deg=el, aileron_deg=ail, rudder_deg=rdr, power_pct=pwr)

    def __repr__(self) -> str:
        return f"F16ControlLaw({self.model.name!r}, {self.commands!r})"
