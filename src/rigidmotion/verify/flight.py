"""A 6-DoF body flown in Earth-centred inertial (ECI) axes over a chosen Earth model.

The state integrated is the library's :class:`~rigidmotion.RigidBodyState` with the
ECI frame as its global frame: position and velocity of the CG in ECI, the attitude
body -> ECI and the **inertial** body rates. The pieces:

* **initial conditions** as flight engineers give them (:class:`GeodeticInitialState`):
  geodetic latitude, longitude and altitude, the velocity relative to the Earth in local
  north-east-down (NED) axes, 3-2-1 Euler angles relative to NED, and body rates
  relative to the Earth or to inertial space, turned into an ECI state with
  :mod:`rigidmotion.earth.navigation`;
* **gravity** of the Earth model (``earth.gravity``: uniform, inverse-square or J2). The
  point-mass and J2 fields are symmetric about the rotation axis, so evaluating them at
  the ECI position is the same as computing them in ECEF and rotating the result to ECI
  at time t (a test checks it);
* **the air** (:class:`AirMassVelocity`): it turns with the Earth, ``omega x r``, plus a
  wind given in local NED axes, rotated to ECI at the vehicle's position and time;
* **atmosphere**: USSA76 (:class:`~rigidmotion.environment.StandardAtmosphere1976`) at
  the geodetic altitude, through an :class:`~rigidmotion.environment.Environment` whose
  global frame is ECI;
* **aerodynamics** (:class:`EciAerodynamics`): drag ``q Cd S`` along the air velocity
  relative to the body and the damping moments of NASA/TM-2015-218675::

      L = q S b Clp (p b / 2V),   M = q S c Cmq (q c / 2V),   N = q S b Cnr (r b / 2V)

  with V the true airspeed and (p, q, r) the body rates relative to the air mass (the
  study's brick model ``brick_aero.dml``: "non-dimensionalized body roll rate w.r.t.
  airmass"). In still air turning with the Earth that is the rate relative to the
  Earth-fixed frame, ``w - R_body<-eci (0, 0, omega)``; the vorticity of a wind shear
  is not included. ``damping_rates="inertial"`` uses the inertial rates instead (three
  of the four published simulators of check-case 3 did; see ``docs/verification.md``).
  The formulas are those of :mod:`rigidmotion.forcemodels.formulas` (one definition
  each) applied to the air velocity of :func:`rigidmotion.aero.air_velocity_body`.

Body axes are the aircraft axes of the study: x forward, y right, z down; rates p, q, r
about them. Units are SI.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from .._validation import finite_float, non_negative_float
from ..aero import air_velocity_body
from ..bodies import RigidBody
from ..earth.frames import earth_rotation_velocity, ecef_to_eci_quaternion, eci_to_ecef
from ..earth.models import EarthModel, FlatEarth
from ..earth.navigation import eci_state_from_geodetic, inertial_body_rates, orientation_from_euler_ned
from ..environment import Environment, StandardAtmosphere1976
from ..environment.atmosphere import Atmosphere
from ..environment.wind import WindModel, as_wind_model
from ..errors import InvalidTypeError, InvalidValueError, UnknownNameError
from ..forcemodels.formulas import damping_moment, drag_force
from ..forces import ForceMomentSystem
from ..inertia import Inertia
from ..simulation.runner import Simulation
from ..simulation.trajectory import Trajectory
from ..states import RigidBodyState
from ..vector import AngularVelocity, Vector, as_vector

__all__ = [
    "DAMPING_RATES",
    "AirMassVelocity",
    "EciAerodynamics",
    "EciFlight",
    "EciVehicle",
    "GeodeticInitialState",
    "sample_times",
]

_new = tuple.__new__
DAMPING_RATES = ("air", "inertial")
"""Which body rates the damping moments use: relative to the air mass, or inertial."""
_RATE_FRAMES = ("inertial", "earth")


def _round_earth(earth: Any) -> EarthModel:
    if not isinstance(earth, EarthModel):
        raise InvalidTypeError(f"earth must be an EarthModel, got {earth!r}")
    if isinstance(earth, FlatEarth):
        raise InvalidValueError(
            "an ECI flight needs a round Earth (SphericalEarth or EllipsoidalEarth), got a FlatEarth"
        )
    return earth


def _vector(value: Any, name: str, meaning: str) -> Vector:
    """``value`` as a Vector, or the library's error naming ``name`` and what it must be."""
    try:
        return as_vector(value, name)
    except (InvalidTypeError, InvalidValueError) as exc:
        raise type(exc)(f"{name} must be 3 finite numbers ({meaning}), got {value!r}: {exc}") from exc


@dataclass(frozen=True)
class GeodeticInitialState:
    """Initial conditions the way flight engineers give them (SI units, radians).

    Parameters
    ----------
    latitude, longitude : float
        Geodetic, rad.
    altitude : float
        Height above the Earth model's surface, m.
    velocity_ned : Vector
        Velocity relative to the Earth in local north-east-down axes, m/s.
    roll, pitch, yaw : float
        3-2-1 Euler angles of the body relative to local NED, rad.
    body_rates : Vector
        Body rates (p, q, r), rad/s, body axes, relative to ``rates_frame``.
    rates_frame : {"inertial", "earth"}
        Whether ``body_rates`` are relative to inertial space or to the Earth.

    Examples
    --------
    >>> from rigidmotion.earth import NESC_WGS84_EARTH, FT
    >>> s = GeodeticInitialState(altitude=30000 * FT).state(NESC_WGS84_EARTH)
    >>> round(s.position.x / FT, 5), round(s.velocity.y / FT, 6)  # check-case 1 at t = 0
    (20955646.32546, 1528.109829)
    """

    latitude: float = 0.0
    longitude: float = 0.0
    altitude: float = 0.0
    velocity_ned: Vector = Vector(0.0, 0.0, 0.0)
    roll: float = 0.0
    pitch: float = 0.0
    yaw: float = 0.0
    body_rates: Vector = Vector(0.0, 0.0, 0.0)
    rates_frame: str = "inertial"

    def __post_init__(self) -> None:
        for name in ("latitude", "longitude", "altitude", "roll", "pitch", "yaw"):
            object.__setattr__(self, name, finite_float(getattr(self, name), name))
        if abs(self.latitude) > 0.5 * math.pi:
            raise InvalidValueError(f"latitude must be within [-pi/2, pi/2] rad, got {self.latitude!r}")
        object.__setattr__(
            self, "velocity_ned", _vector(self.velocity_ned, "velocity_ned", "m/s, north-east-down")
        )
        object.__setattr__(self, "body_rates", _vector(self.body_rates, "body_rates", "rad/s, body axes"))
        if self.rates_frame not in _RATE_FRAMES:
            raise UnknownNameError(
                f"rates_frame must be one of {list(_RATE_FRAMES)}, got {self.rates_frame!r}"
            )

    def state(self, earth: EarthModel, t: float = 0.0) -> RigidBodyState:
        """The ECI :class:`~rigidmotion.RigidBodyState` at time ``t`` (s) over ``earth``."""
        earth = _round_earth(earth)
        position, velocity = eci_state_from_geodetic(
            earth, t, self.latitude, self.longitude, self.altitude, self.velocity_ned
        )
        orientation = orientation_from_euler_ned(
            earth, t, self.latitude, self.longitude, self.roll, self.pitch, self.yaw
        )
        rates = _new(AngularVelocity, tuple(self.body_rates))
        if self.rates_frame == "earth":
            rates = inertial_body_rates(earth, orientation, rates)
        return RigidBodyState(position, velocity, orientation, rates)


class AirMassVelocity(WindModel):
    """The inertial velocity of the air: the Earth's rotation plus a wind given in NED.

    ``velocity(t, r, h) = omega x r + R_ned->eci(t, r) w_ned(t, r, h)`` (m/s, ECI
    components), with ``r`` the ECI position and ``h`` its altitude; ``omega x r`` is
    :func:`~rigidmotion.earth.frames.earth_rotation_velocity`, the compiled F-16's too.

    Parameters
    ----------
    earth : EarthModel
        A round Earth (its rotation rate and local NED axes).
    wind_ned : WindModel, Vector, callable or None
        The wind relative to the Earth in local **north-east-down** components, m/s
        (anything :func:`~rigidmotion.environment.wind.as_wind_model` accepts; a profile
        wind is looked up at the geodetic altitude, a callable gets ``(t, ECI position)``).
        A wind *from* the west is ``(0, +u, 0)``. None: still air.

    Examples
    --------
    >>> from rigidmotion.earth import NESC_WGS84_EARTH as earth
    >>> air = AirMassVelocity(earth, Vector(0.0, 5.0, 0.0))   # 5 m/s towards the east
    >>> v = air.velocity(0.0, Vector(earth.ellipsoid.semi_major_axis, 0.0, 0.0), 0.0)
    >>> round(v.y, 6)  # east at (0, 0) is ECI +y at t = 0: omega a + 5
    470.101085
    """

    __slots__ = ("_earth", "_wind")

    def __init__(self, earth: EarthModel, wind_ned: Any = None) -> None:
        self._earth = _round_earth(earth)
        self._wind = as_wind_model(wind_ned)

    @property
    def earth(self) -> EarthModel:
        """The Earth model."""
        return self._earth

    @property
    def wind_ned(self) -> WindModel:
        """The wind model, NED components."""
        return self._wind

    def velocity(self, t: float, position: Vector, altitude: float) -> Vector:
        earth = self._earth
        w = earth.rotation_rate
        turning = earth_rotation_velocity(w, position[0], position[1])  # omega x r
        wind = self._wind.velocity(t, position, altitude)
        if wind[0] == 0.0 and wind[1] == 0.0 and wind[2] == 0.0:
            return _new(Vector, turning)
        ned_to_ecef = earth.ned_to_ecef_at(eci_to_ecef(position, t, w))
        g = (ecef_to_eci_quaternion(t, w) * ned_to_ecef).rotate(wind)
        return _new(Vector, (g[0] + turning[0], g[1] + turning[1], g[2] + turning[2]))

    def __repr__(self) -> str:
        return f"AirMassVelocity({self._earth!r}, {self._wind!r})"


@dataclass(frozen=True)
class EciVehicle:
    """Mass properties and aerodynamic data of a vehicle (SI units).

    Parameters
    ----------
    name : str
        For reports.
    inertia : Inertia
        Mass, CG and inertia tensor (body axes x forward, y right, z down).
    reference_area : float
        S, m^2 (0 for a vehicle without aerodynamics).
    cd : float
        Drag coefficient (constant).
    span, chord : float
        Reference lengths b (roll and yaw) and c (pitch), m.
    clp, cmq, cnr : float
        Damping derivatives per radian of ``p b/2V``, ``q c/2V``, ``r b/2V``.

    Examples
    --------
    >>> EciVehicle("ball", Inertia(1.0, Vector(0, 0, 0), (1, 1, 1)), 0.01, cd=0.5).has_damping
    False
    """

    name: str
    inertia: Inertia
    reference_area: float = 0.0
    cd: float = 0.0
    span: float = 0.0
    chord: float = 0.0
    clp: float = 0.0
    cmq: float = 0.0
    cnr: float = 0.0
    has_damping: bool = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.inertia, Inertia):
            raise InvalidTypeError(f"inertia must be an Inertia, got {self.inertia!r}")
        for name in ("reference_area", "cd", "span", "chord"):
            object.__setattr__(self, name, non_negative_float(getattr(self, name), name))
        for name in ("clp", "cmq", "cnr"):
            object.__setattr__(self, name, finite_float(getattr(self, name), name))
        damping = self.clp != 0.0 or self.cmq != 0.0 or self.cnr != 0.0
        if damping and (self.reference_area == 0.0 or self.span == 0.0 or self.chord == 0.0):
            raise InvalidValueError(
                f"vehicle {self.name!r} has damping derivatives, so reference_area, span and chord must be "
                f"> 0; got {self.reference_area!r}, {self.span!r}, {self.chord!r}"
            )
        if self.cd != 0.0 and self.reference_area == 0.0:
            raise InvalidValueError(f"vehicle {self.name!r} has cd = {self.cd!r} but reference_area = 0")
        object.__setattr__(self, "has_damping", damping)


class EciAerodynamics:
    """The force callback of an :class:`EciFlight`: drag and damping moments, body axes.

    ``forces(t, state)`` returns a body-frame :class:`~rigidmotion.ForceMomentSystem` at
    the CG (see the module notes for the formulas and the rates used).

    Parameters
    ----------
    vehicle : EciVehicle
    environment : Environment
        Its global frame must be ECI, its wind the air's inertial velocity
        (:class:`AirMassVelocity`) and its altitude function the Earth model's.
    earth : EarthModel
    damping_rates : {"air", "inertial"}
    """

    __slots__ = ("_air_rates", "_cg", "_omega", "earth", "environment", "vehicle")

    def __init__(self, vehicle: EciVehicle, environment: Environment, earth: EarthModel,
                 damping_rates: str = "air") -> None:  # fmt: skip
        if damping_rates not in DAMPING_RATES:
            raise UnknownNameError(
                f"damping_rates must be one of {list(DAMPING_RATES)}, got {damping_rates!r}"
            )
        self.vehicle = vehicle
        self.environment = environment
        self.earth = _round_earth(earth)
        self._air_rates = damping_rates == "air"
        self._omega = _new(Vector, (0.0, 0.0, self.earth.rotation_rate))
        self._cg = vehicle.inertia.cg

    def conditions(self, t: float, state: Any) -> Any:
        """The :class:`~rigidmotion.environment.LocalConditions` at ``(t, state)``.

        Its ``wind`` is the inertial velocity of the air, ECI components.
        """
        return self.environment.conditions(t, state)

    def damping_body_rates(self, state: Any) -> Vector:
        """The body rates the damping moments use (rad/s, body axes)."""
        w = state.angular_velocity
        if not self._air_rates:
            return w
        e = state.orientation.rotate_inverse(self._omega)
        return _new(Vector, (w[0] - e[0], w[1] - e[1], w[2] - e[2]))

    def __call__(self, t: float, state: Any) -> ForceMomentSystem:
        vehicle = self.vehicle
        if vehicle.reference_area == 0.0:
            return ForceMomentSystem(Vector(0.0, 0.0, 0.0), location=self._cg)
        c = self.conditions(t, state)
        ux, uy, uz = air_velocity_body(state, c)
        rho, area = c.density, vehicle.reference_area
        force = drag_force(rho, ux, uy, uz, vehicle.cd * area)
        moment = (0.0, 0.0, 0.0)
        if vehicle.has_damping:
            speed = math.sqrt(ux * ux + uy * uy + uz * uz)
            p, q, r = self.damping_body_rates(state)
            b, chord = vehicle.span, vehicle.chord
            moment = (
                damping_moment(rho, speed, area, b, vehicle.clp, p),
                damping_moment(rho, speed, area, chord, vehicle.cmq, q),
                damping_moment(rho, speed, area, b, vehicle.cnr, r),
            )
        return ForceMomentSystem(_new(Vector, force), location=self._cg, moment=_new(Vector, moment))

    def aerodynamic_loads(self, t: float, state: Any) -> ForceMomentSystem:
        """The aerodynamic force and moment at the CG (all of this callback's loads)."""
        return self(t, state)

    def __repr__(self) -> str:
        rates = "air" if self._air_rates else "inertial"
        return f"EciAerodynamics({self.vehicle.name!r}, damping_rates={rates!r})"


# Integration defaults: DOP853 (8th order, 7th-order dense output) with rtol 1e-12,
# absolute tolerances of 1e-9 m and m/s and 1e-12 rad and rad/s, steps of at most 1 s.
# Against max_step 0.05 s with rtol 1e-13, or RK45 at rtol 1e-11, the 30-s figures of
# all ten cases move by at most 1.1e-7 ft, 4.3e-10 ft/s and 9e-11 deg/s: below 1e-3 of
# the published simulators' spread (docs/verification.md).
_DEFAULT_TOLERANCES = {
    "rtol": 1e-12,
    "atol": {"position": 1e-9, "velocity": 1e-9, "attitude": 1e-12, "angular_velocity": 1e-12},
}


def sample_times(duration: float, interval: float) -> list[float]:
    """``0, interval, 2 interval, ...`` up to ``duration`` (included), as exact decimals where possible.

    With ``1 / interval`` an integer ``n`` the times are ``i / n`` (so 0.3 is 0.3, not
    0.30000000000000004).

    >>> sample_times(0.5, 0.1)
    [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]
    >>> sample_times(1.0, 0.4)
    [0.0, 0.4, 0.8, 1.0]
    """
    per_second = round(1.0 / interval)
    exact = per_second > 0 and abs(per_second * interval - 1.0) < 1e-12
    count = math.floor(duration / interval + 1e-9)
    times = [i / per_second if exact else i * interval for i in range(count + 1)]
    if duration - times[-1] > 1e-9 * duration:
        times.append(duration)
    times[-1] = min(times[-1], duration)
    return times


class EciFlight:
    """A vehicle, an Earth model, an atmosphere and a wind: everything to fly in ECI.

    Parameters
    ----------
    earth : EarthModel
        A round Earth (spherical or ellipsoidal, rotating or not).
    vehicle : EciVehicle
    initial : GeodeticInitialState
    wind_ned : WindModel, Vector, callable or None
        Wind relative to the Earth, NED components (see :class:`AirMassVelocity`).
    atmosphere : Atmosphere, optional
        Default USSA76 (:class:`~rigidmotion.environment.StandardAtmosphere1976`).
    damping_rates : {"air", "inertial"}
        Body rates used by the damping moments (default: relative to the air mass).
    method : str
        Integration method (default ``"DOP853"``).
    **options
        Integrator options for :class:`~rigidmotion.RigidBody` (default rtol 1e-12 and
        the absolute tolerances in the module source, max_step 1 s).

    Examples
    --------
    >>> from rigidmotion.earth import NESC_WGS84_EARTH, FT, SLUG, SLUG_FT2
    >>> ball = EciVehicle("sphere", Inertia(SLUG, Vector(0, 0, 0), (3.6 * SLUG_FT2,) * 3))
    >>> flight = EciFlight(NESC_WGS84_EARTH, ball, GeodeticInitialState(altitude=30000 * FT))
    >>> trajectory = flight.run(1.0, sample_interval=0.5)
    >>> trajectory.t.tolist()
    [0.0, 0.5, 1.0]
    """

    def __init__(self, earth: EarthModel, vehicle: EciVehicle, initial: GeodeticInitialState,
                 wind_ned: Any = None, atmosphere: Atmosphere | None = None, damping_rates: str = "air",
                 method: str = "DOP853", **options: Any) -> None:  # fmt: skip
        self.earth = _round_earth(earth)
        if not isinstance(vehicle, EciVehicle):
            raise InvalidTypeError(f"vehicle must be an EciVehicle, got {vehicle!r}")
        if not isinstance(initial, GeodeticInitialState):
            raise InvalidTypeError(f"initial must be a GeodeticInitialState, got {initial!r}")
        self.vehicle = vehicle
        self.initial = initial
        self.air = AirMassVelocity(self.earth, wind_ned)
        self.environment = Environment(
            atmosphere=StandardAtmosphere1976() if atmosphere is None else atmosphere,
            gravity=self.earth.gravity,
            wind=self.air,
            altitude=self.earth.altitude,
        )
        self.forces = EciAerodynamics(vehicle, self.environment, self.earth, damping_rates)
        self.method = method
        self.options = {**_DEFAULT_TOLERANCES, "max_step": 1.0, **options}

    def initial_state(self, t: float = 0.0) -> RigidBodyState:
        """The ECI state at the start (time ``t``, s)."""
        return self.initial.state(self.earth, t)

    def body(self, t0: float = 0.0) -> RigidBody:
        """A new :class:`~rigidmotion.RigidBody` at the initial state, with Earth gravity."""
        return RigidBody(self.initial_state(t0), self.forces, self.vehicle.inertia, method=self.method,
                         t0=t0, gravity=self.earth.gravity, **self.options)  # fmt: skip

    def as_flown(self, trajectory: Trajectory) -> EciFlight:
        """The flight as it flew ``trajectory``, for loads recomputed from its samples: this one (a
        flight that changes its forces in flight, :class:`~rigidmotion.verify.aircraft.F16Flight`,
        says how)."""
        return self

    def as_flown_before(self, t: float) -> EciFlight:
        """The flight as it flew just before time ``t`` (s), for the loads of the first of two
        samples at ``t`` (the left limit, :func:`~.columns.study_columns`): this one, whose forces
        do not change in flight (the first sample's state is the one before the event);
        :class:`~rigidmotion.verify.aircraft.F16Flight` gives the commands held before a step."""
        return self

    def run(self, duration: float, sample_interval: float = 0.1) -> Trajectory:
        """Fly for ``duration`` s from t = 0, recording every ``sample_interval`` s (and at the end).

        Returns a :class:`~rigidmotion.simulation.Trajectory` of ECI states.
        """
        duration = finite_float(duration, "duration")
        interval = finite_float(sample_interval, "sample_interval")
        if duration <= 0.0 or interval <= 0.0:
            raise InvalidValueError(
                f"duration and sample_interval must be > 0, got {duration!r} and {interval!r}"
            )
        times = sample_times(duration, interval)
        simulation = Simulation(self.body(), duration, output_times=times, record_steps=False)
        return simulation.run()
