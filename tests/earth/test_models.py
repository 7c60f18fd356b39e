"""Earth models and constants: values, gravity, altitude, immutability, errors."""

import dataclasses
import math

import numpy as np
import pytest

from rigidmotion.earth import constants as c
from rigidmotion.earth.models import (
    FLAT_EARTH,
    NESC_ROTATING_SPHERICAL_EARTH,
    NESC_SPHERICAL_EARTH,
    NESC_WGS84_EARTH,
    ROTATING_SPHERICAL_EARTH,
    SPHERICAL_EARTH,
    WGS84_EARTH,
    EarthModel,
    EllipsoidalEarth,
    FlatEarth,
    SphericalEarth,
)
from rigidmotion.environment import Environment, J2Gravity, PointMassGravity, UniformGravity
from rigidmotion.errors import InvalidValueError, NonFiniteError
from rigidmotion.states import RigidBodyState3DoF
from rigidmotion.vector import Vector

EPS = np.finfo(float).eps


def test_unit_factors():
    assert c.FT == 0.3048  # international foot, exact by definition
    assert c.SLUG == 14.59390294  # the factor given with the check-case data
    # slug = lbf s^2 / ft = 0.45359237 kg * 9.80665 / 0.3048: 14.59390294 agrees to 2e-10
    assert abs(c.SLUG / (0.45359237 * 9.80665 / 0.3048) - 1.0) < 3e-10
    assert c.SLUG_FT2 == c.SLUG * 0.3048 * 0.3048
    assert abs(c.LBF - 4.4482216152605) <= 1e-13  # exact lbf, printed to 14 significant digits
    assert math.pi == 180.0 * c.DEG


def test_wgs84_and_check_case_constants():
    # NIMA TR8350.2 Table 3.1 defining parameters
    assert c.WGS84_SEMI_MAJOR_AXIS == 6378137.0 and c.WGS84_INVERSE_FLATTENING == 298.257223563
    assert c.WGS84_GM == 3.986004418e14 and c.WGS84_ROTATION_RATE == 7.292115e-5
    assert c.WGS84_AUTHALIC_RADIUS == 6371007.1809  # TR8350.2 Table 3.3, R2
    # NASA/TM-2015-218675 Table 73 and the initial-conditions workbook
    assert c.NESC_J2 == 0.00108262982
    # The published simulators start cases 4-5 at 20,932,254.5305 ft from the centre, 30,000 ft up.
    assert c.NESC_SPHERE_RADIUS == 20902254.5305 * 0.3048
    # the study's a in feet (Table 73 prints 20925646.32546 ft): 6378137 / 0.3048 to 7e-7 ft
    assert abs(c.WGS84_SEMI_MAJOR_AXIS / c.FT - 20925646.32546) < 1e-6


def test_ready_made_models():
    assert FLAT_EARTH.rotation_rate == 0.0 and isinstance(FLAT_EARTH.gravity, UniformGravity)
    assert FLAT_EARTH.gravity.vector == Vector(0.0, 0.0, -9.80665)
    assert SPHERICAL_EARTH.rotation_rate == 0.0 and isinstance(SPHERICAL_EARTH.gravity, PointMassGravity)
    assert ROTATING_SPHERICAL_EARTH.rotation_rate == 7.292115e-5
    assert SPHERICAL_EARTH.radius == 6371007.1809 and SPHERICAL_EARTH.gravity.mu == 3.986004418e14
    assert isinstance(WGS84_EARTH.gravity, J2Gravity) and WGS84_EARTH.rotation_rate == 7.292115e-5
    assert WGS84_EARTH.gravity.j2 == c.WGS84_J2 and WGS84_EARTH.gravity.radius == 6378137.0
    assert NESC_WGS84_EARTH.gravity.j2 == 0.00108262982 and NESC_WGS84_EARTH.flattening == c.WGS84_FLATTENING
    assert NESC_SPHERICAL_EARTH.rotation_rate == 0.0 and NESC_SPHERICAL_EARTH.radius == c.NESC_SPHERE_RADIUS
    assert NESC_ROTATING_SPHERICAL_EARTH.rotation_rate == 7.292115e-5
    for model in (FLAT_EARTH, SPHERICAL_EARTH, WGS84_EARTH, NESC_ROTATING_SPHERICAL_EARTH):
        assert isinstance(model, EarthModel)
        assert model.angular_velocity == Vector(0.0, 0.0, model.rotation_rate)


def test_models_are_immutable_and_compare_by_value():
    assert EllipsoidalEarth() == WGS84_EARTH and hash(EllipsoidalEarth()) == hash(WGS84_EARTH)
    assert EllipsoidalEarth(j2=c.NESC_J2) != WGS84_EARTH
    for model in (FlatEarth(), SphericalEarth(), EllipsoidalEarth()):
        with pytest.raises(dataclasses.FrozenInstanceError):
            model.rotation_rate = 1.0  # type: ignore[misc]
    namespace = {
        "SphericalEarth": SphericalEarth,
        "EllipsoidalEarth": EllipsoidalEarth,
        "FlatEarth": FlatEarth,
    }
    for model in (FLAT_EARTH, NESC_ROTATING_SPHERICAL_EARTH, NESC_WGS84_EARTH):
        assert eval(repr(model), namespace) == model


def test_spherical_altitude_and_geodetic():
    earth = SphericalEarth(radius=6.0e6)
    p = Vector(3.6e6, 0.0, 4.8e6 + 8.0e3)  # |p| computed below
    radius = math.hypot(3.6e6, 4.8e6 + 8.0e3)
    assert abs(earth.altitude(p) - (radius - 6.0e6)) <= np.spacing(radius)
    g = earth.geodetic(p)
    assert g.latitude == math.atan2(4.8e6 + 8.0e3, 3.6e6)  # geocentric = geodetic on a sphere
    assert abs(g.altitude - earth.altitude(p)) <= np.spacing(radius)
    back = earth.position(*g)
    assert (back - p).norm() <= 4 * EPS * radius  # a few roundings of |r|


def test_altitude_does_not_depend_on_longitude():
    # so the altitude of an ECI position is that of its ECEF position
    for model in (NESC_WGS84_EARTH, SPHERICAL_EARTH):
        p = model.position(0.4, 0.0, 3000.0)
        for lon in (0.5, -2.0, 3.0):
            turned = Vector(p.x * math.cos(lon), p.x * math.sin(lon), p.z)
            assert abs(model.altitude(turned) - 3000.0) <= 1e-8  # ~8 ulps of 6.4e6 m


def test_ellipsoidal_gravity_at_the_check_case_start():
    # Check-case 1 starts 30,000 ft above the equator. J2 gravitation there, from the
    # study's potential (eq. 29-31 of NASA/TM-2015-218675 Vol. II), evaluated by hand:
    # g = mu / r^2 (1 + 3/2 J2 (a / r)^2), directed at the centre.
    r = c.WGS84_SEMI_MAJOR_AXIS + 30000 * c.FT
    expected = c.WGS84_GM / r**2 * (1.0 + 1.5 * c.NESC_J2 * (c.WGS84_SEMI_MAJOR_AXIS / r) ** 2)
    g = NESC_WGS84_EARTH.gravity.acceleration(NESC_WGS84_EARTH.position(0.0, 0.0, 30000 * c.FT))
    assert abs(g.x + expected) <= 4 * EPS * expected and g.y == 0.0 and g.z == 0.0


def test_flat_earth():
    earth = FlatEarth(gravity_magnitude=9.8, elevation=1400.0)
    assert earth.altitude(Vector(10.0, -3.0, 50.0)) == 1450.0
    assert earth.gravity.acceleration(Vector(1, 2, 3)) == Vector(0.0, 0.0, -9.8)
    q = earth.ned_to_ecef(0.3, 0.2)
    assert q == earth.ned_to_ecef_at(Vector(1.0, 2.0, 3.0))
    tol = 4 * EPS  # sqrt(0.5) components
    assert max(abs(a - b) for a, b in zip(q.rotate(Vector(1, 0, 0)), (0, 1, 0), strict=True)) <= tol
    assert max(abs(a - b) for a, b in zip(q.rotate(Vector(0, 1, 0)), (1, 0, 0), strict=True)) <= tol
    assert max(abs(a - b) for a, b in zip(q.rotate(Vector(0, 0, 1)), (0, 0, -1), strict=True)) <= tol
    with pytest.raises(InvalidValueError, match="a FlatEarth has no latitude or longitude"):
        earth.geodetic(Vector(0, 0, 0))
    with pytest.raises(InvalidValueError, match="use SphericalEarth or EllipsoidalEarth"):
        earth.position(0.0, 0.0, 0.0)


def test_models_work_as_environment_altitude_functions():
    env = Environment(gravity=NESC_WGS84_EARTH.gravity, altitude=NESC_WGS84_EARTH.altitude)
    state = RigidBodyState3DoF(NESC_WGS84_EARTH.position(0.0, 0.0, 9144.0))
    conditions = env.conditions(0.0, state)
    assert abs(conditions.altitude - 9144.0) <= 1e-8  # round-trip accuracy at 6.4e6 m
    assert conditions.gravity.x < -9.78


def test_bad_model_parameters():
    with pytest.raises(InvalidValueError, match=r"radius must be > 0, got -1\.0"):
        SphericalEarth(radius=-1.0)
    with pytest.raises(InvalidValueError, match="mu must be > 0"):
        EllipsoidalEarth(mu=0.0)
    with pytest.raises(InvalidValueError, match=r"flattening must be in \[0, 1\)"):
        EllipsoidalEarth(flattening=-0.1)
    with pytest.raises(NonFiniteError, match="rotation_rate must be finite"):
        EllipsoidalEarth(rotation_rate=float("nan"))
    with pytest.raises(InvalidValueError, match="gravity_magnitude must be >= 0"):
        FlatEarth(gravity_magnitude=-9.8)
