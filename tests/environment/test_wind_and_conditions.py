"""Wind models, altitude functions and the Environment's local conditions."""

import dataclasses
import math

import pytest

from rigidmotion.environment import (
    CallableWind,
    ConstantAtmosphere,
    ConstantWind,
    Environment,
    FlatEarthAltitude,
    J2Gravity,
    LocalConditions,
    ProfileWind,
    SphericalEarthAltitude,
    StandardAtmosphere1976,
    UniformGravity,
    as_wind_model,
)
from rigidmotion.errors import CallbackError, InvalidTypeError, TableError
from rigidmotion.states import RigidBodyState, RigidBodyState3DoF, StateList
from rigidmotion.vector import Vector

ORIGIN = Vector(0.0, 0.0, 0.0)


# ---------------------------------------------------------------------- wind
def test_constant_wind():
    wind = ConstantWind(Vector(3, -4, 0))
    assert wind.velocity(10.0, Vector(1, 2, 3), 3.0) == Vector(3.0, -4.0, 0.0)
    assert ConstantWind().velocity(0.0, ORIGIN, 0.0) == ORIGIN


def test_profile_wind_interpolates_linearly_between_levels():
    wind = ProfileWind([0.0, 100.0, 1000.0], [(0, 0, 0), (4, 2, 0), (22, -7, 1)])
    assert wind.velocity(0.0, ORIGIN, 100.0) == Vector(4.0, 2.0, 0.0)  # exact at a level
    # 550 m is halfway between 100 and 1000 m: the mean of the two levels (exact in binary).
    assert wind.velocity(0.0, ORIGIN, 550.0) == Vector(13.0, -2.5, 0.5)
    assert wind.velocity(0.0, ORIGIN, 25.0) == Vector(1.0, 0.5, 0.0)
    # Clamped outside by default: no extrapolation.
    assert wind.velocity(0.0, ORIGIN, -50.0) == ORIGIN
    assert wind.velocity(0.0, ORIGIN, 5000.0) == Vector(22.0, -7.0, 1.0)


def test_profile_wind_repr_names_its_levels():
    # repr(Environment) shows its wind: this raised AttributeError (a field that no longer exists)
    wind = ProfileWind([0.0, 100.0, 1000.0], [(0, 0, 0), (4, 2, 0), (22, -7, 1)])
    assert repr(wind) == "ProfileWind(<3 levels from 0.0 to 1000.0 m>, outside='clamp')"


def test_profile_wind_strict_policy_and_bad_tables():
    strict = ProfileWind([0.0, 10.0], [(0, 0, 0), (1, 0, 0)], outside="raise")
    with pytest.raises(TableError, match=r"x = 11.0 is outside the table range \[0.0, 10.0\]"):
        strict.velocity(0.0, ORIGIN, 11.0)
    with pytest.raises(TableError, match=r"velocities must have shape \(n, 3\)"):
        ProfileWind([0.0, 10.0], [(0, 0), (1, 0)])
    with pytest.raises(TableError, match="duplicate keys"):
        ProfileWind([0.0, 0.0], [(0, 0, 0), (1, 0, 0)])
    with pytest.raises(TableError, match=r"values must have shape \(3,\) or \(3, k\)"):
        ProfileWind([0.0, 1.0, 2.0], [(0, 0, 0), (1, 0, 0)])


def test_single_level_profile_is_a_constant_wind():
    wind = ProfileWind([500.0], [(2, 1, 0)])
    assert wind.velocity(0.0, ORIGIN, -1e4) == wind.velocity(0.0, ORIGIN, 1e4) == Vector(2.0, 1.0, 0.0)


def test_callable_wind_and_its_checks():
    gust = CallableWind(lambda t, p: Vector(math.sin(t), 0.0, 0.001 * p.z))
    assert gust.velocity(math.pi / 2, Vector(0, 0, 1000), 1000.0) == Vector(1.0, 0.0, 1.0)
    assert CallableWind(lambda t, p: (1, 2, 3)).velocity(0.0, ORIGIN, 0.0) == Vector(1.0, 2.0, 3.0)
    with pytest.raises(CallbackError, match="must return a Vector of 3 finite numbers"):
        CallableWind(lambda t, p: "east").velocity(0.0, ORIGIN, 0.0)
    with pytest.raises(CallbackError, match=r"got \(nan, 0, 0\) at t = 2.0"):
        CallableWind(lambda t, p: (math.nan, 0, 0)).velocity(2.0, ORIGIN, 0.0)
    with pytest.raises(InvalidTypeError, match="needs a callable"):
        CallableWind(42)


def test_as_wind_model_conversions():
    assert as_wind_model(None).velocity(0.0, ORIGIN, 0.0) == ORIGIN
    assert as_wind_model((1, 0, 0)).velocity(0.0, ORIGIN, 0.0) == Vector(1.0, 0.0, 0.0)
    assert isinstance(as_wind_model(lambda t, p: ORIGIN), CallableWind)
    model = ConstantWind()
    assert as_wind_model(model) is model
    with pytest.raises(InvalidTypeError, match="wind must be a WindModel, None, a Vector or a callable"):
        as_wind_model("north")


# ---------------------------------------------------------------------- altitude
def test_altitude_functions():
    assert FlatEarthAltitude()(Vector(5, 6, 7)) == 7.0
    assert FlatEarthAltitude(1401.0)(Vector(0, 0, -1)) == 1400.0
    assert SphericalEarthAltitude(6.0e6)(Vector(3.6e6, 4.8e6, 0.0)) == 0.0
    assert SphericalEarthAltitude().radius == 6371008.8


# ---------------------------------------------------------------------- environment
def test_environment_defaults_give_ussa76_conditions_at_the_position():
    env = Environment()
    state = RigidBodyState3DoF(Vector(10, 20, 11000.0), Vector(100, 0, 0))
    c = env.conditions(1.0, state)
    ref = StandardAtmosphere1976().properties(11000.0)
    assert isinstance(c, LocalConditions)
    assert c.altitude == 11000.0
    assert (c.temperature, c.pressure, c.density, c.speed_of_sound, c.dynamic_viscosity) == (
        ref.temperature,
        ref.pressure,
        ref.density,
        ref.speed_of_sound,
        ref.dynamic_viscosity,
    )
    assert c.wind == ORIGIN and c.gravity == Vector(0.0, 0.0, -9.80665)
    assert c.kinematic_viscosity == c.dynamic_viscosity / c.density
    assert env(1.0, state) == c


def test_local_conditions_are_immutable_and_hashable():
    c = Environment().conditions(0.0, RigidBodyState())
    with pytest.raises(AttributeError):
        c.density = 2.0
    assert hash(c) == hash(Environment().conditions(0.0, RigidBodyState()))
    assert c._fields == (
        "altitude",
        "temperature",
        "pressure",
        "density",
        "dynamic_viscosity",
        "speed_of_sound",
        "wind",
        "gravity",
    )
    assert not dataclasses.is_dataclass(c)


def test_launch_site_elevation_shifts_the_atmosphere_and_the_wind_profile():
    wind = ProfileWind([1000.0, 2000.0], [(0, 0, 0), (10, 0, 0)])
    env = Environment(wind=wind, altitude=FlatEarthAltitude(1500.0))
    c = env.conditions(0.0, RigidBodyState3DoF(Vector(0, 0, 250.0)))
    assert c.altitude == 1750.0
    assert c.density == StandardAtmosphere1976().density(1750.0)
    assert c.wind == Vector(7.5, 0.0, 0.0)  # the profile at 1750 m, not at z = 250 m


def test_callable_wind_receives_time_and_position():
    seen = []

    def wind(t, position):
        seen.append((t, position))
        return Vector(t, 0.0, 0.0)

    env = Environment(ConstantAtmosphere(), wind=wind)
    c = env.conditions(4.0, RigidBodyState3DoF(Vector(1, 2, 3)))
    assert c.wind == Vector(4.0, 0.0, 0.0) and seen == [(4.0, Vector(1.0, 2.0, 3.0))]


def test_earth_centred_environment_with_j2_gravity():
    radius = 6378137.0
    env = Environment(gravity=J2Gravity(), altitude=SphericalEarthAltitude(radius))
    position = Vector(radius + 9144.0, 0.0, 0.0)
    c = env.conditions(0.0, RigidBodyState(position))
    # Sum of squares then sqrt then subtract: round-off of ~1e-9 m at 6.4e6 m.
    assert c.altitude == pytest.approx(9144.0, abs=1e-6)
    assert c.gravity == J2Gravity().acceleration(position)


def test_state_lists_and_6dof_states_work():
    env = Environment(ConstantAtmosphere(), gravity=UniformGravity())
    sl = StateList(RigidBodyState(Vector(0, 0, 50)), fuel=1.0)
    assert env.conditions(0.0, sl).altitude == 50.0


def test_environment_rejects_bad_components():
    with pytest.raises(InvalidTypeError, match="atmosphere must be an Atmosphere"):
        Environment(atmosphere="ussa76")
    with pytest.raises(InvalidTypeError, match="gravity must be a GravityModel"):
        Environment(gravity=Vector(0, 0, -9.8))
    with pytest.raises(InvalidTypeError, match="altitude must be a callable"):
        Environment(altitude=0.0)
    bad = Environment(altitude=lambda p: "high")
    with pytest.raises(CallbackError, match="must return a finite float"):
        bad.conditions(0.0, RigidBodyState())
    assert Environment(ConstantAtmosphere(), altitude=lambda p: 12).altitude(ORIGIN) == 12.0


def test_environment_propagates_the_atmosphere_range_policy():
    env = Environment()
    with pytest.raises(TableError, match="outside the range"):
        env.conditions(0.0, RigidBodyState3DoF(Vector(0, 0, 1.0e5)))
    clamped = Environment(StandardAtmosphere1976(outside="clamp"))
    c = clamped.conditions(0.0, RigidBodyState3DoF(Vector(0, 0, 1.0e5)))
    assert c.altitude == 1.0e5 and c.density == StandardAtmosphere1976().density(86000.0)
