"""Check-case 13.4's desired track: placed at the aircraft's position at the step, on both engines.

The package README drives 13.4's ``lateralDeviationError`` by the step, "initially in the amount
-2,000 ft": the track is 2,000 ft right of where the aircraft is at 20 s (``CourseLine``'s notes).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigidmotion.earth import FT, LBF, NESC_WGS84_EARTH
from rigidmotion.errors import InvalidValueError
from rigidmotion.verify.autopilot import CourseLine, Step
from rigidmotion.verify.columns import study_columns
from rigidmotion.verify.f16cases import f16_check_case

STEP_AT, OFFSET_FT = 20.0, 2000.0


def _flown(engine: str) -> tuple[object, object]:
    flight = f16_check_case("13.4").flight()
    return flight, flight.run(STEP_AT + 0.5, engine=engine)


def _ulp_ft(line: CourseLine) -> float:
    """The distance (ft) of a few ulps of a latitude or longitude in degrees at the line's reference
    point: the rounding of a position there, whatever the formula (4 ulps, two conversions each way)."""
    m, n = line.radii
    lat = math.radians(line.latitude_deg)
    ulp = max(np.spacing(abs(line.latitude_deg)), np.spacing(abs(line.longitude_deg)))
    return 4.0 * math.radians(ulp) * max(m, n * math.cos(lat)) / FT


def test_the_track_is_offset_exactly_2000_ft_right_of_the_aircraft_at_the_step() -> None:
    flight, trajectory = _flown("python")
    t, latitude, longitude = trajectory.metadata["course_line_placed"]
    assert t == STEP_AT
    i = int(np.flatnonzero(trajectory.t == STEP_AT)[-1])  # the right limit (two samples at the step)
    # the reference point is the aircraft's geodetic position at the step, the one the law is fed
    # (the recorded sample and the integrator's state at the segment's end may round apart: ulps)
    k = flight.forces.condition(STEP_AT, trajectory.state_at(i))
    assert abs(latitude - k.latitude_deg) <= 4.0 * np.spacing(abs(latitude))
    assert abs(longitude - k.longitude_deg) <= 4.0 * np.spacing(abs(longitude))
    columns = study_columns(flight, trajectory)  # the recorded loads use the placed line too
    assert columns["aero_bodyMoment_ftlbf_L"][i] == flight.as_flown(trajectory).forces.aerodynamic_loads(
        STEP_AT, trajectory.state_at(i)).moment[0] / (LBF * FT)  # fmt: skip
    law = flight.as_flown(trajectory).forces.controller
    line = law.course_line
    assert (line.latitude_deg, line.longitude_deg) == (latitude, longitude) and not line.placed_at_engagement
    # at the step the aircraft is exactly 2,000 ft left of its desired track (the README's -2,000)
    assert line.deviation_ft(STEP_AT, latitude, longitude) == -OFFSET_FT
    assert abs(line.deviation_ft(STEP_AT, k.latitude_deg, k.longitude_deg) + OFFSET_FT) <= _ulp_ft(line)
    # the track: 2,000 ft to the right (course + 90 deg), laterally, parallel to the course
    m, n = line.radii
    course = math.radians(line.course_deg)
    def at(north_ft: float, east_ft: float) -> tuple[float, float]:
        return (latitude + math.degrees(north_ft * FT / m),
                longitude + math.degrees(east_ft * FT / (n * math.cos(math.radians(latitude)))))  # fmt: skip
    right = course + 0.5 * math.pi
    on_track = at(OFFSET_FT * math.cos(right), OFFSET_FT * math.sin(right))
    # rhumb_line_offset takes cos at the mean latitude, not at the reference point: over the 0.07 deg
    # of a 2,000-ft displacement that changes the east offset by (1 - cos(dlat/2) ~ tan(lat) dlat/2)
    # of it, a second-order term bounded here from the displacement itself
    dlat = math.radians(on_track[0] - latitude)
    bound = OFFSET_FT * abs(math.tan(math.radians(latitude))) * abs(dlat) + _ulp_ft(line)
    assert abs(line.deviation_ft(STEP_AT, *on_track)) < bound
    ahead = at(10000.0 * math.cos(course), 10000.0 * math.sin(course))  # along the old line, 10,000 ft
    assert abs(line.deviation_ft(STEP_AT, *ahead) + OFFSET_FT) < 10000.0 * abs(math.tan(
        math.radians(latitude))) * abs(math.radians(ahead[0] - latitude)) + _ulp_ft(line)


def test_both_engines_place_the_track_alike() -> None:
    # The compiled engine places the line from its own state at 20 s, which differs from the
    # Python path's by less than the print resolution of the published positions (1e-4 ft,
    # test_f16's engine comparison): so must the two reference points.
    pytest.importorskip("numba")
    _, python = _flown("python")
    _, compiled = _flown("compiled")
    assert compiled.metadata["engine"] == "compiled"
    t0, lat0, lon0 = python.metadata["course_line_placed"]
    t1, lat1, lon1 = compiled.metadata["course_line_placed"]
    line = f16_check_case("13.4").controller().course_line
    m, n = line.radii
    north_ft = math.radians(lat1 - lat0) * m / FT
    east_ft = math.radians(lon1 - lon0) * n * math.cos(math.radians(lat0)) / FT
    assert t0 == t1 == STEP_AT and math.hypot(north_ft, east_ft) < 1e-4


def test_an_unplaced_line_refuses_to_give_a_deviation_after_its_engagement() -> None:
    line = CourseLine(NESC_WGS84_EARTH, 36.0, -120.0, 45.0, Step(STEP_AT, 0.0, OFFSET_FT), STEP_AT,
                      placed_at_engagement=True)  # fmt: skip
    assert line.deviation_ft(19.99, 36.1, -120.1) == 0.0  # not engaged yet: no deviation fed
    with pytest.raises(InvalidValueError, match="has not been placed"):
        line.deviation_ft(STEP_AT, 36.0, -120.0)
    with pytest.raises(InvalidValueError, match="has not been placed"):
        line.during(STEP_AT, 30.0)
    placed = line.through(36.001, -120.001)
    assert placed.deviation_ft(STEP_AT, 36.001, -120.001) == -OFFSET_FT
    with pytest.raises(InvalidValueError, match="engaged_at > 0"):
        CourseLine(NESC_WGS84_EARTH, 36.0, -120.0, 45.0, OFFSET_FT, None, placed_at_engagement=True)
