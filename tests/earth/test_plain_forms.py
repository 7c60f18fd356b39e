"""The plain-float forms of the frames, geodesy, Euler angles, course line and aircraft air data.

Each is the one definition of its formula: the objects' methods call it (checked here against
independent forms: rotation matrices, closed forms, round trips), and compiled code calls it
too, where numba must give the same bits as CPython (checked on random inputs), so that the
compiled F-16 (:mod:`rigidmotion.verify.compiled_f16`) computes what the Python path does.
"""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest

from rigidmotion import Quaternion, Vector
from rigidmotion.aero import SEA_LEVEL_DENSITY, aircraft_angles, equivalent_airspeed
from rigidmotion.earth.frames import (
    ecef_to_eci_quaternion,
    ecef_to_eci_rotation,
    eci_to_ecef,
    ned_to_ecef_matrix,
    ned_to_ecef_quaternion,
    ned_to_ecef_rotation,
    rotate_ecef_to_eci,
    rotate_eci_to_ecef,
)
from rigidmotion.earth.geodetic import WGS84_ELLIPSOID, Ellipsoid, latitude_altitude
from rigidmotion.earth.navigation import rhumb_line_offset
from rigidmotion.errors import InvalidValueError
from rigidmotion.quaternion import quaternion_multiply, quaternion_rotate, quaternion_to_euler

EPS = sys.float_info.epsilon
A, E2, B = (
    WGS84_ELLIPSOID.semi_major_axis,
    WGS84_ELLIPSOID.eccentricity_squared,
    WGS84_ELLIPSOID.semi_minor_axis,
)


def test_quaternion_to_euler_normalizes_what_is_not_a_unit_quaternion() -> None:
    q = Quaternion.from_euler(0.1, 0.2, 0.3)
    assert q.to_euler() == quaternion_to_euler(*q.unit())  # the method is the plain form
    # 3 q: divided by sqrt(9 |q|^2), each component within 2 ulp of q's (a square root and a
    # division); the angles are atan2s of sums of components with arguments of order 1 away
    # from gimbal lock, so they move by a few eps: 8 eps.
    scaled = quaternion_to_euler(*(3.0 * c for c in q))
    assert max(abs(a - b) for a, b in zip(scaled, q.to_euler(), strict=True)) <= 8 * EPS
    # at gimbal lock the convention holds in the plain form too: roll 0, yaw carries the turn
    locked = Quaternion.from_euler(0.0, 0.5 * math.pi, 0.4)
    roll, pitch, yaw = quaternion_to_euler(*locked)
    assert (
        roll == 0.0
        and pitch == pytest.approx(0.5 * math.pi, abs=4e-8)
        and yaw == pytest.approx(0.4, abs=1e-15)
    )


def test_quaternion_multiply_composes_rotations() -> None:
    a, b = Quaternion.from_euler(0.3, -0.2, 1.1), Quaternion.from_euler(-1.0, 0.4, 0.2)
    v = (0.3, -1.2, 2.0)
    ab = quaternion_multiply(*a, *b)
    # (a b) v = a (b v): the composition, to the rounding of three rotations (|v| = 2.4, ~4 eps each)
    expected = a.rotate(b.rotate(Vector(*v)))
    assert np.allclose(quaternion_rotate(*ab, *v), expected, rtol=0.0, atol=16 * EPS * 2.4)
    assert tuple(a * b) == ab


def test_frame_rotations_are_the_matrices_and_inverses() -> None:
    lat, lon, angle = 0.7, -2.9, 1.3
    q = ned_to_ecef_rotation(lat, lon)
    assert tuple(ned_to_ecef_quaternion(lat, lon)) == q
    matrix = ned_to_ecef_matrix(lat, lon)  # columns north, east, down from their sines and cosines
    for k, axis in enumerate(((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))):
        # a quaternion rotation of a unit vector: a few eps per component (8 eps allowed)
        assert np.allclose(quaternion_rotate(*q, *axis), matrix[:, k], rtol=0.0, atol=8 * EPS)
    v = (7.0e6, -3.0e5, 2.0e6)
    back = rotate_ecef_to_eci(angle, *rotate_eci_to_ecef(angle, *v))
    assert np.allclose(back, v, rtol=0.0, atol=4 * EPS * 7.3e6)  # two 2-D rotations of |v| = 7.3e6 m
    assert tuple(eci_to_ecef(Vector(*v), 2.0, 0.65)) == rotate_eci_to_ecef(0.65 * 2.0, *v)
    turn = ecef_to_eci_rotation(angle)
    assert tuple(ecef_to_eci_quaternion(2.0, 0.65)) == ecef_to_eci_rotation(0.65 * 2.0)
    assert np.allclose(
        quaternion_rotate(*turn, *v), rotate_ecef_to_eci(angle, *v), rtol=0.0, atol=8 * EPS * 7.3e6
    )


def test_latitude_altitude_closed_forms_and_the_centre() -> None:
    # round trip of a few ulps of max(|r|, a) (module notes of earth.geodetic: 4 nm at the surface)
    for lat, h in ((0.3, 1000.0), (-1.2, 86000.0), (1.5707, -400.0)):
        r = WGS84_ELLIPSOID.to_ecef(lat, 0.4, h)
        latitude, altitude = latitude_altitude(*r, A, E2, B)
        assert latitude == pytest.approx(lat, abs=1e-15) and altitude == pytest.approx(h, abs=1e-8)
    assert latitude_altitude(0.0, 0.0, -6356852.0, A, E2, B) == (-0.5 * math.pi, 6356852.0 - B)  # polar axis
    assert latitude_altitude(0.0, 6378237.0, 0.0, A, E2, B) == (0.0, 100.0)  # equatorial plane
    assert latitude_altitude(3.0, 4.0, 0.0, 5.0, 0.0, 5.0) == (0.0, 0.0)  # a sphere of radius 5
    inside = latitude_altitude(1000.0, 0.0, 2000.0, A, E2, B)  # within a e^2 (43 km) of the centre
    assert all(math.isnan(x) for x in inside)
    with pytest.raises(InvalidValueError, match="within a e"):
        Ellipsoid(A, WGS84_ELLIPSOID.flattening).altitude(Vector(1000.0, 0.0, 2000.0))


def test_rhumb_line_offset_closed_forms() -> None:
    m, n = 6335439.0, 6378137.0
    assert rhumb_line_offset(0.01, 0.0, 0.0, 0.0, m, n, 0.0) == 0.0  # on a line due north
    # east of a northward line at the equator: dlon N. The longitude difference is wrapped through
    # (d + 180) % 360 - 180, which rounds it to the ulp of 180 deg (2.8e-14 deg, relative 2.8e-11
    # of 0.001 deg), also across the date line: rel 1e-10.
    east = math.radians(0.001) * n
    assert rhumb_line_offset(0.0, 0.001, 0.0, 0.0, m, n, 0.0) == pytest.approx(east, rel=1e-10)
    assert rhumb_line_offset(0.0, -179.9995, 0.0, 179.9995, m, n, 0.0) == pytest.approx(east, rel=1e-10)
    # left of an eastward line (course 90 deg): north is left, -north
    assert rhumb_line_offset(0.001, 0.0, 0.0, 0.0, m, n, 0.5 * math.pi) == pytest.approx(
        -math.radians(0.001) * m, rel=1e-15
    )


def test_aircraft_angles_invert_the_wind_axes() -> None:
    # Stevens & Lewis eq. 2.3-6: u = V cos a cos b, v = V sin b, w = V sin a cos b
    speed, alpha, beta = 180.0, math.radians(7.0), math.radians(-3.0)
    u, v, w = (speed * math.cos(alpha) * math.cos(beta), speed * math.sin(beta),
               speed * math.sin(alpha) * math.cos(beta))  # fmt: skip
    a, b = aircraft_angles(u, v, w, math.sqrt(u * u + v * v + w * w))
    assert a == pytest.approx(alpha, abs=8 * EPS) and b == pytest.approx(beta, abs=8 * EPS)
    assert aircraft_angles(0.0, 0.0, 0.0, 0.0) == (0.0, 0.0)
    assert aircraft_angles(0.0, 1.0 + 4 * EPS, 0.0, 1.0)[1] == 0.5 * math.pi  # |v| > V by rounding: clamped
    assert equivalent_airspeed(100.0, SEA_LEVEL_DENSITY) == 100.0
    assert equivalent_airspeed(100.0, 0.25 * SEA_LEVEL_DENSITY) == 50.0


def _inputs(count: int) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(16)
    q = rng.standard_normal((count, 4))
    q /= np.linalg.norm(q, axis=1)[:, None]
    q[::3] *= 1.0 + 1e-9 * rng.standard_normal((len(q[::3]), 1))  # not normalized
    q[1::7] = [math.cos(0.7), 0.0, math.sin(0.7), 0.0]  # near gimbal lock (pitch 80 deg)
    lat = rng.uniform(-0.5 * math.pi, 0.5 * math.pi, count)
    lon = rng.uniform(-math.pi, math.pi, count)
    h = rng.uniform(-5000.0, 2.0e6, count)
    r = WGS84_ELLIPSOID.to_ecef_array(lat, lon, h)
    r[::11, :2] = 0.0  # polar axis
    r[5::11, 2] = 0.0  # equatorial plane
    r[7::11] *= 1e-3  # within a e^2 of the centre: NaN
    deg = np.degrees(np.stack([lat, lon], axis=1))
    return {
        "q": q,
        "r": r,
        "angle": rng.uniform(-30.0, 30.0, count),
        "deg": deg,
        "v": rng.standard_normal((count, 3)),
    }


def test_the_compiled_plain_forms_give_the_same_bits() -> None:
    pytest.importorskip("numba")
    from rigidmotion.compiled._jit import njit

    @njit(cache=False)  # numba's cache would not see an edit of the functions it inlines
    def compiled(q, r, angle, deg, v, out):
        for i in range(q.shape[0]):
            w, x, y, z = q[i, 0], q[i, 1], q[i, 2], q[i, 3]
            out[i, 0:3] = quaternion_to_euler(w, x, y, z)
            out[i, 3:7] = quaternion_multiply(w, x, y, z, q[i - 1, 0], q[i - 1, 1], q[i - 1, 2], q[i - 1, 3])
            out[i, 7:9] = latitude_altitude(r[i, 0], r[i, 1], r[i, 2], A, E2, B)
            out[i, 9:12] = rotate_eci_to_ecef(angle[i], r[i, 0], r[i, 1], r[i, 2])
            out[i, 12:15] = rotate_ecef_to_eci(angle[i], r[i, 0], r[i, 1], r[i, 2])
            out[i, 15:19] = ecef_to_eci_rotation(angle[i])
            out[i, 19:23] = ned_to_ecef_rotation(math.radians(deg[i, 0]), math.radians(deg[i, 1]))
            out[i, 23] = rhumb_line_offset(deg[i, 0], deg[i, 1], deg[i - 1, 0], deg[i - 1, 1], 6.34e6, 6.38e6,
                                           angle[i])  # fmt: skip
            speed = math.sqrt(v[i, 0] * v[i, 0] + v[i, 1] * v[i, 1] + v[i, 2] * v[i, 2])
            out[i, 24:26] = aircraft_angles(v[i, 0], v[i, 1], v[i, 2], speed)
            out[i, 26] = equivalent_airspeed(speed, abs(v[i, 0]))

    def python(q, r, angle, deg, v):
        rows = []
        for i in range(len(q)):
            w, x, y, z = q[i].tolist()
            position = r[i].tolist()
            speed = math.sqrt(v[i, 0] * v[i, 0] + v[i, 1] * v[i, 1] + v[i, 2] * v[i, 2])
            row = [*quaternion_to_euler(w, x, y, z), *quaternion_multiply(w, x, y, z, *q[i - 1].tolist())]
            row += [*latitude_altitude(*position, A, E2, B), *rotate_eci_to_ecef(angle[i], *position)]
            row += [*rotate_ecef_to_eci(angle[i], *position), *ecef_to_eci_rotation(angle[i])]
            row += ned_to_ecef_rotation(math.radians(deg[i, 0]), math.radians(deg[i, 1]))
            row.append(rhumb_line_offset(*deg[i].tolist(), *deg[i - 1].tolist(), 6.34e6, 6.38e6, angle[i]))
            row += [*aircraft_angles(*v[i].tolist(), speed), equivalent_airspeed(speed, abs(v[i, 0]))]
            rows.append(row)
        return np.array(rows)

    data = _inputs(4000)
    args = (data["q"], data["r"], data["angle"], data["deg"], data["v"])
    out = np.empty((len(data["q"]), 27))
    compiled(*args, out)
    expected = python(*args)
    assert np.isnan(expected[7::11, 7]).all()  # the points near the centre are NaN on both
    np.testing.assert_array_equal(out, expected)  # NaN where NaN, every other value to the bit
