"""The F-16 flights on the compiled engine: one generated model module, flown segment by segment.

:func:`compiled_model` writes, with :func:`~rigidmotion.daveml.codegen.cached_module`, one
module in the engine cache folder holding the code generated from ``F16_aero.dml``,
``F16_prop.dml`` and the control law (``f_0``, ``f_1``, ``f_2``) and the model
``f16_model(t, s, p, out)`` of :mod:`rigidmotion.compiled.engine`'s contract, whose text is
:data:`_MODEL` with the law's argument list filled in. The model is
:class:`~rigidmotion.verify.aircraft.F16Forces` in plain floats, step for step, and every
formula in it is the one the Python path runs, called, not copied (numba compiles the
plain-float functions registered in :mod:`rigidmotion.compiled._jit`):

* the air turns with the Earth (:class:`~rigidmotion.verify.flight.AirMassVelocity` in still
  air, ``omega x r``: :func:`~rigidmotion.earth.frames.earth_rotation_velocity`); body-axis air
  velocity (:func:`~rigidmotion.quaternion.quaternion_rotate`), rates relative to the air;
* the altitude of the ECI position (the environment's, :meth:`Ellipsoid.altitude`), latitude and
  longitude of the ECEF one (:func:`~rigidmotion.earth.frames.rotate_eci_to_ecef`):
  :func:`~rigidmotion.earth.geodetic.latitude_altitude`, the Ellipsoid's own;
* USSA76 (:func:`~rigidmotion.environment.ussa76.ussa76_properties`); speed and Mach
  (:func:`~rigidmotion.forcemodels.formulas.air_data`), ``alpha``, ``beta``
  (:func:`~rigidmotion.aero.aircraft_angles`), dynamic pressure
  (:func:`~rigidmotion.aero.dynamic_pressure_of`), KEAS
  (:func:`~rigidmotion.aero.equivalent_airspeed`);
* the 3-2-1 Euler angles relative to NED: :func:`~rigidmotion.earth.frames.ecef_to_eci_rotation`
  times :func:`~rigidmotion.earth.frames.ned_to_ecef_rotation`
  (:func:`~rigidmotion.quaternion.quaternion_multiply`), conjugated onto the attitude, then
  :func:`~rigidmotion.quaternion.quaternion_to_euler`;
* the control law's inputs (commands of the segment in ``p``, feedback, the lateral deviation of
  a :class:`~rigidmotion.verify.autopilot.CourseLine`:
  :func:`~rigidmotion.earth.navigation.rhumb_line_offset`), the loads of :meth:`F16.loads
  <rigidmotion.daveml.F16.loads>` (:func:`~rigidmotion.forcemodels.formulas.arm_moment`) and
  J2 gravity (:func:`~rigidmotion.environment.gravity.j2_acceleration`).

The law's constants (the trim's design point among them) are parameters, not literals, as on
the Python path (:attr:`F16ControlLaw.constant_names
<rigidmotion.verify.autopilot.F16ControlLaw.constant_names>`): one module serves every trim.

The model returns the Python path's forces bit for bit per evaluation (a test); the two RK4
loops round differently, so the paths agree to well below the published print resolution
(a test), not bit for bit. Faults are the Python path's errors: an altitude outside USSA76
(fault 1) the compiled engine's :class:`~rigidmotion.errors.ModelFaultError`, zero airspeed
(fault :data:`FAULT_ZERO_AIRSPEED`) the same
:class:`~rigidmotion.errors.InvalidValueError` as :meth:`F16Forces.condition
<rigidmotion.verify.aircraft.F16Forces.condition>`'s. A flight the generated model would
not reproduce raises :class:`~rigidmotion.errors.NotCompilable` from :func:`compiled_plan`
(``engine="auto"`` then flies the Python path, :func:`~rigidmotion.simulation.engines.choose_engine`
saying why): a method other than RK4, an Earth that is not an ellipsoid with J2 gravity, an
atmosphere other than USSA76 with ``outside="raise"``, a wind, or a subclass of ``F16Forces``
or ``F16ControlLaw``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..daveml.codegen import cached_module
from ..earth.constants import FT, LBF
from ..environment import ConstantWind, J2Gravity, StandardAtmosphere1976
from ..errors import ModelFaultError, NotCompilable
from ..simulation.trajectory import Trajectory
from .aircraft import (
    KNOT,
    F16Flight,
    F16Forces,
    is_sample_time,
    repeat_at_step,
    run_times,
    step_events,
    zero_airspeed,
)
from .autopilot import F16ControlLaw

__all__ = ["FAULT_ZERO_AIRSPEED", "compiled_model", "compiled_plan", "parameters", "run_compiled"]

# Parameter vector: the Earth, mass properties and F-16 geometry, the course line, then the
# control law's inputs in its argument order (commands of the segment; feedback slots unused),
# then the law's constants (the trim's design point among them).
P_OMEGA, P_A, P_E2, P_B, P_MU, P_RG, P_J2 = 0, 1, 2, 3, 4, 5, 6
P_MASS, P_TENSOR, P_MRC, P_SREF, P_SPAN, P_CHORD = 7, 8, 14, 17, 18, 19
P_LINE = 20  # engaged, lat0 (deg), lon0 (deg), M, N (m), course (rad), offset (ft)
P_INPUTS = 27
FAULT_ZERO_AIRSPEED = 2.0
"""The model's fault code at zero airspeed (1 is an altitude outside USSA76's range)."""
_LBF_FT2 = LBF / (FT * FT)
_FEED = {"altMsl": "alt_ft", "Vequiv": "keas", "alpha": "alpha_deg", "beta": "beta_deg",
         "phi": "roll_deg", "theta": "pitch_deg", "psi": "yaw_deg", "pb": "pr", "qb": "qr", "rb": "rr",
         "ownshipN_deg": "lat_deg", "ownshipE_deg": "lon_deg", "latOffset": "lat_offset"}  # fmt: skip

_MODEL = '''
@njit
def f16_model(t, s, p, out):
    w = p[P_OMEGA]
    x, y, z = s[0], s[1], s[2]
    qw, qx, qy, qz = s[6], s[7], s[8], s[9]
    # v - (omega x r): the velocity relative to the air turning with the Earth, in body axes
    ax, ay, az = earth_rotation_velocity(w, x, y)
    ux, uy, uz = quaternion_rotate(qw, -qx, -qy, -qz, s[3] - ax, s[4] - ay, s[5] - az)
    ex, ey, ez = quaternion_rotate(qw, -qx, -qy, -qz, 0.0, 0.0, w)
    pr, qr, rr = s[10] - ex, s[11] - ey, s[12] - ez
    theta = w * t
    xe, ye, ze = rotate_eci_to_ecef(theta, x, y, z)
    a, e2, b = p[P_A], p[P_E2], p[P_B]
    h = latitude_altitude(x, y, z, a, e2, b)[1]
    lat = latitude_altitude(xe, ye, ze, a, e2, b)[0]
    lon = math.atan2(ye, xe)
    fault = 0.0
    if not -5000.0 <= h <= 86000.0:  # outside USSA76 (or NaN: within a e^2 of the centre)
        fault = 1.0
        h = min(max(h, -5000.0), 86000.0) if h == h else 0.0
    temperature, pressure, rho, sound, mu = ussa76_properties(h)
    speed, mach = air_data(ux, uy, uz, rho, sound)[3::2]
    if speed == 0.0:
        for i in range(22):
            out[i] = 0.0
        out[22] = FAULT_ZERO_AIRSPEED
        return
    alpha, beta = aircraft_angles(ux, uy, uz, speed)
    aw, ax, ay, az = ecef_to_eci_rotation(theta)
    bw, bx, by, bz = ned_to_ecef_rotation(lat, lon)
    nw, nx, ny, nz = quaternion_multiply(aw, ax, ay, az, bw, bx, by, bz)
    rw, rx, ry, rz = quaternion_multiply(nw, -nx, -ny, -nz, qw, qx, qy, qz)
    roll, pitch, yaw = quaternion_to_euler(rw, rx, ry, rz)
    vt = speed / FT
    alpha_deg, beta_deg = math.degrees(alpha), math.degrees(beta)
    alt_ft = h / FT
    qbar = dynamic_pressure_of(rho, speed) / LBF_FT2
    keas = equivalent_airspeed(speed, rho) / KNOT
    roll_deg, pitch_deg, yaw_deg = math.degrees(roll), math.degrees(pitch), math.degrees(yaw)
    lat_deg, lon_deg = math.degrees(lat), math.degrees(lon)
    lat_offset = 0.0
    if p[P_LINE] != 0.0:
        right = rhumb_line_offset(lat_deg, lon_deg, p[P_LINE + 1], p[P_LINE + 2], p[P_LINE + 3],
                                  p[P_LINE + 4], p[P_LINE + 5])
        lat_offset = right / FT - p[P_LINE + 6]
    el, ail, rdr, pwr = f_2(LAW_ARGUMENTS)
    cx, cy, cz, cl, cm, cn = f_0(vt, alpha_deg, beta_deg, pr, qr, rr, el, ail, rdr)
    qs = qbar * p[P_SREF]
    fx, fy, fz = qs * cx, qs * cy, qs * cz
    lx, my, nz_ = qs * p[P_SPAN] * cl, qs * p[P_CHORD] * cm, qs * p[P_SPAN] * cn
    tx, ty, tz = arm_moment(p[P_MRC], p[P_MRC + 1], p[P_MRC + 2], fx, fy, fz)
    fex, fey, fez, tel, tem, ten = f_1(pwr, alt_ft, mach)
    k = LBF * FT
    out[0], out[1], out[2] = (fx + fex) * LBF, (fy + fey) * LBF, (fz + fez) * LBF
    out[3], out[4], out[5] = ((lx + tx) + tel) * k, ((my + ty) + tem) * k, ((nz_ + tz) + ten) * k
    out[6], out[7], out[8] = j2_acceleration(p[P_MU], p[P_RG], p[P_J2], x, y, z)
    out[9] = p[P_MASS]
    for i in range(6):
        out[10 + i] = p[P_TENSOR + i]
        out[16 + i] = 0.0
    out[22] = fault
'''


def _header() -> str:
    constants = {"P_OMEGA": P_OMEGA, "P_A": P_A, "P_E2": P_E2, "P_B": P_B, "P_MU": P_MU, "P_RG": P_RG,
                 "P_J2": P_J2, "P_MASS": P_MASS, "P_TENSOR": P_TENSOR, "P_MRC": P_MRC, "P_SREF": P_SREF,
                 "P_SPAN": P_SPAN, "P_CHORD": P_CHORD, "P_LINE": P_LINE}  # fmt: skip
    lines = [
        "from rigidmotion.aero import aircraft_angles, dynamic_pressure_of, equivalent_airspeed",
        "from rigidmotion.earth.frames import (earth_rotation_velocity, ecef_to_eci_rotation, "
        "ned_to_ecef_rotation, rotate_eci_to_ecef)",
        "from rigidmotion.earth.geodetic import latitude_altitude",
        "from rigidmotion.earth.navigation import rhumb_line_offset",
        "from rigidmotion.environment.gravity import j2_acceleration",
        "from rigidmotion.environment.ussa76 import ussa76_properties",
        "from rigidmotion.forcemodels.formulas import air_data, arm_moment",
        "from rigidmotion.quaternion import quaternion_multiply, quaternion_rotate, quaternion_to_euler",
        *(f"{name} = {value}" for name, value in constants.items()),
        f"FAULT_ZERO_AIRSPEED = {FAULT_ZERO_AIRSPEED!r}",
        f"FT = {FT!r}",
        f"LBF = {LBF!r}",
        f"LBF_FT2 = {_LBF_FT2!r}",
        f"KNOT = {KNOT!r}",
    ]
    return "\n".join(lines) + "\n"


def _law(flight: F16Flight) -> F16ControlLaw:
    """The flight's control law, refused unless the generated model is exactly what the Python
    path flies: the F16Forces and F16ControlLaw classes themselves (a subclass may override
    what the generated code cannot see), still air turning with the Earth (the model has no
    wind), and USSA76 that refuses altitudes outside its range (the model's fault)."""
    forces = flight.forces
    if type(forces) is not F16Forces:
        raise NotCompilable(f"the compiled F-16 flies F16Forces itself, not {type(forces).__name__}")
    law = forces.controller
    if type(law) is not F16ControlLaw:
        raise NotCompilable(f"the controller {law!r} is not an F16ControlLaw (a subclass is not compiled)")
    wind = getattr(forces.environment.wind, "wind_ned", None)
    if type(wind) is not ConstantWind or any(wind.vector):
        raise NotCompilable(f"the compiled F-16 flies in still air, not in the wind {wind!r}")
    atmosphere = forces.environment.atmosphere
    if type(atmosphere) is not StandardAtmosphere1976 or atmosphere.outside != "raise":
        raise NotCompilable(f"the compiled F-16 flies in USSA76 with outside='raise', not {atmosphere!r}")
    return law


def compiled_model(flight: F16Flight) -> Any:
    """The jitted ``f16_model(t, s, p, out)`` of ``flight`` (its F-16 and its control law)."""
    law = _law(flight)
    f16 = flight.forces.f16
    fed = law.fed_back()
    names = law.argument_names
    arguments = [_FEED[name] if name in fed else f"p[{P_INPUTS + i}]" for i, name in enumerate(names)]
    constants = law.constant_names
    arguments += [f"p[{P_INPUTS + len(names) + j}]" for j in range(len(constants))]
    model = _MODEL.replace("LAW_ARGUMENTS", ", ".join(arguments))
    functions = [(f16.aero, ("vt", "alpha", "beta", "p", "q", "r", "el", "ail", "rdr"),
                  ("cx", "cy", "cz", "cl", "cm", "cn")),
                 (f16.prop, ("PWR", "ALT", "RMACH"), ("FEX", "FEY", "FEZ", "TEL", "TEM", "TEN")),
                 (law.model, (*names, *constants), ("el", "ail", "rdr", "PWR"))]  # fmt: skip
    return cached_module(functions, extra=_header() + model).f16_model


def _earth(flight: F16Flight) -> tuple[Any, Any, Any]:
    """``(earth, ellipsoid, gravity)``, refused unless an ellipsoid with J2 gravity (the model's)."""
    earth = flight.forces.earth
    ellipsoid = getattr(earth, "ellipsoid", None)
    gravity = earth.gravity
    if ellipsoid is None or type(gravity) is not J2Gravity:
        raise NotCompilable(f"the compiled F-16 flies over an ellipsoid with J2 gravity, not {earth!r}")
    return earth, ellipsoid, gravity


def compiled_plan(flight: F16Flight) -> Any:
    """What :func:`run_compiled` flies (the jitted model), or :class:`~rigidmotion.errors.NotCompilable`
    saying why the generated model would not reproduce ``flight`` (the module notes): the ``build``
    of :func:`~rigidmotion.simulation.engines.choose_engine` in :meth:`F16Flight.run
    <rigidmotion.verify.aircraft.F16Flight.run>`."""
    if flight.method != "RK4":
        raise NotCompilable(f"the compiled F-16 flies RK4 at a fixed step, not {flight.method!r}")
    _earth(flight)
    return compiled_model(flight)


def parameters(flight: F16Flight, start: float, end: float, law: F16ControlLaw | None = None) -> np.ndarray:
    """The parameter vector of ``flight``'s model for the segment ``(start, end)``, flown by
    ``law`` (default the flight's; :func:`run_compiled` gives it placed,
    :meth:`F16Flight.placed_controller`)."""
    earth, ellipsoid, gravity = _earth(flight)
    law = (_law(flight) if law is None else law).during(start, end)
    f16 = flight.forces.f16
    m = f16.mass_properties(flight.forces.cg_pct_mac)
    t = flight.vehicle.inertia.tensor_tuple
    constants = law.constant_values
    p = np.zeros(P_INPUTS + len(law.argument_names) + len(constants))
    p[P_OMEGA] = earth.rotation_rate
    p[P_A], p[P_E2] = ellipsoid.semi_major_axis, ellipsoid.eccentricity_squared
    p[P_B] = ellipsoid.semi_minor_axis
    p[P_MU], p[P_RG], p[P_J2] = gravity.mu, gravity.radius, gravity.j2
    p[P_MASS] = flight.vehicle.inertia.mass
    p[P_TENSOR : P_TENSOR + 6] = t[0], t[1], t[2], t[4], t[5], t[8]
    p[P_MRC : P_MRC + 3] = -m["cg_forward_of_mrc_ft"], -m["cg_right_of_mrc_ft"], -m["cg_below_mrc_ft"]
    p[P_SREF], p[P_SPAN], p[P_CHORD] = f16.wing_area_ft2, f16.span_ft, f16.chord_ft
    line = law.course_line
    if line is not None and line.engaged_at is None:
        p[P_LINE : P_LINE + 7] = (1.0, line.latitude_deg, line.longitude_deg, *line.radii,
                                  math.radians(line.course_deg), line.offset_ft)  # fmt: skip
    values, fed = law.held_inputs(), law.fed_back()
    for i, name in enumerate(law.argument_names):
        if name not in fed:
            p[P_INPUTS + i] = values[name]
    start = P_INPUTS + len(law.argument_names)
    p[start : start + len(constants)] = constants
    return p


def run_compiled(flight: F16Flight, duration: float, sample_interval: float = 0.1, *, plan: Any = None,
                 reason: str = "numba") -> Trajectory:  # fmt: skip
    """:meth:`F16Flight.run` on the compiled engine (the same segments, RK4 at the flight's step).

    ``plan`` is :func:`compiled_plan`'s (made here when None); ``reason`` goes into
    ``metadata["engine_reason"]`` (the engine choice's). Zero airspeed raises the Python path's
    :class:`~rigidmotion.errors.InvalidValueError`, at the time of the stage that met it.
    """
    from ..compiled.api import simulate_compiled

    model = compiled_plan(flight) if plan is None else plan
    duration, times = run_times(duration, sample_interval)
    s = flight.initial_state()
    state = np.array([*s.position, *s.velocity, *s.orientation, *s.angular_velocity], dtype=np.float64)
    t_all: list[float] = []
    rows: list[np.ndarray] = []
    law, placed = _law(flight), None
    steps = flight.command_steps(duration, times)
    for start, end in flight.segments(duration):
        law, placed = flight.placed_controller(law, start, state[0:3], placed)
        inside = [t for t in times if start < t < end]
        try:
            result = simulate_compiled(model, state, parameters(flight, start, end, law), end, t0=start,
                                       method="RK4", dt=flight.options["first_step"],
                                       output_times=inside or None, record_steps=False)  # fmt: skip
        except ModelFaultError as exc:
            if getattr(exc, "code", None) == FAULT_ZERO_AIRSPEED:
                raise zero_airspeed(exc.t) from None
            raise
        for t, row in zip(result.t.tolist(), result.states, strict=True):
            if (not t_all or t > t_all[-1] + 1e-9) and is_sample_time(t, times):
                t_all.append(t)
                rows.append(row)
        state = result.states[-1].copy()
        repeat_at_step(t_all, rows, end, steps)
    _, placed = flight.placed_controller(law, duration, state[0:3], placed)  # a sample at the step
    s = np.array(rows)
    segments = [list(x) for x in flight.segments(duration)]
    metadata = {"engine": "compiled", "engine_reason": reason, "segments": segments,
                "events": step_events(steps)}  # fmt: skip
    if placed is not None:
        metadata["course_line_placed"] = placed
    return Trajectory(t_all, s[:, 0:3], s[:, 3:6], s[:, 6:10], s[:, 10:13], metadata=metadata)
