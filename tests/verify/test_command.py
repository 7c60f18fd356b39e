"""The ``verify`` command: exit status, output files, messages and the argparse hook."""

from __future__ import annotations

import argparse
import dataclasses
import subprocess
import sys

import pytest

from rigidmotion.earth import FT
from rigidmotion.verify import (
    STUDY_COLUMNS,
    add_parser,
    check_case,
    check_case_numbers,
    default_cases,
    main,
    read_study_csv,
    run_from_args,
)
from rigidmotion.verify import cases as cases_module
from rigidmotion.verify import command as command_module


def test_verify_1_2_3_passes_and_writes_the_trajectories(tmp_path, capsys):
    status = main(["1", "2", "3", "--output-dir", str(tmp_path)])
    out = capsys.readouterr().out
    assert status == 0
    assert "verify: 3 of 3 compared check-cases pass" in out
    for number in (1, 2, 3):
        assert f"check-case {number}: PASS (28 of 28 quantities within the published spread)" in out
        columns = read_study_csv(tmp_path / f"Atmos_{number:02d}_rigidmotion.csv")
        assert tuple(columns) == STUDY_COLUMNS
        assert len(columns["time"]) == 301 and columns["time"][-1] == 30.0  # 0.1 s over 30 s
        assert columns["altitudeMsl_ft"][0] == pytest.approx(30000.0, abs=1e-6)  # geodetic round trip
    assert "FAIL" not in out


def test_verify_with_no_arguments_judges_every_case_it_reproduces(capsys):
    # 1-10, the F-16's trimmed flight, 11, and its autopilot steps 13.1-13.4: every case with
    # published data (the must-show)
    assert default_cases() == (*check_case_numbers(), "11", "13.1", "13.2", "13.3", "13.4")
    assert check_case_numbers() == tuple(range(1, 11))
    assert main(["--no-output"]) == 0
    out = capsys.readouterr().out
    count = len(default_cases())
    assert f"verify: {count} of {count} compared check-cases pass" in out
    summary = out[out.index("judged against the published simulators") :]
    for number in default_cases():
        assert f"check-case {number}: PASS" in out
        assert f"\n  {number} " in summary  # one summary line per case


def test_asking_to_judge_a_case_without_reference_fails_unless_no_compare(monkeypatch, tmp_path, capsys):
    # Every atmospheric case has reference data; stand a case without one in with case 9's
    # flight under the number 14 (no built-in case has it; 15 and 16 are the F-16's circles).
    monkeypatch.setitem(cases_module._CASES, 14, dataclasses.replace(check_case(9), number=14))
    assert main(["14", "--no-output"]) == 1
    captured = capsys.readouterr()
    assert "check-case 14 has no reference data to judge it against; add --no-compare" in captured.err
    assert "verify: 0 of 0 compared check-cases pass" in captured.out
    assert main(["9", "14", "--no-output"]) == 1  # one judged and passing does not hide it
    assert "check-case 14 has no reference data" in capsys.readouterr().err
    status = main(["14", "--no-compare", "-o", str(tmp_path)])
    out = capsys.readouterr().out
    assert status == 0
    assert "verify: flew 1 check-cases (not judged: --no-compare)" in out
    assert "not judged" in out and "check-case 14:" not in out
    assert main(["--no-output"]) == 0  # not named: flown, listed without a verdict, no failure
    assert "no reference" in capsys.readouterr().out
    columns = read_study_csv(tmp_path / "Atmos_14_rigidmotion.csv")
    # sea level, 1000 ft/s east and 1000 ft/s up at t = 0 (the published initial state)
    assert [columns[f"feVelocity_ft_s_{a}"][0] for a in "XYZ"] == pytest.approx(
        [0.0, 1000.0, -1000.0], abs=1e-9
    )
    assert columns["eulerAngle_deg_Yaw"][0] == pytest.approx(90.0, abs=1e-12)


def test_a_case_with_reference_data_is_judged_once_it_is_built_in(monkeypatch, capsys):
    # The F-16 cases (11, 13.1-13.4) have tables before they fly: a case given the number
    # "13.1" is judged against them. Stand-in: case 9's cannonball for 20 s, far from the
    # F-16's trimmed flight at 10,013 ft, so it must fail there (exit status 1).
    # (check_case itself takes ints until the F-16 cases land; the stand-in bypasses it.)
    stand_in = dataclasses.replace(check_case(9), number="13.1", duration=20.0)
    monkeypatch.setitem(cases_module._CASES, "13.1", stand_in)
    monkeypatch.setattr(command_module, "check_case", lambda n: stand_in if n == "13.1" else check_case(n))
    assert main(["13.1", "--no-output"]) == 1
    out = capsys.readouterr().out
    assert "check-case 13.1: FAIL (altitudeMsl_ft" in out
    assert "reference: median of the published simulators 02, 04, 05 at 21 times from 0 to 20 s" in out
    assert "verify: 0 of 1 compared check-cases pass; failed: 13.1" in out


def test_a_failing_case_gives_exit_status_1(monkeypatch, tmp_path, capsys):
    # Case 1 dropped from 30,010 ft instead of 30,000 ft lands 10 ft high: far outside the spread.
    original = check_case(1)
    wrong = dataclasses.replace(original, initial=dataclasses.replace(original.initial, altitude=30010 * FT))
    monkeypatch.setitem(cases_module._CASES, 1, wrong)
    monkeypatch.chdir(tmp_path)
    status = main(["1", "--no-output"])
    out = capsys.readouterr().out
    assert status == 1
    assert "check-case 1: FAIL (altitudeMsl_ft" in out
    assert "  1     01, 02, 03, 04, 05, 06" in out and "FAIL" in out  # the summary line
    assert "verify: 0 of 1 compared check-cases pass; failed: 1" in out
    assert not any(tmp_path.iterdir())  # --no-output: nothing written in the working folder


def test_the_default_output_folder(monkeypatch, tmp_path, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["2"]) == 0
    assert (tmp_path / "rigidmotion-verify" / "Atmos_02_rigidmotion.csv").is_file()
    assert "written to rigidmotion-verify" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "message"),
    [(["12"], "there is no check-case 12; choose from 1, 2, 3"),
     (["one"], "a check-case is a number (1, 2, 3"),
     (["1", "--damping-rates", "body"], "invalid choice: 'body'")],
)  # fmt: skip
def test_usage_errors_give_exit_status_2(argv, message, capsys):
    assert main(argv) == 2
    assert message in capsys.readouterr().err


def test_an_unwritable_output_folder_gives_exit_status_2(tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    assert main(["1", "-o", str(blocker / "out")]) == 2
    assert "cannot create the output folder" in capsys.readouterr().err


def test_help_exits_0(capsys):
    assert main(["--help"]) == 0
    assert "NASA/TM-2015-218675" in capsys.readouterr().out


def test_the_subcommand_hooks_into_a_larger_parser(capsys):
    parser = argparse.ArgumentParser(prog="rigidmotion")
    subparsers = parser.add_subparsers(dest="command")
    add_parser(subparsers)
    args = parser.parse_args(["verify", "1", "--no-output", "--damping-rates", "inertial"])
    assert args.command == "verify" and args.cases == [1] and args.verify_handler is run_from_args
    assert args.verify_handler(args) == 0
    assert "verify: 1 of 1 compared check-cases pass" in capsys.readouterr().out


def test_python_dash_m_runs_the_command():
    result = subprocess.run([sys.executable, "-m", "rigidmotion.verify", "1", "--no-output"],
                            capture_output=True, text=True, timeout=120, check=False)  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert "verify: 1 of 1 compared check-cases pass" in result.stdout
