"""The F-16 flights on the compiled engine: one generated model module, flown segment by segment.

:func:`compiled_model` writes, with :func:`~rigidmotion.daveml.codegen.cached_module`, one
module in the engine cache folder holding the code generated from ``F16_aero.dml``,
``F16_prop.dml`` and the control law (``f_0``, ``f_1``, ``f_2``) and the model
``f16_model(t, s, p, out)`` of :mod:`rigidmotion.compiled.engine`'s contract, whose text is
:data:`_MODEL` with the law's argument list filled in. The model is
:class:`~rigidmotion.verify.aircraft.F16Forces` in plain floats, step for step:

* the air turns with the Earth (:class:`~rigidmotion.verify.flight.AirMassVelocity` in still
  air, ``omega x r``); body-axis air velocity, ``alpha``, ``beta``, rates relative to the air;
* the altitude of the ECI position (the environment's, :meth:`Ellipsoid.altitude`), latitude and
  longitude of the ECEF one, with :func:`~rigidmotion.earth.geodetic.vermeille` (its source,
  the one implementation, compiled with ``math.sqrt``, ``np.cbrt`` and ``math.atan2`` bound);
* USSA76 (:func:`~rigidmotion.environment.ussa76.ussa76_properties`), Mach, dynamic pressure,
  KEAS;
* the 3-2-1 Euler angles relative to NED: :func:`~rigidmotion.earth.frames.ned_to_ecef_quaternion`
  and :func:`~rigidmotion.earth.frames.ecef_to_eci_quaternion` multiplied out, then
  :meth:`Quaternion.to_euler <rigidmotion.quaternion.Quaternion.to_euler>`'s half-angle sums;
* the control law's inputs (commands of the segment in ``p``, feedback, the lateral deviation of
  a :class:`~rigidmotion.verify.autopilot.CourseLine`), the loads of :meth:`F16.loads
  <rigidmotion.daveml.F16.loads>` and J2 gravity.

The model returns the Python path's forces bit for bit per evaluation (a test); the two RK4
loops round differently, so the paths agree to well below the published print resolution
(a test), not bit for bit. A flight the generated model would not reproduce raises
:class:`~rigidmotion.errors.NotCompilable` (``engine="auto"`` then flies the Python path):
an Earth that is not an ellipsoid with J2 gravity, an atmosphere other than USSA76 with
``outside="raise"``, a wind, or a subclass of ``F16Forces`` or ``F16ControlLaw``.

Left: the formulas are written here in plain floats beside their Python objects (Euler
angles, the NED-to-ECI rotation, air data, the course-line deviation) rather than shared
as one plain-float definition, as :mod:`rigidmotion.bodies.kernels` does.
"""

from __future__ import annotations

import inspect
import math
import re
from typing import Any

import numpy as np

from ..daveml.codegen import cached_module
from ..earth import geodetic
from ..earth.constants import FT, LBF
from ..environment import ConstantWind, J2Gravity, StandardAtmosphere1976
from ..errors import NotCompilable
from ..simulation.trajectory import Trajectory
from .aircraft import KNOT, SEA_LEVEL_DENSITY, F16Flight, F16Forces, is_sample_time, run_times
from .autopilot import F16ControlLaw

__all__ = ["compiled_model", "parameters", "run_compiled"]

# Parameter vector: the Earth, mass properties and F-16 geometry, the course line, then the
# control law's inputs in its argument order (commands of the segment; feedback slots unused),
# then the law's constants (the trim's design point among them).
P_OMEGA, P_A, P_E2, P_B, P_MU, P_RG, P_J2 = 0, 1, 2, 3, 4, 5, 6
P_MASS, P_TENSOR, P_MRC, P_SREF, P_SPAN, P_CHORD = 7, 8, 14, 17, 18, 19
P_LINE = 20  # engaged, lat0 (deg), lon0 (deg), M, N (m), course (rad), offset (ft)
P_INPUTS = 27
_LBF_FT2 = LBF / (FT * FT)
_FEED = {"altMsl": "alt_ft", "Vequiv": "keas", "alpha": "alpha_deg", "beta": "beta_deg",
         "phi": "roll_deg", "theta": "pitch_deg", "psi": "yaw_deg", "pb": "pr", "qb": "qr", "rb": "rr",
         "ownshipN_deg": "lat_deg", "ownshipE_deg": "lon_deg", "latOffset": "lat_offset"}  # fmt: skip

_MODEL = '''
sqrt = math.sqrt
cbrt = np.cbrt
atan2 = math.atan2
_EPS4 = 4.0 * 2.220446049250313e-16

VERMEILLE


@njit
def _latitude_altitude(x, y, z, a, e2, b):
    rho2 = x * x + y * y
    if rho2 == 0.0 and z != 0.0:
        return math.copysign(0.5 * math.pi, z), abs(z) - b
    if z == 0.0 and rho2 > (a * e2) ** 2:
        return 0.0, math.sqrt(rho2) - a
    return _vermeille(rho2, z, a, e2)


@njit
def _wrap(angle):
    if angle > math.pi:
        return angle - 2.0 * math.pi
    if angle <= -math.pi:
        return angle + 2.0 * math.pi
    return angle


@njit
def _euler(w, x, y, z):
    n2 = w * w + x * x + y * y + z * z
    if abs(n2 - 1.0) > _EPS4:
        n = math.sqrt(n2)
        w, x, y, z = w / n, x / n, y / n, z / n
    plus = math.hypot(w + y, x - z)
    minus = math.hypot(w - y, x + z)
    pitch = math.atan2(2.0 * (w * y - x * z), plus * minus)
    if minus <= _EPS4:
        return 0.0, pitch, _wrap(-2.0 * math.atan2(x - z, w + y))
    if plus <= _EPS4:
        return 0.0, pitch, _wrap(2.0 * math.atan2(x + z, w - y))
    half_sum = math.atan2(x + z, w - y)
    half_difference = math.atan2(x - z, w + y)
    return _wrap(half_sum + half_difference), pitch, _wrap(half_sum - half_difference)


@njit
def _deviation_ft(t, p, lat_deg, lon_deg):
    if p[P_LINE] == 0.0:
        return 0.0
    d_lon = (lon_deg - p[P_LINE + 2] + 180.0) % 360.0 - 180.0
    mid = math.radians(0.5 * (lat_deg + p[P_LINE + 1]))
    north = math.radians(lat_deg - p[P_LINE + 1]) * p[P_LINE + 3]
    east = math.radians(d_lon) * p[P_LINE + 4] * math.cos(mid)
    chi = p[P_LINE + 5]
    return (-math.sin(chi) * north + math.cos(chi) * east) / FT - p[P_LINE + 6]


@njit
def f16_model(t, s, p, out):
    w = p[P_OMEGA]
    x, y, z = s[0], s[1], s[2]
    qw, qx, qy, qz = s[6], s[7], s[8], s[9]
    ux, uy, uz = quaternion_rotate(qw, -qx, -qy, -qz, s[3] + w * y, s[4] - w * x, s[5] - 0.0)
    speed = math.sqrt(ux * ux + uy * uy + uz * uz)
    ex, ey, ez = quaternion_rotate(qw, -qx, -qy, -qz, 0.0, 0.0, w)
    pr, qr, rr = s[10] - ex, s[11] - ey, s[12] - ez
    theta = w * t
    c, sn = math.cos(theta), math.sin(theta)
    xe, ye = c * x + sn * y, c * y - sn * x
    a, e2, b = p[P_A], p[P_E2], p[P_B]
    h = _latitude_altitude(x, y, z, a, e2, b)[1]
    lat = _latitude_altitude(xe, ye, z, a, e2, b)[0]
    lon = math.atan2(ye, xe)
    fault = 0.0
    if not -5000.0 <= h <= 86000.0:
        fault = 1.0
        h = min(max(h, -5000.0), 86000.0)
    temperature, pressure, rho, sound, mu = ussa76_properties(h)
    half = 0.5 * theta
    aw, az = math.cos(half), math.sin(half)
    hp = -0.5 * lat - 0.25 * math.pi
    cy, sy = math.cos(hp), math.sin(hp)
    cz, sz = math.cos(0.5 * lon), math.sin(0.5 * lon)
    bw, bx, by, bz = cz * cy, -sz * sy, cz * sy, sz * cy
    nw, nx, ny, nz = aw * bw - az * bz, aw * bx - az * by, aw * by + az * bx, aw * bz + az * bw
    rw = nw * qw + nx * qx + ny * qy + nz * qz
    rx = nw * qx - nx * qw - ny * qz + nz * qy
    ry = nw * qy + nx * qz - ny * qw - nz * qx
    rz = nw * qz - nx * qy + ny * qx - nz * qw
    roll, pitch, yaw = _euler(rw, rx, ry, rz)
    vt = speed / FT
    alpha_deg = math.degrees(math.atan2(uz, ux))
    beta_deg = math.degrees(math.asin(max(-1.0, min(1.0, uy / speed))))
    alt_ft = h / FT
    mach = speed / sound
    qbar = 0.5 * rho * speed * speed / LBF_FT2
    keas = speed * math.sqrt(rho / SEA_LEVEL_DENSITY) / KNOT
    roll_deg, pitch_deg, yaw_deg = math.degrees(roll), math.degrees(pitch), math.degrees(yaw)
    lat_deg, lon_deg = math.degrees(lat), math.degrees(lon)
    lat_offset = _deviation_ft(t, p, lat_deg, lon_deg)
    el, ail, rdr, pwr = f_2(LAW_ARGUMENTS)
    cx, cy_, cz_, cl, cm, cn = f_0(vt, alpha_deg, beta_deg, pr, qr, rr, el, ail, rdr)
    qs = qbar * p[P_SREF]
    fx, fy, fz = qs * cx, qs * cy_, qs * cz_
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


def _vermeille_source() -> str:
    """``earth.geodetic.vermeille``'s source with its three math functions bound to the module's."""
    source = inspect.getsource(geodetic.vermeille)
    signature = r"def vermeille\([^)]*\)[^:]*:"
    source, count = re.subn(signature, "def _vermeille(rho2, z, a, e2):", source, count=1)
    if count != 1:
        raise NotCompilable("earth.geodetic.vermeille changed its signature; update compiled_f16")
    return "@njit\n" + source


def _header() -> str:
    constants = {"P_OMEGA": P_OMEGA, "P_A": P_A, "P_E2": P_E2, "P_B": P_B, "P_MU": P_MU, "P_RG": P_RG,
                 "P_J2": P_J2, "P_MASS": P_MASS, "P_TENSOR": P_TENSOR, "P_MRC": P_MRC, "P_SREF": P_SREF,
                 "P_SPAN": P_SPAN, "P_CHORD": P_CHORD, "P_LINE": P_LINE}  # fmt: skip
    lines = [
        "from rigidmotion.quaternion import quaternion_rotate",
        "from rigidmotion.environment.ussa76 import ussa76_properties",
        "from rigidmotion.environment.gravity import j2_acceleration",
        "from rigidmotion.forcemodels.formulas import arm_moment",
        *(f"{name} = {value}" for name, value in constants.items()),
        f"FT = {FT!r}",
        f"LBF = {LBF!r}",
        f"LBF_FT2 = {_LBF_FT2!r}",
        f"KNOT = {KNOT!r}",
        f"SEA_LEVEL_DENSITY = {SEA_LEVEL_DENSITY!r}",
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


def _constants(law: F16ControlLaw) -> tuple[str, ...]:
    """The law's constants: parameters of the model, not literals, so that one engine serves every
    design point (the trim's ``trimmedAlpha``, ``trimmedTheta``, ``trimmedKEAS``) and gain."""
    model = law.model
    return tuple(v for v in model.order if model.kind(v) == "constant")


def compiled_model(flight: F16Flight) -> Any:
    """The jitted ``f16_model(t, s, p, out)`` of ``flight`` (its F-16 and its control law)."""
    law = _law(flight)
    f16 = flight.forces.f16
    fed = law.fed_back()
    names = law.argument_names
    arguments = [_FEED[name] if name in fed else f"p[{P_INPUTS + i}]" for i, name in enumerate(names)]
    constants = _constants(law)
    arguments += [f"p[{P_INPUTS + len(names) + j}]" for j in range(len(constants))]
    model = _MODEL.replace("VERMEILLE", _vermeille_source()).replace("LAW_ARGUMENTS", ", ".join(arguments))
    functions = [(f16.aero, ("vt", "alpha", "beta", "p", "q", "r", "el", "ail", "rdr"),
                  ("cx", "cy", "cz", "cl", "cm", "cn")),
                 (f16.prop, ("PWR", "ALT", "RMACH"), ("FEX", "FEY", "FEZ", "TEL", "TEM", "TEN")),
                 (law.model, (*names, *constants), ("el", "ail", "rdr", "PWR"))]  # fmt: skip
    return cached_module(functions, extra=_header() + model).f16_model


def parameters(flight: F16Flight, start: float, end: float) -> np.ndarray:
    """The parameter vector of ``flight``'s model for the segment ``(start, end)``."""
    earth = flight.forces.earth
    ellipsoid = getattr(earth, "ellipsoid", None)
    gravity = earth.gravity
    if ellipsoid is None or type(gravity) is not J2Gravity:
        raise NotCompilable(f"the compiled F-16 flies over an ellipsoid with J2 gravity, not {earth!r}")
    law = _law(flight).during(start, end)
    f16 = flight.forces.f16
    m = f16.mass_properties(flight.forces.cg_pct_mac)
    t = flight.vehicle.inertia.tensor_tuple
    constants = _constants(law)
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
    p[start : start + len(constants)] = [law.model.variables[c].initial_value for c in constants]
    return p


def run_compiled(flight: F16Flight, duration: float, sample_interval: float = 0.1) -> Trajectory:
    """:meth:`F16Flight.run` on the compiled engine (the same segments, RK4 at the flight's step)."""
    from ..compiled.api import simulate_compiled

    if flight.method != "RK4":
        raise NotCompilable(f"the compiled F-16 flies RK4 at a fixed step, not {flight.method!r}")
    duration, times = run_times(duration, sample_interval)
    model = compiled_model(flight)
    s = flight.initial_state()
    state = np.array([*s.position, *s.velocity, *s.orientation, *s.angular_velocity], dtype=np.float64)
    t_all: list[float] = []
    rows: list[np.ndarray] = []
    for start, end in flight.segments(duration):
        inside = [t for t in times if start < t < end]
        result = simulate_compiled(model, state, parameters(flight, start, end), end, t0=start, method="RK4",
                                   dt=flight.options["first_step"], output_times=inside or None,
                                   record_steps=False)  # fmt: skip
        for t, row in zip(result.t.tolist(), result.states, strict=True):
            if (not t_all or t > t_all[-1] + 1e-9) and is_sample_time(t, times):
                t_all.append(t)
                rows.append(row)
        state = result.states[-1].copy()
    s = np.array(rows)
    segments = [list(x) for x in flight.segments(duration)]
    return Trajectory(t_all, s[:, 0:3], s[:, 3:6], s[:, 6:10], s[:, 10:13],
                      metadata={"engine": "compiled", "segments": segments})  # fmt: skip
