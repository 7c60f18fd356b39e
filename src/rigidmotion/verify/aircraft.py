"""The NASA F-16 flown in the ECI 6-DoF model over a round, rotating Earth.

:class:`F16Flight` is an :class:`~rigidmotion.verify.flight.EciFlight` whose force
callback is :class:`F16Forces`: at each evaluation it turns the ECI state into the
flight condition the DAVE-ML models read (:class:`F16Condition`), asks a controller for
the surface deflections and the power lever angle (:class:`F16Controls`), and returns
the total force and moment at the centre of mass from :class:`~rigidmotion.daveml.F16`
(aerodynamics about the moment reference centre moved to the CG, thrust along body x).

The flight condition (English units and degrees, as the F-16 files want them):

* the air velocity relative to the body ``u = R_body<-eci (v_air - v)`` with the air
  turning with the Earth (:class:`~rigidmotion.verify.flight.AirMassVelocity`);
  true airspeed ``V = |u|``, angle of attack ``alpha = atan2(w, u)`` and sideslip
  ``beta = asin(v / V)`` (Stevens & Lewis, *Aircraft Control and Simulation*, 2nd ed.,
  eq. 2.3-6, the source of the F-16 data; AIAA S-119's ``angleOfSideslip``);
* body rates ``p, q, r`` relative to the air mass, that is to the Earth in still air,
  ``w - R_body<-eci (0, 0, omega)`` (as the study's brick model defines its rates);
  the autopilot gets the same rates;
* ``altitudeMSL`` the height above the Earth model's surface (geodetic altitude over the
  ellipsoid), the atmosphere (USSA76 by default) at that height, Mach number, dynamic
  pressure ``rho V^2 / 2`` and the equivalent airspeed ``V sqrt(rho / rho0)`` in knots
  with USSA76's sea-level density ``rho0 = 1.225 kg/m^3``;
* 3-2-1 Euler angles relative to local north-east-down, geodetic latitude and longitude
  (what the autopilot and the navigators read).

Mass properties are those of ``F16_inertia.dml`` at the CG position given (the study:
25 % of the mean aerodynamic chord), with the product of inertia Ixz; the body origin is
the CG.
"""

from __future__ import annotations

import bisect
import copy
import itertools
import math
from dataclasses import dataclass
from typing import Any, Protocol

from .._validation import finite_float
from ..aero import SEA_LEVEL_DENSITY, aircraft_angles, dynamic_pressure_of, equivalent_airspeed
from ..bodies import RigidBody
from ..daveml.f16 import F16, F16Loads
from ..earth.constants import FT, LBF, SLUG, SLUG_FT2
from ..earth.frames import ecef_to_eci_quaternion, eci_to_ecef
from ..earth.models import EarthModel
from ..environment.atmosphere import Atmosphere
from ..errors import InvalidTypeError, InvalidValueError
from ..forcemodels.formulas import air_data
from ..forces import ForceMomentSystem
from ..inertia import Inertia
from ..simulation.engines import choose_engine
from ..simulation.runner import Simulation
from ..simulation.trajectory import Trajectory
from ..vector import Vector
from .flight import EciFlight, EciVehicle, GeodeticInitialState, sample_times

__all__ = [
    "SEA_LEVEL_DENSITY",
    "F16Condition",
    "F16Controller",
    "F16Controls",
    "F16Flight",
    "F16Forces",
    "FixedControls",
    "f16_inertia",
]

_new = tuple.__new__
KNOT = 1852.0 / 3600.0
"""m/s per knot (exact)."""
_LBF_FT2 = LBF / (FT * FT)
_RAD = math.pi / 180.0


@dataclass(frozen=True)
class F16Controls:
    """Control-surface deflections (deg, the F-16 files' signs) and power lever angle (0-100 %)."""

    elevator_deg: float = 0.0
    aileron_deg: float = 0.0
    rudder_deg: float = 0.0
    power_pct: float = 0.0

    def __post_init__(self) -> None:
        for name in ("elevator_deg", "aileron_deg", "rudder_deg", "power_pct"):
            object.__setattr__(self, name, finite_float(getattr(self, name), name))


@dataclass(frozen=True)
class F16Condition:
    """The flight condition at one instant, as the F-16 models read it (see the module notes)."""

    t: float
    vt_ft_s: float
    alpha_deg: float
    beta_deg: float
    p_rad_s: float
    q_rad_s: float
    r_rad_s: float
    altitude_ft: float
    mach: float
    qbar_lbf_ft2: float
    keas_kt: float
    roll_deg: float
    pitch_deg: float
    yaw_deg: float
    latitude_deg: float
    longitude_deg: float
    position_ecef: Vector
    """ECEF position of the CG, m."""


class F16Controller(Protocol):
    """Anything with ``controls(t, condition) -> F16Controls``: evaluated at every force call."""

    def controls(self, t: float, condition: F16Condition) -> F16Controls: ...


@dataclass(frozen=True)
class FixedControls:
    """Constant controls (open loop): ``controls(t, condition)`` returns ``value``."""

    value: F16Controls

    def controls(self, t: float, condition: F16Condition) -> F16Controls:
        return self.value


def f16_inertia(f16: F16, cg_pct_mac: float = 25.0) -> Inertia:
    """The F-16's mass properties in SI (kg, kg m^2), about the CG, products of ``F16_inertia.dml``."""
    m = f16.mass_properties(cg_pct_mac)
    moments = (m["Ixx_slugft2"] * SLUG_FT2, m["Iyy_slugft2"] * SLUG_FT2, m["Izz_slugft2"] * SLUG_FT2)
    products = (m["Ixy_slugft2"] * SLUG_FT2, m["Ixz_slugft2"] * SLUG_FT2, m["Iyz_slugft2"] * SLUG_FT2)
    return Inertia.from_products(m["mass_slug"] * SLUG, Vector(0.0, 0.0, 0.0), moments, products)


class F16Forces:
    """The force callback of an :class:`F16Flight`: F-16 aero and thrust at the CG, SI, body axes.

    Parameters
    ----------
    f16 : F16
    environment : Environment
        Global frame ECI, wind the air's inertial velocity, altitude the Earth model's.
    earth : EarthModel
    controller : F16Controller
    cg_pct_mac : float
        CG position, % of the mean aerodynamic chord (the study: 25).
    initial_controls : F16Controls, optional
        The controls held when the flight starts, before the controller's first output (the
        trim's): the *recorded* aerodynamic loads at t = 0 (:meth:`aerodynamic_loads`) are
        theirs, as the published simulators record them; the integration (:meth:`__call__`)
        uses the controller from t = 0 on. Evidence, check-cases 13.1-13.4: ``sim_02`` and
        ``sim_05`` print at t = 0 the loads of the open-loop trim of case 11 to every digit
        (roll moment -0.099764 ft lbf, yaw 0.388028 in ``sim_05``), where the control law,
        fed the transport rate of a body turning with NED (r = -1.4e-5 rad/s), commands
        -1.2e-4 deg of aileron and -3.6e-4 deg of rudder (0.234 and 2.01 ft lbf). Their
        trajectories take the law from within the first step: ``sim_05`` at 0.1 s (roll and
        yaw rates, yawing moment) lies 42-59 % of the way from ours with the law from t = 0 to
        ours with the first 0.01-s step flown at the trim's controls, so neither is its
        dynamics exactly and the integration keeps the law from t = 0. Default None: the
        controller's loads at every time.
    """

    __slots__ = ("_omega", "cg_pct_mac", "controller", "earth", "environment", "f16", "initial_controls")

    def __init__(self, f16: F16, environment: Any, earth: EarthModel, controller: F16Controller,
                 cg_pct_mac: float = 25.0, *,
                 initial_controls: F16Controls | None = None) -> None:  # fmt: skip
        if not isinstance(f16, F16):
            raise InvalidTypeError(f"f16 must be an F16 model, got {f16!r}")
        if not callable(getattr(controller, "controls", None)):
            raise InvalidTypeError(f"controller must have a controls(t, condition) method: {controller!r}")
        if initial_controls is not None and not isinstance(initial_controls, F16Controls):
            raise InvalidTypeError(f"initial_controls must be F16Controls or None, got {initial_controls!r}")
        self.f16, self.environment, self.earth, self.controller = f16, environment, earth, controller
        self.cg_pct_mac = finite_float(cg_pct_mac, "cg_pct_mac")
        self.initial_controls = initial_controls
        self._omega = earth.rotation_rate

    def conditions(self, t: float, state: Any) -> Any:
        """The :class:`~rigidmotion.environment.LocalConditions` (wind: the air's ECI velocity)."""
        return self.environment.conditions(t, state)

    def condition(self, t: float, state: Any, conditions: Any = None) -> F16Condition:
        """The :class:`F16Condition` of ``state`` at ``t``."""
        c = self.conditions(t, state) if conditions is None else conditions
        q = state.orientation
        ux, uy, uz = q.rotate_inverse(state.velocity - c.wind)  # velocity relative to the air, body axes
        rho = c.density
        speed, mach = air_data(ux, uy, uz, rho, c.speed_of_sound)[3::2]
        if speed == 0.0:
            raise zero_airspeed(t)
        alpha, beta = aircraft_angles(ux, uy, uz, speed)
        e = q.rotate_inverse(_new(Vector, (0.0, 0.0, self._omega)))
        p, qr, r = state.angular_velocity
        r_ecef = eci_to_ecef(state.position, t, self._omega)
        latitude, longitude, _ = self.earth.geodetic(r_ecef)
        # euler_angles_ned's rotation, from the latitude and longitude just found (one geodetic
        # conversion instead of two; the same operations, so the same bits)
        ned_to_eci = ecef_to_eci_quaternion(t, self._omega) * self.earth.ned_to_ecef(latitude, longitude)
        roll, pitch, yaw = (ned_to_eci.conjugate() * q).to_euler()
        return F16Condition(
            t=t,
            vt_ft_s=speed / FT,
            alpha_deg=math.degrees(alpha),
            beta_deg=math.degrees(beta),
            p_rad_s=p - e[0],
            q_rad_s=qr - e[1],
            r_rad_s=r - e[2],
            altitude_ft=c.altitude / FT,
            mach=mach,
            qbar_lbf_ft2=dynamic_pressure_of(rho, speed) / _LBF_FT2,
            keas_kt=equivalent_airspeed(speed, rho) / KNOT,
            roll_deg=math.degrees(roll),
            pitch_deg=math.degrees(pitch),
            yaw_deg=math.degrees(yaw),
            latitude_deg=math.degrees(latitude),
            longitude_deg=math.degrees(longitude),
            position_ecef=r_ecef,
        )

    def f16_loads(self, condition: F16Condition, controls: F16Controls) -> F16Loads:
        """:meth:`F16.loads <rigidmotion.daveml.F16.loads>` at a condition and controls (lbf, ft·lbf)."""
        k = condition
        return self.f16.loads(
            vt_ft_s=k.vt_ft_s, alpha_deg=k.alpha_deg, beta_deg=k.beta_deg, p_rad_s=k.p_rad_s,
            q_rad_s=k.q_rad_s, r_rad_s=k.r_rad_s, elevator_deg=controls.elevator_deg,
            aileron_deg=controls.aileron_deg, rudder_deg=controls.rudder_deg, power_pct=controls.power_pct,
            altitude_ft=k.altitude_ft, mach=k.mach, qbar_lbf_ft2=k.qbar_lbf_ft2, cg_pct_mac=self.cg_pct_mac,
        )  # fmt: skip

    def evaluate(self, t: float, state: Any) -> tuple[F16Condition, F16Controls, F16Loads]:
        """The condition, the controller's controls and the loads at ``(t, state)``."""
        condition = self.condition(t, state)
        controls = self.controller.controls(t, condition)
        return condition, controls, self.f16_loads(condition, controls)

    def __call__(self, t: float, state: Any) -> ForceMomentSystem:
        _, _, loads = self.evaluate(t, state)
        return _system(loads.force_body_lbf, loads.moment_cg_ftlbf)

    def aerodynamic_loads(self, t: float, state: Any) -> ForceMomentSystem:
        """The aerodynamic part alone (no thrust), at the CG: the study's ``aero_body*`` columns.

        At t = 0 with ``initial_controls``, the loads of those controls (the class notes).
        """
        if t == 0.0 and self.initial_controls is not None:
            loads = self.f16_loads(self.condition(t, state), self.initial_controls)
        else:
            _, _, loads = self.evaluate(t, state)
        return _system(loads.aero_force_lbf, loads.aero_moment_cg_ftlbf)

    def with_controller(self, controller: F16Controller) -> F16Forces:
        """The same forces flown by another controller (a segment's, :meth:`F16Flight.run`)."""
        return F16Forces(self.f16, self.environment, self.earth, controller, self.cg_pct_mac,
                         initial_controls=self.initial_controls)  # fmt: skip

    def __repr__(self) -> str:
        return f"F16Forces(cg_pct_mac={self.cg_pct_mac!r}, controller={self.controller!r})"


def zero_airspeed(t: float) -> InvalidValueError:
    """The error of an F-16 model evaluated at zero airspeed at time ``t`` (s), on either engine."""
    return InvalidValueError(f"the F-16 model needs a non-zero airspeed; at t = {t!r} s it is 0")


def _system(force_lbf: Any, moment_ftlbf: Any) -> ForceMomentSystem:
    force = _new(Vector, (force_lbf[0] * LBF, force_lbf[1] * LBF, force_lbf[2] * LBF))
    k = LBF * FT
    moment = _new(Vector, (moment_ftlbf[0] * k, moment_ftlbf[1] * k, moment_ftlbf[2] * k))
    return ForceMomentSystem(force, location=_new(Vector, (0.0, 0.0, 0.0)), moment=moment)


class F16Flight(EciFlight):
    """The F-16 in ECI over ``earth``, controlled by ``controller`` (evaluated at every force call).

    Parameters
    ----------
    earth : EarthModel
        A round Earth (the study: :data:`~rigidmotion.earth.NESC_WGS84_EARTH`).
    f16 : F16
    initial : GeodeticInitialState
    controller : F16Controller
    cg_pct_mac : float
        CG position, % MAC (default 25, the study's).
    initial_controls : F16Controls, optional
        The controls before the controller's first output, whose loads are recorded at t = 0
        (:class:`F16Forces`; the check-cases give the trim's).
    atmosphere : Atmosphere, optional
        Default USSA76.
    method : str
        Integration method (default ``"RK4"`` at ``first_step`` 0.01 s: the tables are
        multilinear, so their derivatives jump at every breakpoint and an adaptive
        method's error estimate gains nothing there; see ``docs/verification.md``).
    **options
        Integrator options.
    """

    def __init__(self, earth: EarthModel, f16: F16, initial: GeodeticInitialState, controller: F16Controller,
                 cg_pct_mac: float = 25.0, atmosphere: Atmosphere | None = None, method: str = "RK4",
                 *, initial_controls: F16Controls | None = None, **options: Any) -> None:  # fmt: skip
        if method == "RK4":
            options = {"first_step": STUDY_STEP, **options}
        vehicle = EciVehicle("F-16", f16_inertia(f16, cg_pct_mac))
        super().__init__(earth, vehicle, initial, atmosphere=atmosphere, method=method, **options)
        self.f16 = f16
        self.forces = F16Forces(f16, self.environment, self.earth, controller, cg_pct_mac,  # type: ignore[assignment]
                                initial_controls=initial_controls)

    def segments(self, duration: float) -> tuple[tuple[float, float], ...]:
        """The time intervals flown with constant commands: cut at the controller's ``switch_times``."""
        switches = getattr(getattr(self.forces, "controller", None), "switch_times", None)
        cuts = [t for t in (switches() if switches is not None else ()) if 0.0 < t < duration]
        bounds = [0.0, *cuts, duration]
        return tuple(itertools.pairwise(bounds))

    def placed_controller(self, controller: Any, t: float, position: Any,
                          placed: list[float] | None = None) -> tuple[Any, list[float] | None]:  # fmt: skip
        """``controller`` as flown from the segment boundary ``t`` (s) on, the aircraft at ECI
        ``position`` (m) there, and the placement so far (``placed``, or ``[t, latitude_deg,
        longitude_deg]`` of a line placed now): ``controller.placed(t, latitude_deg, longitude_deg)``
        (a course line placed at its engagement, :class:`~rigidmotion.verify.autopilot.CourseLine`)
        for a controller that has it, with the geodetic position :meth:`F16Forces.condition`
        computes. Both engines call this at their segment boundaries and at the end (a sample at the
        engagement), so they place the line alike; the run's ``metadata["course_line_placed"]``."""
        place = getattr(controller, "placed", None)
        if place is None:
            return controller, placed
        r_ecef = eci_to_ecef(_vector(position), t, self.earth.rotation_rate)
        latitude, longitude, _ = self.earth.geodetic(r_ecef)
        moved = place(t, math.degrees(latitude), math.degrees(longitude))
        if moved is controller:
            return controller, placed
        return moved, [t, moved.course_line.latitude_deg, moved.course_line.longitude_deg]

    def command_steps(self, duration: float, times: list[float]) -> tuple[float, ...]:
        """The controller's ``switch_times`` in ``(0, duration]`` that are sample ``times``: the
        samples of a run that are two-valued (two rows, :meth:`run`)."""
        switches = getattr(getattr(self.forces, "controller", None), "switch_times", None)
        steps = switches() if switches is not None else ()
        return tuple(t for t in steps if 0.0 < t <= duration and is_sample_time(t, times))

    def as_flown_before(self, t: float) -> F16Flight:
        """This flight with the commands held just before ``t`` (s): its controller as flown in the
        segment that ends at ``t`` (``controller.during(start, t)``), for the loads of the left
        limit at a command step (:func:`~.columns.study_columns`); itself for a controller without
        ``during`` (constant commands)."""
        controller = self.forces.controller  # type: ignore[attr-defined]
        during = getattr(controller, "during", None)
        if during is None:
            return self
        switches = getattr(controller, "switch_times", None)
        start = max((s for s in (switches() if switches is not None else ()) if s < t), default=0.0)
        flown = copy.copy(self)
        flown.forces = self.forces.with_controller(during(start, t))  # type: ignore[attr-defined]
        return flown

    def as_flown(self, trajectory: Trajectory) -> F16Flight:
        """This flight with the controller it had at the end of ``trajectory`` (the course line
        placed where :meth:`run` placed it, ``metadata["course_line_placed"]`` = ``[t, latitude,
        longitude]``, deg), for loads recomputed from the samples (:func:`~.columns.study_columns`)."""
        placed = trajectory.metadata.get("course_line_placed")
        if placed is None:
            return self
        t, latitude, longitude = placed
        controller = self.forces.controller.placed(t, latitude, longitude)  # type: ignore[attr-defined]
        flown = copy.copy(self)
        flown.forces = self.forces.with_controller(controller)  # type: ignore[attr-defined]
        return flown

    def run(self, duration: float, sample_interval: float = 0.1, *, engine: str = "auto") -> Trajectory:
        """Fly for ``duration`` s from t = 0, recording every ``sample_interval`` s (and at the end).

        ``engine``: ``"compiled"`` (:func:`~rigidmotion.verify.compiled_f16.run_compiled`: the
        generated model on the compiled engine, the same forces bit for bit per evaluation; under
        1 s for 180 s once compiled (``benchmarks/bench_f16.py``), a cold compile takes minutes),
        ``"python"`` (this method's own loop below), or ``"auto"`` (the default: compiled when
        numba is installed and the flight is one the generated model reproduces, else Python),
        chosen by the library's :func:`~rigidmotion.simulation.engines.choose_engine`;
        ``metadata["engine"]`` says which ran and ``metadata["engine_reason"]`` why, in one line.
        The two loops round differently, so their paths agree to well below the published
        data's print resolution (a test), not bit for bit.

        The flight is integrated in :meth:`segments`: each from the state where the previous
        one ended, by the controller's commands inside it (``controller.during(start, end)``),
        so a command step falls on a step boundary and no Runge-Kutta stage of the steps
        before it sees the new command, nor any stage after it the old one. A controller with
        ``during`` is flown so even in one segment (a flight ending at a command time sees no
        new command), as on the compiled engine.

        **A command step at a sample time gives two samples at that time**
        (:meth:`command_steps`; the :class:`~rigidmotion.simulation.Trajectory` convention of an
        event, the state before and the state after), on both engines: the state is an integral
        and the same in both, but the loads and every output of the controls jump there. The
        first is the left limit (:func:`~.columns.study_columns` gives it the loads of the old
        command, :meth:`as_flown_before`), the second the right limit (the new command's: the
        controller's steps are right-continuous). The published simulators print either side at
        a step (``rigidmotion.verify.compare``'s notes), so both are kept. Each step is also an
        event ``{"name": "command_step", "time": t}`` in ``metadata["events"]``.

        At each boundary (and at the end) :meth:`placed_controller` places a course line due there
        from the state reached (13.4); ``metadata["course_line_placed"]`` says where, for
        :meth:`as_flown`.
        """
        def plan() -> Any:  # called only where numba can run
            from .compiled_f16 import compiled_plan

            return compiled_plan(self)

        choice, compiled = choose_engine(engine, plan)
        if compiled is not None:
            from .compiled_f16 import run_compiled

            return run_compiled(self, duration, sample_interval, plan=compiled, reason=choice.reason)
        duration, times = run_times(duration, sample_interval)
        segments = self.segments(duration)
        controller = self.forces.controller
        if len(segments) == 1 and not hasattr(controller, "during"):
            return Simulation(self.body(), duration, output_times=times, record_steps=False, engine="python",
                              metadata={"engine_reason": choice.reason}).run()  # fmt: skip
        steps = self.command_steps(duration, times)
        state, t_all, rows, placed = self.initial_state(), [], [], None
        for start, end in segments:
            controller, placed = self.placed_controller(controller, start, state.position, placed)
            forces = self.forces.with_controller(controller.during(start, end))  # type: ignore[attr-defined]
            body = RigidBody(state, forces, self.vehicle.inertia, method=self.method, t0=start,
                             gravity=self.earth.gravity, **self.options)  # fmt: skip
            inside = [t for t in times if start <= t <= end]
            part = Simulation(body, end, output_times=inside, record_steps=False).run()
            for i, t in enumerate(part.t.tolist()):
                if (not t_all or t > t_all[-1]) and is_sample_time(t, times):
                    t_all.append(t)
                    rows.append(part.state_at(i))
            if abs(body.time - end) > 1e-9 * max(1.0, end):
                raise InvalidValueError(f"the segment to t = {end!r} s ended at t = {body.time!r} s")
            state = body.state
            repeat_at_step(t_all, rows, end, steps)
        _, placed = self.placed_controller(controller, duration, state.position, placed)  # a sample there
        metadata = {"engine": "python", "engine_reason": choice.reason,
                    "segments": [list(s) for s in segments], "events": step_events(steps)}  # fmt: skip
        if placed is not None:
            metadata["course_line_placed"] = placed
        return Trajectory.from_states(t_all, rows, metadata=metadata)


def _vector(position: Any) -> Vector:
    return position if isinstance(position, Vector) else Vector(*(float(x) for x in position))


def is_sample_time(t: float, times: list[float]) -> bool:
    """Whether ``t`` is one of the ascending sample ``times`` (to 1e-9 relative: the integrator
    reaches an output time by a step that ends there, which may round it by a few ulps)."""
    i = bisect.bisect_left(times, t)
    return any(abs(t - times[j]) <= 1e-9 * max(1.0, abs(times[j])) for j in (i - 1, i) if 0 <= j < len(times))


def repeat_at_step(t_all: list[float], rows: list[Any], end: float, steps: tuple[float, ...]) -> None:
    """At a command step ``end`` (one of ``steps``, :meth:`F16Flight.command_steps`) append the
    right-limit sample: the state is continuous, so it is the left-limit sample just recorded, at
    the same time to the bit (the Python path's next segment starts from the body's state, which
    differs from the recorded sample by rounding: one ulp of the rates at 13.1's step). Both
    engines' loops call it after each segment."""
    if end not in steps:
        return
    if not t_all or abs(t_all[-1] - end) > 1e-9 * max(1.0, end):
        raise InvalidValueError(f"the command step at t = {end!r} s has no sample there to repeat")
    t_all.append(t_all[-1])
    rows.append(rows[-1])


def step_events(steps: tuple[float, ...]) -> list[dict[str, Any]]:
    """The ``metadata["events"]`` of a run's command steps (marked on plots)."""
    return [{"name": "command_step", "time": t} for t in steps]


def run_times(duration: float, sample_interval: float) -> tuple[float, list[float]]:
    """``duration`` checked, and the sample times of a run (:func:`~.flight.sample_times`)."""
    duration = finite_float(duration, "duration")
    interval = finite_float(sample_interval, "sample_interval")
    if duration <= 0.0 or interval <= 0.0:
        raise InvalidValueError(
            f"duration and sample_interval must be > 0, got {duration!r} and {interval!r}"
        )
    return duration, sample_times(duration, interval)


STUDY_STEP = 0.01
"""Fixed integration step of the F-16 flights, s (a tenth of the study's 0.1-s output interval)."""
