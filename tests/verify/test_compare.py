"""The comparison machinery: published files, perturbations, floors, CSV round trips."""

from __future__ import annotations

import statistics
from pathlib import Path

import numpy as np
import pytest

from rigidmotion.earth import load_nesc_reference, nesc_file_label, nesc_reference_cases
from rigidmotion.earth.nesc_reference import NescReferenceTable, ReferenceValue
from rigidmotion.environment import AIR_GAMMA
from rigidmotion.errors import InvalidValueError, TableError
from rigidmotion.verify import (
    ATTITUDE,
    COMPARED_QUANTITIES,
    FLOORS,
    GAS_CONSTANT_SPREAD,
    STUDY_COLUMNS,
    VECTOR_QUANTITIES,
    compare_with_reference,
    format_comparison,
    read_study_csv,
    run_check_case,
    write_study_csv,
)
from rigidmotion.verify.compare import value_at, values_at

SOURCE = Path(__file__).resolve().parents[3] / "shared" / "reference" / "nesc"
needs_source = pytest.mark.skipif(not SOURCE.is_dir(), reason="the published check-case data is not here")


@pytest.fixture(scope="module")
def case1():
    return run_check_case(1).columns


def _reference_columns(case: int, time: float, **overrides: float) -> dict[str, list[float]]:
    """Columns holding the reference medians at one time, with some values replaced."""
    table = load_nesc_reference(case)
    columns = {"time": [time]}
    for name in COMPARED_QUANTITIES:
        for column in VECTOR_QUANTITIES.get(name, (name,)):
            if column != ATTITUDE:
                columns[column] = [table.value(column, time).median]
    for name in ("Roll", "Pitch", "Yaw"):
        columns[f"eulerAngle_deg_{name}"] = [table.value(f"eulerAngle_deg_{name}", time).median]
    for name, value in overrides.items():
        columns[name] = [value]
    return columns


@needs_source
@pytest.mark.parametrize("case", nesc_reference_cases())
def test_every_published_simulator_passes_its_own_comparison(case):
    # Each simulator is inside [min, max] of the published values, so |sim - median| <= spread
    # holds by construction: this checks the file reading, the time matching (sim_06 prints
    # 9.999999999999897 for 10 s, sim_05 float32 times) and the attitude from Euler angles,
    # not the physics. Values a table leaves out (its "excluded:" lines) are not judged.
    table = load_nesc_reference(case)
    files = sorted(SOURCE.glob(f"Atmos_{nesc_file_label(case)}_sim_*.csv"))
    assert len(files) >= 3
    for path in files:
        sim = path.stem.rsplit("_", 1)[1]
        if sim not in table.simulators:  # excluded as a whole (cases 4-5, sim_02)
            continue
        columns = _as_tabulated(case, sim, read_study_csv(path))
        columns["time"] = _snapped(columns["time"])
        result = compare_with_reference(case, columns, require_all=False)
        for q in result.quantities:
            for p in q.points:
                column = VECTOR_QUANTITIES.get(q.quantity, (q.quantity,))[0]
                if q.quantity != ATTITUDE and sim not in table.value(column, p.time).simulators:
                    continue  # an excluded value (sim_06's zero airspeed at t = 0, sim_02's moments)
                # The simulator that sets a maximum sits on the boundary; its attitude angle is
                # computed here and in the reference tables along different arithmetic paths
                # (1 ulp apart for sim_02's), hence the 1e-12 relative allowance.
                assert p.deviation <= p.allowed * (1.0 + 1e-12), (path.name, q.quantity, p)


def _as_tabulated(case: str, sim: str, columns: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """A published file's columns as the tables take them (their "converted:" and "derived:" lines)."""
    columns = dict(columns)
    if case in ("11", "13.1", "13.2", "13.3", "13.4") and sim == "02":  # moments moved to the CG
        arm = 1.132  # ft, the reference point aft of the CG
        m, n = columns["aero_bodyMoment_ftlbf_M"], columns["aero_bodyMoment_ftlbf_N"]
        columns["aero_bodyMoment_ftlbf_M"] = m + arm * columns["aero_bodyForce_lbf_Z"]
        columns["aero_bodyMoment_ftlbf_N"] = n - arm * columns["aero_bodyForce_lbf_Y"]
    if "trueAirspeed_nmi_h" not in columns and "mach" in columns:  # sim_04: TAS = Mach x a
        knots = columns["mach"] * columns["speedOfSound_ft_s"] * 3600.0 * 0.3048 / 1852.0
        columns["trueAirspeed_nmi_h"] = knots
    return columns


def _snapped(times: np.ndarray) -> np.ndarray:
    """sim_05's float32 time stamps (off by up to 7.6e-6 s) put back on the exact 0.01-s grid."""
    return np.where(np.abs(times - np.round(times, 2)) <= 1e-5, np.round(times, 2), times)


@needs_source
def test_the_gas_constant_floor_is_the_published_spread():
    # At t = 0 of case 1 every simulator sees 30,000 ft, so speedOfSound^2 / (gamma T) is its
    # gas constant of air; their relative range is GAS_CONSTANT_SPREAD, to 2 digits.
    constants = []
    for path in sorted(SOURCE.glob("Atmos_01_sim_*.csv")):
        columns = read_study_csv(path)
        a = columns["speedOfSound_ft_s"][0] * 0.3048
        constants.append(a * a / (AIR_GAMMA * columns["ambientTemperature_dgR"][0] / 1.8))
    assert len(constants) == 6
    spread = (max(constants) - min(constants)) / statistics.median(constants)
    assert spread == pytest.approx(GAS_CONSTANT_SPREAD, rel=0.01)


@needs_source
def test_our_columns_are_the_study_columns_of_the_most_complete_published_files():
    header = (SOURCE / "Atmos_01_sim_06.csv").read_text(encoding="utf-8").splitlines()[0].split(",")
    assert tuple(header) == STUDY_COLUMNS


def test_a_deviation_beyond_the_spread_fails(case1):
    spread = load_nesc_reference(1).value("altitudeMsl_ft", 30.0).spread
    columns = {name: np.array(values, copy=True) for name, values in case1.items()}
    at_30 = int(np.flatnonzero(columns["time"] == 30.0)[0])
    columns["altitudeMsl_ft"][at_30] += 1.5 * spread
    result = compare_with_reference(1, columns)
    assert not result.passed and result.failures == ("altitudeMsl_ft",)
    (altitude,) = [q for q in result.quantities if q.quantity == "altitudeMsl_ft"]
    assert [p.time for p in altitude.points if not p.passed] == [30.0]
    assert altitude.worst.time == 30.0 and result.worst[0] == "altitudeMsl_ft"
    text = format_comparison(result, "perturbed")
    assert "FAIL (altitudeMsl_ft)" in text and "check-case 1: perturbed" in text


def test_after_a_command_the_band_is_the_time_tube():
    # 13.1 at 7 s, 2 s after the altitude step: the normal force changes at ~10,000 lbf/s, so
    # moving the response to the step by half a 0.01-s step (the simulators' timing difference)
    # widens the band from the spread (218.8 lbf) to the tube's width (288.4 lbf).
    table = load_nesc_reference("13.1")
    name = "aero_bodyForce_lbf_Z"
    plain, tube = table.value(name, 7.0), table.value("timeTube_" + name, 7.0)
    assert tube.spread > 1.2 * plain.spread and tube.median == plain.median
    floor = FLOORS[name]
    cases = ((1.1 * plain.spread, True), (0.99 * tube.spread, True), (1.01 * tube.spread, False))
    for offset, passes in cases:
        columns = {"time": [7.0], name: [plain.median + offset]}
        (force,) = compare_with_reference("13.1", columns, [7.0], require_all=False).quantities
        assert force.passed is passes and force.points[0].allowed == tube.spread + floor
    # A case without commands has no tube: its band is the spread.
    assert not any(q.startswith("timeTube_") for q in load_nesc_reference("11").quantities)


def test_the_floor_applies_where_the_spread_is_zero():
    # Latitude stays 0 in every published simulator of case 1 (to 2.4e-18 deg): floor 1e-9 deg.
    table = load_nesc_reference(1)
    assert table.value("latitude_deg", 20.0).spread <= 1e-17
    inside = compare_with_reference(1, _reference_columns(1, 20.0, latitude_deg=0.9e-9), [20.0])
    outside = compare_with_reference(1, _reference_columns(1, 20.0, latitude_deg=1.1e-9), [20.0])
    assert inside.passed
    assert outside.failures == ("latitude_deg",)


def test_the_attitude_deviation_is_an_angle_between_rotations():
    # Yawing the reference Euler angles by 0.5 deg turns the attitude by exactly 0.5 deg
    # (Rx(-roll) Rz(0.5) Rx(roll) is a 0.5 deg turn); the median Euler angles sit ~1e-9 deg
    # from the reference quaternion, hence 1e-6 deg.
    yaw = load_nesc_reference(1).value("eulerAngle_deg_Yaw", 10.0).median
    result = compare_with_reference(1, _reference_columns(1, 10.0, eulerAngle_deg_Yaw=yaw + 0.5), [10.0])
    (attitude,) = [q for q in result.quantities if q.quantity == "attitude"]
    assert attitude.points[0].deviation == pytest.approx(0.5, abs=1e-6)
    assert not attitude.passed


def _shifted(case: str, time: float, name: str, shift: tuple[float, float, float]) -> dict[str, list[float]]:
    table = load_nesc_reference(case)
    columns = {"time": [time]}
    for component, d in zip(VECTOR_QUANTITIES[name], shift, strict=True):
        columns[component] = [table.value(component, time).median + d]
    return columns


def test_vectors_are_judged_by_their_distance_whatever_the_axes():
    # Case 11 at 155 s: sim_04 and sim_05 (the two that print ECI positions) are 3.34 ft apart,
    # but 4.2e-4 ft apart along ECI z. A point 0.9 x their distance from the median along z is
    # inside the ball (per component it would be 7000 spreads off); 1.1 x (distance + floor)
    # along x, inside the x spread by itself, is not.
    table = load_nesc_reference("11")
    diameter = table.value("eiPositionDistanceToFarthest_ft", 155.0).maximum
    assert table.value("eiPosition_ft_Z", 155.0).spread < 1e-3 < 3.0 < diameter
    along_z = compare_with_reference("11", _shifted("11", 155.0, "eiPosition_ft", (0, 0, 0.9 * diameter)),
                                     [155.0], require_all=False)  # fmt: skip
    assert along_z.passed and along_z.quantities[0].points[0].deviation == pytest.approx(0.9 * diameter)
    far = 1.1 * (diameter + FLOORS["eiPosition_ft"])
    along_x = compare_with_reference("11", _shifted("11", 155.0, "eiPosition_ft", (far, 0, 0)), [155.0],
                                     require_all=False)  # fmt: skip
    assert along_x.failures == ("eiPosition_ft",)
    # the same rotated into any other axes: the same deviation
    rotated = compare_with_reference("11", _shifted("11", 155.0, "eiPosition_ft", (0.6 * far, 0.8 * far, 0)),
                                     [155.0], require_all=False)  # fmt: skip
    assert rotated.quantities[0].points[0].deviation == pytest.approx(far, rel=1e-9)


@needs_source
@pytest.mark.parametrize("case", ["1", "11", "13.3"])
def test_the_vector_spread_is_the_diameter_of_the_published_vectors(case):
    # *DistanceToFarthest_*: each simulator's largest distance to another, from the files themselves
    table = load_nesc_reference(case)
    paths = SOURCE.glob(f"Atmos_{nesc_file_label(case)}_sim_*.csv")
    files = {p.stem.rsplit("_", 1)[1]: read_study_csv(p) for p in paths}
    for name, row in (("eiPosition_ft", "eiPositionDistanceToFarthest_ft"),
                      ("eiVelocity_ft_s", "eiVelocityDistanceToFarthest_ft_s")):  # fmt: skip
        for t in (0.0, 10.0, 20.0):
            ref = table.value(row, t)
            vectors = []
            for sim in ref.simulators:
                data = files[sim]
                i = int(np.argmin(abs(data["time"] - t)))
                vectors.append(np.array([data[c][i] for c in VECTOR_QUANTITIES[name]]))
            diameter = max(float(np.linalg.norm(a - b)) for a in vectors for b in vectors)
            # the table's math.dist and this norm round differently: a few ulp of the distance
            assert ref.maximum == pytest.approx(diameter, rel=1e-12, abs=1e-12), (case, name, t)


def test_missing_columns_and_times_are_errors(case1):
    with pytest.raises(TableError, match="the trajectory of check-case 1 has no column"):
        compare_with_reference(1, {"time": case1["time"], "altitudeMsl_ft": case1["altitudeMsl_ft"]})
    early = {name: values[:50] for name, values in case1.items()}  # 0 to 4.9 s
    with pytest.raises(InvalidValueError, match=r"no sample at t = 10\.0 s \(it covers 0\.0 to 4\.9 s\)"):
        compare_with_reference(1, early, [10.0])
    partial = compare_with_reference(
        1, {"time": [30.0], "longitude_deg": [5.7455e-5]}, [30.0], require_all=False
    )
    assert [q.quantity for q in partial.quantities] == ["longitude_deg"]


def test_csv_round_trip_is_exact(tmp_path, case1):
    path = write_study_csv(tmp_path / "case1.csv", case1)
    back = read_study_csv(path)
    assert list(back) == list(STUDY_COLUMNS)
    for name in STUDY_COLUMNS:
        np.testing.assert_array_equal(back[name], case1[name])  # repr of floats reads back exactly
    assert len(back["time"]) == 301 and back["time"][3] == 0.3  # every 0.1 s, exact decimals


def test_bad_csv_files_are_rejected(tmp_path):
    (tmp_path / "empty.csv").write_text("time,x\n")
    (tmp_path / "text.csv").write_text("time,x\n0.0,abc\n")
    (tmp_path / "ragged.csv").write_text("time,x\n0.0,1.0\n0.1\n")
    with pytest.raises(TableError, match="expected a header row and data rows"):
        read_study_csv(tmp_path / "empty.csv")
    with pytest.raises(TableError, match="non-numeric data"):
        read_study_csv(tmp_path / "text.csv")
    with pytest.raises(TableError, match="row 3 does not have 2 values"):
        read_study_csv(tmp_path / "ragged.csv")
    with pytest.raises(TableError, match=r"the columns must have equal lengths, got \[1, 2\]"):
        write_study_csv(tmp_path / "bad.csv", {"time": [0.0], "x": [1.0, 2.0]})


def test_a_case_with_nothing_compared_does_not_pass() -> None:
    # Columns that share no quantity with the table give no verdict, and no verdict is no pass.
    comparison = compare_with_reference(1, {"time": [30.0]}, [30.0], require_all=False)
    assert len(comparison.quantities) == 0
    assert comparison.missing and not comparison.passed


def _step_table(median: float) -> NescReferenceTable:
    """A synthetic reference at t = 1 s: the rolling moment at ``median``, the published band
    [median - 1, median + 1] ft lbf, and an ECI position at the origin with a 1-ft diameter."""
    def value(m: float, spread: float) -> ReferenceValue:
        return ReferenceValue(m, m - spread / 2, m + spread / 2, spread, 3, ("02", "04", "05"))

    values = {(1.0, "aero_bodyMoment_ftlbf_L"): value(median, 2.0),
              **{(1.0, f"eiPosition_ft_{a}"): value(0.0, 1.0) for a in "XYZ"},
              (1.0, "eiPositionDistanceToFarthest_ft"): value(1.0, 0.0)}  # fmt: skip
    return NescReferenceTable("step", ("synthetic",), values)


def test_at_a_command_step_the_nearer_of_our_two_samples_is_judged():
    # A moment that steps from 0 to 1000 ft lbf at t = 1 s: two-valued there (the left limit 0,
    # the right limit 1000, two rows at one time as F16Flight.run records a command step). The
    # published simulators print either side (13.1-13.3 mostly the right limit, 13.4 the left), so
    # a reference at either side passes against the two rows; against the right limit alone, a
    # left-limit reference fails by the whole jump (1000 ft lbf, 1000 x the band's half-width;
    # no tolerance is involved: the deviations are 0 and 1000 exactly).
    name = "aero_bodyMoment_ftlbf_L"
    two_sided = {"time": [0.9, 1.0, 1.0, 1.1], name: [0.0, 0.0, 1000.0, 1000.0]}
    right_only = {"time": [0.9, 1.0, 1.1], name: [0.0, 1000.0, 1000.0]}
    for median, columns, passes in ((0.0, two_sided, True), (1000.0, two_sided, True),
                                    (0.0, right_only, False), (1000.0, right_only, True)):  # fmt: skip
        (moment,) = compare_with_reference(_step_table(median), columns, [1.0], require_all=False).quantities
        assert moment.passed is passes, (median, columns)
        assert moment.points[0].ours == (median if passes else 1000.0)
    # only the rows of that instant are candidates: a neighbour at the reference's value is not
    off_grid = {"time": [0.9, 1.0, 1.1], name: [0.0, 1000.0, 0.0]}
    (moment,) = compare_with_reference(_step_table(0.0), off_grid, [1.0], require_all=False).quantities
    assert not moment.passed
    # values_at gives both limits in row order; value_at the right limit (right-continuous)
    assert values_at(two_sided, name, 1.0) == (0.0, 1000.0) and value_at(two_sided, name, 1.0) == 1000.0
    assert values_at(right_only, name, 1.0) == (1000.0,)


def test_a_vector_at_a_command_step_is_judged_by_its_nearer_sample():
    # A vector quantity picks its nearer row as a whole (its distance), like a scalar: the second
    # row of a command step at the median passes where the first, 2 ft away, would fail (band 1 ft
    # + the 1e-4 ft floor).
    columns = {"time": [1.0, 1.0], "eiPosition_ft_X": [2.0, 0.0], "eiPosition_ft_Y": [0.0, 0.0],
               "eiPosition_ft_Z": [0.0, 0.0]}  # fmt: skip
    (position,) = compare_with_reference(_step_table(0.0), columns, [1.0], require_all=False).quantities
    assert position.quantity == "eiPosition_ft" and position.passed and position.points[0].deviation == 0.0
    first = {name: values[:1] for name, values in columns.items()}
    (position,) = compare_with_reference(_step_table(0.0), first, [1.0], require_all=False).quantities
    assert not position.passed and position.points[0].deviation == 2.0
