"""The F-16 check-cases: trim against the package README and the published t = 0 states, the
autopilot against the published time histories, and flights over the pole and the date line."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from rigidmotion.daveml import F16
from rigidmotion.daveml.f16 import PACKAGE_DIR
from rigidmotion.earth import FT, LBF, NESC_WGS84_EARTH, SLUG, load_nesc_reference
from rigidmotion.earth.navigation import ned_to_eci_quaternion
from rigidmotion.environment import StandardAtmosphere1976
from rigidmotion.errors import InvalidTypeError, InvalidValueError, UnknownNameError
from rigidmotion.vector import Vector
from rigidmotion.verify.aircraft import KNOT, SEA_LEVEL_DENSITY, F16Flight
from rigidmotion.verify.autopilot import CourseLine, F16ControlLaw, Step
from rigidmotion.verify.columns import read_study_csv, study_columns
from rigidmotion.verify.compare import FLOORS, compare_with_reference
from rigidmotion.verify.f16cases import f16_check_case, packaged_f16, packaged_f16_control_law
from rigidmotion.verify.trim import flat_earth_trim, transport_rate_ned, trim_level_flight

NESC = Path(__file__).resolve().parents[3] / "shared" / "reference" / "nesc"
needs_data = pytest.mark.skipif(not NESC.is_dir(), reason="the NESC reference data are not present")

# The package README's trim (Table 11) and the full digits of the same trim in F16_control.dml.
README_ALTITUDE_FT, README_TAS_FT_S = 10013.0, 565.6854
README = {"alpha_deg": 2.6538, "elevator_deg": -3.2410, "power_pct": 13.9019}
README_HALF_DIGIT = 0.5e-4  # every value is published with four decimals
README_TRIM_KEAS = 2.878088596053291e02  # F16_control.dml designEquivalentAirspeed


class _ScaledDensity(StandardAtmosphere1976):
    def __init__(self, factor: float) -> None:
        super().__init__()
        self.factor = factor

    def properties(self, altitude: float):  # type: ignore[no-untyped-def]
        t, p, rho, a, mu = super().properties(altitude)
        return t, p, rho * self.factor, a, mu


@needs_data
@pytest.mark.parametrize("name", ["aero", "prop", "inertia", "control", "gnc"])
def test_the_shipped_package_is_the_studys(name: str) -> None:
    shipped = (PACKAGE_DIR / f"F16_{name}.dml").read_bytes()
    assert shipped == (NESC / "models" / "F16_package" / "F16_S119_source" / f"F16_{name}.dml").read_bytes()


def test_flat_earth_trim_reproduces_the_readme() -> None:
    # The README's own numbers fix how far its air can be from ours: its trim KEAS and TAS
    # imply rho = rho0 (KEAS / TAS)^2, which differs from USSA76 at 10,013 ft by `mismatch`.
    # The tolerance of each trim value is half its last published digit plus the change of
    # our trim for that density difference (computed, not assumed).
    f16 = packaged_f16()
    rho = StandardAtmosphere1976().properties(README_ALTITUDE_FT * FT)[2]
    implied = SEA_LEVEL_DENSITY * (README_TRIM_KEAS * KNOT / (README_TAS_FT_S * FT)) ** 2
    mismatch = abs(implied / rho - 1.0)
    assert 0.0 < mismatch < 2e-3  # the README is consistent with USSA76 to this level
    ours = flat_earth_trim(f16, altitude_ft=README_ALTITUDE_FT, airspeed_ft_s=README_TAS_FT_S)
    moved = flat_earth_trim(f16, altitude_ft=README_ALTITUDE_FT, airspeed_ft_s=README_TAS_FT_S,
                            atmosphere=_ScaledDensity(1.0 + mismatch))  # fmt: skip
    for key, published in README.items():
        tolerance = README_HALF_DIGIT + abs(getattr(moved, key) - getattr(ours, key))
        value = getattr(ours, key)
        assert abs(value - published) <= tolerance, (key, value, published, tolerance)
    assert max(abs(v) for v in ours.residuals.values()) <= 1e-9
    # the README's stick and throttle are its elevator and power through F16_control.dml
    assert ours.long_stick == pytest.approx(-ours.elevator_deg / 25.0)


@needs_data
def test_eci_trim_is_a_trim_and_sits_in_the_published_initial_pitch_spread() -> None:
    case = f16_check_case("11")
    trim = case.trim()
    for key in ("along_track", "down", "q_dot"):  # the trimmed equations: below the solver's limit
        assert abs(trim.residuals[key]) <= 1e-9
    # Wings level and no sideslip, nothing holds the course against the Coriolis and transport
    # terms: the cross-track acceleration is (2 omega sin(lat) - w_en,down) V (closed form; the
    # finite difference and the round-off of the ECI chain are far below 1e-6 of it).
    initial = trim.initial
    w_en = transport_rate_ned(NESC_WGS84_EARTH, initial.latitude, initial.altitude, initial.velocity_ned)
    speed = case.speed_ft_s * FT
    omega = NESC_WGS84_EARTH.rotation_rate
    expected = (2 * omega * math.sin(initial.latitude) - w_en.z) * speed
    # plus the horizontal part of J2 gravitation and centrifugal acceleration (J2 alone does not
    # make the ellipsoid an equipotential): a few 1e-6 m/s^2, from the Earth model itself
    r = initial.state(NESC_WGS84_EARTH).position
    g = NESC_WGS84_EARTH.gravity.acceleration(r) + Vector(omega**2 * r.x, omega**2 * r.y, 0.0)
    g_ned = ned_to_eci_quaternion(NESC_WGS84_EARTH, 0.0, r).rotate_inverse(g)
    expected += (-g_ned.x + g_ned.y) * math.sqrt(0.5)  # course 45 deg: right is (-sin, cos) . (N, E)
    # the rest (8e-4 of it) is the side force of the aero rate derivatives at the transport rate
    # (r = -1.4e-5 rad/s), in the model but not in this closed form: hence 1e-3
    assert trim.residuals["cross_track"] == pytest.approx(expected, rel=1e-3)
    pitch = [data["eulerAngle_deg_Pitch"][0] for data in _published("11").values()]
    assert min(pitch) <= trim.alpha_deg <= max(pitch)


def _published(label: str) -> dict[str, dict[str, np.ndarray]]:
    name = label.replace(".", "p")
    return {s: read_study_csv(NESC / f"Atmos_{name}_sim_{s}.csv") for s in ("02", "04", "05")}


def _worst_ratios(ours: dict[str, np.ndarray], published: dict[str, dict[str, np.ndarray]],
                  keys: tuple[str, ...]) -> dict[str, float]:  # fmt: skip
    """max over the samples of |ours - median| / (max - min) across the published simulators."""
    t = ours["time"]
    worst = {}
    for key in keys:
        columns = []
        for data in published.values():
            if key in data:
                i = np.clip(np.searchsorted(data["time"], t - 1e-4), 0, len(data["time"]) - 1)
                assert np.all(abs(data["time"][i] - t) < 1e-3)  # every 0.1 s (sim_05: float32 times)
                columns.append(data[key][i])
        values = np.array(columns)
        spread = values.max(axis=0) - values.min(axis=0)
        worst[key] = float(np.max(abs(ours[key] - np.median(values, axis=0)) / spread))
    return worst


# Quantities every published simulator of 13.x reports, whose spread never vanishes after t = 0.
_COMPARED = ("altitudeMsl_ft", "latitude_deg", "longitude_deg", "eulerAngle_deg_Roll", "eulerAngle_deg_Pitch",
             "eulerAngle_deg_Yaw", "bodyAngularRateWrtEi_deg_s_Roll", "bodyAngularRateWrtEi_deg_s_Pitch",
             "bodyAngularRateWrtEi_deg_s_Yaw", "feVelocity_ft_s_X", "feVelocity_ft_s_Y")  # fmt: skip


@needs_data
@pytest.mark.xfail(
    strict=True,
    reason="pitch (3.7 s) and north velocity (2.2 s) sit just outside the three simulators' envelope "
    "(worst |ours - median| / spread 1.046 and 1.019), 2.5e-5 deg and 0.002 ft/s beyond sim_05, which is "
    "the envelope's edge there (sim_02 and sim_04 cross at 3.7 s). It is sim_05's airspeed command: its "
    "autothrottle holds a KEAS 1.44e-3 kt below its own at t = 0 (it slows by 2.8e-3 ft/s in 0.3 s, "
    "then pitches to hold it), ours holds our trim's KEAS; flown with sim_05's command we are sim_05 "
    "(test_sim_05s_speed_command_explains_its_drift_before_the_step). The published commands differ "
    "(sim_04 -0.065 kt, sim_02 +2e-4 kt): ours lies between them, so the study leaves this open",
)
def test_autopilot_holds_the_trim_within_the_published_spread() -> None:
    # 13.1 up to the step (5 s), autopilot engaged: within the spread of the three published
    # simulators at every 0.1 s. (After the step some quantities leave the spread for a few
    # tenths of a second; the full 20 s is in docs/verification.md.)
    case = f16_check_case("13.1")
    flight = case.flight()
    ours = study_columns(flight, flight.run(4.9))
    ours = {k: v[1:] for k, v in ours.items()}  # t = 0 is the common trim: zero spread in some columns
    worst = _worst_ratios(ours, _published("13.1"), _COMPARED)
    assert max(worst.values()) <= 1.0, worst


def _keas_kt(columns: dict[str, np.ndarray]) -> np.ndarray:
    """KEAS = TAS sqrt(rho / rho0), the control law's input, from a study file's columns."""
    tas = columns["mach"] * columns["speedOfSound_ft_s"] * FT / KNOT
    return tas * np.sqrt(columns["airDensity_slug_ft3"] * SLUG / FT**3 / SEA_LEVEL_DENSITY)


@needs_data
def test_sim_05s_speed_command_explains_its_drift_before_the_step() -> None:
    # sim_05's KEAS settles (0.5-4.9 s, within 5e-6 kt) 1.44e-3 kt below its value at t = 0
    # (its autothrottle's command; 0.997 throttle per kt). Flown with that command, our 13.1 before
    # the step is sim_05's: the pitch drift relative to sim_05 (-3.3e-5 deg over 0.1-4.9 s with our
    # own command) and the true-airspeed offset at 4.9 s (1.7e-3 kt) shrink by at least 90 % (what
    # is left of the pitch is the trim's 1.2e-5 deg, sim_05's density: next test).
    sim_05 = _published("13.1")["05"]
    keas = _keas_kt(sim_05)
    settled = keas[(sim_05["time"] > 0.45) & (sim_05["time"] < 4.95)]
    offset = float(np.mean(settled) - keas[0])
    assert -2e-3 < offset < -1e-3
    assert np.ptp(settled) < 0.01 * abs(offset)  # settled: a command, not a transient
    base = f16_check_case("13.1")
    times = np.array([0.1, 4.9])
    deviations = []
    for command in (0.0, offset):
        case = dataclasses.replace(base, keas_step=Step(10.0, command, command))  # no step before 5 s
        flight = case.flight()
        ours = study_columns(flight, flight.run(4.9))
        i = np.searchsorted(ours["time"], times - 1e-6)
        j = np.searchsorted(sim_05["time"], times - 1e-4)
        pitch = ours["eulerAngle_deg_Pitch"][i] - sim_05["eulerAngle_deg_Pitch"][j]
        # the true airspeed (KEAS carries the two densities)
        speed = ours["trueAirspeed_nmi_h"][i[1]] - sim_05["trueAirspeed_nmi_h"][j[1]]
        deviations.append((abs(pitch[1] - pitch[0]), abs(speed)))
    (drift, speed), (drift_commanded, speed_commanded) = deviations
    assert drift > 2e-5 and drift_commanded <= 0.1 * drift
    assert speed > 1e-3 and speed_commanded <= 0.1 * speed


@needs_data
def test_the_trim_pitch_differs_from_sim_05_by_its_air_density() -> None:
    # sim_05's density at t = 0 (10,013 ft) is 3.0e-6 above USSA76's (its gas constant: within the
    # GAS_CONSTANT_SPREAD of the published simulators). Trimmed in air that dense, our pitch is
    # sim_05's: the density accounts for at least 90 % of the 1.2e-5 deg between the two trims.
    case = f16_check_case("13.1")
    published = _published("13.1")["05"]
    rho = StandardAtmosphere1976().properties(case.altitude_ft * FT)[2] / (SLUG / FT**3)
    factor = published["airDensity_slug_ft3"][0] / rho
    assert 1e-6 < factor - 1.0 < 9.5e-6
    trim = trim_level_flight(packaged_f16(), case.earth, latitude=math.radians(case.latitude_deg),
                             longitude=math.radians(case.longitude_deg), altitude=case.altitude_ft * FT,
                             speed=case.speed_ft_s * FT, course=math.radians(case.course_deg),
                             atmosphere=_ScaledDensity(factor))  # fmt: skip
    sim_05 = published["eulerAngle_deg_Pitch"][0]
    standard = abs(case.trim().alpha_deg - sim_05)
    assert standard > 1e-5 and abs(trim.alpha_deg - sim_05) <= 0.1 * standard


def _continuous(positions: np.ndarray, speed_ft_s: float, dt: float) -> bool:
    jumps = np.linalg.norm(np.diff(positions, axis=0), axis=1)
    return bool(np.all(jumps <= 1.01 * speed_ft_s * dt))


def test_flying_over_the_north_pole_has_no_singularity() -> None:
    # Case 15's set-up started 370 ft short of the pole, heading north: over the pole within 1 s.
    case = dataclasses.replace(f16_check_case("15"), latitude_deg=90.0 - 0.001, course_deg=0.0)
    flight = case.flight()
    columns = study_columns(flight, flight.run(2.0, sample_interval=0.05))
    assert np.all(np.isfinite(np.column_stack(list(columns.values()))))
    assert np.all(columns["latitude_deg"] <= 90.0)
    assert columns["latitude_deg"].max() > 90.0 - 1e-5  # it did pass within about a foot of the pole
    assert np.all(abs(columns["longitude_deg"]) <= 180.0)
    ecef = np.column_stack([columns[f"gePosition_ft_{a}"] for a in "XYZ"])
    assert _continuous(ecef, case.speed_ft_s, 0.05)


def test_crossing_the_date_line_wraps_the_longitude() -> None:
    # Case 16's set-up started 365 ft west of the date line (179.999 E), heading north-east.
    case = dataclasses.replace(f16_check_case("16"), longitude_deg=179.999)
    flight = case.flight()
    columns = study_columns(flight, flight.run(2.0, sample_interval=0.05))
    longitude = columns["longitude_deg"]
    assert longitude[0] > 179.99 and longitude[-1] < -179.99  # crossed eastwards, wrapped into (-180, 180]
    assert np.all(abs(longitude) <= 180.0)
    ecef = np.column_stack([columns[f"gePosition_ft_{a}"] for a in "XYZ"])
    assert _continuous(ecef, case.speed_ft_s, 0.05)


def test_control_law_inputs_are_checked() -> None:
    model = packaged_f16_control_law("control")
    with pytest.raises(UnknownNameError, match="no input 'nonsense'"):
        F16ControlLaw(model, {"nonsense": 1.0})
    with pytest.raises(UnknownNameError, match="fed back"):
        F16ControlLaw(model, {"alpha": 1.0})
    with pytest.raises(InvalidValueError):
        F16ControlLaw(model, {"altCmd": math.nan})
    with pytest.raises(UnknownNameError, match="'control' and 'gnc'"):
        packaged_f16_control_law("sas")
    with pytest.raises(UnknownNameError, match="no F-16 check-case"):
        f16_check_case("13.9")
    assert Step(1.0, 2.0, 3.0).value(1.0 - 1e-12) == 2.0 and Step(1.0, 2.0, 3.0).value(1.0) == 3.0


def test_loads_from_the_folder_and_the_package_agree() -> None:
    a = F16.packaged().mass_properties()
    b = F16.load(PACKAGE_DIR).mass_properties()
    assert a == b and a["Ixz_slugft2"] == 982.0


class _Recorder:
    """A control law that logs, at every force evaluation, the time, its segment and its altitude command."""

    def __init__(self, law, log, segment=None):  # type: ignore[no-untyped-def]
        self.law, self.log, self.segment = law, log, segment

    def switch_times(self):  # type: ignore[no-untyped-def]
        return self.law.switch_times()

    def during(self, start, end):  # type: ignore[no-untyped-def]
        return _Recorder(self.law.during(start, end), self.log, (start, end))

    def controls(self, t, condition):  # type: ignore[no-untyped-def]
        self.log.append((t, self.segment, self.law.commands["altCmd"]))
        return self.law.controls(t, condition)


def test_command_steps_cut_the_flight_into_segments() -> None:
    # 13.1's altitude step at 5 s: the steps before it fly 10,013 ft in every Runge-Kutta stage
    # (the last one at t = 5.0 included), the steps after it 10,113 ft in every stage (the first
    # at t = 5.0 included); both segments evaluate the forces at 5.0 exactly (a step boundary).
    case = f16_check_case("13.1")
    law = case.controller()
    assert law.switch_times() == (5.0,)
    assert law.during(0.0, 5.0).commands["altCmd"] == 10013.0
    assert law.during(5.0, 20.0).commands["altCmd"] == 10113.0
    log: list = []
    flight = case.flight()
    flight.forces = flight.forces.with_controller(_Recorder(law, log))
    assert flight.segments(5.3) == ((0.0, 5.0), (5.0, 5.3))
    trajectory = flight.run(5.3, engine="python")  # the recorder is Python: it has no compiled twin
    before = [(t, cmd) for t, segment, cmd in log if segment == (0.0, 5.0)]
    after = [(t, cmd) for t, segment, cmd in log if segment == (5.0, 5.3)]
    assert len(before) + len(after) == len(log)  # every evaluation inside a segment's law
    assert all(t <= 5.0 and cmd == 10013.0 for t, cmd in before) and max(t for t, _ in before) == 5.0
    assert all(t >= 5.0 and cmd == 10113.0 for t, cmd in after) and min(t for t, _ in after) == 5.0
    # one sample per 0.1 s, and the command step's twice (its left and right limits)
    assert trajectory.t.tolist() == [i / 10 for i in range(51)] + [i / 10 for i in range(50, 54)]
    assert trajectory.metadata["events"] == [{"name": "command_step", "time": 5.0}]


@needs_data
def test_the_samples_at_a_command_time_hold_the_old_and_the_new_command() -> None:
    # The published samples at 5.0 s of 13.1 show the new command's elevator in sim_04 and sim_05
    # (pitching moments of 175,000 ft lbf, against 0 at 4.9 s), the old one's in sim_02: ours has
    # both, the left limit first, and the comparison passes within the published band. A flight
    # that ends at the command time records both too.
    case = f16_check_case("13.1")
    flight = case.flight()
    columns = study_columns(flight, flight.run(5.0))
    assert columns["time"][-2:].tolist() == [5.0, 5.0]
    moment = columns["aero_bodyMoment_ftlbf_M"]
    assert moment[-1] > 1e5 > abs(moment[-2]) and abs(moment[-2] - moment[-3]) < 1.0
    result = compare_with_reference("13.1", columns, [4.0, 5.0], require_all=False)
    (m,) = [q for q in result.quantities if q.quantity == "aero_bodyMoment_ftlbf_M"]
    assert m.passed, m.worst


def _one_sided_laws(label: str, trajectory) -> tuple[F16ControlLaw, F16ControlLaw]:  # type: ignore[no-untyped-def]
    """The laws of the commands before and after the step of 13.1 (altitude) or 13.4 (desired
    track), built from the case's commands with the step replaced by each side's constant."""
    case = f16_check_case(label)
    law = case.controller()
    if label == "13.1":
        before, after = (F16ControlLaw(law.model, {**law.commands, "altCmd": value})
                         for value in (10013.0, 10113.0))  # fmt: skip
        return before, after
    # 13.4: no deviation fed before the step; after it, the track 2,000 ft right of the 45-deg line
    # through the aircraft's position at the step (where the run placed it)
    _, latitude, longitude = trajectory.metadata["course_line_placed"]
    line = CourseLine(case.earth, latitude, longitude, case.course_deg, 2000.0)
    before = F16ControlLaw(law.model, {**law.commands, "latOffset": 0.0})
    return before, F16ControlLaw(law.model, law.commands, line)


_LOADS = [f"aero_bodyForce_lbf_{a}" for a in "XYZ"] + [f"aero_bodyMoment_ftlbf_{a}" for a in "LMN"]


@needs_data
@pytest.mark.parametrize("engine", ["python", "compiled"])
@pytest.mark.parametrize(("label", "step"), [("13.1", 5.0), ("13.4", 20.0)])
def test_a_command_step_is_two_samples_the_left_and_the_right_limit(label: str, step: float,
                                                                    engine: str) -> None:  # fmt: skip
    # At a command step the trajectory has two samples at the step's time: one state (an integral
    # does not jump), and the loads of the old command (left limit) then of the new (right limit),
    # each equal to the bit to the loads of that state with that side's law built independently.
    if engine == "compiled":
        pytest.importorskip("numba")
    flight = f16_check_case(label).flight()
    trajectory = flight.run(step + 0.2, engine=engine)
    assert trajectory.metadata["engine"] == engine
    (left, right) = np.flatnonzero(trajectory.t == step)
    assert right == left + 1 and trajectory.t.tolist().count(step) == 2
    t = trajectory
    for array in (t.position, t.velocity, t.quaternion, t.angular_velocity):
        np.testing.assert_array_equal(array[left], array[right])
    columns = study_columns(flight, trajectory)
    state = trajectory.state_at(int(left))
    for row, law in zip((left, right), _one_sided_laws(label, trajectory), strict=True):
        loads = flight.forces.with_controller(law).aerodynamic_loads(step, state)
        expected = [x / LBF for x in loads.force] + [x / (LBF * FT) for x in loads.moment]
        assert [columns[name][row] for name in _LOADS] == expected, (label, row)
    # the state's columns are one value; the loads jump by more than the published band there, so
    # which side a reference sample is compared with decides the verdict
    for name in ("altitudeMsl_ft", "latitude_deg", "mach", "bodyAngularRateWrtEi_deg_s_Roll"):
        assert columns[name][left] == columns[name][right]
    table = load_nesc_reference(label)
    band = table.value("timeTube_aero_bodyMoment_ftlbf_M" if label == "13.1" else
                       "timeTube_aero_bodyMoment_ftlbf_N", step).spread  # fmt: skip
    moment = columns["aero_bodyMoment_ftlbf_M" if label == "13.1" else "aero_bodyMoment_ftlbf_N"]
    assert abs(moment[right] - moment[left]) > band


@needs_data
def test_the_loads_recorded_at_t0_are_the_trims_and_the_flight_is_the_laws() -> None:
    # sim_02 and sim_05 print at t = 0 of every 13.x the open-loop trim's loads of case 11 (sim_05:
    # L = -0.099764, N = 0.388028 ft lbf), not their autopilot's. Our 13.1 record at t = 0 is case
    # 11's (the same trim's controls) bit for bit, and the state after the first tenth of a second
    # is that of the same law without initial_controls (the record alone changes).
    columns = {}
    for label in ("11", "13.1"):
        flight = f16_check_case(label).flight()
        columns[label] = study_columns(flight, flight.run(0.1, engine="python"))
    for axis in ("L", "M", "N"):
        name = f"aero_bodyMoment_ftlbf_{axis}"
        assert columns["13.1"][name][0] == columns["11"][name][0]
    # and inside the published envelope at t = 0 (the comparison's own rule)
    at_start = compare_with_reference("13.1", columns["13.1"], [0.0], require_all=False)
    moments = [q for q in at_start.quantities if q.quantity.startswith("aero_bodyMoment")]
    assert len(moments) == 3 and all(q.passed for q in moments), [q.worst for q in moments]
    case = f16_check_case("13.1")
    trim = case.trim()
    plain = F16Flight(case.earth, packaged_f16(), trim.initial, case.controller(trim))
    with_record = case.flight()
    a, b = plain.run(0.1, engine="python"), with_record.run(0.1, engine="python")
    np.testing.assert_array_equal(a.angular_velocity, b.angular_velocity)
    np.testing.assert_array_equal(a.position, b.position)
    # the law's own loads at t = 0 (rb = -1.4e-5 rad/s of transport rate) differ from the record's
    law_l = plain.forces.aerodynamic_loads(0.0, plain.initial_state()).moment
    rec_l = with_record.forces.aerodynamic_loads(0.0, with_record.initial_state()).moment
    assert law_l != rec_l


def test_initial_controls_must_be_f16_controls() -> None:
    case = f16_check_case("13.1")
    trim = case.trim()
    with pytest.raises(InvalidTypeError, match="initial_controls"):
        F16Flight(case.earth, packaged_f16(), trim.initial, case.controller(trim),
                  initial_controls=(0.0, 0.0))  # fmt: skip


def test_the_compiled_and_the_plain_generated_code_fly_the_same_bits() -> None:
    # jit=True (numba, cached) and jit=False (plain Python) run one generated source: same flight
    pytest.importorskip("numba")
    case = f16_check_case("13.1")
    trim = case.trim()
    ends = []
    for jit in (False, True):
        template = case.controller(trim)
        law = F16ControlLaw(template.model, template.commands, template.course_line, jit=jit)
        flight = F16Flight(case.earth, F16.packaged(jit=jit), trim.initial, law)
        trajectory = flight.run(5.5, engine="python")  # across the altitude step
        ends.append(np.concatenate([trajectory.position[-1], trajectory.velocity[-1],
                                    trajectory.quaternion[-1], trajectory.angular_velocity[-1]]))  # fmt: skip
    np.testing.assert_array_equal(ends[0], ends[1])


def test_the_compiled_model_is_the_python_forces_bit_for_bit() -> None:
    # verify.compiled_f16's model against F16Forces (with the segment's law) at states of a 13.4
    # flight: before, at and after its lateral step, so the course line's deviation is in play
    pytest.importorskip("numba")
    from rigidmotion.verify.compiled_f16 import compiled_model, parameters

    case = f16_check_case("13.4")
    flight = case.flight()
    trajectory = flight.run(24.0, 1.0, engine="python")
    law = flight.as_flown(trajectory).forces.controller  # the track placed at the step, as flown
    model = compiled_model(flight)
    for time in (0.0, 5.0, 19.0, 20.0, 21.0, 24.0):
        i = int(np.flatnonzero(trajectory.t == time)[-1])  # at the step (two samples), the right limit
        t, state = float(trajectory.t[i]), trajectory.state_at(i)
        start, end = next(g for g in flight.segments(24.0) if g[0] <= t < g[1] or t == g[1] == 24.0)
        s = np.array([*state.position, *state.velocity, *state.orientation, *state.angular_velocity])
        out = np.zeros(24)
        model(t, s, parameters(flight, start, end, law), out)
        forces = flight.forces.with_controller(law.during(start, end))
        loads = forces(t, state)
        assert out[0:3].tolist() == list(loads.force) and out[3:6].tolist() == list(loads.moment), t
        assert out[6:9].tolist() == list(case.earth.gravity.acceleration(state.position))
        assert out[9] == flight.vehicle.inertia.mass and out[22] == 0.0


@pytest.mark.parametrize(("label", "duration"), [("13.1", 20.0), ("13.4", 25.0)])
def test_the_compiled_engine_flies_the_python_paths_f16(label: str, duration: float) -> None:
    # The model is the same bits (above); the two engines' RK4 loops round differently. Their
    # states differ by less than the print resolution of the published data, the comparison's
    # floors (FLOORS: 1e-4 ft, 1e-7 ft/s, 1e-6 deg, 1e-8 deg/s): no published value can tell
    # the engines apart. (Loads are not compared: the trimmed pitching moment is a 1e-3 ft lbf
    # difference of 1e5 ft lbf terms, where any rounding moves it by 1e-4.)
    pytest.importorskip("numba")
    flight = f16_check_case(label).flight()
    compiled = flight.run(duration, engine="compiled")
    python = flight.run(duration, engine="python")
    assert compiled.metadata["engine"] == "compiled" and python.metadata["engine"] == "python"
    assert compiled.t.tolist() == python.t.tolist()
    assert np.max(abs(compiled.position - python.position)) / FT < FLOORS["eiPosition_ft"]
    assert np.max(abs(compiled.velocity - python.velocity)) / FT < FLOORS["eiVelocity_ft_s"]
    rates = np.degrees(np.max(abs(compiled.angular_velocity - python.angular_velocity)))
    assert rates < FLOORS["bodyAngularRateWrtEi_deg_s_Roll"]
    # the rotation angle between two unit quaternions q, q' close together is 2 |q - q'| to third order
    signs = np.sign(np.sum(compiled.quaternion * python.quaternion, axis=1))[:, None]
    angle = 2.0 * np.max(np.linalg.norm(compiled.quaternion - signs * python.quaternion, axis=1))
    assert np.degrees(angle) < FLOORS["attitude"]


@pytest.mark.parametrize("change", ["wind", "clamp", "forces subclass", "law subclass"])
def test_a_flight_the_generated_model_would_not_reproduce_is_not_compiled(change: str) -> None:
    # The generated model has no wind, holds USSA76 to its range by a fault, and is F16Forces
    # with F16ControlLaw as written: any other flight must be refused (NotCompilable), and
    # engine="auto" then flies the Python path (checked on a short flight).
    pytest.importorskip("numba")
    from rigidmotion.errors import NotCompilable
    from rigidmotion.verify.aircraft import F16Forces
    from rigidmotion.verify.compiled_f16 import compiled_model

    case = f16_check_case("13.1")
    trim = case.trim()
    law = case.controller(trim)
    options = {}
    if change == "wind":
        options["wind_ned"] = Vector(0.0, 6.0, 0.0)
    if change == "clamp":
        options["atmosphere"] = StandardAtmosphere1976(outside="clamp")
    if change == "law subclass":
        law = type("ScaledLaw", (F16ControlLaw,), {})(law.model, law.commands, law.course_line)
    flight = F16Flight(case.earth, packaged_f16(), trim.initial, law, **options)
    if change == "forces subclass":
        subclass = type("Heavier", (F16Forces,), {})
        f = flight.forces
        flight.forces = subclass(f.f16, f.environment, f.earth, f.controller, f.cg_pct_mac)
    with pytest.raises(NotCompilable):
        compiled_model(flight)
    assert flight.run(0.2, engine="auto").metadata["engine"] == "python"


def test_an_unwritable_cache_folder_gives_the_plain_code_or_a_clear_error(tmp_path, monkeypatch) -> None:
    # The default (jit=None) needs a cache folder numba can cache into; without one the models
    # run their plain generated code. Asking for jit=True there is a library error naming it.
    from rigidmotion.daveml.codegen import cached_module, use_jit
    from rigidmotion.errors import RigidMotionError

    blocker = tmp_path / "file"
    blocker.write_text("")
    monkeypatch.setenv("RIGIDMOTION_CACHE_DIR", str(blocker / "engines"))
    assert use_jit(None) is False
    f16 = F16.packaged()
    assert f16.jit is False
    if use_jit(True):
        with pytest.raises(RigidMotionError, match="cache folder"):
            cached_module([(f16.aero, ("vt", "alpha", "beta", "p", "q", "r", "el", "ail", "rdr"), ("cx",))])
