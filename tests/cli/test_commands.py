"""The commands other than ``run``, in-process (fast): methods, example, validate."""

from __future__ import annotations

import pytest

from rigidmotion.cli import EXIT_BAD_INPUT, EXIT_OK, main
from rigidmotion.examples import example_names, example_text
from rigidmotion.integrate.registry import methods


def test_methods_lists_every_registered_method(capsys):
    assert main(["methods"]) == EXIT_OK
    out = capsys.readouterr().out.splitlines()
    assert out[0].split() == ["name", "order", "embedded", "stages", "adaptive", "aliases"]
    names = [line.split()[0] for line in out[1:]]
    assert names == [m.name for m in methods()]


def test_example_lists_the_names_when_missing_or_wrong(capsys):
    assert main(["example"]) == EXIT_OK
    out = capsys.readouterr().out
    assert all(name in out for name in example_names())
    assert main(["example", "rocket"]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert err.startswith("unknown example 'rocket'") and all(name in err for name in example_names())


def test_example_writes_its_files_and_refuses_to_overwrite(tmp_path, capsys):
    assert main(["example", "sounding-rocket", "--output", str(tmp_path)]) == EXIT_OK
    assert (tmp_path / "sounding_rocket.toml").read_text() == example_text("sounding-rocket")
    assert (tmp_path / "sounding_rocket_motor.csv").exists()
    assert main(["example", "sounding-rocket", "--output", str(tmp_path)]) == EXIT_BAD_INPUT
    assert "not overwriting existing file" in capsys.readouterr().err
    assert main(["example", "sounding-rocket", "--output", str(tmp_path), "--force"]) == EXIT_OK
    assert main(["validate", str(tmp_path / "sounding_rocket.toml")]) == EXIT_OK
    assert "valid (sounding-rocket, 6dof)" in capsys.readouterr().out


def test_example_print(capsys):
    assert main(["example", "ballistic", "--print"]) == EXIT_OK
    assert capsys.readouterr().out == example_text("ballistic")


def test_argument_errors_exit_2(capsys):
    with pytest.raises(SystemExit) as info:
        main(["fly"])
    assert info.value.code == 2
    assert "invalid choice: 'fly'" in capsys.readouterr().err


def test_an_output_folder_that_cannot_be_made_is_bad_input(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    path = tmp_path / "ballistic.toml"
    path.write_text(example_text("ballistic"))
    assert main(["run", str(path), "--output", str(blocker / "out")]) == EXIT_BAD_INPUT
    assert "cannot create the output folder" in capsys.readouterr().err


def test_a_command_adds_only_its_own_packaged_sub_command():
    # build_parser(command): verify and montecarlo come from their packages, added when they run
    # (so that one does not import the other's modules) or when no command is named (the help)
    from rigidmotion.cli import build_parser

    def commands(parser):
        [action] = [a for a in parser._actions if a.dest == "command"]
        return set(action.choices)

    core = {"run", "validate", "methods", "example"}
    assert commands(build_parser()) == core | {"verify", "montecarlo"}
    assert commands(build_parser("fly")) == core | {"verify", "montecarlo"}  # argparse's error lists all
    assert commands(build_parser("run")) == core
    assert commands(build_parser("montecarlo")) == core | {"montecarlo"}
    assert commands(build_parser("verify")) == core | {"verify"}
    assert build_parser("verify").parse_args(["verify", "2", "--no-output"]).cases == [2]


def test_the_top_level_help_lists_every_command(capsys):
    with pytest.raises(SystemExit) as info:
        main(["--help"])
    assert info.value.code == 0
    out = capsys.readouterr().out
    assert all(name in out for name in ("run", "validate", "methods", "example", "verify", "montecarlo"))
