"""RASP .eng and RockSim .rse motor files: parsing, units and clear errors."""

from __future__ import annotations

import pytest

from rigidmotion.motors import MotorFileError, load_motor, load_motors, parse_eng, parse_rse

# A two-motor RASP file: a triangular curve (impulse 0.5 * 2 s * 100 N = 100 N s exactly,
# the trapezoid rule is exact for a piecewise-linear curve) and a step-like one.
ENG = """; comment line
; another
A1 29 124 6-10 0.05 0.12 Maker Inc
0.0 0.0
1.0 100.0   ; inline comment
2.0 0.0
B2 38 200 P 0.2 0.4 Other
0.5 10.0
1.5 10.0
1.6 0.0
"""

RSE = """<engine-database><engine-list>
<engine code="C9" mfg="Acme" dia="24" len="95" initWt="40.5" propWt="12.25" delays="3,5">
<data><eng-data t="0.0" f="0.0" m="12.25"/><eng-data t="0.5" f="20.0" m="6.0"/>
<eng-data t="1.0" f="0.0" m="0.0"/></data></engine>
</engine-list></engine-database>
"""


def test_eng_two_motors_units_and_impulse():
    a, b = parse_eng(ENG, "two.eng")
    assert (a.name, a.manufacturer, a.delays) == ("A1", "Maker Inc", "6-10")
    assert a.diameter == pytest.approx(0.029, rel=1e-15) and a.length == pytest.approx(0.124, rel=1e-15)
    assert a.propellant_mass == 0.05 and a.total_mass == 0.12
    assert a.dry_mass == pytest.approx(0.07, rel=1e-15)
    # Exact for piecewise-linear curves up to round-off of a few additions (rel 1e-15).
    assert a.total_impulse == pytest.approx(100.0, rel=1e-15)
    assert a.burn_time == 2.0
    # B2 starts at 0.5 s: a (0, 0) sample is added, so the impulse gains the ramp 0..0.5 s.
    assert b.curve.times[0] == 0.0
    assert b.total_impulse == pytest.approx(0.5 * 0.5 * 10.0 + 10.0 + 0.5 * 0.1 * 10.0, rel=1e-14)


def test_rse_units_grams_and_millimetres():
    (motor,) = parse_rse(RSE, "c9.rse")
    assert motor.name == "C9" and motor.manufacturer == "Acme" and motor.delays == "3,5"
    assert motor.propellant_mass == pytest.approx(0.01225, rel=1e-15)
    assert motor.total_mass == pytest.approx(0.0405, rel=1e-15)
    assert motor.diameter == pytest.approx(0.024, rel=1e-15)
    assert motor.total_impulse == pytest.approx(10.0, rel=1e-15)  # triangle 0.5 * 1 s * 20 N


def test_load_by_extension_bom_and_name(tmp_path):
    eng = tmp_path / "two.eng"
    eng.write_text("\ufeff" + ENG, encoding="utf-8")  # a byte-order mark is read, not a lost line
    assert [m.name for m in load_motors(eng)] == ["A1", "B2"]
    assert load_motor(eng, "B2").name == "B2"
    with pytest.raises(MotorFileError, match="holds 2 motors"):
        load_motor(eng)
    with pytest.raises(MotorFileError, match="has no motor 'Z9'"):
        load_motor(eng, "Z9")
    rse = tmp_path / "c9.RSE"
    rse.write_text(RSE)
    assert load_motor(rse).name == "C9"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "no motor found"),
        ("0.1 10\n", "thrust data before any motor header"),
        ("A1 29 124 6 0.05 0.12\n0 1\n", "needs 7 fields"),
        ("A1 29 124 6 0.05 0.12 M\n", "has no thrust samples"),
        ("A1 29 124 6 0.05 0.12 M\n0 1 2\n", r"two.eng:2: expected two numbers"),
        ("A1 29 124 6 0.05 0.12 M\n0 inf\n", "thrust must be finite"),
        ("A1 29 124 6 0.05 0.12 M\n0 x\n", "thrust must be a number"),
        ("A1 29 124 6 0.5 0.12 M\n0 1\n1 0\n", "propellant mass <= total mass"),
        ("A1 29 124 6 0.05 0.12 M\n0 1\n0 2\n", "two.eng:1"),
    ],
)
def test_eng_errors_name_the_place(text, message):
    with pytest.raises(MotorFileError, match=message):
        parse_eng(text, "two.eng")


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("<engine-database>", "not well-formed XML"),
        ('<!DOCTYPE x [<!ENTITY a "b">]><engine-database/>', "DOCTYPE and ENTITY"),
        ("<engine-database/>", "no <engine> element"),
        ('<e><engine code="X" initWt="1" propWt="1" dia="1" len="1"/></e>', "no <eng-data>"),
        ('<e><engine code="X" initWt="1" dia="1" len="1"><eng-data t="0" f="1"/><eng-data t="1" f="0"/>'
         "</engine></e>", "no 'propWt' attribute"),
    ],
)
def test_rse_errors(text, message):
    with pytest.raises(MotorFileError, match=message):
        parse_rse(text, "bad.rse")


def test_load_refuses_other_extensions_and_missing_files(tmp_path):
    with pytest.raises(MotorFileError, match=r"must end in \.eng"):
        load_motors(tmp_path / "motor.csv")
    with pytest.raises(MotorFileError, match="cannot read the motor file"):
        load_motors(tmp_path / "missing.eng")
    binary = tmp_path / "bin.eng"
    binary.write_bytes(b"\xff\xfe\x00\x81")
    with pytest.raises(MotorFileError, match="not a UTF-8 text file"):
        load_motors(binary)


def test_a_scenario_thrust_curve_from_a_motor_file(tmp_path):
    from rigidmotion.errors import ScenarioError
    from rigidmotion.scenario import load_scenario

    (tmp_path / "A1.eng").write_text("A1 29 124 6 0.05 0.12 Maker\n0.0 0.0\n1.0 100.0\n2.0 0.0\n")
    (tmp_path / "rocket.toml").write_text(
        '[body]\nkind = "3dof"\nmass = 1.0\n[end]\nt_end = 1.0\nground_impact = false\n'
        '[[forces]]\ntype = "thrust"\ncurve = "A1.eng"\n'
    )
    run = load_scenario(tmp_path / "rocket.toml").build()
    (thrust,) = run.thrusts
    assert thrust.magnitude(0.5) == 50.0  # halfway up the linear ramp to 100 N, exact
    (tmp_path / "bad.eng").write_text("A1 29 124 6 0.05 0.12 Maker\n0.0 x\n")
    (tmp_path / "bad.toml").write_text((tmp_path / "rocket.toml").read_text().replace("A1.eng", "bad.eng"))
    with pytest.raises(ScenarioError, match=r"forces\[0\]\.curve: cannot read 'bad.eng'.*thrust must be"):
        load_scenario(tmp_path / "bad.toml")
