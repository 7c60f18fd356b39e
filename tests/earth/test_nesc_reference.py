"""The shipped NASA check-case reference tables, their provenance and their loader.

The tables are checked against the published files themselves (``reference/nesc``, when
present): their SHA-256 digests, the set of simulators, and medians, minima and maxima
recomputed here with the standard library from the raw CSV rows, independently of
``scripts/make_nesc_tables.py``. The published values the tables leave out are checked
against the evidence their header gives.
"""

import csv
import gzip
import hashlib
import importlib.util
import math
import statistics
import sys
from importlib import resources
from pathlib import Path

import pytest

from rigidmotion.earth.nesc_reference import (
    NescReferenceTable,
    ReferenceValue,
    _parse,
    has_nesc_reference,
    load_nesc_reference,
    nesc_file_label,
    nesc_reference_cases,
)
from rigidmotion.errors import InvalidTypeError, InvalidValueError, TableError, UnknownNameError
from rigidmotion.quaternion import Quaternion
from rigidmotion.verify import STUDY_COLUMNS

SOURCE = Path(__file__).resolve().parents[3] / "shared" / "reference" / "nesc"
CASES = ("1", "2", "3", "4", "5", "6", "7", "8", "9", "10", "11", "13.1", "13.2", "13.3", "13.4")
F16 = ("11", "13.1", "13.2", "13.3", "13.4")
# Spot-checked columns: one per family (position, velocity, geodesy, gravity, rates,
# atmosphere, aerodynamics, air data).
RECOMPUTED = (
    "altitudeMsl_ft",
    "feVelocity_ft_s_Y",
    "feVelocity_ft_s_Z",
    "latitude_deg",
    "longitude_deg",
    "localGravity_ft_s2",
    "bodyAngularRateWrtEi_deg_s_Pitch",
    "airDensity_slug_ft3",
    "aero_bodyForce_lbf_Z",
    "aero_bodyMoment_ftlbf_M",
    "aero_bodyMoment_ftlbf_N",
    "mach",
    "trueAirspeed_nmi_h",
    "eiPosition_ft_X",
)
ATTITUDE = tuple(f"attitudeQuaternionWrtNed_{c}" for c in "WXYZ")
TUBE = "timeTube_"
COMMANDED = ("13.1", "13.2", "13.3", "13.4")  # the autopilot cases: case 11 plus commands
needs_source = pytest.mark.skipif(not SOURCE.is_dir(), reason="the published check-case data is not here")


def published_files(case: str) -> list[Path]:
    return sorted(SOURCE.glob(f"Atmos_{nesc_file_label(case)}_sim_*.csv"))


def read_rows(path: Path) -> tuple[list[float], dict[str, list[float]]]:
    """(times, first occurrence of each column) of a published file, plain csv."""
    with path.open(newline="") as handle:
        rows = list(csv.reader(handle))
    header = [name.strip() for name in rows[0]]
    columns: dict[str, list[float]] = {}
    for i, name in enumerate(header):
        columns.setdefault(name, [float(row[i]) for row in rows[1:]])
    return columns["time"], columns


def nearest(times: list[float], t: float) -> int:
    return min(range(len(times)), key=lambda i: abs(times[i] - t))


def excluded(case: str, simulator: str, quantity: str, t: float) -> bool:
    """The published values the tables leave out (see the table headers and data/README.md)."""
    if case in ("4", "5") and simulator == "02":
        return True
    if case in ("7", "8") and simulator == "06" and t == 0.0:
        return quantity in ("trueAirspeed_nmi_h", "mach", "dynamicPressure_lbf_ft2")
    return False


# The F-16 package's moment reference point, 0.1 x 11.32 ft (35 % - 25 % of the chord) aft of the CG.
REFERENCE_AFT_OF_CG_FT = 0.1 * 11.32


def published(case: str, simulator: str, columns: dict[str, list[float]], quantity: str,
              i: int) -> float | None:  # fmt: skip
    """A simulator's value of a quantity as the tables take it: printed, moved to the CG, or derived."""
    if quantity == "trueAirspeed_nmi_h" and quantity not in columns:  # TAS = Mach x a, by definition
        if "mach" not in columns or "speedOfSound_ft_s" not in columns:
            return None
        return columns["mach"][i] * columns["speedOfSound_ft_s"][i] * 3600.0 / (1852.0 / 0.3048)
    if quantity not in columns:
        return None
    if case in F16 and simulator == "02" and quantity == "aero_bodyMoment_ftlbf_M":
        return columns[quantity][i] + REFERENCE_AFT_OF_CG_FT * columns["aero_bodyForce_lbf_Z"][i]
    if case in F16 and simulator == "02" and quantity == "aero_bodyMoment_ftlbf_N":
        return columns[quantity][i] - REFERENCE_AFT_OF_CG_FT * columns["aero_bodyForce_lbf_Y"][i]
    return columns[quantity][i]


def test_every_case_of_the_study_has_a_table():
    assert nesc_reference_cases() == CASES
    assert (
        all(has_nesc_reference(c) for c in CASES) and has_nesc_reference(11) and has_nesc_reference(" 13.2")
    )
    assert has_nesc_reference(13.1) and has_nesc_reference(11.0)  # numbers as floats name them too
    assert not has_nesc_reference(12) and not has_nesc_reference("15") and not has_nesc_reference(13.5)


# each simulator's distance to the farthest other one, per vector (the diameter is their max)
VECTORS = (
    "eiPositionDistanceToFarthest_ft", "gePositionDistanceToFarthest_ft", "eiVelocityDistanceToFarthest_ft_s",
)  # fmt: skip


@pytest.mark.parametrize("case", CASES)
def test_tables_load_with_consistent_rows(case):
    table = load_nesc_reference(case)
    assert isinstance(table, NescReferenceTable) and table.case == case
    # every 1 s from 0: cases 1-10 last 30 s; the F-16 cases end where their second simulator does
    end = {"11": 180.0, "13.1": 20.0, "13.2": 20.0, "13.3": 30.0, "13.4": 60.0}.get(case, 30.0)
    assert table.times == tuple(float(t) for t in range(int(end) + 1))
    known = set(STUDY_COLUMNS) | {*ATTITUDE, "attitudeAngleFromReference_deg", *VECTORS}
    tubes = {q for q in table.quantities if q.startswith(TUBE)}
    assert set(table.quantities) - tubes <= known
    # the autopilot cases carry a time tube of every judged row (the Euler angles are not judged)
    judged = {q for q in table.quantities if q in known and not q.startswith(("eulerAngle", "attitudeQ"))}
    assert tubes == ({TUBE + q for q in judged} if case in COMMANDED else set())
    for tube in tubes:  # the tube holds the samples: it only widens the band
        # a radius or a diameter: only its largest value is the band
        largest_only = tube[len(TUBE):] in ("attitudeAngleFromReference_deg", *VECTORS)
        for t in table.times:
            band, plain = table.value(tube, t), table.value(tube[len(TUBE):], t)
            assert band.maximum >= plain.maximum and (largest_only or band.minimum <= plain.minimum)
            assert band.simulators == plain.simulators
    for quantity in table.quantities:
        for t in table.times:
            ref = table.value(quantity, t)
            assert isinstance(ref, ReferenceValue) and ref.count == len(ref.simulators) >= 2
            assert ref.minimum <= ref.maximum and ref.spread == ref.maximum - ref.minimum
            if quantity not in ATTITUDE:  # quaternion medians are renormalized (see the table header)
                assert ref.minimum <= ref.median <= ref.maximum


def test_tables_hold_every_quantity_two_simulators_share_with_us():
    # Case 1: all six simulators; sim_03 has no Euler angles or rates, sim_02 no positions.
    assert load_nesc_reference(1).simulators == ("01", "02", "03", "04", "05", "06")
    assert set(load_nesc_reference(1).quantities) == set(STUDY_COLUMNS[1:]) | {
        *ATTITUDE,
        "attitudeAngleFromReference_deg",
        *VECTORS,
    }
    # F-16: sim_02 and sim_04 give no ECEF positions, so sim_05 alone does: not tabulated.
    assert "gePosition_ft_X" not in load_nesc_reference("11").quantities
    assert "gePositionDistanceToFarthest_ft" not in load_nesc_reference("11").quantities
    assert load_nesc_reference("13.3").value("altitudeMsl_ft", 30.0).simulators == ("02", "04", "05")


@pytest.mark.parametrize("case", CASES)
def test_headers_record_the_provenance(case):
    header = load_nesc_reference(case).header
    assert any("NASA/TM-2015-218675" in line for line in header)
    sources = [line for line in header if line.startswith("source: ")]
    assert all(len(line.split("sha256=")[1]) == 64 for line in sources)
    if SOURCE.is_dir():  # every published simulator of the case is a source
        assert [line.split()[1] for line in sources] == [p.name for p in published_files(case)]


@needs_source
@pytest.mark.parametrize("case", CASES)
def test_tables_agree_with_the_published_time_histories(case):
    table = load_nesc_reference(case)
    runs = {}
    for path in published_files(case):
        digest = hashlib.sha256(path.read_bytes()).hexdigest()
        assert f"source: {path.name} sha256={digest}" in table.header  # the tables are up to date
        runs[path.stem.rsplit("_", 1)[1]] = read_rows(path)
    for t in (0.0, 10.0, table.times[-1]):
        for quantity in RECOMPUTED:
            values = {}
            for sim, (times, columns) in runs.items():
                index = nearest(times, t)
                value = published(case, sim, columns, quantity, index)
                on_time = abs(times[index] - t) <= 1e-5
                if value is not None and on_time and not excluded(case, sim, quantity, t):
                    values[sim] = value
            if len(values) < 2:
                assert quantity not in table.quantities
                continue
            ref = table.value(quantity, t)
            assert ref.simulators == tuple(values)
            assert ref.median == statistics.median(values.values())
            assert (ref.minimum, ref.maximum) == (min(values.values()), max(values.values()))


@needs_source
@pytest.mark.parametrize("case", ("3", "10", "13.3"))
def test_attitude_reference_against_the_published_euler_angles(case):
    table = load_nesc_reference(case)
    t = table.times[-1]
    q = table.attitude(t)
    angles = []
    for path in published_files(case):
        times, columns = read_rows(path)
        if "eulerAngle_deg_Roll" not in columns:
            continue
        i = nearest(times, t)
        roll, pitch, yaw = (math.radians(columns[f"eulerAngle_deg_{a}"][i]) for a in ("Roll", "Pitch", "Yaw"))
        angles.append(math.degrees((q.conjugate() * Quaternion.from_euler(roll, pitch, yaw)).angle()))
    ref = table.value("attitudeAngleFromReference_deg", t)
    assert ref.count == len(angles)
    assert max(angles) == pytest.approx(ref.maximum, abs=1e-12)  # same formula, rounding only
    assert min(angles) == pytest.approx(ref.minimum, abs=1e-12)


@needs_source
def test_the_exclusions_rest_on_the_published_evidence():
    # Cases 4-5, sim_02: an all-zero gravity column and a different initial acceleration
    # (the first 0.1 s of free fall: v_down(0.1) / 0.1 s, ~5e-4 ft/s^2 short of g itself).
    for case in ("04", "05"):
        _, sim02 = read_rows(SOURCE / f"Atmos_{case}_sim_02.csv")
        assert set(sim02["localGravity_ft_s2"]) == {0.0}
    accelerations = {}
    for sim in ("02", "04", "05", "06"):
        times, columns = read_rows(SOURCE / f"Atmos_04_sim_{sim}.csv")
        i = nearest(times, 0.1)
        accelerations[sim] = columns["feVelocity_ft_s_Z"][i] / times[i]
    others = [accelerations[s] for s in ("04", "05", "06")]
    assert max(others) - min(others) <= 1e-6
    assert abs(accelerations["02"] - statistics.median(others)) >= 0.04
    # Cases 7-8, sim_06: zero air data at t = 0 while the wind blows (then 12 and 41.5 kt).
    for case in ("07", "08"):
        _, sim06 = read_rows(SOURCE / f"Atmos_{case}_sim_06.csv")
        assert (
            sim06["trueAirspeed_nmi_h"][0] == sim06["mach"][0] == sim06["dynamicPressure_lbf_ft2"][0] == 0.0
        )
        assert sim06["trueAirspeed_nmi_h"][1] > 10.0
    # F-16, sim_02: M and N about a point 1.132 ft (0.1 x 11.32 ft chord) from the CG, at the trim.
    for label in ("11", "13p1", "13p4"):
        _, sim02 = read_rows(SOURCE / f"Atmos_{label}_sim_02.csv")
        assert sim02["aero_bodyMoment_ftlbf_M"][0] == pytest.approx(
            -1.132 * sim02["aero_bodyForce_lbf_Z"][0], rel=1e-6
        )
        assert sim02["aero_bodyMoment_ftlbf_N"][0] == pytest.approx(
            1.132 * sim02["aero_bodyForce_lbf_Y"][0], rel=1e-6
        )
    _, sim04 = read_rows(SOURCE / "Atmos_11_sim_04.csv")
    assert abs(sim04["aero_bodyMoment_ftlbf_M"][0]) <= 1e-6  # trimmed: no pitching moment about the CG
    # True airspeed = Mach x speed of sound (sim_04 prints no airspeed): every file printing all
    # three agrees, to 1.6e-7 relative (sim_01, 02, 05: print and float32 rounding) or, for sim_06,
    # to a constant 1.21e-5 (its knot or Mach convention).
    for path in sorted(SOURCE.glob("Atmos_*_sim_*.csv")):
        _, columns = read_rows(path)
        if not {"trueAirspeed_nmi_h", "mach", "speedOfSound_ft_s"} <= set(columns):
            continue
        bound = 1.22e-5 if path.stem.endswith("sim_06") else 1.6e-7
        for tas, mach, a in zip(columns["trueAirspeed_nmi_h"], columns["mach"], columns["speedOfSound_ft_s"],
                                strict=True):  # fmt: skip
            if tas > 1.0:
                assert mach * a * 3600.0 * 0.3048 / 1852.0 == pytest.approx(tas, rel=bound)


@needs_source
@pytest.mark.parametrize(("case", "quantity", "t"), [
    ("13.1", "bodyAngularRateWrtEi_deg_s_Pitch", 5.0),  # the altitude step: a kink at 5 s
    ("13.1", "aero_bodyForce_lbf_Z", 7.0),
    ("13.3", "aero_bodyMoment_ftlbf_N", 16.0),  # sim_02's moment moved to the CG is in the tube
    ("13.4", "trueAirspeed_nmi_h", 20.0),  # sim_04's derived airspeed, at the lateral step
])  # fmt: skip
def test_the_time_tube_is_the_response_moved_by_half_a_step(case, quantity, t):
    # Recomputed from the published rows: each simulator's sample plus the response to the
    # commands (the case minus case 11, the same flight without them) interpolated linearly
    # between its 0.1-s samples and moved by +-0.005 s; the tube is the envelope of those ends.
    dt, h = 0.005, 0.1
    lows, highs = [], []
    for path in published_files(case):
        sim = path.stem.rsplit("_", 1)[1]
        times, columns = read_rows(path)
        base_times, base = read_rows(SOURCE / f"Atmos_11_sim_{sim}.csv")

        def value(u, times=times, columns=columns, base_times=base_times, base=base, sim=sim):
            i, j = nearest(times, u), nearest(base_times, u)
            if u < 0.0 or abs(times[i] - u) > 1e-5 or abs(base_times[j] - u) > 1e-5:
                return None, None
            return published(case, sim, columns, quantity, i), published("11", sim, base, quantity, j)

        now, now_base = value(t)
        if now is None:
            continue
        ends = [now]
        for u in (t - h, t + h):
            y, y_base = value(u)
            if y is not None:
                ends.append(now + dt * ((y - y_base) - (now - now_base)) / h)
        lows.append(min(ends))
        highs.append(max(ends))
    band = load_nesc_reference(case).value(TUBE + quantity, t)
    assert band.count == len(lows) >= 2
    # the table rounds the ends outward to 12 significant digits
    assert min(lows) - 1e-11 * abs(min(lows)) <= band.minimum <= min(lows)
    assert max(highs) <= band.maximum <= max(highs) + 1e-11 * abs(max(highs))
    assert band.spread > load_nesc_reference(case).value(quantity, t).spread


# The first command step of each case with a tube (verify.f16cases: the altitude and airspeed
# steps at 5 s, the heading step at 15 s, the lateral step at 20 s).
FIRST_STEP = {"13.1": 5.0, "13.2": 5.0, "13.3": 15.0, "13.4": 20.0}


@pytest.mark.parametrize("case", sorted(FIRST_STEP))
def test_the_time_tube_starts_at_the_first_command_step(case):
    # Before the step there is nothing to be early or late for: the tube is the samples' band
    # (min and max). It used to start at t = 0, where sim_02's engagement transient widened the
    # rolling moment's band from 0.1 to 656 ft lbf, so that no t = 0 load could fail.
    reference = load_nesc_reference(case)
    for t in (0.0, 1.0, FIRST_STEP[case] - 1.0):  # the tables are on a 1-s grid
        for quantity in ("aero_bodyMoment_ftlbf_L", "aero_bodyMoment_ftlbf_N", "trueAirspeed_nmi_h"):
            band, plain = reference.value(TUBE + quantity, t), reference.value(quantity, t)
            # the table rounds the tube's ends outward to 12 significant digits
            low, high = plain.minimum, plain.maximum
            assert low - 1e-11 * abs(low) <= band.minimum <= low, (quantity, t)
            assert high <= band.maximum <= high + 1e-11 * abs(high), (quantity, t)
    t = FIRST_STEP[case] + 1.0
    after = [reference.value(TUBE + q, t).spread > reference.value(q, t).spread
             for q in ("aero_bodyMoment_ftlbf_L", "aero_bodyMoment_ftlbf_N", "trueAirspeed_nmi_h")]
    assert any(after)  # and after it the tube is wider somewhere


@pytest.mark.parametrize("case", CASES)
def test_table_headers_name_their_exclusions(case):
    table = load_nesc_reference(case)
    expected = {"4": 1, "5": 1, "7": 1, "8": 1}.get(case, 0)
    assert len(table.exclusions) == expected
    converted = [line for line in table.header if line.startswith("converted: ")]
    assert len(converted) == (2 if case in F16 else 0)
    derived = [line for line in table.header if line.startswith("derived: ")]
    assert [line.split()[1] for line in derived] == ["sim_04"]  # it prints Mach and speed of sound, no TAS
    if case in ("4", "5"):
        assert "02" not in table.simulators
    if case in F16:  # sim_02's moments, moved from the reference point to the CG, are in
        assert "02" in table.value("aero_bodyMoment_ftlbf_M", 10.0).simulators
        assert "02" in table.value("aero_bodyMoment_ftlbf_L", 10.0).simulators
        assert "04" in table.value("trueAirspeed_nmi_h", 10.0).simulators


@needs_source
@pytest.mark.parametrize("case", ("4", "13.1"))
def test_the_script_rebuilds_the_packaged_tables_exactly(case, monkeypatch):
    # scripts/make_nesc_tables.py run on the published files gives the packaged text, byte for
    # byte (so the tables are the script's output on today's sources, exclusions included).
    path = Path(__file__).resolve().parents[2] / "scripts" / "make_nesc_tables.py"
    spec = importlib.util.spec_from_file_location("make_nesc_tables", path)
    script = importlib.util.module_from_spec(spec)
    monkeypatch.setitem(sys.modules, spec.name, script)  # its dataclass needs its module registered
    spec.loader.exec_module(script)
    name, text = script.build_case(SOURCE, case)
    packaged = resources.files("rigidmotion.earth").joinpath("data", name).read_bytes()
    assert gzip.decompress(packaged).decode("utf-8") == text


def test_the_packaged_data_is_small_and_compressed():
    # 15 tables every 1 s: under 1 MB together (they are 4.3 MB uncompressed).
    folder = resources.files("rigidmotion.earth").joinpath("data")
    sizes = {f.name: len(f.read_bytes()) for f in folder.iterdir() if f.name.endswith(".csv.gz")}
    assert len(sizes) == len(CASES)
    assert sum(sizes.values()) < 1_000_000
    for name in sizes:
        gzip.decompress(folder.joinpath(name).read_bytes())  # readable gzip


def test_known_values_at_the_start():
    # Cases 1-3 start at 30,000 ft at rest; cases 2 and 3 at inertial rates (10, 20, 30) deg/s.
    for case, rates in ((1, (0.0, 0.0, 0.0)), (2, (10.0, 20.0, 30.0)), (3, (10.0, 20.0, 30.0))):
        table = load_nesc_reference(case)
        assert table.value("altitudeMsl_ft", 0.0).median == 30000.0
        for axis, rate in zip(("Roll", "Pitch", "Yaw"), rates, strict=True):
            # simulators print their initial rates to ~1e-9 deg/s (e.g. 9.999999988558965)
            assert abs(table.value(f"bodyAngularRateWrtEi_deg_s_{axis}", 0.0).median - rate) <= 1e-7
        assert table.attitude(0.0).angle() <= 1e-15  # level, heading north: the identity
    # Case 11: the F-16 package's trim, 10,013 ft and 45 deg true course (README).
    table = load_nesc_reference("11")
    assert table.value("altitudeMsl_ft", 0.0).median == 10013.0
    assert table.value("eulerAngle_deg_Yaw", 0.0).median == 45.0


def test_attitude_reference_is_a_unit_quaternion_inside_the_cloud():
    table = load_nesc_reference(3)
    q = table.attitude(30.0)
    assert isinstance(q, Quaternion) and abs(q.norm() - 1.0) <= 4e-16
    angle = table.value("attitudeAngleFromReference_deg", 30.0)
    # the simulators disagree by a fraction of a degree (the table's own Euler rows at 30 s
    # spread by at most 0.65 deg); the component-wise median lies inside that cloud
    assert 0.0 <= angle.minimum <= angle.median <= angle.maximum < 1.0


def test_times_match_within_a_microsecond():
    table = load_nesc_reference(1)
    assert table.value("altitudeMsl_ft", 300 * 0.1) == table.value("altitudeMsl_ft", 30.0)


def test_loader_errors():
    with pytest.raises(
        UnknownNameError, match=r"no NASA check-case reference table for case 12; available: 1, 2"
    ):
        load_nesc_reference(12)
    with pytest.raises(UnknownNameError, match=r"for case '13\.5'; available: .*13\.4"):
        load_nesc_reference("13.5")
    with pytest.raises(
        InvalidTypeError, match=r"a check-case is an int or a label such as '13\.1', got True"
    ):
        load_nesc_reference(True)
    with pytest.raises(
        InvalidValueError, match=r"a check-case label is a number such as 4 or '13\.1', got 'x'"
    ):
        nesc_file_label("x")
    table = load_nesc_reference(2)
    with pytest.raises(
        UnknownNameError, match="check-case 2 has no quantity 'thrust'; available: eiPosition"
    ):
        table.value("thrust", 10.0)
    with pytest.raises(InvalidValueError, match=r"no reference at t = 12.5 s; tabulated times: \[0.0, 1.0"):
        table.value("altitudeMsl_ft", 12.5)


HEADER = "time_s,quantity,count,median,min,max,spread,simulators"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("a,b\n1,2\n", "expected the columns"),
        (f"# note\n{HEADER}\n0.0,x,2,1.0,1.0\n", "cannot read data row 2"),
        (f"{HEADER}\n0.0,x,3,1.0,0.5,1.5,1.0,01;02\n", "inconsistent data row 2"),
        (f"{HEADER}\n0.0,x,1,nan,0.5,1.5,1.0,01\n", "inconsistent data row 2"),
        (f"{HEADER}\n0.0,x,2,1.0,0.5,1.5,0.9,01;02\n", "inconsistent data row 2"),  # spread != max - min
        (f"{HEADER}\n0.0,x,1,1,1,1,0,01\n0.0,x,1,1,1,1,0,01\n", "duplicate row for 'x' at t = 0.0 s"),
    ],
)
def test_malformed_tables_are_rejected(text, message):
    with pytest.raises(TableError, match=message):
        _parse("9", "bad.csv", text)


@pytest.mark.parametrize("case", sorted(FIRST_STEP))
def test_vectors_have_a_tube_at_the_last_sample_as_scalars_do(case):
    # At the last time only the backward end exists; the vectors and the attitude used to need
    # both ends and had no tube there while the scalars had one (review finding).
    reference = load_nesc_reference(case)
    last = reference.times[-1]
    for name in ("eiPositionDistanceToFarthest_ft",):  # the attitude too, but its largest angle need not grow
        plain = reference.value(name, last).maximum
        # wider than the outward rounding of the tube's ends (12 significant digits: < 1e-11 relative)
        assert reference.value(TUBE + name, last).maximum > plain * (1.0 + 1e-10), name
