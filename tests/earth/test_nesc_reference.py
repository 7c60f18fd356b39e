"""The shipped NASA check-case reference tables and their loader."""

import csv
import hashlib
import math
import statistics
from pathlib import Path

import pytest

from rigidmotion.earth.nesc_reference import (
    NescReferenceTable,
    ReferenceValue,
    _parse,
    load_nesc_reference,
    nesc_reference_cases,
)
from rigidmotion.errors import InvalidTypeError, InvalidValueError, TableError, UnknownNameError
from rigidmotion.quaternion import Quaternion

SOURCE = Path(__file__).resolve().parents[3] / "shared" / "reference" / "nesc"
COMPARED = (
    "altitudeMsl_ft",
    "feVelocity_ft_s_X",
    "feVelocity_ft_s_Y",
    "feVelocity_ft_s_Z",
    "latitude_deg",
    "longitude_deg",
    "bodyAngularRateWrtEi_deg_s_Roll",
    "bodyAngularRateWrtEi_deg_s_Pitch",
    "bodyAngularRateWrtEi_deg_s_Yaw",
)
ATTITUDE = tuple(f"attitudeQuaternionWrtNed_{c}" for c in "WXYZ")
needs_source = pytest.mark.skipif(not SOURCE.is_dir(), reason="the published check-case data is not here")


def table_sources(case: int) -> list[Path]:
    """The published files a packaged table was derived from (its ``source:`` header lines).

    The shared folder may hold more simulators' files than a table was made from (it now
    holds sim_03 and sim_05 too); a table is checked against exactly its own sources.
    """
    header = load_nesc_reference(case).header
    return [SOURCE / line.split()[1] for line in header if line.startswith("source: ")]


@pytest.mark.parametrize("case", nesc_reference_cases())
def test_tables_load_with_every_compared_quantity(case):
    table = load_nesc_reference(case)
    assert isinstance(table, NescReferenceTable) and table.case == case
    assert table.times == (0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0)
    for quantity in (*COMPARED, *ATTITUDE, "attitudeAngleFromReference_deg", "eulerAngle_deg_Roll"):
        assert quantity in table.quantities
        for t in table.times:
            ref = table.value(quantity, t)
            assert isinstance(ref, ReferenceValue)
            assert ref.count == len(ref.simulators) == 4 and ref.simulators == ("01", "02", "04", "06")
            assert ref.minimum <= ref.maximum and ref.spread == ref.maximum - ref.minimum
            if quantity not in ATTITUDE:  # quaternion medians are renormalized (see the table header)
                assert ref.minimum <= ref.median <= ref.maximum


@pytest.mark.parametrize("case", nesc_reference_cases())
def test_headers_record_the_provenance(case):
    header = load_nesc_reference(case).header
    assert any("NASA/TM-2015-218675" in line for line in header)
    sources = [line for line in header if line.startswith("source: ")]
    assert [line.split()[1] for line in sources] == [
        f"Atmos_{case:02d}_sim_{s}.csv" for s in ("01", "02", "04", "06")
    ]
    assert all(len(line.split("sha256=")[1]) == 64 for line in sources)


def test_known_values_at_the_start():
    # The check-cases start at 30,000 ft at rest; cases 2 and 3 at inertial rates (10, 20, 30) deg/s.
    for case, rates in ((1, (0.0, 0.0, 0.0)), (2, (10.0, 20.0, 30.0)), (3, (10.0, 20.0, 30.0))):
        table = load_nesc_reference(case)
        assert table.value("altitudeMsl_ft", 0.0).median == 30000.0
        for axis, rate in zip(("Roll", "Pitch", "Yaw"), rates, strict=True):
            # simulators print their initial rates to ~1e-9 deg/s (e.g. 9.999999988558965)
            assert abs(table.value(f"bodyAngularRateWrtEi_deg_s_{axis}", 0.0).median - rate) <= 1e-7
        assert table.attitude(0.0).angle() <= 1e-15  # level, heading north: the identity


def test_attitude_reference_is_a_unit_quaternion_inside_the_cloud():
    table = load_nesc_reference(3)
    q = table.attitude(30.0)
    assert isinstance(q, Quaternion) and abs(q.norm() - 1.0) <= 4e-16
    angle = table.value("attitudeAngleFromReference_deg", 30.0)
    # the simulators disagree by a fraction of a degree (the table's own Euler rows at 30 s
    # spread by at most 0.65 deg); the component-wise median lies inside that cloud
    assert 0.0 < angle.minimum <= angle.median <= angle.maximum < 1.0


def test_times_match_within_a_microsecond():
    table = load_nesc_reference(1)
    assert table.value("altitudeMsl_ft", 300 * 0.1) == table.value("altitudeMsl_ft", 30.0)


@needs_source
@pytest.mark.parametrize("case", nesc_reference_cases())
def test_tables_agree_with_the_published_time_histories(case):
    table = load_nesc_reference(case)
    files = table_sources(case)
    runs = []
    for path in files:
        with path.open(newline="") as handle:
            runs.append(list(csv.DictReader(handle)))
        digest = hashlib.sha256(path.read_bytes()).hexdigest()
        assert f"source: {path.name} sha256={digest}" in table.header  # the tables are up to date
    for t in (10.0, 20.0, 30.0):
        for quantity in COMPARED:
            values = []
            for rows in runs:
                row = min(rows, key=lambda r: abs(float(r["time"]) - t))
                values.append(float(row[quantity]))
            ref = table.value(quantity, t)
            assert ref.median == statistics.median(values)
            assert (ref.minimum, ref.maximum) == (min(values), max(values))


@needs_source
def test_attitude_reference_against_the_published_euler_angles():
    table = load_nesc_reference(3)
    angles = []
    q = table.attitude(30.0)
    for path in table_sources(3):
        with path.open(newline="") as handle:
            row = list(csv.DictReader(handle))[-1]
        roll, pitch, yaw = (math.radians(float(row[f"eulerAngle_deg_{a}"])) for a in ("Roll", "Pitch", "Yaw"))
        angles.append(math.degrees((q.conjugate() * Quaternion.from_euler(roll, pitch, yaw)).angle()))
    ref = table.value("attitudeAngleFromReference_deg", 30.0)
    assert max(angles) == pytest.approx(ref.maximum, abs=1e-12)  # same formula, rounding only
    assert min(angles) == pytest.approx(ref.minimum, abs=1e-12)


def test_loader_errors():
    with pytest.raises(
        UnknownNameError, match=r"no NASA check-case reference table for case 4; available: \[1, 2, 3\]"
    ):
        load_nesc_reference(4)
    with pytest.raises(InvalidTypeError, match="case must be an int, got True"):
        load_nesc_reference(True)
    table = load_nesc_reference(2)
    with pytest.raises(
        UnknownNameError, match="check-case 2 has no quantity 'mach'; available: altitudeMsl_ft"
    ):
        table.value("mach", 10.0)
    with pytest.raises(InvalidValueError, match=r"no reference at t = 12.0 s; tabulated times: \[0.0, 5.0"):
        table.value("altitudeMsl_ft", 12.0)


HEADER = "time_s,quantity,count,median,min,max,spread,simulators"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("a,b\n1,2\n", "expected the columns"),
        (f"# note\n{HEADER}\n0.0,x,2,1.0,1.0\n", "cannot read data row 2"),
        (f"{HEADER}\n0.0,x,3,1.0,0.5,1.5,1.0,01;02\n", "inconsistent data row 2"),
        (f"{HEADER}\n0.0,x,1,nan,0.5,1.5,1.0,01\n", "inconsistent data row 2"),
        (f"{HEADER}\n0.0,x,1,1,1,1,0,01\n0.0,x,1,1,1,1,0,01\n", "duplicate row for 'x' at t = 0.0 s"),
    ],
)
def test_malformed_tables_are_rejected(text, message):
    with pytest.raises(TableError, match=message):
        _parse(9, "bad.csv", text)
