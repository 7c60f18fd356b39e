"""The shared numeric CSV reader: BOMs, blank lines, headers, non-finite rows; no row ever dropped."""

from __future__ import annotations

import pytest

from rigidmotion import TableError
from rigidmotion._csv import read_numeric_csv
from rigidmotion.environment import TableAtmosphere
from rigidmotion.forcemodels import ThrustCurve


def write(tmp_path, text: str, encoding: str = "utf-8"):
    path = tmp_path / "data.csv"
    path.write_text(text, encoding=encoding)
    return path


@pytest.mark.parametrize("bom", ["", "\ufeff"])
@pytest.mark.parametrize("header", ["", "time,thrust\n"])
def test_every_row_is_read_with_or_without_bom_and_header(tmp_path, bom, header):
    path = write(tmp_path, bom + header + "0,100\n\n  \n# a comment\n1,50\n2,0\n")
    curve = ThrustCurve.from_csv(path)
    assert curve.times == (0.0, 1.0, 2.0) and curve.thrusts == (100.0, 50.0, 0.0)
    table = read_numeric_csv(path)
    assert table.header == (("time", "thrust") if header else None)
    assert table.lines == ([2, 6, 7] if header else [1, 5, 6])


@pytest.mark.parametrize("value", ["inf", "nan", "-inf"])
def test_a_first_row_with_a_non_finite_value_is_refused_not_taken_as_a_header(tmp_path, value):
    path = write(tmp_path, f"0,{value}\n1,50\n")
    with pytest.raises(TableError, match=r"data.csv:1: .*values must be finite \(no inf or nan\)"):
        ThrustCurve.from_csv(path)


def test_non_numeric_short_and_long_rows_are_refused_with_file_line_and_excerpt(tmp_path):
    with pytest.raises(TableError, match=r"data.csv:3: expected two numbers .*value 'x' is not a number"):
        ThrustCurve.from_csv(write(tmp_path, "time,thrust\n0,1\n1,x\n"))
    with pytest.raises(TableError, match=r"data.csv:2: .*expected 2 values, got 3"):
        ThrustCurve.from_csv(write(tmp_path, "0,1\n1,2,3\n"))
    with pytest.raises(TableError, match=r"data.csv:1: expected at least 2 columns, got 1"):
        ThrustCurve.from_csv(write(tmp_path, "0\n1\n"))
    with pytest.raises(TableError) as info:
        ThrustCurve.from_csv(write(tmp_path, "0,1\n" + "9," * 500 + "\n"))
    assert len(str(info.value)) < len(str(tmp_path)) + 200  # a 60-character excerpt, not the line


def test_undecodable_and_missing_files_are_library_errors(tmp_path):
    path = tmp_path / "data.csv"
    path.write_bytes(b"0,1\n\xff\xfe,2\n")
    with pytest.raises(TableError, match=r"data.csv: not a UTF-8 text file"):
        read_numeric_csv(path)
    with pytest.raises(TableError, match=r"absent.csv: cannot read the file: No such file"):
        read_numeric_csv(tmp_path / "absent.csv")


def test_the_atmosphere_table_uses_the_same_rules(tmp_path):
    text = "\ufeffaltitude,temperature,pressure\n\n0,288.15,101325\n1000,281.65,89876\n"
    atmosphere = TableAtmosphere.from_csv(write(tmp_path, text))
    assert atmosphere.properties(1000.0).temperature == 281.65  # a table point: exact
    with pytest.raises(TableError, match=r"data.csv:3: .*values must be finite"):
        TableAtmosphere.from_csv(write(tmp_path, "altitude,temperature,pressure\n0,288,1e5\n1,inf,9e4\n"))
    with pytest.raises(TableError, match=r"data.csv: no header row found"):
        TableAtmosphere.from_csv(write(tmp_path, "\n\n"))
