"""Launch sites, launch angles and KML ground tracks."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ElementTree

import numpy as np
import pytest

from rigidmotion import Quaternion, Vector
from rigidmotion.aero import AIRCRAFT_AXES
from rigidmotion.earth.geodetic import WGS84_ELLIPSOID
from rigidmotion.errors import InvalidValueError
from rigidmotion.launch import (
    LaunchSite,
    flight_path_angle_deg,
    heading_deg,
    launch_orientation,
    nose_angles,
    write_kml,
)

# Angles go through sin/cos/asin/atan2 of unit vectors: round-off of a few ulps of 1 in the
# direction, amplified near the poles of asin (elevation 90) by 1/sqrt(eps); 1e-6 degrees
# bounds both with a wide margin while any convention error (>= degrees) fails.
ANGLE_TOL = 1e-6


@pytest.mark.parametrize("axes", [None, AIRCRAFT_AXES])
@pytest.mark.parametrize("elevation", [-30.0, 0.0, 10.0, 45.0, 85.0, 89.9])
@pytest.mark.parametrize("azimuth", [0.0, 37.0, 90.0, 180.0, 271.5])
def test_orientation_points_the_nose(axes, elevation, azimuth):
    kwargs = {} if axes is None else {"axes": axes}
    q = launch_orientation(elevation, azimuth, **kwargs)
    el, az = nose_angles(q, **kwargs)
    assert el == pytest.approx(elevation, abs=ANGLE_TOL)
    assert (az - azimuth + 180.0) % 360.0 - 180.0 == pytest.approx(0.0, abs=ANGLE_TOL)
    assert abs(q.norm() - 1.0) < 1e-15 * 4


def test_rocket_east_launch_is_the_pitch_euler_angle():
    # Nose +z tilted towards the east by 90 - elevation: a rotation about +y (north)
    # of the 3-2-1 Euler "pitch" 90 - elevation.
    q = launch_orientation(80.0, 90.0)
    euler = Quaternion.from_euler(0.0, math.radians(10.0), 0.0)
    assert max(abs(a - b) for a, b in zip(q, euler, strict=True)) < 1e-15 * 8


def test_aircraft_wings_level():
    q = launch_orientation(20.0, 45.0, axes=AIRCRAFT_AXES)
    right = q.rotate(Vector(0.0, 1.0, 0.0))
    down = q.rotate(Vector(0.0, 0.0, 1.0))
    assert abs(right.z) < 1e-15 * 4  # wings level: the right wing stays horizontal
    assert down.z < 0.0  # body +z below the nose


def test_heading_and_flight_path_angle():
    assert heading_deg([1.0, 0.0, 5.0]) == 90.0
    assert heading_deg([0.0, -1.0, 0.0]) == 180.0
    assert heading_deg([0.0, 0.0, 1.0]) == 0.0
    assert flight_path_angle_deg([0.0, 0.0, -3.0]) == -90.0
    assert flight_path_angle_deg([0.0, 0.0, 0.0]) == 0.0


def test_site_geodetic_up_and_north():
    site = LaunchSite(32.99, -106.97, 1401.0)  # a desert launch site
    lat, lon, alt = site.geodetic([[0.0, 0.0, 0.0], [0.0, 0.0, 1000.0], [0.0, 1000.0, 0.0]])
    # Straight up: the altitude grows by exactly the height (ECEF round trip to ~1e-9 m).
    assert alt[0] == pytest.approx(1401.0, abs=1e-6) and alt[1] == pytest.approx(2401.0, abs=1e-6)
    assert lat[1] == pytest.approx(32.99, abs=1e-9) and lon[1] == pytest.approx(-106.97, abs=1e-9)
    # 1 km north on the tangent plane: latitude grows by d / (M + h) rad (meridian radius M);
    # the tangent plane leaves the ellipsoid by d^2 / 2R ~ 0.08 m, whose effect on latitude is
    # second order: relative 1e-6 of the change is a safe bound.
    a, e2 = WGS84_ELLIPSOID.semi_major_axis, WGS84_ELLIPSOID.eccentricity_squared
    s = math.sin(math.radians(32.99))
    meridian = a * (1 - e2) / (1 - e2 * s * s) ** 1.5
    expected = math.degrees(1000.0 / (meridian + 1401.0))
    assert lat[2] - 32.99 == pytest.approx(expected, rel=1e-6)
    assert alt[2] - 1401.0 == pytest.approx(1000.0**2 / (2 * 6.37e6), rel=0.02)
    assert site.altitude_agl([[1.0, 2.0, 3.0]]).tolist() == [3.0]


def test_site_validation():
    with pytest.raises(InvalidValueError, match=r"latitude_deg must be in \[-90, 90\]"):
        LaunchSite(95.0, 0.0)
    with pytest.raises(InvalidValueError, match="positions_enu must be finite"):
        LaunchSite().geodetic([1.0, 2.0, 3.0])
    with pytest.raises(InvalidValueError, match=r"elevation_deg must be in \[-90, 90\]"):
        launch_orientation(91.0, 0.0)


def test_kml_ground_track(tmp_path):
    site = LaunchSite(45.0, 7.0, 200.0)
    positions = np.array([[0.0, 0.0, 0.0], [100.0, 50.0, 500.0], [300.0, 80.0, 0.0]])
    path = write_kml(tmp_path / "track.kml", positions, site, name="flight <1>")
    root = ElementTree.parse(path).getroot()
    ns = {"k": "http://www.opengis.net/kml/2.2"}
    rows = root.find(".//k:coordinates", ns).text.split()
    assert len(rows) == 3
    lon, lat, alt = (float(v) for v in rows[0].split(","))
    assert (lat, lon) == pytest.approx((45.0, 7.0), abs=1e-9) and alt == pytest.approx(200.0, abs=1e-3)
    assert root.find(".//k:name", ns).text == "flight <1>"
    assert not list(tmp_path.glob(".*.tmp"))
