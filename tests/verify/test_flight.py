"""Unit tests of the ECI flight model: initial states, the air, gravity, drag and damping."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigidmotion import AngularVelocity, Inertia, RigidBodyState, Vector
from rigidmotion.earth import (
    FLAT_EARTH,
    FT,
    NESC_SPHERICAL_EARTH,
    NESC_WGS84_EARTH,
    SLUG,
    ecef_to_eci,
    eci_to_ecef,
    velocity_ned,
)
from rigidmotion.earth.frames import earth_rotation_velocity
from rigidmotion.earth.navigation import ned_to_eci_quaternion
from rigidmotion.environment import ConstantWind, StandardAtmosphere1976
from rigidmotion.errors import InvalidTypeError, InvalidValueError, UnknownNameError
from rigidmotion.verify import (
    AirMassVelocity,
    EciFlight,
    EciVehicle,
    GeodeticInitialState,
    check_case,
    sample_times,
)

EARTH = NESC_WGS84_EARTH
OMEGA = EARTH.rotation_rate
UNIT = Inertia(1.0, Vector(0, 0, 0), (1.0, 1.0, 1.0))
# Vehicle with round numbers: S = 0.5 m^2, b = 2 m, c = 3 m, Cd = 0.4, distinct derivatives.
VEHICLE = EciVehicle("test", UNIT, 0.5, cd=0.4, span=2.0, chord=3.0, clp=-0.5, cmq=-2.0, cnr=-0.25)


def _flight(vehicle: EciVehicle = VEHICLE, damping_rates: str = "air", **kwargs) -> EciFlight:
    return EciFlight(
        EARTH, vehicle, GeodeticInitialState(altitude=1000.0), damping_rates=damping_rates, **kwargs
    )


def _state_at_rest_on_earth(latitude: float, longitude: float, altitude: float, t: float) -> RigidBodyState:
    initial = GeodeticInitialState(latitude, longitude, altitude, rates_frame="earth")
    return initial.state(EARTH, t)


# ---------------------------------------------------------------- initial conditions
def test_check_case_1_initial_state_matches_the_published_eci_state():
    # Atmos_01_sim_06.csv, t = 0: eiPosition_ft_X 2.0955646325460006E7, eiVelocity_ft_s_Y
    # 1528.1098290458178. sim_06 uses the equatorial radius 20,925,646.32546 ft, 6.9e-7 ft
    # more than 6378137 m / 0.3048 (docs/earth.md): hence 1e-6 ft, and omega x 1e-6 ft on v.
    state = check_case(1).flight().initial_state()
    assert state.position.x / FT == pytest.approx(2.0955646325460006e7, abs=1e-6)
    assert state.position.y == 0.0 and state.position.z == 0.0
    assert state.velocity.y / FT == pytest.approx(1528.1098290458178, abs=1e-9)
    assert tuple(state.angular_velocity) == (0.0, 0.0, 0.0)


def test_cannonball_rates_relative_to_the_earth_become_the_published_inertial_rates():
    # Atmos_09_sim_01.csv, t = 0: bodyAngularRateWrtEi_deg_s_Pitch -0.004178073999995741,
    # Roll and Yaw 0. sim_01 evidently used omega rounded to 0.004178074 deg/s; the exact
    # WGS-84 rate is 0.00417807413 deg/s, so 2e-10 deg/s.
    state = check_case(9).flight().initial_state()
    p, q, r = (math.degrees(w) for w in state.angular_velocity)
    assert q == pytest.approx(-0.004178073999995741, abs=2e-10)
    assert p == pytest.approx(0.0, abs=1e-18) and r == pytest.approx(
        0.0, abs=1e-18
    )  # round-off of a rotation
    # ... and the published Earth-relative velocity (0, 1000, -1000) ft/s back from the ECI state.
    v = velocity_ned(EARTH, 0.0, state.position, state.velocity)
    assert [x / FT for x in v] == pytest.approx([0.0, 1000.0, -1000.0], abs=1e-9)  # 1e-12 relative


def test_initial_attitude_heading_east_points_the_nose_east():
    initial = GeodeticInitialState(yaw=math.radians(90.0))
    q = initial.state(EARTH).orientation
    # at (0, 0) and t = 0 east is ECI +y; round-off of a few 1e-16
    assert list(q.rotate(Vector(1, 0, 0))) == pytest.approx([0.0, 1.0, 0.0], abs=1e-15)


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"latitude": 2.0}, InvalidValueError, r"latitude must be within \[-pi/2, pi/2\] rad, got 2.0"),
        ({"rates_frame": "body"}, UnknownNameError, r"rates_frame must be one of \['inertial', 'earth'\]"),
        ({"altitude": float("nan")}, ValueError, "altitude must be finite"),
        (
            {"velocity_ned": (1.0, 2.0)},
            InvalidValueError,
            r"velocity_ned must be 3 finite numbers \(m/s, north",
        ),
        (
            {"body_rates": "fast"},
            InvalidTypeError,
            r"body_rates must be 3 finite numbers \(rad/s, body axes\)",
        ),
    ],
)
def test_initial_state_rejects_bad_input(kwargs, error, match):
    with pytest.raises(error, match=match):
        GeodeticInitialState(**kwargs)


def test_a_flat_earth_is_refused():
    with pytest.raises(InvalidValueError, match="an ECI flight needs a round Earth"):
        EciFlight(FLAT_EARTH, VEHICLE, GeodeticInitialState())
    with pytest.raises(InvalidTypeError, match="earth must be an EarthModel, got 'wgs84'"):
        GeodeticInitialState().state("wgs84")


# ---------------------------------------------------------------- the air and gravity
def test_still_air_turns_with_the_earth():
    air = AirMassVelocity(EARTH)
    r = Vector(4.0e6, -3.0e6, 2.5e6)
    assert air.velocity(12.0, r, 0.0) == Vector(-OMEGA * r.y, OMEGA * r.x, 0.0)  # omega x r, exactly


def test_omega_cross_r_is_one_definition_on_both_engines():
    # earth_rotation_velocity is omega x r (numpy's cross product of (0, 0, omega) and r: its
    # components are single products, so equal to the bit), and the compiled engine's copy of it
    # (numba compiles the same function into the F-16 model) gives the same bits.
    rng = np.random.default_rng(16)
    r = rng.uniform(-7e6, 7e6, (200, 3))
    ours = np.array([earth_rotation_velocity(OMEGA, x, y) for x, y, _ in r.tolist()])
    np.testing.assert_array_equal(ours, np.cross([0.0, 0.0, OMEGA], r))
    assert AirMassVelocity(EARTH).velocity(3.0, Vector(*r[0]), 0.0) == Vector(*ours[0])
    pytest.importorskip("numba")
    from rigidmotion.compiled._jit import njit

    @njit(cache=False)
    def compiled(w, r, out):
        for i in range(r.shape[0]):
            out[i, 0], out[i, 1], out[i, 2] = earth_rotation_velocity(w, r[i, 0], r[i, 1])

    out = np.empty_like(r)
    compiled(OMEGA, r, out)
    np.testing.assert_array_equal(out, ours)


@pytest.mark.parametrize(("latitude_deg", "longitude_deg", "t"), [(0.0, 0.0, 0.0), (45.0, 30.0, 3600.0),
                                                                  (-60.0, -120.0, 86164.0)])  # fmt: skip
def test_a_ned_wind_is_the_air_velocity_relative_to_the_earth(latitude_deg, longitude_deg, t):
    wind = Vector(3.0, -7.0, 0.5)  # north, east, down; m/s
    air = AirMassVelocity(EARTH, ConstantWind(wind))
    lat, lon = math.radians(latitude_deg), math.radians(longitude_deg)
    r = ecef_to_eci(EARTH.position(lat, lon, 2000.0), t, OMEGA)
    # velocity_ned (rigidmotion.earth) takes the air's inertial velocity back to NED, relative
    # to the Earth: it must be the wind. Round-off of ~1e-12 relative on |omega x r| ~ 340 m/s.
    back = velocity_ned(EARTH, t, r, air.velocity(t, r, 2000.0))
    assert list(back) == pytest.approx(list(wind), abs=1e-9)


def test_an_east_wind_at_the_origin_points_along_eci_y_at_t0():
    air = AirMassVelocity(EARTH, Vector(0.0, 5.0, 0.0))
    a = EARTH.ellipsoid.semi_major_axis
    assert air.velocity(0.0, Vector(a, 0.0, 0.0), 0.0) == pytest.approx(Vector(0.0, OMEGA * a + 5.0, 0.0))


def test_j2_gravity_at_the_eci_position_equals_ecef_gravity_rotated_to_eci():
    # The requirement is J2 "computed in ECEF and rotated to ECI at time t, or equivalently":
    # J2 is symmetric about z, so both agree to round-off (1e-15 relative of ~9.8 m/s^2).
    t = 5000.0
    r_eci = ecef_to_eci(EARTH.position(0.7, 1.1, 9000.0), t, OMEGA)
    direct = EARTH.gravity.acceleration(r_eci)
    rotated = ecef_to_eci(EARTH.gravity.acceleration(eci_to_ecef(r_eci, t, OMEGA)), t, OMEGA)
    assert list(direct) == pytest.approx(list(rotated), abs=1e-14)


# ---------------------------------------------------------------- drag
def test_no_drag_when_at_rest_relative_to_still_air_turning_with_the_earth():
    flight = _flight()
    state = _state_at_rest_on_earth(0.4, -0.3, 1000.0, 100.0)
    fms = flight.forces(100.0, state)
    # The air velocity omega x r - v cancels to round-off (1e-13 m/s of ~350 m/s): drag ~1e-20 N.
    assert fms.force.norm() < 1e-12
    assert fms.moment.norm() < 1e-25  # no rate relative to the air (round-off 1e-21 rad/s) nor airspeed
    assert fms.location == UNIT.cg


def test_drag_opposes_the_velocity_relative_to_the_rotating_air():
    flight = _flight()
    t = 20.0
    rest = _state_at_rest_on_earth(0.2, 0.5, 1000.0, t)
    # Inertially at rest: relative to the air (which moves at omega x r) the body moves at -omega x r.
    state = RigidBodyState(rest.position, Vector(0.0, 0.0, 0.0), rest.orientation, rest.angular_velocity)
    force_eci = state.orientation.rotate(flight.forces(t, state).force)
    air = flight.air.velocity(t, state.position, 1000.0)  # the air relative to the body: air - v = air
    cos = force_eci.dot(air) / (force_eci.norm() * air.norm())
    assert cos == pytest.approx(1.0, abs=1e-12)  # parallel to the air velocity, to round-off
    # Magnitude: q Cd S with USSA76 at the geodetic altitude, computed here independently.
    rho = StandardAtmosphere1976().properties(1000.0).density
    expected = 0.5 * rho * air.norm_squared() * 0.4 * 0.5
    assert force_eci.norm() == pytest.approx(expected, rel=1e-12)  # altitude round trip ~1e-9 m


def test_a_wind_from_the_west_pushes_a_body_at_rest_on_the_earth_east():
    flight = EciFlight(EARTH, VEHICLE, GeodeticInitialState(altitude=1000.0), wind_ned=Vector(0.0, 10.0, 0.0))
    state = flight.initial_state()
    force_ned = ned_to_eci_quaternion(EARTH, 0.0, state.position).rotate_inverse(
        state.orientation.rotate(flight.forces(0.0, state).force)
    )
    rho = StandardAtmosphere1976().properties(1000.0).density
    # east, q Cd S with a 10 m/s airspeed; round-off of the geodetic altitude (1e-12 relative)
    assert list(force_ned) == pytest.approx([0.0, 0.5 * rho * 100.0 * 0.4 * 0.5, 0.0], rel=1e-10, abs=1e-12)


def test_a_vehicle_without_aerodynamics_feels_nothing():
    flight = _flight(EciVehicle("bare", UNIT))
    fms = flight.forces(0.0, flight.initial_state())
    assert fms.force == Vector(0, 0, 0) and fms.moment == Vector(0, 0, 0)


# ---------------------------------------------------------------- damping moments
def _moving_state(
    rates: tuple[float, float, float], airspeed: float = 100.0
) -> tuple[EciFlight, RigidBodyState]:
    """A body flying nose-first at ``airspeed`` through still air, with Earth-relative ``rates``."""
    flight = _flight()
    rest = _state_at_rest_on_earth(0.0, 0.0, 1000.0, 0.0)
    nose = rest.orientation.rotate(Vector(airspeed, 0.0, 0.0))
    spin = rest.orientation.rotate(Vector(*rates))
    inertial_rates = rest.orientation.rotate_inverse(spin + Vector(0.0, 0.0, OMEGA))
    state = RigidBodyState(rest.position, rest.velocity + nose, rest.orientation,
                           AngularVelocity(*inertial_rates))  # fmt: skip
    return flight, state


@pytest.mark.parametrize(
    ("axis", "length", "coefficient"),
    [(0, 2.0, -0.5), (1, 3.0, -2.0), (2, 2.0, -0.25)],  # roll: b, Clp; pitch: c, Cmq; yaw: b, Cnr
)
def test_damping_moment_follows_the_study_formula_and_opposes_the_rate(axis, length, coefficient):
    rates = [0.0, 0.0, 0.0]
    rates[axis] = 0.8
    flight, state = _moving_state(tuple(rates))
    moment = flight.forces(0.0, state).moment
    rho = StandardAtmosphere1976().properties(1000.0).density
    v = 100.0
    # NASA/TM-2015-218675 brick model: L = qbar S b Clp (p b / 2V), M = qbar S c Cmq (q c / 2V), ...
    expected = 0.5 * rho * v * v * 0.5 * length * coefficient * (0.8 * length / (2.0 * v))
    assert moment[axis] == pytest.approx(expected, rel=1e-9)  # airspeed from ECI differences: 1e-12
    assert moment[axis] < 0.0  # a positive rate with a negative derivative is damped
    others = [moment[i] for i in range(3) if i != axis]
    assert others == pytest.approx([0.0, 0.0], abs=1e-12 * abs(expected))  # Earth-relative rates are 0 there


def test_air_relative_and_inertial_damping_rates_differ_by_the_earth_rate():
    # A body not turning relative to the Earth: zero air-relative rates, so no damping in
    # "air" mode; its inertial rates are the Earth's rotation, damped in "inertial" mode.
    _, state = _moving_state((0.0, 0.0, 0.0))
    air_mode, inertial_mode = _flight(damping_rates="air"), _flight(damping_rates="inertial")
    assert air_mode.forces(0.0, state).moment.norm() < 1e-25  # round-off of w - R^T omega (1e-21 rad/s)
    m = inertial_mode.forces(0.0, state).moment
    # at (0, 0), level and north, the Earth's rate is along body +x: roll damping only
    assert m.x < 0.0 and abs(m.y) < 1e-12 * abs(m.x) and abs(m.z) < 1e-12 * abs(m.x)
    assert list(air_mode.forces.damping_body_rates(state)) == pytest.approx([0.0, 0.0, 0.0], abs=1e-20)


def test_unknown_damping_rates_are_rejected():
    with pytest.raises(
        UnknownNameError, match=r"damping_rates must be one of \['air', 'inertial'\], got 'body'"
    ):
        _flight(damping_rates="body")


# ---------------------------------------------------------------- vehicle checks and sampling
def test_vehicle_checks():
    with pytest.raises(InvalidValueError, match="has damping derivatives, so reference_area, span and chord"):
        EciVehicle("x", UNIT, 0.5, clp=-1.0)
    with pytest.raises(InvalidValueError, match=r"has cd = 0\.3 but reference_area = 0"):
        EciVehicle("x", UNIT, cd=0.3)
    with pytest.raises(InvalidValueError, match="cd must be >= 0"):
        EciVehicle("x", UNIT, 0.5, cd=-0.1)
    with pytest.raises(InvalidTypeError, match="inertia must be an Inertia"):
        EciVehicle("x", 1.0 * SLUG)


def test_sample_times_and_run_checks():
    assert sample_times(0.3, 0.1) == [0.0, 0.1, 0.2, 0.3]  # exact decimals, not 0.30000000000000004
    assert sample_times(1.0, 0.3) == [0.0, 0.3, 0.6, 0.8999999999999999, 1.0]  # 3 x 0.3, then the end
    flight = EciFlight(NESC_SPHERICAL_EARTH, VEHICLE, GeodeticInitialState(altitude=1000.0))
    with pytest.raises(InvalidValueError, match="duration and sample_interval must be > 0"):
        flight.run(-1.0)
