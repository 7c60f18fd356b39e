"""Trim of the F-16: steady, straight and level flight, solved with :mod:`scipy.optimize`.

:func:`trim_level_flight` finds the angle of attack, elevator and power lever angle
(``pitch = alpha``: wings level, no sideslip, zero flight-path angle) at which the
aircraft flown by :class:`~rigidmotion.verify.aircraft.F16Flight` over a round, rotating
Earth holds its speed, its course and its height: it solves, with
:func:`scipy.optimize.least_squares` (three equations, three unknowns, so a root),

* ``d(v_ned)/dt . course = 0`` (no along-track acceleration),
* ``d(v_ned)/dt . down = 0`` (no vertical acceleration),
* ``dq/dt = 0`` (no pitch acceleration),

where ``v_ned`` is the velocity relative to the Earth in the moving local NED axes and
its rate is the derivative along the equations of motion themselves (the body's
:meth:`~rigidmotion.RigidBody.derivative`; no second copy of the dynamics). The body
turns with the local level frame: its rates relative to the Earth are the transport rate
of the NED axes, ``w_en = (v_E / (N + h), -v_N / (M + h), -v_E tan(lat) / (N + h))``
(M and N the meridian and prime-vertical radii of curvature; Titterton & Weston,
*Strapdown Inertial Navigation Technology*, 2nd ed., eq. 3.72), so the attitude relative
to NED stays constant. The lateral residuals (cross-track acceleration, ``dp/dt`` and
``dr/dt``, which the Coriolis force makes small but non-zero with wings level) are
reported, not trimmed.

``d(v_ned)/dt`` is the central difference of ``v_ned(t, r, v)`` along the tangent
``(1, dr/dt, dv/dt)``: it is the exact derivative plus ``h^2/6`` times the third
derivative of ``v_ned`` along that line, which for h = 0.05 s is below 1e-12 m/s^2
(the curvature terms are of order ``V^3 / R^2``).

:func:`flat_earth_trim` is the textbook balance the F-16 package's README was produced
with ("constant 32.174 ft/s^2 gravity"): body-axis forces and pitching moment at zero
rates over a flat, non-rotating Earth, ``X + T = m g sin(theta)``, ``Z = -m g cos(theta)``,
``M = 0`` with ``theta = alpha``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..daveml.f16 import F16
from ..earth.constants import FT, LBF
from ..earth.models import EarthModel
from ..earth.navigation import velocity_ned
from ..environment import StandardAtmosphere1976
from ..environment.atmosphere import Atmosphere
from ..errors import InvalidValueError, TrimError, UnknownNameError
from ..quaternion import Quaternion
from ..vector import Vector
from .aircraft import F16Controls, F16Flight, FixedControls
from .flight import GeodeticInitialState

__all__ = ["LEVEL_FRAMES", "F16Trim", "flat_earth_trim", "transport_rate_ned", "trim_level_flight"]

_FD_STEP = 0.05  # s, central difference of v_ned (see the module notes)
_START = (2.5, -3.0, 15.0)  # alpha (deg), elevator (deg), power (%): near the package's trim


@dataclass(frozen=True)
class F16Trim:
    """A trimmed flight condition.

    Attributes
    ----------
    alpha_deg, elevator_deg, power_pct : float
        The solution (pitch attitude = alpha).
    controls : F16Controls
    initial : GeodeticInitialState | None
        The trimmed initial state (None for :func:`flat_earth_trim`).
    residuals : dict
        Residual accelerations at the solution: ``along_track``, ``cross_track`` and
        ``down`` (m/s^2), ``p_dot``, ``q_dot``, ``r_dot`` (rad/s^2).
    nfev : int
        Residual evaluations used by the solver.
    """

    alpha_deg: float
    elevator_deg: float
    power_pct: float
    controls: F16Controls
    initial: GeodeticInitialState | None
    residuals: dict[str, float]
    nfev: int

    @property
    def long_stick(self) -> float:
        """The ``F16_control.dml`` longitudinal stick of this elevator: ``el = -25 stick`` (fraction)."""
        return -self.elevator_deg / 25.0

    @property
    def throttle(self) -> float:
        """The ``F16_control.dml`` throttle of this power lever angle: ``PWR = 100 throttle`` (fraction)."""
        return self.power_pct / 100.0


def transport_rate_ned(earth: EarthModel, latitude: float, altitude: float, v_ned: Vector) -> Vector:
    """Rotation rate of the local NED axes relative to the Earth, NED components (rad/s).

    See the module notes; for a sphere M = N = R.

    >>> from rigidmotion.earth import SPHERICAL_EARTH as e
    >>> w = transport_rate_ned(e, 0.0, 0.0, Vector(0.0, 1000.0, 0.0))
    >>> round(w.x * e.radius, 12), w.y
    (1000.0, -0.0)
    """
    ellipsoid = earth.ellipsoid  # type: ignore[attr-defined]
    a, f = ellipsoid.semi_major_axis, ellipsoid.flattening
    e2 = f * (2.0 - f)
    s = math.sin(latitude)
    w = 1.0 - e2 * s * s
    n = a / math.sqrt(w)
    m = a * (1.0 - e2) / (w * math.sqrt(w))
    vn, ve, _ = v_ned
    return Vector(ve / (n + altitude), -vn / (m + altitude), -ve * math.tan(latitude) / (n + altitude))


LEVEL_FRAMES = ("ned", "great_circle")
"""How the trimmed body turns: with the local NED axes, or with a level frame carried along a great circle."""


def _level_initial(earth: EarthModel, *, latitude: float, longitude: float, altitude: float, speed: float,
                   course: float, alpha: float, level_frame: str) -> GeodeticInitialState:  # fmt: skip
    v_ned = Vector(speed * math.cos(course), speed * math.sin(course), 0.0)
    body_to_ned = Quaternion.from_euler(0.0, alpha, course)
    w_en = transport_rate_ned(earth, latitude, altitude, v_ned)
    if level_frame == "great_circle":  # no turn about the vertical: only the NED axes' azimuth rate differs
        w_en = Vector(w_en.x, w_en.y, 0.0)
    rates = body_to_ned.rotate_inverse(w_en)
    return GeodeticInitialState(latitude=latitude, longitude=longitude, altitude=altitude, velocity_ned=v_ned,
                                pitch=alpha, yaw=course, body_rates=rates, rates_frame="earth")  # fmt: skip


def _residuals(flight: F16Flight, course: float, level_frame: str = "ned") -> dict[str, float]:
    """The residual accelerations of ``flight`` at t = 0 (see the module notes).

    They are measured in the level frame the body follows: in the NED axes, or, for
    ``"great_circle"``, in a frame that does not turn with them about the vertical, which adds
    ``w_en,down V`` to the cross-track rate (the NED axes turn under a straight flight).
    """
    earth, body = flight.earth, flight.body()
    state = flight.initial_state()
    d = body.derivative(0.0, state)
    h = _FD_STEP
    r, v, dr, dv = state.position, state.velocity, d.velocity, d.acceleration
    ahead = velocity_ned(earth, h, r + dr * h, v + dv * h)
    behind = velocity_ned(earth, -h, r - dr * h, v - dv * h)
    a = (ahead - behind) * (0.5 / h)
    c, s = math.cos(course), math.sin(course)
    p_dot, q_dot, r_dot = d.angular_acceleration
    cross = -s * a[0] + c * a[1]
    if level_frame == "great_circle":
        initial = flight.initial
        w_down = transport_rate_ned(earth, initial.latitude, initial.altitude, initial.velocity_ned).z
        cross += w_down * initial.velocity_ned.norm()
    return {
        "along_track": c * a[0] + s * a[1],
        "cross_track": cross,
        "down": a[2],
        "p_dot": p_dot,
        "q_dot": q_dot,
        "r_dot": r_dot,
    }


def trim_level_flight(f16: F16, earth: EarthModel, *, latitude: float, longitude: float, altitude: float,
                      speed: float, course: float, cg_pct_mac: float = 25.0,
                      atmosphere: Atmosphere | None = None, level_frame: str = "ned") -> F16Trim:  # fmt: skip
    """Trim the F-16 for steady, straight and level flight over ``earth`` (SI units, radians).

    Parameters
    ----------
    latitude, longitude, altitude : float
        Geodetic, rad and m.
    speed : float
        Speed relative to the Earth (the true airspeed in still air), m/s.
    course : float
        True course, rad clockwise from north.
    level_frame : {"ned", "great_circle"}
        The body's rates relative to the Earth: those of the local NED axes (default; the
        attitude relative to NED stays constant, as in the study's ``sim_05``), or those of a
        level frame carried along the great circle, without the NED axes' turn about the
        vertical, ``-v_E tan(lat) / (N + h)``: straight flight, the only sensible choice near a
        pole, where the NED axes spin (0.1 rad/s at 3 nm from the pole at 335 kt).

    Raises
    ------
    TrimError
        When the solver does not bring the residuals to round-off level.
    """
    if not speed > 0.0:
        raise InvalidValueError(f"speed must be > 0 m/s, got {speed!r}")
    if level_frame not in LEVEL_FRAMES:
        raise UnknownNameError(f"level_frame must be one of {list(LEVEL_FRAMES)}, got {level_frame!r}")
    position = {"latitude": latitude, "longitude": longitude, "altitude": altitude, "speed": speed,
                "course": course}  # fmt: skip

    def flight_at(x: np.ndarray) -> F16Flight:
        initial = _level_initial(earth, alpha=math.radians(x[0]), level_frame=level_frame, **position)
        controls = FixedControls(F16Controls(elevator_deg=x[1], power_pct=x[2]))
        return F16Flight(earth, f16, initial, controls, cg_pct_mac, atmosphere)

    def fun(x: np.ndarray) -> list[float]:
        res = _residuals(flight_at(x), course, level_frame)
        return [res["along_track"], res["down"], res["q_dot"]]

    solution = _solve(fun)
    flight = flight_at(solution.x)
    residuals = _residuals(flight, course, level_frame)
    _check(solution, [residuals["along_track"], residuals["down"], residuals["q_dot"]])
    alpha, elevator, power = (float(v) for v in solution.x)
    return F16Trim(alpha, elevator, power, F16Controls(elevator_deg=elevator, power_pct=power),
                   flight.initial, residuals, int(solution.nfev))  # fmt: skip


def flat_earth_trim(f16: F16, *, altitude_ft: float, airspeed_ft_s: float, gravity_ft_s2: float = 32.174,
                    cg_pct_mac: float = 25.0, atmosphere: Atmosphere | None = None) -> F16Trim:  # fmt: skip
    """The flat-Earth, constant-gravity trim (English units, as the package's README gives it).

    The atmosphere (default USSA76) is evaluated at ``altitude_ft``.
    """
    atmosphere = StandardAtmosphere1976() if atmosphere is None else atmosphere
    _, _, density, sound, _ = atmosphere.properties(altitude_ft * FT)
    speed = airspeed_ft_s * FT
    qbar = 0.5 * density * speed * speed / (LBF / FT**2)
    mach = speed / sound
    mass = f16.mass_properties(cg_pct_mac)["mass_slug"]
    iyy = f16.mass_properties(cg_pct_mac)["Iyy_slugft2"]
    g = gravity_ft_s2

    def balance(x: np.ndarray) -> dict[str, float]:
        loads = f16.loads(
            vt_ft_s=airspeed_ft_s, alpha_deg=x[0], beta_deg=0.0, p_rad_s=0.0, q_rad_s=0.0, r_rad_s=0.0,
            elevator_deg=x[1], aileron_deg=0.0, rudder_deg=0.0, power_pct=x[2], altitude_ft=altitude_ft,
            mach=mach, qbar_lbf_ft2=qbar, cg_pct_mac=cg_pct_mac,
        )  # fmt: skip
        theta = math.radians(x[0])
        fx, fy, fz = loads.force_body_lbf
        ml, mm, mn = loads.moment_cg_ftlbf
        # body-axis accelerations (ft/s^2) with theta = alpha: along the velocity, normal to it
        ax, az = fx / mass - g * math.sin(theta), fz / mass + g * math.cos(theta)
        c, s = math.cos(theta), math.sin(theta)
        return {"along_track": (c * ax + s * az) * FT, "cross_track": fy / mass * FT,
                "down": (-s * ax + c * az) * FT, "p_dot": 0.0 if ml == 0.0 else math.nan, "q_dot": mm / iyy,
                "r_dot": 0.0 if mn == 0.0 else math.nan}  # fmt: skip

    def fun(x: np.ndarray) -> list[float]:
        r = balance(x)
        return [r["along_track"], r["down"], r["q_dot"]]

    solution = _solve(fun)
    residuals = balance(solution.x)
    _check(solution, fun(solution.x))
    if math.isnan(residuals["p_dot"]) or math.isnan(residuals["r_dot"]):  # balance() marks them
        raise TrimError(
            "the flat-Earth trim balances the longitudinal axes only, but the rolling or yawing moment "
            f"is not zero at zero aileron and rudder (alpha, elevator, power = {list(solution.x)})"
        )
    alpha, elevator, power = (float(v) for v in solution.x)
    return F16Trim(alpha, elevator, power, F16Controls(elevator_deg=elevator, power_pct=power), None,
                   residuals, int(solution.nfev))  # fmt: skip


# A trim is accepted when every solved residual is below 1e-9 in its unit (m/s^2, rad/s^2):
# 1e-10 g, a million times smaller than what moves the 180-s flight by a foot.
_RESIDUAL_LIMIT = 1e-9



def _solve(fun: Any) -> Any:
    """The root of the three trim equations ``fun`` by :func:`scipy.optimize.least_squares` from ``_START``.

    SciPy's optimizers are imported here, not with the module: every ``rigidmotion``
    command builds the ``verify`` parser, and importing them costs most of a second.
    """
    from scipy.optimize import least_squares

    return least_squares(fun, _START, x_scale=(1.0, 1.0, 10.0), xtol=1e-15, ftol=1e-15, gtol=1e-15)


def _check(solution: Any, residuals: list[float]) -> None:
    converged = all(math.isfinite(r) and abs(r) <= _RESIDUAL_LIMIT for r in residuals)  # NaN fails
    if not np.all(np.isfinite(solution.x)) or not converged:
        raise TrimError(
            f"the F-16 trim did not converge: residuals {residuals} (limit {_RESIDUAL_LIMIT:g}) at alpha, "
            f"elevator, power = {list(solution.x)}; {solution.message}"
        )
