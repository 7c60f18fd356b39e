"""Scenario files that once gave tracebacks or ran before failing: each refused with a message."""

from __future__ import annotations

import sys

import pytest

from rigidmotion import ScenarioError
from rigidmotion.cli import EXIT_BAD_INPUT, main
from rigidmotion.scenario import parse_scenario
from rigidmotion.scenario.schema import MAX_SPEED, SMALLEST_TOLERANCE

BASE = """
[body]
kind = "3dof"
mass = 1.0
[initial]
position = [0.0, 0.0, 10.0]
[end]
t_end = 5.0
"""

ROCKET = """
[body]
kind = "6dof"
mass = 10.0
inertia = [5.0, 5.0, 0.05]
[initial]
position = [0.0, 0.0, 1.0]
[[forces]]
type = "thrust"
time = [0.0, 1.0]
thrust = [100.0, 0.0]
direction = [0.0, 0.0, 0.0]
[end]
t_end = 5.0
"""


def validate(tmp_path, capsys, text: str) -> str:
    path = tmp_path / "case.toml"
    path.write_text(text, encoding="utf-8")
    assert main(["validate", str(path)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert str(path) in err
    return err


def test_a_table_nested_thousands_deep_is_refused(tmp_path, capsys):
    depth = 3 * sys.getrecursionlimit()  # deeper than any stack: the parser recurses per level
    err = validate(tmp_path, capsys, BASE + "[scenario]\nname = " + "[" * depth + "]" * depth + "\n")
    assert "nested too deeply" in err


@pytest.mark.parametrize("value", ["[1, 2]", "{a = 1}"])
def test_a_gravity_model_that_is_an_array_or_table_is_refused(tmp_path, capsys, value):
    err = validate(tmp_path, capsys, BASE + f"[environment.gravity]\nmodel = {value}\n")
    assert "environment.gravity.model: unknown model" in err


def test_a_huge_integer_is_refused(tmp_path, capsys):
    err = validate(tmp_path, capsys, BASE.replace("mass = 1.0", "mass = " + "9" * 400))
    assert "body.mass: is too large for a float" in err


@pytest.mark.parametrize("key", ["atol", "rtol"])
def test_tolerances_below_the_smallest_normal_float_are_refused(key):
    with pytest.raises(ScenarioError, match=rf"integrator.{key}: must be >= 2.22507e-308, got 5e-324"):
        parse_scenario(BASE + f"[integrator]\n{key} = 5e-324\n")
    parse_scenario(BASE + f"[integrator]\n{key} = {SMALLEST_TOLERANCE!r}\n")  # the bound itself is valid


def test_absurd_magnitudes_are_refused_with_the_bound():
    text = BASE.replace("[initial]", "[initial]\nvelocity = [9223372036854775807, 0.0, 0.0]")
    with pytest.raises(
        ScenarioError, match=r"initial.velocity\[0\]: must be <= 1e\+06, got 9223372036854775807 m/s"
    ):
        parse_scenario(text)
    assert MAX_SPEED == 1e6
    with pytest.raises(ScenarioError, match=r"body.mass: must be <= 1e\+09, got 1e\+20 kg"):
        parse_scenario(BASE.replace("mass = 1.0", "mass = 1e20"))
    with pytest.raises(ScenarioError, match=r"end.t_end: must be <= 1e\+09, got 1e\+300 s"):
        parse_scenario(BASE.replace("t_end = 5.0", "t_end = 1e300"))


def test_a_zero_thrust_direction_is_refused():
    with pytest.raises(ScenarioError, match=r"forces\[0\].direction: must be a non-zero vector"):
        parse_scenario(ROCKET)


@pytest.mark.parametrize("vz", [-1.0, 0.0])
def test_a_start_on_the_ground_not_moving_upwards_is_refused(vz):
    text = BASE.replace("position = [0.0, 0.0, 10.0]", f"position = [0.0, 0.0, 0.0]\nvelocity = [0, 0, {vz}]")
    with pytest.raises(ScenarioError, match=r"initial.position: starts on the ground .* climb rate of"):
        parse_scenario(text)


def test_a_start_on_the_ground_moving_upwards_flies():
    text = BASE.replace(
        "position = [0.0, 0.0, 10.0]", "position = [0.0, 0.0, 0.0]\nvelocity = [0, 0, 9.80665]"
    )
    result = parse_scenario(text).run()
    # vz = g: lands at t = 2 vz / g = 2 s (well inside t_end = 5 s).
    assert result.reason == "ground_impact"


def test_a_start_below_a_spherical_ground_is_refused():
    text = BASE.replace("position = [0.0, 0.0, 10.0]", "position = [6371000.0, 0.0, 0.0]") + (
        '[environment.gravity]\nmodel = "point_mass"\nradius = 6370000.0\n'
        '[environment.atmosphere]\nmodel = "constant"\n'
    )
    text = text.replace("t_end = 5.0", "t_end = 5.0\nground_altitude = 2000.0")
    with pytest.raises(ScenarioError, match=r"starts below the ground: the altitude \|position\| - radius"):
        parse_scenario(text)


def test_messages_quote_short_excerpts_only(tmp_path, capsys):
    long = "x" * 5000
    err = validate(tmp_path, capsys, BASE + f'[scenario]\nname = ["{long}"]\n"{long}" = 1\n')
    assert max(len(line) for line in err.splitlines()) < 400
    assert "..." in err


def test_a_system_file_named_as_a_table_is_quoted_briefly(tmp_path, capsys):
    table = tmp_path / "table.csv"
    table.write_text("altitude,temperature,pressure\n" + "0," * 300 + "\n", encoding="utf-8")
    err = validate(tmp_path, capsys, BASE + f'[environment.atmosphere]\nmodel = "table"\nfile = "{table}"\n')
    assert "environment.atmosphere.file: cannot read" in err
    assert max(len(line) for line in err.splitlines()) < 600
